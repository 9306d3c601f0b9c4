"""Periodic solution of the multibody blade by Newton-Picard, with the modal FEM's one-revolution map.

With prescribed airloads the blade has no aerodynamic damping: its lag mode loses only 9 % a
revolution (Floquet multiplier 0.91), and a march needs some 30 revolutions to become periodic.
Newton-Picard (Lust et al. 1998) solves for the periodic state in the few slowly decaying
directions and leaves the rest to the march. Here the Jacobian comes from another model of the
same blade: the modal FEM (``fem.formulation.RevolutionMap``), whose one-revolution map costs a few
seconds to difference. The two models share their beam nodes, so a multibody change of state is
read as FEM degrees of freedom and projected on the FEM's modes. For a rotor on the swashplate the
FEM blade's root spring is the control system the blades see pitching together, the link in series
with the plate and servos (``run.newton_picard``).

After every revolution at the rotor's own damping, with z = (eta, eta_dot) the modal coordinates
and r = z(T) - z(0) their change over the revolution:

    z* - z(0) = (I - A)^-1 r        in the span of A's eigenvectors with |mu| > ``SLOW_MULTIPLIER``,

the trim steps the controls on the root pitch *predicted* for z* (the measured pitch of a
transient revolution is not the periodic one), the fixed point moves by (I - A)^-1 B times that
control step, and the difference between the fixed point and the present state is written into the
blade (``multibody.state``). Before, ``SETTLING_REVOLUTIONS`` revolutions with the settling damping
take down the start-up, which is too large for a linear map. The corrected revolutions are
integrated as the march's (generalized-alpha at spectral radius 0.8), so the periodic state is the
march's; the ring at the swept tip that each correction starts is damped by the structural damping
of the elements' extension (``multibody.structural_damping``).

A single blade replaces the FEM's map by its own from its ``LINEARISED_REVOLUTION``-th corrected
revolution on: that revolution carries the tangent of Exudyn's integration along for the 24 modal
directions (``multibody.tangent``), and the map is the change read at its end per direction written
at its start (``BladeCorrector.written_changes``, ``map_columns``). The FEM's map is only a model of
the blade (a mode of 0.39 in it is 0.77 in the blade's own, measured), and with it Newton-Picard
needed 12-13 revolutions; with the blade's own, 10. The FEM's map still gives the sensitivities to
the controls and of the root pitch.

A rotor of four blades on the swashplate has its own corrector, every blade and the plate every
quarter revolution (``flight.rotor_newton_picard``).

Sections turn about their own axis: a node's small rotation is dphi e_1 + (0, -dw', dv') in the
blade's rotating frame, with e_1 the deformed section axis (reading it about the hub's x axis instead mixes the
pitch into the flap slope: with 18 deg of pitch and 7 deg of lag a factor 2 on the tip flap
displacement).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.fem.formulation import RevolutionMap
from rotor_exudyn.fem.mesh import DOFS_PER_NODE, INTERNAL_PER_ELEMENT, NODE_DOFS
from rotor_exudyn.flight.trim import TrimTarget, pitch_harmonics
from rotor_exudyn.multibody.state import NodeStates, node_change, read_node_states, write_node_rotations
from rotor_exudyn.multibody.tangent import StateChanges, read_along, written_changes
from rotor_exudyn.multibody.tangent_share import TangentShare


# Multipliers above this are solved for; the rest decay in the march (measured on 8534: 0.85 or
# 0.7 leave modes of 0.69-0.78 that converge far slower; 0.3 or all 24 directions do not do better).
SLOW_MULTIPLIER = 0.5
# Revolutions of settling damping before the first correction (measured on 8534: 1 or 2 leave
# 4e-3 of the harmonics after 13 revolutions, 3 leaves 1.6e-3).
SETTLING_REVOLUTIONS = 3
# The nominal revolution whose tangent gives a single blade its own map (the third: measured on
# 8534 / 9017 against reference marches, along the second it stops at 9 / 9 revolutions with 9017
# 0.23 % off in peak to peak and 6.9e-4 in the harmonics, along the third at 10 / 10 within 0.039 %
# and 2.6e-4; the first, before the extension dampers, at 10 / 9 with 9017 0.65 % off).
LINEARISED_REVOLUTION = 3
# The largest nodal DOF of a modal change differenced on the write [m or rad] (rates: times Omega).
WRITE_STEP = 1e-6

_U, _V, _V_SLOPE, _W, _W_SLOPE, _PHI = (NODE_DOFS.index(name) for name in ("u", "v", "v_slope", "w", "w_slope", "phi"))


def fem_rotations(turns_rad: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """(dphi, -dw', dv') (n, 3) of small node rotations, in the blade's rotating frame, about
    sections with ``axes`` (module doc)."""
    phi = turns_rad[:, 0] / axes[:, 0]
    return np.column_stack([phi, turns_rad[:, 1] - phi * axes[:, 1], turns_rad[:, 2] - phi * axes[:, 2]])


def frame_rotations(fem_rotation: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """The inverse of ``fem_rotations``: rotation vectors in the blade's frame from (dphi, -dw', dv')."""
    slopes = np.column_stack([np.zeros(len(axes)), fem_rotation[:, 1], fem_rotation[:, 2]])
    return fem_rotation[:, :1] * axes + slopes


