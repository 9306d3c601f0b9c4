"""The multibody rotor as a formulation of the flight pipeline (``rotor_exudyn.flight.pipeline``).

``MultibodyFormulation.advance_revolution`` integrates one revolution with Exudyn's implicit
generalized-alpha solver. The solver is initialised once and stepped revolution by revolution
(``MainSolverImplicitSecondOrder.SolveSteps`` between moving start and end times), so the
integration is exactly one continuous march: the algorithmic accelerations and the Jacobian carry
over from one revolution to the next (measured: the same loads to 2e-12 relative as a single
``SolveDynamic`` call, at the same cost). Between revolutions the pipeline may change the controls
and the settling damping. A revolution may carry changes of its start state along
(``carry_tangent``, ``multibody.tangent``): it is then stepped one step at a time (the same steps;
after a quarter revolution the coordinates differ from a march in one call by 1e-7 of the largest,
measured at Newton's tolerance 1e-10). A revolution may also be integrated in equal parts with a
hook after each (``correct_within_revolutions``), where a corrector may write the state; a tangent
is then carried along the next part only.

Generalized-alpha with spectral radius 0.8 by default: without numerical dissipation the Newton
iterations diverge after a few revolutions.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import exudyn as exu

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.analysis.servo_loads import ServoLoads
from rotor_exudyn.flight.solution import FlightSettings, FormulationFailure
from rotor_exudyn.flight.trim import TrimTarget, pitch_link_first_guess, pitch_link_trim_jacobian
from rotor_exudyn.multibody.blade import blade_geometry
from rotor_exudyn.multibody.loads import BladeInputs, ServoControl, make_pre_step, nodal_load_map
from rotor_exudyn.multibody.outputs import interpolation_matrix, root_angles, station_moments
from rotor_exudyn.multibody.rotor import RotorModel, precone_rotation, stiffness_damping_factor
from rotor_exudyn.multibody.tangent import StateChanges, read_state, step_tangent
from rotor_exudyn.multibody.tangent_share import TangentShare, can_share, carry_shared
from rotor_exudyn.swashplate.dynamics import servo_loads_from_motion
from rotor_exudyn.swashplate.seven_dof import build_coupled_model, servo_pitch_jacobian


@dataclass(frozen=True)
class MultibodySolverSettings:
    """Exudyn's time integration settings (the march itself is ``FlightSettings``)."""

    spectral_radius: float = 0.8
    newton_relative_tolerance: float = 1e-5
    newton_max_iterations: int = 25


