"""The swashplate-servo subsystem in Exudyn, carrying the multibody rotor's pitch links.

The plate is the 3-DOF model of docs/swashplate.md, q = (z, alpha_x, alpha_y) in the fixed hub
frame H (x aft, y starboard, z up; Exudyn's global frame), as one ``ObjectGenericODE2``:

    M q'' + D q' + K q = G^T diag(k_s) y + (pitch-link constraint forces),

with M = diag(m, I, I), D the servo damping plus the rotating ring's gyroscopic coupling, K the
servo springs (``swashplate.dynamics.build_dynamics``) and y the three commanded servo
extensions, the trim variables. The matrices are constant: Exudyn evaluates the plate in C++,
no Python runs per call.

Each blade's pitch-link base (a body that follows the hub in everything but its height) is tied
to its foot on the plate, the point at azimuth psi_k + phi and radius r:

    u_z(base_k) - g(psi_k(t) + phi, r) . q = 0,    g(a, rho) = (1, -rho cos a, rho sin a),

an ``ObjectConnectorCoordinateVector``. Its row g turns with the rotor; the pre-step function sets
it for the time that Exudyn passes, the end of the step, where the implicit integrator enforces
the constraint, so the constraint holds exactly at every step. Its multiplier is the link's
vertical pull, which the constraint passes to the plate as sum_k g_k P_k (eqs. 3-5).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import exudyn as exu
import exudyn.itemInterface as eii

from rotor_exudyn.swashplate.dynamics import RotationTerms, SwashplateDynamics, build_dynamics
from rotor_exudyn.swashplate.kinematics import disk_rows
from rotor_exudyn.swashplate.parameters import SwashplateParameters

# Coordinate of a rigid-body node's displacement along global z.
_Z = 2


@dataclass(frozen=True)
class SwashplateCoupling:
    """What the multibody rotor needs to carry a swashplate (SI).

    Fields
    ------
    params : the swashplate-servo parameters (their pitch links must be the rotor case's:
        ``inputs.swashplate.check_rotor_case``)
    mass_kg : plate mass m >= 0 (0: the servos carry the pitch-link loads without inertia)
    rotation_terms : how the plate's rotation enters (``swashplate.dynamics.RotationTerms``)
    """

    params: SwashplateParameters
    mass_kg: float
    rotation_terms: RotationTerms = RotationTerms.GYROSCOPIC

    def __post_init__(self):
        if not (math.isfinite(self.mass_kg) and self.mass_kg >= 0.0):
            raise ValueError(f"the swashplate mass must be a finite number >= 0 kg, got {self.mass_kg!r}")


@dataclass(frozen=True)
class SwashplateHandles:
    """Exudyn items of the plate and of its pitch-link constraints (one per blade)."""

    coupling: SwashplateCoupling
    dynamics: SwashplateDynamics
    node: int
    plate: int
    link_constraints: tuple[int, ...]
    blade_azimuths_rad: tuple[float, ...]
    coordinates_sensor: int
    velocities_sensor: int

    def servo_force_vector(self, extensions_m) -> list[float]:
        """G^T diag(k_s) y: the generalised force of the servo extensions y [N, N m]."""
        y = np.asarray(extensions_m, dtype=float)
        return [float(v) for v in self.dynamics.servo_rows.T @ (self.dynamics.servo_stiffness_N_per_m * y)]

    def link_rows(self, t: float, omega_rad_s: float) -> list[np.ndarray]:
        """g(psi_k(t) + phi, r) of every blade's link foot, as the constraint's 1 x 3 scaling of the plate."""
        p = self.coupling.params
        azimuths = omega_rad_s * t + np.asarray(self.blade_azimuths_rad) + p.pitch_link_phase_rad
        return [row[None, :] for row in disk_rows(azimuths, p.pitch_link_radius_m)]


def add_swashplate(mbs, coupling: SwashplateCoupling, base_nodes, blade_azimuths_rad) -> SwashplateHandles:
    """The plate, its servos and the constraints tying each pitch-link base to its foot (module doc)."""
    dynamics = build_dynamics(coupling.params, coupling.mass_kg, coupling.rotation_terms)
    node = mbs.AddNode(eii.NodeGenericODE2(referenceCoordinates=[0.0] * 3, initialCoordinates=[0.0] * 3,
                                           initialCoordinates_t=[0.0] * 3, numberOfODE2Coordinates=3))
    plate = mbs.AddObject(eii.ObjectGenericODE2(
        nodeNumbers=[node], massMatrix=dynamics.mass_matrix, stiffnessMatrix=dynamics.stiffness_matrix,
        dampingMatrix=dynamics.damping_matrix, forceVector=[0.0] * 3,
    ))
    plate_marker = mbs.AddMarker(eii.MarkerNodeCoordinates(nodeNumber=node))
    base_height = np.zeros((1, 7))
    base_height[0, _Z] = 1.0
    constraints = []
    for base, azimuth in zip(base_nodes, blade_azimuths_rad):
        base_marker = mbs.AddMarker(eii.MarkerNodeCoordinates(nodeNumber=base))
        row = disk_rows(azimuth + coupling.params.pitch_link_phase_rad, coupling.params.pitch_link_radius_m)
        # c = X1 q_base - X0 q_plate - offset = z(base) - g . q - z_ref(base) = 0: the marker's
        # coordinates of a rigid-body node include its reference position.
        reference_height = float(mbs.GetNodeParameter(base, "referenceCoordinates")[_Z])
        constraints.append(mbs.AddObject(eii.ObjectConnectorCoordinateVector(
            markerNumbers=[plate_marker, base_marker], scalingMarker0=row[None, :], scalingMarker1=base_height,
            offset=[reference_height],
        )))
    sensors = [mbs.AddSensor(eii.SensorNode(nodeNumber=node, outputVariableType=kind, storeInternal=True, writeToFile=False))
               for kind in (exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t)]
    return SwashplateHandles(coupling, dynamics, node, plate, tuple(constraints), tuple(float(a) for a in blade_azimuths_rad),
                             *sensors)


def update_swashplate(mbs, handles: SwashplateHandles, t: float, omega_rad_s: float, extensions_m) -> None:
    """Per step: the link feet's rows at time t and the servo extensions' force."""
    for constraint, row in zip(handles.link_constraints, handles.link_rows(t, omega_rad_s)):
        mbs.SetObjectParameter(constraint, "scalingMarker0", row)
    mbs.SetObjectParameter(handles.plate, "forceVector", handles.servo_force_vector(extensions_m))



def read_plate_state(mbs, handles: SwashplateHandles) -> tuple[np.ndarray, np.ndarray]:
    """(q, q') of the plate now: (z [m], alpha_x, alpha_y [rad]) and their rates."""
    return (np.array(mbs.GetNodeOutput(handles.node, exu.OutputVariableType.Coordinates)),
            np.array(mbs.GetNodeOutput(handles.node, exu.OutputVariableType.Coordinates_t)))


def write_plate_state(mbs, handles: SwashplateHandles, base_nodes, q: np.ndarray, q_t: np.ndarray, t: float,
                      omega_rad_s: float) -> None:
    """Set the plate to (q, q') at time t, and the link bases it carries with it: each base's
    height is g . q and its rate g . q' + (dg/dt) . q, the height constraint and its derivative (g
    turns with the rotor), so the constraint holds after the write as before it. Current and
    start-of-step configurations alike."""
    data = mbs.systemData
    x = np.array(data.GetODE2Coordinates(exu.ConfigurationType.Current))
    x_t = np.array(data.GetODE2Coordinates_t(exu.ConfigurationType.Current))
    i = mbs.GetNodeODE2Index(handles.node)
    x[i:i + 3], x_t[i:i + 3] = q, q_t
    p = handles.coupling.params
    azimuths = omega_rad_s * t + np.asarray(handles.blade_azimuths_rad) + p.pitch_link_phase_rad
    # dg/dt of g(a, rho) = (1, -rho cos a, rho sin a), a turning at Omega
    turning = omega_rad_s * p.pitch_link_radius_m * np.column_stack([np.zeros_like(azimuths), np.sin(azimuths), np.cos(azimuths)])
    for base, row, row_t in zip(base_nodes, handles.link_rows(t, omega_rad_s), turning):
        j = mbs.GetNodeODE2Index(base) + _Z
        x[j], x_t[j] = row[0] @ q, row[0] @ q_t + row_t @ q
    for configuration in (exu.ConfigurationType.Current, exu.ConfigurationType.StartOfStep):
        data.SetODE2Coordinates(x.tolist(), configuration)
        data.SetODE2Coordinates_t(x_t.tolist(), configuration)
