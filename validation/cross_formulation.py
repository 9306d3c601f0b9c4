"""The three structural formulations on one test blade, and the mesh convergence of the multibody blade.

Problem
    A uniform articulated blade (8 m, coincident flap and lag hinges at 0.4 m, elastomeric-bearing
    springs, root torsion spring of a pitch link on a 0.1756 m horn) under analytic airloads with
    0-5/rev content, trimmed to the same root pitch (10 deg collective, 2 / -5 deg cyclic) by the
    multibody model (pitch-link base heights), the full FEM and the modal FEM (control angles at
    the base of the root spring), with the same span damping (4 % flap, 5 % lag) and 1 % structural
    damping at 5/rev. No lag-damper force: the damper geometry is an intended difference of the
    formulations (the FEM applies it at the undeformed geometry), compared on the UH-60A instead.

    Reference: the full FEM with 20 cubic elements (its frequencies converge as h^4; 10 and 20
    elements differ by less than 0.2 % in every load here). The multibody blade (linear, geometrically
    exact elements, lumped loads and masses) is run with 10, 20 and 40 elements, the modal FEM with
    6, 10 and 16 modes (plus the static correction of the control input).

Source
    The blade and its airloads are made up for the check (module constants); the comparison is
    formulation against formulation, and the multibody mesh against itself.

Run: ``python -m rotor_exudyn.validation.cross_formulation [--json PATH]`` (a few minutes: the full
FEM dominates).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from rotor_exudyn.analysis.comparison import group_differences
from rotor_exudyn.fem.formulation import FemFormulation, FemInputs, FemSolverSettings
from rotor_exudyn.flight import FlightSettings, TrimTarget, solve_flight
from rotor_exudyn.inputs import RotorCase, load_case
from rotor_exudyn.inputs.damping import DampingSpec
from rotor_exudyn.multibody.formulation import MultibodyFormulation
from rotor_exudyn.multibody.loads import BladeInputs, PitchLinkControl
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor

RADIUS_M = 8.0
HINGE_M = 0.4
TARGET = TrimTarget(*np.radians([10.0, 2.0, -5.0]))
DAMPING = DampingSpec(flap_ratio=0.04, lag_ratio=0.05, structural_ratio=0.01, structural_frequency_per_rev=5.0)
STATIONS = (0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
# 180 steps per revolution: the 5/rev period has 36 steps, where the integrators' period errors are
# about (omega h)^2 / 12 = 0.25 %.
SETTINGS = FlightSettings(steps_per_rev=180, max_revolutions=40, progress=False, stations_r_over_R=STATIONS)

BLADE_TOML = """# Uniform articulated test blade (made-up values of the order of a medium-helicopter blade).
[rotor]
name = "uniform articulated test blade"
blades = 1
radius_m = 8.0
omega_rad_s = 27.0
root = "articulated"
hinge_offset_m = 0.4

[blade]
properties = "blade.csv"
elements = {elements}

[root]
flap_spring_Nm_per_rad = 8000.0
lag_spring_Nm_per_rad = 6600.0
control_stiffness_Nm_per_rad = 84673.0
pitch_horn_arm_m = 0.1756
pitch_horn_radius_m = 0.4
"""
# The stiffnesses keep the elastic modes below 6.5/rev at least 0.2/rev from an integer harmonic
# (2.79, 4.53, 5.45/rev at 10 deg collective; the second lag mode at 7.09/rev): near-resonant
# harmonics would make the comparison a test of how each formulation places one frequency (with
# the lag mode at 6.00/rev, the 6/rev chord moment that the cyclic pitch excites was the largest
# harmonic, and 10 % apart between the multibody meshes).
BLADE_CSV = """# Uniform articulated test blade (made-up values), SI units as in the column names.
r_m,mass_kg_per_m,EI_flap_Nm2,EI_lag_Nm2,GJ_Nm2,EA_N,I_polar_kgm,I_flap_kgm,I_lag_kgm,twist_deg
0.4,10.0,1.1e5,4.5e6,6.0e4,3.0e8,0.15,0.005,0.145,0.0
8.0,10.0,1.1e5,4.5e6,6.0e4,3.0e8,0.15,0.005,0.145,-10.0
"""


class HarmonicAirloads:
    """Analytic airloads (section frame, about the elastic axis) with 0-5/rev content: lift growing
    with r, a chord force and a nose-down moment, each with its own harmonic shape."""

    def __init__(self, scale: float = 1.0):
        self.scale = scale

    def at_points(self, r_m, qc_offset_m):
        span = np.clip((np.asarray(r_m, dtype=float) - HINGE_M) / (RADIUS_M - HINGE_M), 0.0, 1.0)
        scale = self.scale

        def loads(psi):
            lift = 1.0 + 0.3 * np.cos(psi) - 0.2 * np.sin(2 * psi) + 0.12 * np.cos(3 * psi + 0.4) + 0.08 * np.sin(4 * psi) + 0.06 * np.cos(5 * psi)
            chord = 1.0 + 0.5 * np.sin(psi) + 0.2 * np.cos(2 * psi) + 0.1 * np.sin(3 * psi)
            moment = -1.0 + 0.4 * np.cos(2 * psi) + 0.3 * np.sin(3 * psi) + 0.2 * np.cos(4 * psi) + 0.15 * np.sin(5 * psi)
            return scale * np.vstack([-40.0 * chord * span, 600.0 * lift * span, 20.0 * moment * span])

        return loads


def uniform_test_blade(folder: Path, elements: int = 10) -> RotorCase:
    """Write the test blade into ``folder`` and load it."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "blade.csv").write_text(BLADE_CSV)
    (folder / "blade.toml").write_text(BLADE_TOML.format(elements=elements))
    return load_case(folder / "blade.toml")


