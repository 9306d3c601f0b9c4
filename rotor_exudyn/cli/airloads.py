"""Command-line glue for flight cases: ``rotor-exudyn airloads`` and ``synth-airloads``.

``airloads CASE.toml [--json PATH] [--plots DIR] [--harmonics N]``
    Loads and checks the case and its data files, prints and writes the integrated quantities.
``synth-airloads CASE.toml [--out-dir DIR]``
    Writes the labelled synthetic airload and damper files (by default over the ones the case
    references), then reads them back through the loader and prints their integrated quantities.

Input errors propagate as :class:`CaseError`; ``rotor_exudyn.cli.main`` turns them into a
message and exit status 2. The physics lives in :mod:`rotor_exudyn.airloads` and
:mod:`rotor_exudyn.airloads.synthetic`.
"""
from __future__ import annotations

import json
from pathlib import Path

from rotor_exudyn.airloads import (
    AirloadField,
    AirloadGrid,
    FlightCaseSpec,
    RotorIntegrals,
    integrate_rotor,
    load_airload_grid,
    load_damper_force,
    load_flight_case,
    load_flight_case_spec,
)
from rotor_exudyn.atomic import atomic_folder, write_text_atomic
from rotor_exudyn.cli.common import UsageError, bounded_int, check_output_dir, check_output_file
from rotor_exudyn.conventions import DEG
from rotor_exudyn.airloads.synthetic import generate, load_synthetic_spec, write_synthetic


def add_cli(commands) -> None:
    """Register the two sub-commands on an ``argparse`` sub-parser collection."""
    check = commands.add_parser("airloads", help="check a flight case's airload and damper files "
                                "and print their integrated rotor quantities")
    check.add_argument("case", type=Path, help="flight-case TOML file")
    check.add_argument("--json", metavar="PATH", type=Path, help="write the integrated quantities to this file")
    check.add_argument("--plots", metavar="DIR", type=Path, help="folder for airload and damper plots")
    check.add_argument("--harmonics", metavar="N", type=bounded_int(0, 180), help="Fourier harmonics kept in azimuth, "
                       "at most what the grid resolves [all the grid resolves]")
    check.set_defaults(handler=_airloads)

    synth = commands.add_parser("synth-airloads", help="write SYNTHETIC airload and damper files "
                                "for a flight case (blade-element model, not flight data)")
    synth.add_argument("case", type=Path, help="flight-case TOML file with a [synthetic] table")
    synth.add_argument("--out-dir", metavar="DIR", type=Path, help="folder for the files [the files the case references, "
                       "only with --overwrite]")
    synth.add_argument("--overwrite", action="store_true", help="replace the airload and damper files the case references")
    synth.set_defaults(handler=_synth_airloads)


def _airloads(args) -> int:
    if args.json is not None:
        check_output_file(args.json, "--json")
    if args.plots is not None:
        check_output_dir(args.plots, "--plots")
    case = load_flight_case(args.case)
    resolved = (case.airloads.psi_rad.size - 1) // 2
    if args.harmonics is not None and args.harmonics > resolved:
        raise UsageError(f"--harmonics {args.harmonics}: the {case.airloads.psi_rad.size} azimuths of "
                         f"{case.airloads.source} resolve at most {resolved}")
    field = AirloadField.from_grid(case.airloads, case.spec.rotor, case.spec.moment_axis,
                                   args.harmonics)
    integrals = integrate_rotor(field, case.spec)
    summary = integrals_json(case.spec, case.airloads, field, integrals,
                             case.damper.provenance.text)
    _print_summary(case.spec, summary)
    if args.json:
        write_text_atomic(args.json, json.dumps(summary, indent=2) + "\n")
        print(f"wrote {args.json}")
    if args.plots:
        # Imported here so that commands without plots do not pay for matplotlib.
        from rotor_exudyn.plots import write_flight_case_plots

        with atomic_folder(args.plots) as staging:
            names = [path.name for path in write_flight_case_plots(case, field, staging)]
        for name in names:
            print(f"wrote {args.plots / name}")
    return 0


def _synth_airloads(args) -> int:
    if args.out_dir is None and not args.overwrite:
        raise UsageError("synth-airloads writes over the airload and damper files the case references: give --overwrite, "
                         "or --out-dir DIR for new files")
    if args.out_dir is not None:
        check_output_dir(args.out_dir, "--out-dir")
    spec = load_flight_case_spec(args.case)
    result = generate(spec, load_synthetic_spec(spec.source))
    airload_path, damper_path = write_synthetic(result, args.out_dir)
    print(f"wrote {airload_path}\nwrote {damper_path}")
    trim = result.trim
    print(f"SYNTHETIC trim: disc tilt {trim.disc_tilt_rad / DEG:.3f} deg forward (the inflow was "
          f"adjusted, the controls are the paper's), beta_0 {trim.beta_0_rad / DEG:.3f} deg, "
          f"beta_1c {trim.beta_1c_rad / DEG:.3f} deg, beta_1s {trim.beta_1s_rad / DEG:.3f} deg")
    # Read back through the loader: what was written must pass the same checks as user data.
    grid = load_airload_grid(airload_path, spec.rotor)
    load_damper_force(damper_path)
    field = AirloadField.from_grid(grid, spec.rotor, spec.moment_axis)
    summary = integrals_json(spec, grid, field, integrate_rotor(field, spec),
                             result.damper.provenance.text)
    _print_summary(spec, summary)
    return 0


def integrals_json(spec: FlightCaseSpec, grid: AirloadGrid, field: AirloadField,
                   integrals: RotorIntegrals, damper_provenance: str) -> dict:
    """The integrated quantities as the JSON object the CLI writes."""
    return {
        "case": spec.name,
        "provenance": field.provenance.text,
        "damper_provenance": damper_provenance,
        "case_provenance": spec.provenance.text,
        "thrust_N": integrals.thrust_N,
        "CT_sigma": integrals.CT_sigma,
        "CW_sigma": integrals.CW_sigma,
        "hub_roll_moment_Nm": integrals.hub_roll_moment_Nm,
        "hub_pitch_moment_Nm": integrals.hub_pitch_moment_Nm,
        "torque_Nm": integrals.torque_Nm,
        "power_W": integrals.torque_Nm * spec.flight.omega_rad_s,
        "stations_r_over_R": (field.stations_m / spec.rotor.radius_m).tolist(),
        "azimuth_points": int(grid.psi_rad.size),
        "harmonics": field.series.n_harmonics,
        "signs": "thrust + up; roll + advancing (starboard) side down; pitch + nose up; "
                 "torque + supplied by the shaft",
    }


def _print_summary(spec: FlightCaseSpec, summary: dict) -> None:
    label = "SYNTHETIC " if summary["provenance"].lower().startswith("synthetic") else ""
    print(f"{spec.name}: {label}airloads ({summary['provenance']})")
    print(f"  thrust {summary['thrust_N']:.1f} N, C_T/sigma {summary['CT_sigma']:.5f} "
          f"(C_W/sigma {summary['CW_sigma']:.5f})")
    print(f"  hub roll moment {summary['hub_roll_moment_Nm']:.1f} N m (+ advancing side down), "
          f"hub pitch moment {summary['hub_pitch_moment_Nm']:.1f} N m (+ nose up)")
    print(f"  torque {summary['torque_Nm']:.1f} N m, power {summary['power_W'] / 1e3:.1f} kW")