class MultibodyFormulation:
    """A ``RotorModel`` under ``BladeInputs``, marched revolution by revolution (module doc).

    The controls are the pitch-link base heights z_b(psi) = z_0 + z_1c cos psi + z_1s sin psi [m].
    """

    name = "multibody"
    control_unit = "m"

    def __init__(self, model: RotorModel, inputs: BladeInputs, settings: FlightSettings,
                 solver: MultibodySolverSettings = MultibodySolverSettings()):
        if model.case.rotor.omega_rad_s <= 0.0:
            raise ValueError("the periodic march needs a rotating rotor (omega_rad_s > 0)")
        self.model, self.inputs, self.settings = model, inputs, settings
        self.period_s = 2.0 * np.pi / model.case.rotor.omega_rad_s
        self.step_s = self.period_s / settings.steps_per_rev
        case = model.case
        geometry_B = blade_geometry(case.blade.sections, case.blade.elements, case.tip, model.options.swept_elements)
        stations_m = np.asarray(settings.stations_r_over_R) * case.rotor.radius_m
        self._reader = _RevolutionReader(model, geometry_B, stations_m, settings.steps_per_rev)
        load_maps = [nodal_load_map(blade.beam.geometry, case.blade.sections) for blade in model.blades]
        self._on_azimuth = None
        model.mbs.SetPreStepUserFunction(
            make_pre_step(model, inputs, load_maps, self._observe, settings.ramp_revolutions * self.period_s)
        )
        self._simulation = _simulation_settings(settings, solver, self.period_s, self.step_s)
        if model.swashplate is not None and model.swashplate.coupling.mass_kg == 0.0:
            # A massless plate has no accelerations to start from (its mass matrix is zero).
            self._simulation.timeIntegration.generalizedAlpha.computeInitialAccelerations = False
        self._solver = exu.MainSolverImplicitSecondOrder()
        self._initialised = self._closed = False
        self._revolution = 0
        plate = model.swashplate
        if plate is not None and not isinstance(inputs.control, ServoControl):
            raise ValueError("a rotor on a swashplate is controlled by its servo extensions (ServoControl)")
        self._servo_jacobian = None if plate is None else servo_pitch_jacobian(
            build_coupled_model(plate.coupling.params, plate.coupling.mass_kg, plate.coupling.rotation_terms))
        self.last_servo_loads: ServoLoads | None = None
        self._settling: float | None = None   # build_rotor leaves the nominal damping in place
        self._tangent: StateChanges | None = None
        self._share: TangentShare | None = None
        self.shared_results: list = []
        self._parts, self._on_part_end = 1, None

    # --- the Formulation protocol ----------------------------------------------------------

    def initial_controls(self, target: TrimTarget) -> np.ndarray:
        if self._servo_jacobian is not None:
            # The 7-DOF model's servo extensions for the target root pitch without airloads.
            return np.linalg.solve(self._servo_jacobian, target.as_array())
        if self.model.blades[0].base_constraint is None:
            return np.zeros(3)
        return pitch_link_first_guess(target, self.model.blades[0].horn_arm_m)

    def trim_jacobian(self, loads: BladeLoads) -> np.ndarray:
        if self._servo_jacobian is not None:
            return self._servo_jacobian
        return pitch_link_trim_jacobian(loads.psi_rad, loads.root_pitch_rad, self.model.blades[0].horn_arm_m)

    def advance_revolution(self, controls, settling_ratio, on_azimuth=None) -> tuple[BladeLoads, ...]:
        mbs = self.model.mbs
        self.inputs.control.set(controls)
        if settling_ratio != self._settling:
            _set_damping(self.model, settling_ratio)
            self._settling = settling_ratio
        self._on_azimuth = on_azimuth
        if self._closed:
            raise RuntimeError("the formulation's solver was finished (close): a new start would lose the integrator's state")
        if not self._initialised:
            self._solver.InitializeSolver(mbs, self._simulation)
            self._initialised = True
        k = self._revolution
        self._solver.it.startTime = k * self.period_s
        self._solver.it.endTime = (k + 1) * self.period_s
        try:
            success = self._solve_revolution(mbs)
            error = ""
        except Exception as failure:   # Exudyn raises (its own types) or returns False on Newton failure
            # Ctrl-C surfaces inside the pre-step user function, which Exudyn wraps in its ModelError.
            if "KeyboardInterrupt" in str(failure):
                raise KeyboardInterrupt from None
            success, error = False, f": {' '.join(str(failure).split())}"
        if not success:
            if not error:
                error = f": {self._solver.GetErrorString().strip()}"
            t_fail = float(self._solver.it.currentTime)
            raise FormulationFailure(
                f"Newton failed at t = {t_fail:.5f} s, azimuth {np.degrees(t_fail / self.period_s * 2.0 * np.pi) % 360.0:.1f} deg "
                f"(revolution {k + 1}){error}"
            )
        self._revolution = k + 1
        if self.model.swashplate is not None:
            self.last_servo_loads = self._reader.servo_loads(mbs, k * self.period_s, self.step_s, controls)
        return self._reader.revolution(mbs, k * self.period_s, self.step_s)

    def close(self) -> None:
        """Finish with Exudyn's solver. With threads its task manager, which is global, would still
        run when the next model starts (Exudyn then warns and stops it). The formulation cannot
        march after this."""
        if self._initialised and not self._closed:
            self._solver.FinalizeSolver(self.model.mbs, self._simulation)
        self._closed = True

    def restart_with_consistent_accelerations(self, t: float | None = None) -> None:
        """Restart the integrator from the present state with accelerations consistent with it: the
        state becomes the system's initial state and the solver recomputes its initial accelerations
        (and generalized-alpha's algorithmic accelerations with them), at time ``t`` or where the
        integrator stands. The only way to start two marches from the same integrator state: the
        algorithmic accelerations cannot be set from Python."""
        mbs, solver = self.model.mbs, self._solver
        data, current, initial = mbs.systemData, exu.ConfigurationType.Current, exu.ConfigurationType.Initial
        t = float(solver.it.currentTime) if t is None else t
        data.SetODE2Coordinates(data.GetODE2Coordinates(current), initial)
        data.SetODE2Coordinates_t(data.GetODE2Coordinates_t(current), initial)
        data.SetAECoordinates(data.GetAECoordinates(current), initial)
        data.SetTime(t, initial)
        solver.InitializeSolverInitialConditions(mbs, self._simulation)
        solver.it.currentTime = t
        data.SetTime(t, current)

    @property
    def threads_used(self) -> int:
        """The threads Exudyn's solver ran with (``FlightSettings.threads``, once it has run)."""
        return int(self._solver.output.numberOfThreadsUsed)

    def correct_within_revolutions(self, parts: int, on_part_end) -> None:
        """Integrate every revolution in ``parts`` equal parts and call ``on_part_end()`` after
        each (the state is the part's end; the hook may write it)."""
        if parts < 1 or self.settings.steps_per_rev % parts:
            raise ValueError(f"{self.settings.steps_per_rev} steps a revolution do not split into {parts} equal parts")
        self._parts, self._on_part_end = parts, on_part_end

    def carry_tangent(self, changes: StateChanges, share: TangentShare | None = None) -> None:
        """Carry ``changes`` of the state at the start of the next revolution (or of its next
        part, ``correct_within_revolutions``) along it (``multibody.tangent``); ``take_tangent``
        then returns them at its end. With ``share``
        forked copies of the process carry the later columns (``multibody.tangent_share``):
        ``take_tangent`` returns this process's first share, ``shared_results`` the copies'."""
        self._tangent, self._share, self.shared_results = changes, share, []

    @property
    def current_tangent(self) -> StateChanges | None:
        """The changes carried so far in this revolution (at the start of the step now running)."""
        return self._tangent

    def take_tangent(self) -> StateChanges:
        """The changes carried along the last revolution (or part), at its end."""
        if self._tangent is None:
            raise RuntimeError("take_tangent without carry_tangent before the revolution")
        changes, self._tangent = self._tangent, None
        return changes

    def _solve_revolution(self, mbs) -> bool:
        """The solver's steps from its start to its end time (a revolution), part by part with
        the hook after each (``correct_within_revolutions``)."""
        if self._parts == 1:
            return self._solve_part(mbs)
        solver = self._solver
        start, end = solver.it.startTime, solver.it.endTime
        part_s = (end - start) / self._parts
        for k in range(self._parts):
            solver.it.startTime, solver.it.endTime = start + k * part_s, start + (k + 1) * part_s
            if not self._solve_part(mbs):
                return False
            self._on_part_end()
        solver.it.startTime, solver.it.endTime = start, end
        return True

    def _solve_part(self, mbs) -> bool:
        """The solver's steps from its start to its end time in one call; with a tangent to carry,
        one step at a time (its columns shared with forked copies if asked)."""
        solver = self._solver
        if self._tangent is None:
            return solver.SolveSteps(mbs, self._simulation)
        share, self._share = self._share, None
        # Forking a process whose Exudyn runs threads would copy a task manager without its threads.
        if share is None or share.processes == 1 or not can_share() or self.settings.threads > 1:
            return self._carry_along(mbs, self._tangent) is not None
        self._tangent, self.shared_results = carry_shared(self._tangent, share, lambda part: self._carry_along(mbs, part))
        return self._tangent is not None

    def _carry_along(self, mbs, changes: StateChanges) -> StateChanges | None:
        """The solver's steps one by one, carrying ``changes``: them at the end, or None if a step failed."""
        solver = self._solver
        self._tangent = changes
        start, end = solver.it.startTime, solver.it.endTime
        for i in range(int(round((end - start) / self.step_s))):
            begin = read_state(mbs.systemData)
            solver.it.startTime, solver.it.endTime = start + i * self.step_s, start + (i + 1) * self.step_s
            if not solver.SolveSteps(mbs, self._simulation):
                return None
            self._tangent = step_tangent(solver, mbs, self._simulation, self.step_s, begin, self._tangent,
                                         self.model.span_dampings, self.model.hub_angle_coordinate)
        solver.it.startTime, solver.it.endTime = start, end
        return self._tangent

    @property
    def newton_iterations_per_step(self) -> float:
        # Exudyn counts Newton iterations over the whole march but restarts its step index with
        # every stepped revolution: divide by the steps of all revolutions.
        steps = self._revolution * self.settings.steps_per_rev
        return float(self._solver.it.newtonStepsCount / steps) if steps else float("nan")

    # -----------------------------------------------------------------------------------------

    def _observe(self, mbs, t) -> bool:
        if self._on_azimuth is not None:
            self._on_azimuth((t / self.period_s % 1.0) * 360.0)
        return True