def fem_dofs(dof_count: int, displacements_m: np.ndarray, fem_rotation: np.ndarray) -> np.ndarray:
    """The FEM DOF vector (N,) of node displacements (n, 3) and (dphi, -dw', dv') (n, 3); the
    element-internal DOFs (phi at mid-element, u at the thirds) interpolated linearly."""
    n = displacements_m.shape[0]
    x = np.zeros(dof_count)
    nodes = DOFS_PER_NODE * np.arange(n)
    x[nodes + _U], x[nodes + _V], x[nodes + _W] = displacements_m.T
    x[nodes + _PHI], x[nodes + _W_SLOPE], x[nodes + _V_SLOPE] = fem_rotation[:, 0], -fem_rotation[:, 1], fem_rotation[:, 2]
    u, phi = displacements_m[:, 0], fem_rotation[:, 0]
    internal = DOFS_PER_NODE * n + INTERNAL_PER_ELEMENT * np.arange(n - 1)
    x[internal] = 0.5 * (phi[:-1] + phi[1:])
    x[internal + 1] = u[:-1] + (u[1:] - u[:-1]) / 3.0
    x[internal + 2] = u[:-1] + 2.0 * (u[1:] - u[:-1]) / 3.0
    return x


def node_fem_rotations(x: np.ndarray, nodes: int) -> np.ndarray:
    """(dphi, -dw', dv') (n, 3) at the nodes of a FEM DOF vector."""
    at = DOFS_PER_NODE * np.arange(nodes)
    return np.column_stack([x[at + _PHI], -x[at + _W_SLOPE], x[at + _V_SLOPE]])


@dataclass(frozen=True)
class NewtonPicardStep:
    """What one correction did: the correction written (the blade's 2n modal coordinates; for the
    rotor on the plate, its quarter map's unknowns), the control step (3,) in the rotor's control
    unit, and blade 1's root pitch harmonics (3,) [rad] the step aimed from (predicted for the
    periodic state; for the rotor on the plate, measured)."""

    correction: np.ndarray
    control_step: np.ndarray
    predicted_pitch_rad: np.ndarray


def write_modal_change(mbs, hub_node: int, nodes, azimuth_offset_rad: float, basis: np.ndarray, change: np.ndarray,
                       axes: np.ndarray, omega_rad_s: float) -> None:
    """Add the modal change (2n,) of the FEM's ``basis`` to a blade whose sections have ``axes``."""
    n = change.size // 2
    turns = frame_rotations(node_fem_rotations(basis @ change[:n], len(nodes)), axes)
    rates = frame_rotations(node_fem_rotations(basis @ change[n:], len(nodes)), axes)
    write_node_rotations(mbs, hub_node, nodes, turns, rates, omega_rad_s, azimuth_offset_rad)


