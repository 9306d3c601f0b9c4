"""``rotor-exudyn validate NAME``: the validation cases of ``validation/`` against exact or reference solutions."""
from __future__ import annotations

import importlib
import json
import time
from pathlib import Path

VALIDATIONS = ("elastica", "princeton")


def add_cli(commands) -> None:
    validate = commands.add_parser("validate", help="run a validation case against exact or reference solutions")
    validate.add_argument("name", choices=VALIDATIONS + ("all",))
    validate.add_argument("--out", type=Path, default=Path("results/validation"), help="folder for plots [results/validation]")
    validate.add_argument("--json", type=Path, help="write the computed values as JSON to this file")
    validate.add_argument("--measured", type=Path, help="princeton: your measured Dowell-Traybar CSV (docs/princeton_measured_format.md)")
    validate.set_defaults(handler=_validate)


def _validate(args) -> int:
    names = VALIDATIONS if args.name == "all" else (args.name,)
    if args.measured and "princeton" not in names:
        raise SystemExit("rotor-exudyn: --measured applies to the princeton validation only")
    results = {}
    status = 0
    for name in names:
        module = importlib.import_module(f"rotor_exudyn.validation.{name}")
        start = time.perf_counter()
        result = module.run()
        module.report(result)
        extra = (module.load_measured(args.measured),) if (args.measured and name == "princeton") else ()
        for path in module.plot(result, args.out, *extra):
            print(f"wrote {path}")
        print(f"{name}: {time.perf_counter() - start:.1f} s\n")
        results[name] = module.to_json(result)
        status |= 0 if result.passed else 1
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        payload = results[names[0]] if len(names) == 1 else results
        args.json.write_text(json.dumps(payload, indent=2))
        print(f"wrote {args.json}")
    return status
