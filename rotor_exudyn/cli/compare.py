"""``rotor-exudyn compare [CASE] [--formulations multibody,fem,modal] --out DIR``: one flight case on
several structural formulations, their loads overlaid and their differences tabulated (seed paper
Fig. 13). Exit codes: 0 all converged, 2 input error, 3 a solver failed, 4 a run did not converge,
130 interrupted.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from rotor_exudyn.atomic import atomic_folder, write_text_atomic
from rotor_exudyn.cli.common import (
    EXIT_INTERRUPTED, EXIT_NOT_CONVERGED, EXIT_OK, EXIT_SOLVER, UsageError, check_output_dir, check_output_file,
)
from rotor_exudyn.cli.run import add_case_arguments, add_march_arguments, march_settings
from rotor_exudyn.compare import comparison_summary, compare_formulations, largest_differences, write_comparison
from rotor_exudyn.run import FORMULATIONS, FlightRunInterrupted


def formulation_list(text: str) -> tuple[str, ...]:
    """"multibody,fem" -> ("multibody", "fem"), each known and given once."""
    names = tuple(name.strip() for name in text.split(",") if name.strip())
    unknown = [name for name in names if name not in FORMULATIONS]
    if unknown or not names or len(set(names)) != len(names):
        raise UsageError(f"--formulations: give distinct names from {', '.join(FORMULATIONS)}, comma separated (got {text!r})")
    return names


def add_cli(commands) -> None:
    compare = commands.add_parser("compare", help="one flight case on several formulations, with their differences (paper Fig. 13)")
    add_case_arguments(compare)
    compare.add_argument("--formulations", metavar="LIST", default=",".join(FORMULATIONS),
                         help=f"comma-separated formulations; the multibody one is the reference [{','.join(FORMULATIONS)}]")
    compare.add_argument("--out", metavar="DIR", type=Path, required=True, help="output folder, replaced whole")
    compare.add_argument("--json", metavar="PATH", type=Path, help="also write the comparison JSON here [OUT/compare.json only]")
    add_march_arguments(compare)
    compare.set_defaults(handler=_compare)


def _compare(args) -> int:
    names = formulation_list(args.formulations)
    check_output_dir(args.out)
    if args.json is not None:
        check_output_file(args.json, "--json")
    settings = march_settings(args)
    try:
        comparison = compare_formulations(args.blade, args.case, names, settings, check_thrust_weight=not args.allow_thrust_mismatch)
    except FlightRunInterrupted as error:
        print(f"rotor-exudyn: {error}", file=sys.stderr)
        return EXIT_INTERRUPTED
    with atomic_folder(args.out) as staging:
        written = [path.relative_to(staging) for path in write_comparison(comparison, staging)]
    print(f"wrote {len(written)} files in {args.out} (comparison.md, compare.json, compare_*.png, one folder per formulation)")
    if args.json is not None and args.json.resolve() != (args.out / "compare.json").resolve():
        write_text_atomic(args.json, json.dumps(comparison_summary(comparison), indent=2) + "\n")
        print(f"wrote {args.json}")
    for name, run in comparison.runs.items():
        solution = run.solution
        print(f"{name:9s} {'converged' if solution.converged else 'NOT CONVERGED'} after {solution.revolutions} revolutions, "
              f"{solution.wall_s:.1f} s")
    for name, quantities in largest_differences(comparison).items():
        text = ", ".join(f"{q} {100 * d:.1f} %" for q, d in quantities.items())
        print(f"{name:9s} largest peak-to-peak difference from {comparison.reference}: {text}")
    for name, failure in comparison.failures.items():
        print(f"rotor-exudyn: {name} failed: {failure}", file=sys.stderr)
    if comparison.failures:
        return EXIT_SOLVER
    return EXIT_OK if comparison.all_converged else EXIT_NOT_CONVERGED