class ModalCoordinates:
    """A blade's change of state as the modal FEM's coordinates and rates, z = (eta, eta_dot): the
    nodes' displacements and rotations as FEM degrees of freedom (module doc), projected on the
    mass-normalised ``basis`` (N, n) with the FEM's ``mass`` (N, N)."""

    def __init__(self, basis: np.ndarray, mass: np.ndarray, omega_rad_s: float):
        self.basis, self._omega = basis, omega_rad_s
        self._projection = basis.T @ mass
        self._dof_count = basis.shape[0]

    @property
    def count(self) -> int:
        """The coordinates and rates, 2n."""
        return 2 * self.basis.shape[1]

    def check_blade(self, blade) -> None:
        """The FEM's mesh must be the blade's: the same nodes."""
        nodes = len(blade.beam.nodes)
        if self._dof_count + INTERNAL_PER_ELEMENT != (DOFS_PER_NODE + INTERNAL_PER_ELEMENT) * nodes:
            raise ValueError(f"the FEM's modes have {self._dof_count} DOFs, not those of the blade's {nodes} nodes")

    def modal(self, change, axes) -> np.ndarray:
        """A blade's change of state (``NodeChange``, sections with ``axes``) as z (2n,)."""
        x = fem_dofs(self._dof_count, change.displacements_m, fem_rotations(change.rotations_rad, axes))
        x_dot = fem_dofs(self._dof_count, change.velocities_m_s, fem_rotations(change.angular_velocities_rad_s, axes))
        return np.concatenate([self._projection @ x, self._projection @ x_dot])

    def write_step(self, j: int) -> float:
        """The size of coordinate j written when differencing a write: its largest nodal DOF moves
        by ``WRITE_STEP`` (a rate: ``WRITE_STEP`` Omega)."""
        half = self.basis.shape[1]
        return WRITE_STEP / np.abs(self.basis[:, j % half]).max() * (1.0 if j < half else self._omega)


class BladeCorrector:
    """One blade's part (module doc): its map (from the blade's azimuth at the revolution
    boundaries), its state at the start of the revolution, its correction."""

    def __init__(self, mbs, hub_node: int, blade, omega_rad_s: float, revolution_map: RevolutionMap, slow_multiplier: float):
        self.map, self._mbs, self._hub, self._omega = revolution_map, mbs, hub_node, omega_rad_s
        self._nodes, self._offset = blade.beam.nodes, blade.azimuth_offset_rad
        self._coordinates = ModalCoordinates(revolution_map.basis, revolution_map.mass, omega_rad_s)
        self._coordinates.check_blade(blade)
        self._slow_multiplier = slow_multiplier
        self._use(revolution_map.monodromy)
        self._start: NodeStates | None = None
        self._end: NodeStates | None = None

    def _use(self, monodromy: np.ndarray) -> None:
        """Solve in the slow subspace of ``monodromy`` (2n, 2n) from here on."""
        multipliers, vectors = np.linalg.eig(monodromy)
        slow = np.abs(multipliers) > self._slow_multiplier
        self.multipliers = multipliers[np.argsort(-np.abs(multipliers))]
        self._right, self._left, self._mu = vectors[:, slow], np.linalg.inv(vectors)[slow], multipliers[slow]

    def written_changes(self) -> StateChanges:
        """Exudyn's coordinate and velocity changes per unit modal coordinate as ``write`` makes
        them from the present state (differenced on the write, which is nonlinear in the
        rotations; the state is restored). The accelerations are left as they are, as a
        correction leaves them."""
        data = self._mbs.systemData
        axes = read_node_states(self._mbs, self._hub, self._nodes, self._offset).axes
        n2 = self.map.monodromy.shape[0]

        def write(j, size):
            change = np.zeros(n2)
            change[j] = size
            write_modal_change(self._mbs, self._hub, self._nodes, self._offset, self.map.basis, change, axes, self._omega)

        return written_changes(data, write, [self.write_step(j) for j in range(n2)])

    def write_step(self, j: int) -> float:
        """The size of modal coordinate j written when differencing (``ModalCoordinates.write_step``)."""
        return self._coordinates.write_step(j)

    def map_columns(self, changes: StateChanges) -> np.ndarray:
        """The blade's own one-revolution map's columns: ``changes``, carried from
        ``written_changes`` at the revolution's start to its end, read and projected as a
        revolution's change is (differenced; the state is restored)."""
        end = read_node_states(self._mbs, self._hub, self._nodes, self._offset)
        return read_along(self._mbs.systemData, changes,
                          lambda: self.modal(node_change(read_node_states(self._mbs, self._hub, self._nodes, self._offset),
                                                         end, self._omega), end.axes))

    def adopt_map(self, columns: np.ndarray) -> None:
        """Solve with the blade's own one-revolution map (``map_columns``) from here on."""
        self._use(columns)

    def begin_revolution(self) -> None:
        self._start = read_node_states(self._mbs, self._hub, self._nodes, self._offset)

    def to_fixed_point(self) -> tuple[np.ndarray, np.ndarray]:
        """(residual, z* - z(0)) of the revolution just run, in the slow subspace."""
        if self._start is None:
            raise RuntimeError("finish_revolution without begin_revolution")
        self._end = read_node_states(self._mbs, self._hub, self._nodes, self._offset)
        residual = self.modal(node_change(self._end, self._start, self._omega), self._start.axes)
        return residual, self.solve_slow(residual)

    def fixed_point_shift(self, control_angles_rad: np.ndarray) -> np.ndarray:
        """How far the fixed point moves with a control step, (I - A)^-1 B du."""
        return self.solve_slow(self.map.control @ control_angles_rad)

    def correct(self, residual: np.ndarray, to_fixed_point: np.ndarray, shift: np.ndarray) -> np.ndarray:
        """Write the difference between the fixed point (moved by ``shift``) and the present state,
        in the slow subspace; returns it."""
        correction = (self._right @ (self._left @ (to_fixed_point - residual + shift))).real
        self.write(correction)
        self._start = self._end = None
        return correction

    def write(self, correction: np.ndarray) -> None:
        """Add the modal change ``correction`` (2n,) to the blade at the end of the revolution."""
        write_modal_change(self._mbs, self._hub, self._nodes, self._offset, self.map.basis, correction, self._end.axes, self._omega)

    def solve_slow(self, change: np.ndarray) -> np.ndarray:
        """(I - A)^-1 change in the slow subspace."""
        return (self._right @ ((self._left @ change) / (1.0 - self._mu))).real

    def modal(self, change, axes) -> np.ndarray:
        """A blade's change of state (``NodeChange``, sections with ``axes``) as the FEM's modal
        coordinates and rates (2n,)."""
        return self._coordinates.modal(change, axes)


