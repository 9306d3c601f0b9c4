"""The tangent of the multibody blade's time integration (``rotor_exudyn.multibody.tangent``),
against marches from a changed state differenced on the same blade."""
import os
from pathlib import Path

import exudyn as exu
import numpy as np
import pytest

from rotor_exudyn.airloads.files import load_flight_case
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.flight.trim import TrimTarget
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.state import write_node_rotations
from rotor_exudyn.multibody.tangent import StateChanges, read_state
from rotor_exudyn.multibody.tangent_share import TangentCopyFailure, TangentShare, column_shares
from rotor_exudyn.run import build_formulation

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"
CURRENT, START_OF_STEP = exu.ConfigurationType.Current, exu.ConfigurationType.StartOfStep
STEPS = 90   # a quarter of a revolution


def _state(blade):
    """(q, v, a, a_alg): the integrator's state."""
    return [*read_state(blade.model.mbs.systemData), np.array(blade._solver.GetAAlgorithmic())]


def _march(blade, t, steps):
    solver = blade._solver
    solver.it.startTime, solver.it.endTime = t, t + steps * blade.step_s
    assert solver.SolveSteps(blade.model.mbs, blade._simulation)


@pytest.fixture(scope="module")
def blade_after_a_revolution():
    rotor, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / "c8534" / "case.toml")
    settings = FlightSettings(progress=False)
    blade = build_formulation("multibody", rotor, flight, settings, 1)
    controls = blade.initial_controls(TrimTarget.from_controls(flight.spec.controls))
    blade.advance_revolution(controls, None)
    # Tight Newton steps, so that the differenced marches hold the perturbation, not Newton's error.
    blade._simulation.timeIntegration.newton.relativeTolerance = 1e-10
    blade._simulation.timeIntegration.newton.maxIterations = 50
    blade._simulation.solution.sensors.active = False
    return blade


def test_the_tangent_of_a_quarter_revolution_is_the_derivative_of_the_march(blade_after_a_revolution):
    """A lag-and-flap bending rate of 0.01 mrad/s per metre of span (times Omega) at the start of a
    quarter revolution under the 8534 airloads, restarted with consistent accelerations: its effect
    at the end, from two marches, against the tangent carried along the first. They agree to 5e-5
    of the change in coordinates and 1e-4 in velocities (measured 2.5e-5 and 5.8e-5): the
    differenced marches' nonlinearity, ten times larger at ten times the change; a tenth of it
    meets Newton's own error (6e-6 and 4.5e-5). With one Newton iteration per step instead of two
    the tangent was 3300 times off here (measured)."""
    blade = blade_after_a_revolution
    model, mbs = blade.model, blade.model.mbs
    data, t0 = mbs.systemData, blade.period_s
    lead, omega = model.blades[0], model.case.rotor.omega_rad_s
    saved = data.GetSystemState(CURRENT)

    def from_saved():
        data.SetSystemState(saved, CURRENT)
        data.SetSystemState(saved, START_OF_STEP)

    def restart():
        # A restart computes accelerations from the loads in place, which the pre-step function
        # set for the last step marched (the span dampers' from its state): march the same steps
        # from the same restart before every restart.
        state = data.GetSystemState(CURRENT)
        from_saved()
        blade.restart_with_consistent_accelerations(t0)
        _march(blade, t0, STEPS)
        data.SetSystemState(state, CURRENT)
        data.SetSystemState(state, START_OF_STEP)
        blade.restart_with_consistent_accelerations(t0)

    from_saved()
    restart()
    start = _state(blade)
    _march(blade, t0, STEPS)
    end = _state(blade)

    from_saved()
    radius = np.linalg.norm(np.array([mbs.GetNodeOutput(n, exu.OutputVariableType.Position) for n in lead.beam.nodes]), axis=1)
    span = (radius - radius[0])[:, None]
    turns = 1e-5 * span * np.array([0.0, 0.5, 1.0])                  # bending in flap and lag [rad]
    write_node_rotations(mbs, model.hub_node, lead.beam.nodes, np.zeros_like(turns), omega * turns, omega, lead.azimuth_offset_rad)
    restart()
    changed = _state(blade)
    _march(blade, t0, STEPS)
    differenced = [after - before for after, before in zip(_state(blade), end)]

    from_saved()
    restart()
    blade.carry_tangent(StateChanges(*[(c - s)[:, None] for c, s in zip(changed, start)]))
    solver = blade._solver
    solver.it.startTime, solver.it.endTime = t0, t0 + STEPS * blade.step_s
    assert blade._solve_revolution(mbs)
    tangent = blade.take_tangent()
    for name, carried, marched, tolerance in (("q", tangent.q, differenced[0], 5e-5), ("v", tangent.v, differenced[1], 1e-4)):
        error = np.abs(carried[:, 0] - marched).max() / np.abs(marched).max()
        assert error < tolerance, (name, error)



