"""Princeton beam: large flap-lag-torsion deflection of a pitched cantilever under a tip weight.

Problem
    A uniform aluminium strip, clamped at a root pitch angle theta (rotation about the beam axis,
    0 deg = the flexible direction vertical), carries a dead vertical tip load W. The bending
    deflections couple through the pitch and, at large deflection, produce elastic twist. Solved
    statically with Exudyn geometrically exact beam elements.

Outputs, per load and pitch: tip flap (displacement along the flexible principal axis of the root
section), tip lag (along the stiff principal axis), both positive in the sense of the load's
component, and tip twist (rotation of the tip section about its own axis relative to the root,
nose-up positive, after removing the bending rotation).

Sources
    * ``table1``: the seed paper's Table 1 (Dowell and Traybar's beam): L = 20 in, b = 0.5 in,
      h = 0.125 in, E = 10.576e6 psi, G = 4.0383e6 psi, J = 0.2807 b h^3; loads 1-4 lb.
    * ``ansys_reference``: the computed (not measured) ANSYS beam results of Obrezkov et al.,
      Nonlinear Dynamics 2022 (``data/reference/princeton_beam_ansys_reference.csv``): L = 0.508 m,
      12.3777 mm x 3.2024 mm, E = 71.7 GPa, nu = 0.31; 2 lb and 3 lb at load angles
      beta = 0-90 deg, pitch = 90 deg - beta. J from the exact Saint-Venant series for a rectangle.
    * The measured Dowell-Traybar tables (Princeton AMS reports 1194, 1257) are not public and not
      bundled; a user who holds them passes ``--measured FILE.csv`` (format: docs/princeton_measured_format.md)
      and they appear on the same plots.

Acceptance (the foundation issue): within 1 % of the ANSYS reference, relative to its largest
displacement component, for both loads at every angle. The shear correction factor is 5/6; the
beam's self-weight is not included (as in the reference).

Run: ``rotor-exudyn validate princeton --out DIR --json PATH [--measured FILE.csv]``.
"""
from __future__ import annotations

import argparse
import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import exudyn as exu
import exudyn.itemInterface as eii
from matplotlib.figure import Figure

from rotor_exudyn.conventions import DEG, INCH, LBF, PSI
from rotor_exudyn.inputs import Section
from rotor_exudyn.multibody.beam import (
    add_beam,
    clamp_node_to_ground,
    read_node_frames,
    uniform_beam_geometry,
)
from rotor_exudyn.multibody.static import absolute_tolerance_for, solve_static
from rotor_exudyn.plots import figure_and_panels

REFERENCE_TOLERANCE = 0.01   # of the reference's largest tip displacement component
SHEAR_CORRECTION = 5.0 / 6.0
DATA_DIR = Path(__file__).resolve().parent.parent / "data" / "reference"
ANSYS_REFERENCE_CSV = DATA_DIR / "princeton_beam_ansys_reference.csv"
PITCH_ANGLES_DEG = (0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0)


@dataclass(frozen=True)
class RectangularStrip:
    """A homogeneous rectangular cantilever (SI); width b is chordwise (stiff), thickness h flapwise."""

    name: str
    length_m: float
    width_m: float
    thickness_m: float
    youngs_modulus_Pa: float
    shear_modulus_Pa: float
    torsion_constant_m4: float
    density_kg_m3: float

    def section(self, pitch_rad: float) -> Section:
        b, h, E = self.width_m, self.thickness_m, self.youngs_modulus_Pa
        area = b * h
        return Section(
            r_m=0.0, mass_kg_per_m=self.density_kg_m3 * area,
            EI_flap_Nm2=E * b * h**3 / 12.0, EI_lag_Nm2=E * h * b**3 / 12.0,
            GJ_Nm2=self.shear_modulus_Pa * self.torsion_constant_m4, EA_N=E * area,
            twist_rad=pitch_rad, cg_offset_m=0.0, tc_offset_m=0.0,
            I_flap_kgm=0.0, I_lag_kgm=0.0, I_polar_kgm=0.0,
        )

    @property
    def shear_stiffness_N(self) -> tuple[float, float]:
        k_ga = SHEAR_CORRECTION * self.shear_modulus_Pa * self.width_m * self.thickness_m
        return (k_ga, k_ga)


