"""Elastica: large-deflection cantilever under a tip moment and under a dead tip force.

Problem
    A uniform, inextensible cantilever of length L and bending stiffness EI, clamped at x = 0 and
    loaded at its tip, modelled with Exudyn geometrically exact beam elements
    (``rotor_exudyn.multibody.beam``) and solved statically.

    * Tip moment M: the exact deformed line is a circle of radius EI / M. Reported: the largest
      distance of the nodes from that circle and the tip position error.
    * Tip force P (dead load, normal to the undeformed beam) at load parameters PL^2/EI = 0-10:
      tip deflection w/L, axial foreshortening u/L and tip rotation against the exact elastica
      (elliptic integrals, ``rotor_exudyn.reference.elastica``) and linear theory.

Source
    The seed paper (UH-60A multibody and swashplate), "Elastica with Tip Moment and Tip Force",
    Figs. 2-3: L = 20 ft, EI = 9000 lb ft^2, M = 2500 ft lb (rho = 3.6 ft), 20 elements.

Parameters (SI inside)
    L = 6.096 m, EI = 3719.0 N m^2, M = 3389.5 N m. EA and k G A are 1e6 EI / L^2 so that the beam
    is inextensible and shear-rigid to better than 1e-5 of L at PL^2/EI = 10.

Acceptance (the foundation issue): every tip-force value within 0.5 % of the exact solution
(displacements relative to L, rotation relative to its exact value) and the tip-moment circle
within 0.1 % of L, with 20 elements.

Run: ``rotor-exudyn validate elastica --out DIR --json PATH`` or ``python -m rotor_exudyn.validation.elastica``.
"""
from __future__ import annotations

import argparse
import json
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import exudyn as exu
import exudyn.itemInterface as eii
from matplotlib.figure import Figure

from rotor_exudyn.conventions import FT, FT_LBF, LBF_FT2
from rotor_exudyn.inputs import Section
from rotor_exudyn.multibody.beam import (
    add_beam,
    clamp_node_to_ground,
    read_node_frames,
    uniform_beam_geometry,
)
from rotor_exudyn.multibody.static import absolute_tolerance_for, solve_static
from rotor_exudyn.plots import figure_and_panels
from rotor_exudyn.reference.elastica import (
    TipForceElastica,
    tip_force_elastica,
    tip_force_linear,
    tip_moment_circle,
)

DISPLACEMENT_TOLERANCE = 0.005   # of L, tip-force acceptance
ROTATION_TOLERANCE = 0.005       # relative to the exact tip rotation
CIRCLE_TOLERANCE = 0.001         # of L, tip-moment acceptance
RIGIDITY_FACTOR = 1.0e6          # EA = k G A = RIGIDITY_FACTOR * EI / L^2


@dataclass(frozen=True)
class ElasticaCase:
    """Beam and loads of the elastica study (SI)."""

    length_m: float
    bending_stiffness_Nm2: float
    tip_moment_Nm: float
    load_parameters: tuple[float, ...]
    elements: int


PAPER_CASE = ElasticaCase(
    length_m=20.0 * FT,
    bending_stiffness_Nm2=9000.0 * LBF_FT2,
    tip_moment_Nm=2500.0 * FT_LBF,
    load_parameters=(0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0),
    elements=20,
)


@dataclass(frozen=True)
class TipForcePoint:
    """Computed, exact and linear tip response at one load parameter."""

    computed: TipForceElastica
    exact: TipForceElastica
    linear: TipForceElastica

    @property
    def displacement_error(self) -> float:
        """Largest of |w - w_exact| / L and |u - u_exact| / L."""
        return max(abs(self.computed.w_over_L - self.exact.w_over_L), abs(self.computed.u_over_L - self.exact.u_over_L))

    @property
    def rotation_error(self) -> float:
        """|theta - theta_exact| / theta_exact (0 at zero load)."""
        if self.exact.tip_rotation_rad == 0.0:
            return abs(self.computed.tip_rotation_rad)
        return abs(self.computed.tip_rotation_rad - self.exact.tip_rotation_rad) / self.exact.tip_rotation_rad


