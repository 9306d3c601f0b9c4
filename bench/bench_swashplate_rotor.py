"""Cost of a revolution of the multibody rotor with and without the swashplate; prints, never asserts.

Counter 9017 airloads and damper force, fixed controls and settling damping, 1 deg steps; the
median of 5 timed revolutions after 2 untimed ones, for
1. one blade on prescribed pitch-link heights (the single-blade flight run),
2. four blades on prescribed pitch-link heights,
3. four blades on the 75 kg swashplate (``run --swashplate``). Target 0.6 s/rev.

    .venv/bin/python bench/bench_swashplate_rotor.py
"""
from __future__ import annotations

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


def formulation(blades: int, swashplate: bool) -> tuple[MultibodyFormulation, TrimTarget]:
    case, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / "c9017" / "case.toml")
    coupling = SwashplateCoupling(sp.load_parameters(), 75.0) if swashplate else None
    model = build_rotor(case, MultibodyOptions(damping=flight.spec.damping), blades=blades, swashplate=coupling)
    control = ServoControl() if swashplate else PitchLinkControl()
    inputs = BladeInputs(control, damper_force(flight), flight_airloads(flight))
    return MultibodyFormulation(model, inputs, FlightSettings(progress=False)), TrimTarget.from_controls(flight.spec.controls)


def seconds_per_revolution(blades: int, swashplate: bool, revolutions: int = 5) -> tuple[float, float, float, float]:
    """(median, min, max) wall time of one revolution [s], and Newton iterations per step."""
    from bench_fem_flight import time_revolutions   # the same timing as the FEM's

    model, target = formulation(blades, swashplate)
    return time_revolutions(model, model.initial_controls(target), revolutions)


def main() -> None:
    for label, blades, swashplate in (("one blade, prescribed controls", 1, False),
                                      ("four blades, prescribed controls", 4, False),
                                      ("four blades on the 75 kg swashplate", 4, True)):
        median, fastest, slowest, iterations = seconds_per_revolution(blades, swashplate)
        target = "   target 0.6" if swashplate else ""
        print(f"{label}: {median:.3f} s/rev median of 5 ({fastest:.3f}-{slowest:.3f}; {iterations:.2f} Newton "
              f"iterations per step){target}")


if __name__ == "__main__":
    main()
