"""Flexible beams as chains of Exudyn geometrically exact beam elements.

This is the only place that turns sectional properties into Exudyn beam items. The element is
``ObjectBeamGeometricallyExact`` on Euler-parameter rigid-body nodes (``NodeRigidBodyEP``); the
choice and its limits are recorded in ``docs/exudyn_beam_element.md``.

Frames and signs follow ``docs/conventions.md``: the element's local x is the beam axis, local y
points to the section's leading edge (stiff, chordwise principal axis), local z is the flap
(flexible) direction. Exudyn reports section resultants ``ForceLocal`` = (N, Q_y, Q_z) and
``TorqueLocal`` = (T_x, T_y, T_z) = stiffness x curvature; a tip-up (+z) curvature is a rotation
about -y, so the flap bending moment is M_flap = -T_y, the chord bending moment M_chord = +T_z and
the torsion moment M_torsion = +T_x.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import exudyn as exu
import exudyn.itemInterface as eii
from exudyn.rigidBodyUtilities import EulerParameters2RotationMatrix, RotationMatrix2EulerParameters

from rotor_exudyn.analysis.sectional_loads import SectionalLoads
from rotor_exudyn.conventions import rotation_about_x
from rotor_exudyn.inputs import Section, SectionTable

# Shear stiffness used when a property table gives none: a solid section's k G A with
# G = E / (2 (1 + nu)), nu = 0.3 and k = 5/6, i.e. k G A = EA * 5 / (12 * 1.3). The blade tables
# describe Euler-Bernoulli beams, so any shear stiffness this large leaves bending unchanged to
# well under 0.1 % (the shear term is (EI / kGA) / L^2 of the bending deflection).
DEFAULT_SHEAR_TO_AXIAL_RATIO = 5.0 / (12.0 * 1.3)


@dataclass(frozen=True)
class BeamGeometry:
    """Reference (undeformed) layout of a beam of n elements.

    Fields
    ------
    node_positions_m : (n+1, 3) node positions on the elastic axis, model (global) frame [m]
    node_rotations : (n+1, 3, 3) reference section frames; columns are the section's x (axis),
        y (leading edge) and z (flap) unit vectors in global components [-]
    element_sections : n element-averaged sections (SI)
    shear_stiffness_N : (n, 2) shear stiffnesses k G A along section y and z [N]
    """

    node_positions_m: np.ndarray
    node_rotations: np.ndarray
    element_sections: tuple[Section, ...]
    shear_stiffness_N: np.ndarray

    @property
    def element_count(self) -> int:
        return len(self.element_sections)

    @property
    def element_lengths_m(self) -> np.ndarray:
        return np.linalg.norm(np.diff(self.node_positions_m, axis=0), axis=1)


@dataclass(frozen=True)
class BeamHandles:
    """Exudyn indices of one beam's items (node 0 is the root)."""

    nodes: tuple[int, ...]
    elements: tuple[int, ...]
    geometry: BeamGeometry


@dataclass(frozen=True)
class NodeFrames:
    """Current node positions (n+1, 3) [m] and section frames (n+1, 3, 3) in global components."""

    positions_m: np.ndarray
    rotations: np.ndarray


def straight_beam_geometry(
    sections: SectionTable,
    elements: int,
    origin_m=(0.0, 0.0, 0.0),
    shear_stiffness_N: tuple[float, float] | None = None,
) -> BeamGeometry:
    """Equal elements along global +x from the first to the last station of ``sections``.

    Node i sits at radius r_i = r_0 + i (r_last - r_0) / n, displaced by ``origin_m`` minus the
    first radius so that the beam root is at ``origin_m``. Each node's section frame is pitched by
    the table's built-in twist at that radius (a stress-free reference rotation in Exudyn); each
    element takes the exact span average of the piecewise-linear properties.

    shear_stiffness_N : (k G A_y, k G A_z) for every element, or None for the solid-section default
        ``DEFAULT_SHEAR_TO_AXIAL_RATIO * EA``.
    """
    if elements < 1:
        raise ValueError(f"a beam needs at least one element, got {elements}")
    radii = np.linspace(sections.r_m[0], sections.r_m[-1], elements + 1)
    origin = np.asarray(origin_m, dtype=float)
    positions = origin + np.column_stack([radii - radii[0], np.zeros_like(radii), np.zeros_like(radii)])
    rotations = np.array([rotation_about_x(sections.at(r).twist_rad) for r in radii])
    element_sections = tuple(sections.average(a, b) for a, b in zip(radii[:-1], radii[1:]))
    return BeamGeometry(positions, rotations, element_sections, _shear_stiffness(element_sections, shear_stiffness_N))


def uniform_beam_geometry(
    length_m: float, section: Section, elements: int, shear_stiffness_N: tuple[float, float] | None = None
) -> BeamGeometry:
    """A prismatic beam of ``elements`` equal elements from the origin along global +x.

    The section's ``twist_rad`` pitches every node frame (a uniformly pitched, untwisted beam, as
    in the Princeton test).
    """
    if elements < 1:
        raise ValueError(f"a beam needs at least one element, got {elements}")
    if length_m <= 0.0:
        raise ValueError(f"beam length must be positive, got {length_m} m")
    x = np.linspace(0.0, length_m, elements + 1)
    positions = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    rotations = np.repeat(rotation_about_x(section.twist_rad)[None, :, :], elements + 1, axis=0)
    element_sections = (section,) * elements
    return BeamGeometry(positions, rotations, element_sections, _shear_stiffness(element_sections, shear_stiffness_N))