@dataclass(frozen=True)
class TipMomentResult:
    """Tip-moment case: node positions (n+1, 3) [m] against the exact circle of ``radius_m``."""

    radius_m: float
    node_positions_m: np.ndarray
    max_node_distance_from_circle_m: float
    tip_position_error_m: float


@dataclass(frozen=True)
class ElasticaResult:
    case: ElasticaCase
    tip_force: tuple[TipForcePoint, ...]
    tip_moment: TipMomentResult

    @property
    def passed(self) -> bool:
        force_ok = all(
            p.displacement_error <= DISPLACEMENT_TOLERANCE and p.rotation_error <= ROTATION_TOLERANCE
            for p in self.tip_force
        )
        return force_ok and self.tip_moment.max_node_distance_from_circle_m <= CIRCLE_TOLERANCE * self.case.length_m


def _elastica_section(case: ElasticaCase) -> tuple[Section, tuple[float, float]]:
    rigid = RIGIDITY_FACTOR * case.bending_stiffness_Nm2 / case.length_m**2
    section = Section(
        r_m=0.0, mass_kg_per_m=1.0, EI_flap_Nm2=case.bending_stiffness_Nm2, EI_lag_Nm2=case.bending_stiffness_Nm2,
        GJ_Nm2=case.bending_stiffness_Nm2, EA_N=rigid, twist_rad=0.0, cg_offset_m=0.0, tc_offset_m=0.0,
        I_flap_kgm=0.0, I_lag_kgm=0.0, I_polar_kgm=0.0,
    )
    return section, (rigid, rigid)


def _cantilever(case: ElasticaCase):
    """A clamped uniform beam along +x; returns (mbs, beam handles)."""
    section, shear = _elastica_section(case)
    mbs = exu.SystemContainer().AddSystem()
    beam = add_beam(mbs, uniform_beam_geometry(case.length_m, section, case.elements, shear))
    clamp_node_to_ground(mbs, beam.nodes[0])
    return mbs, beam


def solve_tip_force(case: ElasticaCase, load_parameter: float) -> TipForceElastica:
    """Exudyn tip response under a dead +z tip force P = a EI / L^2."""
    if load_parameter == 0.0:
        return TipForceElastica(0.0, 0.0, 0.0, 0.0)
    mbs, beam = _cantilever(case)
    force = load_parameter * case.bending_stiffness_Nm2 / case.length_m**2
    tip = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=beam.nodes[-1]))
    mbs.AddLoad(eii.LoadForceVector(markerNumber=tip, loadVector=[0.0, 0.0, force]))
    mbs.Assemble()
    tolerance = absolute_tolerance_for(beam.geometry.element_sections[0].EA_N)
    solve_static(mbs, load_steps=max(5, int(np.ceil(4 * load_parameter))), absolute_tolerance=tolerance)
    frames = read_node_frames(mbs, beam)
    tip_position = frames.positions_m[-1]
    axis = frames.rotations[-1][:, 0]
    return TipForceElastica(
        load_parameter=load_parameter,
        w_over_L=float(tip_position[2] / case.length_m),
        u_over_L=float(1.0 - tip_position[0] / case.length_m),
        tip_rotation_rad=float(np.arctan2(axis[2], axis[0])),
    )


