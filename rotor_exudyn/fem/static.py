"""Nonlinear steady deflection of the rotating blade under centrifugal (and optional static) load.

Solves, for the free DOFs of q at control angle theta_c,

    r(q) = f_U(q) - f_cf(q) + K_root q - K_c theta_c e_pitch - f_ext = 0

by Newton's method with the exact tangent (``model.state_arrays``), starting from the rigidly pitched
undeformed blade (phi = theta_c). If full Newton does not converge, the load (rotor speed squared
and f_ext) is applied in increments, each solved by Newton (continuation); failing that, f_ext
alone in increments at full rotor speed from the centrifugal solution.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from rotor_exudyn.fem.model import FemModel, restoring_arrays

RELATIVE_TOLERANCE = 1e-10   # on |r| relative to the largest generalised force of the problem
MAX_ITERATIONS = 30
CONTINUATION_STEPS = (1, 4, 16)


@dataclass(frozen=True, eq=False)
class SteadyState:
    """Converged steady deflection.

    Fields
    ------
    q : (N,) global DOFs [m, rad]; phi includes the root pitch (control minus spring deflection)
    collective_rad : control angle theta_c at the spring base [rad]
    omega_rad_s : rotor speed of the solution [rad/s]
    static_load : (N,) constant external load included (zeros for pure centrifugal load) [N, N m]
    iterations : Newton iterations in total
    residual_norm : final |r| on the free DOFs [N, N m]
    """

    q: np.ndarray
    collective_rad: float
    omega_rad_s: float
    static_load: np.ndarray
    iterations: int
    residual_norm: float

    def root_pitch_rad(self, model: FemModel) -> float:
        """Pitch of the root section, theta_c minus the control-spring deflection [rad]."""
        return float(self.q[model.root.pitch_dof])


class SteadyStateError(RuntimeError):
    """Newton's method did not converge even with load increments."""


def steady_state(model: FemModel, collective_rad: float, static_load: np.ndarray | None = None) -> SteadyState:
    """Nonlinear steady deflection at control angle ``collective_rad`` (see module doc).

    Parameters
    ----------
    model : FemModel
    collective_rad : float
        Control angle theta_c: the spring base of the root torsion spring (or the root pitch itself
        with rigid controls) [rad].
    static_load : (N,) array, optional
        Constant external generalised load (e.g. steady airloads) [N, N m].

    Raises
    ------
    SteadyStateError
        If no continuation schedule converges.
    """
    f_ext = np.zeros(model.dof_count) if static_load is None else np.asarray(static_load, dtype=float)
    failures = []
    for steps in CONTINUATION_STEPS:
        try:
            q, iterations, residual = _continuation(model, collective_rad, f_ext, steps)
        except (SteadyStateError, np.linalg.LinAlgError, scipy.linalg.LinAlgError) as error:
            failures.append(f"{steps} step(s): {error}")
            continue
        return SteadyState(q=q, collective_rad=float(collective_rad), omega_rad_s=model.omega_rad_s,
                           static_load=f_ext, iterations=iterations, residual_norm=residual)
    if np.any(f_ext):
        # Heavy airloads on a soft articulated blade: the rotor speed and the load raised together
        # can fail where the load raised at full speed, from the centrifugal solution, does not.
        unloaded = steady_state(model, collective_rad)
        for steps in CONTINUATION_STEPS[1:]:
            try:
                q, iterations, residual = _load_continuation(model, collective_rad, f_ext, steps, unloaded.q)
            except (SteadyStateError, np.linalg.LinAlgError, scipy.linalg.LinAlgError) as error:
                failures.append(f"{steps} load step(s) at full speed: {error}")
                continue
            return SteadyState(q=q, collective_rad=float(collective_rad), omega_rad_s=model.omega_rad_s,
                               static_load=f_ext, iterations=unloaded.iterations + iterations, residual_norm=residual)
    raise SteadyStateError("steady state did not converge: " + "; ".join(failures))


def _continuation(model: FemModel, collective_rad: float, f_ext: np.ndarray, steps: int):
    q = model.rigid_pitch(collective_rad)
    q[model.root.fixed_dofs] = model.prescribed_values(collective_rad)[model.root.fixed_dofs]
    total = 0
    residual = 0.0
    for fraction in np.arange(1, steps + 1) / steps:
        stage = dataclasses.replace(model, omega_rad_s=model.omega_rad_s * np.sqrt(fraction))
        q, iterations, residual = _newton(stage, collective_rad, fraction * f_ext, q)
        total += iterations
    return q, total, residual


def _load_continuation(model: FemModel, collective_rad: float, f_ext: np.ndarray, steps: int, q: np.ndarray):
    total = 0
    residual = 0.0
    for fraction in np.arange(1, steps + 1) / steps:
        q, iterations, residual = _newton(model, collective_rad, fraction * f_ext, q)
        total += iterations
    return q, total, residual


def _newton(model: FemModel, collective_rad: float, f_ext: np.ndarray, q: np.ndarray):
    free = model.free_dofs()
    control = model.root.control_load(model.dof_count, collective_rad)
    q = q.copy()
    scale = None
    for iteration in range(MAX_ITERATIONS + 1):
        restoring, tangent = restoring_arrays(model, q)
        residual = (restoring - control - f_ext)[free]
        if scale is None:
            scale = _force_scale(model, restoring, control, f_ext, free)
        norm = float(np.linalg.norm(residual))
        if norm <= RELATIVE_TOLERANCE * scale:
            return q, iteration, norm
        if iteration == MAX_ITERATIONS:
            break
        step = scipy.linalg.solve(tangent[np.ix_(free, free)], -residual, assume_a="sym")
        q[free] += step
        if not np.all(np.isfinite(q)):
            raise SteadyStateError("Newton step produced non-finite values")
    raise SteadyStateError(f"no convergence in {MAX_ITERATIONS} iterations (|r| = {norm:.3g}, scale {scale:.3g})")


def _force_scale(model: FemModel, restoring, control, f_ext, free) -> float:
    """Reference force for the convergence test: centrifugal, control and external loads."""
    centrifugal = model.points.mass_kg_per_m * model.omega_rad_s**2 * model.points.x_m
    return max(float(np.sum(centrifugal * model.points.weight_m)), float(np.linalg.norm(control[free])),
               float(np.linalg.norm(f_ext[free])), float(np.linalg.norm(restoring[free])), 1.0)
