"""Blade-root conditions of the classical FEM: hingeless or articulated, root springs and dampers.

Hingeless: u = v = v' = w = w' = 0 at the beam root (clamped).
Articulated (coincident flap and lag hinges at the beam root, r = ``hinge_offset_m``, which must be
the first station of the property table): u = v = w = 0 at the hinge; the slopes w'(e) (flap angle
beta = w'(e)) and v'(e) (lag angle zeta = -v'(e), docs/conventions.md) are free, restrained by the
linear elastomeric-bearing springs and dampers of ``[root]``:

    U_root = 1/2 K_beta w'(e)^2 + 1/2 K_zeta v'(e)^2,     M_damp = -C_beta w.'(e), -C_zeta v.'(e).

Pitch (both root types): the pitch rotation phi(root) is restrained by the equivalent root torsion
spring of pitch link and controls, K_c = ``control_stiffness_Nm_per_rad`` (UH-60A 1090 ft lb/deg,
seed paper Table 2), whose base is the control input theta_c, plus the pitch-bearing elastomer
K_b (neutral at zero pitch):

    U_pitch = 1/2 K_c (phi_root - theta_c)^2 + 1/2 K_b phi_root^2,
    C_pitch = C_b + c_link a^2   (pitch-link damper c_link on the horn arm a).

"Collective" is therefore the control angle at the spring base; the root pitch is
theta_c - (spring deflection). Without a control spring (K_c = 0) the controls are rigid and
phi_root = theta_c is prescribed (a pitch-bearing spring is then inactive).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotor_exudyn.fem.mesh import BladeMesh
from rotor_exudyn.inputs import RootHardware
from rotor_exudyn.swashplate.geometry import pitch_link_geometry

ROOT_TYPES = ("hingeless", "articulated")


@dataclass(frozen=True, eq=False)
class RootConditions:
    """Root constraints and root hardware of the FEM blade (SI).

    Fields
    ------
    kind : "hingeless" or "articulated"
    fixed_dofs : (k,) DOFs held at zero (u, v, w and, if hingeless, v', w' at the root node)
    pitch_dof : global DOF of phi at the root node
    pitch_prescribed : True when no torsion spring is given: phi_root = theta_c (rigid controls)
    control_stiffness_Nm_per_rad : K_c, spring with base at the control angle
    spring_dofs, spring_Nm_per_rad : (j,) root springs (w'_root, v'_root, phi_root) and their rates
    damper_dofs, damper_Nms_per_rad : (j,) root dampers on the same DOFs
    pitch_horn_arm_m : signed horn arm a (+ leading edge), 0 when not given
    link_vertical_share : cos of the pitch link's lean (``swashplate.geometry``): the link's
        tension is its vertical pull K_c (phi - theta_c) / a divided by this (1 without a link)
    """

    kind: str
    fixed_dofs: np.ndarray
    pitch_dof: int
    pitch_prescribed: bool
    control_stiffness_Nm_per_rad: float
    spring_dofs: np.ndarray
    spring_Nm_per_rad: np.ndarray
    damper_dofs: np.ndarray
    damper_Nms_per_rad: np.ndarray
    pitch_horn_arm_m: float
    link_vertical_share: float = 1.0

    def stiffness_matrix(self, dof_count: int) -> np.ndarray:
        """K_root (N, N): the diagonal root springs."""
        k = np.zeros((dof_count, dof_count))
        np.add.at(k, (self.spring_dofs, self.spring_dofs), self.spring_Nm_per_rad)
        return k

    def damping_matrix(self, dof_count: int) -> np.ndarray:
        """C_root (N, N): the diagonal root dampers."""
        c = np.zeros((dof_count, dof_count))
        np.add.at(c, (self.damper_dofs, self.damper_dofs), self.damper_Nms_per_rad)
        return c

    def control_load(self, dof_count: int, control_rad: float) -> np.ndarray:
        """Generalised force K_c theta_c on phi_root: the spring base set to the control angle."""
        f = np.zeros(dof_count)
        f[self.pitch_dof] = self.control_stiffness_Nm_per_rad * control_rad
        return f


def root_conditions(mesh: BladeMesh, kind: str, hardware: RootHardware) -> RootConditions:
    """Root constraints for ``kind`` with the springs and dampers of ``hardware`` (see module doc)."""
    if kind not in ROOT_TYPES:
        raise ValueError(f"root type must be one of {ROOT_TYPES}, got {kind!r}")
    names = ("u", "v", "w") if kind == "articulated" else ("u", "v", "v_slope", "w", "w_slope")
    fixed = [mesh.node_dof(0, name) for name in names]
    pitch = mesh.node_dof(0, "phi")
    torsion_spring = hardware.control_stiffness_Nm_per_rad + hardware.pitch_bearing_spring_Nm_per_rad
    springs, dampers = [], []
    if kind == "articulated":
        springs += [(mesh.node_dof(0, "w_slope"), hardware.flap_spring_Nm_per_rad),
                    (mesh.node_dof(0, "v_slope"), hardware.lag_spring_Nm_per_rad)]
        dampers += [(mesh.node_dof(0, "w_slope"), hardware.flap_damper_Nms_per_rad),
                    (mesh.node_dof(0, "v_slope"), hardware.lag_damper_Nms_per_rad)]
    springs.append((pitch, torsion_spring))
    link_damping = hardware.pitch_link_damper_Ns_per_m * hardware.pitch_horn_arm_m ** 2
    dampers.append((pitch, hardware.pitch_bearing_damper_Nms_per_rad + link_damping))
    # Without a control spring the controls are rigid: phi_root = theta_c, whatever the bearing.
    prescribed = hardware.control_stiffness_Nm_per_rad == 0.0
    if prescribed:
        fixed.append(pitch)
    springs = [(d, k) for d, k in springs if k > 0.0]
    dampers = [(d, c) for d, c in dampers if c > 0.0]
    return RootConditions(
        kind=kind, fixed_dofs=np.array(fixed, dtype=int), pitch_dof=pitch, pitch_prescribed=prescribed,
        control_stiffness_Nm_per_rad=hardware.control_stiffness_Nm_per_rad,
        spring_dofs=np.array([d for d, _ in springs], dtype=int), spring_Nm_per_rad=np.array([k for _, k in springs]),
        damper_dofs=np.array([d for d, _ in dampers], dtype=int), damper_Nms_per_rad=np.array([c for _, c in dampers]),
        pitch_horn_arm_m=hardware.pitch_horn_arm_m, link_vertical_share=_link_vertical_share(mesh, hardware))


def _link_vertical_share(mesh: BladeMesh, hardware: RootHardware) -> float:
    if not hardware.states_pitch_link:
        return 1.0
    return pitch_link_geometry(hardware, float(mesh.node_x_m[0])).vertical_share
