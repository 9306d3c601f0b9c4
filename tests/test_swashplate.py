"""Tests of the swashplate-servo model (rotor_exudyn.swashplate).

Expected values come from physics (equilibrium, rigid-body kinematics, virtual work), from an
independent computation written here (free body of the disk in 3-D, time integration with
scipy's solve_ivp), or from the paper's quoted numbers at their printed precision; never from
numbers this code produced.
"""
from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from rotor_exudyn import swashplate as sp
from rotor_exudyn.cli import main
from rotor_exudyn.conventions import DEG, FT_LBF_PER_DEG
from rotor_exudyn.inputs import CaseError

ROOT = Path(__file__).resolve().parent.parent
SYNTHETIC_CSV = ROOT / "data" / "uh60a" / "synthetic_pitch_link_load_9017.csv"
# The Fourier series documented in the CSV's provenance line and docs/swashplate.md: n: (A_n [N], phase [deg]).
SYNTHETIC_SERIES = {1: (3000.0, 30.0), 2: (1200.0, -60.0), 3: (900.0, 45.0), 4: (700.0, -120.0), 5: (1100.0, 150.0),
                    6: (500.0, -30.0), 7: (300.0, 80.0), 8: (200.0, -150.0), 9: (250.0, 10.0), 11: (150.0, 120.0),
                    12: (100.0, -90.0), 13: (120.0, 60.0)}
SYNTHETIC_STEADY_N = -2000.0
PAPER_SERVO_LAYOUT_DEG = (123 + 56 / 60, 213 + 56 / 60, 303 + 56 / 60)
rng = np.random.default_rng(6)


@pytest.fixture(scope="module")
def params():
    return sp.load_parameters()


def synthetic_load(psi_rad):
    psi = np.asarray(psi_rad, dtype=float)
    return SYNTHETIC_STEADY_N + sum(a * np.cos(n * psi + p * DEG) for n, (a, p) in SYNTHETIC_SERIES.items())


def point(azimuth, radius):
    return np.array([radius * math.cos(azimuth), radius * math.sin(azimuth), 0.0])


def free_body_servo_loads(psi, loads, params):
    """Servo tensions from force and moment balance of the disk in 3-D (cross products), no model code."""
    up = np.array([0.0, 0.0, 1.0])
    links = [point(psi + k * math.pi / 2 + params.pitch_link_phase_rad, params.pitch_link_radius_m) for k in range(4)]
    servos = [point(a, params.servo_radius_m) for a in params.servo_azimuth_rad]
    # unknown tensions R_s pull the disk down: force -R_s e_z at servo s
    matrix = np.array([[-1.0, *(-np.cross(s, up))[:2]] for s in servos]).T
    force = sum(P * up for P in loads)
    moment = sum(np.cross(p, P * up) for p, P in zip(links, loads))
    return np.linalg.solve(matrix, -np.array([force[2], moment[0], moment[1]]))


# --- load and displacement transfer ---------------------------------------------------------------

def test_the_parameter_file_holds_the_paper_layout(params):
    assert np.degrees(params.servo_azimuth_rad) == pytest.approx(PAPER_SERVO_LAYOUT_DEG, abs=1e-6)
    assert np.degrees(params.pitch_link_phase_rad) == pytest.approx(33 + 56 / 60, abs=1e-6)
    # k_pl h^2 is the paper's 1090 ft lb/deg root spring
    assert params.root_spring_Nm_per_rad / FT_LBF_PER_DEG == pytest.approx(1090.0, rel=1e-12)


def test_equal_pitch_link_loads_give_no_tilt_moment_and_no_lateral_servo_load(params):
    psi = rng.uniform(0, 2 * np.pi, 50)
    loads = np.repeat(rng.uniform(-5e3, 5e3, (50, 1)), 4, axis=1)
    net = sp.net_pitch_link_load(psi, loads, params.pitch_link_radius_m, params.pitch_link_phase_rad)
    scale = np.abs(loads).max() * params.pitch_link_radius_m
    assert np.abs(net.P_x_Nm).max() < 1e-12 * scale and np.abs(net.P_y_Nm).max() < 1e-12 * scale
    assert net.P_z_N == pytest.approx(4 * loads[:, 0], rel=1e-12)
    servo = sp.servo_loads_from_reactions(net.P_z_N, net.P_x_Nm, net.P_y_Nm, params.servo_radius_m, params.pitch_link_phase_rad)
    assert np.abs(servo[:, 1]).max() < 1e-9 * np.abs(loads).max()          # lateral servo unloaded
    assert servo[:, 0] == pytest.approx(servo[:, 2], rel=1e-12)             # forward and aft share P_z
    assert servo[:, 0] == pytest.approx(net.P_z_N / 2, rel=1e-12)


