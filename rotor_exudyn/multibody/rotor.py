"""The multibody rotor in Exudyn: hub, blades, root hardware, loads and sensors.

Sketch of one blade (rotating hub frame R; x outboard, y towards the leading edge, z up)::

                 pitch horn (rigid, on the blade root node)
                  o  <- horn point, a ahead of the pitch axis, at r_h
                  |
                  |  pitch link: spring-damper k_pl = K_control / (a cos i)^2, leaning i
                  |
                  x  <- pitch-link base: rotates with the hub, vertical displacement prescribed
                     (z_b(psi) = z_0 + z_1c cos psi + z_1s sin psi, trimmed to the root pitch),
                     or set by the swashplate under it (``multibody.swashplate``)

    hub ====[e]=== beam (20 geometrically exact elements, last 3 along the swept tip) ===> tip
            ^ spherical joint: coincident flap, lag and pitch rotations at the hinge offset e,
              elastomeric bearing = rotational springs and dampers (pitch, flap, lag)
       lag damper: force of prescribed magnitude along the current line hub point -> blade at
       7.6 % span (an Exudyn spring-damper with zero stiffness and a prescribed ``force``)

The hub turns at a constant Omega about global z (a velocity-level constraint on its rotation
coordinate, no user function). Exudyn integrates the inertial-frame equations, so centrifugal,
Coriolis and propeller-moment effects are all exact. Loads whose values are tabulated in time
(pitch-link base displacement, damper force, airloads) are updated once per time step by
``rotor_exudyn.multibody.loads``; the airloads are body-fixed (follower) nodal loads in the
deformed section frames.

Chordwise c.g. offsets: the section mass is lumped into rigid bodies on the beam nodes with their
centre of mass at the offset (``beam.add_offset_masses``) whenever the table has an offset.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import exudyn as exu
import exudyn.itemInterface as eii
from exudyn.rigidBodyUtilities import RotationMatrix2EulerParameters

from rotor_exudyn.flight.damping import RigidHingeModes, rigid_hinge_modes
from rotor_exudyn.inputs import RotorCase
from rotor_exudyn.inputs.damping import DampingSpec
from rotor_exudyn.multibody.beam import BeamHandles, add_beam, rigid_rotation_velocities
from rotor_exudyn.multibody.blade import DEFAULT_SWEPT_ELEMENTS, blade_geometry, rotation_about_z
from rotor_exudyn.multibody.span_damping import SpanDamping, add_span_damping
from rotor_exudyn.multibody.structural_damping import StructuralDampers, add_structural_dampers
from rotor_exudyn.multibody.swashplate import SwashplateCoupling, SwashplateHandles, add_swashplate
from rotor_exudyn.swashplate.geometry import pitch_link_geometry

# Estimated geometry the sources do not give (docs/multibody_model.md).
HORN_BODY_MASS_KG = 1e-3             # the horn's mass is part of the blade-root table; this body only carries a marker
HUB_MASS_KG, HUB_INERTIA_KGM2 = 100.0, (20.0, 20.0, 40.0)  # the hub motion is fully prescribed


@dataclass(frozen=True)
class MultibodyOptions:
    """Modelling choices of the multibody rotor that are not properties of the rotor itself.

    Fields
    ------
    swept_elements : elements along the swept tip (of the case's total)
    damping : the damping the model adds (``inputs.damping.DampingSpec``, from the flight case):
        flap and lag ratios of the rigid hinge modes; stiffness-proportional structural damping
        of the beam, as the ratio it gives at ``structural_frequency_per_rev`` (zeta = beta omega
        / 2). Exudyn's geometrically exact beam ignores its section damping matrix, so the
        structural damping is provided by dampers between consecutive nodes
        (``multibody.structural_damping``): c = beta EI / L and beta GJ / L on the relative
        angular velocity, beta EA / L on the element chord's length rate.
    """

    swept_elements: int = DEFAULT_SWEPT_ELEMENTS
    damping: DampingSpec = DampingSpec()


@dataclass(frozen=True)
class BladeHandles:
    """Exudyn indices of one blade and its root hardware (None where absent)."""

    azimuth_offset_rad: float
    beam: BeamHandles
    root_joint: int
    bearing: int | None
    pitch_link: int | None
    base_node: int | None
    base_constraint: int | None
    lag_damper: int | None
    node_forces: tuple[int, ...]     # body-fixed airload forces, one per node
    node_torques: tuple[int, ...]    # body-fixed airload moments, one per node
    element_moment_sensors: tuple[int, ...]
    damper_moment_sensors: tuple[int, ...]   # torque of each element's structural damper (J0 frame)
    element_force_sensors: tuple[int, ...]
    root_rotation_sensor: int
    pitch_link_force_sensor: int | None
    root_frame_R: np.ndarray         # (3, 3) reference frame of the root node in the blade's rotating frame
    horn_arm_m: float                # signed horn arm (+ leading-edge link)
    horn_local_m: np.ndarray | None  # (3,) horn point in the root node's frame (None without pitch link)
    pitch_link_stiffness_N_per_m: float
    structural_dampers: StructuralDampers         # each element's bending-torsion and extension dampers
    bearing_damping: np.ndarray | None              # (6, 6) nominal bearing damping
    span_damping: SpanDamping | None                # distributed flap and lag damping (articulated roots)


@dataclass(frozen=True)
class RotorModel:
    """An assembled multibody rotor."""

    mbs: object
    case: RotorCase
    options: MultibodyOptions
    hub_node: int
    blades: tuple[BladeHandles, ...]
    flap_inertia_kgm2: float         # I_beta about the flap hinge, for damping ratios
    lag_inertia_kgm2: float
    hinge_modes: RigidHingeModes     # rigid flap and lag modes about the hinge
    swashplate: SwashplateHandles | None = None   # the plate carrying the pitch links, if any

    @property
    def hub_angle_coordinate(self) -> int:
        """Index of the hub's rotation angle about the shaft in the ODE2 vector."""
        return self.mbs.GetNodeODE2Index(self.hub_node) + 5

    @property
    def span_dampings(self) -> tuple[SpanDamping, ...]:
        return tuple(blade.span_damping for blade in self.blades if blade.span_damping is not None)

    def set_span_damping(self, lag_extra_ratio: float = 0.0) -> None:
        """The case's flap and lag ratios on every blade's span dampers, plus ``lag_extra_ratio``
        of lag damping (settling)."""
        damping = self.options.damping
        for span in self.span_dampings:
            span.set_ratios(damping.flap_ratio, damping.lag_ratio + lag_extra_ratio)


def build_rotor(case: RotorCase, options: MultibodyOptions = MultibodyOptions(), blades: int | None = None,
                swashplate: SwashplateCoupling | None = None) -> RotorModel:
    """Build and assemble the rotor of ``case`` (``blades`` overrides the case's blade count).

    With ``swashplate`` the pitch-link bases ride on the swashplate-servo subsystem
    (``multibody.swashplate``) instead of following prescribed heights.
    """
    mbs = exu.SystemContainer().AddSystem()
    omega = case.rotor.omega_rad_s
    hub_node, hub_body = _add_hub(mbs, omega)
    count = case.rotor.blades if blades is None else blades
    geometry = blade_geometry(case.blade.sections, case.blade.elements, case.tip, options.swept_elements)
    modes = _hinge_modes(case, geometry)
    i_flap = i_lag = modes.inertia_kgm2
    handles = tuple(
        _add_blade(mbs, case, options, hub_body, geometry, 2.0 * np.pi * k / count, modes, swashplate is not None)
        for k in range(count)
    )
    plate = None
    if swashplate is not None:
        if any(blade.base_node is None for blade in handles):
            raise ValueError(f"{case.source}: a swashplate needs pitch links (an articulated root with pitch_horn_arm_m "
                             "and control_stiffness_Nm_per_rad)")
        plate = add_swashplate(mbs, swashplate, [b.base_node for b in handles], [b.azimuth_offset_rad for b in handles])
    mbs.Assemble()
    for blade in handles:
        if blade.span_damping is not None:
            blade.span_damping.locate(mbs)
    return RotorModel(mbs, case, options, hub_node, handles, i_flap, i_lag, modes, plate)


def _add_hub(mbs, omega: float) -> tuple[int, int]:
    """A rigid hub on Tait-Bryan (xyz) angles, rotating about z at the constant rate ``omega``."""
    ground = mbs.AddObject(eii.ObjectGround())
    node = mbs.AddNode(eii.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6, initialVelocities=[0.0] * 5 + [omega]))
    body = mbs.AddObject(eii.ObjectRigidBody(nodeNumber=node, mass=HUB_MASS_KG, inertia=list(HUB_INERTIA_KGM2) + [0.0] * 3))
    ground_marker = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground))
    hub_marker = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body))
    mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[ground_marker, hub_marker], constrainedAxes=[1, 1, 1, 1, 1, 0]))
    ground_node = mbs.AddNode(eii.NodePointGround())
    speed = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=5))
    fixed = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[fixed, speed], offset=omega, velocityLevel=True))
    return node, body


