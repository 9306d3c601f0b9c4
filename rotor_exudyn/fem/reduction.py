"""Modal reduction: the blade's equations projected on its first n coupled modes.

About the nonlinear steady state q_0 (``steady_state``) with the mass-normalised coupled modes Phi
(N x n, ``modes``), q(t) = q_0 + Phi eta(t) and

    Phi^T M Phi eta.. + Phi^T (C + G) Phi eta. + Phi^T K_T Phi eta = Phi^T (f_ext(t) - f_static)

(seed paper: "an eigenanalysis is performed on the linearized stiffness and mass matrices. The first
10 linearized modes are then chosen to transform the governing equations into the modal coordinate
system"). The modal system is linear about the nonlinear steady state: the moderate-deflection
nonlinearity of the oscillatory motion is kept only by the full FEM (``FullSystem``). Coriolis
(G) and root damping (C) couple the modes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotor_exudyn.fem.model import FemModel
from rotor_exudyn.fem.modes import LinearSystem, Modes, linearise, modes
from rotor_exudyn.fem.static import SteadyState

DEFAULT_MODES = 10


@dataclass(frozen=True, eq=False)
class ModalModel:
    """Reduced linear system in modal coordinates eta (n,).

    Fields
    ------
    basis : (N, n) mass-normalised mode shapes Phi on all DOFs
    frequency_rad_s : (n,) natural frequencies [rad/s]
    mass, damping, stiffness : (n, n) Phi^T M Phi (= I), Phi^T (C + G) Phi, Phi^T K_T Phi (= diag omega^2)
    q_steady : (N,) the steady state q_0 [m, rad]
    static_load : (N,) the constant load already in q_0, subtracted from f_ext(t) [N, N m]
    """

    basis: np.ndarray
    frequency_rad_s: np.ndarray
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    q_steady: np.ndarray
    static_load: np.ndarray

    is_linear = True

    @property
    def size(self) -> int:
        return self.frequency_rad_s.size

    def initial_coordinates(self) -> np.ndarray:
        return np.zeros(self.size)

    def mass_matrix(self) -> np.ndarray:
        return self.mass

    def generalised_load(self, load: np.ndarray) -> np.ndarray:
        """Phi^T (f - f_static) for a full nodal load vector f (N,)."""
        return self.basis.T @ (np.asarray(load) - self.static_load)

    def force(self, eta: np.ndarray, eta_dot: np.ndarray) -> np.ndarray:
        """K eta + C eta.: the internal force."""
        return self.stiffness @ eta + self.damping @ eta_dot

    def tangents(self, eta: np.ndarray, eta_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(K, C): the internal force's tangents (constant)."""
        return self.stiffness, self.damping

    def to_physical(self, eta: np.ndarray) -> np.ndarray:
        """q = q_0 + Phi eta, for eta of shape (n,) or (nt, n)."""
        return self.q_steady + np.asarray(eta) @ self.basis.T

    def rates_to_physical(self, eta_dot: np.ndarray) -> np.ndarray:
        return np.asarray(eta_dot) @ self.basis.T


def modal_model(model: FemModel, steady: SteadyState, n: int = DEFAULT_MODES,
                system: LinearSystem | None = None, basis: Modes | None = None, damping_ratio=0.0,
                corrections=()) -> ModalModel:
    """Project the blade linearised about ``steady`` on its first ``n`` coupled modes.

    ``damping_ratio`` (scalar or (n,)) adds modal viscous damping 2 zeta_k omega_k on the diagonal
    (the seed paper uses 4-5 % critical in flap to match the measured 1/rev flapping); the full-FEM
    equivalent is ``integrate.modal_damping_matrix``.

    ``corrections``: load vectors (N,) whose static response the basis must hold exactly (static
    correction vectors, appended after the modes; ``static_corrections``).
    """
    system = system or linearise(model, steady)
    basis = basis or modes(model, steady, n, system)
    phi = basis.shapes[:, :n]
    omega = basis.frequency_rad_s[:n]
    if len(corrections):
        extra, extra_omega = static_corrections(system, phi, corrections)
        phi, omega = np.hstack([phi, extra]), np.concatenate([omega, extra_omega])
    project = lambda matrix: phi.T @ matrix @ phi  # noqa: E731 - a one-line projection reads best
    ratio = np.zeros(omega.shape)
    ratio[:n] = np.broadcast_to(damping_ratio, (n,))
    damping = project(system.damping + system.gyroscopic) + np.diag(2.0 * ratio * omega)
    return ModalModel(basis=phi, frequency_rad_s=omega, mass=project(system.mass),
                      damping=damping, stiffness=project(system.stiffness),
                      q_steady=steady.q.copy(), static_load=steady.static_load.copy())


def static_corrections(system: LinearSystem, phi: np.ndarray, loads) -> tuple[np.ndarray, np.ndarray]:
    """Static correction vectors of ``loads`` for the modal basis ``phi`` (N, n): (shapes (N, k), omega (k,)).

    A concentrated load excites every mode, and a few modes hold only part of its static response:
    on the UH-60A the first 10 modes give 40 % of the root-pitch flexibility under a moment on the
    root torsion spring, the path of the controls (sum of phi_root^2 / omega^2 against 1 / K_c).
    The static response K_T^-1 f of each load, made M-orthogonal to the modes and to the corrections
    before it and mass-normalised, completes the basis; being M-orthogonal to eigenvectors it is
    K_T-orthogonal to them too, so the projected stiffness stays diagonal, with omega^2 = psi^T K_T psi.
    """
    free = system.free
    mass, stiffness = system.mass, system.stiffness
    columns = []
    for load in loads:
        psi = np.zeros(mass.shape[0])
        psi[free] = np.linalg.solve(stiffness[np.ix_(free, free)], np.asarray(load, dtype=float)[free])
        size = float(np.sqrt(psi @ mass @ psi))
        for other in [*phi.T, *columns]:
            psi -= (other @ mass @ psi) * other
        norm = float(np.sqrt(psi @ mass @ psi))
        if norm > 1e-9 * size:   # a load whose response the basis already holds adds nothing
            columns.append(psi / norm)
    shapes = np.array(columns).T.reshape(mass.shape[0], len(columns))
    omega = np.sqrt(np.clip(np.einsum("in,ij,jn->n", shapes, stiffness, shapes), 0.0, None))
    return shapes, omega