def test_paper_force_transfer_matches_a_free_body_of_the_disk(params):
    for psi in rng.uniform(0, 2 * np.pi, 5):
        loads = rng.uniform(-8e3, 8e3, 4)
        net = sp.net_pitch_link_load([psi], loads[None], params.pitch_link_radius_m, params.pitch_link_phase_rad)
        paper = sp.servo_loads_from_reactions(net.P_z_N, net.P_x_Nm, net.P_y_Nm, params.servo_radius_m,
                                              params.pitch_link_phase_rad)[0]
        assert paper == pytest.approx(free_body_servo_loads(psi, loads, params), rel=1e-10, abs=1e-8)


def test_transfer_matrix_from_virtual_work_of_rigidly_moved_points(params):
    """Build the 3x4 matrix dW/dq by finite differences of exactly rotated attachment points."""
    psi, step = 0.7, 1e-7

    def link_heights(q):
        z, alpha_x, alpha_y = q
        # conventions: alpha_x nose up = rotation about +y_H, alpha_y roll left = rotation about +x_H
        rotation = Rotation.from_rotvec([alpha_y, alpha_x, 0.0])
        return np.array([z + rotation.apply(point(psi + k * math.pi / 2 + params.pitch_link_phase_rad,
                                                        params.pitch_link_radius_m))[2] for k in range(4)])

    numeric = np.column_stack([(link_heights(step * e) - link_heights(-step * e)) / (2 * step) for e in np.eye(3)]).T
    model = np.column_stack([sp.generalised_pitch_link_force([psi], e[None], params)[0] for e in np.eye(4)])
    assert model == pytest.approx(numeric, rel=1e-7, abs=1e-9)
    # the two moment rows are the paper's P_y (about +y_H) and P_x (about +x_H), eqs. (3)-(4)
    loads = rng.uniform(-1, 1, 4)
    net = sp.net_pitch_link_load([psi], loads[None], params.pitch_link_radius_m, params.pitch_link_phase_rad)
    assert model @ loads == pytest.approx([net.P_z_N[0], net.P_y_Nm[0], net.P_x_Nm[0]], rel=1e-12)


def test_tilt_signs_follow_the_conventions_and_servo_deflections_are_rigid_motion(params):
    nose, starboard = np.pi, np.pi / 2
    assert sp.disk_rows(nose, 1.0) @ [0, 1, 0] > 0            # alpha_x > 0 lifts the nose
    assert sp.disk_rows(starboard, 1.0) @ [0, 0, 1] > 0       # alpha_y > 0 lifts starboard: roll left
    q = np.array([3e-3, 2e-7, -5e-7])
    rotation = Rotation.from_rotvec([q[2], q[1], 0.0])
    exact = [q[0] + rotation.apply(point(a, params.servo_radius_m))[2] for a in params.servo_azimuth_rad]
    paper = sp.servo_deflections(q[0], q[1], q[2], params.servo_radius_m, params.pitch_link_phase_rad)
    assert paper == pytest.approx(exact, rel=1e-9)
    assert sp.servo_rows(params) @ q == pytest.approx(exact, rel=1e-9)


def test_pitch_link_support_stiffness_does_not_depend_on_azimuth_for_four_blades(params):
    reference = sp.pitch_link_support_stiffness(params, 0.0)
    k, r = params.pitch_link_stiffness_N_per_m, params.pitch_link_radius_m
    assert reference == pytest.approx(np.diag([4 * k, 2 * k * r**2, 2 * k * r**2]), rel=1e-12, abs=1e-6)
    for psi in rng.uniform(0, 2 * np.pi, 4):
        assert sp.pitch_link_support_stiffness(params, psi) == pytest.approx(reference, rel=1e-12, abs=1e-6)


# --- static loading (Fig. 19) ---------------------------------------------------------------------

def independent_blade_twist(psi, moments, params):
    """Twist from the free body, servo springs and the plane through the three servo tops."""
    loads = np.asarray(moments) / params.pitch_horn_arm_m
    deflection = free_body_servo_loads(psi, loads, params) / np.array(params.servo_stiffness_N_per_m)
    servos = np.array([point(a, params.servo_radius_m) for a in params.servo_azimuth_rad])
    plane = np.linalg.solve(np.column_stack([np.ones(3), servos[:, :2]]), deflection)
    feet = [plane @ [1, *point(psi + k * math.pi / 2 + params.pitch_link_phase_rad, params.pitch_link_radius_m)[:2]]
            for k in range(4)]
    return (loads / params.pitch_link_stiffness_N_per_m + np.array(feet)) / params.pitch_horn_arm_m