def _hinge_modes(case: RotorCase, geometry) -> RigidHingeModes:
    """Rigid flap and lag modes about the hinge from the element masses at their mid-points."""
    mid = 0.5 * (geometry.node_positions_m[:-1] + geometry.node_positions_m[1:])
    mass = np.array([s.mass_kg_per_m for s in geometry.element_sections]) * geometry.element_lengths_m
    hinge = case.rotor.hinge_offset_m if case.rotor.root == "articulated" else 0.0
    return rigid_hinge_modes(np.linalg.norm(mid[:, :2], axis=1), mass, hinge, case.rotor.omega_rad_s,
                             case.root.flap_spring_Nm_per_rad, case.root.lag_spring_Nm_per_rad)


def _add_blade(mbs, case, options, hub_body, geometry_B, psi_k, modes: RigidHingeModes, on_plate: bool) -> BladeHandles:
    omega = case.rotor.omega_rad_s
    to_R = rotation_about_z(psi_k) @ precone_rotation(case.rotor.precone_rad)
    geometry = _transform(geometry_B, to_R)
    offsets = any(s.cg_offset_m != 0.0 for s in geometry.element_sections)
    beam = add_beam(mbs, geometry, offset_masses=offsets, omega_rad_s=omega, initial_displacement_m=centrifugal_stretch(geometry, omega))
    root_node = beam.nodes[0]
    root_frame_R = geometry.node_rotations[0]
    root_joint, bearing = _add_root(mbs, case, hub_body, beam, root_frame_R)
    pitch_link, base_node, base_constraint, arm, k_pl, horn_local = _add_pitch_link(mbs, case, hub_body, root_node, to_R, geometry_B, on_plate)
    lag_damper = _add_lag_damper(mbs, case, hub_body, beam, to_R)
    node_forces, node_torques = _add_node_loads(mbs, beam)
    moment_sensors = tuple(_element_sensor(mbs, e, exu.OutputVariableType.TorqueLocal) for e in beam.elements)
    force_sensors = tuple(_element_sensor(mbs, e, exu.OutputVariableType.ForceLocal) for e in beam.elements)
    root_sensor = mbs.AddSensor(
        eii.SensorNode(nodeNumber=root_node, outputVariableType=exu.OutputVariableType.RotationMatrix, storeInternal=True, writeToFile=False)
    )
    link_sensor = None if pitch_link is None else mbs.AddSensor(
        eii.SensorObject(objectNumber=pitch_link, outputVariableType=exu.OutputVariableType.Force, storeInternal=True, writeToFile=False)
    )
    structural = add_structural_dampers(mbs, beam, stiffness_damping_factor(case, options))
    # The bending-torsion damper of an element carries the viscous part of its section moment.
    damper_sensors = tuple(
        mbs.AddSensor(eii.SensorObject(objectNumber=d, outputVariableType=exu.OutputVariableType.TorqueLocal, storeInternal=True, writeToFile=False))
        for d in structural.rotational
    )
    bearing_damping = None if bearing is None else np.asarray(mbs.GetObjectParameter(bearing, "damping"))
    return BladeHandles(
        psi_k, beam, root_joint, bearing, pitch_link, base_node, base_constraint, lag_damper, node_forces, node_torques,
        moment_sensors, damper_sensors, force_sensors, root_sensor, link_sensor, root_frame_R, arm, horn_local, k_pl,
        structural, bearing_damping, _add_span_damping(mbs, case, options, beam, modes),
    )


