"""3-DOF swashplate dynamics under prescribed pitch-link loads (paper eqs. 6-14, Fig. 20)."""
from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from rotor_exudyn.analysis.harmonics import Harmonics, harmonics
from rotor_exudyn.swashplate.kinematics import (
    disk_rows, generalised_pitch_link_force, phase_shifted_blade_loads, pitch_link_azimuths, servo_rows,
)
from rotor_exudyn.swashplate.parameters import SwashplateParameters


class RotationTerms(StrEnum):
    """How the plate's rotation enters its equations (docs/swashplate.md, "Equations of motion").

    GYROSCOPIC: derived here, the spinning rotating ring couples the tilts (I_p = 2 f I);
    PAPER: paper eqs. 13-14, I Omega^2 added to the tilt stiffness, no gyroscopic coupling;
    NONE: a non-rotating disk.
    """

    GYROSCOPIC = "gyroscopic"
    PAPER = "paper"
    NONE = "none"


def rotation_terms_from(value: RotationTerms | str) -> RotationTerms:
    """``value`` as a ``RotationTerms``; ValueError naming the choices for anything else."""
    try:
        return RotationTerms(value)
    except ValueError:
        raise ValueError(f"rotation_terms must be one of {', '.join(t.value for t in RotationTerms)}, got {value!r}") from None


@dataclass(frozen=True, eq=False)
class SwashplateDynamics:
    """Linear time-invariant swashplate in H: M q'' + D q' + K q = Q_pl + G^T (k y + c y').

    Fields
    ------
    mass_kg, omega_rad_s, rotation_terms : as built
    mass_matrix : (3, 3) diag(m, I, I) [kg, kg m^2]
    damping_matrix : (3, 3) servo damping G^T diag(c) G plus gyroscopic coupling (skew)
    stiffness_matrix : (3, 3) servo stiffness (+ pitch links, + the paper's I Omega^2 if chosen)
    servo_rows : (3, 3) G; servo_stiffness_N_per_m, servo_damping_Ns_per_m : (3,)
    """

    mass_kg: float
    omega_rad_s: float
    rotation_terms: RotationTerms
    mass_matrix: np.ndarray
    damping_matrix: np.ndarray
    stiffness_matrix: np.ndarray
    servo_rows: np.ndarray
    servo_stiffness_N_per_m: np.ndarray
    servo_damping_Ns_per_m: np.ndarray


def gyroscopic_matrix(spin_inertia_kgm2: float, omega_rad_s: float) -> np.ndarray:
    """Gyroscopic coupling of a disk spinning at Omega about +z, in the order (z, alpha_x, alpha_y).

    Angular momentum H = I theta_dot + I_p Omega n with the tilted normal n = (theta_y, -theta_x, 1)
    gives I theta_x'' + I_p Omega theta_y' = M_x, I theta_y'' - I_p Omega theta_x' = M_y, and with
    alpha_x = theta_y, alpha_y = theta_x the rows (alpha_x: -I_p Omega alpha_y', alpha_y: +I_p Omega alpha_x').
    """
    gyro = np.zeros((3, 3))
    gyro[1, 2], gyro[2, 1] = -spin_inertia_kgm2 * omega_rad_s, spin_inertia_kgm2 * omega_rad_s
    return gyro


def pitch_link_support_stiffness(params: SwashplateParameters, psi_rad: float = 0.0) -> np.ndarray:
    """k_pl sum_k g_k g_k^T (3x3): pitch links to rigid, fixed blades. diag(4 k, 2 k r^2, 2 k r^2) for 4 blades."""
    rows = disk_rows(pitch_link_azimuths(psi_rad, params.pitch_link_phase_rad)[0], params.pitch_link_radius_m)
    return params.pitch_link_stiffness_N_per_m * rows.T @ rows


def build_dynamics(params: SwashplateParameters, mass_kg: float, rotation_terms: RotationTerms | str = RotationTerms.GYROSCOPIC,
                   with_pitch_links: bool = False) -> SwashplateDynamics:
    """Matrices of the 3-DOF swashplate (docs/swashplate.md, "Equations of motion").

    Parameters
    ----------
    mass_kg : swashplate mass m >= 0; the tilt inertia m (kappa r_s)^2 scales with it
    rotation_terms : a ``RotationTerms`` (or its value, "gyroscopic", "paper" or "none")
    with_pitch_links : add the pitch links as springs to rigid, fixed blades
    """
    rotation_terms = rotation_terms_from(rotation_terms)
    if mass_kg < 0.0:
        raise ValueError(f"mass_kg must be >= 0, got {mass_kg!r}")
    rows = servo_rows(params)
    k, c = np.array(params.servo_stiffness_N_per_m), np.array(params.servo_damping_Ns_per_m)
    inertia, omega = params.tilt_inertia_kgm2(mass_kg), params.omega_rad_s
    stiffness = rows.T @ np.diag(k) @ rows
    damping = rows.T @ np.diag(c) @ rows
    if rotation_terms is RotationTerms.GYROSCOPIC:
        damping = damping + gyroscopic_matrix(2.0 * params.rotating_mass_fraction * inertia, omega)
    elif rotation_terms is RotationTerms.PAPER:
        stiffness = stiffness + np.diag([0.0, inertia * omega**2, inertia * omega**2])
    if with_pitch_links:
        stiffness = stiffness + pitch_link_support_stiffness(params)
    return SwashplateDynamics(mass_kg, omega, rotation_terms, np.diag([mass_kg, inertia, inertia]), damping,
                              stiffness, rows, k, c)


