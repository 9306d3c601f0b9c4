"""``rotor-exudyn run [CASE] [--blade BLADE]``: the structural loads of a flight case.

The files given are the files used: the blade file for the structure, the flight case for the
airloads, the damper force, the root pitch targets and the damping (its ``[damping]`` table).
Exit codes: 0 converged, 2 input error, 3 solver failure, 4 not converged, 130 interrupted
(``rotor_exudyn.cli.common``).
"""
from __future__ import annotations

import json
import os
import sys
from dataclasses import replace
from pathlib import Path

from rotor_exudyn.atomic import atomic_folder, write_text_atomic
from rotor_exudyn.cli.common import (
    EXIT_INTERRUPTED, EXIT_NOT_CONVERGED, EXIT_OK, EXIT_SOLVER, UsageError, check_output_dir, check_output_file, non_negative_float,
    positive_float, positive_int,
)
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.flight.solution import PERIODIC_METHODS
from rotor_exudyn.inputs.swashplate import load_parameters
from rotor_exudyn.multibody.swashplate import SwashplateCoupling
from rotor_exudyn.run import (FORMULATIONS, FlightRun, FlightRunError, FlightRunInterrupted, NoModalMap, run_flight, summary,
                              write_run)

DATA = Path(__file__).resolve().parent.parent.parent / "data" / "uh60a"
DEFAULT_CASE = DATA / "c8534" / "case.toml"
DEFAULT_BLADE = DATA / "blade.toml"
DEFAULT_SWASHPLATE = DATA / "swashplate.toml"
# Two processes are what was measured (a 2-core VM); more would split the tangent further.
MAX_DEFAULT_PROCESSES = 2


def add_case_arguments(parser) -> None:
    """CASE and --blade, the two input files of a flight run (``run``, ``compare``)."""
    parser.add_argument("case", nargs="?", type=Path, default=DEFAULT_CASE, help="flight case TOML [data/uh60a/c8534/case.toml]")
    parser.add_argument("--blade", metavar="FILE", type=Path, default=DEFAULT_BLADE, help="rotor/blade case TOML [data/uh60a/blade.toml]")


def add_march_arguments(parser) -> None:
    """--max-revolutions, --tolerance, --error-tolerance, --processes and --allow-thrust-mismatch (read back by
    ``march_settings``)."""
    defaults, processes = FlightSettings(), default_processes()
    parser.add_argument("--max-revolutions", metavar="N", type=positive_int, default=defaults.max_revolutions,
                        help=f"revolution cap, >= 1 [{defaults.max_revolutions}]")
    parser.add_argument("--tolerance", metavar="TOL", type=positive_float, default=defaults.periodic_tolerance,
                        help=f"periodicity tolerance, > 0 [{defaults.periodic_tolerance:g}]")
    parser.add_argument("--error-tolerance", metavar="TOL", type=positive_float, default=None,
                        help="also wait until the estimated remaining error (summary.json estimated_error) is below TOL "
                             "[not required]")
    parser.add_argument("--processes", metavar="N", type=positive_int, default=processes,
                        help="processes that carry the linearised revolution (on the swashplate, quarter) of the multibody "
                             "Newton-Picard (its tangent shared with forked copies of this process; Linux and macOS, with "
                             "--threads 1): with 2 a single UH-60A blade takes 3.8 s instead of 4.6, counter 9017 on the 75 kg "
                             "plate 16.5 s instead of 20.0, "
                             "the answer the same to round-off (1e-10) "
                             f"[the cores this process may use, at most {MAX_DEFAULT_PROCESSES}: {processes}]")
    parser.add_argument("--allow-thrust-mismatch", action="store_true",
                        help="accept airloads whose thrust differs from the flight's weight by more than 30 %% (recorded in summary.json)")


def march_settings(args) -> FlightSettings:
    return FlightSettings(max_revolutions=args.max_revolutions, periodic_tolerance=args.tolerance,
                          error_tolerance=args.error_tolerance, processes=args.processes)


def add_cli(commands) -> None:
    run = commands.add_parser("run", help="structural loads of a flight case (default: UH-60A counter 8534 on the multibody blade)")
    add_case_arguments(run)
    run.add_argument("--formulation", choices=FORMULATIONS, default="multibody", help="structural formulation: multibody (Exudyn), fem (full classical FEM), modal (10-mode FEM) [multibody]")
    run.add_argument("--out", metavar="DIR", type=Path, default=Path("results/uh60a_c8534"), help="output folder, replaced whole [results/uh60a_c8534]")
    run.add_argument("--json", metavar="PATH", type=Path, help="also write the JSON summary here [OUT/summary.json only]")
    add_march_arguments(run)
    run.add_argument("--periodic", choices=("auto", *PERIODIC_METHODS), default="auto",
                     help="how the periodic state is found: march (settle, then march until periodic), newton-picard "
                          "(a single blade corrected every revolution, from the modal FEM's one-revolution map, then "
                          "from its own, linearised along its sixth revolution; the rotor on the swashplate, every blade "
                          "and the plate, every quarter revolution from the rotor's quarter map, linearised along the "
                          "fourth revolution's first quarter; the multibody formulation; docs/periodic_solution.md) or "
                          "auto: newton-picard for the multibody formulation where the modal FEM can model the blade, "
                          "the march otherwise [auto]")
    run.add_argument("--threads", metavar="N", type=positive_int, default=1,
                     help="threads Exudyn may use (the multibody formulation): 1 writes the same files bit for bit on every "
                          "run; with 2 the four blades on the swashplate run 13 %% faster (a single blade no faster) and the "
                          "outputs differ from 1's by round-off (5e-9 of the servo peak to peak after Newton-Picard) [1]")
    plate = run.add_argument_group("swashplate", "the four-blade rotor on the swashplate-servo subsystem (multibody only)")
    plate.add_argument("--swashplate", action="store_true",
                       help="put every blade's pitch link on the swashplate, trimmed by the three servo extensions; adds "
                            "servo_loads.csv, pitch_link_load.csv and servo_loads_N in summary.json")
    plate.add_argument("--swashplate-mass-kg", metavar="KG", type=non_negative_float, default=None,
                       help="swashplate mass [kg], >= 0 (0: no plate inertia) [the parameter file's mass_kg, 75 for the UH-60A]")
    plate.add_argument("--swashplate-parameters", metavar="FILE", type=Path, default=DEFAULT_SWASHPLATE,
                       help="swashplate TOML [data/uh60a/swashplate.toml]")
    run.set_defaults(handler=_run)


