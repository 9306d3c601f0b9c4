"""Classical FEM element: exact derivatives, matrix properties, rigid-body modes, total mass.

The element forces and matrices are derivatives of the energy densities computed with jets; here they
are checked against central finite differences of the energies themselves (an independent route to
the same derivatives), and against properties every beam model must have.
"""
import dataclasses
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from fem_cases import uniform_case
from rotor_exudyn.fem import element
from rotor_exudyn.fem.assembly import assemble_matrix, assemble_vector
from rotor_exudyn.fem.jet import Jet, cos, sin
from rotor_exudyn.fem.model import build_model, state_arrays
from rotor_exudyn.inputs import load_case

RNG = np.random.default_rng(3)


def _coupled_model(tmp_path, omega=25.0, precone_deg=3.0, elements=4):
    """A blade with every coupling switched on: twist, c.g. and tension-centre offsets, inertias, precone, sweep."""
    path = uniform_case(tmp_path, r0=0.5, length=5.0, twist_root_deg=8.0, twist_tip_deg=-8.0, cg=0.03, tc=0.01,
                        i_flap=0.002, i_lag=0.1, i_polar=0.12, omega=omega, precone_deg=precone_deg,
                        elements=elements, tip_table="[tip]\nsweep_start_m = 4.8\nsweep_deg = 20.0\n")
    return build_model(load_case(path))


def _moderate_state(model, scale=1.0):
    """A random moderate-deflection state: slopes ~0.05, twist ~0.1 rad plus a 0.2 rad collective."""
    q = model.rigid_pitch(0.2)
    q += scale * RNG.normal(size=model.dof_count) * 0.05
    return q


def _strain_energy(model, q):
    return element.strain_arrays(model.mesh, q, model.points).energy_J


def _centrifugal_energy(model, q):
    return element.kinetic_energy(model.mesh, q, np.zeros_like(q), model.points, model.omega_rad_s, model.precone_rad)


def _fd_gradient(fun, q, h=1e-6):
    g = np.zeros_like(q)
    for i in range(q.size):
        e = np.zeros_like(q)
        e[i] = h
        g[i] = (fun(q + e) - fun(q - e)) / (2 * h)
    return g


def test_jet_derivatives_match_finite_differences():
    x = RNG.normal(size=(5, 3))

    def f(a, b, c):
        return sin(a * b) * c.square() + cos(c) * 2.0 - a * 3.0 + b

    jet = f(*Jet.variables(x))
    h = 1e-5
    for i in range(3):
        e = np.zeros(3)
        e[i] = h
        up, down = f(*Jet.variables(x + e)), f(*Jet.variables(x - e))
        # central differences: error ~ h^2 f''' ~ 1e-10; the second derivative from differences of gradients.
        np.testing.assert_allclose(jet.grad[:, i], (up.value - down.value) / (2 * h), atol=1e-8)
        np.testing.assert_allclose(jet.hess[:, :, i], (up.grad - down.grad) / (2 * h), atol=1e-8)


def test_internal_force_is_the_gradient_of_the_strain_energy(tmp_path):
    model = _coupled_model(tmp_path)
    q = _moderate_state(model)
    force = assemble_vector(model.mesh, element.strain_arrays(model.mesh, q, model.points).force)
    fd = _fd_gradient(lambda x: _strain_energy(model, x), q)
    # central-difference error h^2 U''' relative to |f| ~ 1e-9 at h = 1e-6
    np.testing.assert_allclose(force, fd, rtol=0, atol=1e-6 * np.abs(force).max())


def test_tangent_stiffness_is_the_derivative_of_the_restoring_force(tmp_path):
    model = _coupled_model(tmp_path)
    q = _moderate_state(model)
    arrays = state_arrays(model, q)
    h = 1e-7
    columns = RNG.choice(model.dof_count, size=12, replace=False)
    for j in columns:
        e = np.zeros(model.dof_count)
        e[j] = h
        fd = (state_arrays(model, q + e).restoring - state_arrays(model, q - e).restoring) / (2 * h)
        np.testing.assert_allclose(arrays.tangent[:, j], fd, rtol=0, atol=1e-6 * np.abs(arrays.tangent).max())


