"""One flight pipeline for every structural formulation: settle, trim, march to periodic.

A formulation (the multibody blade, the full FEM, the modal FEM, the coupled rotor) implements
:class:`Formulation`: it advances its model by one revolution under given control harmonics and
extra settling damping, and returns the revolution's ``BladeLoads``. Everything else is here and
shared: the settling schedule, the trim to the root-pitch targets, the periodicity test with its
remaining-error estimate, progress, and the failure report with the revolutions completed.

Settling schedule (the damping a formulation adds on top of the rotor's own, ``settling_ratio``):

settle: ``settling_damping_ratio`` until the trim is within tolerance (at least
    ``settling_revolutions`` revolutions), so the start-up and every trim correction die out fast;
ramp: the settling damping halves every revolution for ``settling_revolutions`` revolutions (a
    sudden switch would start a new transient: near flap resonance the damped and undamped 1/rev
    responses differ);
nominal: only the rotor's own damping (``settling_ratio`` None); periodicity is judged from here on,
    so the settling damping never biases the answer.
"""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.flight.periodicity import PeriodicityMonitor
from rotor_exudyn.flight.solution import (
    FlightInterrupted, FlightSettings, FlightSolution, FlightSolutionError, FormulationFailure, TrimResult,
)
from rotor_exudyn.flight.trim import TrimTarget, pitch_harmonics, trim_step

# Live progress lines on a terminal: one every this many degrees of azimuth.
PROGRESS_EVERY_DEG = 30.0


class Formulation(Protocol):
    """A structural model that the flight pipeline can march (module doc).

    ``advance_revolution`` integrates one more revolution. ``controls`` are the formulation's own
    control harmonics (see ``control_unit``); ``settling_ratio`` is the extra settling damping for
    this revolution (fraction of critical) or None for the rotor's own damping only;
    ``on_azimuth(azimuth_deg)``, if given, is called now and then for progress. It raises
    ``FormulationFailure`` if its solver fails. A rotor on a swashplate also has
    ``last_servo_loads`` (``ServoLoads`` of the last revolution), which the periodicity test
    watches too.
    """

    name: str
    control_unit: str

    def initial_controls(self, target: TrimTarget) -> np.ndarray: ...

    def trim_jacobian(self, loads: BladeLoads) -> np.ndarray: ...

    def advance_revolution(self, controls: np.ndarray, settling_ratio: float | None,
                           on_azimuth: Callable[[float], None] | None = None) -> tuple[BladeLoads, ...]: ...

    @property
    def newton_iterations_per_step(self) -> float: ...


@dataclass(frozen=True)
class FlightInputsInfo:
    """What the outputs must say about the inputs: their provenance and whether any is synthetic."""

    provenance: str
    synthetic: bool


@dataclass
class _Schedule:
    """Settling phase bookkeeping (module doc)."""

    phase: str
    phase_start: int = 0


class PeriodicAccelerator(Protocol):
    """Corrections of the formulation's state towards its periodic state between revolutions at
    the rotor's own damping (``flight.newton_picard.NewtonPicard``). It takes over the trim there:
    ``finish_revolution`` returns a step whose ``control_step`` the pipeline applies."""

    settling_revolutions: int

    def begin_revolution(self) -> Callable[[float], None] | None:
        """Before a revolution; may return a hook the formulation calls at every step with the
        azimuth [deg]."""

    def finish_revolution(self, loads: BladeLoads, target: TrimTarget, trim_jacobian: np.ndarray): ...