def _run(args) -> int:
    check_output_dir(args.out)
    if args.json is not None:
        check_output_file(args.json, "--json")
    coupling = _swashplate(args)
    if args.periodic == "newton-picard" and args.formulation != "multibody":
        raise UsageError(f"--periodic newton-picard corrects the multibody formulation, not --formulation {args.formulation}")
    settings = replace(march_settings(args), periodic_method=periodic_method(args.periodic, args.formulation), threads=args.threads)
    try:
        try:
            run = run_flight(args.blade, args.case, args.formulation, settings,
                             check_thrust_weight=not args.allow_thrust_mismatch, swashplate=coupling)
        except NoModalMap as error:
            if args.periodic != "auto":
                raise
            print(f"note: {error}; marching instead (--periodic march)")
            run = run_flight(args.blade, args.case, args.formulation, replace(settings, periodic_method="march"),
                             check_thrust_weight=not args.allow_thrust_mismatch, swashplate=coupling)
    except FlightRunError as error:
        print(f"rotor-exudyn: {error}", file=sys.stderr)
        if error.partial is not None:
            _write(error.partial, args, failure=str(error))
            print(f"rotor-exudyn: {args.out} holds the last complete revolution ({error.partial.solution.revolutions}), "
                  "marked PARTIAL", file=sys.stderr)
        return EXIT_INTERRUPTED if isinstance(error, FlightRunInterrupted) else EXIT_SOLVER
    _write(run, args)
    solution = run.solution
    theta = [f"{v:.3f}" for v in summary(run)["root_pitch_deg"].values()]
    print(
        f"{'converged' if solution.converged else 'NOT CONVERGED'} after {solution.revolutions} revolutions "
        f"(periodic change {solution.last_change:.2e}, estimated remaining error {solution.estimated_error:.2e}); "
        f"root pitch theta_0, theta_1c, theta_1s = {', '.join(theta)} deg; "
        f"{solution.wall_s:.1f} s ({solution.wall_s / solution.revolutions:.3f} s/rev)"
    )
    if solution.synthetic_inputs:
        print("note: the inputs are SYNTHETIC stand-ins, not flight data (see their provenance lines)")
    return EXIT_OK if solution.converged else EXIT_NOT_CONVERGED


def default_processes() -> int:
    """The cores this process may use, at most ``MAX_DEFAULT_PROCESSES``."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return max(1, min(cores, MAX_DEFAULT_PROCESSES))


def periodic_method(choice: str, formulation: str) -> str:
    """The periodic method of ``--periodic choice``. auto: Newton-Picard for the multibody
    formulation, the march for the FEM formulations, which have no corrections. Measured
    (docs/periodic_solution.md): a single UH-60A blade periodic after 10 revolutions against the
    march's 26-30, within 0.039 % in peak to peak of a reference march at periodicity tolerance
    1e-6; the four blades on the plate after 9 revolutions at every plate mass (0, 50, 75, 85 kg)
    and on both flights, against the march's 35 (counter 9017) and 33 (8534) at 75 kg; 16.5 s
    solving on counter 9017 at 75 kg."""
    if choice != "auto":
        return choice
    return "newton-picard" if formulation == "multibody" else "march"


def _swashplate(args) -> SwashplateCoupling | None:
    """The swashplate of ``--swashplate`` (its parameter file read here: a CaseError is an input error)."""
    if not args.swashplate:
        if args.swashplate_mass_kg is not None:
            raise UsageError("--swashplate-mass-kg needs --swashplate")
        return None
    if args.formulation != "multibody":
        raise UsageError(f"--swashplate couples the multibody rotor, not --formulation {args.formulation}")
    params = load_parameters(args.swashplate_parameters)
    return SwashplateCoupling(params, params.mass_kg if args.swashplate_mass_kg is None else args.swashplate_mass_kg)


def _write(run: FlightRun, args, failure: str | None = None) -> None:
    with atomic_folder(args.out) as staging:
        names = [path.name for path in write_run(run, staging, failure)]
    for name in names:
        print(f"wrote {args.out / name}")
    if args.json is not None and args.json.resolve() != (args.out / "summary.json").resolve():
        write_text_atomic(args.json, json.dumps(summary(run, failure), indent=2) + "\n")
        print(f"wrote {args.json}")
