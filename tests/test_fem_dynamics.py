"""Classical FEM: static loads and signs, sectional loads, HHT time integration, full vs modal."""
import dataclasses

import numpy as np
import pytest

from fem_cases import uniform_case
from rotor_exudyn.analysis.harmonics import harmonics
from rotor_exudyn.fem import (FullSystem, build_model, concentrated_load, distributed_loads, integrate_hht,
                              modal_model, modes, pitch_link_load_N, sectional_loads, steady_state)
from rotor_exudyn.fem.integrate import last_revolution
from rotor_exudyn.fem.model import state_arrays
from rotor_exudyn.inputs import load_case

L, M, EI, GJ, IP = 6.0, 10.0, 2.0e5, 1.0e5, 0.1


def _cantilever(tmp_path, **kw):
    args = dict(length=L, mass=M, ei_flap=EI, ei_lag=4 * EI, gj=GJ, ea=1e10, i_lag=IP, i_polar=IP)
    args.update(kw)
    return build_model(load_case(uniform_case(tmp_path, **args)))


def test_uniform_flap_load_gives_textbook_deflection_and_moment_signs(tmp_path):
    model = _cantilever(tmp_path)
    q0 = 1.0  # N/m upward (small: linear range)
    steady = steady_state(model, 0.0, distributed_loads(model, model.rigid_pitch(0.0), 0.0, q0, 0.0))
    tip = steady.q[model.mesh.node_dof(-1, "w")]
    # Hermite cubics reproduce the quartic deflection at the nodes exactly (up to the tiny nonlinearity).
    assert tip == pytest.approx(q0 * L**4 / (8 * EI), rel=1e-6)
    x = np.array([1.5, 3.0, 4.5])
    loads = sectional_loads(model, steady.q, x)
    # Tip-up curvature is a positive flap moment (docs/conventions.md); exact M = q (L - x)^2 / 2. The
    # curvature method on cubic elements (linear w'') is off by q h^2 / 12 at the element midpoints.
    h = L / model.mesh.elements
    np.testing.assert_allclose(loads.flap_moment_Nm, q0 * (L - x) ** 2 / 2, rtol=0, atol=1.01 * q0 * h**2 / 12)
    assert np.abs(loads.chord_moment_Nm).max() < 1e-9 and np.abs(loads.torsion_Nm).max() < 1e-9


def test_lead_load_gives_positive_chord_moment_and_pitched_section_couples(tmp_path):
    model = _cantilever(tmp_path)
    load = distributed_loads(model, model.rigid_pitch(0.0), 1.0, 0.0, 0.0)   # towards the leading edge
    steady = steady_state(model, 0.0, load)
    assert steady.q[model.mesh.node_dof(-1, "v")] == pytest.approx(L**4 / (8 * 4 * EI), rel=1e-6)
    h = L / model.mesh.elements
    assert sectional_loads(model, steady.q, 3.0).chord_moment_Nm[0] == pytest.approx(L**2 / 8, abs=1.01 * h**2 / 12)
    # A section-normal (z_S) load on a section pitched 90 deg nose up points along -y_B: z_S = (0, -sin, cos).
    pitched = distributed_loads(model, model.rigid_pitch(np.pi / 2), 0.0, 1.0, 0.0)
    np.testing.assert_allclose(pitched[model.mesh.dofs_of("v")], -distributed_loads(
        model, model.rigid_pitch(0.0), 0.0, 1.0, 0.0)[model.mesh.dofs_of("w")], atol=1e-12)


def test_nose_up_tip_moment_gives_positive_torsion_and_pitch_link_tension(tmp_path):
    k_c, arm = 5.0e4, 0.18
    root = f"[root]\ncontrol_stiffness_Nm_per_rad = {k_c}\npitch_horn_arm_m = {arm}\n"
    model = _cantilever(tmp_path, root_table=root)
    moment = 100.0
    steady = steady_state(model, 0.1, concentrated_load(model, L, moment_x_Nm=moment))
    loads = sectional_loads(model, steady.q, 3.0)
    assert loads.torsion_Nm[0] == pytest.approx(moment, rel=1e-6)
    assert steady.root_pitch_rad(model) == pytest.approx(0.1 + moment / k_c, rel=1e-9)
    assert steady.q[model.mesh.node_dof(-1, "phi")] == pytest.approx(0.1 + moment / k_c + moment * L / GJ, rel=1e-9)
    # nose-up root rotation beyond the control lifts a leading-edge horn: link in tension, P = M / a
    assert pitch_link_load_N(model, steady.q, 0.1) == pytest.approx(moment / arm, rel=1e-9)


