"""Multibody rotating blade: settling, equilibrium about the hinge, pitch-link/torsion balance, trim.

The test blade (tests/data/articulated_blade.toml) is uniform, so every expectation follows from
statics in the rotating frame: no number here comes from the code under test.
"""
from pathlib import Path

import numpy as np
import pytest
import exudyn as exu

from rotor_exudyn.analysis.harmonics import harmonics
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.blade import rotation_about_z
from rotor_exudyn.flight import ConstantAirloads, FlightSettings, FlightSolutionError, TrimTarget, solve_flight
from rotor_exudyn.inputs.damping import DampingSpec
from rotor_exudyn.multibody.formulation import MultibodyFormulation, MultibodySolverSettings
from rotor_exudyn.multibody.loads import BladeInputs, PitchLinkControl
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor

CASE = load_case(Path(__file__).parent / "data" / "articulated_blade.toml")
# The paper's 4 % flap damping and 1 % structural damping keep the prescribed-airload problem
# (no aerodynamic damping) from ringing; they do not enter any steady equilibrium checked here.
OPTIONS = MultibodyOptions(damping=DampingSpec(flap_ratio=0.04, structural_ratio=0.01))
NORMAL_LOAD_N_PER_M = 500.0


def march(model, inputs, settings, trim=None, solver=MultibodySolverSettings()):
    """The flight pipeline on the multibody formulation."""
    return solve_flight(MultibodyFormulation(model, inputs, settings, solver), trim, settings)


UNIFORM_NORMAL_LOAD = ConstantAirloads(normal_force_N_per_m=NORMAL_LOAD_N_PER_M)


@pytest.fixture(scope="module")
def unloaded():
    model = build_rotor(CASE, OPTIONS)
    solution = march(model, BladeInputs(PitchLinkControl()), FlightSettings(max_revolutions=10, progress=False))
    return model, solution


@pytest.fixture(scope="module")
def collective():
    model = build_rotor(CASE, OPTIONS)
    target = TrimTarget(np.radians(8.0), 0.0, 0.0)
    inputs = BladeInputs(PitchLinkControl(), airloads=UNIFORM_NORMAL_LOAD)
    # The checks below are statics of one instant, so the march goes on until the start-up flap
    # oscillation (1.04/rev, 4 % damped) is gone: at the default 2e-3 it still moves the flap by
    # 1.2 % of the coning at 1/rev, which tilts the centrifugal moment by as much.
    settings = FlightSettings(max_revolutions=80, progress=False, periodic_tolerance=1e-4)
    solution = march(model, inputs, settings, trim=target)
    return model, solution


def test_unloaded_blade_settles_to_the_centrifugal_state(unloaded):
    model, solution = unloaded
    out = solution.loads[0]
    # No load, no control: no flap, lag or pitch beyond numerical noise, and no oscillation.
    for angle in (out.root_flap_rad, out.root_lag_rad, out.root_pitch_rad):
        assert np.abs(angle).max() < np.radians(0.005)
    centrifugal_scale = 10.0 * 27.0**2 * 8.0**3 / 3.0   # m Omega^2 R^3 / 3 [N m], moment scale of the blade
    for moments in (out.flap_moment_Nm, out.chord_moment_Nm, out.torsion_Nm):
        oscillatory = max(harmonics(row, 10).amplitude[1:].max() for row in moments)
        assert oscillatory < 1e-5 * centrifugal_scale
    # Radial equilibrium: the tension at the first element mid-point carries the centrifugal force
    # outboard of it, T = m Omega^2 (R^2 - r^2) / 2 (the 2 mm stretch changes this by < 0.1 %).
    blade = model.blades[0]
    axial = model.mbs.GetSensorStoredData(blade.element_force_sensors[0])[-1, 1]
    r_mid = 0.5 * (blade.beam.geometry.node_positions_m[0, 0] + blade.beam.geometry.node_positions_m[1, 0])
    assert axial == pytest.approx(10.0 * 27.0**2 * (8.0**2 - r_mid**2) / 2.0, rel=2e-3)


