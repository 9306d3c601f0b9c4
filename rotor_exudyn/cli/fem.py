"""CLI commands of the classical FEM: ``frequencies`` and ``fanplot`` (registered by ``add_cli``).

The handlers parse, load, build, solve and write; the physics is in the modules they call.
"""
from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

from rotor_exudyn.atomic import atomic_folder, write_text_atomic
from rotor_exudyn.cli.common import EXIT_SOLVER, bounded_int, check_output_dir, check_output_file
from rotor_exudyn.conventions import DEG
from rotor_exudyn.fem.fanplot import fan_plot, load_reference_fan_plot, plot_fan, write_fan_csv
from rotor_exudyn.fem.model import build_model
from rotor_exudyn.fem.modes import modes
from rotor_exudyn.fem.static import SteadyStateError, steady_state
from rotor_exudyn.inputs import load_case

REFERENCE_FILE = "fanplot_reference.csv"  # looked up beside the case file when --reference is not given


MAX_MODES = 60


def _frequencies(args) -> int:
    if args.json is not None:
        check_output_file(args.json, "--json")
    model = build_model(load_case(args.case))
    if args.omega is not None:
        model = dataclasses.replace(model, omega_rad_s=args.omega)
    collective = args.collective_deg * DEG
    try:
        steady = steady_state(model, collective)
    except SteadyStateError as error:
        print(f"rotor-exudyn: solver failure: {error}", file=sys.stderr)
        return EXIT_SOLVER
    result = modes(model, steady, args.modes)
    per_rev = result.per_rev
    payload = {
        "case": str(args.case), "omega_rad_s": model.omega_rad_s, "collective_deg": args.collective_deg,
        "modes": [{"index": i + 1, "frequency_hz": float(f),
                   "per_rev": None if model.omega_rad_s == 0.0 else float(p), "type": kind,
                   "energy_fractions": dict(zip(("flap", "lag", "torsion", "axial"), map(float, fractions)))}
                  for i, (f, p, kind, fractions) in enumerate(zip(result.frequency_hz, per_rev, result.types,
                                                                    result.energy_fractions))],
    }
    for mode in payload["modes"]:
        rev = "" if mode["per_rev"] is None else f"{mode['per_rev']:8.3f}/rev"
        print(f"{mode['index']:3d}  {mode['frequency_hz']:9.3f} Hz  {rev}  {mode['type']}")
    if args.json:
        write_text_atomic(args.json, json.dumps(payload, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


def _fanplot(args) -> int:
    check_output_dir(args.out)
    model = build_model(load_case(args.case))
    try:
        fan = fan_plot(model, args.collective_deg * DEG, args.modes)
    except SteadyStateError as error:
        print(f"rotor-exudyn: solver failure: {error}", file=sys.stderr)
        return EXIT_SOLVER
    reference_path = args.reference or (args.case.parent / REFERENCE_FILE)
    reference = load_reference_fan_plot(reference_path) if reference_path.is_file() else None
    with atomic_folder(args.out) as staging:
        write_fan_csv(fan, staging / "fanplot.csv")
        plot_fan(fan, reference).savefig(staging / "fanplot.png", dpi=150)
    print(f"wrote {args.out / 'fanplot.csv'}\nwrote {args.out / 'fanplot.png'}" + (f" (reference: {reference_path})" if reference else ""))
    return 0


def add_cli(commands) -> None:
    """Register ``frequencies`` and ``fanplot`` on the argparse sub-parsers ``commands``."""
    freq = commands.add_parser("frequencies", help="blade natural frequencies (classical FEM) at one rotor speed")
    freq.add_argument("case", type=Path, help="rotor case TOML")
    freq.add_argument("--omega", metavar="RAD_S", type=float, help="rotor speed [rad/s] (default: the case's omega_rad_s)")
    freq.add_argument("--collective-deg", metavar="DEG", type=float, default=0.0, help="control angle at the pitch link / root spring base [deg]")
    freq.add_argument("--modes", metavar="N", type=bounded_int(1, MAX_MODES), default=10, help=f"number of modes, 1-{MAX_MODES} [10]")
    freq.add_argument("--json", metavar="PATH", type=Path, help="write the frequencies as JSON to this file")
    freq.set_defaults(handler=_frequencies)

    fan = commands.add_parser("fanplot", help="fan plot 0-110 %% rotor speed (classical FEM), PNG + CSV")
    fan.add_argument("case", type=Path, help="rotor case TOML")
    fan.add_argument("--out", metavar="DIR", type=Path, default=Path("results/fanplot"), help="output folder [results/fanplot]")
    fan.add_argument("--collective-deg", metavar="DEG", type=float, default=0.0, help="control angle [deg]")
    fan.add_argument("--modes", metavar="N", type=bounded_int(1, MAX_MODES), default=10, help=f"number of modes, 1-{MAX_MODES} [10]")
    fan.add_argument("--reference", metavar="FILE", type=Path,
                     help=f"digitized reference fan plot CSV to overlay (default: {REFERENCE_FILE} beside the case, if present)")
    fan.set_defaults(handler=_fanplot)