def test_hht_matches_the_exact_forced_response_of_one_mode_at_second_order(tmp_path):
    model = _cantilever(tmp_path, elements=6)
    steady = steady_state(model, 0.0)
    reduced = modal_model(model, steady, 1)
    omega_n = reduced.frequency_rad_s[0]
    omega_f = 0.6 * omega_n
    modal_unit_load = state_arrays(model, steady.q).mass @ reduced.basis[:, 0]   # phi^T f = 1
    load = lambda t, q: np.sin(omega_f * t) * modal_unit_load  # noqa: E731
    period = 2 * np.pi / omega_n
    errors = []
    for steps in (200, 400):
        t = np.linspace(0.0, 3 * period, steps + 1)
        history = integrate_hht(reduced, load, t, alpha=0.0)
        eta = history.coordinates[:, 0]
        exact = (np.sin(omega_f * t) - omega_f / omega_n * np.sin(omega_n * t)) / (omega_n**2 - omega_f**2)
        errors.append(np.abs(eta - exact).max() / np.abs(exact).max())
    assert errors[1] < 2e-3
    assert np.log2(errors[0] / errors[1]) == pytest.approx(2.0, abs=0.15)  # second order


def test_full_and_modal_agree_when_all_modes_are_kept_and_the_motion_is_small(tmp_path):
    """With every mode retained the modal system is the full system linearised about the steady state."""
    model = dataclasses.replace(_cantilever(tmp_path, elements=4, twist_root_deg=8.0, twist_tip_deg=-8.0, cg=0.02,
                                            i_flap=0.002), omega_rad_s=25.0)
    steady = steady_state(model, 0.2)
    reduced = modal_model(model, steady, model.free_dofs().size)
    full = FullSystem(model, steady)
    base = distributed_loads(model, steady.q, 0.1, 1.0, 0.01)
    omega = model.omega_rad_s
    load = lambda t, q: base * (1.0 + np.sin(3 * omega * t))  # noqa: E731
    t = np.linspace(0.0, 2 * np.pi / omega, 121)
    a, b = integrate_hht(full, load, t, alpha=-0.05), integrate_hht(reduced, load, t, alpha=-0.05)
    moment_full = sectional_loads(model, a.q, [1.0, 3.0]).flap_moment_Nm
    moment_modal = sectional_loads(model, b.q, [1.0, 3.0]).flap_moment_Nm
    swing = np.abs(moment_full - moment_full[0]).max()
    # tip deflection ~1e-4 L: the nonlinear terms the modal system drops are ~1e-4 of the response
    assert np.abs(moment_full - moment_modal).max() < 1e-3 * swing
    assert a.newton_iterations[1:].min() >= 1