def solve_tip_moment(case: ElasticaCase) -> TipMomentResult:
    """Exudyn deformed line under a tip moment bending the beam towards +z (about -y)."""
    mbs, beam = _cantilever(case)
    tip = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=beam.nodes[-1]))
    mbs.AddLoad(eii.LoadTorqueVector(markerNumber=tip, loadVector=[0.0, -case.tip_moment_Nm, 0.0]))
    mbs.Assemble()
    solve_static(mbs, load_steps=10, absolute_tolerance=absolute_tolerance_for(beam.geometry.element_sections[0].EA_N))
    positions = read_node_frames(mbs, beam).positions_m
    radius = case.bending_stiffness_Nm2 / case.tip_moment_Nm
    centre = np.array([0.0, 0.0, radius])
    distance = np.abs(np.linalg.norm(positions - centre, axis=1) - radius)
    exact_tip = tip_moment_circle(case.length_m, case.bending_stiffness_Nm2, case.tip_moment_Nm, [case.length_m])[0]
    return TipMomentResult(radius, positions, float(distance.max()), float(np.linalg.norm(positions[-1] - exact_tip)))


def run(case: ElasticaCase = PAPER_CASE) -> ElasticaResult:
    """Both elastica cases at ``case.elements`` elements."""
    points = tuple(
        TipForcePoint(solve_tip_force(case, a), tip_force_elastica(a), tip_force_linear(a)) for a in case.load_parameters
    )
    return ElasticaResult(case, points, solve_tip_moment(case))


@dataclass(frozen=True)
class ConvergenceRow:
    elements: int
    max_displacement_error: float    # of L, over all load parameters
    max_rotation_error: float        # relative
    circle_error: float              # max node distance from the circle, of L


def convergence(case: ElasticaCase = PAPER_CASE, element_counts=(10, 20, 40)) -> tuple[ConvergenceRow, ...]:
    """Largest errors against the exact solutions for several meshes."""
    rows = []
    for n in element_counts:
        result = run(replace(case, elements=n))
        rows.append(
            ConvergenceRow(
                elements=n,
                max_displacement_error=max(p.displacement_error for p in result.tip_force),
                max_rotation_error=max(p.rotation_error for p in result.tip_force),
                circle_error=result.tip_moment.max_node_distance_from_circle_m / case.length_m,
            )
        )
    return tuple(rows)


def to_json(result: ElasticaResult, rows: tuple[ConvergenceRow, ...] = ()) -> dict:
    """The CLI's JSON: the project's computed values in SI, plus errors and convergence."""
    data = {
        "tip_force": [
            {
                "load_parameter": p.computed.load_parameter,
                "w_over_L": p.computed.w_over_L,
                "u_over_L": p.computed.u_over_L,
                "tip_rotation_rad": p.computed.tip_rotation_rad,
                "exact": {"w_over_L": p.exact.w_over_L, "u_over_L": p.exact.u_over_L, "tip_rotation_rad": p.exact.tip_rotation_rad},
                "displacement_error_over_L": p.displacement_error,
                "rotation_error_relative": p.rotation_error,
            }
            for p in result.tip_force
        ],
        "tip_moment": {
            "radius_m": result.tip_moment.radius_m,
            "max_node_distance_from_circle_m": result.tip_moment.max_node_distance_from_circle_m,
            "tip_position_error_m": result.tip_moment.tip_position_error_m,
        },
        "elements": result.case.elements,
        "length_m": result.case.length_m,
        "passed": result.passed,
    }
    if rows:
        data["convergence"] = [row.__dict__ for row in rows]
    return data


