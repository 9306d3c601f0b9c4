"""UH-60A counters 8534 and 9017 on the three formulations, and the multibody mesh (seed paper Fig. 13).

Problem
    One flight case, the same blade file, trim targets, damping and output stations, on the
    multibody blade with 20, 40 and 60 elements, the full classical FEM (20 cubic elements) and the
    modal FEM (10 modes plus the static corrections). Reported per station and load: the peak to peak
    and the 1-5/rev harmonics of each run, and their differences (``analysis.comparison``), relative
    to the full FEM (the best-converged discretisation, whose cubic elements converge as h^4) and to
    the 20-element multibody blade (the default). The multibody mesh whose 3-5/rev loads no longer
    move is the one to trust; the rest of the difference is the formulations' own.

    Intended modelling differences (docs/formulation_comparison.md): the swept tip as a c.g. offset
    from a straight elastic axis in the FEM; a pitch-link spring on the horn against the equivalent
    root torsion spring; the damper along its deforming line against a fixed load at the undeformed
    geometry; geometrically exact against second-order kinematics; the modal FEM's constant
    coefficients.

Source
    The bundled flight cases; their airloads and damper forces are SYNTHETIC stand-ins (their files
    say so): the tables compare the formulations with each other, not with flight data.

Run: ``python -m rotor_exudyn.validation.uh60a_formulations [c8534|c9017 ...] [--json PATH]`` (about
five minutes per flight on a 2-core machine).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

from rotor_exudyn.airloads import load_flight_case
from rotor_exudyn.analysis.comparison import differences, group_differences
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.inputs import load_case
from rotor_exudyn.run import run_flight

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"
MULTIBODY_ELEMENTS = (20, 40, 60)


def runs(flight_name: str, settings: FlightSettings = FlightSettings(progress=False)) -> dict:
    """name -> FlightRun for every run of the module doc."""
    blade = load_case(DATA / "blade.toml")
    flight = load_flight_case(DATA / flight_name / "case.toml")
    out = {}
    for elements in MULTIBODY_ELEMENTS:
        case = dataclasses.replace(blade, blade=dataclasses.replace(blade.blade, elements=elements))
        out[f"multibody {elements}"] = run_flight(case, flight, "multibody", settings)
    out["fem"] = run_flight(blade, flight, "fem", settings)
    out["modal"] = run_flight(blade, flight, "modal", settings)
    return out


def summarise(flight_runs: dict) -> dict:
    """Per run: convergence and cost; per reference: each run's largest difference per load,
    relative to the reference's group scale (largest peak to peak of that load over the stations)."""
    loads = {name: run.solution.loads[0] for name, run in flight_runs.items()}
    first = next(iter(flight_runs.values())).solution
    result = {"inputs_provenance": first.provenance, "synthetic_inputs": first.synthetic_inputs,
              "runs": {name: {"converged": run.solution.converged, "revolutions": run.solution.revolutions,
                              "wall_s": run.solution.wall_s, "s_per_rev": run.solution.wall_s / run.solution.revolutions}
                       for name, run in flight_runs.items()}}
    for reference in ("fem", "multibody 20"):
        result[f"against {reference}"] = {name: group_differences(other, loads[reference])
                                          for name, other in loads.items() if name != reference}
        result[f"stations against {reference}"] = [row.as_json() | {"peak_to_peak": row.peak_to_peak}
                                                   for row in differences(loads, reference) if row.formulation != reference]
    return result


def print_summary(flight_name: str, result: dict) -> None:
    print(f"\n{flight_name}" + (" (SYNTHETIC inputs, not flight data)" if result["synthetic_inputs"] else ""))
    for name, run in result["runs"].items():
        print(f"  {name:13s} {'converged' if run['converged'] else 'NOT CONVERGED'} after {run['revolutions']:3d} revolutions, "
              f"{run['wall_s']:6.1f} s ({run['s_per_rev']:.2f} s/rev)")
    for reference in ("fem", "multibody 20"):
        print(f"  largest difference from the {reference}, % of the load's largest peak to peak over the stations")
        print(f"  {'run':13s} {'load':16s} {'p-p':>6s} " + " ".join(f"{n}/rev".rjust(6) for n in range(1, 6)))
        for name, quantities in result[f"against {reference}"].items():
            for quantity, values in quantities.items():
                cells = " ".join(f"{100 * v:6.2f}" for v in values["harmonics"])
                print(f"  {name:13s} {quantity:16s} {100 * values['peak_to_peak']:6.2f} {cells}")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("flights", nargs="*", default=["c8534", "c9017"], help="flight folders under data/uh60a")
    parser.add_argument("--json", type=Path, help="write the results as JSON")
    args = parser.parse_args(argv)
    results = {}
    for flight_name in args.flights:
        results[flight_name] = summarise(runs(flight_name))
        print_summary(flight_name, results[flight_name])
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