def stiffness_damping_factor(case, options) -> float:
    """beta [s] of stiffness-proportional damping: zeta = beta omega / 2 at the reference frequency."""
    omega_ref = options.damping.structural_frequency_per_rev * case.rotor.omega_rad_s
    return 2.0 * options.damping.structural_ratio / omega_ref if omega_ref > 0.0 else 0.0


def centrifugal_stretch(geometry, omega: float) -> np.ndarray:
    """Axial node displacements (n+1, 3) of the blade under its own centrifugal tension [m].

    T_e = Omega^2 sum over the mass outboard of element e of m dL r, u(s) = int T / EA ds, along
    each element's axis. Starting the march from this state (instead of the unstretched blade)
    removes the start-up stretch whose Coriolis force excites the lightly damped lag mode.
    """
    positions = geometry.node_positions_m
    mid = 0.5 * (positions[:-1] + positions[1:])
    mass = np.array([s.mass_kg_per_m for s in geometry.element_sections]) * geometry.element_lengths_m
    pull = mass * omega**2 * np.linalg.norm(mid[:, :2], axis=1)
    tension = np.cumsum(pull[::-1])[::-1] - 0.5 * pull
    strain = tension / np.array([s.EA_N for s in geometry.element_sections])
    axis = np.diff(positions, axis=0) / geometry.element_lengths_m[:, None]
    steps = (strain * geometry.element_lengths_m)[:, None] * axis
    return np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])


