"""The classical FEM blade model: mesh + root + operating data, and its state-dependent arrays.

``build_model(case)`` is the only entry from the input layer. Everything downstream (steady state,
modes, modal reduction, time integration, sectional loads) takes a :class:`FemModel`; variants (a
different rotor speed for the fan plot, another mesh) are made with ``dataclasses.replace`` or
``build_model(case, elements=...)``.

Equations of motion (N global DOFs q, docs/fem_formulation.md):

    M q.. + (C + G(q)) q. + f_U(q) - f_cf(q) + K_root q = K_c theta_c e_pitch + f_ext(t)

with f_U = dU/dq (strain energy), f_cf = dT_0/dq (centrifugal), M the mass matrix (taken at the
steady state), G the gyroscopic (Coriolis) matrix, C and K_root the root dampers and springs.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from rotor_exudyn.fem import element, energy
from rotor_exudyn.fem.assembly import assemble_matrix, assemble_vector
from rotor_exudyn.fem.energy import PointProperties
from rotor_exudyn.fem.mesh import FIELDS, BladeMesh, build_mesh
from rotor_exudyn.fem.root import RootConditions, root_conditions
from rotor_exudyn.inputs import RotorCase


@dataclass(frozen=True, eq=False)
class FemModel:
    """A discretised blade ready for analysis (SI).

    Fields
    ------
    name : case name
    mesh : BladeMesh
    root : RootConditions
    omega_rad_s : rotor speed Omega [rad/s]
    precone_rad : precone beta_p [rad]
    radius_m : rotor radius R [m]
    points : PointProperties, the Gauss-point data of ``mesh`` (cached)
    """

    name: str
    mesh: BladeMesh
    root: RootConditions
    omega_rad_s: float
    precone_rad: float
    radius_m: float
    points: PointProperties

    @property
    def dof_count(self) -> int:
        return self.mesh.dof_count

    def free_dofs(self) -> np.ndarray:
        """DOFs not constrained at the root, ascending."""
        mask = np.ones(self.dof_count, dtype=bool)
        mask[self.root.fixed_dofs] = False
        return np.flatnonzero(mask)

    def prescribed_values(self, collective_rad: float) -> np.ndarray:
        """Full vector with the prescribed values of the fixed DOFs (phi_root = theta_c if rigid controls)."""
        q = np.zeros(self.dof_count)
        if self.root.pitch_prescribed:
            q[self.root.pitch_dof] = collective_rad
        return q

    @cached_property
    def point_map(self) -> tuple:
        """(B, B^T), B (P 10, N) sparse: q to all ten fields (``mesh.FIELDS``) at the Gauss points."""
        matrix = element.point_field_matrix(self.mesh, list(range(len(FIELDS))))
        return matrix, matrix.T.tocsr()

    @cached_property
    def repeated_points(self) -> dict[int, PointProperties]:
        """The Gauss-point data with every point repeated n times, n = 6 and 7 (one copy per
        perturbed field of the complex-step tangents, ``restoring_tangents``)."""
        names = [field.name for field in dataclasses.fields(PointProperties)]
        return {n: PointProperties(**{name: np.repeat(getattr(self.points, name), n) for name in names})
                for n in (len(element.KINEMATIC_FIELDS), len(element.STRAIN_FIELDS))}

    @cached_property
    def root_stiffness(self) -> np.ndarray:
        """K_root (N, N)."""
        return self.root.stiffness_matrix(self.dof_count)

    def rigid_pitch(self, collective_rad: float) -> np.ndarray:
        """The undeformed blade set to the control angle: phi = theta_c at every torsion DOF."""
        q = np.zeros(self.dof_count)
        q[self.mesh.field_dofs().torsion] = collective_rad
        return q


@dataclass(frozen=True)
class StateArrays:
    """Global forces and matrices at one state q (zero velocity), all (N,) or (N, N), SI.

    restoring : f_U - f_cf + K_root q (without the control load)
    tangent : d(restoring)/dq = K_U + K_cf + K_root (symmetric)
    mass, gyroscopic : M (symmetric), G (skew-symmetric) at q
    strain_energy_J : U(q)
    """

    restoring: np.ndarray
    tangent: np.ndarray
    mass: np.ndarray
    gyroscopic: np.ndarray
    strain_energy_J: float


def build_model(case: RotorCase, elements: int | None = None) -> FemModel:
    """FEM model of the blade of ``case`` (docs/input_files.md), optionally with another element count.

    Raises
    ------
    ValueError
        For an articulated rotor whose hinge is not at the beam root (first table station), or when
        a section has no torsional inertia (the torsion DOFs would have no mass).
    """
    rotor = case.rotor
    sections = case.blade.sections
    if rotor.root == "articulated" and abs(rotor.hinge_offset_m - sections.r_m[0]) > 1e-9 * max(1.0, rotor.radius_m):
        raise ValueError(f"{case.source}: articulated root: the FEM puts the coincident flap/lag hinge at the beam root; "
                         f"hinge_offset_m = {rotor.hinge_offset_m!r} m must equal the first station r_m = {sections.r_m[0]!r} m")
    mesh = build_mesh(sections, elements or case.blade.elements, case.tip)
    torsional_inertia = mesh.I_polar_cg_kgm + mesh.mass_kg_per_m * (mesh.cg_offset_m ** 2).min(axis=1)
    if np.any(torsional_inertia <= 0.0):
        raise ValueError(f"{sections.source}: the classical FEM needs a torsional inertia: give I_polar_kgm "
                         f"(or I_flap_kgm + I_lag_kgm) > 0 along the blade")
    return FemModel(name=rotor.name, mesh=mesh, root=root_conditions(mesh, rotor.root, case.root),
                    omega_rad_s=rotor.omega_rad_s, precone_rad=rotor.precone_rad, radius_m=rotor.radius_m,
                    points=element.point_properties(mesh))


def state_arrays(model: FemModel, q: np.ndarray) -> StateArrays:
    """Restoring force, tangent, mass and gyroscopic matrices at state q (zero velocity)."""
    mesh = model.mesh
    strain = element.strain_arrays(mesh, q, model.points)
    inertia = element.inertia_arrays(mesh, q, model.points, model.omega_rad_s, model.precone_rad)
    k_root = model.root.stiffness_matrix(mesh.dof_count)
    restoring = assemble_vector(mesh, strain.force - inertia.centrifugal_force) + k_root @ q
    tangent = assemble_matrix(mesh, strain.stiffness + inertia.centrifugal_stiffness) + k_root
    return StateArrays(restoring=restoring, tangent=tangent, mass=assemble_matrix(mesh, inertia.mass),
                       gyroscopic=assemble_matrix(mesh, inertia.gyroscopic), strain_energy_J=strain.energy_J)


def restoring_arrays(model: FemModel, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(restoring, tangent) of :class:`StateArrays` only, without the mass and gyroscopic matrices."""
    restoring, tangent, _ = restoring_and_strain_tangent(model, q)
    return restoring, tangent