def test_static_twist_matches_an_independent_spring_and_plane_computation(params):
    psi = rng.uniform(0, 2 * np.pi, 6)
    for case in sp.STATIC_CASES:
        response = sp.static_response(case, psi, params)
        for j, angle in enumerate(psi):
            assert response.root_twist_rad[j] == pytest.approx(independent_blade_twist(angle, case.moments_Nm, params), rel=1e-9)


def test_reactionless_loading_deflects_no_servo_and_isolates_the_pitch_link(params):
    psi = np.linspace(0, 2 * np.pi, 73)
    reactionless = sp.static_response(sp.STATIC_CASES[1], psi, params)
    twist_scale = 1824 * FT_LBF_PER_DEG * DEG / params.root_spring_Nm_per_rad   # ~ one link stretch / h
    assert np.abs(reactionless.servo_deflection_m).max() < 1e-12 * twist_scale * params.pitch_horn_arm_m
    assert reactionless.stiffness_Nm_per_rad / FT_LBF_PER_DEG == pytest.approx(1090.0, rel=1e-10)


def test_collective_stiffness_peaks_forward_and_is_not_symmetric(params):
    """Paper: maximum near 180 deg but not symmetric; high above the servos, low away from them."""
    psi = np.arange(0.0, 360.0, 1.0) * DEG
    stiffness = sp.static_response(sp.STATIC_CASES[0], psi, params).stiffness_Nm_per_rad
    peak_deg = np.degrees(psi[np.argmax(stiffness)])
    assert 135.0 <= peak_deg <= 200.0
    mirrored_about_180 = stiffness[np.mod(360 - np.arange(360), 360)]
    assert np.abs(mirrored_about_180 / stiffness - 1).max() > 0.05


def test_the_mean_collective_stiffness_is_that_of_a_link_in_series_with_a_heaved_plate(params):
    """Four equal link pulls P load the plate by (4P, 0, 0) alone, so it moves by
    q = 4P K_s^-1 e_1, and blade 1's foot by g(a) . q = 4P (c_0 + rho c_1 cos(a + phi)). The root
    compliance is (a + b cos(a + phi)) / h^2, a = 1/k_pl + 4 c_0, and the mean of its inverse over a
    revolution is 1/sqrt(a^2 - b^2) h^2 exactly. The share's 360 samples of a smooth periodic
    function meet that to round-off."""
    c = np.linalg.inv(sp.servo_stiffness_matrix(params))[:, 0]
    a = 1.0 / params.pitch_link_stiffness_N_per_m + 4.0 * c[0]
    b = 4.0 * params.pitch_link_radius_m * np.hypot(c[1], c[2])
    share = 1.0 / (np.sqrt(a * a - b * b) * params.pitch_link_stiffness_N_per_m)
    assert sp.collective_stiffness_share(params) == pytest.approx(share, rel=1e-12)
    assert 0.5 < share < 0.8   # the plate and servos are softer than the link, not negligible


def test_cyclic_loadings_1_and_2_predict_the_same_stiffness_at_the_loaded_blade(params):
    psi = np.arange(0.0, 360.0, 5.0) * DEG
    one = sp.static_response(sp.STATIC_CASES[2], psi, params)
    two = sp.static_response(sp.STATIC_CASES[3], psi, params)
    order_one, order_two = np.argsort(one.blade_azimuth_rad), np.argsort(two.blade_azimuth_rad)
    assert one.blade_azimuth_rad[order_one] == pytest.approx(two.blade_azimuth_rad[order_two], abs=1e-12)
    assert one.stiffness_Nm_per_rad[order_one] == pytest.approx(two.stiffness_Nm_per_rad[order_two], rel=1e-10)


# --- dynamics (Fig. 20) ---------------------------------------------------------------------------

def test_massless_servo_loads_equal_the_static_force_transfer(params):
    load = synthetic_load(np.arange(360) * DEG)
    solution = sp.solve_servo_loads(sp.build_dynamics(params, 0.0), params, load)   # servo damping kept
    expected = np.array([free_body_servo_loads(psi, p, params) for psi, p in
                         zip(solution.psi_rad[::15], solution.pitch_link_loads_N[::15])])
    assert solution.servo_loads_N[::15] == pytest.approx(expected, rel=1e-9, abs=1e-9 * np.abs(load).max())