def _carried(blade, t0, changes, share=None):
    """``changes`` carried along 30 steps from t0, restarted from the state saved at t0."""
    solver = blade._solver
    blade.carry_tangent(changes, share)
    solver.it.startTime, solver.it.endTime = t0, t0 + 30 * blade.step_s
    assert blade._solve_revolution(blade.model.mbs)
    return blade.take_tangent(), blade.shared_results


def test_a_forked_copy_carries_its_columns_as_this_process_does(blade_after_a_revolution):
    """The same two changes twice, shared between this process and one forked copy
    (``multibody.tangent_share``): each carries one pair along 30 steps from the same state and
    groups the columns alike, so the two pairs must agree bit for bit. A copy that marched another
    state, or columns mixed up in the return, would differ at once."""
    blade = blade_after_a_revolution
    data, t0 = blade.model.mbs.systemData, blade.period_s
    saved = data.GetSystemState(CURRENT)
    n = len(read_state(data)[0])
    v = np.zeros((n, 2))
    v[[n // 3, 2 * n // 3], [0, 1]] = 1e-3
    twice = StateChanges.of_motion(np.zeros((n, 4)), np.hstack([v, v]))
    blade.restart_with_consistent_accelerations(t0)
    own, copies = _carried(blade, t0, twice, TangentShare(2, lambda end: end.q))
    data.SetSystemState(saved, CURRENT)
    data.SetSystemState(saved, START_OF_STEP)
    assert own.q.shape[1] == 2 and len(copies) == 1
    assert np.abs(own.q).max() > 0.0
    assert np.array_equal(own.q, copies[0])


@pytest.mark.parametrize("columns, processes, shares", [(5, 3, [[0, 1], [2, 3], [4]]), (2, 3, [[0], [1]]), (4, 1, [[0, 1, 2, 3]])])
def test_the_columns_are_shared_in_order_this_process_first(columns, processes, shares):
    assert [list(share) for share in column_shares(columns, processes)] == shares


def test_a_copy_that_fails_is_reported_and_ended(blade_after_a_revolution):
    blade = blade_after_a_revolution
    data, t0 = blade.model.mbs.systemData, blade.period_s
    saved = data.GetSystemState(CURRENT)
    n = len(read_state(data)[0])
    changes = StateChanges.of_motion(np.zeros((n, 2)), np.eye(n)[:, [20, 40]] * 1e-3)

    def fail(end):
        raise ValueError("no result from this copy")

    def children():
        """This process's child processes, running or not yet reaped (Linux)."""
        return set(Path(f"/proc/self/task/{os.getpid()}/children").read_text().split())

    before = children()
    blade.restart_with_consistent_accelerations(t0)
    with pytest.raises(TangentCopyFailure, match="no result from this copy"):
        _carried(blade, t0, changes, TangentShare(2, fail))
    data.SetSystemState(saved, CURRENT)
    data.SetSystemState(saved, START_OF_STEP)
    assert children() == before   # the copy was reaped
