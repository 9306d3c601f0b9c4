"""Periodic solution of the multibody blade: revolutions, wall time and error against a long
reference march, and the cost of a revolution; prints, never asserts.

1. The rotating-cantilever bench case (synthetic numbers): 20 elements from 0.38 to 8.18 m,
   hingeless, 27 rad/s, EI_flap 2e5 and EI_lag 3.5e6 N m^2, GJ 1.6e5 N m^2, EA 1e9 N, 13.9 kg/m,
   section inertias 0.14 (polar), 0.005 (flap), 0.135 (lag) kg m; 1 deg steps, no loads, 10
   revolutions, the whole process timed from a fresh interpreter (start-up included). Target 1.5 s.
   Beside it, as a yardstick, the least Exudyn model of the same cantilever: the same elements,
   hub and solver settings, with the beam's own distributed mass and no element dampers, sensors,
   loads or user functions. Median of 3 runs each, taken in turn.
2. The UH-60A blade under the counter-8534 airloads and damper force: s/rev over 7 revolutions
   at fixed controls and settling damping (median of 7). Target 0.25 s/rev.
3. Each flight (8534, 9017), the march and Newton-Picard (revolutions, wall time) against a
   reference march at periodicity tolerance 1e-6 (at most 200 revolutions) trimmed to 1e-3 deg,
   at the spectral radius both integrate with (0.8):
   the largest peak-to-peak difference of every output, % of its group's largest peak to peak,
   and the largest harmonic (0-10) difference, of the group scale. Targets: at most 10
   revolutions, 0.1 % and 1e-3.

    .venv/bin/python bench/bench_periodic.py [--skip-reference]
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data" / "uh60a"

CANTILEVER = """
import tempfile, time
from pathlib import Path
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.formulation import MultibodyFormulation
from rotor_exudyn.multibody.loads import BladeInputs, PitchLinkControl
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor
from rotor_exudyn.validation.uniform_blade import uniform_case
with tempfile.TemporaryDirectory() as folder:
    case = load_case(uniform_case(Path(folder), r0=0.38, length=7.8, mass=13.9, ei_flap=2e5, ei_lag=3.5e6, gj=1.6e5,
                                  ea=1e9, i_flap=0.005, i_lag=0.135, i_polar=0.14, omega=27.0, root="hingeless", elements=20))
model = build_rotor(case, MultibodyOptions(), blades=1)
formulation = MultibodyFormulation(model, BladeInputs(PitchLinkControl()), FlightSettings(progress=False))
start = time.perf_counter()
for _ in range(10):
    formulation.advance_revolution([0.0, 0.0, 0.0], None)
print(f"{time.perf_counter() - start:.3f} {formulation.newton_iterations_per_step:.2f}")
"""

# The same cantilever written directly in Exudyn, nothing but what the physics needs: what Exudyn's
# element and solver cost on this machine, below which no model built on them can go.
LEAST_EXUDYN_CANTILEVER = """
import time
import numpy as np
import exudyn as exu
import exudyn.itemInterface as eii
omega, elements, r0, length = 27.0, 20, 0.38, 7.8
sc = exu.SystemContainer()
mbs = sc.AddSystem()
ground = mbs.AddObject(eii.ObjectGround())
hub = mbs.AddNode(eii.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6, initialVelocities=[0.0] * 5 + [omega]))
hub_body = mbs.AddObject(eii.ObjectRigidBody(nodeNumber=hub, mass=100.0, inertia=[20.0, 20.0, 40.0, 0.0, 0.0, 0.0]))
mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground)),
                                                    mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=hub_body))],
                                     constrainedAxes=[1, 1, 1, 1, 1, 0]))
fixed = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(eii.NodePointGround()), coordinate=0))
spin = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=hub, coordinate=5))
mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[fixed, spin], offset=omega, velocityLevel=True))
section = exu.BeamSection()
ea = 1e9
section.stiffnessMatrix = np.diag([ea, 5 / 12 * ea / 1.3, 5 / 12 * ea / 1.3, 1.6e5, 2e5, 3.5e6])
section.massPerLength = 13.9
section.inertia = np.diag([0.14, 0.005, 0.135])
quaternion_rate = [0.0, 0.0, 0.0, 0.5 * omega]   # d/dt of the identity quaternion turning at omega about z
nodes = [mbs.AddNode(eii.NodeRigidBodyEP(referenceCoordinates=[r, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
                                         initialVelocities=[0.0, omega * r, 0.0] + quaternion_rate))
         for r in r0 + np.arange(elements + 1) * length / elements]
for left, right in zip(nodes[:-1], nodes[1:]):
    mbs.AddObject(eii.ObjectBeamGeometricallyExact(nodeNumbers=[left, right], length=length / elements, sectionData=section))
mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=hub_body, localPosition=[r0, 0.0, 0.0])),
                                                    mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=nodes[0]))],
                                     constrainedAxes=[1] * 6))