def test_harmonics_of_the_damped_periodic_response_match_the_frequency_domain_solution(tmp_path):
    """A 3/rev load on a rotating blade with 20 % modal damping: after the transient has decayed the 3/rev
    harmonic of the root flap moment (time integration + analysis.harmonics) equals the steady-state
    solution (-w^2 M_r + i w C_r + K_r) eta = Phi^T f of the same modal matrices, w = 3 Omega."""
    model = dataclasses.replace(_cantilever(tmp_path, elements=8), omega_rad_s=20.0)
    steady = steady_state(model, 0.0)
    reduced = modal_model(model, steady, 10, damping_ratio=0.2)
    omega = model.omega_rad_s
    base = distributed_loads(model, steady.q, 0.0, 5.0, 0.0)
    load = lambda t, q: base * np.cos(3 * omega * t)  # noqa: E731
    steps_per_rev = 360
    t = np.arange(8 * steps_per_rev + 1) * (2 * np.pi / omega / steps_per_rev)
    history = integrate_hht(reduced, load, t, alpha=0.0)
    index = last_revolution(history.t_s, omega)
    assert index.size == steps_per_rev
    moment = sectional_loads(model, history.q[index], 1.0).flap_moment_Nm[:, 0]
    computed = harmonics(moment, 6)
    w = 3 * omega
    eta = np.linalg.solve(-w**2 * reduced.mass + 1j * w * reduced.damping + reduced.stiffness, reduced.basis.T @ base)
    unit = sectional_loads(model, np.stack([steady.q + reduced.basis @ eta.real, steady.q + reduced.basis @ eta.imag]), 1.0)
    reference = unit.flap_moment_Nm[:, 0] - sectional_loads(model, steady.q, 1.0).flap_moment_Nm[0]
    amplitude = abs(reference[0] + 1j * reference[1])
    # Trapezoidal-rule frequency error (w h)^2 / 12 = 2.3e-4 for w h = 2 pi / 120, amplified near a mode by
    # w^2 / |omega_k^2 - w^2| (about 2 for the second flap mode): ~5e-4; decayed transient ~1e-6.
    assert computed.amplitude[3] == pytest.approx(amplitude, rel=1e-3)
    assert computed.phase_rad[3] == pytest.approx(np.angle(reference[0] + 1j * reference[1]), abs=2e-3)
    assert np.all(computed.amplitude[[1, 2, 4, 5, 6]] < 1e-3 * amplitude)


class _Oscillator:
    """m y.. + c y. + k y = f(t), one DOF, for the stepper alone (the system protocol of ``integrate``)."""

    def __init__(self, damping, linear):
        self.damping, self.is_linear = damping, linear

    def mass_matrix(self):
        return np.eye(1)

    def initial_coordinates(self):
        return np.array([1.0])

    def force(self, y, y_dot):
        return 4.0 * y + self.damping * y_dot

    def tangents(self, y, y_dot):
        return np.array([[4.0]]), np.array([[self.damping]])


@pytest.mark.parametrize("linear", [False, True])
def test_a_damping_change_leaves_no_lasting_error(linear):
    """A step of the damping mid-march (what the flight's settling phases do). The stepper keeps
    the state, acceleration and force balance of the last step, which costs the step across the
    change first-order accuracy: 1 s after it the march converges at first order (measured 0.86
    and 0.93 between h = 0.02, 0.01 and 0.005 s), so no error of fixed size is left at the change.
    The error decays with the transient: long after it (18 s at a decay rate of 0.4 /s) the march
    converges at second order. Reference: the exact piecewise solution (scipy's adaptive
    integrator at 1e-12)."""
    from scipy.integrate import solve_ivp

    from rotor_exudyn.fem.integrate import HhtStepper

    load = lambda t, y: np.array([np.sin(3.0 * t)])  # noqa: E731
    before, after, switch = 2.0, 0.8, 2.0

    def exact(end):
        state = [1.0, 0.0]
        for c, (t0, t1) in ((before, (0.0, switch)), (after, (switch, end))):
            rhs = lambda t, x, c=c: [x[1], np.sin(3.0 * t) - c * x[1] - 4.0 * x[0]]  # noqa: E731
            state = solve_ivp(rhs, (t0, t1), state, rtol=1e-12, atol=1e-14).y[:, -1]
        return state[0]

    def march_error(end, h):
        system = _Oscillator(before, linear)
        stepper = HhtStepper(system, load, 0.0, alpha=-0.1, tolerance=1e-10)
        for k in range(round(end / h)):
            if k == round(switch / h):
                system.damping = after
                stepper.refresh()
            stepper.step(h)
        return abs(stepper.y[0] - exact(end))

    soon = [march_error(3.0, h) for h in (0.01, 0.005)]
    # first order right after the change: 4.1e-4 at h = 0.01 s, 0.2 % of the 0.18 response amplitude
    assert soon[0] < 5e-4
    assert np.log2(soon[0] / soon[1]) == pytest.approx(1.0, abs=0.2)
    late = [march_error(20.0, h) for h in (0.02, 0.01)]
    # the forced response's amplitude is 0.18; HHT's phase error at h = 0.01 s is about 3e-4 of it
    assert late[1] < 1e-4
    assert np.log2(late[0] / late[1]) == pytest.approx(2.0, abs=0.1)