def precone_rotation(precone_rad: float) -> np.ndarray:
    """Precone: a rotation about -y (tip up)."""
    c, s = np.cos(precone_rad), np.sin(precone_rad)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _transform(geometry, rotation):
    return replace(
        geometry,
        node_positions_m=geometry.node_positions_m @ rotation.T,
        node_rotations=np.einsum("ij,njk->nik", rotation, geometry.node_rotations),
    )


def _add_root(mbs, case, hub_body, beam, root_frame):
    """Clamp (hingeless) or spherical joint plus elastomeric bearing springs (articulated)."""
    position = beam.geometry.node_positions_m[0]
    pose = exu.HT(rotation=root_frame, translation=position)
    hub_marker = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=hub_body, localHT=pose))
    root_marker = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=beam.nodes[0]))
    if case.rotor.root == "hingeless":
        joint = mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[hub_marker, root_marker], constrainedAxes=[1] * 6))
        return joint, None
    root = case.root
    has_pitch_link = root.pitch_horn_arm_m != 0.0 and root.control_stiffness_Nm_per_rad > 0.0
    # Without a pitch link the control system is the equivalent root torsion spring (classical
    # representation); without either, pitch is locked.
    pitch_spring = root.pitch_bearing_spring_Nm_per_rad + (0.0 if has_pitch_link else root.control_stiffness_Nm_per_rad)
    lock_pitch = not has_pitch_link and pitch_spring == 0.0
    joint = mbs.AddObject(
        eii.ObjectJointGeneric(markerNumbers=[hub_marker, root_marker], constrainedAxes=[1, 1, 1, int(lock_pitch), 0, 0])
    )
    # Only the bearing hardware's own dampers here: the flap and lag damping ratios of the flight
    # case act along the span (``multibody.span_damping``), not as hinge dashpots.
    stiffness = np.diag([0.0, 0.0, 0.0, pitch_spring, root.flap_spring_Nm_per_rad, root.lag_spring_Nm_per_rad])
    damping = np.diag([0.0, 0.0, 0.0, root.pitch_bearing_damper_Nms_per_rad, root.flap_damper_Nms_per_rad, root.lag_damper_Nms_per_rad])
    bearing = mbs.AddObject(
        eii.ObjectConnectorRigidBodySpringDamper(markerNumbers=[hub_marker, root_marker], stiffness=stiffness, damping=damping)
    )
    return joint, bearing


