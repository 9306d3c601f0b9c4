"""Benchmark of the multibody blade: seconds per revolution, airload overhead, revolutions to periodicity.

Measures, on this machine, one UH-60A blade (20 elements, 1 deg steps, generalized-alpha 0.8):

1. s/rev and Newton iterations per step with no inputs (fixed number of revolutions, no settling);
2. the same with the counter-8534 airloads and damper force applied every step (airload overhead);
3. the full counter-8534 run: revolutions to periodicity, trim error, wall time.

Run: ``python bench/bench_multibody.py`` (about a minute). Numbers go into the issue notes.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from rotor_exudyn.airloads import load_flight_case
from rotor_exudyn.flight import FlightSettings, damper_force, flight_airloads, solve_flight
from rotor_exudyn.inputs import load_case
from rotor_exudyn.models import uh60a_multibody
from rotor_exudyn.multibody.formulation import MultibodyFormulation
from rotor_exudyn.multibody.loads import BladeInputs, PitchLinkControl
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"
REVOLUTIONS = 6
REPEATS = 3   # wall time on this VM varies by +-20 % run to run: report the fastest of a few


def blade_inputs(flight) -> BladeInputs:
    return BladeInputs(PitchLinkControl(), damper_force(flight), flight_airloads(flight))


def options(flight) -> MultibodyOptions:
    return MultibodyOptions(damping=flight.spec.damping)


def fixed_march(inputs_fn, flight, label: str) -> float:
    """Fastest of REPEATS marches of exactly REVOLUTIONS revolutions: (wall, CPU) s/rev."""
    case = load_case(DATA / "blade.toml")
    # A march that cannot converge (tolerance 0) runs exactly REVOLUTIONS revolutions.
    settings = FlightSettings(max_revolutions=REVOLUTIONS, periodic_tolerance=0.0, settling_revolutions=0, progress=False)
    walls, cpus = [], []
    for _ in range(REPEATS):
        model = build_rotor(case, options(flight), blades=1)
        start, start_cpu = time.perf_counter(), time.process_time()
        solution = solve_flight(MultibodyFormulation(model, inputs_fn(), settings), None, settings)
        walls.append((time.perf_counter() - start) / REVOLUTIONS)
        cpus.append((time.process_time() - start_cpu) / REVOLUTIONS)
    print(f"{label:34s} {min(walls):6.3f} s/rev wall, {min(cpus):6.3f} s/rev CPU  "
          f"{solution.newton_iterations_per_step:4.2f} Newton iterations/step")
    return min(cpus)


def pre_step_cost(flight) -> None:
    """The per-step input update alone (airloads, damper force, pitch-link bases), in microseconds."""
    from rotor_exudyn.multibody.loads import make_pre_step, nodal_load_map

    case = load_case(DATA / "blade.toml")
    model = build_rotor(case, options(flight), blades=1)
    maps = [nodal_load_map(b.beam.geometry, case.blade.sections) for b in model.blades]
    pre_step = make_pre_step(model, blade_inputs(flight), maps)
    calls = 3000
    start = time.perf_counter()
    for k in range(calls):
        pre_step(model.mbs, 0.1 + 1e-4 * k)
    per_step = (time.perf_counter() - start) / calls
    print(f"per-step input update: {1e6 * per_step:.0f} us = {360 * per_step:.3f} s/rev")


def main() -> None:
    flight = load_flight_case(DATA / "c8534" / "case.toml")
    pre_step_cost(flight)
    unloaded = fixed_march(lambda: BladeInputs(PitchLinkControl()), flight, "no inputs")
    loaded = fixed_march(lambda: blade_inputs(flight), flight, "8534 airloads + damper force")
    print(f"airload overhead (CPU time): {100 * (loaded / unloaded - 1):.1f} %")
    start = time.perf_counter()
    solution = uh60a_multibody.run("c8534", FlightSettings(max_revolutions=100, progress=False)).solution
    print(
        f"counter 8534 to periodicity: {solution.revolutions} revolutions, converged {solution.converged}, change "
        f"{solution.last_change:.2e} (estimated remaining {solution.estimated_error:.2e}), "
        f"trim error {np.degrees(solution.trim.trimmed_within_rad):.3f} deg, "
        f"{time.perf_counter() - start:.1f} s ({solution.wall_s / solution.revolutions:.3f} s/rev)"
    )


if __name__ == "__main__":
    main()
