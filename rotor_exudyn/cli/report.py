"""``rotor-exudyn report [CASES...] --out DIR``: every validation and each flight case on every
formulation in one HTML page, ``DIR/index.html``, with its figures and tables beside it. Exit
codes: 0 all converged and every validation passed, 1 a validation failed, 2 input error, 3 a
solver failed, 4 a run did not converge, 130 interrupted.
"""
from __future__ import annotations

import sys
from pathlib import Path

from rotor_exudyn.atomic import atomic_folder
from rotor_exudyn.cli.common import EXIT_INTERRUPTED, EXIT_NOT_CONVERGED, EXIT_OK, EXIT_SOLVER, check_output_dir
from rotor_exudyn.cli.compare import formulation_list
from rotor_exudyn.cli.run import DEFAULT_BLADE, DEFAULT_CASE, add_march_arguments, march_settings
from rotor_exudyn.run import FORMULATIONS, FlightRunInterrupted

EXIT_VALIDATION_FAILED = 1


def add_cli(commands) -> None:
    report = commands.add_parser("report", help="one HTML report of the validations and of flight cases on every formulation")
    report.add_argument("cases", nargs="*", type=Path, default=[DEFAULT_CASE], metavar="CASE",
                        help="flight case TOMLs, one section each [data/uh60a/c8534/case.toml]")
    report.add_argument("--blade", metavar="FILE", type=Path, default=DEFAULT_BLADE, help="rotor/blade case TOML [data/uh60a/blade.toml]")
    report.add_argument("--formulations", metavar="LIST", default=",".join(FORMULATIONS),
                        help=f"comma-separated formulations; the multibody one is the reference [{','.join(FORMULATIONS)}]")
    report.add_argument("--out", metavar="DIR", type=Path, default=Path("results/report"),
                        help="output folder, replaced whole [results/report]")
    add_march_arguments(report)
    report.set_defaults(handler=_report)


def _report(args) -> int:
    from rotor_exudyn.report import build_report

    names = formulation_list(args.formulations)
    check_output_dir(args.out)
    settings = march_settings(args)
    try:
        with atomic_folder(args.out) as staging:
            result = build_report(args.blade, args.cases, staging, names, settings,
                                  check_thrust_weight=not args.allow_thrust_mismatch)
    except FlightRunInterrupted as error:
        print(f"rotor-exudyn: {error}", file=sys.stderr)
        return EXIT_INTERRUPTED
    page = args.out / "index.html"
    for flag in result.report.flags:
        print(f"rotor-exudyn: {flag}", file=sys.stderr)
    print(f"report: {page.resolve()}")
    if result.solver_failed:
        return EXIT_SOLVER
    if not result.all_converged:
        return EXIT_NOT_CONVERGED
    return EXIT_OK if result.report.all_passed else EXIT_VALIDATION_FAILED
