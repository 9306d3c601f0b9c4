"""HHT-alpha time integration of the full FEM and of the modal system under prescribed loads.

Hilber, Hughes and Taylor (1977), with alpha in [-1/3, 0], beta = (1 - alpha)^2 / 4,
gamma = 1/2 - alpha (second order, unconditionally stable, numerical damping of high frequencies
growing with |alpha|; the seed paper integrates with "Newmark's method with Hilber-Hughes-Taylor
correction"). For a system M y.. + F(y, y.) = f(t), step n -> n+1 solves

    M a_{n+1} + (1 + alpha) F(y_{n+1}, v_{n+1}) - alpha F(y_n, v_n) = (1 + alpha) f_{n+1} - alpha f_n,
    y_{n+1} = y_n + h v_n + h^2 ((1/2 - beta) a_n + beta a_{n+1}),
    v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1}),

for y_{n+1} by Newton's method with the Jacobian M / (beta h^2) + (1 + alpha)(K_t + gamma / (beta h) C_t).

A *system* is :class:`FullSystem` (nonlinear full FEM on the free DOFs) or
``reduction.ModalModel`` (linear, modal coordinates); both map the full nodal load vector
``load_fn(t, q) -> (N,)`` to their own coordinates. The load function sees the physical state q,
so follower loads (airloads in the deformed section frame) are evaluated where the blade is.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from rotor_exudyn.fem.model import FemModel, damping_matrix, restoring_force, restoring_tangents, state_arrays
from rotor_exudyn.fem.static import SteadyState

# Polynomial extrapolation of the acceleration from the last 1-3 steps (newest first): the first
# guess of each step's Newton iteration. Measured on the UH-60A full FEM (8534, 1 deg steps):
# 2.32 Newton corrections per step with the linear guess, 1.87 with the quadratic, 2.03 with a cubic.
EXTRAPOLATION = ((1.0,), (2.0, -1.0), (3.0, -3.0, 1.0))
NEWTON_TOLERANCE = 1e-9   # residual relative to the largest force term of the step
MAX_NEWTON = 20


class FullSystem:
    """The nonlinear full FEM about its steady state, coordinates = free DOFs of q.

    M y.. + (C + G) y. + r(q) = f_ext(t, q)[free], with r = f_U - f_cf + K_root q - K_c theta_c e_pitch
    fully nonlinear; M and G are taken at the steady state. G is exactly constant for the elastic-axis
    terms (the Coriolis coupling 2 Omega m (u. v - v. u) of T_1 = m Omega . (p x p.) is linear in q);
    only its small c.g.-offset and rotary-inertia parts vary with q and are frozen at q_0, like M
    (moderate-deflection inertia, module doc of ``rotor_exudyn.fem.element``).
    """

    is_linear = False

    def __init__(self, model: FemModel, steady: SteadyState, extra_damping: np.ndarray | None = None,
                 strain_rate_damping_s: float = 0.0):
        """``extra_damping`` (N, N), e.g. ``modal_damping_matrix``, is added to the root dampers;
        ``strain_rate_damping_s`` is beta of the structural damping force beta K_U(q) q. (``set_damping``)."""
        self.model = model
        self.steady = steady
        self.free = model.free_dofs()
        arrays = state_arrays(model, steady.q)
        self._mass = arrays.mass[np.ix_(self.free, self.free)]
        self._base_damping = damping_matrix(model) + arrays.gyroscopic
        self.set_damping(extra_damping, strain_rate_damping_s)
        self._control = model.root.control_load(model.dof_count, steady.collective_rad)[self.free]
        self._q = steady.q.copy()

    def set_damping(self, extra_damping: np.ndarray | None, strain_rate_damping_s: float = 0.0) -> None:
        """Replace the damping added to the root dampers and Coriolis terms: a constant matrix (N, N)
        or None, and the structural damping beta K_U(q) q., with K_U the strain-energy tangent at the
        current state. Taken at the current state, it vanishes for rigid motions (a K_U frozen at
        the undeformed blade would damp the axial shortening of a rigidly flapping blade: 3.6 kN
        of spurious axial force on counter 8534 at 1 % structural damping)."""
        damping = self._base_damping + (0.0 if extra_damping is None else extra_damping)
        self._damping = damping[np.ix_(self.free, self.free)]
        self._beta = float(strain_rate_damping_s)

    @property
    def size(self) -> int:
        return self.free.size

    def initial_coordinates(self) -> np.ndarray:
        return self.steady.q[self.free].copy()

    def mass_matrix(self) -> np.ndarray:
        return self._mass

    def generalised_load(self, load: np.ndarray) -> np.ndarray:
        return np.asarray(load)[self.free]

    def force(self, y: np.ndarray, y_dot: np.ndarray) -> np.ndarray:
        """F(y, y.) = r(q) + (C + G) y. + beta K_U(q) y. (closed-form gradients, no tangent matrices)."""
        restoring, strain_rate = restoring_force(self.model, self.to_physical(y), self.rates_to_physical(y_dot))
        return restoring[self.free] - self._control + self._damping @ y_dot + self._beta * strain_rate[self.free]

    def tangents(self, y: np.ndarray, y_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(K_t, C_t) at (y, y.): dF/dy, with the structural damping's d(K_U(q) y.)/dq, and dF/dy."""
        tangent, k_strain, k_rate = restoring_tangents(self.model, self.to_physical(y), self.rates_to_physical(y_dot))
        free = np.ix_(self.free, self.free)
        return tangent[free] + self._beta * k_rate[free], self._damping + self._beta * k_strain[free]

    def to_physical(self, y: np.ndarray) -> np.ndarray:
        y = np.asarray(y)
        q = np.empty(y.shape[:-1] + self._q.shape)
        q[...] = self._q
        q[..., self.free] = y
        return q

    def rates_to_physical(self, y_dot: np.ndarray) -> np.ndarray:
        y_dot = np.asarray(y_dot)
        q = np.zeros(y_dot.shape[:-1] + self._q.shape)
        q[..., self.free] = y_dot
        return q