class NewtonPicard:
    """Corrections of a single multibody blade towards its periodic state (module doc).

    The blade is corrected with the modal FEM's one-revolution map from its azimuth at the
    revolution boundaries (then with its own, ``linearised_revolution``), and the trim steps on
    its predicted pitch. ``begin_revolution`` before each revolution at nominal damping,
    ``finish_revolution`` after it.
    """

    settling_revolutions = SETTLING_REVOLUTIONS
    corrector = BladeCorrector

    def __init__(self, formulation, revolution_map: RevolutionMap, slow_multiplier: float = SLOW_MULTIPLIER,
                 linearised_revolution: int | None = None):
        """``revolution_map`` from the blade's azimuth. With ``linearised_revolution`` k, the k-th
        corrected revolution carries its tangent along, and the slow subspace comes from the
        blade's own map from then on."""
        model = formulation.model
        if len(model.blades) != 1:
            raise ValueError(f"this Newton-Picard corrects a single blade, not {len(model.blades)}; the rotor on the "
                             "swashplate has its own (flight.rotor_newton_picard)")
        self._formulation, self.linearised_revolution, self._corrected = formulation, linearised_revolution, 0
        self._omega = model.case.rotor.omega_rad_s
        self.lead = self.corrector(model.mbs, model.hub_node, model.blades[0], self._omega, revolution_map, slow_multiplier)
        self.multipliers = self.lead.multipliers
        self.map_source = "modal FEM"

    def begin_revolution(self):
        """Read the blade's start state; the linearised revolution carries its tangent. No per-step hook."""
        self._corrected += 1
        self.lead.begin_revolution()
        if self._corrected == self.linearised_revolution:
            processes = self._formulation.settings.processes
            self._formulation.carry_tangent(self.lead.written_changes(),
                                            TangentShare(processes, self.lead.map_columns) if processes > 1 else None)
        return None

    def finish_revolution(self, loads: BladeLoads, target: TrimTarget, trim_jacobian: np.ndarray) -> NewtonPicardStep:
        """Write the blade's correction towards the periodic state; the control step."""
        if self._corrected == self.linearised_revolution:
            columns = self.lead.map_columns(self._formulation.take_tangent())
            self.lead.adopt_map(np.hstack([columns, *self._formulation.shared_results]))
            self.multipliers, self.map_source = self.lead.multipliers, "blade (linearised)"
        residual, to_fixed_point = self.lead.to_fixed_point()
        predicted = pitch_harmonics(loads.root_pitch_rad) + self.lead.map.pitch_state @ to_fixed_point
        step = np.linalg.solve(trim_jacobian, target.as_array() - predicted)
        control_angles = np.linalg.solve(self.lead.map.pitch_control, trim_jacobian @ step)
        shift = self.lead.fixed_point_shift(control_angles)
        correction = self.lead.correct(residual, to_fixed_point, shift)
        return NewtonPicardStep(correction, step, predicted)
