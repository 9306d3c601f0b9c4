"""Settings and results of a flight solution, the same for every structural formulation."""
from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.flight.stations import DEFAULT_STATIONS_R_OVER_R
from rotor_exudyn.flight.trim import TrimTarget


PERIODIC_METHODS = ("march", "newton-picard")


@dataclass(frozen=True)
class FlightSettings:
    """How a flight is marched to its periodic, trimmed state (SI; angles in rad).

    Fields
    ------
    steps_per_rev : time steps per revolution
    max_revolutions : revolution cap; a march that reaches it is not converged
    min_revolutions : never converged before this many revolutions
    periodic_tolerance : largest group-scaled change of harmonics 0..``harmonics`` between two
        revolutions (``flight.periodicity``)
    error_tolerance : if given, also wait until the estimated remaining error (same measure,
        ``flight.periodicity.remaining_error``) is below it; None: stop on the change alone
    harmonics : harmonics compared by the periodicity test
    trim_tolerance_rad : largest root-pitch harmonic error of a trimmed solution
    ramp_revolutions : inputs ramp in smoothly over this many revolutions (no trim meanwhile)
    settling_revolutions : revolutions of extra settling damping before it is ramped out
    settling_damping_ratio : the extra damping while settling (fraction of critical)
    stations_r_over_R : output stations
    progress : print progress to stderr
    periodic_method : "march" (settle, ramp the settling damping out, march until periodic) or
        "newton-picard" (settle, then correct the state towards the periodic one after every
        revolution, ``flight.newton_picard``; the multibody rotor, on prescribed controls or on
        the swashplate)
    threads : threads Exudyn may use for its loops over the bodies, connectors and loads (its LU
        factorisation stays serial). With 1 a run repeats bit for bit; with more, Exudyn's sums
        change order from run to run and the answer by round-off (5e-14 of the coordinates, 1e-10
        of the section moments over a revolution, 5e-9 of the servo peak to peak after
        Newton-Picard, whose differenced maps carry it). Measured on a 2-core VM with 2 threads:
        the four blades on the plate 13 % faster, a single blade no faster
        (docs/swashplate_rotor.md)
    processes : processes that carry the multibody Newton-Picard's linearised revolution (the rotor
        on the plate's linearised quarter): its tangent's columns are shared with forked copies of
        the process (``multibody.tangent_share``; one process where the platform cannot fork or
        Exudyn runs threads). The answer is the same to round-off (the linear algebra groups the
        columns differently: 1.5e-11 of the servo loads, measured); with 2 on a 2-core VM a single
        UH-60A blade 3.8 s instead of 4.6 s, the rotor on the plate 16.5 instead of 20.0 s solving
    """

    steps_per_rev: int = 360
    max_revolutions: int = 40
    min_revolutions: int = 3
    periodic_tolerance: float = 2e-3
    error_tolerance: float | None = None
    harmonics: int = 10
    # 0.01 deg: at 0.05 deg the trim alone left 2.6-2.9e-3 of the group scale in the UH-60A march's
    # harmonics; at 0.01 deg 0.9-1.1e-3, for 1-2 more revolutions (docs/periodic_solution.md).
    trim_tolerance_rad: float = 0.01 * np.pi / 180.0
    ramp_revolutions: float = 1.0
    settling_revolutions: int = 4
    settling_damping_ratio: float = 0.9
    stations_r_over_R: tuple[float, ...] = DEFAULT_STATIONS_R_OVER_R
    progress: bool = True
    periodic_method: str = "march"
    threads: int = 1
    processes: int = 1

    def __post_init__(self):
        if self.periodic_method not in PERIODIC_METHODS:
            raise ValueError(f"unknown periodic method {self.periodic_method!r}: one of {', '.join(PERIODIC_METHODS)}")
        for name in ("threads", "processes"):
            value = getattr(self, name)
            if isinstance(value, bool) or not (isinstance(value, numbers.Integral) and value >= 1):
                raise ValueError(f"{name} must be an integer >= 1, got {value!r}")


@dataclass(frozen=True)
class TrimResult:
    """Where the trim ended.

    Fields
    ------
    target : the root pitch to reach
    achieved_rad : (3,) theta_0, theta_1c, theta_1s of blade 1 in the last revolution [rad]
    error_rad : (3,) target - achieved [rad]
    controls : (3,) the formulation's control harmonics (pitch-link base heights [m] for the
        multibody model, control angles [rad] for the FEM)
    control_unit : unit of ``controls``
    """

    target: TrimTarget
    achieved_rad: np.ndarray
    error_rad: np.ndarray
    controls: np.ndarray
    control_unit: str

    @property
    def trimmed_within_rad(self) -> float:
        return float(np.abs(self.error_rad).max())


@dataclass(frozen=True)
class FlightSolution:
    """The last revolution of a flight march and how the march went.

    Fields
    ------
    formulation : name of the structural formulation ("multibody", ...)
    loads : one ``BladeLoads`` per blade, last revolution
    converged : periodic within tolerance and trimmed
    revolutions : revolutions marched
    last_change : the last revolution-to-revolution change (``flight.periodicity``)
    estimated_error : estimated distance from the periodic answer (same measure)
    history : change after each revolution
    trim : where the trim ended (None for a march without trim)
    wall_s : wall time of the march [s]
    newton_iterations_per_step : mean Newton iterations per time step (nan if not iterative)
    provenance : provenance of the inputs (airloads, damper force)
    synthetic_inputs : True when any input is a synthetic stand-in
    """

    formulation: str
    loads: tuple[BladeLoads, ...]
    converged: bool
    revolutions: int
    last_change: float
    estimated_error: float
    history: tuple[float, ...]
    trim: TrimResult | None
    wall_s: float
    newton_iterations_per_step: float
    provenance: str
    synthetic_inputs: bool


class FormulationFailure(RuntimeError):
    """Raised by a formulation whose solver failed inside a revolution (e.g. Newton)."""


class FlightSolutionError(RuntimeError):
    """A flight march failed; ``partial`` holds the revolutions completed before it (or None)."""

    def __init__(self, message: str, partial: FlightSolution | None):
        super().__init__(message)
        self.partial = partial


class FlightInterrupted(FlightSolutionError):
    """The user interrupted the march (Ctrl-C); ``partial`` holds the last complete revolution."""