@pytest.mark.parametrize("rotation_terms", list(sp.RotationTerms))
def test_servo_loads_balance_the_pitch_link_loads_and_the_inertia_at_every_instant(params, rotation_terms):
    dynamics = sp.build_dynamics(params, 75.0, rotation_terms)
    solution = sp.solve_servo_loads(dynamics, params, synthetic_load(np.arange(360) * DEG))
    net = sp.net_pitch_link_load(solution.psi_rad, solution.pitch_link_loads_N, params.pitch_link_radius_m,
                                 params.pitch_link_phase_rad)
    scale = np.abs(net.P_z_N).max()
    heave = net.P_z_N - 75.0 * solution.acceleration[:, 0]
    assert solution.servo_loads_N.sum(axis=1) == pytest.approx(heave, abs=1e-9 * scale)
    # moments: servo tensions carry the pitch-link moments minus tilt inertia (and spin terms)
    gyro = dynamics.damping_matrix - dynamics.servo_rows.T @ np.diag(dynamics.servo_damping_Ns_per_m) @ dynamics.servo_rows
    spin_stiffness = dynamics.stiffness_matrix - sp.servo_stiffness_matrix(params)
    carried = (np.column_stack([net.P_z_N, net.P_y_Nm, net.P_x_Nm]) - solution.acceleration @ dynamics.mass_matrix.T
               - solution.velocity @ gyro.T - solution.displacement @ spin_stiffness.T)
    assert solution.servo_loads_N @ dynamics.servo_rows == pytest.approx(carried, abs=1e-9 * scale)


def test_identical_blades_give_servo_loads_at_multiples_of_four_per_rev_only(params):
    solution = sp.solve_servo_loads(sp.build_dynamics(params, 85.0), params, synthetic_load(np.arange(360) * DEG))
    for h in solution.servo_harmonics(20):
        other = np.delete(h.amplitude[1:], np.arange(3, 20, 4))
        assert other.max() < 1e-9 * h.amplitude[4]


def test_periodic_solution_agrees_with_time_integration_from_rest(params):
    """solve_ivp from rest until the transient has decayed.

    Servo damping four times the file's (mode 1 at ~7.6 % of critical) leaves ~1 % of the transient
    per revolution, so five revolutions suffice; the solver check does not depend on the damping value.
    """
    damped = replace(params, servo_damping_Ns_per_m=tuple(4 * c for c in params.servo_damping_Ns_per_m))
    dynamics = sp.build_dynamics(damped, 75.0)
    omega, r, phi = params.omega_rad_s, params.pitch_link_radius_m, params.pitch_link_phase_rad
    m_inv = np.linalg.inv(dynamics.mass_matrix)

    def rhs(t, state):
        a = omega * t + np.arange(4) * np.pi / 2
        rows = np.column_stack([np.ones(4), -r * np.cos(a + phi), r * np.sin(a + phi)])
        force = rows.T @ synthetic_load(a)
        q, v = state[:3], state[3:]
        return np.concatenate([v, m_inv @ (force - dynamics.damping_matrix @ v - dynamics.stiffness_matrix @ q)])

    revolutions, period = 6, 2 * np.pi / omega
    psi = np.arange(72) * 5 * DEG
    result = solve_ivp(rhs, (0, revolutions * period), np.zeros(6), method="DOP853", rtol=1e-9, atol=1e-14,
                       t_eval=(revolutions - 1) * period + psi / omega)
    q, v = result.y[:3].T, result.y[3:].T
    integrated = ((q @ dynamics.servo_rows.T) * dynamics.servo_stiffness_N_per_m
                  + (v @ dynamics.servo_rows.T) * dynamics.servo_damping_Ns_per_m)
    periodic = sp.solve_servo_loads(dynamics, damped, synthetic_load(np.arange(360) * DEG)).servo_loads_N[::5]
    # remaining transient 0.011^5 ~ 1e-10 of the peak; integration error ~1e-8
    assert integrated == pytest.approx(periodic, abs=1e-5 * np.abs(periodic).max())


def test_frequencies_scale_as_inverse_sqrt_mass_where_the_physics_says_so(params):
    def scaled(rotation_terms):
        return np.array([sp.natural_frequencies_per_rev(sp.build_dynamics(params, m, rotation_terms)) * math.sqrt(m)
                         for m in (50.0, 75.0, 85.0)])

    # non-rotating disk: K/M with M proportional to m -> exactly 1/sqrt(m)
    still = scaled("none")
    assert still == pytest.approx(np.repeat(still[:1], 3, axis=0), rel=1e-12)
    # spin terms do not scale with m: the gyroscopic ones visibly, the paper's I Omega^2 hardly
    assert np.abs(scaled("gyroscopic") / still - 1).max() > 1e-3
    # the paper's nine numbers scale as 1/sqrt(m) to their printed precision (~0.5 %)
    quoted = np.array([sp.PAPER_FREQUENCIES_PER_REV[m] for m in (50.0, 75.0, 85.0)]) * np.sqrt([[50.0], [75.0], [85.0]])
    assert quoted == pytest.approx(np.repeat(quoted[:1], 3, axis=0), rel=5e-3)


def printed_precision(value: float) -> float:
    decimals = len(f"{value}".split(".")[1])
    return 0.5 * 10.0**-decimals


