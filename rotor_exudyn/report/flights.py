"""The report's flight sections: one flight case on every formulation, the reference
formulation's loads (paper Figs. 7-12 and 14-17), the comparison (Fig. 13), and the others' loads
folded away; every one with its provenance banner and, when it is not a converged solution, a red
flag where its figures are."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from rotor_exudyn.compare import Comparison, largest_differences, write_comparison
from rotor_exudyn.plots import BLADE_LOAD_FIGURES
from rotor_exudyn.report.document import Banner, FigureRef, Section, Table
from rotor_exudyn.run import FORMULATION_TITLES, status

FOLDER = "flights"
COMPARISON_FIGURES = (("compare_flap_moment.png", "flap bending moment"), ("compare_chord_moment.png", "chord bending moment"),
                      ("compare_torsion.png", "torsion moment"), ("compare_pitch_link.png", "pitch-link load"))


def slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "flight"


def flight_section(comparison: Comparison, out: Path) -> Section:
    """Write the comparison's files under ``out / FOLDER / <case>`` and describe them."""
    key = slug(comparison.case)
    folder = out / FOLDER / key
    write_comparison(comparison, folder)
    banner = _banner(comparison)
    runs = [_run_section(comparison, name, folder, out, key) for name in comparison.runs]
    failures = tuple(Section(f"{key}-{name}", f"{FORMULATION_TITLES.get(name, name)}: failed", banner=banner,
                             flag=f"FAILED: {failure}") for name, failure in comparison.failures.items())
    reference = [s for name, s in zip(comparison.runs, runs) if name == comparison.reference]
    others = tuple(s for name, s in zip(comparison.runs, runs) if name != comparison.reference)
    flags = [f"{name}: {status(run)}" for name, run in comparison.runs.items() if status(run)]
    flags += [f"{name}: FAILED" for name in comparison.failures]
    return Section(
        f"flight-{key}", f"Flight {comparison.case}", banner=banner, flag="; ".join(flags) or None,
        intro=f"Formulations: {', '.join(FORMULATION_TITLES.get(n, n) for n in list(comparison.runs) + list(comparison.failures))}.",
        tables=(_status_table(comparison),),
        subsections=tuple(reference) + (_comparison_section(comparison, folder, out, key, banner),) + failures,
        details=others)


def _banner(comparison: Comparison) -> Banner:
    solutions = [run.solution for run in comparison.runs.values()]
    if not solutions:
        return Banner(True, "no run completed; inputs not read")
    return Banner(any(s.synthetic_inputs for s in solutions), solutions[0].provenance)


def _status_table(comparison: Comparison) -> Table:
    rows = []
    for name, run in comparison.runs.items():
        solution = run.solution
        trim = solution.trim
        pitch = "" if trim is None else ", ".join(f"{v:.2f}" for v in np.degrees(trim.achieved_rad))
        target = "" if trim is None else ", ".join(f"{v:.2f}" for v in np.degrees(trim.target.as_array()))
        rows.append((FORMULATION_TITLES.get(name, name), status(run) or "converged", str(solution.revolutions),
                     f"{solution.last_change:.1e}", f"{solution.wall_s:.1f}", pitch, target))
    for name, failure in comparison.failures.items():
        rows.append((FORMULATION_TITLES.get(name, name), "FAILED", "", "", "", "", ""))
    return Table("Runs", ("formulation", "status", "revolutions", "last periodic change [-]", "wall time [s]",
                          "root pitch theta_0, 1c, 1s [deg]", "target [deg]"), tuple(rows))


def _run_section(comparison: Comparison, name: str, folder: Path, out: Path, key: str) -> Section:
    run = comparison.runs[name]
    loads = run.solution.loads[0]
    marker = status(run)
    link = loads.pitch_link_N
    table = Table("Pitch-link load and root pitch", ("quantity", "value"), (
        ("pitch-link load, steady [N]", f"{link.mean():.0f}"), ("pitch-link load, peak to peak [N]", f"{np.ptp(link):.0f}"),
        ("root pitch, steady [deg]", f"{np.degrees(loads.root_pitch_rad.mean()):.2f}"),
    ))
    figures = tuple(FigureRef(str((folder / name / file).relative_to(out)), caption) for file, caption in BLADE_LOAD_FIGURES)
    return Section(f"{key}-{name}", f"{FORMULATION_TITLES.get(name, name)}: blade loads",
                   intro=f"Tables of every waveform and harmonic: {(folder / name).relative_to(out)}/ (CSV, summary.json).",
                   figures=figures, tables=(table,), banner=_banner(comparison),
                   flag=None if marker is None else f"{marker}: these loads are not a converged periodic solution",
                   wall_s=run.solution.wall_s)


def _comparison_section(comparison: Comparison, folder: Path, out: Path, key: str, banner: Banner) -> Section:
    largest = largest_differences(comparison)
    rows = tuple((FORMULATION_TITLES.get(name, name), *(f"{100 * values.get(q, float('nan')):.1f}" for q in
                                                         ("flap_moment_Nm", "chord_moment_Nm", "torsion_Nm", "pitch_link_N")))
                 for name, values in largest.items())
    table = Table(f"Largest peak-to-peak difference from the {comparison.reference} result, % of its peak to peak",
                  ("formulation", "flap moment [%]", "chord moment [%]", "torsion [%]", "pitch-link load [%]"), rows)
    figures = tuple(FigureRef(str((folder / file).relative_to(out)), f"{caption}: every formulation")
                    for file, caption in COMPARISON_FIGURES) if comparison.runs else ()
    flags = [f"{name}: {status(run)}" for name, run in comparison.runs.items() if status(run)]
    return Section(f"comparison-{key}", f"Three formulations compared (paper Fig. 13): {comparison.case}",
                   intro=(f"Waveforms with the steady value removed and 1-5/rev harmonics at every station; the whole "
                          f"table per station and harmonic: {(folder / 'comparison.md').relative_to(out)}."),
                   figures=figures, tables=(table,), banner=banner,
                   flag=("; ".join(flags) + ": compared results include unconverged runs") if flags else None)
