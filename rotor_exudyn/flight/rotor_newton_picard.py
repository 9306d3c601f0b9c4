"""Newton-Picard for the four-blade rotor on the swashplate: every blade and the plate corrected
every quarter revolution.

Four identical blades a quarter revolution apart have a periodic state that repeats every quarter
revolution with the blades relabelled: the blade in azimuth slot s (0, 90, 180, 270 deg at the
quarter's end) takes the state the blade before it had in that slot a quarter earlier. So the
periodic state is a fixed point of the *quarter map*, the rotor integrated over a quarter and read
slot by slot, in 102 unknowns: each slot's 24 FEM modal coordinates (``flight.newton_picard``:
the nodes' displacements and rotations projected on the modal FEM's modes) and the plate's state
p = (q, q'). Every blade is an unknown: the plate's modes (9-12/rev in the fixed frame) move the
blades in cyclic patterns, which no set of blades copied from one lead can hold. Corrected once a
revolution with blade 1 leading and the others copied from it, the servo loads' change fell only
by the plate's own 0.18-0.25 a revolution, and counter 9017 needed 11-12 revolutions; corrected
every quarter with every blade, 9 (measured, docs/periodic_solution.md).

The first quarter at the rotor's own damping (after ``SETTLING_REVOLUTIONS`` of settling) carries
the tangent of the whole rotor for the 102 unknowns (``multibody.tangent``). Its end gives

    M   the unknowns' changes read at the quarter's end per unknown written at its start,
    R   the round trip: what is read per unknown written, no time passing (the write turns the
        sections, the read projects the nodes' motion, ``rotor_newton_picard.written_fixed_point``).

At the end of that quarter and of every one after it, with r the change read slot by slot over
the quarter, y = (R - M)^-1 M R^-1 r is written, which makes the next quarter's change vanish to
first order. The trim steps the servo extensions after every revolution on blade 1's measured root
pitch; the quarters after a step take the fixed point's move with the rest. Every step is
integrated as the march's (generalized-alpha at spectral radius 0.8), so the periodic state is
the march's.
"""
from __future__ import annotations

import numpy as np

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.flight.newton_picard import SETTLING_REVOLUTIONS, ModalCoordinates, NewtonPicardStep, write_modal_change
from rotor_exudyn.flight.trim import TrimTarget, pitch_harmonics
from rotor_exudyn.multibody.state import NodeStates, node_change, read_node_states
from rotor_exudyn.multibody.swashplate import read_plate_state, write_plate_state
from rotor_exudyn.multibody.tangent import CURRENT, StateChanges, differenced_on_write, read_along, written_changes
from rotor_exudyn.multibody.tangent_share import TangentShare

# Corrections a revolution: the four-blade rotor repeats itself every quarter revolution.
QUARTERS = 4
# The plate's state written per unit unknown when differencing [m or rad; rates times Omega].
PLATE_WRITE_STEP = 1e-6


