"""Parameter and flight sweeps: many independent runs of the flight pipeline.

``spec``
    The sweep file (base cases, formulation, axes), checked up front.
``runner``
    One run per folder; a local process pool, this process, or a Dask cluster.

``run_sweep`` ties them: it skips runs already complete (``resume``), runs the rest, and writes
``manifest.csv`` and ``manifest.json`` (one row per run) and a summary figure of every key output
against every numeric axis.
"""
from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path

from rotor_exudyn.atomic import write_text_atomic
from rotor_exudyn.plots import write_sweep_plots
from rotor_exudyn.sweep.runner import KEY_OUTPUTS, Executor, completed, execute
from rotor_exudyn.sweep.spec import SweepError, SweepSpec, load_sweep, run_specs

__all__ = ["Executor", "SweepError", "SweepResult", "SweepSpec", "load_sweep", "run_sweep", "manifest_columns"]


@dataclass(frozen=True)
class SweepResult:
    """The manifest rows, in run order, and how many were computed now (the rest resumed)."""

    sweep: SweepSpec
    rows: tuple[dict, ...]
    computed: int

    def count(self, status: str) -> int:
        return sum(1 for row in self.rows if row["status"] == status)


def run_sweep(sweep: SweepSpec, out: Path, executor: Executor, resume: bool = False, progress=None,
              formulations: tuple[str, ...] = ()) -> SweepResult:
    """Run every run of ``sweep`` not already complete in ``out/runs`` (with ``resume``)."""
    specs = run_specs(sweep)
    runs_folder = out / "runs"
    runs_folder.mkdir(parents=True, exist_ok=True)
    done = {spec.run_id: completed(runs_folder, spec.run_id) for spec in specs} if resume else {}
    todo = [spec for spec in specs if done.get(spec.run_id) is None]
    if progress:
        for row in (row for row in done.values() if row is not None):
            progress(row, resumed=True)
    fresh = {row["run"]: row for row in execute(todo, runs_folder, executor, progress)}
    rows = tuple(fresh.get(spec.run_id) or done[spec.run_id] for spec in specs)
    result = SweepResult(sweep, rows, len(todo))
    write_manifest(result, out)
    return result


def manifest_columns(sweep: SweepSpec) -> list[str]:
    return (["run"] + [f"param:{axis.key}" for axis in sweep.axes] + ["status", "synthetic_inputs"] + list(KEY_OUTPUTS)
            + ["wall_s", "error"])


def write_manifest(result: SweepResult, out: Path) -> list[Path]:
    """``manifest.csv`` and ``manifest.json`` (atomic), and the summary figures."""
    columns = manifest_columns(result.sweep)
    text = io.StringIO()
    writer = csv.writer(text)
    text.write(f"# sweep: {result.sweep.name} ({result.sweep.source.name}); formulation {result.sweep.formulation}; "
               f"status: converged / not converged / failed\n")
    writer.writerow(columns)
    writer.writerows([[_cell(row.get(column)) for column in columns] for row in result.rows])
    write_text_atomic(out / "manifest.csv", text.getvalue())
    payload = {"sweep": result.sweep.name, "formulation": result.sweep.formulation, "combine": result.sweep.combine,
               "runs": [{column: row.get(column) for column in columns} for row in result.rows]}
    write_text_atomic(out / "manifest.json", json.dumps(payload, indent=2) + "\n")
    return [out / "manifest.csv", out / "manifest.json"] + write_sweep_plots(result, KEY_OUTPUTS, out)


def _cell(value) -> str:
    if value is None:
        return ""
    return f"{value:.6e}" if isinstance(value, float) else str(value)