def _set_damping(model: RotorModel, settling_ratio: float | None) -> None:
    """Nominal damping plus settling damping; nominal only for None.

    Settling adds ``settling_ratio`` of critical to the rigid lag mode (through the span dampers)
    and stiffness-proportional damping of that ratio at 5/rev to the elastic modes. No extra flap
    damping: a heavily damped flap acts as a clamp, and the clamped blade has a lightly damped
    cantilever flap mode near 1/rev that rings instead (measured); the lag mode is far from 1/rev.
    """
    mbs, omega = model.mbs, model.case.rotor.omega_rad_s
    beta = stiffness_damping_factor(model.case, model.options)
    if settling_ratio is not None:
        beta += 2.0 * settling_ratio / (5.0 * omega)
    model.set_span_damping(settling_ratio or 0.0)
    for blade in model.blades:
        blade.structural_dampers.set_beta(mbs, beta)


def _simulation_settings(settings: FlightSettings, solver: MultibodySolverSettings, period: float, h: float) -> exu.SimulationSettings:
    simulation = exu.SimulationSettings()
    integration = simulation.timeIntegration
    # The step size is fixed by these two; the solver is then stepped one revolution at a time.
    integration.numberOfSteps = settings.steps_per_rev * settings.max_revolutions
    integration.endTime = period * settings.max_revolutions
    integration.generalizedAlpha.spectralRadius = solver.spectral_radius
    integration.verboseMode = 0
    # Measured (docs/multibody_model.md): one Jacobian per step and a 1e-5 relative tolerance need
    # 2.6 iterations per step against 3.3 at 1e-6 and 4.0 at 1e-8, and move the harmonics of the
    # 8534 loads by at most 5e-4 against 1e-8, well inside the 2e-3 periodicity tolerance.
    integration.newton.relativeTolerance = solver.newton_relative_tolerance
    integration.newton.maxIterations = solver.newton_max_iterations
    integration.newton.modifiedNewtonJacUpdatePerStep = True
    integration.adaptiveStep = False
    simulation.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    simulation.parallel.numberOfThreads = int(settings.threads)
    simulation.solution.file.write = False
    simulation.solution.sensors.writePeriod = 0.5 * h
    simulation.show.computationTime = False
    return simulation