def _add_span_damping(mbs, case, options, beam, modes: RigidHingeModes) -> SpanDamping | None:
    """Flap and lag dampers distributed along the span of an articulated blade
    (``multibody.span_damping``), at the case's ratios."""
    if case.rotor.root != "articulated":
        if options.damping.flap_ratio > 0.0 or options.damping.lag_ratio > 0.0:
            raise ValueError("flap_ratio and lag_ratio damp the rigid hinge modes of an articulated blade; "
                             f"{case.source} has a {case.rotor.root} root")
        return None
    if modes.lag_per_rev <= 0.0 and options.damping.lag_ratio > 0.0:
        raise ValueError("lag_ratio needs a rigid lag mode: the hinge offset and lag spring are zero")
    span = add_span_damping(mbs, beam, case.rotor.hinge_offset_m, modes.inertia_kgm2, modes.flap_per_rev, modes.lag_per_rev,
                            case.rotor.omega_rad_s)
    span.set_ratios(options.damping.flap_ratio, options.damping.lag_ratio)
    return span


def _add_pitch_link(mbs, case, hub_body, root_node, to_R, geometry_B, on_plate: bool):
    """Horn point on the blade root, pitch link to its foot (``swashplate.geometry``), displaced along hub z:
    by a prescribed height, or (``on_plate``) by the swashplate, which then adds the height constraint."""
    root = case.root
    if not case.has_pitch_link:
        return None, None, None, 0.0, 0.0, None
    arm = root.pitch_horn_arm_m
    # Without a horn radius the horn sits at the hinge radius (the pitch bearing), not at r = 0.
    link_geometry = pitch_link_geometry(root, case.rotor.hinge_offset_m, case.source)
    k_pl = link_geometry.link_stiffness_N_per_m(root.control_stiffness_Nm_per_rad)
    horn = to_R @ link_geometry.horn_point_m
    root_position = to_R @ geometry_B.node_positions_m[0]
    root_rotation = to_R @ geometry_B.node_rotations[0]
    horn_body = mbs.AddObject(
        eii.ObjectRigidBody(nodeNumber=root_node, mass=HORN_BODY_MASS_KG, inertia=[1e-6] * 3 + [0.0] * 3)
    )
    horn_local = root_rotation.T @ (horn - root_position)
    horn_marker = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=horn_body, localPosition=list(horn_local)))
    foot = link_geometry.foot_point_m
    # The foot's plan position turns with the blade's azimuth; its height is along hub z.
    base = to_R @ np.array([foot[0], foot[1], 0.0]) + np.array([0.0, 0.0, foot[2]])
    base_node = mbs.AddNode(
        eii.NodeRigidBodyEP(
            referenceCoordinates=list(base) + list(RotationMatrix2EulerParameters(np.eye(3))),
            initialVelocities=rigid_rotation_velocities(base, np.eye(3), case.rotor.omega_rad_s),
        )
    )
    # On the plate the base's mass would load the plate: a negligible one keeps the body regular.
    base_mass = HORN_BODY_MASS_KG if on_plate else 1.0
    base_body = mbs.AddObject(eii.ObjectRigidBody(nodeNumber=base_node, mass=base_mass, inertia=[1e-2 * base_mass] * 3 + [0.0] * 3))
    hub_point = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=hub_body, localPosition=list(base)))
    base_rigid = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=base_body))
    # The base follows the hub in everything but its height (hub z = global z; the hub does not translate).
    mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[hub_point, base_rigid], constrainedAxes=[1, 1, 0, 1, 1, 1]))
    constraint = None if on_plate else _prescribed_height(mbs, base_node)
    base_marker = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=base_body))
    link = mbs.AddObject(
        eii.ObjectConnectorSpringDamper(
            markerNumbers=[base_marker, horn_marker],
            stiffness=k_pl,
            damping=root.pitch_link_damper_Ns_per_m,
            referenceLength=link_geometry.length_m,
        )
    )
    return link, base_node, constraint, arm, k_pl, horn_local