def test_identified_inertia_reproduces_the_paper_frequencies_to_their_printed_digits(params):
    """Paper form (servos only, I Omega^2 tilt term) with the identified kappa of the TOML file."""
    for mass, quoted in sp.PAPER_FREQUENCIES_PER_REV.items():
        model = sp.natural_frequencies_per_rev(sp.build_dynamics(params, mass, "paper"))
        for ours, theirs in zip(model, quoted):
            assert abs(ours - theirs) <= printed_precision(theirs) + 1e-3


def test_the_paper_frequencies_exclude_the_pitch_links(params):
    """With the links to rigid, fixed blades no gyration ratio comes near the quoted numbers."""
    quoted = np.array(sp.PAPER_FREQUENCIES_PER_REV[75.0])
    best = min(np.abs(sp.natural_frequencies_per_rev(sp.build_dynamics(replace(params, gyration_ratio=kappa), 75.0,
                                                                          "paper", with_pitch_links=True)) / quoted - 1).max()
               for kappa in np.linspace(0.3, 2.0, 60))
    assert best > 0.05


def test_spinning_free_disk_precesses_at_two_per_rev_as_the_rotating_frame_equations_say(params):
    """Paper eqs. (13)-(14), valid in the rotating frame, give I (alpha'' + Omega^2 alpha) = 0: +-1/rev there,
    0 and 2/rev prograde in the fixed frame. The fixed-frame gyroscopic form must agree."""
    inertia, omega = 3.0, params.omega_rad_s
    gyro = sp.gyroscopic_matrix(2 * inertia, omega)[1:, 1:]
    state = np.block([[np.zeros((2, 2)), np.eye(2)], [np.zeros((2, 2)), -gyro / inertia]])
    values, vectors = np.linalg.eig(state)
    assert np.sort(np.abs(values.imag)) / omega == pytest.approx([0, 0, 2, 2], abs=1e-12)
    # prograde (counter-clockwise like the rotor): theta_x = cos(w t), theta_y = sin(w t), i.e. for the
    # eigenvalue +i w the mode has theta_y / theta_x = -i; in our order (alpha_x, alpha_y) = (theta_y, theta_x)
    mode = vectors[:2, np.argmax(values.imag)]
    assert mode[0] / mode[1] == pytest.approx(-1j, abs=1e-9)


# --- 7-DOF blade-swashplate model (Fig. 22) -------------------------------------------------------

def synthetic_moment(psi):
    """Synthetic root aerodynamic pitching moment for the tests [N m] (not flight data)."""
    return -150.0 + 250.0 * np.cos(psi + 0.5) + 80.0 * np.cos(2 * psi - 0.3)


def integrate_coupled_one_rev(model, solution):
    """solve_ivp of M x'' + D x' + K(psi) x = F(psi) over one revolution from the periodic state at psi = 0."""
    omega = model.params.omega_rad_s
    m_inv = np.linalg.inv(model.mass_matrix)
    servo = model.servo_forces() @ solution.servo_extension_m

    def rhs(t, state):
        psi = np.array([omega * t])
        force = model.blade_forces(psi, synthetic_moment)[0] + servo
        x, v = state[:7], state[7:]
        return np.concatenate([v, m_inv @ (force - model.damping_matrix @ v - model.stiffness(psi)[0] @ x)])

    x0 = np.concatenate([solution.swashplate[0], solution.root_pitch_rad[0]])
    n = solution.psi_rad.size
    diff = sp.fourier_differentiation_matrix(n) * omega
    v0 = diff[0] @ np.column_stack([solution.swashplate, solution.root_pitch_rad])
    return solve_ivp(rhs, (0, 2 * np.pi / omega), np.concatenate([x0, v0]), method="DOP853", rtol=1e-10, atol=1e-13,
                     t_eval=solution.psi_rad / omega)


@pytest.mark.parametrize("target_deg", [(14.31, 4.5, -10.5), (12.0, 7.0, -7.0)], ids=["8534", "9017"])
def test_trim_reproduces_the_root_pitch_targets_checked_by_time_integration(params, target_deg):
    model = sp.build_coupled_model(params)
    trim = sp.trim_servo_extensions(model, np.array(target_deg) * DEG, synthetic_moment)
    result = integrate_coupled_one_rev(model, trim.solution)
    theta = result.y[3:7].T
    # the collocation trajectory satisfies the equations: integration stays on it (tolerance ~1e-9 rad)
    assert theta == pytest.approx(trim.solution.root_pitch_rad, abs=1e-6 * DEG)
    psi = trim.solution.psi_rad
    controls = [theta[:, 0].mean(), 2 * np.mean(theta[:, 0] * np.cos(psi)), 2 * np.mean(theta[:, 0] * np.sin(psi))]
    assert np.degrees(controls) == pytest.approx(target_deg, abs=0.05)
    # the other blades see the same controls at their own azimuth (identical blades)
    for blade in range(1, 4):
        assert np.degrees(trim.solution.root_pitch_controls_rad(blade)) == pytest.approx(target_deg, abs=0.05)


