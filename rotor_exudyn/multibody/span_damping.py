"""Flap and lag damping distributed along the span, applied as nodal loads once per time step.

The rotor's own flap and lag damping (the flight case's ``flap_ratio`` and ``lag_ratio`` of the
rigid hinge modes, and the settling damping of the lag mode) acts at every beam node: a force
-c_lag u_t along the hub's tangential direction at the node's reference position and -c_flap u_z
along the shaft, with u = v - Omega x r the node's velocity relative to the rotating hub and c
lumped per node so that the rigid hinge mode gets the stated ratio
(``flight.damping.distributed_dampers``). A blade at rest in the rotating frame feels none.

The forces are global nodal loads, set by the pre-step user function for the end of the step from
the state at its start, predicted over the step h (r + h v, v + h a, hub angle + h Omega): the
force is then second-order accurate in h, as the integrator is. Without the prediction (the
start-of-step velocities) the periodic loads of counter 8534 moved by 3.8e-3 of the group scale
(measured). Explicit damping is stable while c h / m << 1: at most 0.018 here (the tip node with the
settling lag damping; 0.003 in flap).

Why not Exudyn connectors from hub points to the nodes, which are implicit: they couple every node
to the hub's coordinates, which doubled the sparse LU factorisation and cost 20 % of a revolution
of one blade and 30 % of the four-blade rotor on the swashplate (measured). The loads agree with
the connectors' (tests/test_flight_damping.py and docs/multibody_model.md).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import exudyn as exu
import exudyn.itemInterface as eii

from rotor_exudyn.flight.damping import distributed_dampers

CONFIGURATION = exu.ConfigurationType


@dataclass
class SpanDamping:
    """One blade's span dampers (module doc); the coefficients are set by ``set_ratios``.

    Fields
    ------
    nodes, loads : the beam's nodes and the global force load on each
    coordinates : (n, 3) indices of each node's position coordinates in the ODE2 vector (``locate``,
        once the system is assembled)
    reference_m : (n, 3) reference node positions, global (the hub at zero azimuth) [m]
    tangential : (n, 3) the hub's tangential unit vector at each node, global at zero azimuth
    flap_unit_N_s_per_m, lag_unit_N_s_per_m : (n,) coefficients per unit damping ratio [N s/m]
    flap_N_s_per_m, lag_N_s_per_m : (n,) the coefficients in use [N s/m]
    """

    nodes: tuple[int, ...]
    loads: tuple[int, ...]
    reference_m: np.ndarray
    tangential: np.ndarray
    flap_unit_N_s_per_m: np.ndarray
    lag_unit_N_s_per_m: np.ndarray
    flap_N_s_per_m: np.ndarray = field(init=False)
    lag_N_s_per_m: np.ndarray = field(init=False)
    coordinates: np.ndarray | None = field(init=False, default=None)

    def __post_init__(self):
        self.flap_N_s_per_m = np.zeros(len(self.loads))
        self.lag_N_s_per_m = np.zeros(len(self.loads))

    def locate(self, mbs) -> None:
        """Find the nodes' coordinates in the assembled system."""
        self.coordinates = np.array([mbs.GetNodeODE2Index(node) for node in self.nodes])[:, None] + np.arange(3)

    def set_ratios(self, flap_ratio: float, lag_ratio: float) -> None:
        """Damping ratios of the rigid flap and lag modes (fractions of critical)."""
        self.flap_N_s_per_m = flap_ratio * self.flap_unit_N_s_per_m
        self.lag_N_s_per_m = lag_ratio * self.lag_unit_N_s_per_m

    def forces(self, q, q_t, q_tt, hub_angle_rad: float, omega_rad_s: float, step_s: float) -> np.ndarray:
        """(n, 3) global damper forces [N] at the end of a step ``step_s`` from the ODE2 state
        (q, q_t, q_tt) and hub angle at its start (module doc)."""
        at = self.coordinates
        position = self.reference_m + q[at] + step_s * q_t[at]
        velocity = q_t[at] + step_s * q_tt[at]
        angle = hub_angle_rad + step_s * omega_rad_s
        c, s = np.cos(angle), np.sin(angle)
        tangential = self.tangential @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        # u = v - Omega z x r; the tangential direction is horizontal, so only u_x, u_y enter it.
        u_x = velocity[:, 0] + omega_rad_s * position[:, 1]
        u_y = velocity[:, 1] - omega_rad_s * position[:, 0]
        forces = -(self.lag_N_s_per_m * (u_x * tangential[:, 0] + u_y * tangential[:, 1]))[:, None] * tangential
        forces[:, 2] = -self.flap_N_s_per_m * velocity[:, 2]
        return forces


def add_span_damping(mbs, beam, hinge_m: float, inertia_kgm2: float, flap_per_rev: float, lag_per_rev: float,
                     omega_rad_s: float) -> SpanDamping:
    """A global force load on every node of ``beam`` and the lumped coefficients per unit ratio of
    the rigid hinge modes (``inertia_kgm2`` about the hinge at ``hinge_m``)."""
    positions = beam.geometry.node_positions_m
    lengths = beam.geometry.element_lengths_m
    share = 0.5 * (np.concatenate([[0.0], lengths]) + np.concatenate([lengths, [0.0]]))
    radius = np.linalg.norm(positions[:, :2], axis=1)
    loads = tuple(
        mbs.AddLoad(eii.LoadForceVector(markerNumber=mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=node)), loadVector=[0.0] * 3))
        for node in beam.nodes
    )
    radial = np.column_stack([positions[:, 0], positions[:, 1], np.zeros(len(positions))]) / radius[:, None]
    return SpanDamping(
        nodes=tuple(beam.nodes),
        loads=loads,
        reference_m=np.array([mbs.GetNodeParameter(node, "referenceCoordinates")[:3] for node in beam.nodes]),
        tangential=np.cross([0.0, 0.0, 1.0], radial),
        flap_unit_N_s_per_m=distributed_dampers(radius, share, hinge_m, inertia_kgm2, flap_per_rev, omega_rad_s, 1.0),
        lag_unit_N_s_per_m=distributed_dampers(radius, share, hinge_m, inertia_kgm2, lag_per_rev, omega_rad_s, 1.0),
    )


def apply_span_damping(mbs, hub_angle_coordinate: int, dampings, t: float) -> None:
    """Set every blade's span-damper loads for the end of the step at ``t`` (pre-step user
    function: the coordinates are still those of the start of the step)."""
    data = mbs.systemData
    step = t - data.GetTime(CONFIGURATION.StartOfStep)
    q, q_t, q_tt = (np.asarray(get(CONFIGURATION.Current)) for get in
                    (data.GetODE2Coordinates, data.GetODE2Coordinates_t, data.GetODE2Coordinates_tt))
    angle, omega = q[hub_angle_coordinate], q_t[hub_angle_coordinate]
    for damping in dampings:
        for load, force in zip(damping.loads, damping.forces(q, q_t, q_tt, angle, omega, step).tolist()):
            mbs.SetLoadParameter(load, "loadVector", force)
