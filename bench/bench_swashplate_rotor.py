"""Cost of a revolution of the multibody rotor with and without the swashplate; prints, never asserts.

Counter 9017 airloads and damper force, fixed controls, 1 deg steps; the median of 5 timed
revolutions at the rotor's own damping (as Newton-Picard's revolutions run) after 2 untimed ones
under the settling damping, for
1. one blade on prescribed pitch-link heights (the single-blade flight run),
2. four blades on prescribed pitch-link heights,
3. four blades on the 75 kg swashplate (``run --swashplate``), with 1 and with 2 threads
   (``run --threads``). Target 0.6 s/rev.

With ``--periodic`` also the flight to periodic on the 75 kg plate with each periodic method
(``rotor-exudyn run ... --swashplate --periodic``), Newton-Picard also with 2 threads and with its
linearised revolution on 2 processes (``--threads``, ``--processes``): revolutions, wall time, and the largest servo
harmonic that is not a multiple of 4/rev over the largest that is (identical blades: 0). Target 10
revolutions. About 2 minutes more.

    .venv/bin/python bench/bench_swashplate_rotor.py [--periodic]
"""
from __future__ import annotations

import argparse
from pathlib import Path

from rotor_exudyn import swashplate as sp
from rotor_exudyn.airloads import load_flight_case
from rotor_exudyn.flight import FlightSettings, TrimTarget, damper_force, flight_airloads
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.formulation import MultibodyFormulation
from rotor_exudyn.multibody.loads import BladeInputs, PitchLinkControl, ServoControl
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor
from rotor_exudyn.multibody.swashplate import SwashplateCoupling

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"


def formulation(blades: int, swashplate: bool, threads: int = 1) -> tuple[MultibodyFormulation, TrimTarget]:
    case, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / "c9017" / "case.toml")
    coupling = SwashplateCoupling(sp.load_parameters(), 75.0) if swashplate else None
    model = build_rotor(case, MultibodyOptions(damping=flight.spec.damping), blades=blades, swashplate=coupling)
    control = ServoControl() if swashplate else PitchLinkControl()
    inputs = BladeInputs(control, damper_force(flight), flight_airloads(flight))
    settings = FlightSettings(progress=False, threads=threads)
    return MultibodyFormulation(model, inputs, settings), TrimTarget.from_controls(flight.spec.controls)


def seconds_per_revolution(blades: int, swashplate: bool, threads: int = 1, revolutions: int = 5) -> tuple[float, float, float, float]:
    """(median, min, max) wall time of one revolution [s], and Newton iterations per step."""
    from bench_fem_flight import time_revolutions   # the same timing as the FEM's

    model, target = formulation(blades, swashplate, threads)
    timing = time_revolutions(model, model.initial_controls(target), revolutions, timed_settling=None)
    model.close()
    return timing


def periodic_runs() -> None:
    from rotor_exudyn.run import run_flight

    for method, threads, processes in (("march", 1, 1), ("newton-picard", 1, 1), ("newton-picard", 2, 1), ("newton-picard", 1, 2)):
        run = run_flight(DATA / "blade.toml", DATA / "c9017" / "case.toml", "multibody",
                         FlightSettings(progress=False, periodic_method=method, threads=threads, processes=processes),
                         swashplate=SwashplateCoupling(sp.load_parameters(), 75.0))
        harmonics = run.servo_loads.harmonics().values()
        four = max(h.amplitude[n] for h in harmonics for n in (4, 8, 12))
        other = max(h.amplitude[n] for h in harmonics for n in range(1, 13) if n % 4)
        print(f"to periodic, {method}, {threads} thread{'s' if threads > 1 else ''}, {processes} "
              f"process{'es' if processes > 1 else ''}: {run.solution.revolutions} revolutions (converged {run.solution.converged}), "
              f"{run.solution.wall_s:.1f} s, other / 4n servo harmonics {other / four:.1e}   target 10 revolutions")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--periodic", action="store_true", help="also run the flight to periodic with each method")
    args = parser.parse_args(argv)
    for label, blades, swashplate, threads in (("one blade, prescribed controls", 1, False, 1),
                                               ("four blades, prescribed controls", 4, False, 1),
                                               ("four blades on the 75 kg swashplate", 4, True, 1),
                                               ("four blades on the 75 kg swashplate, 2 threads", 4, True, 2)):
        median, fastest, slowest, iterations = seconds_per_revolution(blades, swashplate, threads)
        target = "   target 0.6" if swashplate else ""
        print(f"{label}: {median:.3f} s/rev median of 5 ({fastest:.3f}-{slowest:.3f}; {iterations:.2f} Newton "
              f"iterations per step){target}")
    if args.periodic:
        periodic_runs()


if __name__ == "__main__":
    main()