def test_centrifugal_force_is_the_gradient_of_the_rotational_kinetic_energy(tmp_path):
    model = _coupled_model(tmp_path)
    q = _moderate_state(model)
    inertia = element.inertia_arrays(model.mesh, q, model.points, model.omega_rad_s, model.precone_rad)
    force = assemble_vector(model.mesh, inertia.centrifugal_force)
    fd = _fd_gradient(lambda x: _centrifugal_energy(model, x), q)
    np.testing.assert_allclose(force, fd, rtol=0, atol=1e-6 * np.abs(force).max())


def test_mass_and_gyroscopic_matrices_reproduce_the_kinetic_energy(tmp_path):
    model = _coupled_model(tmp_path)
    q = _moderate_state(model)
    q_dot = RNG.normal(size=model.dof_count)
    arrays = state_arrays(model, q)
    still = dataclasses.replace(model, omega_rad_s=0.0)
    t_still = element.kinetic_energy(model.mesh, q, q_dot, model.points, 0.0, 0.0)
    # Without rotation T = 1/2 q.^T M(q) q. exactly (M here at the same q).
    mass_still = state_arrays(still, q).mass
    assert t_still == pytest.approx(0.5 * q_dot @ mass_still @ q_dot, rel=1e-12)
    # With rotation, the part of T linear in q. is a(q).q.; G_ij = da_i/dq_j - da_j/dq_i.
    def a(x, i):
        e = np.zeros(model.dof_count)
        e[i] = 1.0
        ke = lambda v: element.kinetic_energy(model.mesh, x, v, model.points, model.omega_rad_s, model.precone_rad)
        return 0.5 * (ke(e) - ke(-e))
    # a = (T(v) - T(-v)) / 2 is a difference of energies dominated by T_0 ~ 1e5 J, so the step is
    # larger than elsewhere: round-off ~1e-11 J / h, truncation ~h^2 a''' (a is nearly polynomial in q).
    h = 1e-4
    for i, j in [(model.mesh.node_dof(2, "v"), model.mesh.node_dof(2, "u")),
                 (model.mesh.node_dof(3, "w"), model.mesh.node_dof(1, "v")),
                 (model.mesh.node_dof(2, "phi"), model.mesh.node_dof(2, "w_slope"))]:
        e_i, e_j = np.zeros(model.dof_count), np.zeros(model.dof_count)
        e_i[i], e_j[j] = h, h
        fd = (a(q + e_j, i) - a(q - e_j, i)) / (2 * h) - (a(q + e_i, j) - a(q - e_i, j)) / (2 * h)
        assert arrays.gyroscopic[i, j] == pytest.approx(fd, rel=1e-6, abs=1e-9 * np.abs(arrays.gyroscopic).max())


