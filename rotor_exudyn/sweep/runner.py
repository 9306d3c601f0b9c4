"""Run a sweep: every run in its own folder, on a local process pool or a Dask cluster.

``run_one`` is the unit of work, the same function for every executor: it writes the run's case
files and the usual outputs (``rotor_exudyn.run.write_run``) into ``OUT/runs/RUN_ID``, renamed into
place only when complete, and returns the run's manifest row. A failing run is a row with its
error, never an exception, so one failure does not stop the sweep. Runs in parallel, one run per
worker: what scales is the number of runs, not one run across machines.
"""
from __future__ import annotations

import json
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.analysis.harmonics import harmonics
from rotor_exudyn.atomic import atomic_folder
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.inputs import CaseError
from rotor_exudyn.sweep.spec import RunSpec

RECORD = "record.json"


@dataclass(frozen=True)
class Executor:
    """Where runs go: ``workers`` local processes (1: in this process), or a Dask scheduler address."""

    workers: int = 1
    scheduler: str | None = None


def run_one(spec: RunSpec, runs_folder: str) -> dict:
    """One run of the sweep (module doc); returns its manifest row."""
    from rotor_exudyn.run import FlightRunError, run_flight, write_run

    target = Path(runs_folder) / spec.run_id
    start = time.perf_counter()
    row = {"run": spec.run_id, **{f"param:{k}": v for k, v in spec.parameters.items()}}
    with atomic_folder(target) as staging:
        blade, flight = spec.write_cases(staging / "cases")
        settings = FlightSettings(max_revolutions=spec.max_revolutions, periodic_tolerance=spec.tolerance, progress=False,
                                  periodic_method=spec.periodic)
        try:
            run = run_flight(blade, flight, spec.formulation, settings)
            write_run(run, staging)
            row.update(status="converged" if run.solution.converged else "not converged", error="",
                       synthetic_inputs=run.solution.synthetic_inputs, **key_outputs(run))
        except FlightRunError as error:
            if error.partial is not None:
                write_run(error.partial, staging, failure=str(error))
            row.update(status="failed", error=str(error), synthetic_inputs=None, **_empty_outputs())
        except (CaseError, ValueError, RuntimeError, ArithmeticError) as error:
            (staging / "error.txt").write_text(traceback.format_exc())
            row.update(status="failed", error=f"{type(error).__name__}: {' '.join(str(error).split())}", synthetic_inputs=None,
                       **_empty_outputs())
        row["wall_s"] = time.perf_counter() - start
        (staging / RECORD).write_text(json.dumps(row, indent=2) + "\n")
    return row


KEY_OUTPUTS = ("revolutions", "root_flap_1rev_deg", "pitch_link_pp_N", "pitch_link_4rev_N")


def key_outputs(run) -> dict:
    """The manifest's outputs of a run (servo loads join them with the coupled rotor)."""
    loads = run.solution.loads[0]
    flap = harmonics(loads.root_flap_rad, 1).amplitude[1]
    link = harmonics(loads.pitch_link_N, 4)
    return {"revolutions": run.solution.revolutions, "root_flap_1rev_deg": float(np.degrees(flap)),
            "pitch_link_pp_N": float(np.ptp(loads.pitch_link_N)), "pitch_link_4rev_N": float(link.amplitude[4])}


def _empty_outputs() -> dict:
    return {name: None for name in KEY_OUTPUTS}


def completed(runs_folder: Path, run_id: str) -> dict | None:
    """The manifest row of a run already in ``runs_folder`` (folders appear only when complete)."""
    record = runs_folder / run_id / RECORD
    return json.loads(record.read_text()) if record.is_file() else None


def execute(specs: list[RunSpec], runs_folder: Path, executor: Executor, progress=None) -> list[dict]:
    """Run ``specs`` and return their rows in the specs' order; ``progress(row)`` after each."""
    if executor.scheduler is not None:
        return _on_dask(specs, runs_folder, executor.scheduler, progress)
    if executor.workers == 1:
        rows = []
        for spec in specs:
            rows.append(run_one(spec, str(runs_folder)))
            if progress:
                progress(rows[-1])
        return rows
    with ProcessPoolExecutor(max_workers=executor.workers) as pool:
        futures = [pool.submit(run_one, spec, str(runs_folder)) for spec in specs]
        return _in_order(specs, as_completed(futures), progress)


def _in_order(specs, finished, progress) -> list[dict]:
    """The rows of ``finished`` futures (any completion order) in the specs' order."""
    by_id = {}
    for future in finished:
        row = future.result()
        by_id[row["run"]] = row
        if progress:
            progress(row)
    return [by_id[spec.run_id] for spec in specs]


def _on_dask(specs, runs_folder, address, progress) -> list[dict]:
    from distributed import Client, as_completed as dask_completed

    with Client(address) as client:
        # pure=False: every run is submitted, even with equal arguments (a resumed sweep re-runs it).
        futures = [client.submit(run_one, spec, str(runs_folder), pure=False, key=f"rotor-exudyn-{spec.run_id}-{time.time_ns()}")
                   for spec in specs]
        return _in_order(specs, dask_completed(futures), progress)
