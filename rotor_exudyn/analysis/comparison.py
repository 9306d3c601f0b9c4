"""Differences between the blade loads of several structural formulations (seed paper Fig. 13).

For each load (flap, chord and torsion moments at every station, and the pitch-link load) and each
formulation other than the reference, relative to the reference's peak to peak P_ref:

    peak_to_peak_rel = (P - P_ref) / P_ref
    harmonics_rel[n] = |c_n - c_n,ref| / P_ref,   n = 1..5,

with c_n = A_n exp(i phase_n) the complex harmonic (``analysis.harmonics``): the modulus of the
complex difference counts amplitude and phase errors alike, and dividing by the peak to peak keeps
a small harmonic of a large load from looking like a large error.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.analysis.harmonics import harmonics

COMPARED_HARMONICS = (1, 2, 3, 4, 5)
QUANTITIES = ("flap_moment_Nm", "chord_moment_Nm", "torsion_Nm", "pitch_link_N")


@dataclass(frozen=True)
class LoadDifference:
    """One load of one formulation against the reference (module doc).

    station_r_over_R is None for the pitch-link load; peak_to_peak and harmonics are the
    formulation's own values [N m or N], harmonics the amplitudes A_1..A_5.
    """

    quantity: str
    station_r_over_R: float | None
    formulation: str
    peak_to_peak: float
    harmonics: tuple[float, ...]
    peak_to_peak_rel: float
    harmonics_rel: tuple[float, ...]

    def as_json(self) -> dict:
        return {"quantity": self.quantity, "station_r_over_R": self.station_r_over_R, "formulation": self.formulation,
                "peak_to_peak_rel": self.peak_to_peak_rel, "harmonics_rel": list(self.harmonics_rel)}


def load_signals(loads: BladeLoads) -> list[tuple[str, float | None, np.ndarray]]:
    """(quantity, station r/R or None, samples) of every compared load."""
    signals = []
    for quantity, values in (("flap_moment_Nm", loads.flap_moment_Nm), ("chord_moment_Nm", loads.chord_moment_Nm),
                             ("torsion_Nm", loads.torsion_Nm)):
        signals += [(quantity, float(r), row) for r, row in zip(loads.station_r_over_R, values)]
    signals.append(("pitch_link_N", None, loads.pitch_link_N))
    return signals


def complex_harmonics(samples: np.ndarray) -> np.ndarray:
    """c_1..c_5 = A_n exp(i phase_n) of one revolution."""
    return harmonics(samples, max(COMPARED_HARMONICS)).complex[list(COMPARED_HARMONICS)]


def differences(loads: dict[str, BladeLoads], reference: str) -> list[LoadDifference]:
    """Every formulation's loads (including the reference's, with zero differences) against ``reference``."""
    if reference not in loads:
        raise ValueError(f"reference formulation {reference!r} not among {sorted(loads)}")
    base = {(q, r): s for q, r, s in load_signals(loads[reference])}
    rows = []
    for name, result in loads.items():
        for quantity, station, samples in load_signals(result):
            ref = base.get((quantity, station))
            if ref is None:
                raise ValueError(f"{name}: station {station} of {quantity} missing from the reference {reference}")
            scale = float(np.ptp(ref))
            c, c_ref = complex_harmonics(samples), complex_harmonics(ref)
            rows.append(LoadDifference(
                quantity=quantity, station_r_over_R=station, formulation=name, peak_to_peak=float(np.ptp(samples)),
                harmonics=tuple(float(a) for a in np.abs(c)),
                peak_to_peak_rel=float((np.ptp(samples) - scale) / scale) if scale > 0 else float("nan"),
                harmonics_rel=tuple(float(d) for d in (np.abs(c - c_ref) / scale if scale > 0 else np.full(c.shape, np.nan))),
            ))
    return rows


def group_differences(loads: BladeLoads, reference: BladeLoads) -> dict[str, dict[str, object]]:
    """quantity -> {"peak_to_peak": d, "harmonics": [d_1..d_5]}: the largest difference over the
    stations, relative to the load's group scale, the largest peak to peak of that load over the
    reference's stations (a station where a moment changes sign then does not turn a small absolute
    difference into a large relative one). Harmonic differences are |c_n - c_n,ref|."""
    ours = {(q, r): s for q, r, s in load_signals(loads)}
    scale: dict[str, float] = {}
    for quantity, _, samples in load_signals(reference):
        scale[quantity] = max(scale.get(quantity, 0.0), float(np.ptp(samples)))
    out: dict[str, dict[str, object]] = {}
    for quantity, station, samples in load_signals(reference):
        mine = ours[(quantity, station)]
        entry = out.setdefault(quantity, {"peak_to_peak": 0.0, "harmonics": [0.0] * len(COMPARED_HARMONICS)})
        entry["peak_to_peak"] = max(entry["peak_to_peak"], abs(float(np.ptp(mine)) - float(np.ptp(samples))) / scale[quantity])
        harmonic = np.abs(complex_harmonics(mine) - complex_harmonics(samples)) / scale[quantity]
        entry["harmonics"] = [max(a, float(b)) for a, b in zip(entry["harmonics"], harmonic)]
    return out
