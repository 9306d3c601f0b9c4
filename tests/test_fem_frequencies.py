"""Classical FEM frequencies against exact and independent solutions.

* non-rotating uniform cantilever: Euler-Bernoulli bending beta_n L = 1.87510, 4.69409, 7.85476,
  torsion (2n - 1) pi/2 sqrt(GJ/I_p)/L, axial (2n - 1) pi/2 sqrt(EA/m)/L (exact);
* rotating uniform cantilever, lambda = Omega sqrt(m L^4/EI) = 0..12: an independent Rayleigh-Ritz
  solution of EI w'''' - (T w')' + m w.. = 0, T = m Omega^2 (L^2 - x^2)/2, with w'' expanded in 18
  Legendre polynomials (converged to 1e-9 here). It gives 13.1702, 37.6031, 79.6145 at lambda = 12,
  the values tabulated by Wright et al. (1982) and Hodges and Rutkowski (1981) as quoted in the
  literature (the original tables were not available to check);
* lag of the rotating beam: omega_lag^2 = omega^2(EI_lag) - Omega^2 (the Omega^2 m v term);
* articulated stiff uniform blade: rigid-blade flap and lag with hinge offset and springs (derived below);
* rigid-torsion blade on the control spring: K_c plus the propeller moment;
* mesh convergence: fitted log-error slope of the bending and torsion frequencies (Hermite cubic v, w
  and quadratic phi: eigenvalue error O(h^4)).
"""
import dataclasses

import numpy as np
import pytest
import scipy.linalg

from fem_cases import uniform_case
from rotor_exudyn.conventions import DEG
from rotor_exudyn.fem import build_model, modes, steady_state
from rotor_exudyn.inputs import load_case
from rotor_exudyn.validation.rotating_beam import PUBLISHED_AT_12, ritz_frequencies as rotating_cantilever_ritz

BETA_L = np.array([1.8751040687, 4.6940911330, 7.8547574382])   # roots of cos x cosh x = -1
L, M, EI, GJ, IP, EA = 6.0, 10.0, 2.0e5, 1.0e5, 0.1, 1.0e8


def assert_close(actual, desired, rtol):
    """Element-wise relative comparison with one tolerance per entry (each with its reason at the call)."""
    actual, desired, rtol = (np.atleast_1d(np.asarray(x, dtype=float)) for x in (actual, desired, rtol))
    error = np.abs(actual / desired - 1.0)
    assert np.all(error <= rtol), f"relative errors {error} exceed {rtol}: computed {actual}, expected {desired}"


def _frequencies(path, collective=0.0, n=12, omega=None):
    model = build_model(load_case(path))
    if omega is not None:
        model = dataclasses.replace(model, omega_rad_s=omega)
    result = modes(model, steady_state(model, collective), n)
    return model, result


def _of_type(result, kind):
    return result.frequency_rad_s[np.array(result.types) == kind]


def test_nonrotating_cantilever_matches_euler_bernoulli(tmp_path):
    path = uniform_case(tmp_path, length=L, mass=M, ei_flap=EI, ei_lag=4 * EI, gj=GJ, ea=EA, i_polar=IP)
    _, result = _frequencies(path, n=14)
    flap = _of_type(result, "flap")[:3]
    lag = _of_type(result, "lag")[:2]
    torsion = _of_type(result, "torsion")[:2]
    axial = _of_type(result, "axial")[:1]
    scale = np.sqrt(EI / (M * L**4))
    # 20 Hermite elements: frequency error ~ (beta h)^4 / 1440, i.e. 6e-8, 2e-6, 1.7e-5 for modes 1-3.
    assert_close(flap, BETA_L**2 * scale, [1e-6, 1e-5, 3e-5])
    assert_close(lag, BETA_L[:2] ** 2 * 2 * scale, [1e-6, 1e-5])
    # quadratic phi and cubic u: error of the same order (convergence test below)
    assert_close(torsion, np.array([1, 3]) * np.pi / 2 * np.sqrt(GJ / IP) / L, [1e-6, 1e-5])
    np.testing.assert_allclose(axial, np.pi / 2 * np.sqrt(EA / M) / L, rtol=1e-6)


