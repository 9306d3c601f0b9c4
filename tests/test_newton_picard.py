"""Newton-Picard periodic solution of the multibody blade (``rotor_exudyn.flight.newton_picard``):
the state bridge between the two discretisations, the state written into Exudyn, the modal FEM's
one-revolution map, and the corrected march against the plain one on counter 9017."""
from pathlib import Path

import numpy as np
import pytest

from rotor_exudyn.analysis.harmonics import harmonics
from rotor_exudyn.flight import FlightSettings, TrimTarget, solve_flight
from rotor_exudyn.flight.newton_picard import fem_dofs, fem_rotations, frame_rotations, node_fem_rotations
from rotor_exudyn.flight.periodicity import ZERO_SCALE, PeriodicityMonitor
from rotor_exudyn.fem.model import build_model
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.state import node_change, read_node_states, write_node_rotations
from rotor_exudyn.run import build_formulation, newton_picard, run_flight
from rotor_exudyn.airloads import load_flight_case

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"


@pytest.fixture(scope="module")
def uh60a():
    return load_case(DATA / "blade.toml"), load_flight_case(DATA / "c9017" / "case.toml")


def test_section_rotations_turn_about_the_deformed_axis_and_back():
    rng = np.random.default_rng(1)
    axes = np.column_stack([np.ones(6), 0.2 * rng.standard_normal(6), 0.1 * rng.standard_normal(6)])
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    rotation = rng.standard_normal((6, 3))
    turns = frame_rotations(rotation, axes)
    # A pure dphi turns about the section's own axis; the slopes add the hub-frame y and z parts.
    np.testing.assert_allclose(frame_rotations(np.column_stack([rotation[:, 0], np.zeros((6, 2))]), axes),
                               rotation[:, :1] * axes, rtol=0, atol=1e-15)
    np.testing.assert_allclose(fem_rotations(turns, axes), rotation, rtol=0, atol=1e-14)


def test_fem_dofs_are_where_the_mesh_numbers_them(uh60a):
    mesh = build_model(uh60a[0]).mesh
    nodes = mesh.elements + 1
    rng = np.random.default_rng(2)
    displacement, rotation = rng.standard_normal((nodes, 3)), rng.standard_normal((nodes, 3))
    x = fem_dofs(mesh.dof_count, displacement, rotation)
    for i in (0, 7, nodes - 1):
        assert x[mesh.node_dof(i, "u")] == displacement[i, 0]
        assert x[mesh.node_dof(i, "v")] == displacement[i, 1]
        assert x[mesh.node_dof(i, "w")] == displacement[i, 2]
        assert x[mesh.node_dof(i, "phi")] == rotation[i, 0]
        assert x[mesh.node_dof(i, "w_slope")] == -rotation[i, 1]
        assert x[mesh.node_dof(i, "v_slope")] == rotation[i, 2]
    np.testing.assert_array_equal(node_fem_rotations(x, nodes), rotation)


def test_a_written_rotation_is_read_back_and_stretches_no_element(uh60a):
    """Small smooth rotations (1e-4 rad) and rates written into the UH-60A multibody blade after a
    revolution are read back to round-off (the rotation is composed exactly, achieved 3.5e-13 rad),
    and no element changes its length (2.7e-15 relative)."""
    rotor, flight = uh60a
    blade = build_formulation("multibody", rotor, flight, FlightSettings(progress=False), 1)
    blade.advance_revolution(np.array(blade.initial_controls(TrimTarget.from_controls(flight.spec.controls))), 0.9)
    model = blade.model
    nodes, omega = model.blades[0].beam.nodes, model.case.rotor.omega_rad_s
    before = read_node_states(model.mbs, model.hub_node, nodes)
    s = np.linspace(0.0, 1.0, len(nodes))[:, None]
    turns = 1e-4 * np.hstack([np.sin(2 * s), s**2, -s])
    rates = 1e-2 * np.hstack([s, -s**2, np.cos(s)])
    write_node_rotations(model.mbs, model.hub_node, nodes, turns, rates, omega)
    after = read_node_states(model.mbs, model.hub_node, nodes)
    change = node_change(after, before, omega)
    np.testing.assert_allclose(change.rotations_rad, turns, rtol=0, atol=2e-12)
    np.testing.assert_allclose(change.angular_velocities_rad_s, rates, rtol=0, atol=1e-13)
    lengths = [np.linalg.norm(np.diff(state.positions_m, axis=0), axis=1) for state in (before, after)]
    np.testing.assert_allclose(lengths[1], lengths[0], rtol=2e-14)
    assert np.all(change.displacements_m[0] == 0.0)   # the root stays at the hinge