def test_matrices_are_symmetric_and_gyroscopic_is_skew(tmp_path):
    model = _coupled_model(tmp_path)
    arrays = state_arrays(model, _moderate_state(model))
    scale = np.abs(arrays.tangent).max()
    np.testing.assert_allclose(arrays.tangent, arrays.tangent.T, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(arrays.mass, arrays.mass.T, rtol=0, atol=1e-14 * np.abs(arrays.mass).max())
    np.testing.assert_allclose(arrays.gyroscopic, -arrays.gyroscopic.T, rtol=0, atol=1e-14 * np.abs(arrays.gyroscopic).max())
    assert np.all(np.linalg.eigvalsh(arrays.mass) > 0.0)


def test_total_mass_from_the_mass_matrix(tmp_path):
    model = _coupled_model(tmp_path, omega=0.0, precone_deg=0.0)
    arrays = state_arrays(model, model.rigid_pitch(0.0))
    mesh = model.mesh
    table_mass = load_case(tmp_path / "case.toml").blade.sections.total_mass_kg()
    for name in ("u", "v", "w"):
        translation = np.zeros(model.dof_count)
        translation[mesh.dofs_of(name)] = 1.0
        if name == "u":
            translation[mesh.field_dofs().axial] = 1.0
        assert translation @ arrays.mass @ translation == pytest.approx(table_mass, rel=1e-12)


def test_free_beam_has_six_rigid_body_modes(tmp_path):
    """Non-rotating beam without supports: axial, two translations, two bending rotations, torsion."""
    model = build_model(load_case(uniform_case(tmp_path, elements=8, i_polar=0.1, i_lag=0.05, i_flap=0.0)))
    arrays = state_arrays(model, model.rigid_pitch(0.0))
    eigenvalues = scipy.linalg.eigh(arrays.tangent, arrays.mass, eigvals_only=True)
    omega = np.sqrt(np.abs(eigenvalues))
    # Zero eigenvalues come out at round-off, eps * lambda_max ~ 1e-16 * 1e11 (axial), i.e. omega ~ 1e-3 rad/s.
    assert np.all(omega[:6] < 1e-3 * omega[6])
    # the first elastic mode of a free-free uniform beam: (beta L)^2 = 22.373 (flap, EI = 2e5)
    assert omega[6] == pytest.approx(22.373 * np.sqrt(2.0e5 / (10.0 * 6.0**4)), rel=1e-4)


def test_pretwist_and_collective_are_stress_free(tmp_path):
    model = _coupled_model(tmp_path, omega=0.0)
    arrays = state_arrays(model, model.rigid_pitch(0.3))
    # round-off only: the strain measures vanish identically for a rigidly pitched, pretwisted blade
    assert arrays.strain_energy_J < 1e-20
    assert np.abs(arrays.restoring).max() < 1e-9


def test_the_residual_path_gives_the_tangent_path_force_and_strain_rate():
    """``restoring_force`` (closed-form gradients) against the jets' second-order evaluation: the
    same restoring force, and K_U(q) q. from the assembled strain tangent, to round-off; with precone."""
    from rotor_exudyn.fem import build_model, steady_state
    from rotor_exudyn.fem.model import restoring_and_strain_tangent, restoring_force
    from rotor_exudyn.inputs import load_case

    base = build_model(load_case(Path(__file__).resolve().parent.parent / "data" / "uh60a" / "blade.toml"))
    rng = np.random.default_rng(3)
    for precone in (0.0, 0.04):   # the closed form skips the precone terms at zero precone
        model = dataclasses.replace(base, precone_rad=precone)
        q = steady_state(model, np.radians(12.0)).q + 1e-2 * rng.standard_normal(model.dof_count)
        q_dot = rng.standard_normal(model.dof_count)
        restoring, _, k_strain = restoring_and_strain_tangent(model, q)
        residual, strain_rate = restoring_force(model, q, q_dot)
        assert np.abs(residual - restoring).max() <= 1e-14 * np.abs(restoring).max()
        assert np.abs(strain_rate - k_strain @ q_dot).max() <= 1e-14 * np.abs(strain_rate).max()


def test_complex_step_tangents_equal_the_jets_and_differentiate_the_strain_rate():
    """``restoring_tangents`` (complex step of the closed-form gradients, what the HHT iteration
    matrix uses) against the jets' tangent and K_U to round-off, with precone; and its R =
    d(K_U(q) q.)/dq against central differences of the strain rate along a random direction (step
    1e-5: the round-off of the difference, about 1e-16 |K_U q.| / 1e-5, is some 5e-13 of the
    largest entry; the truncation error is smaller)."""
    from rotor_exudyn.fem import build_model, steady_state
    from rotor_exudyn.fem.model import restoring_and_strain_tangent, restoring_force, restoring_tangents
    from rotor_exudyn.inputs import load_case

    base = build_model(load_case(Path(__file__).resolve().parent.parent / "data" / "uh60a" / "blade.toml"))
    rng = np.random.default_rng(5)
    for precone in (0.0, 0.04):
        model = dataclasses.replace(base, precone_rad=precone)
        q = steady_state(model, np.radians(12.0)).q + 1e-2 * rng.standard_normal(model.dof_count)
        q_dot = rng.standard_normal(model.dof_count)
        _, tangent_ref, k_strain_ref = restoring_and_strain_tangent(model, q)
        tangent, k_strain, k_rate = restoring_tangents(model, q, q_dot)
        assert np.abs(tangent - tangent_ref).max() <= 1e-14 * np.abs(tangent_ref).max()
        assert np.abs(k_strain - k_strain_ref).max() <= 1e-14 * np.abs(k_strain_ref).max()
        direction, step = rng.standard_normal(model.dof_count), 1e-5
        ahead = restoring_force(model, q + step * direction, q_dot)[1]
        behind = restoring_force(model, q - step * direction, q_dot)[1]
        difference = (ahead - behind) / (2.0 * step)
        assert np.abs(k_rate @ direction - difference).max() <= 3e-12 * np.abs(difference).max()