@pytest.mark.parametrize("lam", [0.0, 1.0, 3.0, 6.0, 9.0, 12.0])
def test_rotating_cantilever_flap_matches_independent_ritz(tmp_path, lam):
    # EA large: the reference is inextensible (the blade stretches by T/EA < 4e-6 here). Much larger EA
    # would cost accuracy: the eigenvalue round-off is eps * lambda_max, lambda_max the axial modes.
    # Section inertia all in I_lag (= I_polar, perpendicular-axis theorem with I_flap = 0): no flap
    # rotary inertia, as in the Euler-Bernoulli reference (a polar inertia without I_lag would add a
    # spurious -Omega^2 I_polar w'^2 softening from the spin component along the flapped axis).
    path = uniform_case(tmp_path, length=L, mass=M, ei_flap=EI, ei_lag=50 * EI, gj=GJ, ea=1e11, i_lag=IP,
                        i_polar=IP)
    omega = lam * np.sqrt(EI / (M * L**4))
    _, result = _frequencies(path, omega=omega)
    computed = _of_type(result, "flap")[:3] / np.sqrt(EI / (M * L**4))
    # 20 elements: discretisation error <= 1.7e-5 (mode 3, see the non-rotating test); stretch and
    # eigenvalue round-off below 5e-6 each.
    assert_close(computed, rotating_cantilever_ritz(lam)[:3], [1e-5, 1e-5, 3e-5])


def test_independent_ritz_reproduces_the_published_values_at_lambda_12():
    """Quoted from Wright et al. (1982) / Hodges and Rutkowski (1981) in the literature."""
    np.testing.assert_allclose(rotating_cantilever_ritz(12.0)[:3], PUBLISHED_AT_12, atol=6e-5)


def test_rotating_lag_is_softened_by_omega_squared(tmp_path):
    """Lag: EI_lag v'''' - (T v')' - m Omega^2 v + m v.. = 0, so omega_lag^2 + Omega^2 = omega^2 of the flap equation."""
    ei_lag = 4 * EI
    # Section inertia in I_flap (no lag rotary inertia, as the Euler-Bernoulli reference).
    path = uniform_case(tmp_path, length=L, mass=M, ei_flap=50 * EI, ei_lag=ei_lag, gj=GJ, ea=1e11, i_flap=IP,
                        i_polar=IP)
    scale = np.sqrt(ei_lag / (M * L**4))
    omega = 6.0 * scale
    _, result = _frequencies(path, omega=omega)
    lag = _of_type(result, "lag")[:2]
    expected = np.sqrt((rotating_cantilever_ritz(6.0)[:2] * scale) ** 2 - omega**2)
    np.testing.assert_allclose(lag, expected, rtol=1e-5)


def test_articulated_stiff_blade_matches_rigid_blade_with_hinge_offset(tmp_path):
    """Rigid blade of uniform mass m from the hinge e to the tip R, flap beta and lag zeta about the hinge:

        I beta.. + (Omega^2 (I + e S) + K_beta) beta = 0          ->  nu_beta^2 = 1 + e S / I + K_beta / (I Omega^2)
        (I + J_z l) zeta.. + (Omega^2 e S + K_zeta) zeta = 0    ->  nu_zeta^2 = (e S + K_zeta / Omega^2) / (I + J_z l)

    with l = R - e, S = m l^2 / 2, I = m l^3 / 3 (e S / I = 3 e / (2 l)) and J_z the section's lag
    rotary inertia (the blade's polar inertia J_x = J_z cancels the spin term -J_z Omega^2 w'^2 in flap).
    The FEM blade is elastic but stiff (first elastic mode above 20/rev).
    """
    e, span, omega, k_flap, k_lag, j_z = 0.381, 7.797, 27.0, 8000.0, 6000.0, 0.1
    root = f"[root]\nflap_spring_Nm_per_rad = {k_flap}\nlag_spring_Nm_per_rad = {k_lag}\n"
    path = uniform_case(tmp_path, r0=e, length=span, mass=M, ei_flap=1e8, ei_lag=1e9, gj=1e7, ea=1e11, i_lag=j_z,
                        i_polar=j_z, omega=omega, root="articulated", root_table=root)
    _, result = _frequencies(path, n=4)
    inertia, first_moment = M * span**3 / 3, M * span**2 / 2
    nu_flap = np.sqrt(1 + e * first_moment / inertia + k_flap / (inertia * omega**2))
    nu_lag = np.sqrt((e * first_moment + k_lag / omega**2) / (inertia + j_z * span))
    # Tolerance: elastic correction ~5e-6 (the change when EI is multiplied by 10), stretch T/EA ~ 2e-6,
    # eigenvalue round-off eps * lambda_max / lambda ~ 1e-5 for these stiff sections.
    assert _of_type(result, "flap")[0] / omega == pytest.approx(nu_flap, rel=2e-5)
    assert _of_type(result, "lag")[0] / omega == pytest.approx(nu_lag, rel=2e-5)
    # and the textbook uniform-blade value nu_zeta^2 = 3 e / (2 (1 - e)) (e / R) without springs
    assert e * first_moment / inertia == pytest.approx(1.5 * (e / (e + span)) / (1 - e / (e + span)))


