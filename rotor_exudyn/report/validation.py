"""The report's validation sections: each runs one validation, writes its figures into the
report folder and states its numbers, its criterion and whether it passed."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from rotor_exudyn.conventions import FT_LBF_PER_DEG
from rotor_exudyn.report.document import Banner, FigureRef, Section, Table

FOLDER = "validation"


def validation_part(out: Path) -> Section:
    """Every validation section under one heading; figures in ``out / FOLDER``."""
    (out / FOLDER).mkdir(parents=True, exist_ok=True)
    sections = tuple(build(out) for build in (elastica, princeton, rotating_beam, uh60a_frequencies, swashplate))
    return Section("validation", "Validation", intro=(
        "Each model component against exact solutions, published tables or another code, with the tolerance the "
        "project states for it."), passed=all(s.passed is not False for s in sections), subsections=sections)


def _figures(out: Path, paths, captions) -> tuple[FigureRef, ...]:
    return tuple(FigureRef(str(Path(p).relative_to(out)), c) for p, c in zip(paths, captions))


def _save(out: Path, figure, name: str) -> Path:
    path = out / FOLDER / name
    figure.savefig(path, dpi=100)
    return path


def elastica(out: Path) -> Section:
    from rotor_exudyn.validation import elastica as module

    start = time.perf_counter()
    result = module.run()
    paths = module.plot(result, out / FOLDER)
    rows = tuple((f"{p.exact.load_parameter:g}", f"{p.computed.w_over_L:.5f}", f"{p.exact.w_over_L:.5f}",
                  f"{p.computed.u_over_L:.5f}", f"{p.exact.u_over_L:.5f}", f"{np.degrees(p.computed.tip_rotation_rad):.3f}",
                  f"{np.degrees(p.exact.tip_rotation_rad):.3f}", f"{p.displacement_error:.1e}", f"{p.rotation_error:.1e}")
                 for p in result.tip_force)
    tip_force = Table("Tip force: multibody (Exudyn, 20 elements) against the exact elastica",
                      ("PL^2/EI [-]", "w/L [-]", "w/L exact [-]", "u/L [-]", "u/L exact [-]", "tip rotation [deg]",
                       "exact [deg]", "displacement error [L]", "rotation error [-]"), rows)
    moment = result.tip_moment
    tip_moment = Table("Tip moment: the beam must bend into a circle", ("quantity", "value"), (
        ("circle radius EI/M [m]", f"{moment.radius_m:.4f}"),
        ("largest node distance from the circle [m]", f"{moment.max_node_distance_from_circle_m:.2e}"),
        ("tip position error [m]", f"{moment.tip_position_error_m:.2e}"),
    ))
    return Section(
        "elastica", "Elastica: cantilever under a tip force and a tip moment (paper Fig. 3)",
        intro="Geometrically exact beam elements of the multibody model against the exact large-deflection solutions.",
        figures=_figures(out, paths, ["tip force and tip moment elastica"] * len(paths)),
        tables=(tip_force, tip_moment), passed=result.passed,
        criterion=(f"tip displacement within {module.DISPLACEMENT_TOLERANCE:g} L and tip rotation within "
                   f"{100 * module.ROTATION_TOLERANCE:g} % at every load; nodes within {module.CIRCLE_TOLERANCE:g} L "
                   "of the exact circle"),
        wall_s=time.perf_counter() - start)


def princeton(out: Path) -> Section:
    from rotor_exudyn.validation import princeton as module

    start = time.perf_counter()
    result = module.run()
    paths = module.plot(result, out / FOLDER)
    computed = [c for c in result.cases if c.configuration == "ansys_reference"]
    rows = tuple((f"{r.load_N:.2f}", f"{r.pitch_deg:g}", f"{1e3 * c.tip_flap_m:.3f}", f"{1e3 * r.flap_m:.3f}",
                  f"{1e3 * c.tip_lag_m:.3f}", f"{1e3 * r.lag_m:.3f}", f"{100 * e:.3f}")
                 for c, r, e in zip(computed, result.reference, result.reference_errors))
    table = Table("Tip deflection against the ANSYS reference (computed by ANSYS, not measured)",
                  ("load [N]", "pitch [deg]", "flap [mm]", "flap ANSYS [mm]", "lag [mm]", "lag ANSYS [mm]", "error [%]"), rows)
    return Section(
        "princeton", "Princeton beam: tip deflections under a tip weight at pitch 0-90 deg (paper Fig. 5)",
        intro=("The measured Dowell-Traybar tables are not public; the comparison is with an ANSYS model of the same "
               "beam. Users with the measured data can add it (rotor-exudyn validate princeton --measured FILE)."),
        figures=_figures(out, paths, ["Princeton beam, Table 1 loads", "Princeton beam against ANSYS"]),
        tables=(table,), passed=result.passed,
        criterion=f"every tip deflection within {100 * module.REFERENCE_TOLERANCE:g} % of the reference's largest component",
        wall_s=time.perf_counter() - start)


def rotating_beam(out: Path) -> Section:
    from rotor_exudyn.validation import rotating_beam as module

    start = time.perf_counter()
    result = module.run()
    paths = module.plot(result, out / FOLDER)
    rows = tuple((f"{row.lam:g}", *(f"{f:.4f} / {r:.4f}" for f, r in zip(row.fem, row.ritz)),
                  *(f"{e:.1e}" for e in row.relative_errors)) for row in result.rows)
    table = Table("Flap frequencies omega sqrt(m L^4/EI): FEM / Ritz",
                  ("lambda [-]", "mode 1 [-]", "mode 2 [-]", "mode 3 [-]", "error 1 [-]", "error 2 [-]", "error 3 [-]"), rows)
    published = Table("The Ritz reference against the published values at lambda = 12", ("mode", "Ritz [-]", "published [-]"),
                      tuple((str(k + 1), f"{module.ritz_frequencies(12.0)[k]:.4f}", f"{p:.4f}")
                            for k, p in enumerate(module.PUBLISHED_AT_12)))
    return Section(
        "rotating-beam", "Rotating uniform cantilever: flap frequencies (classical FEM)",
        intro=module.__doc__.split("\n\n")[1].replace("\n", " "),
        figures=_figures(out, paths, ["flap frequencies against the rotor speed"]), tables=(table, published),
        passed=result.passed,
        criterion=(f"relative errors within {', '.join(f'{t:g}' for t in module.TOLERANCES)} for modes 1-3 (the "
                   "discretisation error of 20 elements), and the Ritz reference within its last printed digit of "
                   "the published values"),
        wall_s=time.perf_counter() - start)


def uh60a_frequencies(out: Path) -> Section:
    from rotor_exudyn.validation import uh60a_frequencies as module

    start = time.perf_counter()
    result = module.run()
    paths = module.plot(result, out / FOLDER)
    rows = tuple((str(r.mode), r.paper_type, f"{r.paper_per_rev:.2f}", r.fem_type, f"{r.fem_per_rev:.3f}",
                  f"{100 * r.relative_error:+.1f}",
                  ("known failure" if r.mode in module.KNOWN_FAILURES else "") + ("" if r.passed else " FAIL"))
                 for r in result.rows)
    table = Table("UH-60A frequencies at 100 % speed, collective 14.5 deg, 1090 ft lb/deg",
                  ("mode", "Table 2 type", "Table 2 [/rev]", "FEM type", "FEM [/rev]", "difference [%]", "note"), rows)
    return Section(
        "uh60a-frequencies", "UH-60A blade frequencies against Table 2, and the fan plot",
        intro=("Table 2 is the seed paper's own classical-FEM result (computed, not measured); the dashed fan plot is "
               "another code's, digitized. The second torsion (mode 10) is 10 % high: the public property table "
               "lacks the pitch inertia of the root hardware (docs/uh60a_frequencies.md)."),
        figures=_figures(out, paths, ["fan plot 0-110 % rotor speed with Table 2"]), tables=(table,),
        passed=result.passed,
        criterion=f"modes 1-9 within {100 * module.TOLERANCE:g} % and of the same type; mode 10 is the documented known failure",
        wall_s=time.perf_counter() - start)


def swashplate(out: Path) -> Section:
    from rotor_exudyn import swashplate as sp
    from rotor_exudyn.models import swashplate_uh60a as model

    start = time.perf_counter()
    result = model.run()
    by_name = {response.case.name: response for response in result.static}
    stiffness = Table("Blade stiffness around the azimuth, servos + pitch link [ft lb/deg]",
                      ("static test", "smallest [ft lb/deg]", "largest [ft lb/deg]"),
                      tuple((name, f"{r.stiffness_Nm_per_rad.min() / FT_LBF_PER_DEG:.1f}",
                             f"{r.stiffness_Nm_per_rad.max() / FT_LBF_PER_DEG:.1f}") for name, r in by_name.items()))
    reactionless = by_name["reactionless"].stiffness_Nm_per_rad
    link_alone = result.params.root_spring_Nm_per_rad
    reactionless_error = float(np.abs(reactionless / link_alone - 1.0).max())
    one, two = by_name["cyclic loading 1"], by_name["cyclic loading 2"]
    cyclic_error = float(np.abs(np.sort(one.stiffness_Nm_per_rad) / np.sort(two.stiffness_Nm_per_rad) - 1.0).max())
    static_ok = reactionless_error <= 1e-10 and cyclic_error <= 1e-10
    static = Section(
        "swashplate-static", "Swashplate static stiffness (paper Fig. 19)",
        intro=("The paper gives the curves but no numbers: the checks are the model's exact properties. A reactionless "
               "loading moves no servo, so the blade sees the pitch link alone; the two cyclic loadings must give the "
               "same stiffness at the loaded blade."),
        figures=(FigureRef(str(_save(out, model.plot_static_stiffness(result), "swashplate_static.png").relative_to(out)),
                           "blade stiffness vs azimuth, collective, reactionless and cyclic tests"),),
        tables=(stiffness, Table("Checks", ("check", "relative difference [-]"), (
            ("reactionless stiffness = pitch link alone (1090 ft lb/deg)", f"{reactionless_error:.1e}"),
            ("cyclic loading 1 = cyclic loading 2", f"{cyclic_error:.1e}")))),
        passed=static_ok, criterion="both checks within 1e-10 (round-off)")
    table = result.frequencies
    digits = lambda value: 0.5 * 10.0 ** -len(f"{value}".split(".")[1]) + 1e-3  # noqa: E731
    frequency_ok = all(abs(ours - theirs) <= digits(theirs) for m, quoted in sp.PAPER_FREQUENCIES_PER_REV.items()
                       for ours, theirs in zip(table.paper_form[table.masses_kg.index(m)], quoted))
    frequencies = Section(
        "swashplate-frequencies", "Swashplate natural frequencies",
        intro=(f"Heave, pitch and roll of the swashplate on its servos; the one unknown inertia parameter (gyration "
               f"ratio {result.params.gyration_ratio:.4f}) identified from the paper's nine values."),
        figures=(FigureRef(str(_save(out, model.plot_frequency_table(result), "swashplate_frequencies.png").relative_to(out)),
                           "paper / paper form / derived gyroscopic form"),),
        tables=(Table("Frequencies [/rev]: paper / this model (paper form)", ("mass [kg]", "mode 1 [/rev]", "mode 2 [/rev]", "mode 3 [/rev]"),
                      tuple((f"{m:g}", *(f"{p:g} / {o:.3f}" for p, o in zip(table.paper[i], table.paper_form[i])))
                            for i, m in enumerate(table.masses_kg))),),
        passed=frequency_ok, criterion="every frequency within the paper's printed precision (+ 0.001/rev)")
    servo = Section(
        "swashplate-servo-loads", "Servo loads from a prescribed pitch-link load (paper Fig. 20)",
        banner=Banner(synthetic="synthetic" in (result.pitch_link_provenance or "").lower(),
                      provenance=result.pitch_link_provenance or "not stated"),
        figures=(FigureRef(str(_save(out, model.plot_servo_loads(result), "swashplate_servo_loads.png").relative_to(out)),
                           "servo loads, massless swashplate, and their 4, 8, 12/rev harmonics vs mass"),))
    return Section("swashplate", "Swashplate-servo model", passed=static_ok and frequency_ok,
                   subsections=(static, frequencies, servo), wall_s=time.perf_counter() - start)
