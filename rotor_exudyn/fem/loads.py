"""Loads in and out of the FEM: consistent nodal loads, sectional loads, pitch-link load.

In: distributed airloads per unit span at the element Gauss points (``mesh.gauss_x_m``), in the
section frame S, become the consistent nodal load vector by virtual work,

    f = sum_e sum_g w_g B_g^T (0, f_v, f_w, ..., m_phi ...),
    f_v = f_y cos(theta_1) - f_z sin(theta_1),   f_w = f_y sin(theta_1) + f_z cos(theta_1),

with theta_1 = theta_tw + phi the section angle at the given state (the section frame rotated by the
pitch; the small axial components from the slopes are left out). f_y is + towards the leading edge
(an aerodynamic "chord force" quoted + aft is -f_y), f_z + normal to the chord on the upper side,
m_x + nose up about the elastic axis (a moment about the quarter chord plus f_z times the quarter
chord's distance ahead of the elastic axis).

Out: stress resultants in S from the deformation (curvature method, docs/conventions.md), the energy
conjugates of the strain measures of ``energy.strain_energy_density``:

    N = EA (eps_0 - e_A k_chord),  M_flap = EI_flap k_flap,  M_chord = EI_lag k_chord - e_A N,
    M_x = GJ k_tors,

i.e. M_flap = EI_flap w'', M_chord = EI_lag v'', M_x = GJ phi' in the section frame at zero e_A.
"""
from __future__ import annotations

import numpy as np

from rotor_exudyn.analysis.sectional_loads import SectionalLoads
from rotor_exudyn.fem.assembly import assemble_vector
from rotor_exudyn.fem.element import gauss_fields
from rotor_exudyn.fem.mesh import FIELD, element_field_map
from rotor_exudyn.fem.model import FemModel


def distributed_loads(model: FemModel, q: np.ndarray, f_y, f_z, m_x) -> np.ndarray:
    """Consistent nodal load vector (N,) of loads per unit span at the Gauss points (module doc).

    f_y, f_z [N/m] and m_x [N m/m]: arrays broadcastable to (n_elements, n_gauss).
    """
    mesh = model.mesh
    shape = mesh.gauss_x_m.shape
    z = gauss_fields(mesh, q)
    theta = (mesh.twist_rad.ravel() + z[:, FIELD["phi"]]).reshape(shape)
    f_y, f_z, m_x = (np.broadcast_to(np.asarray(x, dtype=float), shape) for x in (f_y, f_z, m_x))
    c, s = np.cos(theta), np.sin(theta)
    per_field = np.zeros(shape + (mesh.field_map.shape[2],))
    per_field[..., FIELD["v"]] = f_y * c - f_z * s
    per_field[..., FIELD["w"]] = f_y * s + f_z * c
    per_field[..., FIELD["phi"]] = m_x
    weighted = per_field * mesh.gauss_weight_m[..., None]
    return assemble_vector(mesh, np.einsum("egfk,egf->ek", mesh.field_map, weighted))


def concentrated_load(model: FemModel, x_m: float, force_N=(0.0, 0.0, 0.0), moment_x_Nm: float = 0.0) -> np.ndarray:
    """Nodal load vector (N,) of a force (blade-frame components x, y, z) and a pitching moment at x."""
    mesh = model.mesh
    element, xi = mesh.element_of(x_m)
    b = element_field_map(np.array([xi]), mesh.element_length_m[element])[0]
    fx, fy, fz = force_N
    local = fx * b[FIELD["u"]] + fy * b[FIELD["v"]] + fz * b[FIELD["w"]] + moment_x_Nm * b[FIELD["phi"]]
    out = np.zeros(mesh.dof_count)
    np.add.at(out, mesh.element_dofs[element], local)
    return out


def sectional_loads(model: FemModel, q: np.ndarray, radius_m) -> SectionalLoads:
    """Stress resultants at ``radius_m`` (on the beam) for q of shape (N,) or (nt, N)."""
    mesh = model.mesh
    radii = np.atleast_1d(np.asarray(radius_m, dtype=float))
    q = np.asarray(q, dtype=float)
    places = [mesh.element_of(r) for r in radii]
    elements = np.array([e for e, _ in places])
    b = np.stack([element_field_map(np.array([xi]), mesh.element_length_m[e])[0] for e, xi in places])
    z = np.einsum("kfl,...kl->...kf", b, q[..., mesh.element_dofs[elements]])
    twist = np.array([mesh.sections.at(r).twist_rad for r in radii])
    theta = twist + z[..., FIELD["phi"]]
    c, s = np.cos(theta), np.sin(theta)
    dv, dw, ddv, ddw = (z[..., FIELD[name]] for name in ("dv", "dw", "ddv", "ddw"))
    du = z[..., FIELD["du"]]
    eps = du + 0.5 * (du**2 + dv**2 + dw**2)
    k_chord = ddv * c + ddw * s
    k_flap = ddw * c - ddv * s
    k_tors = z[..., FIELD["dphi"]] + ddv * dw
    e_a = mesh.tc_offset_m[elements]
    axial = mesh.EA_N[elements] * (eps - e_a * k_chord)
    return SectionalLoads(radius_m=radii, axial_N=axial, flap_moment_Nm=mesh.EI_flap_Nm2[elements] * k_flap,
                          chord_moment_Nm=mesh.EI_lag_Nm2[elements] * k_chord - e_a * axial,
                          torsion_Nm=mesh.GJ_Nm2[elements] * k_tors)


def pitch_link_load_N(model: FemModel, q: np.ndarray, control_rad: float) -> np.ndarray:
    """Pitch-link load, + tension: P = K_c (phi_root - theta_c) / (a cos i) (a the signed horn arm,
    i the link's lean, ``swashplate.geometry``).

    A nose-up root rotation beyond the control lifts a leading-edge horn (a > 0) and stretches the link.
    """
    arm = model.root.pitch_horn_arm_m
    if arm == 0.0 or model.root.control_stiffness_Nm_per_rad == 0.0:
        raise ValueError("pitch-link load needs [root] control_stiffness_Nm_per_rad and pitch_horn_arm_m")
    phi_root = np.asarray(q)[..., model.root.pitch_dof]
    return model.root.control_stiffness_Nm_per_rad * (phi_root - control_rad) / (arm * model.root.link_vertical_share)