def test_trim_of_a_stiff_unloaded_system_is_the_swashplate_kinematics(params):
    """Rigid links and servos, no moments: v_f, v_a = h theta_0 +- (r_s/r) h theta_1s, v_l = h theta_0 - (r_s/r) h theta_1c.

    Links and servos 1e6 times stiffer with the blade inertia kept (torsion frequency 1e3 times
    higher): the link stretch needed to swing the blades at 1/rev shrinks to ~1e-7 of the motion.
    """
    factor = 1e6
    stiff = replace(params, pitch_link_stiffness_N_per_m=params.pitch_link_stiffness_N_per_m * factor,
                    servo_stiffness_N_per_m=tuple(k * factor for k in params.servo_stiffness_N_per_m),
                    torsion_frequency_per_rev=params.torsion_frequency_per_rev * math.sqrt(factor), propeller_inertia_kgm2=0.0)
    assert stiff.blade_torsion_inertia_kgm2() == pytest.approx(
        params.root_spring_Nm_per_rad / (params.torsion_frequency_per_rev * params.omega_rad_s) ** 2, rel=1e-12)
    theta_0, theta_1c, theta_1s = np.array([14.31, 4.5, -10.5]) * DEG
    trim = sp.trim_servo_extensions(sp.build_coupled_model(stiff), [theta_0, theta_1c, theta_1s], lambda psi: 0.0 * psi)
    h, ratio = params.pitch_horn_arm_m, params.servo_radius_m / params.pitch_link_radius_m
    expected = [h * theta_0 + ratio * h * theta_1s, h * theta_0 - ratio * h * theta_1c, h * theta_0 - ratio * h * theta_1s]
    assert trim.servo_extension_m == pytest.approx(expected, rel=1e-5)
    # and with the real flexibility the blade's 1/rev inertia moment I Omega^2 theta_1 stretches the links
    flexible = sp.trim_servo_extensions(sp.build_coupled_model(replace(params, propeller_inertia_kgm2=0.0)),
                                        [theta_0, theta_1c, theta_1s], lambda psi: 0.0 * psi)
    assert flexible.servo_extension_m[0] - flexible.servo_extension_m[2] == pytest.approx(expected[0] - expected[2], rel=0.1)
    assert abs(flexible.servo_extension_m[0] - flexible.servo_extension_m[2]) < abs(expected[0] - expected[2])


def test_periodic_interpolant_reproduces_a_band_limited_series():
    psi_deg = np.arange(0, 360, 7.5)
    moment = sp.periodic_interpolant(psi_deg, synthetic_moment(psi_deg * DEG))
    check = rng.uniform(0, 2 * np.pi, 20)
    assert moment(check) == pytest.approx(synthetic_moment(check), rel=1e-12, abs=1e-9)


# --- inputs and CLI -------------------------------------------------------------------------------

def test_synthetic_pitch_link_file_is_labelled_and_matches_its_documented_series():
    table = sp.load_pitch_link_loads(SYNTHETIC_CSV)
    assert table.provenance.startswith("synthetic")
    assert table.load_N == pytest.approx(synthetic_load(table.psi_rad), abs=2e-3)   # written with 3 decimals


def test_tischenko_mass_is_the_papers_73_kg(params):
    assert params.tischenko_mass_kg == pytest.approx(73.0, abs=0.5)


@pytest.mark.parametrize("rows, fragments", [
    (["psi,P_N", "0,1"], ["line 1", "header"]),
    (["psi_deg,P_N", *(f"{p},1" for p in (0, 45, 90, 135, 180, 225, 270, 300))], ["line 9 (data row 8)", "uniformly", "300"]),
    (["psi_deg,P_N", *(f"{p},1" for p in (5, 50, 95, 140, 185, 230, 275, 320))], ["data row 1", "start at 0"]),
    (["psi_deg,P_N", *(f"{p},{'nan' if p == 90 else 1}" for p in range(0, 360, 45))], ["line 4 (data row 3)", "'P_N'", "NaN"]),
    (["psi_deg,P_N", *(f"{p},1" for p in range(0, 361, 45))], ["line 10 (data row 9)", "< 360"]),
    (["psi_deg,P_N", "0,abc"], ["at least 8"]),
])
def test_bad_pitch_link_files_name_the_file_and_row(tmp_path, rows, fragments):
    path = tmp_path / "loads.csv"
    path.write_text("\n".join(rows) + "\n")
    with pytest.raises(CaseError) as error:
        sp.load_pitch_link_loads(path)
    for fragment in ["loads.csv", *fragments]:
        assert fragment in str(error.value)


