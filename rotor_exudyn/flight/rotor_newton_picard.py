"""Newton-Picard for the four-blade rotor on the swashplate, with the rotor's own map.

The rotor's periodic state is a fixed point of its one-revolution map in the lead blade's 24 FEM
modal coordinates (``flight.newton_picard``) and the plate's state p = (q, q'): blades 2-4 follow
the lead (``BladeFollowers``) and are not unknowns. The modal FEM's map, of the lead alone with a
root spring standing in for the plate, misses what the plate couples: with it the slowest errors
were in the lead's torsion coordinates and the servo loads, and they fell by only 0.6-0.75 a
revolution (measured, docs/periodic_solution.md). So one corrected revolution
(``LINEARISED_REVOLUTION``) carries the tangent of the whole rotor for the 30 unknowns
(``multibody.tangent``): the lead's modal coordinates written into the lead, their changes at the
other azimuths (the FEM's passing maps) into the followers, and the plate's state into the plate
and the link bases it carries. It gives

    A   the unknowns' changes read at the revolution's end per unknown written at its start (30 x 30),
    P_k the lead's modal changes read when it passes blade k's azimuth, per unknown (24 x 30).

A correction is written, and a revolution's change is read, in two different ways: the write turns
the sections (``write_modal_change``), the read projects the nodes' displacements and rotations on
the FEM's modes. Reading what was just written gives R y, not y: R (30 x 30, differenced on the
write and the read, no time passing) is 0.27 (rms) from the identity in the lead's block
(measured). Ignored, it costs: the lag multiplier of A alone is 0.99-1.00, of A R^-1 0.92, which
is the blade's own as differenced from marches (0.919, docs/periodic_solution.md). With r the
change read over the revolution and b the read change the control step makes at its end (the
FEM's control map for the lead; none for the plate, whose own transient falls by 0.15-0.25 a
revolution once the blades are periodic, measured), the correction to write at the revolution's end is

    y = (R - A)^-1 (A R^-1 r + b),

so that the next revolution's change, A R^-1 r + b - (R - A) y to first order, vanishes (with
R = I this is (I - A)^-1 A r, the form the single blade uses). The fixed point lies R^-1 r + y
(written) from the revolution's start, and each follower takes the lead's recorded state plus
P_k times that, plus the FEM's passing control map times the control step.

Before the map is linearised the lead is corrected with the modal FEM's map. Every revolution is
integrated as the march's (generalized-alpha at spectral radius 0.8), so the periodic state is the
march's.
"""
from __future__ import annotations

import numpy as np

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.fem.formulation import RevolutionMap
from rotor_exudyn.flight.newton_picard import NewtonPicard, NewtonPicardStep, write_modal_change
from rotor_exudyn.flight.trim import TrimTarget, pitch_harmonics
from rotor_exudyn.multibody.state import node_change, read_node_states
from rotor_exudyn.multibody.swashplate import read_plate_state, write_plate_state
from rotor_exudyn.multibody.tangent import CURRENT, StateChanges, differenced_on_write, read_along, read_state
from rotor_exudyn.multibody.tangent_share import TangentShare

# The corrected revolution that carries the rotor's tangent. Measured on counters 9017 / 8534 at
# 75 kg: along the first, 12 / 11 revolutions to periodic; along the second, 11 / 10. Linearised
# again three revolutions later, the map's multipliers agree to 3 digits.
LINEARISED_REVOLUTION = 2
# The plate's state written per unit unknown when differencing [m or rad; rates times Omega].
PLATE_WRITE_STEP = 1e-6
# Before the rotor's map is adopted, the modal FEM's corrects all 24 of the lead's modal directions
# (above 0.5 only: the same revolutions, 8534's last change 2.0e-3 instead of 1.3e-3, at the
# stopping test's 2e-3; measured).
FEM_SLOW_MULTIPLIER = 0.0