def modal_damping_matrix(mass: np.ndarray, shapes: np.ndarray, frequency_rad_s: np.ndarray, damping_ratio) -> np.ndarray:
    """C = M Phi diag(2 zeta omega) Phi^T M: damps the mass-normalised modes Phi (N, n) by zeta and no others."""
    weights = 2.0 * np.broadcast_to(damping_ratio, frequency_rad_s.shape) * frequency_rad_s
    mode_forces = mass @ shapes
    return (mode_forces * weights) @ mode_forces.T


@dataclass(frozen=True, eq=False)
class TimeHistory:
    """Response at the output times.

    Fields
    ------
    t_s : (nt,) times [s]
    q : (nt, N) all DOFs of the full FEM (physical, [m, rad]); for a modal system q_0 + Phi eta
    q_dot : (nt, N) their rates [m/s, rad/s]
    coordinates : (nt, m) the integrated coordinates (free DOFs, or modal eta)
    newton_iterations : (nt,) Newton iterations per step (0 at t_0)
    alpha : HHT parameter used
    """

    t_s: np.ndarray
    q: np.ndarray
    q_dot: np.ndarray
    coordinates: np.ndarray
    newton_iterations: np.ndarray
    alpha: float


class IntegrationError(RuntimeError):
    """Newton's method did not converge within a time step."""