@pytest.mark.parametrize("start_deg", [0.0, 90.0])
def test_the_revolution_map_predicts_the_modal_fems_next_revolution(uh60a, start_deg):
    """From the harmonic balance's periodic state moved along the slowest Floquet mode by 1e-3 of
    its size, one HHT revolution of the modal FEM ends where the linear map says: the modal system
    is linear but for its follower airloads, and the map's central differences are exact for a
    linear map (achieved 2.5e-9 of the change from 0 deg, 4e-8 from 90 deg)."""
    rotor, flight = uh60a
    fem = build_formulation("modal", rotor, flight, FlightSettings(progress=False), 1)
    target = TrimTarget.from_controls(flight.spec.controls)
    start = np.radians(start_deg)
    revolution_map = fem.revolution_map(target, start)
    multipliers, vectors = np.linalg.eig(revolution_map.monodromy)
    slowest = np.argmax(np.abs(multipliers))
    assert 0.85 < abs(multipliers[slowest]) < 0.95            # the lightly damped lag mode (docs/periodic_solution.md)
    periodic = fem.harmonic_balance(target)
    z_0 = periodic.state_at(start)
    n = z_0.size // 2
    move = vectors[:, slowest].real
    move *= 1e-3 * np.linalg.norm(z_0) / np.linalg.norm(move)
    ends = []
    for state in (z_0, z_0 + move):
        fem._stepper.restart(fem.period_s + start / fem.omega, state[:n], state[n:])
        fem.advance_revolution(periodic.controls, None)
        ends.append(np.concatenate([fem._stepper.y, fem._stepper.v]))
    predicted = revolution_map.monodromy @ move
    assert np.linalg.norm(ends[1] - ends[0] - predicted) < 1e-7 * np.linalg.norm(predicted)


def test_newton_picard_reaches_the_marchs_periodic_state_in_at_most_10_revolutions(uh60a):
    """Counter 9017: the corrected march, with the blade's own map from its third corrected
    revolution, converges in at most 10 revolutions (10 measured; the march: 26), trimmed to 2e-4
    deg (every revolution steps the controls on the predicted periodic pitch), and one more
    revolution without a correction changes it by less than the periodicity tolerance (6.4e-5
    measured). Both integrate alike, so its loads agree with the march's to the march's own
    remaining transient, whose estimate is 2.6e-3 (an overstatement of 2-5 times): measured 9.3e-4
    of the group scale (chord), bound 2e-3. The linearised revolution is shared with a forked copy
    of the process, as ``run`` does on two cores."""
    rotor, flight = uh60a
    target = TrimTarget.from_controls(flight.spec.controls)
    settings = FlightSettings(progress=False, periodic_method="newton-picard", processes=2)
    blade = build_formulation("multibody", rotor, flight, settings, 1)
    solution = solve_flight(blade, target, settings, accelerator=newton_picard(blade, rotor, flight, settings, target))
    assert solution.converged and solution.revolutions <= 10
    np.testing.assert_allclose(solution.trim.error_rad, 0.0, atol=np.radians(2e-4))
    monitor = PeriodicityMonitor(settings.harmonics)
    monitor.update(solution.loads[0])
    assert monitor.update(blade.advance_revolution(solution.trim.controls, None)[0]) < settings.periodic_tolerance

    marched = run_flight(rotor, flight, "multibody", FlightSettings(progress=False)).solution
    assert marched.revolutions > 2 * solution.revolutions - 4
    ours, theirs = solution.loads[0], marched.loads[0]
    groups = theirs.signal_groups()
    for group in set(groups):
        rows = [i for i, g in enumerate(groups) if g == group]
        coefficients = [np.array([harmonics(loads.monitored()[i], 10).complex for i in rows]) for loads in (ours, theirs)]
        scale = max(np.abs(coefficients[1]).max(), ZERO_SCALE[group])
        assert np.abs(coefficients[0] - coefficients[1]).max() / scale < 2e-3, group