def written_fixed_point(monodromy: np.ndarray, round_trip: np.ndarray, change: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R^-1 r, R^-1 r + (R - A)^-1 A R^-1 r): the revolution just run and the fixed point, both
    from the revolution's start in written unknowns, for the map A (read per written), the round
    trip R (read per written, no time passing) and the change r read over the revolution (module
    doc). Writing their difference at the revolution's end makes the next revolution's change
    vanish to first order."""
    revolution = np.linalg.solve(round_trip, change)
    return revolution, revolution + np.linalg.solve(round_trip - monodromy, monodromy @ revolution)


class RotorNewtonPicard(NewtonPicard):
    """Newton-Picard on the rotor on the swashplate with its own linearised map (module doc)."""

    def __init__(self, formulation, revolution_map: RevolutionMap, linearised_revolution: int = LINEARISED_REVOLUTION):
        super().__init__(formulation, revolution_map, slow_multiplier=FEM_SLOW_MULTIPLIER)
        model = formulation.model
        if model.swashplate is None or self.followers is None:
            raise ValueError("the rotor's own map is for blades on the swashplate; a single blade has its own (NewtonPicard)")
        self._model, self._plate = model, model.swashplate
        self._rotor_revolution = linearised_revolution
        self._n = revolution_map.monodromy.shape[0]
        self._map: np.ndarray | None = None
        self._round_trip: np.ndarray | None = None
        self._passing: dict[int, np.ndarray] = {}
        self._plate_start: np.ndarray | None = None

    @property
    def unknowns(self) -> int:
        return self._n + 6

    # --- the revolution's hooks ------------------------------------------------------------

    def begin_revolution(self):
        hook = super().begin_revolution()
        self._plate_start = self._plate_state()
        if self._corrected != self._rotor_revolution:
            return hook
        processes = self._formulation.settings.processes
        self._formulation.carry_tangent(self._written_changes(), TangentShare(processes, self._shared_reads) if processes > 1 else None)
        self._passing = {}

        def observe(azimuth_deg: float) -> None:
            hook(azimuth_deg)
            self._read_passing(azimuth_deg)

        return observe

    def finish_revolution(self, loads: BladeLoads, target: TrimTarget, trim_jacobian: np.ndarray) -> NewtonPicardStep:
        if self._corrected == self._rotor_revolution:
            self._adopt(self._formulation.take_tangent(), self._formulation.shared_results)
        if self._map is None:
            return super().finish_revolution(loads, target, trim_jacobian)
        fem = self.lead.map
        lead_change, _ = self.lead.to_fixed_point()
        change = np.concatenate([lead_change, self._plate_state() - self._plate_start])
        revolution, fixed_point = written_fixed_point(self._map, self._round_trip, change)
        predicted = pitch_harmonics(loads.root_pitch_rad) + fem.pitch_state @ (self._round_trip @ fixed_point)[:self._n]
        step = np.linalg.solve(trim_jacobian, target.as_array() - predicted)
        control_angles = np.linalg.solve(fem.pitch_control, trim_jacobian @ step)
        control_effect = np.concatenate([fem.control @ control_angles, np.zeros(6)])
        fixed_point = fixed_point + np.linalg.solve(self._round_trip - self._map, control_effect)
        correction = fixed_point - revolution
        self.lead.write(correction[:self._n])
        self._write_plate(correction[self._n:])
        followers = {j: self._passing[j] @ fixed_point + fem.passing[j][1] @ control_angles for j in self.followers.steps}
        self.followers.write(followers, fem.basis, self._omega)
        return NewtonPicardStep(correction[:self._n], step, predicted)

    # --- the unknowns ------------------------------------------------------------------------

    def _plate_state(self) -> np.ndarray:
        return np.concatenate(read_plate_state(self._model.mbs, self._plate))

    def _write_plate(self, change: np.ndarray) -> None:
        model = self._model
        q, q_t = read_plate_state(model.mbs, self._plate)
        write_plate_state(model.mbs, self._plate, [b.base_node for b in model.blades], q + change[:3], q_t + change[3:],
                          model.mbs.systemData.GetTime(CURRENT), self._omega)

    def _write_unknowns(self, u: np.ndarray) -> None:
        """The lead's modal change u[:24], the followers' at their azimuths (the FEM's passing maps),
        the plate's u[24:]."""
        model, fem = self._model, self.lead.map
        z = u[:self._n]
        for blade, change in [(model.blades[0], z)] + [(b, fem.passing[j][0] @ z) for j, b in self.followers.blades_at_steps()]:
            axes = read_node_states(model.mbs, model.hub_node, blade.beam.nodes, blade.azimuth_offset_rad).axes
            write_modal_change(model.mbs, model.hub_node, blade.beam.nodes, blade.azimuth_offset_rad, fem.basis, change, axes, self._omega)
        self._write_plate(u[self._n:])

    def _step(self, j: int) -> float:
        """The size of unknown j written when differencing: the largest nodal DOF of a modal
        coordinate moves by the single blade's write step (rates: times Omega), the plate by
        ``PLATE_WRITE_STEP``."""
        if j < self._n:
            return self.lead.write_step(j)
        return PLATE_WRITE_STEP * (1.0 if j - self._n < 3 else self._omega)

    def _differenced(self, measure) -> np.ndarray:
        """``measure()`` per unit unknown written (``tangent.differenced_on_write``)."""
        def write(j, size):
            u = np.zeros(self.unknowns)
            u[j] = size
            self._write_unknowns(u)

        return differenced_on_write(self._model.mbs.systemData, write, [self._step(j) for j in range(self.unknowns)], measure)

    def _written_changes(self) -> StateChanges:
        """Exudyn's coordinate and velocity changes per unit unknown (accelerations unchanged)."""
        changes = self._differenced(lambda: np.concatenate(read_state(self._model.mbs.systemData)[:2]))
        half = changes.shape[0] // 2
        return StateChanges.of_motion(changes[:half], changes[half:])

    def _read(self, reference) -> np.ndarray:
        """The lead's modal change from its node states ``reference``, and the plate's state."""
        model = self._model
        lead = model.blades[0]
        now = read_node_states(model.mbs, model.hub_node, lead.beam.nodes, lead.azimuth_offset_rad)
        return np.concatenate([self.lead.modal(node_change(now, reference, self._omega), reference.axes), self._plate_state()])

    def _read_tangent(self, changes: StateChanges, rows: slice) -> np.ndarray:
        """The read (lead's modal change, plate) per tangent column, at the present state."""
        model = self._model
        lead = model.blades[0]
        base = read_node_states(model.mbs, model.hub_node, lead.beam.nodes, lead.azimuth_offset_rad)
        return read_along(model.mbs.systemData, changes, lambda: self._read(base)[rows])

    def _read_passing(self, azimuth_deg: float) -> None:
        """At the steps where the lead passes a follower's azimuth: the lead's modal changes per
        unknown, from the tangent carried so far (the per-step hook; the state is the step's start)."""
        step = self.followers.step_starting(azimuth_deg)
        if step in self.followers.steps:
            self._passing[step] = self._read_tangent(self._formulation.current_tangent, slice(0, self._n))

    def _shared_reads(self, changes: StateChanges) -> tuple[dict[int, np.ndarray], np.ndarray]:
        """In a forked copy carrying a share of the tangent (``multibody.tangent_share``), at the
        revolution's end: its passing reads and its columns of the map."""
        return self._passing, self._read_tangent(changes, slice(None))

    def _adopt(self, changes: StateChanges, shared: list) -> None:
        """The rotor's map and passing maps from the tangent carried along the revolution (this
        process's columns first, then each forked copy's, ``_shared_reads``), and the round trip."""
        maps, passings = [self._read_tangent(changes, slice(None))], [self._passing]
        for passing, columns in shared:
            maps.append(columns)
            passings.append(passing)
        self._map = np.hstack(maps)
        self._passing = {step: np.hstack([passing[step] for passing in passings]) for step in self._passing}
        lead = self._model.blades[0]
        start = read_node_states(self._model.mbs, self._model.hub_node, lead.beam.nodes, lead.azimuth_offset_rad)
        self._round_trip = self._differenced(lambda: self._read(start))
        multipliers = np.linalg.eigvals(self._map @ np.linalg.inv(self._round_trip))
        self.multipliers, self.map_source = multipliers[np.argsort(-np.abs(multipliers))], "rotor on the plate (linearised)"