def with_elements(case: RotorCase, elements: int) -> RotorCase:
    return dataclasses.replace(case, blade=dataclasses.replace(case.blade, elements=elements))


def formulation(name: str, case: RotorCase, airloads, settings: FlightSettings = SETTINGS, modes: int = 10):
    """The named formulation ("multibody", "fem", "modal") of ``case`` under ``airloads``."""
    if name == "multibody":
        model = build_rotor(case, MultibodyOptions(damping=DAMPING))
        return MultibodyFormulation(model, BladeInputs(PitchLinkControl(), airloads=airloads), settings)
    solver = FemSolverSettings(modes=modes if name == "modal" else None)
    return FemFormulation(case, FemInputs(airloads=airloads), DAMPING, settings, solver)


def solve(name: str, case: RotorCase, airloads, settings: FlightSettings = SETTINGS, modes: int = 10):
    """The trimmed periodic solution (``FlightSolution``) and its wall time [s]."""
    start = time.perf_counter()
    solution = solve_flight(formulation(name, case, airloads, settings, modes), TARGET, settings)
    return solution, time.perf_counter() - start


def study(folder: Path) -> dict:
    """Every run of the module doc, and each one's differences from the 20-element full FEM."""
    case = uniform_test_blade(folder)
    airloads = HarmonicAirloads()
    runs = {"fem 20 elements": solve("fem", with_elements(case, 20), airloads)}
    runs["fem 10 elements"] = solve("fem", with_elements(case, 10), airloads)
    for elements in (10, 20, 40):
        runs[f"multibody {elements} elements"] = solve("multibody", with_elements(case, elements), airloads)
    for modes in (6, 10, 16):
        runs[f"modal {modes} modes"] = solve("modal", with_elements(case, 20), airloads, modes=modes)
    loads = {name: solution.loads[0] for name, (solution, _) in runs.items()}
    reference = loads["fem 20 elements"]
    return {
        "reference": "fem 20 elements",
        "runs": {name: {"converged": s.converged, "revolutions": s.revolutions, "wall_s": wall, "s_per_rev": wall / s.revolutions}
                 for name, (s, wall) in runs.items()},
        "largest_differences": {name: group_differences(result, reference) for name, result in loads.items()
                                if name != "fem 20 elements"},
    }


def print_study(result: dict) -> None:
    print(f"largest difference over stations 0.2-0.9 R from the {result['reference']}, % of the load's largest peak to peak")
    print(f"{'run':22s} {'load':16s} {'p-p':>6s} " + " ".join(f"{n}/rev".rjust(6) for n in range(1, 6)) + "   s/rev  revs")
    for name, quantities in result["largest_differences"].items():
        run = result["runs"][name]
        for quantity, values in quantities.items():
            cells = " ".join(f"{100 * v:6.2f}" for v in values["harmonics"])
            print(f"{name:22s} {quantity:16s} {100 * values['peak_to_peak']:6.2f} {cells}   {run['s_per_rev']:5.2f}  {run['revolutions']:3d}")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--json", type=Path, help="write the result as JSON")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        result = study(Path(folder))
    print_study(result)
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
