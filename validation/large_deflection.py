"""Where the moderate-deflection FEM stops agreeing with the geometrically exact beam.

Problem
    The classical FEM keeps the strains and the section rotation to second order in the
    deflection slopes (moderate deflection, docs/fem_formulation.md); the multibody blade is
    geometrically exact. A uniform cantilever under a dead tip force normal to its undeformed axis
    is loaded from small to large deflection (tip deflection 2 % to 60 % of the length). At each
    load the tip deflection w, the axial foreshortening u and the root bending moment of the FEM
    (20 cubic elements, static Newton) are compared with the exact elastica (elliptic integrals)
    and with the multibody beam (20 geometrically exact elements, Exudyn static solver). The root
    moment is read from the curvature (FEM: EI w''; multibody: the element resultant), whose exact
    value is P (L - u).

    The seed paper states that its classical formulation is valid for moderate deflections, tip
    deflections below 15 % R. The table shows where the FEM's error passes 2 %.

Source
    Beam and load parameters as the elastica validation (``validation.elastica``, seed paper
    Figs. 2-3): L = 6.096 m, EI = 3719 N m^2, inextensible and shear-rigid.

Run: ``python -m rotor_exudyn.validation.large_deflection [--json PATH]`` (a few seconds).
"""
from __future__ import annotations

import argparse
import json
import tempfile
from dataclasses import dataclass
from pathlib import Path


from rotor_exudyn.fem import build_model, concentrated_load, sectional_loads, steady_state
from rotor_exudyn.inputs import load_case
from rotor_exudyn.reference.elastica import tip_force_elastica
from rotor_exudyn.validation.elastica import PAPER_CASE, solve_tip_force

LOAD_PARAMETERS = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0)   # P L^2 / EI
FEM_ELEMENTS = 20
LIMIT = 0.02   # the difference whose onset is reported
FEM_RIGIDITY_FACTOR = 1.0e4

CASE_TOML = """[rotor]
name = "elastica cantilever"
blades = 1
radius_m = {length}
omega_rad_s = 0.0
root = "hingeless"

[blade]
properties = "beam.csv"
elements = {elements}
"""


@dataclass(frozen=True)
class DeflectionPoint:
    """One load: tip deflection w/L, foreshortening u/L and root moment of each solution."""

    load_parameter: float
    exact_w_over_L: float
    exact_u_over_L: float
    exact_root_moment_Nm: float
    fem_w_over_L: float
    fem_u_over_L: float
    fem_root_moment_Nm: float
    multibody_w_over_L: float

    @property
    def fem_deflection_error(self) -> float:
        """|w_FEM - w_exact| / w_exact."""
        return abs(self.fem_w_over_L - self.exact_w_over_L) / self.exact_w_over_L

    @property
    def fem_root_moment_error(self) -> float:
        return abs(self.fem_root_moment_Nm - self.exact_root_moment_Nm) / self.exact_root_moment_Nm

    @property
    def multibody_deflection_error(self) -> float:
        return abs(self.multibody_w_over_L - self.exact_w_over_L) / self.exact_w_over_L


def _fem_cantilever(folder: Path):
    length, ei = PAPER_CASE.length_m, PAPER_CASE.bending_stiffness_Nm2
    # EA = 1e4 EI / L^2: axial strain below 2e-4 at the largest load, and Newton's residual stays
    # above its round-off floor (at the multibody beam's 1e6 it does not reach 1e-10).
    rigid = FEM_RIGIDITY_FACTOR * ei / length**2
    row = f"{ei!r},{ei!r},{ei!r},{rigid!r}"
    (folder / "beam.csv").write_text("# uniform elastica beam (validation.elastica parameters)\n"
                                     "r_m,mass_kg_per_m,EI_flap_Nm2,EI_lag_Nm2,GJ_Nm2,EA_N,I_polar_kgm\n"
                                     f"0.0,1.0,{row},0.01\n{length!r},1.0,{row},0.01\n")
    (folder / "beam.toml").write_text(CASE_TOML.format(length=length, elements=FEM_ELEMENTS))
    return build_model(load_case(folder / "beam.toml"))


def study(folder: Path, load_parameters=LOAD_PARAMETERS) -> list[DeflectionPoint]:
    """The module doc's comparison at each load parameter."""
    model = _fem_cantilever(folder)
    length, ei = PAPER_CASE.length_m, PAPER_CASE.bending_stiffness_Nm2
    tip_w, tip_u = model.mesh.node_dof(-1, "w"), model.mesh.node_dof(-1, "u")
    points = []
    for a in load_parameters:
        force = a * ei / length**2
        exact = tip_force_elastica(a)
        steady = steady_state(model, 0.0, concentrated_load(model, length, (0.0, 0.0, force)))
        root_moment = float(sectional_loads(model, steady.q, 0.0).flap_moment_Nm[0])
        points.append(DeflectionPoint(
            load_parameter=a, exact_w_over_L=exact.w_over_L, exact_u_over_L=exact.u_over_L,
            exact_root_moment_Nm=force * length * (1.0 - exact.u_over_L),
            fem_w_over_L=float(steady.q[tip_w] / length), fem_u_over_L=float(-steady.q[tip_u] / length),
            fem_root_moment_Nm=root_moment, multibody_w_over_L=solve_tip_force(PAPER_CASE, a).w_over_L,
        ))
    return points


def onset(points: list[DeflectionPoint], limit: float = LIMIT) -> float | None:
    """Tip deflection w/L (linear interpolation) where the FEM's deflection error first reaches ``limit``."""
    previous = None
    for point in points:
        error = point.fem_deflection_error
        if error >= limit:
            if previous is None:
                return point.exact_w_over_L
            e0, w0 = previous.fem_deflection_error, previous.exact_w_over_L
            return float(w0 + (limit - e0) / (error - e0) * (point.exact_w_over_L - w0))
        previous = point
    return None


def to_json(points: list[DeflectionPoint]) -> dict:
    return {
        "onset_w_over_L": onset(points), "limit": LIMIT,
        "points": [{"load_parameter": p.load_parameter, "exact_w_over_L": p.exact_w_over_L, "fem_w_over_L": p.fem_w_over_L,
                    "multibody_w_over_L": p.multibody_w_over_L, "fem_deflection_error": p.fem_deflection_error,
                    "multibody_deflection_error": p.multibody_deflection_error,
                    "fem_root_moment_error": p.fem_root_moment_error} for p in points],
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--json", type=Path, help="write the table as JSON")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        points = study(Path(folder))
    print(f"{'PL^2/EI':>8s} {'w/L exact':>10s} {'FEM':>8s} {'MB':>8s} {'FEM err %':>10s} {'MB err %':>9s} {'FEM M_root err %':>17s}")
    for p in points:
        print(f"{p.load_parameter:8.2f} {p.exact_w_over_L:10.4f} {p.fem_w_over_L:8.4f} {p.multibody_w_over_L:8.4f} "
              f"{100 * p.fem_deflection_error:10.2f} {100 * p.multibody_deflection_error:9.2f} {100 * p.fem_root_moment_error:17.2f}")
    w = onset(points)
    print(f"the FEM's tip deflection error passes {100 * LIMIT:.0f} % at w/L = {w:.3f}" if w else "the FEM stays within the limit")
    if args.json:
        args.json.write_text(json.dumps(to_json(points), indent=2) + "\n")


if __name__ == "__main__":
    main()
