"""Airloads and damper force as the structural models need them, the same for every formulation.

The flight-case files give the airloads as a chord force + towards the trailing edge, a normal
force and a pitching moment about the quarter chord (or the elastic axis) per unit span
(docs/flight_case_format.md). Every structural formulation wants them in the section frame S
about the elastic axis:

    f_y = -F_c            (+ towards the leading edge)
    f_z =  F_n            (+ up, normal to the chord)
    m_x =  M + F_n d      (moment_about_axis: d = distance of the elastic axis aft of the
                           quarter chord, the table's ``qc_offset_m``)

This module is that conversion, once. The formulations only turn the section loads into their
own nodal loads (consistent loads of their shape functions).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np

from rotor_exudyn.airloads import CHORD, MOMENT, NORMAL, AirloadField, FlightCase, moment_about_axis

# Rows of the section-load arrays returned by every ``SectionAirloads`` evaluator.
LEAD_FORCE, NORMAL_FORCE, PITCH_MOMENT = 0, 1, 2


class SectionAirloads(Protocol):
    """A source of airloads per unit span in the section frame, about the elastic axis.

    ``at_points(r_m, qc_offset_m)`` prepares an evaluator for fixed radii (a formulation's
    quadrature points, whose quarter chord lies ``qc_offset_m`` ahead of the elastic axis). The
    evaluator maps the blade azimuth psi [rad] to an array (3, n): force along +y_S (towards the
    leading edge) [N/m], force along +z_S (normal, up) [N/m], moment about +x_S (nose up) about
    the elastic axis [N m/m]. Preparing once keeps the per-step cost to a few matrix products.
    """

    def at_points(self, r_m: np.ndarray, qc_offset_m: np.ndarray) -> Callable[[float], np.ndarray]: ...


@dataclass(frozen=True)
class ConstantAirloads:
    """Uniform, steady airloads (section frame, moment about the elastic axis); for checks."""

    chord_force_le_N_per_m: float = 0.0
    normal_force_N_per_m: float = 0.0
    moment_Nm_per_m: float = 0.0

    def at_points(self, r_m, qc_offset_m):
        values = np.outer([self.chord_force_le_N_per_m, self.normal_force_N_per_m, self.moment_Nm_per_m], np.ones(len(r_m)))
        return lambda psi: values


@dataclass(frozen=True)
class FlightAirloads:
    """The airloads of a flight case (an ``AirloadField``) as section loads (module doc).

    ``scale`` multiplies every component (load sweeps, large-deflection checks).
    """

    field: AirloadField
    scale: float = 1.0

    def at_points(self, r_m, qc_offset_m):
        evaluator = self.field.at_points(r_m)
        # Moments tabulated about the elastic axis need no transfer.
        offset = np.asarray(qc_offset_m, dtype=float) if self.field.moment_axis == "quarter_chord" else np.zeros(len(r_m))
        scale = self.scale

        def section_loads(psi):
            values = evaluator(psi)
            normal = values[NORMAL]
            return scale * np.vstack([-values[CHORD], normal, moment_about_axis(values[MOMENT], normal, offset)])

        return section_loads


def flight_airloads(flight: FlightCase, scale: float = 1.0) -> FlightAirloads:
    """The section airloads of a flight case."""
    return FlightAirloads(AirloadField.from_grid(flight.airloads, flight.spec.rotor, flight.spec.moment_axis), scale)


def periodic_table(psi_rad, values) -> Callable[[float], float]:
    """f(psi) by periodic linear interpolation of uniformly tabulated samples.

    The damper force is tabulated at 1 deg, the march's default step, so the interpolation is
    exact at every step; it costs about a microsecond against 13 us for the 180-harmonic Fourier
    series of the same samples (measured), the largest part of the per-step input update.
    """
    psi = np.concatenate([np.asarray(psi_rad, dtype=float), [2.0 * np.pi]])
    table = np.concatenate([np.asarray(values, dtype=float), [values[0]]])
    return lambda angle: float(np.interp(angle % (2.0 * np.pi), psi, table))


def damper_force(flight: FlightCase) -> Callable[[float], float]:
    """The flight case's lag-damper force F(psi), tension + [N], vs blade azimuth."""
    return periodic_table(flight.damper.psi_rad, flight.damper.force_N)


def ramp_factor(t: float, ramp_s: float) -> float:
    """Smooth start 0 -> 1 over ``ramp_s`` seconds, (1 - cos(pi t / t_r)) / 2, then 1.

    Every formulation starts its inputs this way. Applying heavy airloads and the full collective
    as a step at t = 0 to an unconed, untwisted blade makes Newton fail in the first degrees of
    azimuth (measured on counter 9017).
    """
    if ramp_s <= 0.0 or t >= ramp_s:
        return 1.0
    return 0.5 * (1.0 - np.cos(np.pi * t / ramp_s))
