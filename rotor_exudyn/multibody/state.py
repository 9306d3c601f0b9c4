"""A blade's node states in its rotating frame, read from Exudyn and changed in place.

The periodic solver (``rotor_exudyn.flight.newton_picard``) compares a blade's state at the start
and the end of a revolution and writes a correction between revolutions; on the swashplate
(``flight.rotor_newton_picard``) it compares, every quarter revolution, the blade now in an azimuth
slot with the one that was there a quarter before. A change of state is a difference in the
blade's rotating frame (the hub's, turned by the blade's azimuth offset), so blades at the same
azimuth compare alike.

A change is written as small rotations of the beam's nodes and their rates. The node positions
follow from the rotations by turning each element's chord by the mean of its end nodes' rotations,
from the root (which stays at the hinge) outwards: no element is stretched. Moving the nodes by
independent displacements instead stretches the elements (the classical FEM's elastic axis is
straight where the multibody tip is swept), and the axial stiffness then rings for many
revolutions in the tip chord moment (measured: 5.5 % of its peak to peak after 12 revolutions,
against 0.2 %; docs/periodic_solution.md).

The change is written to Exudyn's current and start-of-step configurations, so that the next step
starts from it. Exudyn's generalized-alpha algorithmic accelerations cannot be set from Python and
keep their values: the first step after a write is not exactly consistent, an error that the
corrections, shrinking from revolution to revolution, take down with them.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import exudyn as exu
from exudyn.rigidBodyUtilities import (AngularVelocity2EulerParameters_t, EulerParameters2RotationMatrix,
                                       RotationMatrix2EulerParameters)
from scipy.spatial.transform import Rotation

OUTPUT = exu.OutputVariableType
CONFIGURATION = exu.ConfigurationType


@dataclass(frozen=True)
class NodeStates:
    """A beam's nodes in their blade's rotating frame: positions (n, 3) [m], section frames
    (n, 3, 3) (columns: axis, leading edge, flap normal), velocities (n, 3) [m/s] and angular
    velocities (n, 3) [rad/s], both absolute (the hub's rotation included)."""

    positions_m: np.ndarray
    rotations: np.ndarray
    velocities_m_s: np.ndarray
    angular_velocities_rad_s: np.ndarray

    @property
    def axes(self) -> np.ndarray:
        """(n, 3) unit vectors along the sections' (deformed) axes."""
        return self.rotations[:, :, 0]


@dataclass(frozen=True)
class NodeChange:
    """The change between two node states at the same azimuth, blade frame: displacements (n, 3)
    [m], small rotation vectors (n, 3) [rad], velocities relative to the rotating hub (n, 3)
    [m/s] and angular velocities (n, 3) [rad/s]."""

    displacements_m: np.ndarray
    rotations_rad: np.ndarray
    velocities_m_s: np.ndarray
    angular_velocities_rad_s: np.ndarray


def blade_frame(mbs, hub_node: int, azimuth_offset_rad: float = 0.0) -> np.ndarray:
    """The rotation of a blade's rotating frame: the hub's, turned by the blade's azimuth offset
    about the shaft (x radial along the blade, z the shaft)."""
    hub = np.asarray(mbs.GetNodeOutput(hub_node, OUTPUT.RotationMatrix)).reshape(3, 3)
    c, s = np.cos(azimuth_offset_rad), np.sin(azimuth_offset_rad)
    return hub @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def read_node_states(mbs, hub_node: int, nodes, azimuth_offset_rad: float = 0.0) -> NodeStates:
    """The current states of ``nodes`` in the rotating frame of their blade (``blade_frame``)."""
    hub = blade_frame(mbs, hub_node, azimuth_offset_rad)
    positions = np.array([mbs.GetNodeOutput(n, OUTPUT.Position) for n in nodes]) @ hub
    rotations = np.array([hub.T @ np.asarray(mbs.GetNodeOutput(n, OUTPUT.RotationMatrix)).reshape(3, 3) for n in nodes])
    velocities = np.array([mbs.GetNodeOutput(n, OUTPUT.Velocity) for n in nodes]) @ hub
    angular = np.array([mbs.GetNodeOutput(n, OUTPUT.AngularVelocity) for n in nodes]) @ hub
    return NodeStates(positions, rotations, velocities, angular)


def node_change(new: NodeStates, old: NodeStates, omega_rad_s: float) -> NodeChange:
    """new - old, with the velocity relative to the hub rotating at ``omega_rad_s`` about z."""
    displacement = new.positions_m - old.positions_m
    turn = Rotation.from_matrix(np.einsum("nij,nkj->nik", new.rotations, old.rotations)).as_rotvec()
    relative = (new.velocities_m_s - old.velocities_m_s) - np.cross([0.0, 0.0, omega_rad_s], displacement)
    return NodeChange(displacement, turn, relative, new.angular_velocities_rad_s - old.angular_velocities_rad_s)


def write_node_rotations(mbs, hub_node: int, nodes, rotations_rad: np.ndarray, rates_rad_s: np.ndarray,
                         omega_rad_s: float, azimuth_offset_rad: float = 0.0) -> None:
    """Turn ``nodes`` (root first) by the small rotation vectors ``rotations_rad`` (n, 3) of their
    blade's frame and change their angular velocities by ``rates_rad_s`` (n, 3); positions and
    velocities follow (module doc)."""
    data = mbs.systemData
    q = np.array(data.GetODE2Coordinates(CONFIGURATION.Current))
    q_t = np.array(data.GetODE2Coordinates_t(CONFIGURATION.Current))
    hub = blade_frame(mbs, hub_node, azimuth_offset_rad)
    spin = hub @ np.array([0.0, 0.0, omega_rad_s])
    turns, rates = rotations_rad @ hub.T, rates_rad_s @ hub.T          # global components
    positions = np.array([mbs.GetNodeOutput(n, OUTPUT.Position) for n in nodes])
    moved, moving = chain_motion(positions, turns, rates)
    for node, turn, rate, displacement, velocity in zip(nodes, turns, rates, moved, moving):
        k, reference = _euler_parameter_node(mbs, node)
        old = reference[3:] + q[k + 3:k + 7]
        new = _euler_parameters(Rotation.from_rotvec(turn).as_matrix() @ EulerParameters2RotationMatrix(old), old)
        angular = np.asarray(mbs.GetNodeOutput(node, OUTPUT.AngularVelocity)) + rate
        q[k:k + 3] += displacement
        q[k + 3:k + 7] = new - reference[3:]
        q_t[k:k + 3] += velocity + np.cross(spin, displacement)
        q_t[k + 3:k + 7] = AngularVelocity2EulerParameters_t(angular, new)
    _store(data, q, q_t)


def _euler_parameter_node(mbs, node) -> tuple[int, np.ndarray]:
    """(first ODE2 index, reference coordinates (7,)) of an Euler-parameter rigid-body node."""
    reference = np.asarray(mbs.GetNodeParameter(node, "referenceCoordinates"))
    if reference.size != 7:
        raise ValueError(f"node {node}: expected an Euler-parameter rigid-body node (7 coordinates), got {reference.size}")
    return mbs.GetNodeODE2Index(node), reference


def _euler_parameters(rotation: np.ndarray, near: np.ndarray) -> np.ndarray:
    """The Euler parameters of ``rotation`` of the sign of ``near`` (both signs are the same rotation)."""
    parameters = np.asarray(RotationMatrix2EulerParameters(rotation))
    return parameters if parameters @ near >= 0.0 else -parameters


def _store(data, q: np.ndarray, q_t: np.ndarray) -> None:
    """The ODE2 coordinates and velocities into the current and start-of-step configurations."""
    for configuration in (CONFIGURATION.Current, CONFIGURATION.StartOfStep):
        data.SetODE2Coordinates(list(q), configuration)
        data.SetODE2Coordinates_t(list(q_t), configuration)


def chain_motion(positions_m: np.ndarray, turns_rad: np.ndarray, rates_rad_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(displacements, velocities) (n, 3) of a node chain whose first node stays put and whose
    every element chord turns by the mean of its end nodes' rotations ``turns_rad`` (and rates)."""
    moved, moving = np.zeros_like(positions_m), np.zeros_like(positions_m)
    for i in range(len(positions_m) - 1):
        chord = positions_m[i + 1] - positions_m[i]
        mean_turn, mean_rate = 0.5 * (turns_rad[i] + turns_rad[i + 1]), 0.5 * (rates_rad_s[i] + rates_rad_s[i + 1])
        moved[i + 1] = moved[i] + Rotation.from_rotvec(mean_turn).apply(chord) - chord
        moving[i + 1] = moving[i] + np.cross(mean_rate, chord)
    return moved, moving
