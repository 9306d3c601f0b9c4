"""The tangent of the multibody rotor's time integration, carried along a revolution.

For m changes of the state at the start of a step, how much the state at its end changes: the
derivative of one generalized-alpha step (Exudyn's ``MainSolverImplicitSecondOrder``), applied
step after step. Newton-Picard uses it to build the blade's own one-revolution map from the
revolution it runs anyway (``flight.newton_picard``).

Exudyn's step, with h the step, (alpha_m, alpha_f, beta, gamma) its generalized-alpha
parameters and a_alg its algorithmic accelerations, predicts

    a_alg* = (alpha_f a_n - alpha_m a_alg,n) / (1 - alpha_m)
    q~ = q_n + h v_n + h^2 (1/2 - beta) a_alg,n + h^2 beta a_alg*
    v~ = v_n + h (1 - gamma) a_alg,n + h gamma a_alg*

and solves R(q, v, a, lambda) = 0 (the equations of motion and the constraints at the step's end)
for q, with v = v~ + gamma' (q - q~), a = beta' (q - q~), gamma' = gamma / (h beta),
beta' = (1 - alpha_m) / (h^2 beta (1 - alpha_f)); then a_alg,n+1 = a_alg* + (1 - alpha_f) /
(1 - alpha_m) a. All of it is linear but R, whose derivative along each change is differenced on
Exudyn's own residual at the converged step: Exudyn's Newton Jacobian is not the exact derivative
(it leaves out the Euler parameters' norm direction, which matters most for a blade turned 180 deg
from +x; with a differenced Jacobian Exudyn needs 1.96 Newton iterations a step instead of 2.62,
docs/periodic_solution.md) and is only used to solve, as Newton's method does. Each iteration
brings the residual 1e4 times down (measured). One is not enough: its error grows in the stiff
directions, and a change with large accelerations (a state restarted with consistent ones) left
the tangent 3300 times off after a quarter revolution (measured); two hold it. Against differenced marches the tangent of a quarter revolution agrees to
3e-5 in the coordinates and 6e-5 in the velocities, the marches' own nonlinearity
(``tests/test_tangent.py``).

The span dampers are loads set once per step from the state at its start
(``multibody.span_damping``): their change enters explicitly.
"""
from __future__ import annotations

from dataclasses import dataclass

import exudyn as exu
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

CURRENT = exu.ConfigurationType.Current
START_OF_STEP = exu.ConfigurationType.StartOfStep
# The differencing step along a change, of its largest coordinate change [m or rad]: far above
# round-off of coordinates of a few metres (1e-15), far below where R turns nonlinear.
DIFFERENCE_STEP = 1e-7
# Newton iterations on each step's linearised equations (module doc).
ITERATIONS = 2


@dataclass
class StateChanges:
    """m changes (columns) of the integrator's state: coordinates, velocities, accelerations and
    algorithmic accelerations, each (n_ODE2, m)."""

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    a_alg: np.ndarray

    @classmethod
    def of_motion(cls, q: np.ndarray, v: np.ndarray) -> StateChanges:
        """Changes of coordinates and velocities that leave the accelerations as they are (as a
        correction is written between revolutions)."""
        return cls(q, v, np.zeros_like(q), np.zeros_like(q))


def read_state(data) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, v, a): Exudyn's current ODE2 coordinates, velocities and accelerations."""
    return tuple(np.array(get(CURRENT)) for get in
                 (data.GetODE2Coordinates, data.GetODE2Coordinates_t, data.GetODE2Coordinates_tt))


def differenced_on_write(data, write, sizes, measure) -> np.ndarray:
    """Columns (measure after ``write(j, sizes[j])`` less measure after writing nothing) /
    sizes[j]: how ``measure()`` changes per unit of the j-th change that ``write`` makes
    (differenced, as the writes are nonlinear in the rotations). The base is a write of size 0, so
    that what every write does besides its change cancels: it stores unit Euler parameters where
    Newton left them 1e-12 off unit, which divided by a write step of 1e-6 read as a change of the
    same size in every column (measured: 6e-4 of the diagonal in the rotor's round trip). The
    current and start-of-step states are restored after each write."""
    saved = data.GetSystemState(CURRENT), data.GetSystemState(START_OF_STEP)
    write(0, 0.0)
    base = measure()
    data.SetSystemState(saved[0], CURRENT)
    data.SetSystemState(saved[1], START_OF_STEP)
    columns = []
    for j, size in enumerate(sizes):
        write(j, size)
        columns.append((measure() - base) / size)
        data.SetSystemState(saved[0], CURRENT)
        data.SetSystemState(saved[1], START_OF_STEP)
    return np.array(columns).T


def written_changes(data, write, sizes) -> StateChanges:
    """Exudyn's coordinate and velocity changes per unit of each change ``write(j, size)`` makes
    from the present state (``differenced_on_write``; the state is restored). The accelerations
    are left as they are, as a correction leaves them."""
    changes = differenced_on_write(data, write, sizes, lambda: np.concatenate(read_state(data)[:2]))
    half = changes.shape[0] // 2
    return StateChanges.of_motion(changes[:half], changes[half:])