def rectangle_torsion_constant(width_m: float, thickness_m: float, terms: int = 50) -> float:
    """Saint-Venant torsion constant of a b x h rectangle (b >= h), exact series (Timoshenko & Goodier)."""
    b, h = max(width_m, thickness_m), min(width_m, thickness_m)
    n = np.arange(1, 2 * terms, 2, dtype=float)
    series = np.sum(np.tanh(n * np.pi * b / (2.0 * h)) / n**5)
    return b * h**3 / 3.0 * (1.0 - 192.0 / np.pi**5 * (h / b) * series)


TABLE1 = RectangularStrip(
    name="table1",
    length_m=20.0 * INCH,
    width_m=0.5 * INCH,
    thickness_m=0.125 * INCH,
    youngs_modulus_Pa=10.576e6 * PSI,
    shear_modulus_Pa=4.0383e6 * PSI,
    torsion_constant_m4=0.2807 * (0.5 * INCH) * (0.125 * INCH) ** 3,
    density_kg_m3=0.1014 * 0.45359237 / INCH**3,
)

ANSYS_STRIP = RectangularStrip(
    name="ansys_reference",
    length_m=0.508,
    width_m=12.3777e-3,
    thickness_m=3.2024e-3,
    youngs_modulus_Pa=71.7e9,
    shear_modulus_Pa=71.7e9 / (2.0 * 1.31),
    torsion_constant_m4=rectangle_torsion_constant(12.3777e-3, 3.2024e-3),
    density_kg_m3=2700.0,
)

TABLE1_LOADS_N = tuple(w * LBF for w in (1.0, 2.0, 3.0, 4.0))


@dataclass(frozen=True)
class TipDeflection:
    """Tip response of one (configuration, load, pitch) case."""

    configuration: str
    load_N: float
    pitch_deg: float
    tip_flap_m: float
    tip_lag_m: float
    tip_twist_deg: float


@dataclass(frozen=True)
class ReferencePoint:
    """One row of the ANSYS reference (computed by ANSYS, not measured)."""

    load_N: float
    pitch_deg: float
    flap_m: float
    lag_m: float


@dataclass(frozen=True)
class PrincetonResult:
    cases: tuple[TipDeflection, ...]
    reference: tuple[ReferencePoint, ...]
    reference_errors: tuple[float, ...]      # per reference point, of its largest component
    elements: int

    @property
    def passed(self) -> bool:
        return max(self.reference_errors) <= REFERENCE_TOLERANCE


def twist_about_axis(rotation_root: np.ndarray, rotation_tip: np.ndarray) -> float:
    """Rotation of the tip section about its own axis relative to the root [rad].

    The relative rotation R = R_root^T R_tip is split into the minimal (twist-free) rotation that
    carries the root axis onto the tip axis, followed by a rotation about the tip axis.
    """
    relative = rotation_root.T @ rotation_tip
    axis = relative[:, 0]
    e_x = np.array([1.0, 0.0, 0.0])
    v = np.cross(e_x, axis)
    c = float(e_x @ axis)
    skew = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    bend = np.eye(3) + skew + skew @ skew / (1.0 + c)
    twist = bend.T @ relative
    return float(np.arctan2(twist[2, 1], twist[1, 1]))


def solve_case(strip: RectangularStrip, load_N: float, pitch_deg: float, elements: int = 20) -> TipDeflection:
    """Static tip response of the pitched strip under a dead downward tip load."""
    pitch = pitch_deg * DEG
    mbs = exu.SystemContainer().AddSystem()
    section = strip.section(pitch)
    beam = add_beam(mbs, uniform_beam_geometry(strip.length_m, section, elements, strip.shear_stiffness_N))
    clamp_node_to_ground(mbs, beam.nodes[0])
    tip = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=beam.nodes[-1]))
    mbs.AddLoad(eii.LoadForceVector(markerNumber=tip, loadVector=[0.0, 0.0, -load_N]))
    mbs.Assemble()
    solve_static(mbs, load_steps=10, absolute_tolerance=absolute_tolerance_for(section.EA_N))
    frames = read_node_frames(mbs, beam)
    displacement = frames.positions_m[-1] - beam.geometry.node_positions_m[-1]
    root_frame = beam.geometry.node_rotations[0]
    # The load -W z_global has components -W cos(theta) along the root section's z (flap) axis and
    # -W sin(theta) along its y (lag) axis: for 0 <= theta <= 90 deg both point to -z_s and -y_s,
    # so the deflections are reported positive along -z_s and -y_s, in the sense of the load.
    flap = -float(displacement @ root_frame[:, 2])
    lag = -float(displacement @ root_frame[:, 1])
    twist = twist_about_axis(frames.rotations[0], frames.rotations[-1])
    return TipDeflection(strip.name, load_N, pitch_deg, flap, lag, twist / DEG)