def _shear_stiffness(element_sections, shear_stiffness_N) -> np.ndarray:
    if shear_stiffness_N is None:
        return np.array([[DEFAULT_SHEAR_TO_AXIAL_RATIO * s.EA_N] * 2 for s in element_sections])
    ky, kz = (float(k) for k in shear_stiffness_N)
    if ky <= 0.0 or kz <= 0.0:
        raise ValueError(f"shear stiffnesses must be positive, got {shear_stiffness_N}")
    return np.tile([ky, kz], (len(element_sections), 1))


def exudyn_section(section: Section, shear_stiffness_N, offset_masses: bool = False) -> exu.BeamSection:
    """Exudyn's section data: diagonal 6x6 stiffness (EA, kGA_y, kGA_z, GJ, EI_flap, EI_lag).

    Bending about section y (flap, deflection along z) uses EI_flap; bending about section z
    (chordwise, deflection along y) uses EI_lag. With ``offset_masses`` False the inertia per unit
    length is the section's own (diag(I_polar, I_flap, I_lag) about the elastic axis) and a c.g.
    offset is refused; with True the section carries no mass: the mass sits in offset rigid bodies
    on the nodes (``add_offset_masses``).
    """
    if section.tc_offset_m != 0.0 or (section.cg_offset_m != 0.0 and not offset_masses):
        # Exudyn's section has no offsets; silently dropping them would give wrong coupling.
        raise ValueError(
            f"section at r = {section.r_m:.4f} m has a c.g. offset {section.cg_offset_m} m or a tension-centre "
            f"offset {section.tc_offset_m} m: the beam section does not represent offsets (use offset_masses=True "
            "for c.g. offsets; see docs/exudyn_beam_element.md)"
        )
    beam_section = exu.BeamSection()
    ky, kz = shear_stiffness_N
    beam_section.stiffnessMatrix = np.diag(
        [section.EA_N, ky, kz, section.GJ_Nm2, section.EI_flap_Nm2, section.EI_lag_Nm2]
    )
    if not offset_masses:
        beam_section.massPerLength = section.mass_kg_per_m
        beam_section.inertia = np.diag([section.I_polar_kgm, section.I_flap_kgm, section.I_lag_kgm])
    return beam_section


def rigid_rotation_velocities(position_m, rotation, omega_rad_s: float) -> list[float]:
    """Initial node velocities (3 translational + 4 Euler-parameter rates) of a rigid rotation
    at ``omega_rad_s`` about the global z axis through the origin."""
    velocity = omega_rad_s * np.array([-position_m[1], position_m[0], 0.0])
    p = np.asarray(RotationMatrix2EulerParameters(rotation))
    # dp/dt = 1/2 (0, omega) * p, quaternion product with the global angular velocity on the left.
    w = np.array([0.0, 0.0, omega_rad_s])
    p_dot = 0.5 * np.concatenate([[-w @ p[1:]], p[0] * w + np.cross(w, p[1:])])
    return list(velocity) + list(p_dot)


def add_beam(
    mbs, geometry: BeamGeometry, offset_masses: bool = False, omega_rad_s: float = 0.0, initial_displacement_m=None
) -> BeamHandles:
    """Create the nodes and elements of ``geometry`` in ``mbs`` and return their indices.

    ``omega_rad_s`` gives the nodes the initial velocity of a rigid rotation about global z;
    ``initial_displacement_m`` (n+1, 3) starts them displaced (e.g. the centrifugal stretch).
    """
    displacement = np.zeros_like(geometry.node_positions_m) if initial_displacement_m is None else np.asarray(initial_displacement_m)
    nodes = tuple(
        mbs.AddNode(
            eii.NodeRigidBodyEP(
                referenceCoordinates=list(position) + list(RotationMatrix2EulerParameters(rotation)),
                initialCoordinates=list(u) + [0.0] * 4,
                initialVelocities=rigid_rotation_velocities(position + u, rotation, omega_rad_s),
            )
        )
        for position, rotation, u in zip(geometry.node_positions_m, geometry.node_rotations, displacement)
    )
    elements = tuple(
        mbs.AddObject(
            eii.ObjectBeamGeometricallyExact(
                nodeNumbers=[nodes[i], nodes[i + 1]],
                length=float(length),
                sectionData=exudyn_section(section, geometry.shear_stiffness_N[i], offset_masses),
            )
        )
        for i, (section, length) in enumerate(zip(geometry.element_sections, geometry.element_lengths_m))
    )
    beam = BeamHandles(nodes, elements, geometry)
    if offset_masses:
        add_offset_masses(mbs, beam)
    return beam