def _rotating_frame_state(model):
    """Node positions and section frames of blade 1 in its rotating frame at the final time."""
    mbs, blade = model.mbs, model.blades[0]
    psi = model.case.rotor.omega_rad_s * mbs.systemData.GetTime()
    back = rotation_about_z(-psi)
    positions = np.array([back @ mbs.GetNodeOutput(n, exu.OutputVariableType.Position) for n in blade.beam.nodes])
    frames = np.array([back @ np.asarray(mbs.GetNodeOutput(n, exu.OutputVariableType.RotationMatrix)).reshape(3, 3) for n in blade.beam.nodes])
    return positions, frames


def test_steady_loads_balance_about_the_flap_hinge(collective):
    # Steady collective state: in the rotating frame the blade is at rest, so the aerodynamic
    # normal force and the centrifugal force have no resultant moment about the (spring-free)
    # flap hinge, and the root tension balances their radial components.
    model, solution = collective
    assert solution.converged
    positions, frames = _rotating_frame_state(model)
    mid = 0.5 * (positions[:-1] + positions[1:])
    lengths = model.blades[0].beam.geometry.element_lengths_m
    normal = 0.5 * (frames[:-1, :, 2] + frames[1:, :, 2])
    aero = NORMAL_LOAD_N_PER_M * lengths[:, None] * normal
    omega = model.case.rotor.omega_rad_s
    centrifugal = 10.0 * lengths[:, None] * omega**2 * np.column_stack([mid[:, 0], mid[:, 1], np.zeros(len(mid))])
    arm = mid - np.array([model.case.rotor.hinge_offset_m, 0.0, 0.0])
    moment_aero = np.cross(arm, aero).sum(axis=0)[1]
    moment_centrifugal = np.cross(arm, centrifugal).sum(axis=0)[1]
    # Midpoint quadrature of the element loads: O(h^2) ~ 1e-3 of either moment.
    assert abs(moment_aero + moment_centrifugal) < 2e-3 * abs(moment_aero)
    # The coning this implies is a few degrees, as the flap angle says.
    assert np.degrees(solution.loads[0].root_flap_rad.mean()) == pytest.approx(np.degrees(np.arctan2(positions[-1, 2] - positions[0, 2], positions[-1, 0] - positions[0, 0])), abs=0.3)


def test_steady_pitch_link_load_times_horn_arm_is_the_root_torsion(collective):
    model, solution = collective
    out = solution.loads[0]
    blade = model.blades[0]
    data = [model.mbs.GetSensorStoredData(s)[-1, 1] for s in blade.element_moment_sensors[:2]]
    # Element resultants are mid-element values; extrapolate linearly to the root (s = 0).
    root_torsion = 1.5 * data[0] - 0.5 * data[1]
    theta = out.root_pitch_rad.mean()
    load = out.pitch_link_N.mean()
    # The link pulls the horn (a ahead of the pitch axis) down with its tension P: the blade gets
    # -P a cos(theta) about its axis, which the root section carries as M_x = +P a cos(theta).
    assert root_torsion == pytest.approx(load * blade.horn_arm_m * np.cos(theta), rel=1e-2)


def test_collective_trim_meets_target(collective):
    _, solution = collective
    assert np.degrees(np.abs(solution.trim.error_rad)).max() < 0.05


@pytest.fixture(scope="module")
def cyclic():
    model = build_rotor(CASE, OPTIONS)
    target = TrimTarget(*np.radians([10.0, 2.0, -5.0]))
    inputs = BladeInputs(PitchLinkControl(), airloads=UNIFORM_NORMAL_LOAD)
    return march(model, inputs, FlightSettings(max_revolutions=50, progress=False), trim=target)


def test_cyclic_trim_meets_target_within_0_05_deg(cyclic):
    assert np.degrees(np.abs(cyclic.trim.error_rad)).max() < 0.05
    theta = harmonics(cyclic.loads[0].root_pitch_rad, 1)
    assert np.degrees(theta.steady) == pytest.approx(10.0, abs=0.05)
    assert np.degrees(theta.amplitude[1]) == pytest.approx(np.hypot(2.0, 5.0), abs=0.05)