def written_fixed_point(monodromy: np.ndarray, round_trip: np.ndarray, change: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R^-1 r, R^-1 r + (R - A)^-1 A R^-1 r): the interval just run and the fixed point, both from
    the interval's start in written unknowns, for the map A (read per written), the round trip R
    (read per written, no time passing) and the change r read over the interval (module doc).
    Writing their difference at the interval's end makes the next interval's change vanish to
    first order."""
    run = np.linalg.solve(round_trip, change)
    return run, run + np.linalg.solve(round_trip - monodromy, monodromy @ run)


class RotorNewtonPicard:
    """Quarter-revolution Newton-Picard on the rotor on the swashplate (module doc)."""

    settling_revolutions = SETTLING_REVOLUTIONS

    def __init__(self, formulation, coordinates: ModalCoordinates):
        """``coordinates``: the modal FEM's modes of the blade (``fem.formulation.modal_basis``)."""
        model = formulation.model
        if model.swashplate is None or len(model.blades) != QUARTERS:
            raise ValueError(f"the quarter map is for {QUARTERS} blades on the swashplate; a single blade has its own "
                             "(NewtonPicard)")
        self._formulation, self._model, self._plate = formulation, model, model.swashplate
        self._omega = model.case.rotor.omega_rad_s
        offsets = sorted(np.mod(np.round(np.degrees([b.azimuth_offset_rad for b in model.blades]), 9), 360.0))
        if not np.allclose(np.diff(offsets), 360.0 / QUARTERS):
            raise ValueError(f"the quarter map needs the blades {360 / QUARTERS:g} deg apart, not at {offsets} deg")
        for blade in model.blades:
            coordinates.check_blade(blade)
        self._coordinates = coordinates
        self._n = coordinates.count
        self._map: np.ndarray | None = None
        self._round_trip: np.ndarray | None = None
        self._correction: np.ndarray | None = None
        self._previous: tuple[dict[int, NodeStates], np.ndarray] | None = None
        self.multipliers: np.ndarray = np.array([])
        self.map_source = "rotor on the plate, quarter revolution (not yet linearised)"
        formulation.correct_within_revolutions(QUARTERS, self._quarter_end)

    @property
    def unknowns(self) -> int:
        return QUARTERS * self._n + 6

    # --- the pipeline's hooks ----------------------------------------------------------------

    def begin_revolution(self):
        """Before a revolution at the rotor's own damping; the first carries the quarter's tangent."""
        if self._previous is None:
            self._previous = self._read()
        if self._map is None:
            processes = self._formulation.settings.processes
            # A forked copy carrying a share of the columns reads them at the quarter's end.
            share = TangentShare(processes, self._map_columns) if processes > 1 else None
            self._formulation.carry_tangent(self._written_changes(), share)
        return None

    def finish_revolution(self, loads: BladeLoads, target: TrimTarget, trim_jacobian: np.ndarray) -> NewtonPicardStep:
        """The control step on blade 1's measured root pitch (the corrections are made at the quarters'
        ends; the step's pitch is the measured one, not a prediction)."""
        measured = pitch_harmonics(loads.root_pitch_rad)
        step = np.linalg.solve(trim_jacobian, target.as_array() - measured)
        correction = np.zeros(self.unknowns) if self._correction is None else self._correction
        return NewtonPicardStep(correction, step, measured)

    def _quarter_end(self) -> None:
        """The formulation's hook after every quarter: nothing while settling; the map adopted at
        the end of the first nominal quarter; the correction written from then on."""
        if self._previous is None:
            return
        if self._map is None:
            self._adopt(self._formulation.take_tangent(), self._formulation.shared_results)
        change = self._read_relative(self._previous)
        run, fixed_point = written_fixed_point(self._map, self._round_trip, change)
        self._correction = fixed_point - run
        self._write(self._correction)
        self._previous = self._read()

    # --- the unknowns ------------------------------------------------------------------------

    def _slots(self) -> dict[int, object]:
        """The blade in each azimuth slot now (slot s at s 90 deg)."""
        t = self._model.mbs.systemData.GetTime(CURRENT)
        slots = {}
        for blade in self._model.blades:
            slots[int(round((self._omega * t + blade.azimuth_offset_rad) / (2.0 * np.pi / QUARTERS))) % QUARTERS] = blade
        return slots

    def _read(self) -> tuple[dict[int, NodeStates], np.ndarray]:
        """Each slot's blade's node states, and the plate's state."""
        model = self._model
        states = {s: read_node_states(model.mbs, model.hub_node, b.beam.nodes, b.azimuth_offset_rad)
                  for s, b in self._slots().items()}
        return states, np.concatenate(read_plate_state(model.mbs, self._plate))

    def _read_relative(self, reference) -> np.ndarray:
        """The unknowns' change from ``reference`` (a ``_read``), slot by slot."""
        states, plate = self._read()
        before, plate_before = reference
        modal = [self._coordinates.modal(node_change(states[s], before[s], self._omega), before[s].axes)
                 for s in range(QUARTERS)]
        return np.concatenate(modal + [plate - plate_before])

    def _write(self, u: np.ndarray) -> None:
        """Slot s's modal change u[24 s:24 (s + 1)] into its blade, the plate's u[96:]."""
        model = self._model
        for s, blade in self._slots().items():
            axes = read_node_states(model.mbs, model.hub_node, blade.beam.nodes, blade.azimuth_offset_rad).axes
            write_modal_change(model.mbs, model.hub_node, blade.beam.nodes, blade.azimuth_offset_rad, self._coordinates.basis,
                               u[s * self._n:(s + 1) * self._n], axes, self._omega)
        q, q_t = read_plate_state(model.mbs, self._plate)
        plate = u[QUARTERS * self._n:]
        write_plate_state(model.mbs, self._plate, [b.base_node for b in model.blades], q + plate[:3], q_t + plate[3:],
                          model.mbs.systemData.GetTime(CURRENT), self._omega)

    def _step(self, j: int) -> float:
        """The size of unknown j written when differencing: a modal coordinate's largest nodal DOF
        moves by the single blade's write step (rates: times Omega), the plate by ``PLATE_WRITE_STEP``."""
        blade_unknowns = QUARTERS * self._n
        if j < blade_unknowns:
            return self._coordinates.write_step(j % self._n)
        return PLATE_WRITE_STEP * (1.0 if j - blade_unknowns < 3 else self._omega)

    def _write_unknown(self, j: int, size: float) -> None:
        """Unknown j alone, of ``size``, written (the differencing's write)."""
        u = np.zeros(self.unknowns)
        u[j] = size
        self._write(u)

    def _differenced(self, measure) -> np.ndarray:
        """``measure()`` per unit unknown written (``tangent.differenced_on_write``)."""
        return differenced_on_write(self._model.mbs.systemData, self._write_unknown, [self._step(j) for j in range(self.unknowns)],
                                    measure)

    def _written_changes(self) -> StateChanges:
        """Exudyn's coordinate and velocity changes per unit unknown (``tangent.written_changes``)."""
        return written_changes(self._model.mbs.systemData, self._write_unknown, [self._step(j) for j in range(self.unknowns)])

    def _map_columns(self, changes: StateChanges) -> np.ndarray:
        """The quarter map's columns: ``changes`` at the quarter's end, read slot by slot."""
        end = self._read()
        return read_along(self._model.mbs.systemData, changes, lambda: self._read_relative(end))

    def _adopt(self, changes: StateChanges, shared: list) -> None:
        """The quarter map (this process's columns first, then each forked copy's) and the round trip."""
        self._map = np.hstack([self._map_columns(changes), *shared])
        end = self._read()
        self._round_trip = self._differenced(lambda: self._read_relative(end))
        quarter = np.linalg.eigvals(self._map @ np.linalg.inv(self._round_trip))
        per_revolution = quarter ** QUARTERS
        self.multipliers = per_revolution[np.argsort(-np.abs(per_revolution))]
        self.map_source = "rotor on the plate, quarter revolution (linearised)"
