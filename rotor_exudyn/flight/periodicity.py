"""When is a march periodic, and how far from periodic is it still?

Measure: for each monitored signal (``BladeLoads.monitored()``), the largest change of a complex
harmonic coefficient (0..n) between consecutive revolutions, divided by the scale of its group
(root angles, pitch-link load, flap, chord and torsion moments: the largest harmonic amplitude of
any signal of the group, at least ``ZERO_SCALE``). The largest of these ratios is the revolution's
*change*. A group scale, not each signal's own, keeps a station where a load is small (the flap
moment next to the hinge) from dominating.

A rotor on a swashplate adds its three servo loads as one more group, harmonics 0..12 (the
four-bladed rotor's 4, 8 and 12/rev), scaled by their largest *oscillatory* harmonic: the servo
loads are small differences of four large pitch-link loads (steady 6-8 kN against 4/rev loads of
35 N to 1.8 kN on the UH-60A), so a scale that included the steady load would let their oscillatory
part change by several per cent unnoticed.

Remaining error. Near the periodic state the change shrinks geometrically, c_{k+1} = rho c_k, with
rho set by the least damped mode (about 0.85 per revolution for the UH-60A lag mode). The distance
from the periodic answer is then the sum of all changes still to come,

    e_k = c_k (rho + rho^2 + ...) = c_k rho / (1 - rho),

several times the last change when rho is near 1. rho is estimated from the last ratios of
consecutive changes; with too few of them, or no contraction, the estimate is infinite.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.analysis.harmonics import harmonics
from rotor_exudyn.analysis.servo_loads import SERVO_HARMONICS, ServoLoads

# Floors of the periodicity scale, per monitored signal group (rad, N, N m).
ZERO_SCALE = {"angle": 1e-4, "pitch_link": 1.0, "flap": 1.0, "chord": 1.0, "torsion": 1.0, "servo": 1.0}
# Groups scaled by their largest oscillatory harmonic, not counting the steady value (module doc).
OSCILLATORY_SCALE = {"servo"}
# Ratios of consecutive changes averaged (geometric mean) for the contraction estimate.
CONTRACTION_WINDOW = 3


def complex_harmonics(signal: np.ndarray, n: int) -> np.ndarray:
    """A_k exp(i phase_k), k = 0..n, of one revolution of samples."""
    return harmonics(signal, n).complex


def periodic_change(previous: list[np.ndarray], current: list[np.ndarray], groups: list[str]) -> float:
    """The group-scaled largest change of a harmonic coefficient (module doc)."""
    scales = dict(ZERO_SCALE)
    for new, group in zip(current, groups):
        scaled = new[1:] if group in OSCILLATORY_SCALE else new
        scales[group] = max(scales[group], float(np.abs(scaled).max()))
    return max(float(np.abs(new - old).max()) / scales[group] for old, new, group in zip(previous, current, groups))


def contraction(changes: list[float]) -> float:
    """Estimated contraction rho per revolution from a run of changes (inf if unknown)."""
    finite = [c for c in changes if np.isfinite(c) and c > 0.0]
    if len(finite) < 2:
        return np.inf
    recent = np.array(finite[-(CONTRACTION_WINDOW + 1):])
    return float(np.exp(np.mean(np.log(recent[1:] / recent[:-1]))))


def remaining_error(changes: list[float]) -> float:
    """Estimated distance from the periodic answer after the last change, c rho / (1 - rho)."""
    rho = contraction(changes)
    if not rho < 1.0:
        return np.inf
    return changes[-1] * rho / (1.0 - rho)


@dataclass
class PeriodicityMonitor:
    """Revolution-to-revolution changes of blade 1's loads (and of the servo loads of a rotor on
    a swashplate), and the remaining-error estimate.

    ``restart()`` forgets the previous revolution, so that the next change is unknown (used when
    the model's damping changes and a new transient begins).
    """

    harmonics: int
    history: list[float] = field(default_factory=list)
    _previous: list[np.ndarray] | None = None
    _run_start: int = 0

    def update(self, loads: BladeLoads, servo_loads: ServoLoads | None = None) -> float:
        coefficients = [complex_harmonics(signal, self.harmonics) for signal in loads.monitored()]
        groups = loads.signal_groups()
        if servo_loads is not None:
            coefficients += [complex_harmonics(signal, SERVO_HARMONICS) for signal in servo_loads.loads_N.T]
            groups += ["servo"] * servo_loads.loads_N.shape[1]
        change = np.inf if self._previous is None else periodic_change(self._previous, coefficients, groups)
        self._previous = coefficients
        self.history.append(change)
        return change

    def restart(self) -> None:
        self._previous = None
        self._run_start = len(self.history) + 1   # the next change is inf; count from the one after

    @property
    def last_change(self) -> float:
        return self.history[-1] if self.history else np.inf

    @property
    def estimated_error(self) -> float:
        """Remaining error from the changes since the last restart."""
        return remaining_error(self.history[self._run_start:]) if self.history[self._run_start:] else np.inf