def _prescribed_height(mbs, base_node) -> int:
    """The constraint whose offset the controls set every step: the base's height above its reference."""
    ground_node = mbs.AddNode(eii.NodePointGround())
    fixed = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    height = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=base_node, coordinate=2))
    return mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[fixed, height], offset=0.0))


def _add_lag_damper(mbs, case, hub_body, beam, to_R):
    """A zero-stiffness spring-damper whose ``force`` (tension +) is the prescribed damper force."""
    root = case.root
    if case.rotor.root == "hingeless" or root.lag_damper_hub_point_m is None:
        return None
    hub_point = to_R @ np.array(root.lag_damper_hub_point_m)
    hub_marker = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=hub_body, localPosition=list(hub_point)))
    element, local_x = _element_at_radius(beam, root.lag_damper_blade_radius_m)
    blade_marker = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=beam.elements[element], localPosition=[local_x, 0.0, 0.0]))
    blade_point = _point_on_element(beam, element, local_x)
    length = float(np.linalg.norm(blade_point - hub_point))
    return mbs.AddObject(
        eii.ObjectConnectorSpringDamper(markerNumbers=[hub_marker, blade_marker], stiffness=0.0, damping=0.0, force=0.0, referenceLength=length)
    )


def _element_at_radius(beam: BeamHandles, radius_m: float) -> tuple[int, float]:
    """Element containing the node-line point at ``radius_m`` and its local x (-L/2..L/2)."""
    p = beam.geometry.node_positions_m
    r = np.linalg.norm(p[:, :2], axis=1)
    if not r[0] <= radius_m <= r[-1]:
        raise ValueError(f"radius {radius_m} m lies outside the blade [{r[0]:.4f}, {r[-1]:.4f}] m")
    element = int(np.clip(np.searchsorted(r, radius_m) - 1, 0, len(beam.elements) - 1))
    fraction = (radius_m - r[element]) / (r[element + 1] - r[element])
    length = beam.geometry.element_lengths_m[element]
    return element, float((fraction - 0.5) * length)


def _point_on_element(beam, element, local_x):
    p0, p1 = beam.geometry.node_positions_m[element], beam.geometry.node_positions_m[element + 1]
    fraction = local_x / beam.geometry.element_lengths_m[element] + 0.5
    return p0 + fraction * (p1 - p0)


def _add_node_loads(mbs, beam: BeamHandles) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """One body-fixed force and one body-fixed torque per node, zero until the loads update them."""
    forces, torques = [], []
    for node in beam.nodes:
        marker = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=node))
        forces.append(mbs.AddLoad(eii.LoadForceVector(markerNumber=marker, loadVector=[0.0, 0.0, 0.0], bodyFixed=True)))
        torques.append(mbs.AddLoad(eii.LoadTorqueVector(markerNumber=marker, loadVector=[0.0, 0.0, 0.0], bodyFixed=True)))
    return tuple(forces), tuple(torques)


def _element_sensor(mbs, element: int, output) -> int:
    return mbs.AddSensor(
        eii.SensorBody(bodyNumber=element, localPosition=[0.0, 0.0, 0.0], outputVariableType=output, storeInternal=True, writeToFile=False)
    )