def test_bad_parameter_file_names_the_key(tmp_path):
    text = sp.DEFAULT_PARAMETERS.read_text().replace("aft_stiffness_N_per_m = 0.58e7", "aft_stiffness_N_per_m = -1")
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(CaseError, match="servos.aft_stiffness_N_per_m: must be > 0"):
        sp.load_parameters(path)
    path.write_text(sp.DEFAULT_PARAMETERS.read_text().replace("mass_kg = 75.0", "mass_kgg = 75.0"))
    with pytest.raises(CaseError, match="did you mean 'mass_kg'"):
        sp.load_parameters(path)


def test_cli_servo_loads_frequencies_and_static(tmp_path, capsys):
    out = tmp_path / "servo.json"
    assert main(["swashplate", "servo-loads", "--pitch-link-loads", str(SYNTHETIC_CSV), "--mass-kg", "0", "--json", str(out)]) == 0
    payload = json.loads(out.read_text())
    assert payload["mass_kg"] == 0.0 and len(payload["psi_deg"]) == 360
    net_force = np.sum(sp.phase_shifted_blade_loads(synthetic_load(np.arange(360) * DEG)), axis=1)
    assert np.sum([payload[k] for k in ("R_f_N", "R_l_N", "R_a_N")], axis=0) == pytest.approx(net_force, abs=1e-2)
    n, amplitude, phase = payload["harmonics"]["R_f_N"][4]
    assert n == 4 and amplitude > 0 and -180 <= phase <= 180
    assert main(["swashplate", "frequencies", "--mass-kg", "50", "--json", str(tmp_path / "f.json")]) == 0
    assert len(json.loads((tmp_path / "f.json").read_text())["frequencies_per_rev"]) == 3
    assert main(["swashplate", "static", "--json", str(tmp_path / "s.json")]) == 0
    static = json.loads((tmp_path / "s.json").read_text())["cases"]
    assert static["reactionless"]["max_abs_servo_deflection_m"] < 1e-15