def plot_elastica(result: ElasticaResult, axes=None) -> Figure:
    """The paper's Fig. 3 cases: the deformed line under the tip moment, and the tip response vs
    PL^2/EI. ``axes``: four axes to draw on (a 2 x 2 array or a list)."""
    fig, axes = figure_and_panels(axes, 4, (10, 8), 2, 2)
    case = result.case
    ax = axes[0]
    s = np.linspace(0.0, case.length_m, 400)
    circle = tip_moment_circle(case.length_m, case.bending_stiffness_Nm2, case.tip_moment_Nm, s)
    ax.plot(circle[:, 0], circle[:, 2], "k-", label="exact: circle of radius EI/M")
    pos = result.tip_moment.node_positions_m
    ax.plot(pos[:, 0], pos[:, 2], "o", mfc="none", color="C0", label=f"Exudyn, {case.elements} elements")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(f"(a) tip moment M = {case.tip_moment_Nm:.0f} N m, rho = {result.tip_moment.radius_m:.4f} m")
    ax.legend(fontsize=8)

    a_fine = np.linspace(0.0, max(case.load_parameters), 101)
    exact = [tip_force_elastica(a) for a in a_fine]
    a_pts = [p.computed.load_parameter for p in result.tip_force]
    panels = [
        (axes[1], "tip_rotation_rad", "tip rotation theta_b [rad]", "(b) tip rotation"),
        (axes[2], "w_over_L", "tip deflection w/L [-]", "(c) vertical tip deflection"),
        (axes[3], "u_over_L", "axial foreshortening u/L [-]", "(d) axial foreshortening"),
    ]
    for ax, field, label, title in panels:
        ax.plot(a_fine, [getattr(e, field) for e in exact], "k-", label="exact elastica (elliptic integrals)")
        ax.plot(a_fine, [getattr(tip_force_linear(a), field) for a in a_fine], "k--", lw=0.8, label="linear theory")
        ax.plot(a_pts, [getattr(p.computed, field) for p in result.tip_force], "o", mfc="none", color="C0", label="Exudyn")
        ax.set_xlabel("load parameter P L^2 / EI [-]")
        ax.set_ylabel(label)
        ax.set_title(title)
        ax.set_ylim(bottom=0.0, top=max(getattr(e, field) for e in exact) * 1.15 if field != "u_over_L" else 0.7)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Elastica: Exudyn geometrically exact beam vs exact solutions (paper Fig. 3 cases)")
    return fig


def plot(result: ElasticaResult, out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "elastica.png"
    plot_elastica(result).savefig(path, dpi=120)
    return [path]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/validation"), help="folder for plots")
    parser.add_argument("--json", type=Path, help="write the results as JSON to this file")
    parser.add_argument("--elements", type=int, default=PAPER_CASE.elements)
    parser.add_argument("--no-convergence", action="store_true", help="skip the 10/20/40-element study")
    args = parser.parse_args(argv)
    case = replace(PAPER_CASE, elements=args.elements)
    result = run(case)
    rows = () if args.no_convergence else convergence(case)
    report(result, rows)
    plot(result, args.out)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(to_json(result, rows), indent=2))
    return 0 if result.passed else 1


def report(result: ElasticaResult, rows: tuple[ConvergenceRow, ...] = ()) -> None:
    """Print the comparison tables."""
    print(f"Elastica, {result.case.elements} elements, L = {result.case.length_m:.4f} m")
    print(f"{'PL^2/EI':>8} {'w/L':>9} {'exact':>9} {'u/L':>9} {'exact':>9} {'theta[rad]':>10} {'exact':>9} {'err/L':>9} {'err_rot':>9}")
    for p in result.tip_force:
        c, e = p.computed, p.exact
        print(
            f"{c.load_parameter:8.2f} {c.w_over_L:9.5f} {e.w_over_L:9.5f} {c.u_over_L:9.5f} {e.u_over_L:9.5f} "
            f"{c.tip_rotation_rad:10.5f} {e.tip_rotation_rad:9.5f} {p.displacement_error:9.2e} {p.rotation_error:9.2e}"
        )
    tm = result.tip_moment
    print(
        f"tip moment: radius {tm.radius_m:.5f} m, max node distance from circle {tm.max_node_distance_from_circle_m:.3e} m, "
        f"tip position error {tm.tip_position_error_m:.3e} m"
    )
    for row in rows:
        print(
            f"  {row.elements:3d} elements: max displacement error {row.max_displacement_error:.2e} L, "
            f"max rotation error {row.max_rotation_error:.2e}, circle error {row.circle_error:.2e} L"
        )
    print("PASSED" if result.passed else "FAILED", "(tolerances: 0.5 % of L / of rotation, circle 0.1 % of L)")


if __name__ == "__main__":
    raise SystemExit(main())
