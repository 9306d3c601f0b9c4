"""``rotor-exudyn validate NAME``: the validation cases of ``validation/`` against exact or reference solutions."""
from __future__ import annotations

import importlib
import json
import time
from pathlib import Path

from rotor_exudyn.atomic import atomic_folder, write_text_atomic
from rotor_exudyn.cli.common import UsageError, check_output_dir, check_output_file

VALIDATIONS = ("elastica", "princeton", "rotating_beam", "uh60a_frequencies")


def add_cli(commands) -> None:
    validate = commands.add_parser("validate", help="run a validation case against exact or reference solutions")
    validate.add_argument("name", choices=VALIDATIONS + ("all",), help="which validation, or all of them")
    validate.add_argument("--out", metavar="DIR", type=Path, default=Path("results/validation"), help="folder for plots [results/validation]")
    validate.add_argument("--json", metavar="PATH", type=Path, help="write the computed values as JSON to this file")
    validate.add_argument("--measured", metavar="FILE", type=Path, help="princeton: your measured Dowell-Traybar CSV (docs/princeton_measured_format.md)")
    validate.set_defaults(handler=_validate)


def _validate(args) -> int:
    names = VALIDATIONS if args.name == "all" else (args.name,)
    if args.measured and "princeton" not in names:
        raise UsageError("--measured applies to the princeton validation only")
    check_output_dir(args.out)
    if args.json is not None:
        check_output_file(args.json, "--json")
    measured = None
    if args.measured:
        if not args.measured.is_file():
            raise UsageError(f"--measured {args.measured}: no such file")
        from rotor_exudyn.validation.princeton import load_measured

        try:
            measured = load_measured(args.measured)
        except (ValueError, UnicodeDecodeError) as error:
            raise UsageError(f"--measured: {error}") from None
    results = {}
    status = 0
    with atomic_folder(args.out) as staging:
        for name in names:
            module = importlib.import_module(f"rotor_exudyn.validation.{name}")
            start = time.perf_counter()
            result = module.run()
            module.report(result)
            extra = (measured,) if (measured is not None and name == "princeton") else ()
            for path in module.plot(result, staging, *extra):
                print(f"wrote {args.out / Path(path).name}")
            print(f"{name}: {time.perf_counter() - start:.1f} s\n")
            results[name] = module.to_json(result)
            status |= 0 if result.passed else 1
    if args.json:
        payload = results[names[0]] if len(names) == 1 else results
        write_text_atomic(args.json, json.dumps(payload, indent=2) + "\n")
        print(f"wrote {args.json}")
    return status
