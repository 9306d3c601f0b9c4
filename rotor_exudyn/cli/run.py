"""``rotor-exudyn run [CASE] [--blade BLADE]``: the structural loads of a flight case.

The files given are the files used: the blade file for the structure, the flight case for the
airloads, the damper force, the root pitch targets and the damping (its ``[damping]`` table).
"""
from __future__ import annotations

import sys
from pathlib import Path

from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.run import FORMULATIONS, FlightRunError, run_flight, summary, write_run

DATA = Path(__file__).resolve().parent.parent.parent / "data" / "uh60a"
DEFAULT_CASE = DATA / "c8534" / "case.toml"
DEFAULT_BLADE = DATA / "blade.toml"


def add_cli(commands) -> None:
    run = commands.add_parser("run", help="structural loads of a flight case (default: UH-60A counter 8534 on the multibody blade)")
    run.add_argument("case", nargs="?", type=Path, default=DEFAULT_CASE, help="flight case TOML [data/uh60a/c8534/case.toml]")
    run.add_argument("--blade", type=Path, default=DEFAULT_BLADE, help="rotor/blade case TOML [data/uh60a/blade.toml]")
    run.add_argument("--formulation", choices=FORMULATIONS, default="multibody", help="structural formulation [multibody]")
    run.add_argument("--out", type=Path, default=Path("results/uh60a_c8534"), help="output folder [results/uh60a_c8534]")
    run.add_argument("--json", type=Path, help="JSON summary [OUT/summary.json]")
    run.add_argument("--max-revolutions", type=int, default=FlightSettings().max_revolutions,
                     help=f"revolution cap [{FlightSettings().max_revolutions}]")
    run.add_argument("--tolerance", type=float, default=FlightSettings().periodic_tolerance,
                     help=f"periodicity tolerance [{FlightSettings().periodic_tolerance:g}]")
    run.set_defaults(handler=_run)


def _run(args) -> int:
    settings = FlightSettings(max_revolutions=args.max_revolutions, periodic_tolerance=args.tolerance)
    try:
        run = run_flight(args.blade, args.case, args.formulation, settings)
    except FlightRunError as error:
        print(f"rotor-exudyn: {error}", file=sys.stderr)
        if error.partial is not None:
            for path in write_run(error.partial, args.out, args.json, failure=str(error)):
                print(f"wrote {path}")
            print(f"rotor-exudyn: the files hold the last complete revolution ({error.partial.solution.revolutions}) before the failure",
                  file=sys.stderr)
        return 3
    for path in write_run(run, args.out, args.json):
        print(f"wrote {path}")
    solution = run.solution
    theta = [f"{v:.3f}" for v in summary(run)["root_pitch_deg"].values()]
    print(
        f"{'converged' if solution.converged else 'NOT converged'} after {solution.revolutions} revolutions "
        f"(periodic change {solution.last_change:.2e}, estimated remaining error {solution.estimated_error:.2e}); "
        f"root pitch theta_0, theta_1c, theta_1s = {', '.join(theta)} deg; "
        f"{solution.wall_s:.1f} s ({solution.wall_s / solution.revolutions:.3f} s/rev)"
    )
    if solution.synthetic_inputs:
        print("note: the inputs are SYNTHETIC stand-ins, not flight data (see their provenance lines)")
    return 0 if solution.converged else 1
