"""UH-60A multibody blade under the airloads of a flight counter: structural loads at periodic state.

Problem
    One UH-60A blade (``data/uh60a/blade.toml``): 20 Exudyn geometrically exact beam elements, the
    last three along the swept tip; fully articulated, with coincident flap and lag hinges at
    4.66 % R and elastomeric-bearing springs; a leading-edge pitch horn and a pitch link whose
    stiffness reproduces the measured root spring of 1090 ft lb/deg; a lag damper at 7.6 % span
    whose prescribed force acts along its deforming line of action. The flight case supplies the
    airloads, the damper force, the root pitch controls and the damping the model adds (its
    ``[damping]`` table); the pitch-link base motion is trimmed to the controls and the blade is
    marched until its loads are periodic.

Source
    The seed paper, "UH-60A Rotor Model for Structural Loads" and "Validation of UH-60 Structural
    Response and Loads": 4 % critical flap damping for counter 8534 and 5 % for 9017 are what the
    paper needs for the 1/rev flap response under measured airloads (no aerodynamic damping). The
    bundled case files state those ratios, 5 % lag damping and 1 % structural damping at 5/rev
    (assumed, docs/multibody_model.md).

Inputs bundled with the project are SYNTHETIC stand-ins for the flight data (their files say so);
every output folder and plot title repeats the inputs' provenance.

Run: ``rotor-exudyn run [FLIGHT_CASE] --out DIR --json PATH`` or
``python -m rotor_exudyn.models.uh60a_multibody [c8534|c9017] --out DIR``.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from rotor_exudyn.atomic import atomic_folder
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.run import FlightRun, run_flight, write_run

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"
BLADE = DATA / "blade.toml"
FLIGHTS = {"c8534": DATA / "c8534" / "case.toml", "c9017": DATA / "c9017" / "case.toml"}


def run(flight: str = "c8534", settings: FlightSettings = FlightSettings()) -> FlightRun:
    """Trim and march one UH-60A blade under a bundled flight counter to periodic loads."""
    return run_flight(BLADE, FLIGHTS[flight], "multibody", settings)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("flight", nargs="?", choices=tuple(FLIGHTS), default="c8534")
    parser.add_argument("--out", type=Path, default=Path("results/uh60a_multibody"))
    parser.add_argument("--max-revolutions", type=int, default=FlightSettings().max_revolutions)
    args = parser.parse_args(argv)
    result = run(args.flight, FlightSettings(max_revolutions=args.max_revolutions))
    with atomic_folder(args.out) as staging:
        names = [path.name for path in write_run(result, staging)]
    for name in names:
        print(f"wrote {args.out / name}")
    return 0 if result.solution.converged else 1


if __name__ == "__main__":
    raise SystemExit(main())
