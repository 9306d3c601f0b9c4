"""One flight case on several structural formulations, and their differences (seed paper Fig. 13).

``compare_formulations`` runs the same blade file and flight case through each formulation with
the same settings (stations, steps, trim targets, damping), and ``write_comparison`` writes each
run's own outputs (``run.write_run``) in a sub-folder, the difference tables and figures, and the
JSON summary. The reference is the multibody model when it is among the formulations, else the
first one given.
"""
from __future__ import annotations

import csv
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.airloads import FlightCase, load_flight_case
from rotor_exudyn.analysis.comparison import COMPARED_HARMONICS, QUANTITIES, LoadDifference, differences
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.inputs import RotorCase, load_case
from rotor_exudyn.plots import write_comparison_plots
from rotor_exudyn.run import (
    FORMULATION_TITLES, FORMULATIONS, FlightRun, FlightRunError, FlightRunInterrupted, run_flight, status, write_run,
)


@dataclass(frozen=True)
class Comparison:
    """The runs of one flight case and their differences from the reference formulation.

    Fields
    ------
    case : flight case name
    runs : formulation -> its run (converged or not)
    failures : formulation -> why it stopped, for the formulations whose solver failed
    reference : the formulation the differences are taken from
    differences : every compared load of every run (``analysis.comparison``)
    """

    case: str
    runs: dict[str, FlightRun]
    failures: dict[str, str]
    reference: str | None
    differences: list[LoadDifference]

    @property
    def all_converged(self) -> bool:
        return not self.failures and all(run.solution.converged for run in self.runs.values())


def compare_formulations(rotor_case: RotorCase | str | Path, flight: FlightCase | str | Path, formulations=FORMULATIONS,
                         settings: FlightSettings = FlightSettings(), check_thrust_weight: bool = True) -> Comparison:
    """Run ``flight`` on each of ``formulations`` (module doc).

    A formulation whose solver fails is recorded in ``failures`` and left out of the differences;
    Ctrl-C stops the whole comparison (``FlightRunInterrupted``).
    """
    unknown = [name for name in formulations if name not in FORMULATIONS]
    if unknown or not formulations:
        raise ValueError(f"unknown formulation(s) {', '.join(unknown) or '(none given)'}: choose from {', '.join(FORMULATIONS)}")
    rotor_case = rotor_case if isinstance(rotor_case, RotorCase) else load_case(rotor_case)
    flight = flight if isinstance(flight, FlightCase) else load_flight_case(flight)
    runs, failures = {}, {}
    for name in formulations:
        if settings.progress:
            print(f"{name}:", file=sys.stderr)
        try:
            runs[name] = run_flight(rotor_case, flight, name, settings, check_thrust_weight=check_thrust_weight)
        except FlightRunInterrupted:
            raise
        except FlightRunError as error:
            failures[name] = str(error)
    reference = "multibody" if "multibody" in runs else next(iter(runs), None)
    rows = [] if reference is None else differences({name: run.solution.loads[0] for name, run in runs.items()}, reference)
    return Comparison(flight.spec.name, runs, failures, reference, rows)


def comparison_summary(comparison: Comparison) -> dict:
    """The JSON document of ``compare``: per formulation wall time, revolutions and convergence,
    and the differences of every other formulation from the reference."""
    formulations = {
        name: {"wall_s": run.solution.wall_s, "revolutions": run.solution.revolutions, "converged": run.solution.converged}
        for name, run in comparison.runs.items()
    }
    for name, failure in comparison.failures.items():
        formulations[name] = {"wall_s": None, "revolutions": None, "converged": False, "failure": failure}
    solutions = [run.solution for run in comparison.runs.values()]
    return {
        "case": comparison.case,
        "synthetic_inputs": any(solution.synthetic_inputs for solution in solutions),
        "inputs_provenance": solutions[0].provenance if solutions else None,
        "reference": comparison.reference,
        "formulations": formulations,
        "differences": [row.as_json() for row in comparison.differences if row.formulation != comparison.reference],
    }


def write_comparison(comparison: Comparison, out: Path) -> list[Path]:
    """Each run in ``out/NAME/``, ``compare_QUANTITY.csv`` and ``.png``, ``comparison.md`` and ``compare.json``."""
    paths = []
    for name, run in comparison.runs.items():
        paths += write_run(run, out / name)
    if comparison.runs:
        loads = {name: run.solution.loads[0] for name, run in comparison.runs.items()}
        paths += write_comparison_plots(loads, _title(comparison), out)
        paths += _write_tables(comparison, out)
    path = out / "comparison.md"
    path.write_text(markdown_table(comparison))
    paths.append(path)
    path = out / "compare.json"
    path.write_text(json.dumps(comparison_summary(comparison), indent=2) + "\n")
    paths.append(path)
    return paths


