"""One HTML report of every validation and prediction (``rotor-exudyn report``).

``build_report`` runs the validations and each flight case on every formulation, writes their
figures and tables into a folder and ``index.html`` beside them: one page, readable offline, with
the provenance of every prediction's inputs and a red flag on any result that is not a converged
solution. ``document`` holds what the page says, ``html`` how it is drawn.
"""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path

from rotor_exudyn.compare import compare_formulations
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.report.document import Report
from rotor_exudyn.report.flights import flight_section
from rotor_exudyn.report.html import render
from rotor_exudyn.report.metadata import run_metadata
from rotor_exudyn.report.validation import validation_part
from rotor_exudyn.run import FORMULATIONS

TITLE = "rotor_exudyn: validation and structural-load predictions"


@dataclass(frozen=True)
class ReportResult:
    page: Path
    report: Report
    all_converged: bool
    solver_failed: bool


def build_report(blade: Path, cases, out: Path, formulations=FORMULATIONS, settings: FlightSettings = FlightSettings(),
                 check_thrust_weight: bool = True) -> ReportResult:
    """Validations and every flight case of ``cases`` into ``out`` (an existing, empty folder)."""
    start = time.perf_counter()
    parts, converged, failed, walls = [], True, False, []
    for case in cases:
        if settings.progress:
            print(f"flight case {case}:", file=sys.stderr)
        comparison = compare_formulations(blade, case, formulations, settings, check_thrust_weight)
        converged &= comparison.all_converged
        failed |= bool(comparison.failures)
        walls += [(f"{comparison.case}, {name}", f"{run.solution.wall_s:.1f} s") for name, run in comparison.runs.items()]
        parts.append(flight_section(comparison, out))
    if settings.progress:
        print("validations:", file=sys.stderr)
    validation = validation_part(out)
    metadata = tuple(run_metadata()) + tuple((f"wall time: {what}", value) for what, value in walls) + (
        ("wall time: validations", f"{sum(s.wall_s or 0.0 for s in validation.subsections):.1f} s"),
        ("wall time: whole report", f"{time.perf_counter() - start:.1f} s"),
        ("all flights converged", "yes" if converged and not failed else "NO"),
    )
    report = Report(TITLE, metadata, (validation, *parts))
    page = out / "index.html"
    page.write_text(render(report), encoding="utf-8")
    return ReportResult(page, report, converged, failed)