def test_cli_rejects_a_bad_file_with_its_row(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("psi_deg,P_N\n" + "".join(f"{p},{'x' if p == 180 else 1}\n" for p in range(0, 360, 30)))
    status = main(["swashplate", "servo-loads", "--pitch-link-loads", str(bad), "--mass-kg", "75",
                   "--json", str(tmp_path / "o.json")])
    message = capsys.readouterr().err
    assert status != 0 and "bad.csv" in message and "line 8 (data row 7)" in message
    with pytest.raises(SystemExit) as exit_info:
        main(["swashplate", "frequencies", "--mass-kg", "-3", "--json", str(tmp_path / "f.json")])
    assert exit_info.value.code != 0


@pytest.mark.parametrize("samples", [360, 90])   # 90: not a multiple of 4, band-limited Fourier shift
def test_blade_loads_are_the_reference_waveform_at_each_blade_azimuth(samples):
    psi = 2 * np.pi * np.arange(samples) / samples
    loads = sp.phase_shifted_blade_loads(synthetic_load(psi))
    for k in range(4):
        assert loads[:, k] == pytest.approx(synthetic_load(psi + k * np.pi / 2), abs=1e-8)


def test_model_script_runs_and_writes_its_plots(tmp_path):
    from rotor_exudyn.models import swashplate_uh60a as script

    result = script.run(masses_kg=(0.0, 75.0), n_points=31)
    paths = script.write_plots(result, tmp_path)
    assert len(paths) == 4 and all(path.stat().st_size > 0 for path in paths)
    assert "synthetic" in (result.pitch_link_provenance or "")
    for flight in result.trims:
        assert np.degrees(flight.trim.achieved_rad) == pytest.approx(script.FLIGHTS[flight.flight][0], abs=0.05)


# --- one pitch-link geometry for the blade and the swashplate ------------------------------------

def test_the_multibody_blade_builds_the_pitch_link_the_swashplate_model_reads(params):
    """The Exudyn link of each blade of the bundled rotor runs from the horn to the foot that the
    swashplate model uses: foot at psi_k + phi and radius r, link length L, the lean the geometry
    states. Independent of the geometry code: read back from the assembled Exudyn items."""
    import exudyn as exu
    from rotor_exudyn.inputs import load_case
    from rotor_exudyn.multibody.rotor import build_rotor

    case = load_case(params.rotor_case_source)
    model = build_rotor(case)
    for blade in model.blades:
        mbs = model.mbs
        foot = np.asarray(mbs.GetNodeOutput(blade.base_node, exu.OutputVariableType.Position, exu.ConfigurationType.Reference))
        root = blade.beam.nodes[0]
        rotation = np.asarray(mbs.GetNodeOutput(root, exu.OutputVariableType.RotationMatrix, exu.ConfigurationType.Reference)).reshape(3, 3)
        horn = np.asarray(mbs.GetNodeOutput(root, exu.OutputVariableType.Position, exu.ConfigurationType.Reference)) + rotation @ blade.horn_local_m
        azimuth = math.atan2(foot[1], foot[0]) - blade.azimuth_offset_rad
        assert math.remainder(azimuth - params.pitch_link_phase_rad, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
        assert math.hypot(foot[0], foot[1]) == pytest.approx(params.pitch_link_radius_m, rel=1e-12)
        assert np.linalg.norm(horn - foot) == pytest.approx(params.pitch_link.length_m, rel=1e-12)
        lean = math.asin(math.hypot(*(horn - foot)[:2]) / np.linalg.norm(horn - foot))
        assert lean == pytest.approx(params.pitch_link.inclination_rad, rel=1e-9)
    # one root spring K: the swashplate's vertical link, k_pl h^2, and the blade's leaning one, k (h cos i)^2
    root_spring = params.pitch_link_stiffness_N_per_m * params.pitch_horn_arm_m**2
    assert root_spring == pytest.approx(case.root.control_stiffness_Nm_per_rad, rel=1e-12)
    lever = blade.horn_arm_m * params.pitch_link.vertical_share
    assert blade.pitch_link_stiffness_N_per_m * lever**2 == pytest.approx(root_spring, rel=1e-12)
    assert blade.horn_arm_m == pytest.approx(params.pitch_horn_arm_m, rel=1e-12)


def _rotor_case_with(tmp_path, **root_keys):
    """A copy of the bundled rotor case with some [root] keys replaced; returns its path."""
    import shutil

    source = sp.DEFAULT_PARAMETERS.parent
    shutil.copy(source / "blade_properties.csv", tmp_path / "blade_properties.csv")
    lines = (source / "blade.toml").read_text().splitlines()
    for key, value in root_keys.items():
        lines = [f"{key} = {value}" if line.split("=")[0].strip() == key else line for line in lines]
    (tmp_path / "blade.toml").write_text("\n".join(lines) + "\n")
    return tmp_path / "blade.toml"


def test_a_rotor_case_stating_another_pitch_link_than_the_swashplate_file_is_rejected(params, tmp_path):
    from rotor_exudyn.inputs.swashplate import check_rotor_case

    from rotor_exudyn.inputs import load_case

    path = _rotor_case_with(tmp_path, pitch_link_foot_radius_m=0.40)
    with pytest.raises(CaseError, match="state the pitch links once") as error:
        check_rotor_case(params, load_case(path))
    assert str(params.rotor_case_source) in str(error.value) and "blade.toml" in str(error.value)
    check_rotor_case(params, load_case(params.rotor_case_source))   # the bundled pair agrees


@pytest.mark.parametrize("length_m, problem", [(0.3, "inclined 12.9 deg"), (0.06, "cannot reach")])
def test_a_pitch_link_too_short_for_its_foot_is_rejected(tmp_path, length_m, problem):
    """The foot is 0.067 m from the horn in plan view: a 0.3 m link would lean 12.9 deg (the
    swashplate model takes the link load as vertical, allowed up to 10 deg), a 0.06 m one cannot reach."""
    from rotor_exudyn.multibody.rotor import build_rotor

    from rotor_exudyn.inputs import load_case

    path = _rotor_case_with(tmp_path, pitch_link_length_m=length_m)
    with pytest.raises(CaseError, match=problem):
        build_rotor(load_case(path), blades=1)
    text = sp.DEFAULT_PARAMETERS.read_text().replace('rotor_case = "blade.toml"', f'rotor_case = "{path}"')
    (tmp_path / "swashplate.toml").write_text(text)
    with pytest.raises(CaseError, match=problem):
        sp.load_parameters(tmp_path / "swashplate.toml")


def test_a_rotor_case_without_pitch_links_cannot_ride_on_the_swashplate(params, tmp_path):
    from rotor_exudyn.inputs import load_case
    from rotor_exudyn.inputs.swashplate import check_rotor_case
    from rotor_exudyn.validation.uniform_blade import uniform_case

    hingeless = uniform_case(tmp_path, r0=0.38, length=7.8, mass=13.9, ei_flap=2e5, ei_lag=3.5e6, gj=1.6e5, ea=1e9,
                             i_flap=0.005, i_lag=0.135, i_polar=0.14, omega=27.0, root="hingeless", elements=4)
    with pytest.raises(CaseError, match="needs pitch links"):
        check_rotor_case(params, load_case(hingeless))
