"""``rotor-exudyn sweep SWEEP.toml --out DIR``: families of runs (docs/sweeps.md).

Exit code 0 when every run converged, 4 when some did not converge, 3 when some failed; the
manifest says which.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

from tqdm import tqdm

from rotor_exudyn.cli.common import EXIT_NOT_CONVERGED, EXIT_OK, EXIT_SOLVER, UsageError, check_output_dir, positive_int
from rotor_exudyn.run import FORMULATIONS
from rotor_exudyn.sweep import Executor, load_sweep, run_sweep


def add_cli(commands) -> None:
    sweep = commands.add_parser("sweep", help="run a parameter or flight sweep, one folder per run, with a manifest")
    sweep.add_argument("sweep", type=Path, metavar="SWEEP", help="sweep TOML file (docs/sweeps.md)")
    sweep.add_argument("--out", type=Path, metavar="DIR", required=True, help="output folder: runs/, manifest.csv, manifest.json, figures")
    where = sweep.add_mutually_exclusive_group()
    where.add_argument("--workers", type=positive_int, metavar="N", help="local worker processes [the core count]")
    where.add_argument("--scheduler", metavar="ADDRESS", help="run on a Dask distributed cluster, e.g. tcp://HOST:8786")
    sweep.add_argument("--resume", action="store_true", help="keep the runs already complete in DIR/runs and run the rest")
    sweep.set_defaults(handler=_sweep)


def _sweep(args) -> int:
    check_output_dir(args.out)
    spec = load_sweep(args.sweep, FORMULATIONS)
    runs = len(spec.runs())
    if args.out.is_dir() and (args.out / "runs").is_dir() and any((args.out / "runs").iterdir()) and not args.resume:
        raise UsageError(f"--out {args.out}: holds runs of an earlier sweep; give --resume to keep them, or another folder")
    executor = Executor(workers=args.workers or os.cpu_count() or 1, scheduler=args.scheduler)
    # A live bar on a terminal; in a log, one line per finished run.
    live = sys.stderr.isatty()
    bar = tqdm(total=runs, unit="run", desc=spec.name, file=sys.stderr, disable=not live)
    counts = {"failed": 0, "not converged": 0, "done": 0}

    def progress(row, resumed=False):
        counts["done"] += 1
        if row["status"] in counts:
            counts[row["status"]] += 1
        bar.set_postfix_str(f"failed {counts['failed']}, not converged {counts['not converged']}" + (", resumed" if resumed else ""))
        bar.update(1)
        if not live:
            print(f"{counts['done']}/{runs} {row['run']}: {row['status']}{' (resumed)' if resumed else ''}; failed {counts['failed']}, "
                  f"not converged {counts['not converged']}", file=sys.stderr, flush=True)

    try:
        result = run_sweep(spec, args.out, executor, resume=args.resume, progress=progress)
    finally:
        bar.close()
    print(f"{spec.name}: {len(result.rows)} runs ({result.computed} computed now): {result.count('converged')} converged, "
          f"{result.count('not converged')} not converged, {result.count('failed')} failed")
    print(f"wrote {args.out / 'manifest.csv'}\nwrote {args.out / 'manifest.json'}")
    for row in result.rows:
        if row["status"] == "failed":
            print(f"rotor-exudyn: {row['run']} failed: {row['error']}", file=sys.stderr)
    if result.count("failed"):
        return EXIT_SOLVER
    return EXIT_OK if result.count("not converged") == 0 else EXIT_NOT_CONVERGED