def test_rigid_torsion_blade_on_control_spring_with_propeller_moment(tmp_path):
    """Rigid pitch theta of a blade with section inertias J_y (flap), J_z (lag) about the c.g. on the elastic axis:

        J_p L theta.. + (K_c + Omega^2 (J_z - J_y) L cos 2 theta_s) dtheta = 0

    about the steady root pitch theta_s, which balances K_c (theta_s - theta_c) = -Omega^2 (J_z - J_y) L sin theta_s cos theta_s.
    """
    j_flap, j_lag, k_c, omega, theta_c = 0.002, 0.14, 84674.0, 27.0, 14.5 * DEG
    j_polar = j_flap + j_lag
    root = f"[root]\ncontrol_stiffness_Nm_per_rad = {k_c}\n"
    path = uniform_case(tmp_path, r0=0.381, length=7.8, mass=M, ei_flap=1e9, ei_lag=1e10, gj=1e10, ea=1e13,
                        i_flap=j_flap, i_lag=j_lag, i_polar=j_polar, omega=omega, root="articulated",
                        root_table=root + "flap_spring_Nm_per_rad = 1e3\nlag_spring_Nm_per_rad = 1e3\n")
    model = build_model(load_case(path))
    steady = steady_state(model, theta_c)
    theta_s = steady.root_pitch_rad(model)
    propeller = omega**2 * (j_lag - j_flap) * 7.8
    assert k_c * (theta_s - theta_c) == pytest.approx(-propeller * np.sin(theta_s) * np.cos(theta_s), rel=1e-6)
    torsion = _of_type(modes(model, steady, 8), "torsion")[0]
    expected = np.sqrt((k_c + propeller * np.cos(2 * theta_s)) / (j_polar * 7.8))
    # rigid in torsion to (omega_rigid / omega_GJ)^2 ~ 1e-5
    assert torsion == pytest.approx(expected, rel=1e-4)


def test_mesh_convergence_rate_of_bending_and_torsion(tmp_path):
    elements = np.array([4, 8, 16])  # the asymptotic range (2 elements are pre-asymptotic for mode 2)
    errors = []
    for n in elements:
        path = uniform_case(tmp_path / str(n), length=L, mass=M, ei_flap=EI, ei_lag=50 * EI, gj=GJ, ea=EA,
                            i_polar=IP, elements=int(n))
        _, result = _frequencies(path, n=8)
        flap = _of_type(result, "flap")[1]   # second bending mode
        torsion = _of_type(result, "torsion")[1]
        errors.append([flap / (BETA_L[1] ** 2 * np.sqrt(EI / (M * L**4))) - 1,
                       torsion / (3 * np.pi / 2 * np.sqrt(GJ / IP) / L) - 1])
    errors = np.abs(np.array(errors))
    slopes = [-np.polyfit(np.log(elements), np.log(errors[:, k]), 1)[0] for k in range(2)]
    # Hermite cubics and quadratic Lagrange with consistent mass: frequency error O(h^4).
    assert slopes[0] == pytest.approx(4.0, abs=0.4)
    assert slopes[1] == pytest.approx(4.0, abs=0.4)
