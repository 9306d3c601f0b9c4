"""Run a flight case on a structural formulation and write the results: the application layer.

``run_flight(blade_case, flight_case, formulation)`` loads and cross-checks the two files, builds
the formulation's model with the damping the flight case states, and marches it with the flight
pipeline (``rotor_exudyn.flight``). ``write_run`` writes the common outputs of any formulation:
the CSV tables and figures of ``BladeLoads`` and the JSON summary. Nothing here depends on the
UH-60A: the files given are the files used.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from rotor_exudyn.atomic import write_text_atomic
from rotor_exudyn.airloads import AirloadField, FlightCase, integrate_rotor, load_flight_case
from rotor_exudyn.analysis.blade_loads import summary_stations, write_blade_loads
from rotor_exudyn.analysis.harmonics import harmonics
from rotor_exudyn.flight import (
    FlightInputsInfo, FlightInterrupted, FlightSettings, FlightSolution, FlightSolutionError, TrimTarget, damper_force,
    flight_airloads, solve_flight,
)
from rotor_exudyn.fem.formulation import FemFormulation, FemInputs, FemSolverSettings
from rotor_exudyn.flight.rotor_newton_picard import RotorNewtonPicard
from rotor_exudyn.flight.newton_picard import LINEARISED_REVOLUTION, ModalCoordinates, NewtonPicard
from rotor_exudyn.inputs import CaseError, RotorCase, load_case
from rotor_exudyn.multibody.formulation import MultibodyFormulation, MultibodySolverSettings
from rotor_exudyn.analysis.servo_loads import SERVOS, ServoLoads, write_servo_loads
from rotor_exudyn.inputs.swashplate import check_rotor_case
from rotor_exudyn.multibody.loads import BladeInputs, PitchLinkControl, ServoControl
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor
from rotor_exudyn.multibody.swashplate import SwashplateCoupling
from rotor_exudyn.swashplate.static import collective_stiffness_share
from rotor_exudyn.plots import plot_servo_loads, write_blade_load_plots

FORMULATIONS = ("multibody", "fem", "modal")
# Coupled modes kept by the modal FEM (the seed paper's first 10).
MODAL_MODES = 10
# Radius and rotor speed of the blade file and the flight file must agree to this fraction.
CONSISTENCY_RTOL = 1e-3
# The airloads' integrated thrust must match the flight's weight to this fraction. Thrust and
# weight differ in flight by the fuselage download, the disc tilt and the measurement (a few to
# about 15 %); a unit slip (kN/m under N/m headers) is a factor of 1000.
THRUST_WEIGHT_MARGIN = 0.3
# Floquet multipliers of the modal FEM reported in summary.json for a Newton-Picard run.
NEWTON_PICARD_REPORTED = 8


@dataclass(frozen=True)
class ThrustCheck:
    """The airloads' thrust against the flight's weight (``check_thrust``)."""

    thrust_N: float
    weight_N: float
    margin: float
    enforced: bool      # False when the user opted out

    @property
    def ratio(self) -> float:
        return self.thrust_N / self.weight_N


@dataclass(frozen=True)
class FlightRun:
    """A flight solution with what went in."""

    rotor_case: RotorCase
    flight: FlightCase
    settings: FlightSettings
    solution: FlightSolution
    thrust: ThrustCheck
    swashplate: SwashplateCoupling | None = None   # the plate the pitch links ride on, if any
    servo_loads: ServoLoads | None = None          # its servo loads in the last revolution
    multipliers: np.ndarray | None = None          # Newton-Picard: its map's Floquet multipliers, largest first
    multipliers_of: str | None = None              # whose map: "modal FEM", "blade (linearised)" or "rotor on the plate, quarter revolution (linearised)"


class FlightRunError(RuntimeError):
    """The solver failed; ``partial`` is the run up to the last complete revolution (or None)."""

    def __init__(self, message: str, partial: FlightRun | None):
        super().__init__(message)
        self.partial = partial


class FlightRunInterrupted(FlightRunError):
    """The user interrupted the run; ``partial`` as for ``FlightRunError``."""


def run_flight(rotor_case: RotorCase | str | Path, flight: FlightCase | str | Path, formulation: str = "multibody",
               settings: FlightSettings = FlightSettings(), blades: int = 1, check_thrust_weight: bool = True,
               swashplate: SwashplateCoupling | None = None) -> FlightRun:
    """``blades`` blades of ``rotor_case`` under ``flight``, trimmed and marched to periodic.

    ``check_thrust_weight`` False accepts airloads whose thrust disagrees with the weight (the
    check's result is recorded in the run either way). With ``swashplate`` every blade of the
    rotor (multibody only) rides on the swashplate-servo subsystem, trimmed by the three servo
    extensions; the swashplate file must state the rotor case's pitch links.

    Raises
    ------
    CaseError
        For inconsistent files (radius, rotor speed, blade count, a damper force without damper
        geometry) and airloads whose thrust is not the flight's weight within the margin.
    FlightRunError
        When the solver fails (``FlightRunInterrupted`` on Ctrl-C), with the revolutions completed.
    """
    rotor_case = rotor_case if isinstance(rotor_case, RotorCase) else load_case(rotor_case)
    flight = flight if isinstance(flight, FlightCase) else load_flight_case(flight)
    check_consistent(rotor_case, flight)
    thrust = check_thrust(flight, enforce=check_thrust_weight)
    if swashplate is not None:
        if formulation != "multibody":
            raise ValueError(f"the swashplate couples the multibody rotor, not the {formulation} formulation")
        check_rotor_case(swashplate.params, rotor_case)
        blades = rotor_case.rotor.blades
    if formulation == "multibody" and not rotor_case.root.states_pitch_link:
        # Without a link the trim has nothing to move: it would step on a zero horn arm for every
        # revolution there is (measured: 14.6 deg of trim error left after 40).
        raise CaseError(rotor_case.source, "root", "the multibody flight imposes the controls through the pitch link: "
                        "give pitch_horn_arm_m and control_stiffness_Nm_per_rad > 0")
    corrected = settings.periodic_method == "newton-picard"
    if corrected and formulation != "multibody":
        raise ValueError(f"newton-picard corrects the multibody formulation, not the {formulation} formulation")
    model = build_formulation(formulation, rotor_case, flight, settings, blades, swashplate)
    target = TrimTarget.from_controls(flight.spec.controls)
    accelerator = newton_picard(model, rotor_case, flight, settings, target) if corrected else None

    def finished(solution: FlightSolution) -> FlightRun:
        servo = getattr(model, "last_servo_loads", None)
        multipliers = None if accelerator is None else accelerator.multipliers
        source = None if accelerator is None else accelerator.map_source
        return FlightRun(rotor_case, flight, settings, solution, thrust, swashplate, servo, multipliers, source)

    try:
        solution = solve_flight(model, target, settings, inputs_info(flight), accelerator)
    except FlightSolutionError as error:
        partial = None if error.partial is None else finished(error.partial)
        kind = FlightRunInterrupted if isinstance(error, FlightInterrupted) else FlightRunError
        raise kind(str(error), partial) from error
    finally:
        if isinstance(model, MultibodyFormulation):
            model.close()
    return finished(solution)


def check_thrust(flight: FlightCase, enforce: bool = True, margin: float = THRUST_WEIGHT_MARGIN) -> ThrustCheck:
    """The airloads' integrated thrust against the flight's weight; outside ``margin`` an error."""
    spec = flight.spec
    field = AirloadField.from_grid(flight.airloads, spec.rotor, spec.moment_axis)
    check = ThrustCheck(integrate_rotor(field, spec).thrust_N, spec.flight.weight_N, margin, enforce)
    if enforce and not abs(check.ratio - 1.0) <= margin:
        raise CaseError(flight.airloads.source, "", f"the airloads' thrust {check.thrust_N:.6g} N is {check.ratio:.3g} times the "
                        f"flight's weight_N {check.weight_N:.6g} N of {spec.source} (allowed {margin:.0%}): are the units N/m "
                        "and N m/m? (--allow-thrust-mismatch accepts it and records it)")
    return check


def build_formulation(name: str, rotor_case: RotorCase, flight: FlightCase, settings: FlightSettings, blades: int,
                      swashplate: SwashplateCoupling | None = None, multibody_solver: MultibodySolverSettings | None = None):
    """The named formulation's model of ``rotor_case`` driven by ``flight``'s inputs.

    ``multibody_solver`` None: Exudyn's default settings (``MultibodySolverSettings``), with which the
    march and Newton-Picard alike integrate.
    """
    if name not in FORMULATIONS:
        raise ValueError(f"unknown formulation {name!r}: one of {', '.join(FORMULATIONS)}")
    try:
        return _build(name, rotor_case, flight, settings, blades, swashplate, multibody_solver)
    except CaseError:
        raise
    except ValueError as error:
        # What a formulation cannot model in these files (hinge damping on a hingeless root, an FEM
        # without a control spring, ...): an input error, reported against the files.
        raise CaseError(rotor_case.source, "", f"{error} (flight case {flight.spec.source}, formulation {name})") from error


def _build(name: str, rotor_case: RotorCase, flight: FlightCase, settings: FlightSettings, blades: int,
           swashplate: SwashplateCoupling | None = None, multibody_solver: MultibodySolverSettings | None = None):
    if name in ("fem", "modal"):
        if blades != 1:
            raise ValueError(f"the {name} formulation models one blade in the rotating frame, not {blades}")
        solver = FemSolverSettings(modes=MODAL_MODES if name == "modal" else None)
        inputs = FemInputs(airloads=flight_airloads(flight), damper_force_N=damper_force(flight))
        return FemFormulation(rotor_case, inputs, flight.spec.damping, settings, solver)
    model = build_rotor(rotor_case, MultibodyOptions(damping=flight.spec.damping), blades=blades, swashplate=swashplate)
    control = PitchLinkControl() if swashplate is None else ServoControl()
    inputs = BladeInputs(control=control, damper_force_N=damper_force(flight), airloads=flight_airloads(flight))
    return MultibodyFormulation(model, inputs, settings, multibody_solver or MultibodySolverSettings())


class NoModalMap(CaseError):
    """The modal FEM cannot model the blade, so Newton-Picard has no map to start from."""


def newton_picard(model: MultibodyFormulation, rotor_case: RotorCase, flight: FlightCase, settings: FlightSettings,
                  target: TrimTarget) -> NewtonPicard | RotorNewtonPicard:
    """The Newton-Picard corrector of a multibody rotor. A single blade starts from the modal
    FEM's one-revolution map of the same blade and flight and replaces it by its own, linearised
    along its third corrected revolution; the rotor on the swashplate corrects every blade and the
    plate every quarter revolution with its own quarter map (``RotorNewtonPicard``), whose modal
    coordinates are the modal FEM's.

    On the swashplate the FEM's root spring is the control system as the blades see it pitching
    together: the pitch link in series with the plate and servos (``collective_stiffness_share``,
    0.67 of the link alone), so that its modes are those of a blade on that control system.
    """
    plate = model.model.swashplate
    if plate is not None:
        root = rotor_case.root
        stiffness = root.control_stiffness_Nm_per_rad * collective_stiffness_share(plate.coupling.params)
        rotor_case = replace(rotor_case, root=replace(root, control_stiffness_Nm_per_rad=stiffness))
    try:
        fem = build_formulation("modal", rotor_case, flight, replace(settings, progress=False), 1)
    except CaseError as error:   # a blade the modal FEM cannot model has no map to correct with
        raise NoModalMap(error.path, error.where, f"{error.problem}: --periodic newton-picard corrects the blade with "
                         "the modal FEM's one-revolution map") from error
    if plate is not None:
        return RotorNewtonPicard(model, ModalCoordinates(*fem.modal_basis(target), rotor_case.rotor.omega_rad_s))
    revolution_map = fem.revolution_map(target, model.model.blades[0].azimuth_offset_rad)
    return NewtonPicard(model, revolution_map, linearised_revolution=LINEARISED_REVOLUTION)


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
    if rotor_case.rotor.blades != spec.rotor.blades:
        raise CaseError(rotor_case.source, "rotor.blades", f"differs from the flight case {spec.source} ({spec.rotor.blades})",
                        rotor_case.rotor.blades)
    if rotor_case.root.lag_damper_hub_point_m is None:
        # The flight case carries a damper force; without the damper's geometry it would be dropped.
        raise CaseError(rotor_case.source, "[root]",
                        f"the flight case {spec.source} has a lag-damper force but [root] gives no "
                        "lag_damper_hub_point_m / lag_damper_blade_radius_m to apply it along")


def inputs_info(flight: FlightCase) -> FlightInputsInfo:
    provenance = f"airloads: {flight.airloads.provenance.text}; damper: {flight.damper.provenance.text}"
    return FlightInputsInfo(provenance, flight.airloads.provenance.is_synthetic or flight.damper.provenance.is_synthetic)


# --- outputs -----------------------------------------------------------------------------------

FORMULATION_TITLES = {"multibody": "multibody (Exudyn)", "fem": "full FEM", "modal": f"modal FEM ({MODAL_MODES} modes)"}
FORMULATION_DESCRIPTIONS = {
    "multibody": "multibody (Exudyn geometrically exact beam)",
    "fem": "full FEM (classical second-order nonlinear beam, root torsion spring)",
    "modal": f"modal FEM (first {MODAL_MODES} coupled modes about the steady state)",
}


def title(run: FlightRun) -> str:
    """Plot title: SYNTHETIC first when any input is a stand-in."""
    label = "SYNTHETIC inputs (not flight data) - " if run.solution.synthetic_inputs else ""
    plate = "" if run.swashplate is None else f", {len(run.solution.loads)} blades on the swashplate ({run.swashplate.mass_kg:g} kg)"
    return f"{label}{run.flight.spec.name}, {FORMULATION_TITLES.get(run.solution.formulation, run.solution.formulation)}{plate}"


def _degrees(values) -> dict:
    return dict(zip(("theta_0", "theta_1c", "theta_1s"), (float(v) for v in np.degrees(values))))


def _shown(path: Path) -> str:
    """A path as outputs show it: relative to the working directory when below it, else its name
    (no absolute paths, so that identical runs write identical files)."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return Path(path).name


def status(run: FlightRun, failure: str | None = None) -> str | None:
    """"PARTIAL (...)" or "NOT CONVERGED" for results that are not a converged solution, else None."""
    if failure is not None:
        return f"PARTIAL: {failure}"
    return None if run.solution.converged else "NOT CONVERGED"


def summary(run: FlightRun, failure: str | None = None) -> dict:
    """The JSON summary of the ``run`` command: results only, the same for identical runs."""
    solution = run.solution
    loads = solution.loads[0]
    damping = run.flight.spec.damping
    data = {
        "case": run.flight.spec.name,
        "status": status(run, failure) or "converged",
        "flight_case_file": _shown(run.flight.spec.source),
        "blade_file": _shown(run.rotor_case.source),
        "formulation": FORMULATION_DESCRIPTIONS.get(solution.formulation, solution.formulation),
        "inputs_provenance": solution.provenance,
        "synthetic_inputs": solution.synthetic_inputs,
        "converged": solution.converged,
        "revolutions": solution.revolutions,
        "periodic_change": solution.last_change,
        "estimated_error": solution.estimated_error if np.isfinite(solution.estimated_error) else None,
        "periodic_tolerance": run.settings.periodic_tolerance,
        "error_tolerance": run.settings.error_tolerance,
        "periodic_method": run.settings.periodic_method,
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
        "thrust_check": {"airload_thrust_N": run.thrust.thrust_N, "weight_N": run.thrust.weight_N,
                         "ratio": run.thrust.ratio, "margin": run.thrust.margin, "enforced": run.thrust.enforced},
    }
    if solution.formulation == "multibody":
        data["threads"], data["processes"] = run.settings.threads, run.settings.processes
    data["blades"] = len(solution.loads)
    if len(solution.loads) > 1:
        data["per_blade"] = [_blade_summary(k, blade) for k, blade in enumerate(solution.loads, start=1)]
    if run.swashplate is not None:
        data["swashplate"] = swashplate_summary(run)
    if run.servo_loads is not None:
        data["servo_loads_N"] = run.servo_loads.summary()
    if run.multipliers is not None:
        # One of each complex pair, largest first: what the correction solved for and what it left to the march.
        pairs = [m for m in run.multipliers if m.imag >= 0.0][:NEWTON_PICARD_REPORTED]
        data["newton_picard_multipliers"] = [{"magnitude": float(abs(m)), "cycles_per_rev": float(np.angle(m) / (2.0 * np.pi))}
                                             for m in pairs]
        # The blade's own map is a projection on the FEM's 24 coordinates: its lag multiplier (0.99-1.001 on the
        # UH-60A flights) is not the blade's decay (0.86-0.96 a revolution, measured; docs/periodic_solution.md).
        data["newton_picard_map"] = run.multipliers_of
    if failure is not None:
        data["failure"] = failure
    if solution.trim is not None:
        trim = solution.trim
        data["root_pitch_deg"] = _degrees(trim.achieved_rad)
        data["root_pitch_target_deg"] = _degrees(trim.target.as_array())
        names = ("0", "1c", "1s") if run.swashplate is None else tuple(f"{servo}_servo" for servo in SERVOS)
        data["trim_controls"] = {"unit": trim.control_unit, **dict(zip(names, (float(c) for c in trim.controls)))}
    return data


def _blade_summary(number: int, loads) -> dict:
    """One blade's pitch-link load and root pitch: what tells the blades of a rotor apart."""
    pitch = harmonics(loads.root_pitch_rad, 1)
    return {"blade": number,
            "pitch_link_load_N": {"steady": float(loads.pitch_link_N.mean()), "peak_to_peak": float(np.ptp(loads.pitch_link_N))},
            "root_pitch_deg": {"steady": float(np.degrees(pitch.steady)), "amplitude_1_per_rev": float(np.degrees(pitch.amplitude[1]))}}


def swashplate_summary(run: FlightRun) -> dict:
    coupling = run.swashplate
    return {"parameters_file": _shown(coupling.params.source), "mass_kg": coupling.mass_kg,
            "rotation_terms": coupling.rotation_terms.value,
            "pitch_link_lean_deg": float(np.degrees(coupling.params.pitch_link.inclination_rad))}


def run_info(run: FlightRun) -> dict:
    """What differs between identical runs: wall time, iterations, where the files were."""
    solution = run.solution
    return {
        "flight_case_file": str(run.flight.spec.source), "blade_file": str(run.rotor_case.source),
        "wall_s": solution.wall_s, "s_per_revolution": solution.wall_s / max(solution.revolutions, 1),
        "newton_iterations_per_step": solution.newton_iterations_per_step,
    }


def write_run(run: FlightRun, out: Path, failure: str | None = None) -> list[Path]:
    """CSV tables, PNG figures, ``summary.json`` and ``run_info.json`` of one run into ``out``.

    ``failure`` says why the run stopped early. Results that are not a converged solution say so
    (PARTIAL or NOT CONVERGED) in every plot title, a comment line of every CSV and the summary.
    """
    loads = run.solution.loads[0]
    marker = status(run, failure)
    paths = write_blade_loads(loads, out, run.solution.provenance, marker)
    label = title(run) if marker is None else f"{title(run)} - {'PARTIAL' if failure else marker}"
    paths += write_blade_load_plots(loads, label, out)
    if len(run.solution.loads) > 1:
        paths.append(_write_blades_table(run, out, marker))
    if run.servo_loads is not None:
        paths += _write_swashplate_files(run, out, marker)
    for name, data in (("summary.json", summary(run, failure)), ("run_info.json", run_info(run))):
        path = out / name
        path.write_text(json.dumps(data, indent=2) + "\n")
        paths.append(path)
    return paths


def _write_swashplate_files(run: FlightRun, out: Path, marker: str | None) -> list[Path]:
    """``servo_loads.csv``, ``servo_loads.png`` and ``pitch_link_load.csv``: blade 1's pitch-link
    load as the plate carries it, the vertical component of the link's force at its foot, steady
    value included, in the format ``swashplate servo-loads --pitch-link-loads`` reads."""
    note = run.solution.provenance if marker is None else f"{marker}; {run.solution.provenance}"
    paths = [write_servo_loads(run.servo_loads, out / "servo_loads.csv", note)]
    pull = run.servo_loads.pitch_link_pull_N[:, 0]
    lines = [f"# provenance: blade 1's pitch-link load of this run ({FORMULATION_TITLES.get(run.solution.formulation, run.solution.formulation)}, "
             f"{run.flight.spec.name}): the vertical pull on the swashplate (the link leans "
             f"{np.degrees(run.swashplate.params.pitch_link.inclination_rad):.2f} deg at rest); {note}",
             "psi_deg,P_N"]
    lines += [f"{np.degrees(psi):.6f},{value:.6f}" for psi, value in zip(run.servo_loads.psi_rad, pull)]
    path = out / "pitch_link_load.csv"
    write_text_atomic(path, "\n".join(lines) + "\n")
    figure = out / "servo_loads.png"
    label = title(run) if marker is None else f"{title(run)} - {marker.split(':')[0]}"
    plot_servo_loads(run.servo_loads, label).savefig(figure, dpi=110)
    return paths + [path, figure]


def _write_blades_table(run: FlightRun, out: Path, marker: str | None) -> Path:
    """``blades.csv``: every blade's root angles and pitch-link load, each on its own azimuth."""
    note = run.solution.provenance if marker is None else f"{marker}; {run.solution.provenance}"
    blades = run.solution.loads
    names = [f"blade_{k}_{quantity}" for k in range(1, len(blades) + 1)
             for quantity in ("root_flap_deg", "root_lag_deg", "root_pitch_deg", "pitch_link_N")]
    lines = [f"# provenance: {note}", "# each blade's samples at its own azimuth psi_k = psi_deg", "psi_deg," + ",".join(names)]
    for j, psi in enumerate(blades[0].psi_rad):
        values = [v for b in blades for v in (np.degrees(b.root_flap_rad[j]), np.degrees(b.root_lag_rad[j]),
                                              np.degrees(b.root_pitch_rad[j]), b.pitch_link_N[j])]
        lines.append(f"{np.degrees(psi):.6f}," + ",".join(f"{v:.6f}" for v in values))
    path = out / "blades.csv"
    write_text_atomic(path, "\n".join(lines) + "\n")
    return path
