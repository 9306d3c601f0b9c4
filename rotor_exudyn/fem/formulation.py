"""The classical FEM blade as a formulation of the flight pipeline, full or modal.

The seed paper's classical formulation: one blade in the rotating frame, moderate deflection, and

* the equivalent root torsion spring K_c of pitch link and controls, whose base is the control
  angle theta_c(psi) = theta_0 + theta_1c cos psi + theta_1s sin psi (the formulation's controls,
  trimmed to the root-pitch targets): the generalised load K_c theta_c(t) on the root pitch;
* the lag-damper force as a concentrated load F(psi) u_d at the undeformed damper attachment,
  along the undeformed damper line u_d (blade point to hub point);
* airloads per unit span at the Gauss points, in the section frame rotated by the current section
  pitch (follower loads: the HHT load function sees the state). Outboard of the sweep start the
  FEM's elastic axis is straight while the loads act on the swept one, (r - r_s) tan(Lambda) aft:
  the normal force there adds the moment f_z times that (negative) offset about the straight axis,
  as the sweep adds the c.g. offset (``fem.mesh``);
* the flap and lag damping of ``flight.damping`` on the Gauss points (c_j = c x_j w_j, calibrated
  on this discretisation's own rigid hinge modes), structural damping on the strain rates,
  beta K_U(q) q. (``integrate.FullSystem.set_damping``), root dampers;
* pitch-link load P = K_c (phi_root - theta_c) / a from the control-spring moment and the horn arm.

Full: the nonlinear FEM (``integrate.FullSystem``) about the steady state. Modal: the first n
coupled modes of the system linearised about the same steady state (``reduction.ModalModel``),
plus the static correction vectors of the two concentrated inputs, the control moment on the root
spring and the damper force (``reduction.static_corrections``: 10 modes alone hold 40 % of the
root-pitch flexibility, and the trimmed controls and pitch-link load came out several times too
large without them); the modal system keeps the loads' dependence on the state (follower airloads) but its coefficients are
constant: the rotation of the principal axes with the cyclic pitch is lost, and the comparison with
the full FEM measures what that costs (docs/fem_formulation.md).

Both start from rest at the steady state under the centrifugal load, the collective control and the
azimuth-mean of the airloads and damper force, and ramp the periodic part in over
``ramp_revolutions`` (``flight.section_loads.ramp_factor``).
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.fem.assembly import assemble_matrix
from rotor_exudyn.fem.element import strain_arrays
from rotor_exudyn.fem.integrate import FullSystem, HhtStepper, IntegrationError
from rotor_exudyn.fem.loads import concentrated_load, pitch_link_load_N, sectional_loads
from rotor_exudyn.fem.mesh import FIELD, sweep_offset_m
from rotor_exudyn.fem.model import FemModel, build_model
from rotor_exudyn.fem.modes import linearise
from rotor_exudyn.fem.reduction import ModalModel, modal_model
from rotor_exudyn.fem.static import SteadyState, steady_state
from rotor_exudyn.flight.damping import distributed_dampers, rigid_hinge_modes
from rotor_exudyn.flight.section_loads import SectionAirloads, ramp_factor
from rotor_exudyn.flight.solution import FlightSettings, FormulationFailure
from rotor_exudyn.flight.trim import TrimTarget, pitch_harmonics
from rotor_exudyn.inputs import RotorCase
from rotor_exudyn.inputs.damping import DampingSpec

# Azimuths over which the steady (mean) airloads are averaged for the steady state.
MEAN_AZIMUTHS = 72
# Settling adds stiffness-proportional damping of the settling ratio at this frequency [per rev],
# as the multibody model does.
SETTLING_FREQUENCY_PER_REV = 5.0


@dataclass(frozen=True)
class FemSolverSettings:
    """Discretisation and integration of the FEM formulation.

    modes : None for the full nonlinear FEM, n for the modal FEM with the first n coupled modes
    elements : element count (None: the blade file's)
    alpha : HHT parameter in [-1/3, 0]
    newton_tolerance : Newton residual relative to the step's largest force term; on counter 8534
        1e-5 moves every station load and the pitch-link load by at most 1.5e-6 of its group's peak
        to peak against 1e-7, with 2.01 Newton corrections per step over the march against 2.71
        (3e-5 and 1e-4: 1.95, 1.91)
    """

    modes: int | None = None
    elements: int | None = None
    alpha: float = -0.1
    newton_tolerance: float = 1e-5


@dataclass(frozen=True)
class FemInputs:
    """What drives the FEM blade: airloads (or None) and the lag-damper force F(psi), tension + [N]."""

    airloads: SectionAirloads | None = None
    damper_force_N: Callable[[float], float] | None = None


@dataclass(frozen=True, eq=False)
class PointMaps:
    """Rows of the global DOF vector that give u, v, w and phi at every Gauss point: (P, N) each."""

    u: np.ndarray
    v: np.ndarray
    w: np.ndarray
    phi: np.ndarray


def point_maps(model: FemModel) -> PointMaps:
    """The (P, N) maps from q to the displacements at the Gauss points (``model.points`` order)."""
    mesh = model.mesh
    n, g = mesh.gauss_x_m.shape
    maps = {}
    for name in ("u", "v", "w", "phi"):
        rows = np.zeros((n * g, mesh.dof_count))
        for e in range(n):
            rows[e * g:(e + 1) * g][:, mesh.element_dofs[e]] = mesh.field_map[e, :, FIELD[name], :]
        maps[name] = rows
    return PointMaps(**maps)


def span_damping_matrices(model: FemModel) -> tuple[np.ndarray, np.ndarray]:
    """(C_flap, C_lag) (N, N) of unit damping ratio: the span dampers of ``flight.damping`` on the
    Gauss points, each calibrated to give its rigid hinge mode 100 % of critical (scale linearly)."""
    points, root = model.points, model.root
    hinge = model.mesh.node_x_m[0] if root.kind == "articulated" else 0.0
    springs = dict(zip(root.spring_dofs.tolist(), root.spring_Nm_per_rad.tolist()))
    modes = rigid_hinge_modes(points.x_m, points.mass_kg_per_m * points.weight_m, hinge, model.omega_rad_s,
                              springs.get(model.mesh.node_dof(0, "w_slope"), 0.0),
                              springs.get(model.mesh.node_dof(0, "v_slope"), 0.0))
    maps = point_maps(model)
    # Flap dampers act along the shaft, lag dampers along the hub-fixed tangent y_B.
    shaft = np.sin(model.precone_rad) * maps.u + np.cos(model.precone_rad) * maps.w
    matrices = []
    for rows, frequency in ((shaft, modes.flap_per_rev), (maps.v, modes.lag_per_rev)):
        c = distributed_dampers(points.x_m, points.weight_m, hinge, modes.inertia_kgm2, frequency, model.omega_rad_s, 1.0)
        matrices.append((rows.T * c) @ rows)
    return matrices[0], matrices[1]


def follower_components(sections: np.ndarray, theta: np.ndarray, sweep_m: np.ndarray) -> np.ndarray:
    """(..., 3P): section loads (..., 3, P) (f_y, f_z in the section frame, m_x) turned into the
    blade frame by the section angle theta (..., P), lag force, flap force and pitching moment
    side by side; outboard of the sweep start the normal force adds f_z times the (aft) sweep
    offset to the moment about the straight axis (module doc)."""
    f_y, f_z = sections[..., 0, :], sections[..., 1, :]
    c, s = np.cos(theta), np.sin(theta)
    return np.concatenate([f_y * c - f_z * s, f_y * s + f_z * c, sections[..., 2, :] + f_z * sweep_m], axis=-1)


@dataclass(frozen=True, eq=False)
class ModalLoads:
    """The formulation's loads projected on a modal basis Phi (N, n), for the modal FEM's steps.

    along : (3P, n) Phi's lag, flap and pitch displacements at the Gauss points, times the points'
    quadrature weights, stacked (``follower_components`` order); theta_0 : (P,) section angle of
    the steady state; phi_modes : (P, n) the pitch at the points per modal coordinate; sweep_m :
    (P,) the swept tip's offset; damper, pitch, static : (n,) Phi^T of the unit damper load, the
    unit control load (K_c on the root pitch) and the steady state's static load
    """

    along: np.ndarray
    phi_modes: np.ndarray
    theta_0: np.ndarray
    sweep_m: np.ndarray
    damper: np.ndarray
    pitch: np.ndarray
    static: np.ndarray

    @classmethod
    def of(cls, modal: ModalModel, load_map: np.ndarray, phi_map: np.ndarray, points, sweep_m: np.ndarray,
           damper_unit: np.ndarray, pitch_unit: np.ndarray) -> "ModalLoads":
        """``load_map`` (3P, N): the weighted nodal-load map of ``follower_components``; ``phi_map``
        (P, N): q to the pitch at the points."""
        basis = modal.basis
        return cls(along=load_map @ basis, phi_modes=phi_map @ basis, theta_0=points.twist_rad + phi_map @ modal.q_steady,
                   sweep_m=sweep_m, damper=basis.T @ damper_unit, pitch=basis.T @ pitch_unit, static=basis.T @ modal.static_load)

    def airloads(self, sections: np.ndarray, eta: np.ndarray) -> np.ndarray:
        """Phi^T of the nodal airloads of section loads (..., 3, P) on the states eta (..., n):
        (``FemFormulation._nodal_airloads``, projected), for one state or S of them."""
        return follower_components(sections, self.theta_0 + eta @ self.phi_modes.T, self.sweep_m) @ self.along


@dataclass(frozen=True)
class HarmonicBalanceResult:
    """The modal FEM's periodic solution in the frequency domain.

    loads : BladeLoads of the periodic response; controls : trimmed control angles (3,) [rad];
    iterations : fixed-point passes; change : last relative change of the modal coordinates;
    wall_s : wall time [s]; eta, eta_dot : (steps, n) the modal state at psi_k = 2 pi k / steps
    """

    loads: BladeLoads
    controls: np.ndarray
    iterations: int
    change: float
    wall_s: float
    eta: np.ndarray
    eta_dot: np.ndarray

    def state_at(self, azimuth_rad: float) -> np.ndarray:
        """z = (eta, eta_dot) (2n,) at an azimuth of the sample grid."""
        steps = self.eta.shape[0]
        position = azimuth_rad / (2.0 * np.pi) * steps
        if abs(position - round(position)) > 1e-6:
            raise ValueError(f"azimuth {np.degrees(azimuth_rad):g} deg is not on the {steps}-step grid")
        k = int(round(position)) % steps
        return np.concatenate([self.eta[k], self.eta_dot[k]])


@dataclass(frozen=True, eq=False)
class RevolutionMap:
    """The modal FEM's one-revolution map z(t_0) -> z(t_0 + T), z = (eta, eta_dot), from a start
    azimuth, linearised by central differences about its trimmed periodic state
    (``FemFormulation.revolution_map``).

    Fields
    ------
    monodromy : (2n, 2n) dz(t_0 + T) / dz(t_0); its eigenvalues are the Floquet multipliers
    control : (2n, 3) dz(t_0 + T) / d(theta_0, theta_1c, theta_1s) of the control angles [1/rad]
    pitch_state : (3, 2n) d(root-pitch harmonics of the revolution) / dz(t_0)
    pitch_control : (3, 3) d(root-pitch harmonics) / d(control angles)
    basis : (N, n) mass-normalised modal basis; mass : (N, N) mass matrix, so that a change of the
        full DOF vector dq has the modal coordinates basis^T mass dq
    wall_s : wall time [s], the harmonic balance included
    """

    monodromy: np.ndarray
    control: np.ndarray
    pitch_state: np.ndarray
    pitch_control: np.ndarray
    basis: np.ndarray
    mass: np.ndarray
    wall_s: float


class FemFormulation:
    """The classical FEM blade under ``FemInputs``, marched revolution by revolution (module doc).

    The controls are the control angles theta_c = (theta_0, theta_1c, theta_1s) at the base of the
    root torsion spring [rad].
    """

    control_unit = "rad"

    def __init__(self, case: RotorCase, inputs: FemInputs, damping: DampingSpec, settings: FlightSettings,
                 solver: FemSolverSettings = FemSolverSettings()):
        if case.rotor.omega_rad_s <= 0.0:
            raise ValueError("the periodic march needs a rotating rotor (omega_rad_s > 0)")
        if not case.root.states_pitch_link:
            raise ValueError(f"{case.source}: the FEM flight imposes the controls through the root torsion spring: "
                             "[root] needs control_stiffness_Nm_per_rad > 0 and a pitch_horn_arm_m")
        if case.rotor.root != "articulated" and (damping.flap_ratio > 0.0 or damping.lag_ratio > 0.0):
            raise ValueError("flap_ratio and lag_ratio damp the rigid hinge modes of an articulated blade; "
                             f"{case.source} has a {case.rotor.root} root")
        if solver.modes is not None and solver.modes < 1:
            raise ValueError(f"the modal FEM needs at least one mode, got {solver.modes}")
        self.name = "fem" if solver.modes is None else "modal"
        self.case, self.inputs, self.damping, self.settings, self.solver = case, inputs, damping, settings, solver
        self.model = build_model(case, solver.elements)
        self.omega = case.rotor.omega_rad_s
        self.period_s = 2.0 * np.pi / self.omega
        self.step_s = self.period_s / settings.steps_per_rev
        self.stations_m = np.asarray(settings.stations_r_over_R) * case.rotor.radius_m
        self._flap_unit, self._lag_unit = span_damping_matrices(self.model)
        self._prepare_loads()
        self.steady: SteadyState | None = None
        self._moments_at: SteadyState | None = None
        self._time_inputs_at: tuple = (None, None)
        self._stepper: HhtStepper | None = None
        self._controls = np.zeros(3)
        self._settling: float | None = None
        self._revolution = 0
        self._iterations = 0

    # --- the Formulation protocol ----------------------------------------------------------

    def initial_controls(self, target: TrimTarget) -> np.ndarray:
        return target.as_array()

    def trim_jacobian(self, loads: BladeLoads) -> np.ndarray:
        """d(root pitch harmonics)/d(control harmonics) of the spring in series with the bearing
        (blade torsion and the propeller moment are left to the iteration)."""
        root = self.case.root
        return np.eye(3) * root.control_stiffness_Nm_per_rad / (root.control_stiffness_Nm_per_rad + root.pitch_bearing_spring_Nm_per_rad)

    def advance_revolution(self, controls, settling_ratio, on_azimuth=None) -> tuple[BladeLoads, ...]:
        self._controls = np.asarray(controls, dtype=float).copy()
        self._time_inputs_at = (None, None)   # the control angle changes with the controls
        if self._stepper is None:
            self._start(float(self._controls[0]))
        if settling_ratio != self._settling or self._revolution == 0:
            self._stepper.system = self._system(settling_ratio)
            self._stepper.refresh()
            self._settling = settling_ratio
        steps = self.settings.steps_per_rev
        coordinates, rates, control = [], [], []
        stepper = self._stepper
        first_step = int(round(self.omega * stepper.t / (2.0 * np.pi) * steps)) % steps   # azimuth index of the start
        for j in range(1, steps + 1):
            try:
                self._iterations += stepper.step(self.step_s)
            except (IntegrationError, np.linalg.LinAlgError, ValueError) as failure:
                t = stepper.t + self.step_s
                raise FormulationFailure(f"HHT step failed at t = {t:.5f} s, azimuth {np.degrees(self.omega * t) % 360.0:.1f} deg "
                                         f"(revolution {self._revolution + 1}): {failure}") from failure
            coordinates.append(stepper.y.copy())
            rates.append(stepper.v.copy())
            control.append(self._control_angle(stepper.t))
            if on_azimuth is not None:
                on_azimuth(360.0 * j / steps)
        self._revolution += 1
        system = stepper.system
        return (self._blade_loads(system.to_physical(np.array(coordinates)), system.rates_to_physical(np.array(rates)),
                                  np.array(control), first_step),)

    @property
    def newton_iterations_per_step(self) -> float:
        steps = self._revolution * self.settings.steps_per_rev
        return self._iterations / steps if steps else float("nan")

    # --- model ---------------------------------------------------------------------------------

    def _start(self, collective_rad: float) -> None:
        """Steady state at the collective under the mean inputs (follower airloads re-evaluated
        once at the deflected state), then the stepper at rest there."""
        model = self.model
        static = self._mean_load(model.rigid_pitch(collective_rad))
        steady = steady_state(model, collective_rad, static)
        steady = steady_state(model, collective_rad, self._mean_load(steady.q))
        self.steady = steady
        self._collective_0 = collective_rad
        # The modal system's structural damping: beta K_U at the steady state it is linear about.
        self._k_strain_steady = assemble_matrix(model.mesh, strain_arrays(model.mesh, steady.q, model.points).stiffness)
        if self.solver.modes is None:
            self._full = FullSystem(model, steady)
            load = self._full_coordinate_load
        else:
            corrections = [self._pitch_unit] + ([self._damper_unit] if np.any(self._damper_unit) else [])
            self._modal = modal_model(model, steady, self.solver.modes, corrections=corrections)
            self._projected = ModalLoads.of(self._modal, self._load_map, self._maps.phi, model.points, self._sweep_m,
                                            self._damper_unit, self._pitch_unit)
            load = self._modal_coordinate_load
        self._stepper = HhtStepper(self._system(None), load, 0.0, self.solver.alpha, self.solver.newton_tolerance)

    def structural_damping_factor(self, settling_ratio: float | None) -> float:
        """beta [s] of the stiffness-proportional damping, the case's plus the settling part."""
        omega_ref = self.damping.structural_frequency_per_rev * self.omega
        beta = 2.0 * self.damping.structural_ratio / omega_ref if omega_ref > 0.0 else 0.0
        if settling_ratio is not None:
            beta += 2.0 * settling_ratio / (SETTLING_FREQUENCY_PER_REV * self.omega)
        return beta

    def span_damping(self, settling_ratio: float | None) -> np.ndarray:
        """The flap and lag span dampers (N, N) for the given settling ratio (None: nominal)."""
        lag = self.damping.lag_ratio + (settling_ratio or 0.0)
        return self.damping.flap_ratio * self._flap_unit + lag * self._lag_unit

    def _system(self, settling_ratio: float | None):
        span = self.span_damping(settling_ratio)
        beta = self.structural_damping_factor(settling_ratio)
        if self.solver.modes is None:
            self._full.set_damping(span, beta)
            return self._full
        basis = self._modal.basis
        extra = basis.T @ (span + beta * self._k_strain_steady) @ basis
        return dataclasses.replace(self._modal, damping=self._modal.damping + extra)

    # --- loads ---------------------------------------------------------------------------------

    def _prepare_loads(self) -> None:
        model, case = self.model, self.case
        x = model.points.x_m
        self._maps = point_maps(model)
        weight = model.points.weight_m[:, None]
        # Virtual work of the blade-frame loads at the points: lag along v, flap along w, moment along phi.
        self._load_map = np.vstack([weight * self._maps.v, weight * self._maps.w, weight * self._maps.phi])
        qc = np.array([model.mesh.sections.at(r).qc_offset_m for r in x])
        self._sweep_m = sweep_offset_m(x, case.tip)
        self._airloads = None if self.inputs.airloads is None else self.inputs.airloads.at_points(x, qc)
        self._airload_cache: dict[int, np.ndarray] = {}
        root = case.root
        self._damper_unit = np.zeros(model.dof_count)
        if self.inputs.damper_force_N is not None and root.lag_damper_hub_point_m is not None:
            beta_p = model.precone_rad
            # The hub point in the blade frame B (precone: a rotation about -y of the blade axis).
            e_x, e_z = np.array([np.cos(beta_p), 0.0, np.sin(beta_p)]), np.array([-np.sin(beta_p), 0.0, np.cos(beta_p)])
            hub_R = np.asarray(root.lag_damper_hub_point_m, dtype=float)
            hub_B = np.array([e_x @ hub_R, hub_R[1], e_z @ hub_R])
            blade_B = np.array([root.lag_damper_blade_radius_m, 0.0, 0.0])
            line = hub_B - blade_B
            # Tension pulls the blade attachment towards the hub point.
            self._damper_unit = concentrated_load(model, root.lag_damper_blade_radius_m, tuple(line / np.linalg.norm(line)))
        self._pitch_unit = np.zeros(model.dof_count)
        self._pitch_unit[model.root.pitch_dof] = root.control_stiffness_Nm_per_rad

    def _airload_vector(self, psi: float, q: np.ndarray) -> np.ndarray:
        """Consistent nodal airloads (N,) at azimuth psi on the blade at state q."""
        if self._airloads is None:
            return np.zeros(self.model.dof_count)
        return self._nodal_airloads(self._section_airloads(psi)[None], q[None, :])[0]

    def _section_airloads(self, psi: float) -> np.ndarray:
        """The section airloads (3, P) at azimuth psi. The march's azimuths repeat every revolution
        (steps of 2 pi / steps_per_rev), so each one is evaluated once and kept."""
        steps = self.settings.steps_per_rev
        position = (psi / (2.0 * np.pi) * steps) % steps
        index = int(round(position)) % steps
        if abs(position - round(position)) > 1e-6:
            return self._airloads(psi)
        cached = self._airload_cache.get(index)
        if cached is None:
            cached = self._airload_cache[index] = self._airloads(2.0 * np.pi * index / steps)
        return cached

    def _nodal_airloads(self, sections: np.ndarray, q: np.ndarray) -> np.ndarray:
        """(S, N) nodal airloads from section loads (S, 3, P) on states q (S, N), by virtual work
        (``fem.loads.distributed_loads``, here with the point maps so that S states cost one product)."""
        theta = self.model.points.twist_rad + q @ self._maps.phi.T        # section angle at the points
        return follower_components(sections, theta, self._sweep_m) @ self._load_map

    def _damper(self, psi: float) -> float:
        return 0.0 if self.inputs.damper_force_N is None else float(self.inputs.damper_force_N(psi))

    def _mean_load(self, q: np.ndarray) -> np.ndarray:
        """Azimuth mean of airloads (at state q) and damper force, (N,)."""
        azimuths = 2.0 * np.pi * np.arange(MEAN_AZIMUTHS) / MEAN_AZIMUTHS
        return np.mean([self._airload_vector(psi, q) + self._damper(psi) * self._damper_unit for psi in azimuths], axis=0)

    def _ramp(self, t: float) -> float:
        return ramp_factor(t, self.settings.ramp_revolutions * self.period_s)

    def _control_angle(self, t: float) -> float:
        """theta_c(t) [rad]: the collective of the steady state, the rest ramped in."""
        psi = self.omega * t
        theta_0, theta_1c, theta_1s = self._controls
        target = theta_0 + theta_1c * np.cos(psi) + theta_1s * np.sin(psi)
        return self._collective_0 + self._ramp(t) * (target - self._collective_0)

    def _load(self, t: float, q: np.ndarray) -> np.ndarray:
        """Full nodal load (N,) at time t and state q (module doc)."""
        sections, damper, ramp, control = self._time_inputs(t)
        static = self.steady.static_load
        airloads = 0.0 if sections is None else self._nodal_airloads(sections[None], q[None, :])[0]
        periodic = airloads + damper * self._damper_unit
        return static + ramp * (periodic - static) + control * self._pitch_unit

    def _time_inputs(self, t: float):
        """(section airloads (3, P) or None, damper force [N], ramp factor, control angle change
        [rad]) at time t: what the loads take from the time alone. Kept for the last t, since
        every Newton iterate of a step asks for the same time."""
        if self._time_inputs_at[0] != t:
            psi = self.omega * t
            sections = None if self._airloads is None else self._section_airloads(psi)
            self._time_inputs_at = (t, (sections, self._damper(psi), self._ramp(t), self._control_angle(t) - self._collective_0))
        return self._time_inputs_at[1]

    def _full_coordinate_load(self, t: float, y: np.ndarray) -> np.ndarray:
        system = self._full
        return system.generalised_load(self._load(t, system.to_physical(y)))

    def _modal_coordinate_load(self, t: float, eta: np.ndarray) -> np.ndarray:
        """Phi^T (f(t, q) - f_0) of ``_load``, computed in modal coordinates (no N-sized work)."""
        sections, damper, ramp, control = self._time_inputs(t)
        projected = self._projected
        airloads = 0.0 if sections is None else projected.airloads(sections, eta)
        return ramp * (airloads + damper * projected.damper - projected.static) + control * projected.pitch

    # --- periodic solution in the frequency domain (modal) -------------------------------------

    def harmonic_balance(self, target: TrimTarget, harmonics: int = 10, tolerance: float = 1e-9,
                         max_iterations: int = 50) -> "HarmonicBalanceResult":
        """The trimmed periodic response of the modal system, harmonics 0..``harmonics``.

        With eta(psi) = sum_n eta_n exp(i n psi), each harmonic solves
        (-(n Omega)^2 M + i n Omega C + K) eta_n = F_n, F_n the harmonics of Phi^T (f(psi, q) - f_0)
        sampled at the march's azimuths. The airloads follow the section pitch, so F depends on
        eta: a fixed-point iteration, with a trim step on the root-pitch harmonics after each pass,
        until the largest change of eta, relative to its size, is below ``tolerance``.
        """
        if self.solver.modes is None:
            raise ValueError("the harmonic balance is for the modal FEM (FemSolverSettings(modes=n))")
        steps = self.settings.steps_per_rev
        if 2 * harmonics >= steps:
            raise ValueError(f"{harmonics} harmonics need more than {2 * harmonics} samples per revolution, got {steps}")
        start = time.perf_counter()
        self._controls = target.as_array().copy()
        if self._stepper is None:
            self._start(float(self._controls[0]))
        system = self._system(None)
        psi = 2.0 * np.pi * np.arange(steps) / steps
        orders = np.arange(harmonics + 1)
        w = orders * self.omega
        operators = [np.linalg.inv(-wn**2 * system.mass + 1j * wn * system.damping + system.stiffness) for wn in w]
        eta = np.zeros((steps, system.size))
        damper = np.array([self._damper(a) for a in psi])
        sections = None if self._airloads is None else np.array([self._section_airloads(a) for a in psi])
        projected = self._projected
        change = np.inf
        for iteration in range(1, max_iterations + 1):
            theta = self._periodic_control(psi)
            airloads = 0.0 if sections is None else projected.airloads(sections, eta)
            loads = (airloads + damper[:, None] * projected.damper + (theta - self._collective_0)[:, None] * projected.pitch
                     - projected.static)
            forcing = np.fft.rfft(loads, axis=0)[: harmonics + 1]
            coefficients = np.array([op @ f for op, f in zip(operators, forcing)])
            spectrum = np.zeros((steps // 2 + 1, system.size), dtype=complex)
            spectrum[: harmonics + 1] = coefficients
            updated = np.fft.irfft(spectrum, n=steps, axis=0)
            change = float(np.abs(updated - eta).max() / max(np.abs(updated).max(), 1e-300))
            eta = updated
            achieved = pitch_harmonics(system.to_physical(eta)[:, self.model.root.pitch_dof])
            error = target.as_array() - achieved
            trimmed = bool(np.all(np.abs(error) < self.settings.trim_tolerance_rad * 1e-3))
            if change < tolerance and trimmed:
                break
            self._controls = self._controls + np.linalg.solve(self.trim_jacobian(None), error)
        rates = np.fft.irfft(np.pad(1j * w[:, None] * coefficients, ((0, steps // 2 - harmonics), (0, 0))), n=steps, axis=0)
        q, q_dot = system.to_physical(eta), system.rates_to_physical(rates)
        loads = self._loads_on_grid(q, q_dot, self._periodic_control(psi))
        return HarmonicBalanceResult(loads, self._controls.copy(), iteration, change, time.perf_counter() - start, eta, rates)

    def modal_basis(self, target: TrimTarget) -> tuple[np.ndarray, np.ndarray]:
        """(basis (N, n), mass (N, N)): the modal coordinates of ``revolution_map``, the modes about
        the trimmed periodic state of the harmonic balance, without differencing the map."""
        self.harmonic_balance(target)
        return self._modes()

    def _modes(self) -> tuple[np.ndarray, np.ndarray]:
        """(basis, mass) of the modal system as it stands (after a harmonic balance)."""
        return self._modal.basis, linearise(self.model, self.steady).mass

    def revolution_map(self, target: TrimTarget, start_azimuth_rad: float = 0.0, relative_step: float = 1e-3,
                       control_step_rad: float = 1e-4) -> RevolutionMap:
        """The one-revolution map from ``start_azimuth_rad`` (on the step grid) about the trimmed
        periodic state of the harmonic balance.

        Each coordinate of z is moved by ``relative_step`` of its size (at least of the largest
        coordinate of its half, eta or eta_dot, so that a small one is not moved by round-off),
        each control by ``control_step_rad``; one HHT revolution from each state, after the ramp.
        The march is left where the last of them ended (a formulation to be discarded or restarted).
        """
        start = time.perf_counter()
        periodic = self.harmonic_balance(target)
        return self._revolution_map(periodic, *self._modes(), start_azimuth_rad, relative_step, control_step_rad, start)

    def _revolution_map(self, periodic: HarmonicBalanceResult, basis: np.ndarray, mass: np.ndarray, start_azimuth_rad: float,
                        relative_step: float, control_step_rad: float, start: float) -> RevolutionMap:
        z_0 = periodic.state_at(start_azimuth_rad)
        n = z_0.size // 2
        t_0 = self.period_s * np.ceil(self.settings.ramp_revolutions) + start_azimuth_rad / self.omega

        def revolution(z, controls):
            self._stepper.restart(t_0, z[:n], z[n:])
            loads = self.advance_revolution(controls, None)[0]
            return np.concatenate([self._stepper.y, self._stepper.v]), pitch_harmonics(loads.root_pitch_rad)

        def central(moves, inputs):
            columns = [(revolution(*inputs(+move)), revolution(*inputs(-move))) for move in moves]
            sizes = [2.0 * np.abs(move).max() for move in moves]
            end = np.column_stack([(plus[0] - minus[0]) / size for (plus, minus), size in zip(columns, sizes)])
            pitch = np.column_stack([(plus[1] - minus[1]) / size for (plus, minus), size in zip(columns, sizes)])
            return end, pitch

        floor = np.concatenate([np.full(n, np.abs(z_0[:n]).max()), np.full(n, np.abs(z_0[n:]).max())])
        steps = relative_step * np.maximum(np.abs(z_0), 1e-3 * floor)
        controls = periodic.controls
        monodromy, pitch_state = central(np.diag(steps), lambda move: (z_0 + move, controls))
        control, pitch_control = central(control_step_rad * np.eye(3), lambda move: (z_0, controls + move))
        return RevolutionMap(monodromy, control, pitch_state, pitch_control, basis, mass,
                             time.perf_counter() - start)

    def _periodic_control(self, psi: np.ndarray) -> np.ndarray:
        theta_0, theta_1c, theta_1s = self._controls
        return theta_0 + theta_1c * np.cos(psi) + theta_1s * np.sin(psi)

    # --- outputs -------------------------------------------------------------------------------

    def _section_moments(self, q: np.ndarray):
        """Station moments of the states q (nt, N). The modal FEM takes them linearised about the
        steady state, M(q_0) + dM/dq (q - q_0): its state is a linear perturbation, and the
        nonlinear curvature formula would turn the flap curvature of the steady section axes
        through the cyclic pitch into chord curvature times the ten times stiffer EI_lag (on
        counter 8534, a 0.8 R chord moment six times the full FEM's)."""
        if self.solver.modes is None:
            return sectional_loads(self.model, q, self.stations_m)
        centre, gradients = self._moment_linearisation()
        offset = q - self.steady.q
        return dataclasses.replace(centre, **{name: getattr(centre, name) + offset @ gradient
                                              for name, gradient in gradients.items()})

    def _moment_linearisation(self):
        """(station loads at q_0, {moment: dM/dq (N, stations)}) of the modal FEM's steady state,
        by central differences along every DOF (the loads are smooth in q: exact to about 1e-9
        relative), computed once per steady state."""
        if self._moments_at is not self.steady:
            q_0 = self.steady.q
            step = 1e-6
            basis = step * np.eye(q_0.size)
            ahead = sectional_loads(self.model, q_0 + basis, self.stations_m)
            behind = sectional_loads(self.model, q_0 - basis, self.stations_m)
            gradients = {name: (getattr(ahead, name) - getattr(behind, name)) / (2.0 * step)
                         for name in ("axial_N", "flap_moment_Nm", "chord_moment_Nm", "torsion_Nm")}
            self._moments = (sectional_loads(self.model, q_0, self.stations_m), gradients)
            self._moments_at = self.steady
        return self._moments

    def _blade_loads(self, q: np.ndarray, q_dot: np.ndarray, control_rad: np.ndarray, first_step: int = 0) -> BladeLoads:
        """``BladeLoads`` from the states of the revolution's steps t_0 + h .. t_0 + T, t_0 at the
        azimuth of step ``first_step``, ordered by azimuth from 0."""
        steps = self.settings.steps_per_rev
        order = np.argsort((first_step + np.arange(1, steps + 1)) % steps, kind="stable")
        return self._loads_on_grid(q[order], q_dot[order], control_rad[order])

    def _loads_on_grid(self, q: np.ndarray, q_dot: np.ndarray, control_rad: np.ndarray) -> BladeLoads:
        """``BladeLoads`` from states at psi_k = 2 pi k / steps, k = 0 .. steps - 1."""
        model, root = self.model, self.model.root
        steps = self.settings.steps_per_rev
        phi_root = q[:, root.pitch_dof]
        # The section moments include the viscous part of the structural damping, beta times the
        # rate of the elastic part, as the multibody model's do.
        beta = self.structural_damping_factor(self._settling)
        moments = self._section_moments(q + beta * q_dot)
        mesh = model.mesh
        return BladeLoads(
            psi_rad=2.0 * np.pi * np.arange(steps) / steps,
            root_flap_rad=q[:, mesh.node_dof(0, "w_slope")], root_lag_rad=-q[:, mesh.node_dof(0, "v_slope")],
            root_pitch_rad=phi_root,
            pitch_link_N=pitch_link_load_N(model, q, control_rad),
            station_r_over_R=np.asarray(self.settings.stations_r_over_R, dtype=float),
            flap_moment_Nm=moments.flap_moment_Nm.T, chord_moment_Nm=moments.chord_moment_Nm.T, torsion_Nm=moments.torsion_Nm.T,
        )