def load_ansys_reference(path: Path = ANSYS_REFERENCE_CSV) -> tuple[ReferencePoint, ...]:
    """Read the ANSYS reference: load angle beta -> pitch 90 - beta; |u_y| stiff (lag), u_z flexible (flap)."""
    rows = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    points = []
    for row in csv.DictReader(rows):
        points.append(
            ReferencePoint(
                load_N=float(row["load_N"]),
                pitch_deg=90.0 - float(row["beta_deg"]),
                flap_m=float(row["u_flex_m"]),
                lag_m=float(row["u_stiff_m"]),
            )
        )
    return tuple(points)


def reference_error(computed: TipDeflection, reference: ReferencePoint) -> float:
    """Largest component error over the reference's largest component."""
    scale = max(abs(reference.flap_m), abs(reference.lag_m))
    return max(abs(computed.tip_flap_m - reference.flap_m), abs(computed.tip_lag_m - reference.lag_m)) / scale


def run(elements: int = 20, pitch_angles_deg=PITCH_ANGLES_DEG, table1_loads_N=TABLE1_LOADS_N) -> PrincetonResult:
    """Table-1 beam at 1-4 lb and the ANSYS configuration at its two loads, every pitch angle."""
    table1 = [solve_case(TABLE1, w, p, elements) for w in table1_loads_N for p in pitch_angles_deg]
    reference = load_ansys_reference()
    ansys = [solve_case(ANSYS_STRIP, ref.load_N, ref.pitch_deg, elements) for ref in reference]
    errors = tuple(reference_error(c, r) for c, r in zip(ansys, reference))
    return PrincetonResult(tuple(table1 + ansys), reference, errors, elements)


MEASURED_COLUMNS = ("configuration", "load_N", "pitch_deg", "tip_flap_m", "tip_lag_m", "tip_twist_deg")


def load_measured(path: Path) -> tuple[TipDeflection, ...]:
    """A user's measured Dowell-Traybar data in the documented CSV format (must state provenance)."""
    text = path.read_text().splitlines()
    if not any(line.startswith("# provenance:") for line in text):
        raise ValueError(f"{path}: a '# provenance: ...' comment line is required (measured, and from where)")
    rows = [line for line in text if line and not line.startswith("#")]
    reader = csv.DictReader(rows)
    if tuple(reader.fieldnames or ()) != MEASURED_COLUMNS:
        raise ValueError(f"{path}: header must be {','.join(MEASURED_COLUMNS)}, got {reader.fieldnames}")
    points = []
    for number, row in enumerate(reader, start=1):
        try:
            values = [float(row[c]) for c in MEASURED_COLUMNS[1:]]
        except ValueError as error:
            raise ValueError(f"{path}: data row {number}: {error}") from error
        points.append(TipDeflection(row["configuration"], *values))
    return tuple(points)


def to_json(result: PrincetonResult) -> dict:
    cases = [case.__dict__ for case in result.cases]
    return {
        "cases": cases,
        "reference": {
            "source": "ANSYS beam results, Obrezkov et al., Nonlinear Dynamics 2022 (computed, not measured)",
            "max_error_of_largest_component": max(result.reference_errors),
            "points": [
                {**ref.__dict__, "error_of_largest_component": err} for ref, err in zip(result.reference, result.reference_errors)
            ],
        },
        "measured_data": "not bundled (Dowell-Traybar tables are not public); pass --measured FILE.csv",
        "elements": result.elements,
        "passed": result.passed,
    }


