"""``rotor-exudyn swashplate {servo-loads,frequencies,static}``: the swashplate-servo model's commands.

The handlers parse, load, solve and write; the physics is in :mod:`rotor_exudyn.swashplate`.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from rotor_exudyn.atomic import write_text_atomic
from rotor_exudyn.cli.common import check_output_file, non_negative_float
from rotor_exudyn.conventions import DEG, FT_LBF_PER_DEG
from rotor_exudyn.swashplate import (
    DEFAULT_PARAMETERS, PAPER_FREQUENCIES_PER_REV, STATIC_CASES, RotationTerms, build_dynamics,
    load_parameters, load_pitch_link_loads, natural_frequencies_per_rev, solve_servo_loads, static_response,
)


def add_cli(commands: argparse._SubParsersAction) -> None:
    """Register ``rotor-exudyn swashplate {servo-loads,frequencies,static}``."""
    parser = commands.add_parser("swashplate", help="swashplate-servo model: servo loads, frequencies, static stiffness")
    actions = parser.add_subparsers(dest="swashplate_command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--parameters", metavar="FILE", type=Path, default=DEFAULT_PARAMETERS, help="swashplate TOML [data/uh60a/swashplate.toml]")
    common.add_argument("--json", metavar="PATH", type=Path, required=True, help="write the results as JSON to this file")
    loads = actions.add_parser("servo-loads", parents=[common], help="servo loads under phase-shifted pitch-link loads")
    loads.add_argument("--pitch-link-loads", metavar="FILE", type=Path, required=True, help="CSV psi_deg,P_N of blade 1 over one revolution")
    loads.add_argument("--mass-kg", metavar="KG", type=non_negative_float, required=True, help="swashplate mass [kg], >= 0 (0: pure force transfer)")
    loads.add_argument("--rotation-terms", choices=[terms.value for terms in RotationTerms], default=RotationTerms.GYROSCOPIC.value,
                            help="swashplate rotation terms: derived gyroscopic, as printed in the paper, or none [gyroscopic]")
    loads.set_defaults(handler=_cli_servo_loads)
    frequencies = actions.add_parser("frequencies", parents=[common], help="swashplate natural frequencies")
    frequencies.add_argument("--mass-kg", metavar="KG", type=_positive_mass_kg, required=True, help="swashplate mass [kg], > 0")
    frequencies.add_argument("--rotation-terms", choices=[terms.value for terms in RotationTerms], default=RotationTerms.GYROSCOPIC.value,
                            help="swashplate rotation terms: derived gyroscopic, as printed in the paper, or none [gyroscopic]")
    frequencies.set_defaults(handler=_cli_frequencies)
    static = actions.add_parser("static", parents=[common], help="static blade stiffness vs azimuth (Fig. 19)")
    static.set_defaults(handler=_cli_static)


def _positive_mass_kg(text: str) -> float:
    value = non_negative_float(text)
    if value == 0.0:
        raise argparse.ArgumentTypeError("must be > 0 (a massless swashplate has no natural frequencies)")
    return value


def _write_json(path: Path, payload: dict) -> int:
    write_text_atomic(path, json.dumps(payload, indent=2) + "\n")
    print(f"wrote {path}")
    return 0


def _cli_servo_loads(args) -> int:
    check_output_file(args.json, "--json")
    params = load_parameters(args.parameters)
    table = load_pitch_link_loads(args.pitch_link_loads)
    if table.provenance is None:
        print(f"rotor-exudyn: note: {table.source} has no '# provenance:' comment (recommended)", file=sys.stderr)
    solution = solve_servo_loads(build_dynamics(params, args.mass_kg, args.rotation_terms), params, table.load_N)
    n_max = min(24, (table.load_N.size - 1) // 2)
    names = ("R_f_N", "R_l_N", "R_a_N")
    payload = {"mass_kg": args.mass_kg, "rotation_terms": args.rotation_terms, "pitch_link_loads": str(table.source),
               "provenance": table.provenance, "psi_deg": np.degrees(solution.psi_rad).tolist()}
    payload.update({name: solution.servo_loads_N[:, s].tolist() for s, name in enumerate(names)})
    payload["harmonics"] = {name: h.as_rows_deg() for name, h in zip(names, solution.servo_harmonics(n_max))}
    return _write_json(args.json, payload)


def _cli_frequencies(args) -> int:
    check_output_file(args.json, "--json")
    params = load_parameters(args.parameters)
    frequencies = natural_frequencies_per_rev(build_dynamics(params, args.mass_kg, args.rotation_terms))
    payload = {"mass_kg": args.mass_kg, "rotation_terms": args.rotation_terms, "omega_rad_s": params.omega_rad_s,
               "frequencies_per_rev": frequencies.tolist(),
               "frequencies_Hz": (frequencies * params.omega_rad_s / (2 * np.pi)).tolist(),
               "paper_per_rev": PAPER_FREQUENCIES_PER_REV.get(args.mass_kg)}
    return _write_json(args.json, payload)


def _cli_static(args) -> int:
    check_output_file(args.json, "--json")
    params = load_parameters(args.parameters)
    psi = np.arange(0.0, 360.0, 5.0) * DEG
    cases = {}
    for case in STATIC_CASES:
        response = static_response(case, psi, params)
        cases[case.name] = {"blade_azimuth_deg": np.degrees(response.blade_azimuth_rad).tolist(),
                            "stiffness_ft_lbf_per_deg": (response.stiffness_Nm_per_rad / FT_LBF_PER_DEG).tolist(),
                            "max_abs_servo_deflection_m": float(np.max(np.abs(response.servo_deflection_m)))}
    payload = {"root_spring_ft_lbf_per_deg": params.root_spring_Nm_per_rad / FT_LBF_PER_DEG, "cases": cases}
    return _write_json(args.json, payload)