def _title(comparison: Comparison) -> str:
    synthetic = any(run.solution.synthetic_inputs for run in comparison.runs.values())
    marks = [f"{name} {status(run)}" for name, run in comparison.runs.items() if status(run)]
    prefix = "SYNTHETIC inputs (not flight data) - " if synthetic else ""
    suffix = f" - {', '.join(marks)}" if marks else ""
    return f"{prefix}{comparison.case}: " + ", ".join(FORMULATION_TITLES.get(n, n) for n in comparison.runs) + suffix


def _unit(quantity: str) -> str:
    return "N" if quantity == "pitch_link_N" else "Nm"


def _write_tables(comparison: Comparison, out: Path) -> list[Path]:
    paths = []
    provenance = next(iter(comparison.runs.values())).solution.provenance
    for quantity in QUANTITIES:
        unit = _unit(quantity)
        path = out / f"compare_{quantity}.csv"
        with path.open("w", newline="") as handle:
            handle.write(f"# {comparison.case}: {quantity}, differences relative to the {comparison.reference} peak to peak; "
                         f"harmonic differences are |c_n - c_n,ref| / peak to peak (complex harmonics)\n# inputs: {provenance}\n")
            writer = csv.writer(handle)
            writer.writerow(["station_r_over_R", "formulation", f"peak_to_peak_{unit}",
                             *[f"A{n}_{unit}" for n in COMPARED_HARMONICS], "peak_to_peak_diff_rel",
                             *[f"A{n}_diff_rel" for n in COMPARED_HARMONICS]])
            for row in comparison.differences:
                if row.quantity == quantity:
                    station = "" if row.station_r_over_R is None else f"{row.station_r_over_R:.3f}"
                    writer.writerow([station, row.formulation, f"{row.peak_to_peak:.6g}", *[f"{a:.6g}" for a in row.harmonics],
                                     f"{row.peak_to_peak_rel:.4g}", *[f"{d:.4g}" for d in row.harmonics_rel]])
        paths.append(path)
    return paths


def markdown_table(comparison: Comparison) -> str:
    """Peak to peak per station and load, each formulation's difference from the reference in %."""
    lines = [f"# {comparison.case}: formulations compared (reference {comparison.reference})", ""]
    if comparison.runs:
        solution = next(iter(comparison.runs.values())).solution
        marker = "SYNTHETIC inputs (not flight data). " if solution.synthetic_inputs else ""
        lines += [f"{marker}Inputs: {solution.provenance}", ""]
    for name, run in comparison.runs.items():
        solution = run.solution
        lines.append(f"- {name}: {'converged' if solution.converged else 'NOT CONVERGED'} after {solution.revolutions} "
                     f"revolutions, {solution.wall_s:.1f} s")
    for name, failure in comparison.failures.items():
        lines.append(f"- {name}: FAILED: {failure}")
    others = [name for name in comparison.runs if name != comparison.reference]
    lines += ["", "Peak to peak [N m, N], and in brackets the difference from the reference: peak to peak, then the largest "
              "1-5/rev complex-harmonic difference, both in % of the reference peak to peak.", ""]
    header = ["load", "r/R", f"{comparison.reference}"] + others
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    by_key: dict = {}
    for row in comparison.differences:
        by_key.setdefault((row.quantity, row.station_r_over_R), {})[row.formulation] = row
    for (quantity, station), rows in by_key.items():
        reference = rows[comparison.reference]
        cells = [quantity, "-" if station is None else f"{station:.3f}", f"{reference.peak_to_peak:.0f}"]
        for name in others:
            row = rows.get(name)
            cells.append("-" if row is None else
                         f"{row.peak_to_peak:.0f} ({100 * row.peak_to_peak_rel:+.1f} %, {100 * max(row.harmonics_rel):.1f} %)")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def largest_differences(comparison: Comparison) -> dict[str, dict[str, float]]:
    """formulation -> quantity -> largest |peak_to_peak_rel| over the stations (for the CLI's report)."""
    out: dict[str, dict[str, float]] = {}
    for row in comparison.differences:
        if row.formulation != comparison.reference:
            slot = out.setdefault(row.formulation, {})
            slot[row.quantity] = max(slot.get(row.quantity, 0.0), abs(row.peak_to_peak_rel) if np.isfinite(row.peak_to_peak_rel) else np.inf)
    return out