def integrate_hht(system, load_fn, t, alpha: float = -0.1, tolerance: float = NEWTON_TOLERANCE) -> TimeHistory:
    """Integrate ``system`` from rest at its initial coordinates over the times ``t``.

    Parameters
    ----------
    system : FullSystem or ModalModel
    load_fn : callable (t [s], q (N,) [m, rad]) -> (N,) full nodal load vector [N, N m]; it sees
        the state, so follower loads are evaluated at the current iterate
    t : (nt,) increasing output times; the steps are their differences [s]
    alpha : HHT parameter in [-1/3, 0]
    tolerance : Newton residual relative to the step's largest force term

    Raises
    ------
    ValueError for alpha outside [-1/3, 0]; IntegrationError if a step does not converge.
    """
    t = np.asarray(t, dtype=float)
    stepper = HhtStepper(system, lambda time, y: system.generalised_load(load_fn(time, system.to_physical(y))),
                         float(t[0]), alpha, tolerance)
    ys, vs, iterations = [stepper.y], [stepper.v], [0]
    for h in np.diff(t):
        iterations.append(stepper.step(float(h)))
        ys.append(stepper.y)
        vs.append(stepper.v)
    coordinates = np.array(ys)
    return TimeHistory(t_s=t, q=system.to_physical(coordinates), q_dot=system.rates_to_physical(np.array(vs)),
                       coordinates=coordinates, newton_iterations=np.array(iterations), alpha=alpha)