@dataclass(frozen=True)
class LumpedSectionMass:
    """Mass lumped at one node from half of each adjacent element (SI, node section frame)."""

    mass_kg: float
    cg_offset_m: float           # along the node's section y (towards the leading edge)
    inertia_kgm2: np.ndarray     # (3,) Jxx, Jyy, Jzz about the node (on the elastic axis)


def lumped_section_masses(geometry: BeamGeometry) -> tuple[LumpedSectionMass, ...]:
    """Half of each element's mass, static moment and rotary inertia to each of its two nodes.

    Exudyn's rigid-body inertia is about the body's reference point, the node on the elastic axis.
    The table's I_polar is about the elastic axis (it includes m e^2); I_flap and I_lag are about
    the c.g. (docs/input_files.md), so the offset e along y adds m e^2 to the z inertia only
    (J_zz = I_lag + m e^2, J_yy = I_flap) and no products of inertia. The missing m e^2 made the
    offset blade's torsion 16.5 % low against the FEM (found by tests/test_multibody_frequencies.py).
    """
    n = geometry.element_count
    mass = np.zeros(n + 1)
    moment = np.zeros(n + 1)
    inertia = np.zeros((n + 1, 3))
    for i, (section, length) in enumerate(zip(geometry.element_sections, geometry.element_lengths_m)):
        half = 0.5 * length
        for node in (i, i + 1):
            mass[node] += section.mass_kg_per_m * half
            moment[node] += section.mass_kg_per_m * section.cg_offset_m * half
            offset_inertia = section.mass_kg_per_m * section.cg_offset_m**2
            inertia[node] += half * np.array([section.I_polar_kgm, section.I_flap_kgm, section.I_lag_kgm + offset_inertia])
    return tuple(LumpedSectionMass(m, s / m, j) for m, s, j in zip(mass, moment, inertia))


def add_offset_masses(mbs, beam: BeamHandles) -> tuple[int, ...]:
    """Rigid bodies sharing the beam nodes that carry the lumped section masses at their c.g."""
    bodies = []
    for node, lumped in zip(beam.nodes, lumped_section_masses(beam.geometry)):
        # Exudyn needs a positive-definite rigid-body inertia; a negligible floor keeps a node with
        # zero tabulated rotary inertia regular without changing any mode of interest.
        floor = 1e-9 * max(lumped.mass_kg, 1e-6)
        inertia = np.maximum(lumped.inertia_kgm2, floor)
        bodies.append(
            mbs.AddObject(
                eii.ObjectRigidBody(
                    nodeNumber=node,
                    mass=lumped.mass_kg,
                    inertia=list(inertia) + [0.0, 0.0, 0.0],
                    centerOfMass=[0.0, lumped.cg_offset_m, 0.0],
                )
            )
        )
    return tuple(bodies)


def clamp_node_to_ground(mbs, node: int) -> int:
    """Fix all six degrees of freedom of ``node`` in its reference pose; returns the joint index."""
    reference = mbs.GetNodeParameter(node, "referenceCoordinates")
    ground = mbs.AddObject(eii.ObjectGround(referencePosition=list(reference[:3])))
    # The joint frame on ground is the node's reference section frame, so a pitched or twisted
    # root is clamped in its pitched pose.
    pose = exu.HT(rotation=EulerParameters2RotationMatrix(reference[3:]), translation=[0.0, 0.0, 0.0])
    ground_marker = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localHT=pose))
    node_marker = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=node))
    return mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[ground_marker, node_marker], constrainedAxes=[1, 1, 1, 1, 1, 1]))


def read_sectional_loads(mbs, beam: BeamHandles) -> SectionalLoads:
    """Section resultants at the element mid-points in the current state (constant along each
    element: Exudyn's geometrically exact element has constant strains; the mid-point is where
    they are second-order accurate)."""
    force = np.array(
        [mbs.GetObjectOutputBody(e, exu.OutputVariableType.ForceLocal, localPosition=[0.0, 0.0, 0.0]) for e in beam.elements]
    )
    torque = np.array(
        [mbs.GetObjectOutputBody(e, exu.OutputVariableType.TorqueLocal, localPosition=[0.0, 0.0, 0.0]) for e in beam.elements]
    )
    positions = beam.geometry.node_positions_m
    mid_radius = np.linalg.norm(0.5 * (positions[:-1, :2] + positions[1:, :2]), axis=1)
    return SectionalLoads(
        radius_m=mid_radius,
        axial_N=force[:, 0],
        shear_lag_N=force[:, 1],
        shear_flap_N=force[:, 2],
        torsion_Nm=torque[:, 0],
        flap_moment_Nm=-torque[:, 1],
        chord_moment_Nm=torque[:, 2],
    )


def read_node_frames(mbs, beam: BeamHandles) -> NodeFrames:
    """Current positions and section frames of the beam nodes."""
    positions = np.array([mbs.GetNodeOutput(n, exu.OutputVariableType.Position) for n in beam.nodes])
    rotations = np.array(
        [np.asarray(mbs.GetNodeOutput(n, exu.OutputVariableType.RotationMatrix)).reshape(3, 3) for n in beam.nodes]
    )
    return NodeFrames(positions, rotations)
