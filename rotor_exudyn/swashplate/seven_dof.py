"""The 7-DOF blade-swashplate model: the 3-DOF plate and four rigid torsion blades (paper Fig. 22)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.linalg

from rotor_exudyn.analysis.harmonics import fourier_differentiation_matrix
from rotor_exudyn.swashplate.dynamics import RotationTerms, SwashplateDynamics, build_dynamics
from rotor_exudyn.swashplate.kinematics import disk_rows, pitch_link_azimuths
from rotor_exudyn.swashplate.parameters import BLADES, SwashplateParameters

# Root aerodynamic pitching moment of a blade at azimuth psi [rad] -> + nose up [N m]; vectorised over arrays of any shape.
RootMoment = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True, eq=False)
class CoupledSolution:
    """Periodic response of the 7-DOF model, one revolution (blade 1 azimuth psi_j = 2 pi j / n).

    Fields
    ------
    psi_rad : (n,); servo_extension_m : (3,) (y_f, y_l, y_a) [m]
    swashplate : (n, 3) q = (z, alpha_x, alpha_y) [m, rad]
    root_pitch_rad : (n, 4) theta_1..theta_4, + nose up [rad]
    pitch_link_loads_N : (n, 4) P_k = k_pl (h theta_k - g_k . q), + tension [N]
    servo_loads_N : (n, 3) (R_f, R_l, R_a) [N]
    """

    psi_rad: np.ndarray
    servo_extension_m: np.ndarray
    swashplate: np.ndarray
    root_pitch_rad: np.ndarray
    pitch_link_loads_N: np.ndarray
    servo_loads_N: np.ndarray

    def root_pitch_controls_rad(self, blade: int = 0) -> np.ndarray:
        """(theta_0, theta_1c, theta_1s) of theta_k(psi_k) = theta_0 + theta_1c cos psi_k + theta_1s sin psi_k."""
        return _controls(self.root_pitch_rad[:, blade], self.psi_rad + 2 * np.pi * blade / BLADES)


def _controls(theta: np.ndarray, azimuth: np.ndarray) -> np.ndarray:
    n = theta.shape[0]
    return np.array([theta.mean(axis=0), 2.0 / n * np.cos(azimuth) @ theta, 2.0 / n * np.sin(azimuth) @ theta])


@dataclass(frozen=True, eq=False)
class CoupledModel:
    """7-DOF matrices x = (z, alpha_x, alpha_y, theta_1..theta_4): M x'' + D x' + K(psi) x = F(psi).

    Fields
    ------
    params : SwashplateParameters; swashplate : SwashplateDynamics (servos only)
    mass_matrix, damping_matrix : (7, 7)
    """

    params: SwashplateParameters
    swashplate: SwashplateDynamics
    mass_matrix: np.ndarray
    damping_matrix: np.ndarray

    def stiffness(self, psi_rad) -> np.ndarray:
        """K(psi), (n, 7, 7): servos, pitch links k_pl (h theta_k - g_k . q)^2 / 2, root propeller moment."""
        p = self.params
        rows = disk_rows(pitch_link_azimuths(psi_rad, p.pitch_link_phase_rad), p.pitch_link_radius_m)  # (n, 4, 3)
        k, h = p.pitch_link_stiffness_N_per_m, p.pitch_horn_arm_m
        blade = (k * h**2 + p.propeller_inertia_kgm2 * p.omega_rad_s**2) * np.eye(BLADES)
        matrix = np.zeros((rows.shape[0], 7, 7))
        matrix[:, :3, :3] = self.swashplate.stiffness_matrix + k * np.swapaxes(rows, 1, 2) @ rows
        matrix[:, :3, 3:] = -k * h * np.swapaxes(rows, 1, 2)
        matrix[:, 3:, :3] = -k * h * rows
        matrix[:, 3:, 3:] = blade
        return matrix

    def pitch_link_loads(self, psi_rad, state: np.ndarray) -> np.ndarray:
        """P_k = k_pl (h theta_k - g(psi_k + phi, r) . q), (n, 4) [N], from states (n, 7)."""
        p = self.params
        rows = disk_rows(pitch_link_azimuths(psi_rad, p.pitch_link_phase_rad), p.pitch_link_radius_m)
        foot = np.einsum("nki,ni->nk", rows, state[:, :3])
        return p.pitch_link_stiffness_N_per_m * (p.pitch_horn_arm_m * state[:, 3:] - foot)

    def blade_forces(self, psi_rad, aero_moment: RootMoment) -> np.ndarray:
        """F(psi) of the aerodynamic root moments M_aero(psi_k) on blades 1-4, (n, 7)."""
        force = np.zeros((np.size(psi_rad), 7))
        force[:, 3:] = aero_moment(pitch_link_azimuths(psi_rad, 0.0))
        return force

    def servo_forces(self) -> np.ndarray:
        """dF/dy (7, 3): a servo extension y_s pushes with k_s y_s g_s."""
        force = np.zeros((7, 3))
        force[:3] = self.swashplate.servo_rows.T * self.swashplate.servo_stiffness_N_per_m
        return force


def build_coupled_model(params: SwashplateParameters, mass_kg: float | None = None,
                        rotation_terms: RotationTerms | str = RotationTerms.GYROSCOPIC) -> CoupledModel:
    """7-DOF model: the 3-DOF swashplate (default mass ``params.mass_kg``) and four rigid torsion blades."""
    swashplate = build_dynamics(params, params.mass_kg if mass_kg is None else mass_kg, rotation_terms)
    mass = scipy.linalg.block_diag(swashplate.mass_matrix, params.blade_torsion_inertia_kgm2() * np.eye(BLADES))
    damping = scipy.linalg.block_diag(swashplate.damping_matrix, np.zeros((BLADES, BLADES)))
    return CoupledModel(params, swashplate, mass, damping)


def _collocation_matrix(model: CoupledModel, psi: np.ndarray) -> np.ndarray:
    """Fourier collocation of M x'' + D x' + K(psi) x over one period: (7n, 7n), state index j*7 + i."""
    omega = model.params.omega_rad_s
    diff = fourier_differentiation_matrix(psi.size)
    matrix = omega**2 * np.kron(diff @ diff, model.mass_matrix) + omega * np.kron(diff, model.damping_matrix)
    stiffness = model.stiffness(psi)
    for j in range(psi.size):
        matrix[7 * j:7 * j + 7, 7 * j:7 * j + 7] += stiffness[j]
    return matrix