class HhtStepper:
    """The HHT-alpha march of a system, one step at a time (module doc), from rest.

    Between steps the caller may change the system's damping (then ``refresh``) or the load
    function's inputs. Newton's method is modified: the LU factors of the iteration matrix are
    reused for as long as they converge fast (always, for a linear system, until h or the damping
    changes), and the loads are re-evaluated at every iterate, which makes the follower part of
    the loads converge as a fixed point.
    """

    # A nonlinear system's iteration matrix is refactored once a step needs more iterations than this.
    REFACTOR_AFTER = 3

    def __init__(self, system, load_fn, t0: float = 0.0, alpha: float = -0.1, tolerance: float = NEWTON_TOLERANCE):
        """``load_fn(t, y)`` is the load in the system's own coordinates (``system.generalised_load``
        of the nodal load at the state ``system.to_physical(y)``)."""
        if not -1.0 / 3.0 <= alpha <= 0.0:
            raise ValueError(f"HHT alpha must lie in [-1/3, 0], got {alpha!r}")
        self.system, self.load_fn, self.alpha, self.tolerance = system, load_fn, alpha, tolerance
        self.beta, self.gamma = (1.0 - alpha) ** 2 / 4.0, 0.5 - alpha
        self.mass = system.mass_matrix()
        self.t = t0
        self.y = system.initial_coordinates()
        self.v = np.zeros_like(self.y)
        self._factored_for = None
        self._trend, self._trend_h = [], None
        self.imbalance = system.force(self.y, self.v) - load_fn(t0, self.y)
        self.a = scipy.linalg.solve(self.mass, -self.imbalance, assume_a="sym")
        self.refresh()

    def refresh(self) -> None:
        """Take up a change of the system (its damping) from the next step on.

        The state, the acceleration and the force balance of the last step are kept: the march
        is HHT for a system whose damping jumps between t_n and t_{n+1}. That costs the step
        across the jump first-order accuracy, an error that decays with the transient it starts
        (the flight's settling damping changes only while the march settles). Restarting instead
        with the acceleration of the equation of motion at the new damping, M a = f - F, keeps
        second order but brings back the high-frequency content that HHT has damped out of the
        stiff axial modes: on counter 8534 it raised the acceleration norm from 1e3 to 3e4 when
        the settling damping halved, and the next step's Newton iteration stalled.
        """
        self._factors = None
        self._inverse = None
        self._contraction = None

    def restart(self, t: float, y: np.ndarray, v: np.ndarray) -> None:
        """Continue from the state (y, v) at time t, with the acceleration of the equation of
        motion there, M a = f - F (for the modal system; on the full FEM that brings back the
        stiff axial content ``refresh`` explains)."""
        self.t, self.y, self.v = t, np.array(y, dtype=float), np.array(v, dtype=float)
        self.imbalance = self.system.force(self.y, self.v) - self.load_fn(t, self.y)
        self.a = scipy.linalg.solve(self.mass, -self.imbalance, assume_a="sym")
        self._trend = []
        self.refresh()

    def step(self, h: float) -> int:
        """Advance by h [s]; returns the Newton corrections taken.

        A step ends when the residual is within the tolerance, or when the correction just applied
        is predicted to bring it there: the residual times the contraction of the modified-Newton
        iteration observed in this step (or the last one). That saves the residual evaluation
        that would only confirm convergence, one per step in most steps.
        """
        if self.system.is_linear:
            return self._linear_step(h)
        system, alpha, beta = self.system, self.alpha, self.beta
        y, v, a = self.y, self.v, self.a
        t_next = self.t + h
        predictor = y + h * v + h * h * (0.5 - beta) * a
        y_next = predictor + beta * h * h * self._acceleration_guess(h)
        history = alpha * self.imbalance
        fresh = False
        previous = np.inf
        corrections = 0
        contraction = self._contraction
        for iteration in range(1, MAX_NEWTON + 1):
            a_next, v_next = self._newmark(y_next, predictor, h)
            force_next = system.force(y_next, v_next)
            load_next = self.load_fn(t_next, y_next)
            rhs = (1.0 + alpha) * load_next + history
            inertia = self.mass @ a_next
            residual = inertia + (1.0 + alpha) * force_next - rhs
            scale = max(_norm(inertia), _norm(force_next), _norm(rhs), 1.0)
            norm = _norm(residual)
            if not np.isfinite(norm):
                break
            if norm <= self.tolerance * scale:
                break
            if corrections and not fresh:
                contraction = norm / previous
            slow = corrections >= self.REFACTOR_AFTER or norm > previous
            if self._factors is None or self._factored_for != h or (slow and not fresh):
                self._factor(y_next, v_next, h)
                fresh, contraction = True, None
            previous = norm
            # (finite: checked above)
            y_next = y_next - scipy.linalg.lu_solve(self._factors, residual, check_finite=False)
            corrections += 1
            if contraction is not None and contraction * norm <= self.tolerance * scale:
                a_next, v_next = self._newmark(y_next, predictor, h)
                norm = contraction * norm
                break
        if not (np.isfinite(norm) and norm <= self.tolerance * scale):
            raise IntegrationError(f"HHT step to t = {t_next:.6g} s did not converge in {iteration} Newton iterations "
                                   f"(|r| = {norm:.3g}, scale {scale:.3g})")
        if corrections > self.REFACTOR_AFTER:
            self._factors = None   # slow convergence: a fresh matrix for the next step
        self._contraction = None if self._factors is None else contraction
        self._advance(h, y_next, v_next, a_next, history)
        return corrections

    def _linear_step(self, h: float) -> int:
        """The step of a linear system: J y_{n+1} = (1 + alpha) L(t_{n+1}, y_{n+1}) + c_n with the
        constant iteration matrix J and c_n from the last step, the loads' dependence on the state
        (follower airloads) by fixed-point iteration. The residual of an iterate is (1 + alpha)
        times the change of the load it causes: the same test as Newton's, without its algebra."""
        system, alpha, beta, gamma = self.system, self.alpha, self.beta, self.gamma
        y, v, a = self.y, self.v, self.a
        if self._inverse is None or self._factored_for != h:
            k, self._linear_damping = system.tangents(y, v)
            self._inverse = np.linalg.inv(self._iteration_matrix(k, self._linear_damping, h))
            self._factored_for = h
        t_next = self.t + h
        predictor = y + h * v + h * h * (0.5 - beta) * a
        damping = self._linear_damping
        history = alpha * self.imbalance
        constant = (history + self.mass @ predictor / (beta * h * h)
                    + (1.0 + alpha) * (damping @ (gamma / (beta * h) * predictor - v - h * (1.0 - gamma) * a)))
        load = self.load_fn(t_next, predictor + beta * h * h * self._acceleration_guess(h))
        for iteration in range(1, MAX_NEWTON + 1):
            y_next = self._inverse @ ((1.0 + alpha) * load + constant)
            load_next = self.load_fn(t_next, y_next)
            difference = load_next - load
            load = load_next
            norm = (1.0 + alpha) * _norm(difference)
            scale = max(_norm((1.0 + alpha) * load_next + history), 1.0)
            if not np.isfinite(norm):
                break
            if norm <= self.tolerance * scale:
                break
        if not (np.isfinite(norm) and norm <= self.tolerance * scale):
            raise IntegrationError(f"HHT step to t = {t_next:.6g} s: the state-dependent loads did not converge in "
                                   f"{iteration} passes (|r| = {norm:.3g}, scale {scale:.3g})")
        a_next, v_next = self._newmark(y_next, predictor, h)
        self._advance(h, y_next, v_next, a_next, history)
        return iteration

    def _acceleration_guess(self, h: float) -> np.ndarray:
        """The acceleration extrapolated from the last steps of this size (``EXTRAPOLATION``): the first guess."""
        if self._trend_h != h or not self._trend:
            return self.a
        weights = EXTRAPOLATION[len(self._trend) - 1]
        guess = weights[0] * self._trend[0]
        for weight, past in zip(weights[1:], self._trend[1:]):
            guess = guess + weight * past
        return guess

    def _advance(self, h, y_next, v_next, a_next, history) -> None:
        """Take the step. F - f at the new state follows from the step's equation, which the state
        satisfies to the tolerance: (1 + alpha)(F - f)_{n+1} = -M a_{n+1} + alpha (F - f)_n."""
        self._trend = ([a_next] + self._trend)[: len(EXTRAPOLATION)] if self._trend_h == h else [a_next]
        self._trend_h = h
        self.imbalance = (history - self.mass @ a_next) / (1.0 + self.alpha)
        self.t, self.y, self.v, self.a = self.t + h, y_next, v_next, a_next

    def _newmark(self, y_next, predictor, h):
        """(a_{n+1}, v_{n+1}) of the iterate y_{n+1} (module doc)."""
        a_next = (y_next - predictor) / (self.beta * h * h)
        return a_next, self.v + h * ((1.0 - self.gamma) * self.a + self.gamma * a_next)

    def _iteration_matrix(self, k_t, c_t, h) -> np.ndarray:
        """M / (beta h^2) + (1 + alpha)(K_t + gamma / (beta h) C_t)."""
        beta, gamma = self.beta, self.gamma
        return self.mass / (beta * h * h) + (1.0 + self.alpha) * (k_t + gamma / (beta * h) * c_t)

    def _factor(self, y, v, h) -> None:
        self._factors = scipy.linalg.lu_factor(self._iteration_matrix(*self.system.tangents(y, v), h))
        self._factored_for = h


def _norm(vector: np.ndarray) -> float:
    """Euclidean norm (np.linalg.norm costs more than the product for these short vectors)."""
    return float(np.sqrt(vector @ vector))


def last_revolution(t_s: np.ndarray, omega_rad_s: float) -> np.ndarray:
    """Indices of the samples of the last full revolution, end point excluded (for ``harmonics``).

    The output times must step uniformly by an integer fraction of a revolution.
    """
    t = np.asarray(t_s, dtype=float)
    step = t[1] - t[0]
    per_rev = 2.0 * np.pi / (omega_rad_s * step)
    count = int(round(per_rev))
    if abs(per_rev - count) > 1e-6 * count or t.size < count + 1:
        raise ValueError(f"need uniform steps of an integer fraction of a revolution and at least one revolution "
                         f"(got {per_rev:.6g} steps per revolution, {t.size} samples)")
    return np.arange(t.size - 1 - count, t.size - 1)