def plot_table1(result: PrincetonResult, measured: tuple[TipDeflection, ...] = (), axes=None) -> Figure:
    """Fig. 5-like: flap w/L, lag v/L and twist vs pitch for each Table-1 load (three axes)."""
    fig, axes = figure_and_panels(axes, 3, (14, 4.8))
    fields = (("tip_flap_m", "flap w/L [-]", True), ("tip_lag_m", "lag v/L [-]", True), ("tip_twist_deg", "tip twist [deg]", False))
    table1 = [c for c in result.cases if c.configuration == "table1"]
    loads = sorted({c.load_N for c in table1})
    for ax, (field, label, normalise) in zip(axes, fields):
        for i, w in enumerate(loads):
            pts = [c for c in table1 if c.load_N == w]
            scale = TABLE1.length_m if normalise else 1.0
            ax.plot([c.pitch_deg for c in pts], [getattr(c, field) / scale for c in pts], "-o", ms=3, color=f"C{i}",
                    label=f"Exudyn, W = {w / LBF:.0f} lb")
            meas = [m for m in measured if m.configuration == "table1" and abs(m.load_N - w) < 1e-3 * w]
            if meas:
                ax.plot([m.pitch_deg for m in meas], [getattr(m, field) / scale for m in meas], "s", mfc="none",
                        color=f"C{i}", label=f"user data file, W = {w / LBF:.0f} lb")
        ax.set_xlabel("root pitch angle theta [deg]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=4, fontsize=7)
    fig.suptitle("Princeton beam (paper Table 1), Exudyn. Measured Dowell-Traybar data not bundled"
                 + (" (user-supplied data file shown, see its provenance line)" if measured else ""))
    return fig


def plot_ansys(result: PrincetonResult, axes=None) -> Figure:
    """Tip flap and lag against the ANSYS reference vs pitch (two axes)."""
    fig, axes = figure_and_panels(axes, 2, (10, 4.8))
    ansys = [c for c in result.cases if c.configuration == "ansys_reference"]
    for ax, field, ref_field, label in ((axes[0], "tip_flap_m", "flap_m", "tip flap (flexible axis) [m]"),
                                        (axes[1], "tip_lag_m", "lag_m", "tip lag (stiff axis) [m]")):
        for i, w in enumerate(sorted({r.load_N for r in result.reference})):
            ref = [r for r in result.reference if r.load_N == w]
            com = [c for c in ansys if c.load_N == w]
            ax.plot([r.pitch_deg for r in ref], [getattr(r, ref_field) for r in ref], "k" + "xs"[i % 2], mfc="none",
                    label=f"ANSYS (computed reference), {w:.3f} N")
            ax.plot([c.pitch_deg for c in com], [getattr(c, field) for c in com], "-", color=f"C{i}", label=f"Exudyn, {w:.3f} N")
        ax.set_xlabel("root pitch angle theta = 90 - beta [deg]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"Princeton-beam configuration vs ANSYS reference (computed, not measured); max error "
                 f"{100 * max(result.reference_errors):.2f} % of largest component")
    return fig


def plot(result: PrincetonResult, out_dir: Path, measured: tuple[TipDeflection, ...] = ()) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / "princeton_table1.png", out_dir / "princeton_ansys.png"]
    plot_table1(result, measured).savefig(paths[0], dpi=120)
    plot_ansys(result).savefig(paths[1], dpi=120)
    return paths


def report(result: PrincetonResult) -> None:
    print(f"Princeton beam, {result.elements} elements")
    print(f"{'config':>16} {'load[N]':>8} {'pitch':>6} {'flap[m]':>10} {'lag[m]':>10} {'twist[deg]':>10}")
    for c in result.cases:
        print(f"{c.configuration:>16} {c.load_N:8.3f} {c.pitch_deg:6.1f} {c.tip_flap_m:10.5f} {c.tip_lag_m:10.5f} {c.tip_twist_deg:10.4f}")
    print("vs ANSYS reference (computed, not measured):")
    for ref, err in zip(result.reference, result.reference_errors):
        print(f"  {ref.load_N:7.3f} N pitch {ref.pitch_deg:5.1f}: ref flap {ref.flap_m:.5f} lag {ref.lag_m:.5f} -> error {100 * err:.3f} %")
    print(f"max error {100 * max(result.reference_errors):.3f} % of the largest component (tolerance 1 %):",
          "PASSED" if result.passed else "FAILED")
    print("Measured Dowell-Traybar data: not bundled (not public); pass --measured FILE.csv to overlay them.")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/validation"), help="folder for plots")
    parser.add_argument("--json", type=Path, help="write the results as JSON to this file")
    parser.add_argument("--elements", type=int, default=20)
    parser.add_argument("--measured", type=Path, help="measured tip deflections in the documented CSV format")
    args = parser.parse_args(argv)
    measured = load_measured(args.measured) if args.measured else ()
    result = run(args.elements)
    report(result)
    plot(result, args.out, measured)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(to_json(result), indent=2))
    return 0 if result.passed else 1


if __name__ == "__main__":
    raise SystemExit(main())