def solve_flight(formulation: Formulation, target: TrimTarget | None, settings: FlightSettings = FlightSettings(),
                 inputs: FlightInputsInfo = FlightInputsInfo("not stated", False),
                 accelerator: PeriodicAccelerator | None = None) -> FlightSolution:
    """March ``formulation`` until its loads are periodic and its root pitch meets ``target``
    (``target`` None: controls held at zero, no trim).

    With ``accelerator`` the march settles for ``accelerator.settling_revolutions`` revolutions,
    then runs at the rotor's own damping (no ramp of the settling damping) and the accelerator
    corrects the state and steps the controls after every revolution.

    Raises
    ------
    FlightSolutionError
        When the formulation's solver fails; ``partial`` holds the last complete revolution.
    """
    start = time.perf_counter()
    controls = np.zeros(3) if target is None else np.asarray(formulation.initial_controls(target), dtype=float).copy()
    settling = settings.settling_damping_ratio if settings.settling_revolutions > 0 else None
    schedule = _Schedule("settle" if settling is not None else "nominal")
    monitor = PeriodicityMonitor(settings.harmonics)
    live = settings.progress and sys.stderr.isatty()
    last: tuple[BladeLoads, ...] | None = None
    trim = None
    converged = False
    revolution = 0
    trimmed = target is None

    def solution() -> FlightSolution:
        return FlightSolution(
            formulation=formulation.name, loads=last, converged=converged, revolutions=revolution,
            last_change=monitor.last_change, estimated_error=monitor.estimated_error, history=tuple(monitor.history),
            trim=trim, wall_s=time.perf_counter() - start,
            newton_iterations_per_step=formulation.newton_iterations_per_step,
            provenance=inputs.provenance, synthetic_inputs=inputs.synthetic,
        )

    if accelerator is not None and target is None:
        raise ValueError("the periodic accelerator trims: it needs a root-pitch target")
    for next_revolution in range(1, settings.max_revolutions + 1):
        on_azimuth = _live_progress(next_revolution, schedule, monitor, trim, start) if live else None
        accelerating = accelerator is not None and schedule.phase == "nominal"
        if accelerating:
            on_azimuth = _both(on_azimuth, accelerator.begin_revolution())
        try:
            loads = formulation.advance_revolution(controls, settling, on_azimuth)
        except FormulationFailure as failure:
            raise FlightSolutionError(f"{failure}; last good revolution {revolution}", solution() if last is not None else None) from failure
        except KeyboardInterrupt:
            if settings.progress:
                print(file=sys.stderr)
            raise FlightInterrupted(f"interrupted in revolution {next_revolution}; last complete revolution {revolution}",
                                    solution() if last is not None else None) from None
        revolution, last = next_revolution, loads
        if accelerator is None:
            settling = _advance_schedule(schedule, revolution, trimmed, settling, settings, monitor)
        else:
            settling = _accelerated_schedule(schedule, revolution, accelerator.settling_revolutions, settings, monitor)
        change = monitor.update(loads[0], getattr(formulation, "last_servo_loads", None))
        if target is not None:
            achieved = pitch_harmonics(loads[0].root_pitch_rad)
            error = target.as_array() - achieved
            trimmed = bool(np.all(np.abs(error) < settings.trim_tolerance_rad))
            ramping = revolution < settings.ramp_revolutions   # the controls were not yet at full value
            trim = TrimResult(target, achieved, error, controls.copy(), formulation.control_unit)
            if accelerating:
                controls = controls + accelerator.finish_revolution(loads[0], target, formulation.trim_jacobian(loads[0])).control_step
            elif not trimmed and not ramping:
                controls = controls + trim_step(formulation.trim_jacobian(loads[0]), error)
        converged = (schedule.phase == "nominal" and trimmed and change < settings.periodic_tolerance
                     and revolution >= settings.min_revolutions
                     and (settings.error_tolerance is None or monitor.estimated_error < settings.error_tolerance))
        if settings.progress:
            _print_progress(revolution, 360.0, schedule.phase, monitor, trim, start, newline=not sys.stderr.isatty())
        if converged:
            break
    if settings.progress:
        print(file=sys.stderr)
    return solution()


def _advance_schedule(schedule: _Schedule, revolution: int, trimmed: bool, settling: float | None,
                      settings: FlightSettings, monitor: PeriodicityMonitor) -> float | None:
    """The settling damping for the next revolution (module doc); ``trimmed`` is the trim state
    of the revolution before this one."""
    elapsed = revolution - schedule.phase_start
    if schedule.phase == "settle" and elapsed >= settings.settling_revolutions and trimmed:
        schedule.phase, schedule.phase_start, elapsed = "ramp", revolution, 0
    if schedule.phase == "ramp":
        if elapsed < settings.settling_revolutions:
            return settings.settling_damping_ratio * 0.5 ** (elapsed + 1)
        schedule.phase = "nominal"
        monitor.restart()   # the damping changed: the previous revolution is not comparable
        return None
    return settling


def _accelerated_schedule(schedule: _Schedule, revolution: int, settling_revolutions: int, settings: FlightSettings,
                          monitor: PeriodicityMonitor) -> float | None:
    """Settling damping for ``settling_revolutions``, then the rotor's own (the accelerator takes
    the transient that the switch starts)."""
    if schedule.phase == "settle" and revolution >= settling_revolutions:
        schedule.phase, schedule.phase_start = "nominal", revolution
        monitor.restart()
    return None if schedule.phase == "nominal" else settings.settling_damping_ratio


def _both(first, second):
    """One per-step hook calling both (either may be None)."""
    if first is None or second is None:
        return first or second

    def on_azimuth(azimuth_deg: float) -> None:
        first(azimuth_deg)
        second(azimuth_deg)

    return on_azimuth


def _live_progress(revolution, schedule, monitor, trim, start):
    next_print = [0.0]

    def on_azimuth(azimuth_deg: float) -> None:
        if azimuth_deg >= next_print[0]:
            next_print[0] = azimuth_deg + PROGRESS_EVERY_DEG
            _print_progress(revolution, azimuth_deg, schedule.phase, monitor, trim, start)

    return on_azimuth


def _print_progress(revolution, azimuth_deg, phase, monitor, trim, start, newline=False) -> None:
    """One line: revolution, azimuth, phase, last change and its remaining-error estimate, trim error."""
    change = f"{monitor.last_change:9.2e}" if monitor.history else "        -"
    estimate = monitor.estimated_error
    estimated = f"{estimate:9.2e}" if np.isfinite(estimate) else "        -"
    trim_text = "" if trim is None else f"  trim error {np.degrees(trim.trimmed_within_rad):6.3f} deg"
    print(
        f"{'' if newline else chr(13)}revolution {revolution:3d}  azimuth {azimuth_deg:5.1f} deg  [{phase:7s}]  "
        f"periodic change {change} (remaining ~{estimated}){trim_text}  {time.perf_counter() - start:6.1f} s",
        end="\n" if newline else "", file=sys.stderr, flush=True,
    )
