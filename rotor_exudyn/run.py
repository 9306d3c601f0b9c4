"""Run a flight case on a structural formulation and write the results: the application layer.

``run_flight(blade_case, flight_case, formulation)`` loads and cross-checks the two files, builds
the formulation's model with the damping the flight case states, and marches it with the flight
pipeline (``rotor_exudyn.flight``). ``write_run`` writes the common outputs of any formulation:
the CSV tables and figures of ``BladeLoads`` and the JSON summary. Nothing here depends on the
UH-60A: the files given are the files used.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.airloads import FlightCase, load_flight_case
from rotor_exudyn.analysis.blade_loads import summary_stations, write_blade_loads
from rotor_exudyn.analysis.harmonics import harmonics
from rotor_exudyn.flight import (
    FlightInputsInfo, FlightSettings, FlightSolution, FlightSolutionError, TrimTarget, damper_force, flight_airloads, solve_flight,
)
from rotor_exudyn.inputs import CaseError, RotorCase, load_case
from rotor_exudyn.plots import write_blade_load_plots

FORMULATIONS = ("multibody",)
# Radius and rotor speed of the blade file and the flight file must agree to this fraction.
CONSISTENCY_RTOL = 1e-3


@dataclass(frozen=True)
class FlightRun:
    """A flight solution with what went in."""

    rotor_case: RotorCase
    flight: FlightCase
    settings: FlightSettings
    solution: FlightSolution


class FlightRunError(RuntimeError):
    """The solver failed; ``partial`` is the run up to the last complete revolution (or None)."""

    def __init__(self, message: str, partial: FlightRun | None):
        super().__init__(message)
        self.partial = partial


def run_flight(rotor_case: RotorCase | str | Path, flight: FlightCase | str | Path, formulation: str = "multibody",
               settings: FlightSettings = FlightSettings(), blades: int = 1) -> FlightRun:
    """``blades`` blades of ``rotor_case`` under ``flight``, trimmed and marched to periodic.

    Raises
    ------
    CaseError
        For inconsistent files (radius, rotor speed, a damper force without damper geometry).
    FlightRunError
        When the solver fails, with the revolutions completed before the failure.
    """
    rotor_case = rotor_case if isinstance(rotor_case, RotorCase) else load_case(rotor_case)
    flight = flight if isinstance(flight, FlightCase) else load_flight_case(flight)
    check_consistent(rotor_case, flight)
    model = build_formulation(formulation, rotor_case, flight, settings, blades)
    target = TrimTarget.from_controls(flight.spec.controls)
    try:
        solution = solve_flight(model, target, settings, inputs_info(flight))
    except FlightSolutionError as error:
        partial = None if error.partial is None else FlightRun(rotor_case, flight, settings, error.partial)
        raise FlightRunError(str(error), partial) from error
    return FlightRun(rotor_case, flight, settings, solution)


def build_formulation(name: str, rotor_case: RotorCase, flight: FlightCase, settings: FlightSettings, blades: int):
    """The named formulation's model of ``rotor_case`` driven by ``flight``'s inputs."""
    if name not in FORMULATIONS:
        raise ValueError(f"unknown formulation {name!r}: one of {', '.join(FORMULATIONS)}")
    from rotor_exudyn.multibody.formulation import MultibodyFormulation
    from rotor_exudyn.multibody.loads import BladeInputs, PitchLinkControl
    from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor

    model = build_rotor(rotor_case, MultibodyOptions(damping=flight.spec.damping), blades=blades)
    inputs = BladeInputs(control=PitchLinkControl(), damper_force_N=damper_force(flight), airloads=flight_airloads(flight))
    return MultibodyFormulation(model, inputs, settings)


def check_consistent(rotor_case: RotorCase, flight: FlightCase) -> None:
    """The flight's rotor must be the structural model's rotor, and its damper force appliable."""
    spec = flight.spec
    for name, structural, flown, unit in (
        ("radius_m", rotor_case.rotor.radius_m, spec.rotor.radius_m, "m"),
        ("omega_rad_s", rotor_case.rotor.omega_rad_s, spec.flight.omega_rad_s, "rad/s"),
    ):
        if abs(structural - flown) > CONSISTENCY_RTOL * abs(structural):
            raise CaseError(rotor_case.source, f"rotor.{name}",
                            f"differs from the flight case {spec.source} ({flown} {unit})", structural)
    if rotor_case.root.lag_damper_hub_point_m is None:
        # The flight case carries a damper force; without the damper's geometry it would be dropped.
        raise CaseError(rotor_case.source, "[root]",
                        f"the flight case {spec.source} has a lag-damper force but [root] gives no "
                        "lag_damper_hub_point_m / lag_damper_blade_radius_m to apply it along")


def inputs_info(flight: FlightCase) -> FlightInputsInfo:
    provenance = f"airloads: {flight.airloads.provenance.text}; damper: {flight.damper.provenance.text}"
    return FlightInputsInfo(provenance, flight.airloads.provenance.is_synthetic or flight.damper.provenance.is_synthetic)


# --- outputs -----------------------------------------------------------------------------------

FORMULATION_TITLES = {"multibody": "multibody (Exudyn)"}
FORMULATION_DESCRIPTIONS = {"multibody": "multibody (Exudyn geometrically exact beam)"}


def title(run: FlightRun) -> str:
    """Plot title: SYNTHETIC first when any input is a stand-in."""
    label = "SYNTHETIC inputs (not flight data) - " if run.solution.synthetic_inputs else ""
    return f"{label}{run.flight.spec.name}, {FORMULATION_TITLES.get(run.solution.formulation, run.solution.formulation)}"


def _degrees(values) -> dict:
    return dict(zip(("theta_0", "theta_1c", "theta_1s"), (float(v) for v in np.degrees(values))))


def summary(run: FlightRun) -> dict:
    """The JSON summary of the ``run`` command."""
    solution = run.solution
    loads = solution.loads[0]
    damping = run.flight.spec.damping
    data = {
        "case": run.flight.spec.name,
        "flight_case_file": str(run.flight.spec.source),
        "blade_file": str(run.rotor_case.source),
        "formulation": FORMULATION_DESCRIPTIONS.get(solution.formulation, solution.formulation),
        "inputs_provenance": solution.provenance,
        "synthetic_inputs": solution.synthetic_inputs,
        "converged": solution.converged,
        "revolutions": solution.revolutions,
        "periodic_change": solution.last_change,
        "estimated_error": solution.estimated_error if np.isfinite(solution.estimated_error) else None,
        "periodic_tolerance": run.settings.periodic_tolerance,
        "damping": {"flap_ratio": damping.flap_ratio, "lag_ratio": damping.lag_ratio, "structural_ratio": damping.structural_ratio,
                    "structural_frequency_per_rev": damping.structural_frequency_per_rev},
        "root_angles_deg": {
            name: {"steady": float(np.degrees(values.mean())),
                   "harmonics": [[n, float(np.degrees(a)), p] for n, a, p in harmonics(values, 10).as_rows_deg()]}
            for name, values in (("flap", loads.root_flap_rad), ("lag", loads.root_lag_rad), ("pitch", loads.root_pitch_rad))
        },
        "pitch_link_load_N": {"steady": float(loads.pitch_link_N.mean()), "peak_to_peak": float(np.ptp(loads.pitch_link_N)),
                              "harmonics": harmonics(loads.pitch_link_N, 10).as_rows_deg()},
        "stations": summary_stations(loads),
        "wall_s": solution.wall_s,
        "s_per_revolution": solution.wall_s / max(solution.revolutions, 1),
        "newton_iterations_per_step": solution.newton_iterations_per_step,
    }
    if solution.trim is not None:
        trim = solution.trim
        data["root_pitch_deg"] = _degrees(trim.achieved_rad)
        data["root_pitch_target_deg"] = _degrees(trim.target.as_array())
        data["trim_controls"] = {"unit": trim.control_unit, **dict(zip(("0", "1c", "1s"), (float(c) for c in trim.controls)))}
    return data


def write_run(run: FlightRun, out: Path, json_path: Path | None = None, failure: str | None = None) -> list[Path]:
    """CSV tables, PNG figures and the JSON summary of one run (``failure``: why it stopped early)."""
    loads = run.solution.loads[0]
    paths = write_blade_loads(loads, out, run.solution.provenance)
    label = title(run) if failure is None else f"{title(run)} - PARTIAL (Newton failed)"
    paths += write_blade_load_plots(loads, label, out)
    data = summary(run)
    if failure is not None:
        data["failure"] = failure
    target = json_path or out / "summary.json"
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(json.dumps(data, indent=2))
    paths.append(target)
    return paths