def pitch_link_tension(force_vectors: np.ndarray) -> np.ndarray:
    """Scalar pitch-link load, tension + [N], from Exudyn's spring-damper force vectors (n, 3).

    Exudyn reports f v, with f the spring force (tension +) and v the unit vector from marker 0
    (the base) to marker 1 (the horn). The link runs upwards from its base (by construction, and it
    stays within far less than 90 deg of vertical), so the sign of f is the sign of the z component.
    """
    return np.sign(force_vectors[:, 2]) * np.linalg.norm(force_vectors, axis=1)


class _RevolutionReader:
    """Turns the sensors' stored data of one revolution into ``BladeLoads``."""

    def __init__(self, model: RotorModel, geometry_B, station_r_m, steps_per_rev):
        self.model = model
        self.steps = steps_per_rev
        self.station_r_m = station_r_m
        positions = geometry_B.node_positions_m
        mid_r = np.linalg.norm(0.5 * (positions[:-1, :2] + positions[1:, :2]), axis=1)
        self.to_stations = interpolation_matrix(mid_r, station_r_m)
        self.root_twist_B = geometry_B.node_rotations[0]
        self.precone = precone_rotation(model.case.rotor.precone_rad)

    def revolution(self, mbs, t_start, h) -> tuple[BladeLoads, ...]:
        return tuple(self._blade(mbs, blade, t_start, h) for blade in self.model.blades)

    def servo_loads(self, mbs, t_start, h, extensions_m) -> ServoLoads:
        """The servo loads of the revolution, ordered by blade 1's azimuth from 0."""
        plate = self.model.swashplate
        q = self._rows(mbs, plate.coordinates_sensor, t_start, h)
        q_dot = self._rows(mbs, plate.velocities_sensor, t_start, h)
        order, psi = self._azimuth_order(q[:, 0], 0.0)
        loads = servo_loads_from_motion(plate.dynamics, q[:, 1:4], q_dot[:, 1:4], extensions_m)
        # The link's force on its base, global z = hub z: the upward pull the base passes to the plate.
        pull = np.column_stack([self._rows(mbs, blade.pitch_link_force_sensor, t_start, h)[:, 3] for blade in self.model.blades])
        return ServoLoads(psi_rad=psi, loads_N=loads[order], pitch_link_pull_N=pull[order])

    def _azimuth_order(self, t, azimuth_offset_rad):
        """(order, psi): the samples sorted by the blade's azimuth from 0 on the integer step grid
        (the floating-point mod(psi, 2 pi) of psi = 2 pi k may come out as 2 pi - eps, which would
        shift the whole revolution by one sample, 1 deg of phase)."""
        omega = self.model.case.rotor.omega_rad_s
        step = np.rint((omega * t + azimuth_offset_rad) / (2.0 * np.pi) * self.steps).astype(int) % self.steps
        order = np.argsort(step, kind="stable")
        return order, 2.0 * np.pi * step[order] / self.steps

    def _rows(self, mbs, sensor, t_start, h):
        """The samples t_start + h, ..., t_start + T: the states the revolution's steps computed,
        all under the controls and damping of that revolution (each once: the solver writes the
        sensors again when it is stepped on, so a boundary time can appear twice)."""
        data = mbs.GetSensorStoredData(sensor)
        times = data[:, 0]
        first = int(np.searchsorted(times, t_start + 0.75 * h, side="left"))
        last = int(np.searchsorted(times, t_start + self.steps * h + 0.25 * h, side="left"))
        rows = data[first:last]
        _, unique = np.unique(np.rint((rows[:, 0] - t_start) / h).astype(int), return_index=True)
        rows = rows[unique]
        if len(rows) != self.steps:
            raise RuntimeError(f"sensor {sensor}: {len(rows)} samples in the revolution from t = {t_start} s, expected {self.steps}")
        return rows

    def _blade(self, mbs, blade, t_start, h) -> BladeLoads:
        omega = self.model.case.rotor.omega_rad_s
        rotation_rows = self._rows(mbs, blade.root_rotation_sensor, t_start, h)
        t = rotation_rows[:, 0]
        psi = omega * t + blade.azimuth_offset_rad
        flap, lag, pitch = root_angles(rotation_rows[:, 1:].reshape(-1, 3, 3), psi, self.root_twist_B, self.precone)
        link = (
            pitch_link_tension(self._rows(mbs, blade.pitch_link_force_sensor, t_start, h)[:, 1:4])
            if blade.pitch_link_force_sensor is not None else np.zeros_like(t)
        )
        # Section moment = elastic part (the element's resultant) + viscous part (its structural damper).
        torques = np.array([self._rows(mbs, s, t_start, h)[:, 1:4] + self._rows(mbs, d, t_start, h)[:, 1:4]
                            for s, d in zip(blade.element_moment_sensors, blade.damper_moment_sensors)])
        flap_m, chord_m, torsion_m = station_moments(torques, self.to_stations)
        order, psi_sorted = self._azimuth_order(t, blade.azimuth_offset_rad)
        return BladeLoads(
            psi_rad=psi_sorted,
            root_flap_rad=flap[order], root_lag_rad=lag[order], root_pitch_rad=pitch[order],
            pitch_link_N=link[order], station_r_over_R=self.station_r_m / self.model.case.rotor.radius_m,
            flap_moment_Nm=flap_m[:, order], chord_moment_Nm=chord_m[:, order], torsion_Nm=torsion_m[:, order],
        )
