"""Element forces and matrices: exact derivatives of the energy densities at the Gauss points.

With the field vector z = B q_e at a Gauss point (``mesh.element_field_map``) and an energy
density e(z), the element's generalised force and tangent are

    f_e = sum_g w_g B_g^T de/dz,        K_e = sum_g w_g B_g^T d2e/dz2 B_g,

evaluated here for all elements and Gauss points at once. For the kinetic energy T(z, z.) the same
map gives (at z. = 0, where the Hessians below are taken):

    centrifugal force    f_cf = sum w B^T dT/dz                 (= dT_0/dq, T_0 the Omega^2 part)
    centrifugal tangent  K_cf = -sum w B^T d2T/dz2 B
    mass                 M    = sum w B^T d2T/dz.2 B
    gyroscopic           G    = sum w B^T (A - A^T) B,  A = d2T/dz. dz

since T = 1/2 z.^T m(z) z. + a(z).z. + T_0(z) gives, by Lagrange's equations,
m z.. + (A - A^T) z. - dT_0/dz + (terms of dm/dz, dropped: moderate-deflection inertia).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse

from rotor_exudyn.fem import energy
from rotor_exudyn.fem.jet import Jet
from rotor_exudyn.fem.mesh import FIELD, BladeMesh

STRAIN_FIELDS = [FIELD[name] for name in ("du", "dv", "dw", "ddv", "ddw", "phi", "dphi")]
KINEMATIC_FIELDS = [FIELD[name] for name in ("u", "v", "w", "dv", "dw", "phi")]


@dataclass(frozen=True)
class StrainArrays:
    """Element strain-energy terms. force: (n, 15) dU/dq_e [N, N m]; stiffness: (n, 15, 15) [SI]."""

    energy_J: float
    force: np.ndarray
    stiffness: np.ndarray


@dataclass(frozen=True)
class InertiaArrays:
    """Element inertia terms at a state (n elements, 15 local DOFs, SI).

    centrifugal_force: (n, 15) dT_0/dq_e; centrifugal_stiffness: (n, 15, 15) -d2T_0/dq_e2;
    mass: (n, 15, 15); gyroscopic: (n, 15, 15), skew-symmetric.
    """

    centrifugal_force: np.ndarray
    centrifugal_stiffness: np.ndarray
    mass: np.ndarray
    gyroscopic: np.ndarray


def point_properties(mesh: BladeMesh) -> energy.PointProperties:
    """Element means repeated at their Gauss points; point data flattened to (n g,)."""
    g = mesh.gauss_x_m.shape[1]

    def each(values):
        return np.repeat(values, g)

    return energy.PointProperties(
        x_m=mesh.gauss_x_m.ravel(), weight_m=mesh.gauss_weight_m.ravel(), twist_rad=mesh.twist_rad.ravel(),
        mass_kg_per_m=each(mesh.mass_kg_per_m), cg_offset_m=mesh.cg_offset_m.ravel(), EA_N=each(mesh.EA_N),
        EI_flap_Nm2=each(mesh.EI_flap_Nm2), EI_lag_Nm2=each(mesh.EI_lag_Nm2), GJ_Nm2=each(mesh.GJ_Nm2),
        tc_offset_m=each(mesh.tc_offset_m), J_polar_kgm=each(mesh.I_polar_cg_kgm),
        J_flap_kgm=each(mesh.I_flap_kgm), J_lag_kgm=each(mesh.I_lag_kgm))


def gauss_fields(mesh: BladeMesh, q: np.ndarray) -> np.ndarray:
    """Field values z at every Gauss point, shape (n g, 10), from the global DOF vector q."""
    q_e = np.asarray(q)[mesh.element_dofs]
    return np.einsum("egfk,ek->egf", mesh.field_map, q_e).reshape(-1, mesh.field_map.shape[2])


def _to_elements(mesh: BladeMesh, rows: list[int], weights: np.ndarray, grad: np.ndarray, hess: np.ndarray):
    """sum_g w B^T grad and sum_g w B^T hess B for the field rows ``rows``."""
    n, g = mesh.gauss_x_m.shape
    b = mesh.field_map[:, :, rows, :]
    grad = (weights[:, None] * grad).reshape(n, g, len(rows))
    force = np.einsum("egfk,egf->ek", b, grad)
    hess = (weights[:, None, None] * hess).reshape(n, g, len(rows), len(rows))
    matrix = (np.swapaxes(b, 2, 3) @ hess @ b).sum(axis=1)   # sum_g B^T H B, batched matmul
    return force, matrix


def strain_arrays(mesh: BladeMesh, q: np.ndarray, props: energy.PointProperties) -> StrainArrays:
    """Strain energy, element internal forces dU/dq_e and tangent stiffness at state q."""
    z = gauss_fields(mesh, q)[:, STRAIN_FIELDS]
    density = energy.strain_energy_density(*Jet.variables(z), props)
    force, stiffness = _to_elements(mesh, STRAIN_FIELDS, props.weight_m, density.grad, density.hess)
    return StrainArrays(float(np.dot(props.weight_m, density.value)), force, stiffness)


def inertia_arrays(mesh: BladeMesh, q: np.ndarray, props: energy.PointProperties,
                   omega_rad_s: float, precone_rad: float) -> InertiaArrays:
    """Centrifugal force and tangent, mass and gyroscopic matrices at state q (zero velocity)."""
    z = gauss_fields(mesh, q)[:, KINEMATIC_FIELDS]
    count = len(KINEMATIC_FIELDS)
    variables = Jet.variables(np.hstack([z, np.zeros_like(z)]))
    density = energy.kinetic_energy_density(*variables, props, omega_rad_s, precone_rad)
    position, rate = slice(0, count), slice(count, 2 * count)
    hess = density.hess
    f_cf, k_cf = _to_elements(mesh, KINEMATIC_FIELDS, props.weight_m, density.grad[:, position], -hess[:, position, position])
    _, mass = _to_elements(mesh, KINEMATIC_FIELDS, props.weight_m, density.grad[:, rate], hess[:, rate, rate])
    mixed = hess[:, rate, position]
    _, gyro = _to_elements(mesh, KINEMATIC_FIELDS, props.weight_m, density.grad[:, rate],
                           mixed - np.swapaxes(mixed, 1, 2))
    return InertiaArrays(f_cf, k_cf, mass, gyro)


def centrifugal_arrays(mesh: BladeMesh, q: np.ndarray, props: energy.PointProperties,
                       omega_rad_s: float, precone_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """(f_cf, K_cf) per element at state q: the T_0 part alone, with jets in the positions only (cheaper)."""
    z = gauss_fields(mesh, q)[:, KINEMATIC_FIELDS]
    density = energy.centrifugal_potential_density(*Jet.variables(z), props, omega_rad_s, precone_rad)
    return _to_elements(mesh, KINEMATIC_FIELDS, props.weight_m, density.grad, -density.hess)


def point_field_matrix(mesh: BladeMesh, fields: list[int]) -> scipy.sparse.csr_matrix:
    """(P k, N) sparse matrix taking q to the k ``fields`` at every Gauss point, point-major
    (row p k + j is field j at point p, points in ``point_properties`` order); 15 entries a row."""
    n, g = mesh.gauss_x_m.shape
    out = np.zeros((n, g, len(fields), mesh.dof_count))
    for e in range(n):
        out[e][:, :, mesh.element_dofs[e]] = mesh.field_map[e][:, fields, :]
    return scipy.sparse.csr_matrix(out.reshape(n * g * len(fields), mesh.dof_count))


def kinetic_energy(mesh: BladeMesh, q: np.ndarray, q_dot: np.ndarray, props: energy.PointProperties,
                   omega_rad_s: float, precone_rad: float) -> float:
    """Total kinetic energy T(q, q.) [J] (used by the tests and by modal energy checks)."""
    z = gauss_fields(mesh, q)[:, KINEMATIC_FIELDS]
    z_t = gauss_fields(mesh, q_dot)[:, KINEMATIC_FIELDS]
    density = energy.kinetic_energy_density(*Jet.variables(np.hstack([z, z_t])), props, omega_rad_s, precone_rad)
    return float(np.dot(props.weight_m, density.value))