def test_lag_damper_force_follows_the_deformed_damper_line():
    # A constant tension F in the damper: Exudyn must apply it along the current line between the
    # hub attachment and the blade point, whatever the blade's lag and flap (follower force).
    model = build_rotor(CASE, OPTIONS)
    force = 3000.0
    inputs = BladeInputs(PitchLinkControl(), damper_force_N=lambda psi: force, airloads=UNIFORM_NORMAL_LOAD)
    march(model, inputs, FlightSettings(max_revolutions=4, progress=False, settling_revolutions=1))
    mbs, damper = model.mbs, model.blades[0].lag_damper
    vector = np.asarray(mbs.GetObjectOutput(damper, exu.OutputVariableType.Force))
    markers = mbs.GetObjectParameter(damper, "markerNumbers")
    hub, blade = (np.asarray(mbs.GetMarkerOutput(m, exu.OutputVariableType.Position)) for m in markers)
    line = (blade - hub) / np.linalg.norm(blade - hub)
    assert np.linalg.norm(vector) == pytest.approx(force, rel=1e-9)
    assert np.allclose(vector / np.linalg.norm(vector), line, atol=1e-9)
    # The blade has lagged: the line is no longer the undeformed one.
    assert np.degrees(np.arccos(np.clip(line @ _undeformed_damper_line(model), -1, 1))) > 0.01


def _undeformed_damper_line(model):
    mbs, damper = model.mbs, model.blades[0].lag_damper
    psi = model.case.rotor.omega_rad_s * mbs.systemData.GetTime()
    hub_R = np.array(model.case.root.lag_damper_hub_point_m)
    blade_R = np.array([model.case.root.lag_damper_blade_radius_m, 0.0, 0.0])
    line = rotation_about_z(psi) @ (blade_R - hub_R)
    return line / np.linalg.norm(line)


def test_blades_of_a_rotor_see_identical_histories_under_axisymmetric_loads():
    # Blade count is a parameter of the same builder: under azimuth-independent loads every blade
    # of a two-bladed rotor must follow the same history in its own rotating frame.
    model = build_rotor(CASE, OPTIONS, blades=2)
    inputs = BladeInputs(PitchLinkControl(), airloads=UNIFORM_NORMAL_LOAD)
    # A tight Newton tolerance, so that the comparison measures the builder, not the solver's stop.
    settings = FlightSettings(max_revolutions=3, progress=False, periodic_tolerance=0.0)
    march(model, inputs, settings, solver=MultibodySolverSettings(newton_relative_tolerance=1e-10))
    first, second = (model.mbs.GetSensorStoredData(b.element_moment_sensors[3]) for b in model.blades)
    assert np.abs(first[:, 1:] - second[:, 1:]).max() < 1e-6 * np.abs(first[:, 1:]).max()
    assert model.blades[1].azimuth_offset_rad == pytest.approx(np.pi)


class _SuddenOverload:
    """A 5 MN/m normal load switched on 1 rad into the third revolution: Newton cannot follow it."""

    def at_points(self, r_m, qc_offset_m):
        return lambda psi: np.outer([0.0, 5e6 if psi > 4.0 * np.pi + 1.0 else 0.0, 0.0], np.ones(len(r_m)))


def test_newton_failure_names_time_azimuth_and_keeps_partial_results():
    model = build_rotor(CASE, OPTIONS)
    inputs = BladeInputs(PitchLinkControl(), airloads=_SuddenOverload())
    settings = FlightSettings(max_revolutions=4, progress=False)
    with pytest.raises(FlightSolutionError, match=r"Newton failed at t = .* s, azimuth .* deg .*last good revolution 2") as error:
        march(model, inputs, settings, solver=MultibodySolverSettings(newton_max_iterations=3))
    assert error.value.partial is not None and error.value.partial.revolutions == 2