def read_along(data, changes: StateChanges, measure) -> np.ndarray:
    """Columns d measure / d(change j) at the present state, differenced along each column of
    ``changes`` (coordinates and velocities) with ``DIFFERENCE_STEP`` on its largest coordinate;
    the current coordinates and velocities are restored."""
    q, v, _ = read_state(data)
    base = measure()
    columns = []
    for j in range(changes.q.shape[1]):
        e = DIFFERENCE_STEP / np.abs(changes.q[:, j]).max()
        data.SetODE2Coordinates((q + e * changes.q[:, j]).tolist(), CURRENT)
        data.SetODE2Coordinates_t((v + e * changes.v[:, j]).tolist(), CURRENT)
        columns.append((measure() - base) / e)
    data.SetODE2Coordinates(q.tolist(), CURRENT)
    data.SetODE2Coordinates_t(v.tolist(), CURRENT)
    return np.array(columns).T


def step_tangent(solver, mbs, simulation, step_s: float, start, changes: StateChanges, span_dampings=(),
                 hub_angle_coordinate: int | None = None, iterations: int = ITERATIONS) -> StateChanges:
    """The changes at the end of the step just taken by ``solver``, from ``changes`` at its start
    (whose state ``start`` = (q, v, a) was read before the step). Exudyn's current state is left as
    the step ended."""
    data, h = mbs.systemData, step_s
    alpha_m, alpha_f, beta, gamma = solver.alphaM, solver.alphaF, solver.newmarkBeta, solver.newmarkGamma
    beta_prime = (1.0 - alpha_m) / (h * h * beta * (1.0 - alpha_f))
    gamma_prime = gamma / (h * beta)
    scale = beta * h * h                     # Exudyn scales the ODE2 residual (not the constraints) by beta h^2
    n2 = changes.q.shape[0]
    a_alg = (alpha_f * changes.a - alpha_m * changes.a_alg) / (1.0 - alpha_m)
    q_predicted = changes.q + h * changes.v + h * h * (0.5 - beta) * changes.a_alg + h * h * beta * a_alg
    v_predicted = changes.v + h * (1.0 - gamma) * changes.a_alg + h * gamma * a_alg
    loads = _span_damping_change(span_dampings, start, changes, hub_angle_coordinate, h) if span_dampings else 0.0
    q1, v1, a1 = read_state(data)
    lambda1 = np.array(data.GetAECoordinates(CURRENT))

    def residual(dq, dv, da, dlam):
        data.SetODE2Coordinates((q1 + dq).tolist(), CURRENT)     # Python floats: no conversion per value
        data.SetODE2Coordinates_t((v1 + dv).tolist(), CURRENT)
        data.SetODE2Coordinates_tt((a1 + da).tolist(), CURRENT)
        data.SetAECoordinates((lambda1 + dlam).tolist(), CURRENT)
        solver.ComputeNewtonResidual(mbs, simulation)
        return np.array(solver.GetSystemResidual())

    base = residual(0.0, 0.0, 0.0, 0.0)
    solver.ComputeNewtonJacobian(mbs, simulation)
    # Sparse: the rotor's 772 x 772 Jacobian has 13670 non-zeros; its sparse LU took 0.24 s over a
    # revolution against the dense one's 2.3 s (measured; the solutions agree to 2e-15).
    lu = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(np.asarray(solver.GetSystemJacobian())))
    # Newton's iteration on the linearised step, from the predictor (q = q~, no acceleration or
    # reaction change yet).
    q, reactions = q_predicted.copy(), np.zeros((lambda1.size, q_predicted.shape[1]))
    for _ in range(iterations):
        derivative = np.empty((base.size, q.shape[1]))
        for j in range(q.shape[1]):
            e = DIFFERENCE_STEP / max(np.abs(q[:, j]).max(), 1e-300)
            dq = q[:, j] - q_predicted[:, j]
            derivative[:, j] = (residual(e * q[:, j], e * (v_predicted[:, j] + gamma_prime * dq), e * beta_prime * dq,
                                         e * reactions[:, j]) - base) / e
        derivative[:n2] -= scale * loads
        delta = lu.solve(derivative)
        q -= delta[:n2]
        reactions -= delta[n2:] / scale          # Exudyn's Newton unknowns of the constraints are scaled
    data.SetODE2Coordinates(q1.tolist(), CURRENT)
    data.SetODE2Coordinates_t(v1.tolist(), CURRENT)
    data.SetODE2Coordinates_tt(a1.tolist(), CURRENT)
    data.SetAECoordinates(lambda1.tolist(), CURRENT)
    a = beta_prime * (q - q_predicted)
    return StateChanges(q, v_predicted + gamma_prime * (q - q_predicted), a, a_alg + (1.0 - alpha_f) / (1.0 - alpha_m) * a)


def _span_damping_change(span_dampings, start, changes: StateChanges, hub_angle_coordinate: int, h: float) -> np.ndarray:
    """The span dampers' load change (n_ODE2, m) from ``changes`` of the step's start state."""
    q0, v0, _ = start
    angle, omega = q0[hub_angle_coordinate], v0[hub_angle_coordinate]
    zero_state = np.zeros_like(q0)
    change = np.zeros_like(changes.q)
    for damping in span_dampings:
        # The forces are affine in the state: their change is the forces of the change less those
        # of no state at all.
        none = damping.forces(zero_state, zero_state, zero_state, angle, omega, h)
        for j in range(changes.q.shape[1]):
            change[damping.coordinates, j] += damping.forces(changes.q[:, j], changes.v[:, j], changes.a[:, j], angle, omega, h) - none
    return change