def natural_frequencies_per_rev(dynamics: SwashplateDynamics) -> np.ndarray:
    """Undamped natural frequencies (servo damping left out, gyroscopic coupling kept) [per rev], rising.

    Eigenvalues of the first-order form of M q'' + G q' + K q = 0; the system is time-invariant
    in H, so the paper's "at 0 deg azimuth" makes no difference here.
    """
    if dynamics.mass_kg <= 0.0:
        raise ValueError("a massless swashplate has no natural frequencies (pure force transfer)")
    rows = dynamics.servo_rows
    gyro = dynamics.damping_matrix - rows.T @ np.diag(dynamics.servo_damping_Ns_per_m) @ rows
    m_inv = np.linalg.inv(dynamics.mass_matrix)
    state = np.block([[np.zeros((3, 3)), np.eye(3)], [-m_inv @ dynamics.stiffness_matrix, -m_inv @ gyro]])
    eigenvalues = np.linalg.eigvals(state)
    return np.sort(np.abs(eigenvalues.imag[eigenvalues.imag > 0.0]))[:3] / dynamics.omega_rad_s


@dataclass(frozen=True, eq=False)
class ServoLoadSolution:
    """Periodic response of the swashplate to prescribed pitch-link loads, one revolution.

    Fields
    ------
    mass_kg : swashplate mass [kg]
    psi_rad : (n,) azimuth of blade 1, uniformly spaced from 0 [rad]
    pitch_link_loads_N : (n, 4) P_1..P_4 [N]
    displacement, velocity, acceleration : (n, 3) q = (z, alpha_x, alpha_y) [m, rad] and its
        time derivatives [/s, /s^2]
    servo_loads_N : (n, 3) (R_f, R_l, R_a), + tension [N]
    """

    mass_kg: float
    psi_rad: np.ndarray
    pitch_link_loads_N: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    servo_loads_N: np.ndarray

    def servo_harmonics(self, n_max: int) -> tuple[Harmonics, Harmonics, Harmonics]:
        """Harmonics 0..n_max of R_f, R_l, R_a (docs/conventions.md)."""
        return tuple(harmonics(self.servo_loads_N[:, s], n_max) for s in range(3))


def solve_servo_loads(dynamics: SwashplateDynamics, params: SwashplateParameters, reference_load_N,
                      servo_extension_m=(0.0, 0.0, 0.0)) -> ServoLoadSolution:
    """Periodic servo loads under phase-shifted pitch-link loads, solved harmonic by harmonic.

    The system is linear and time-invariant in H, so each harmonic n of the generalised force
    Q(psi) = sum_k P_k g(psi_k + phi, r) is answered exactly by
    q_n = (K - (n Omega)^2 M + i n Omega D)^-1 Q_n (Nyquist bin of an even sample count: the
    i n Omega terms are dropped, keeping its static balance exact). Servo loads follow from
    R_s = k_s (v_s - y_s) + c_s v_s'.

    Parameters
    ----------
    reference_load_N : (n,) pitch-link load of blade 1 at psi_j = 2 pi j / n, + tension [N]
    servo_extension_m : steady commanded servo extensions (y_f, y_l, y_a) [m]
    """
    loads = phase_shifted_blade_loads(reference_load_N)
    n = loads.shape[0]
    psi = 2.0 * np.pi * np.arange(n) / n
    y = np.asarray(servo_extension_m, dtype=float)
    force = generalised_pitch_link_force(psi, loads, params) + dynamics.servo_rows.T @ (dynamics.servo_stiffness_N_per_m * y)
    spectrum = np.fft.rfft(force, axis=0)
    omega_n = np.arange(spectrum.shape[0]) * dynamics.omega_rad_s
    rate = 1j * omega_n
    if n % 2 == 0:
        rate[-1] = 0.0
    impedance = (dynamics.stiffness_matrix[None] - omega_n[:, None, None] ** 2 * dynamics.mass_matrix[None]
                 + rate[:, None, None] * dynamics.damping_matrix[None])
    response = np.linalg.solve(impedance, spectrum[..., None])[..., 0]
    q, q_dot, q_ddot = (np.fft.irfft(factor[:, None] * response, n, axis=0)
                        for factor in (np.ones_like(rate), rate, -omega_n**2 + 0j))
    return ServoLoadSolution(dynamics.mass_kg, psi, loads, q, q_dot, q_ddot, servo_loads_from_motion(dynamics, q, q_dot, y))


def servo_loads_from_motion(dynamics: SwashplateDynamics, q, q_dot, servo_extension_m) -> np.ndarray:
    """(R_f, R_l, R_a), + tension, (n, 3) [N], from the plate motion: R_s = k_s (g_s . q - y_s) + c_s g_s . q'."""
    rows = dynamics.servo_rows
    y = np.asarray(servo_extension_m, dtype=float)
    return (np.asarray(q) @ rows.T - y) * dynamics.servo_stiffness_N_per_m \
        + (np.asarray(q_dot) @ rows.T) * dynamics.servo_damping_Ns_per_m