def point_fields(model: FemModel, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
    """(P, 10, 2): all ten fields (``mesh.FIELDS``) of q and of q. at the Gauss points, in one
    product with the sparse point map."""
    forward, _ = model.point_map
    return (forward @ np.column_stack((q, q_dot))).reshape(model.points.x_m.size, -1, 2)


def restoring_force(model: FemModel, q: np.ndarray, q_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(restoring (N,), K_U(q) q. (N,)): the restoring force of :class:`StateArrays` and the rate
    of the strain-energy force along q., without any tangent matrix (residual evaluations): the
    closed-form gradients of strain energy and centrifugal potential at the Gauss points, both in
    the same field space, mapped with one sparse point map (two products in, two out)."""
    points = model.points
    _, adjoint = model.point_map
    fields = point_fields(model, q, q_dot)
    z, z_dot = fields[..., 0], fields[..., 1]
    strain, kinematic = element.STRAIN_FIELDS, element.KINEMATIC_FIELDS
    grad, rate = energy.strain_energy_gradient(z[:, strain], z_dot[:, strain], points)
    field_loads = np.zeros_like(fields)
    field_loads[:, strain, 0] = grad
    field_loads[:, kinematic, 0] -= energy.centrifugal_potential_gradient(z[:, kinematic], points, model.omega_rad_s, model.precone_rad)
    field_loads[:, strain, 1] = rate
    field_loads *= points.weight_m[:, None, None]
    restoring, strain_rate = (adjoint @ field_loads.reshape(-1, 2)).T
    return restoring + model.root_stiffness @ q, strain_rate


def restoring_and_strain_tangent(model: FemModel, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(restoring, tangent, K_U): as ``restoring_arrays``, and the strain-energy tangent K_U(q)
    alone (what strain-rate damping scales: K_U(q) q. is the rate of the strain-energy force).
    From the second-order jets: the reference for ``restoring_tangents``."""
    mesh = model.mesh
    strain = element.strain_arrays(mesh, q, model.points)
    f_cf, k_cf = element.centrifugal_arrays(mesh, q, model.points, model.omega_rad_s, model.precone_rad)
    k_strain = assemble_matrix(mesh, strain.stiffness)
    return (assemble_vector(mesh, strain.force - f_cf) + model.root_stiffness @ q,
            k_strain + assemble_matrix(mesh, k_cf) + model.root_stiffness, k_strain)


# Complex step: d f / d z_k = Im f(z + i h e_k) / h, exact to round-off for any h this small.
COMPLEX_STEP = 1e-30


def restoring_tangents(model: FemModel, q: np.ndarray, q_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(K_t, K_U, R) (N, N) at (q, q.): the restoring tangent d(restoring)/dq, the strain-energy
    tangent K_U(q), and R = d(K_U(q) q.)/dq, the tangent of the strain-rate force.

    The closed-form point gradients of ``restoring_force`` are differentiated by complex step,
    every field of every Gauss point at once (7 strain and 6 kinematic fields a point), and
    summed into element matrices B^T (w H) B. Equal to the jets' ``restoring_and_strain_tangent``
    to round-off, and cheaper.
    """
    mesh, points = model.mesh, model.points
    n, g = mesh.gauss_x_m.shape
    fields = point_fields(model, q, q_dot)
    z, z_dot = fields[..., 0], fields[..., 1]
    strain, kinematic = element.STRAIN_FIELDS, element.KINEMATIC_FIELDS
    rate_at = np.repeat(z_dot[:, strain], len(strain), axis=0)
    d_gradient, d_rate = _complex_step(lambda zc, p: energy.strain_energy_gradient(zc, rate_at, p),
                                       z[:, strain], model.repeated_points[len(strain)])
    d_centrifugal, = _complex_step(lambda zc, p: (energy.centrifugal_potential_gradient(zc, p, model.omega_rad_s,
                                                                                          model.precone_rad),),
                                   z[:, kinematic], model.repeated_points[len(kinematic)])
    weight = points.weight_m[:, None, None]
    b_strain, b_kinematic = mesh.field_map[:, :, strain, :], mesh.field_map[:, :, kinematic, :]
    blocks = np.stack([weight * d_gradient, weight * d_rate]).reshape(2, n, g, len(strain), len(strain))
    k_strain, k_rate = (np.swapaxes(b_strain, 2, 3) @ blocks @ b_strain).sum(axis=2)
    k_centrifugal = (np.swapaxes(b_kinematic, 2, 3) @ (weight * d_centrifugal).reshape(n, g, len(kinematic), len(kinematic)) @ b_kinematic).sum(axis=1)
    k_strain, k_rate, k_centrifugal = assemble_matrix(mesh, np.stack([k_strain, k_rate, k_centrifugal]))
    return k_strain - k_centrifugal + model.root_stiffness, k_strain, k_rate


def _complex_step(function, z: np.ndarray, repeated: PointProperties) -> list[np.ndarray]:
    """[d out_j / d z_k as (P, j, k)] for each output (P, m) of ``function(z, points)``."""
    count, width = z.shape
    perturbed = np.repeat(z, width, axis=0).astype(complex)
    perturbed += 1j * COMPLEX_STEP * np.tile(np.eye(width), (count, 1))
    return [out.imag.reshape(count, width, -1).transpose(0, 2, 1) / COMPLEX_STEP for out in function(perturbed, repeated)]


def damping_matrix(model: FemModel) -> np.ndarray:
    """C (N, N): root dampers (elastomeric bearings, pitch-link damper)."""
    return model.root.damping_matrix(model.dof_count)