mbs.Assemble()
settings = exu.SimulationSettings()
integration = settings.timeIntegration
integration.numberOfSteps, integration.endTime = 3600, 10 * 2 * np.pi / omega
integration.generalizedAlpha.spectralRadius = 0.8
integration.newton.relativeTolerance = 1e-5
integration.newton.modifiedNewtonJacUpdatePerStep = True
integration.adaptiveStep = False
integration.verboseMode = 0
settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
settings.solution.file.write = False
solver = exu.MainSolverImplicitSecondOrder()
start = time.perf_counter()
solver.SolveSystem(mbs, settings)
print(f"{time.perf_counter() - start:.3f} {solver.it.newtonStepsCount / 3600:.2f}")
"""


def whole_process(script: str) -> tuple[float, float, str]:
    """(whole process s, the script's own marching s, Newton iterations per step) of one fresh run."""
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout.split()
    return time.perf_counter() - start, float(out[0]), out[1]


def cantilever(runs: int = 3) -> None:
    ours, least = [], []
    for _ in range(runs):   # in turn, so that the machine's drifting speed moves both alike
        ours.append(whole_process(CANTILEVER))
        least.append(whole_process(LEAST_EXUDYN_CANTILEVER))
    for label, rows in (("cantilever, 10 revolutions", ours), ("the least Exudyn model of it", least)):
        whole, marching = np.median([r[0] for r in rows]), np.median([r[1] for r in rows])
        print(f"{label}: {whole:.2f} s whole process, median of {runs} ({min(r[0] for r in rows):.2f}-"
              f"{max(r[0] for r in rows):.2f}; {marching:.2f} s marching, {rows[0][2]} Newton iterations per step)"
              "   target 1.5 s")


def uh60a_seconds_per_revolution() -> None:
    from bench_fem_flight import seconds_per_revolution   # the same timing as the FEM's, on the multibody blade

    median, fastest, slowest, iterations = seconds_per_revolution("multibody")
    print(f"UH-60A blade, 8534 airloads: {median:.3f} s/rev median of 7 ({fastest:.3f}-{slowest:.3f}; "
          f"{iterations:.2f} Newton iterations per step)   target 0.25")


def errors(loads, reference) -> tuple[float, float]:
    """(largest peak-to-peak difference / group's largest peak to peak, largest harmonic 0-10
    difference / group scale) over every monitored output."""
    from rotor_exudyn.flight.periodicity import ZERO_SCALE, complex_harmonics

    groups = reference.signal_groups()
    ours, theirs = loads.monitored(), reference.monitored()
    pp_ours, pp_theirs = np.ptp(ours, axis=1), np.ptp(theirs, axis=1)
    c_ours = np.array([complex_harmonics(s, 10) for s in ours])
    c_theirs = np.array([complex_harmonics(s, 10) for s in theirs])
    worst_pp = worst_h = 0.0
    for group in set(groups):
        rows = [i for i, g in enumerate(groups) if g == group]
        pp_scale = max(pp_theirs[rows].max(), ZERO_SCALE[group])
        h_scale = max(np.abs(c_theirs[rows]).max(), ZERO_SCALE[group])
        worst_pp = max(worst_pp, np.abs(pp_ours[rows] - pp_theirs[rows]).max() / pp_scale)
        worst_h = max(worst_h, np.abs(c_ours[rows] - c_theirs[rows]).max() / h_scale)
    return worst_pp, worst_h


def reference_settings():
    """The reference march: periodic to 1e-6 and trimmed to 1e-3 deg (the default 0.05 deg trim
    tolerance alone leaves 2.5e-3 of the group scale in the harmonics, docs/periodic_solution.md)."""
    from rotor_exudyn.flight import FlightSettings

    return FlightSettings(progress=False, periodic_tolerance=1e-6, max_revolutions=200, trim_tolerance_rad=np.radians(1e-3))


def reference_march(case, spectral_radius: float):
    """The reference march of ``case`` on the multibody blade at the given generalized-alpha
    spectral radius (each method is compared with the periodic state of its own integrator)."""
    from rotor_exudyn.airloads import load_flight_case
    from rotor_exudyn.flight import TrimTarget, solve_flight
    from rotor_exudyn.inputs import load_case
    from rotor_exudyn.multibody.formulation import MultibodySolverSettings
    from rotor_exudyn.run import build_formulation

    rotor, flight = load_case(DATA / "blade.toml"), load_flight_case(case)
    settings = reference_settings()
    blade = build_formulation("multibody", rotor, flight, settings, 1,
                              multibody_solver=MultibodySolverSettings(spectral_radius=spectral_radius))
    return solve_flight(blade, TrimTarget.from_controls(flight.spec.controls), settings)


def flights(skip_reference: bool) -> None:
    from rotor_exudyn.flight import FlightSettings
    from rotor_exudyn.multibody.formulation import MultibodySolverSettings
    from rotor_exudyn.run import run_flight

    radius = MultibodySolverSettings().spectral_radius   # the march's and Newton-Picard's
    for counter in ("c8534", "c9017"):
        case = DATA / counter / "case.toml"
        for method in ("march", "newton-picard"):
            start = time.perf_counter()
            run = run_flight(DATA / "blade.toml", case, "multibody", FlightSettings(progress=False, periodic_method=method))
            solution = run.solution
            line = (f"{counter} {method}: {solution.revolutions} revolutions (converged {solution.converged}), "
                    f"{time.perf_counter() - start:.1f} s in all ({solution.wall_s:.1f} s marching), "
                    f"estimated remaining error {solution.estimated_error:.1e}")
            if not skip_reference:
                reference = reference_march(case, radius)
                pp, h = errors(solution.loads[0], reference.loads[0])
                line += (f"; reference (spectral radius {radius}) {reference.revolutions} revolutions "
                         f"({reference.wall_s:.0f} s): peak to peak within {100 * pp:.3f} % of the group's largest, "
                         f"harmonics within {h:.1e}")
            print(line + "   targets 10 revolutions, 0.1 %, 1e-3")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--skip-reference", action="store_true", help="no reference marches (they take minutes)")
    args = parser.parse_args(argv)
    cantilever()
    uh60a_seconds_per_revolution()
    flights(args.skip_reference)


if __name__ == "__main__":
    main()
