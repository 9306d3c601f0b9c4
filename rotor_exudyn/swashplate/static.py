"""Static control-system stiffness at the blade root (paper Fig. 19, Kufeld and Johnson's tests)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotor_exudyn.conventions import FT_LBF
from rotor_exudyn.swashplate.kinematics import disk_rows, generalised_pitch_link_force, pitch_link_azimuths, servo_rows
from rotor_exudyn.swashplate.parameters import BLADES, SwashplateParameters


@dataclass(frozen=True)
class StaticLoadCase:
    """A static root-moment test of Kufeld and Johnson [25] as simulated by the paper.

    Fields
    ------
    name : label
    moments_Nm : nose-up root moments on blades 1-4 [N m] (the paper's "+1824 ft lb" is nose down)
    baseline_Nm : moments of the state from which the increment is measured [N m]
    measured_blade : 0-based index of the blade whose stiffness (Delta M / Delta theta) is reported
    """

    name: str
    moments_Nm: tuple[float, float, float, float]
    baseline_Nm: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    measured_blade: int = 0


def _nose_down(*ft_lbf: float) -> tuple[float, ...]:
    return tuple(-value * FT_LBF for value in ft_lbf)


STATIC_CASES = (
    StaticLoadCase("collective", _nose_down(1824, 1824, 1824, 1824)),
    StaticLoadCase("reactionless", _nose_down(1824, -1824, 1824, -1824)),
    StaticLoadCase("cyclic loading 1", _nose_down(1824, 1063, 303, 1063), _nose_down(1063, 1063, 1063, 1063), 0),
    StaticLoadCase("cyclic loading 2", _nose_down(1063, 1824, 1063, 303), _nose_down(1063, 1063, 1063, 1063), 1),
)


def servo_stiffness_matrix(params: SwashplateParameters) -> np.ndarray:
    """K_s = sum_s k_s g_s g_s^T = G^T diag(k) G (3x3), servos only."""
    rows = servo_rows(params)
    return rows.T @ np.diag(params.servo_stiffness_N_per_m) @ rows


def root_compliance(psi_rad, params: SwashplateParameters) -> np.ndarray:
    """Root twist per root moment, C = (I / k_pl + B^T K_s^-1 B) / h^2, shape (n, 4, 4) [rad/(N m)].

    Blade k in static equilibrium carries P_k = M_k / h; the link stretches P_k / k_pl and the
    swashplate, loaded by Q = B P on the servos, lifts the link foot by (B^T q)_k, so
    theta_k = (P_k / k_pl + (B^T K_s^-1 B P)_k) / h.
    """
    B = disk_rows(pitch_link_azimuths(psi_rad, params.pitch_link_phase_rad), params.pitch_link_radius_m)  # (n, 4, 3)
    swash = B @ np.linalg.solve(servo_stiffness_matrix(params), np.swapaxes(B, 1, 2))
    return (np.eye(BLADES) / params.pitch_link_stiffness_N_per_m + swash) / params.pitch_horn_arm_m**2


@dataclass(frozen=True, eq=False)
class StaticResponse:
    """Static response of one load case around the azimuth.

    Fields
    ------
    case : StaticLoadCase
    psi_rad : (n,) azimuth of blade 1 [rad]; blade_azimuth_rad : (n,) of the measured blade
    stiffness_Nm_per_rad : (n,) Delta M / Delta theta of the measured blade
    root_twist_rad : (n, 4) twist of every blade under ``moments_Nm``
    servo_deflection_m : (n, 3) (v_f, v_l, v_a) under ``moments_Nm``
    """

    case: StaticLoadCase
    psi_rad: np.ndarray
    blade_azimuth_rad: np.ndarray
    stiffness_Nm_per_rad: np.ndarray
    root_twist_rad: np.ndarray
    servo_deflection_m: np.ndarray


def static_response(case: StaticLoadCase, psi_rad, params: SwashplateParameters) -> StaticResponse:
    """Blade stiffness and servo deflections of a static root-moment case (paper Fig. 19)."""
    psi = np.atleast_1d(np.asarray(psi_rad, dtype=float))
    compliance = root_compliance(psi, params)
    moments, baseline = np.array(case.moments_Nm), np.array(case.baseline_Nm)
    twist = compliance @ moments
    increment = (compliance @ (moments - baseline))[:, case.measured_blade]
    loads = generalised_pitch_link_force(psi, np.tile(moments / params.pitch_horn_arm_m, (psi.size, 1)), params)
    q = np.linalg.solve(servo_stiffness_matrix(params), loads.T).T
    blade_azimuth = np.mod(psi + 2 * np.pi * case.measured_blade / BLADES, 2 * np.pi)
    return StaticResponse(case, psi, blade_azimuth, (moments - baseline)[case.measured_blade] / increment,
                          twist, q @ servo_rows(params).T)


def collective_stiffness_share(params: SwashplateParameters, samples: int = 360) -> float:
    """The blade-root stiffness under collective loading (all four blades pitched alike, Fig. 19's
    collective case), averaged over blade 1's azimuth, as a share of the pitch link's alone, k_pl h^2.

    The plate and servos are in series with the link, so the share is below 1 (0.67 for the
    UH-60A); the collective stiffness varies around the azimuth because the three servos are not
    symmetric about the shaft.
    """
    psi = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    collective = static_response(STATIC_CASES[0], psi, params).stiffness_Nm_per_rad
    return float(collective.mean() / (params.pitch_link_stiffness_N_per_m * params.pitch_horn_arm_m**2))
