"""Kinematics and load transfer of the swashplate disk (paper eqs. 3-5 and 15-20).

A point of the disk at azimuth a and radius rho moves up by g(a, rho) . q with
q = (z, alpha_x, alpha_y) (package doc); every transfer below follows from that row vector.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotor_exudyn.analysis.harmonics import periodic_shift
from rotor_exudyn.swashplate.parameters import BLADES, SwashplateParameters


def disk_rows(azimuth_rad, radius_m: float) -> np.ndarray:
    """Row vectors g(a, rho) = (1, -rho cos a, rho sin a), shape (..., 3).

    g . q is the upward displacement of the disk point at azimuth a, radius rho; by virtual work
    F g is the generalised force (F_z, M_alpha_x, M_alpha_y) of an upward force F there.
    """
    a = np.asarray(azimuth_rad, dtype=float)
    return np.stack([np.ones_like(a), -radius_m * np.cos(a), radius_m * np.sin(a)], axis=-1)


def pitch_link_azimuths(psi_rad, phase_rad: float) -> np.ndarray:
    """Azimuths psi + 2 pi (k-1)/4 + phi of the four pitch-link attachments, shape (n, 4)."""
    psi = np.atleast_1d(np.asarray(psi_rad, dtype=float))
    return psi[:, None] + 2.0 * np.pi * np.arange(BLADES)[None, :] / BLADES + phase_rad


def servo_rows(params: SwashplateParameters) -> np.ndarray:
    """Matrix G (3x3) whose row s is g(a_s, r_s): servo deflections v = G q."""
    return disk_rows(np.array(params.servo_azimuth_rad), params.servo_radius_m)


@dataclass(frozen=True, eq=False)
class NetPitchLinkLoad:
    """Resultant of the four pitch-link loads on the swashplate, fixed frame H (paper eqs. 3-5).

    Fields
    ------
    P_x_Nm : (n,) moment about +x_H; + lifts the starboard side (rolls left): conjugate to alpha_y
    P_y_Nm : (n,) moment about +y_H; + lifts the nose (pitches up): conjugate to alpha_x
    P_z_N : (n,) net upward force on the swashplate [N]
    """

    P_x_Nm: np.ndarray
    P_y_Nm: np.ndarray
    P_z_N: np.ndarray


def net_pitch_link_load(psi_rad, pitch_link_loads_N, radius_m: float, phase_rad: float) -> NetPitchLinkLoad:
    """Paper eqs. (3)-(5), vectorised: P_x = r sum_k P_k sin(psi_k + phi), P_y = -r sum_k P_k cos(psi_k + phi).

    Parameters
    ----------
    psi_rad : (n,) azimuth of blade 1
    pitch_link_loads_N : (n, 4) P_1..P_4, + tension
    """
    a = pitch_link_azimuths(psi_rad, phase_rad)
    loads = np.atleast_2d(pitch_link_loads_N)
    return NetPitchLinkLoad(P_x_Nm=radius_m * np.sum(loads * np.sin(a), axis=1),
                            P_y_Nm=-radius_m * np.sum(loads * np.cos(a), axis=1),
                            P_z_N=np.sum(loads, axis=1))


def servo_loads_from_reactions(F_z, M_x, M_y, servo_radius_m: float, phase_rad: float) -> np.ndarray:
    """Paper eqs. (15)-(17): servo loads (R_f, R_l, R_a), shape (n, 3), from the net load they carry.

    F_z, M_x, M_y are the force and the moments about +x_H, +y_H that the swashplate passes to
    the servos (pitch-link resultant minus inertia), i.e. sum R_s = F_z, sum R_s y_s = M_x,
    -sum R_s x_s = M_y. Valid for the UH-60A layout only (servos at 90 + phi, 180 + phi, 270 + phi).
    """
    s, c, rs = math.sin(phase_rad), math.cos(phase_rad), servo_radius_m
    F_z, M_x, M_y = (np.asarray(v, dtype=float) for v in (F_z, M_x, M_y))
    R_f = F_z / 2 + (M_x * (s + c) + M_y * (s - c)) / (2 * rs)
    R_l = (M_y * c - M_x * s) / rs
    R_a = F_z / 2 + (M_x * (s - c) - M_y * (s + c)) / (2 * rs)
    return np.stack([R_f, R_l, R_a], axis=-1)


def servo_deflections(z, alpha_x, alpha_y, servo_radius_m: float, phase_rad: float) -> np.ndarray:
    """Paper eqs. (18)-(20) in our tilt names: v_f = z + alpha_y r_s cos phi + alpha_x r_s sin phi, ...

    (The paper prints alpha_x where our roll-left alpha_y stands; see docs/swashplate.md.)
    Returns (v_f, v_l, v_a), shape (n, 3) [m].
    """
    s, c, rs = math.sin(phase_rad), math.cos(phase_rad), servo_radius_m
    z, alpha_x, alpha_y = (np.asarray(v, dtype=float) for v in (z, alpha_x, alpha_y))
    return np.stack([z + rs * (alpha_y * c + alpha_x * s),
                     z + rs * (-alpha_y * s + alpha_x * c),
                     z - rs * (alpha_y * c + alpha_x * s)], axis=-1)


def generalised_pitch_link_force(psi_rad, pitch_link_loads_N, params: SwashplateParameters) -> np.ndarray:
    """Q = sum_k P_k g(psi_k + phi, r), shape (n, 3) = (P_z, P_y, P_x) in the order of q."""
    rows = disk_rows(pitch_link_azimuths(psi_rad, params.pitch_link_phase_rad), params.pitch_link_radius_m)
    return np.einsum("nk,nki->ni", np.atleast_2d(pitch_link_loads_N), rows)


def phase_shifted_blade_loads(reference_load_N) -> np.ndarray:
    """Loads of blades 1-4, (n, 4), from one blade's load sampled on psi_j = 2 pi j / n over a rev.

    Blade k at psi_k = psi + (k-1) 90 deg carries the reference waveform at its own azimuth:
    P_k(psi) = P_ref(psi + (k-1) pi/2). Exact sample shifts when n is a multiple of 4, otherwise
    a Fourier (band-limited) shift.
    """
    return np.stack([periodic_shift(reference_load_N, k / BLADES) for k in range(BLADES)], axis=1)