def solve_coupled_periodic(model: CoupledModel, aero_moment: RootMoment, servo_extension_m=(0.0, 0.0, 0.0),
                           n_points: int = 91) -> CoupledSolution:
    """Periodic response of the 7-DOF model for given servo extensions (Fourier collocation)."""
    return _coupled_responses(model, aero_moment, n_points).with_servos(np.asarray(servo_extension_m, float))


@dataclass(frozen=True, eq=False)
class _Superposition:
    """Periodic states of the aero load alone and of unit servo extensions (the model is linear)."""

    model: CoupledModel
    psi: np.ndarray
    aero: np.ndarray        # (n, 7)
    per_servo: np.ndarray   # (3, n, 7)

    def servo_jacobian(self) -> np.ndarray:
        """d(blade 1's theta_0, theta_1c, theta_1s) / dy (3, 3)."""
        return np.column_stack([_controls(self.per_servo[s][:, 3], self.psi) for s in range(3)])

    def with_servos(self, y: np.ndarray) -> CoupledSolution:
        state = self.aero + np.tensordot(y, self.per_servo, axes=1)
        sw = self.model.swashplate
        servo_loads = (state[:, :3] @ sw.servo_rows.T - y) * sw.servo_stiffness_N_per_m
        # servo damping acts on v' alone (y is steady): spectral derivative of the periodic samples
        rate = fourier_differentiation_matrix(self.psi.size) @ state[:, :3] * self.model.params.omega_rad_s
        servo_loads = servo_loads + (rate @ sw.servo_rows.T) * sw.servo_damping_Ns_per_m
        return CoupledSolution(self.psi, y, state[:, :3], state[:, 3:], self.model.pitch_link_loads(self.psi, state),
                               servo_loads)


def _coupled_responses(model: CoupledModel, aero_moment: RootMoment, n_points: int) -> _Superposition:
    psi = 2.0 * np.pi * np.arange(n_points) / n_points
    lu = scipy.linalg.lu_factor(_collocation_matrix(model, psi))
    rhs = np.column_stack([model.blade_forces(psi, aero_moment).ravel()]
                          + [np.tile(model.servo_forces()[:, s], n_points) for s in range(3)])
    states = scipy.linalg.lu_solve(lu, rhs).reshape(n_points, 7, 4)
    return _Superposition(model, psi, states[..., 0], np.moveaxis(states[..., 1:], 2, 0))


@dataclass(frozen=True, eq=False)
class TrimResult:
    """Steady servo extensions giving blade 1 the target root pitch controls.

    Fields
    ------
    target_rad, achieved_rad : (theta_0, theta_1c, theta_1s) [rad]
    servo_extension_m : (y_f, y_l, y_a) [m]
    solution : CoupledSolution with those extensions
    """

    target_rad: np.ndarray
    achieved_rad: np.ndarray
    servo_extension_m: np.ndarray
    solution: CoupledSolution


def trim_servo_extensions(model: CoupledModel, target_controls_rad, aero_moment: RootMoment,
                          n_points: int = 91) -> TrimResult:
    """Servo extensions (y_f, y_l, y_a) whose periodic response has the target root pitch.

    Linear superposition: theta(y) = theta_aero + J y with J from three unit-extension solutions
    sharing one factorisation; y = J^-1 (target - theta_aero). The root pitch includes the
    pitch-link and servo flexibility under the aerodynamic moment and the propeller moment.
    """
    superposition = _coupled_responses(model, aero_moment, n_points)
    base = _controls(superposition.aero[:, 3], superposition.psi)   # blade 1
    target = np.asarray(target_controls_rad, dtype=float)
    y = np.linalg.solve(superposition.servo_jacobian(), target - base)
    solution = superposition.with_servos(y)
    return TrimResult(target, solution.root_pitch_controls_rad(), y, solution)


def servo_pitch_jacobian(model: CoupledModel, n_points: int = 91) -> np.ndarray:
    """d(theta_0, theta_1c, theta_1s of blade 1) / d(y_f, y_l, y_a), (3, 3) [rad/m]: the model is
    linear, so this is the trim Jacobian of any rotor on this swashplate to the 7-DOF model's accuracy."""
    return _coupled_responses(model, lambda psi: np.zeros_like(psi), n_points).servo_jacobian()
