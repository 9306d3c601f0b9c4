"""Natural frequencies of the multibody blade in the rotating frame, from a free-decay run.

Why a free decay. Exudyn integrates the inertial-frame equations; a snapshot eigen analysis of the
linearised inertial-frame system misses the rotating-frame terms (centrifugal stiffening and
softening enter as gyroscopic and time-dependent terms there). The rotating-frame frequencies,
which the classical FEM computes (``rotor_exudyn.fem.modes``), are what a free vibration about the
steady centrifugal state shows when it is observed in the rotating frame. So:

1. **Settle** (``settle``). Build nothing new: the blade of ``build_rotor`` starts rigidly rotating
   and pre-stretched. The pitch-link base moves smoothly (cosine ramp over ``ramp_revolutions``)
   to z_b = a sin(theta_c), a the signed horn arm: the control angle theta_c at the base of the
   control spring, as the FEM's collective. Temporary dampers make the start-up die out: a lag
   hinge damper (``settle_damping_ratio`` of critical of the rigid lag mode), a pitch-link damper
   (the same ratio of an estimated rigid-pitch mode), stiffness-proportional element dampers (the
   same ratio at ``settle_reference_per_rev``) and a weaker flap hinge damper
   (``settle_flap_damping_ratio``). A strong flap damper acts as a clamp: the first flap mode then
   stiffens towards the clamped blade's (1.04 -> 1.11/rev on the test blade) instead of decaying,
   and it keeps about 4 % of critical damping whatever the damper (measured), so a small residual
   of it (a fraction of a millimetre at the tip) is still there after four revolutions.
2. **Excite** (``free_decay``). Every damper of the model is switched off (bearing, pitch link,
   element dampers: the FEM's frequencies are those of the undamped system) and a short half-sine
   pulse of body-fixed nodal forces and torques is applied at the tip and at 60 % span (section
   frame: lead, flap and nose-up directions; ``pulse_amplitudes``), small enough for linear motion
   about the steady state. The pulse lasts ``pulse_revolutions``, short against the periods of the
   modes sought, so all of them are excited.
3. **Record** in the rotating frame: every node's position and frame, rotated back by -psi
   (psi = Omega t, the hub's prescribed rotation) and by the precone into the undeformed blade
   frame B, minus their steady values: lag v (y_B), flap w (z_B) and the small rotation about x_B
   (torsion phi) of every node.
4. **Identify** (``identify_modes``): the record is low-pass filtered and decimated
   (``samples_per_rev``), each field group scaled to unit RMS, compressed by a principal-component
   projection and analysed by multi-channel ESPRIT (the shift invariance of the block-Hankel signal
   subspace; Roy & Kailath 1989, the same subspace as the matrix pencil of Hua & Sarkar 1990): the
   poles z_k = exp(s_k dt) are the eigenvalues of the least-squares shift operator of the leading
   left singular vectors. Residues follow from a least-squares fit of all channels with the
   identified exponentials. Poles outside the frequency band, with a damping ratio above
   ``max_damping_ratio`` (the system is undamped: only numerical dissipation is allowed) or with a
   negligible share of the response are discarded.
5. **Type** of each mode: its modal kinetic-energy shares in flap, lag and torsion, computed from
   the residues with the lumped node masses (flap w, lag v) and polar inertias (phi), the same
   measure as ``rotor_exudyn.fem.modes.energy_fractions``; the type is the largest share.

Time integration. Generalized-alpha with spectral radius ``spectral_radius`` = 0.9: its
algorithmic damping is of third order in omega h (identified damping ratios of 1e-7 to 1e-4 in the
band) and its period error is of second order (halving the step moves the first five frequencies
by at most 0.06 %). With exactly 1 nothing dissipates the unresolved high-frequency content (node
rotations with tiny rotary inertia, axial modes) and Newton diverges within a few revolutions on
both test blades; 0.95 and 0.8 give the same frequencies as 0.9 to 1e-4
(``bench/bench_multibody_frequencies.py``).

Comparison with the FEM. The free decay contains the Coriolis coupling that the FEM's eigen
analysis (K_T phi = omega^2 M phi) leaves out; without airloads there is no coning and that
coupling changes the first five frequencies by less than 0.2 % (FEM with and without G, documented
in docs/multibody_frequencies.md). ``pair_modes`` matches each reference mode with the identified
mode of the same type nearest in frequency.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
import scipy.signal
import exudyn as exu
import exudyn.itemInterface as eii

from rotor_exudyn.conventions import rotation_about_x
from rotor_exudyn.inputs import RotorCase
from rotor_exudyn.analysis.sectional_loads import SectionalLoads
from rotor_exudyn.multibody.beam import lumped_section_masses, read_sectional_loads
from rotor_exudyn.multibody.blade import rotation_about_z
from rotor_exudyn.multibody.formulation import pitch_link_tension
from rotor_exudyn.multibody.outputs import root_angles
from rotor_exudyn.multibody.rotor import MultibodyOptions, RotorModel, build_rotor

MODE_TYPES = ("flap", "lag", "torsion")


class FreeDecayError(RuntimeError):
    """Exudyn's time integration failed during the settling or the free-decay run."""


@dataclass(frozen=True)
class FreeDecaySettings:
    """Settling, excitation, recording and identification settings (SI; counts in revolutions).

    Fields
    ------
    steps_per_rev : time steps per revolution (h = 2 pi / (Omega steps_per_rev))
    spectral_radius : generalized-alpha spectral radius at infinite frequency [-]
    newton_relative_tolerance : Exudyn's Newton relative tolerance [-]
    ramp_revolutions : duration of the cosine ramp of the pitch-link base to the collective
    settle_revolutions : settling duration, ramp included
    settle_damping_ratio : damping of the settling phase (lag hinge, pitch link, elements),
        fraction of critical [-]
    settle_flap_damping_ratio : flap hinge damping of the settling phase (weaker: module doc) [-]
    settle_reference_per_rev : frequency at which the element dampers give that ratio [/rev]
    pulse_revolutions : duration of the half-sine excitation pulse
    velocity_kick_m_s : tip impulse in lead and flap over the blade mass [m/s]
    angular_kick_rad_s : tip angular impulse (nose up) over the blade polar inertia [rad/s]
    record_revolutions : duration of the free decay after the pulse
    samples_per_rev : sampling of the identification after low-pass filtering [/rev]
    model_order : number of complex exponentials (poles) of the ESPRIT model
    components : principal components of the channels kept for ESPRIT
    min_frequency_per_rev, max_frequency_per_rev : band of the modes reported [/rev]
    max_damping_ratio : poles with more damping are discarded: the system is undamped, and the
        numerical dissipation is about 1e-5 in the band [-]
    min_energy_share : poles whose kinetic-energy measure is a smaller fraction of the largest are
        discarded (fitting artefacts) [-]
    """

    steps_per_rev: int = 360
    spectral_radius: float = 0.9
    newton_relative_tolerance: float = 1e-8
    ramp_revolutions: float = 1.0
    settle_revolutions: float = 4.0
    settle_damping_ratio: float = 0.7
    settle_flap_damping_ratio: float = 0.2
    settle_reference_per_rev: float = 2.0
    pulse_revolutions: float = 0.04
    velocity_kick_m_s: float = 0.01
    angular_kick_rad_s: float = 0.2
    record_revolutions: float = 8.0
    samples_per_rev: int = 60
    model_order: int = 48
    components: int = 24
    min_frequency_per_rev: float = 0.05
    max_frequency_per_rev: float = 8.0
    max_damping_ratio: float = 1e-3
    min_energy_share: float = 1e-4


@dataclass(frozen=True)
class SteadyBladeState:
    """The settled blade in the rotating frame (blade 1).

    Fields
    ------
    collective_rad : control angle at the pitch-link base, theta_c [rad]
    root_flap_rad, root_lag_rad, root_pitch_rad : root angles (docs/conventions.md) [rad]
    pitch_link_N : pitch-link load, tension + [N] (0 without a pitch link)
    loads : element mid-point section resultants (``beam.read_sectional_loads``)
    node_positions_B : (n+1, 3) node positions in the undeformed blade frame B [m]
    """

    collective_rad: float
    root_flap_rad: float
    root_lag_rad: float
    root_pitch_rad: float
    pitch_link_N: float
    loads: SectionalLoads
    node_positions_B: np.ndarray


@dataclass(frozen=True)
class RotatingRecord:
    """Free-decay record of blade 1 in the undeformed blade frame B, about the steady state.

    Fields
    ------
    time_s : (n,) time since the end of the pulse [s]
    lag_m, flap_m : (n_nodes, n) node displacements along y_B (lead) and z_B (up) [m]
    torsion_rad : (n_nodes, n) small rotation of the node frames about x_B (nose up) [rad]
    node_mass_kg, node_torsion_inertia_kgm2 : (n_nodes,) lumped node masses and polar inertias
    """

    time_s: np.ndarray
    lag_m: np.ndarray
    flap_m: np.ndarray
    torsion_rad: np.ndarray
    node_mass_kg: np.ndarray
    node_torsion_inertia_kgm2: np.ndarray


@dataclass(frozen=True)
class IdentifiedModes:
    """Modes identified from a free decay, ascending in frequency.

    Fields
    ------
    omega_rad_s : rotor speed [rad/s]
    frequency_rad_s : (n,) damped natural frequencies [rad/s]
    damping_ratio : (n,) identified damping ratios (numerical dissipation only) [-]
    energy_fractions : (n, 3) modal kinetic-energy shares of flap, lag, torsion [-]
    types : n labels, the largest share ("flap", "lag", "torsion")
    energy_share : (n,) kinetic-energy measure of each mode in the record, relative to the largest [-]
    """

    omega_rad_s: float
    frequency_rad_s: np.ndarray
    damping_ratio: np.ndarray
    energy_fractions: np.ndarray
    types: tuple[str, ...]
    energy_share: np.ndarray

    @property
    def per_rev(self) -> np.ndarray:
        return self.frequency_rad_s / self.omega_rad_s


@dataclass(frozen=True)
class FrequencyIdentification:
    """Result of ``identify_frequencies``: the steady state, the modes and the run's cost."""

    steady: SteadyBladeState
    modes: IdentifiedModes
    record: RotatingRecord
    wall_s: float
    steps: int


def zero_damping_case(case: RotorCase) -> RotorCase:
    """``case`` with every root damper set to zero (the lag damper force element removed)."""
    root = replace(
        case.root, flap_damper_Nms_per_rad=0.0, lag_damper_Nms_per_rad=0.0, pitch_bearing_damper_Nms_per_rad=0.0,
        pitch_link_damper_Ns_per_m=0.0, lag_damper_hub_point_m=None, lag_damper_blade_radius_m=None,
    )
    return replace(case, root=root)


def identify_frequencies(
    case: RotorCase, collective_rad: float = 0.0, settings: FreeDecaySettings = FreeDecaySettings(),
    options: MultibodyOptions = MultibodyOptions(),
) -> FrequencyIdentification:
    """Rotating-frame natural frequencies of the multibody blade of ``case`` (module doc).

    Parameters
    ----------
    case : RotorCase
        The rotor case; one blade is built, without airloads.
    collective_rad : float
        Control angle theta_c at the pitch-link base [rad] (needs a pitch link unless 0).
    settings : FreeDecaySettings
    options : MultibodyOptions
        Modelling options; their damping is switched off for the free decay anyway.

    Raises
    ------
    FreeDecayError
        If Exudyn's Newton iterations fail.
    ValueError
        For a non-rotating rotor, or a collective without a pitch link.
    """
    start = time.perf_counter()
    model = build_rotor(case, options, blades=1)
    sensors = add_node_sensors(model)
    steady = settle(model, collective_rad, settings)
    record = free_decay(model, sensors, settings)
    modes = identify_modes(record, case.rotor.omega_rad_s, settings)
    revolutions = settings.settle_revolutions + settings.pulse_revolutions + settings.record_revolutions
    steps = int(round(settings.steps_per_rev * revolutions))
    return FrequencyIdentification(steady, modes, record, time.perf_counter() - start, steps)


# --- running the model ---------------------------------------------------------------------------


@dataclass(frozen=True)
class NodeSensors:
    """Position and rotation-matrix sensors of every node of blade 1 (stored internally)."""

    positions: tuple[int, ...]
    rotations: tuple[int, ...]


def add_node_sensors(model: RotorModel) -> NodeSensors:
    """Add node position and frame sensors to blade 1 and re-assemble the system."""
    mbs = model.mbs

    def sensor(node, output):
        item = eii.SensorNode(nodeNumber=node, outputVariableType=output, storeInternal=True, writeToFile=False)
        return mbs.AddSensor(item)

    nodes = model.blades[0].beam.nodes
    positions = tuple(sensor(n, exu.OutputVariableType.Position) for n in nodes)
    rotations = tuple(sensor(n, exu.OutputVariableType.RotationMatrix) for n in nodes)
    mbs.Assemble()
    return NodeSensors(positions, rotations)


def settle(model: RotorModel, collective_rad: float, settings: FreeDecaySettings) -> SteadyBladeState:
    """Ramp the collective and let the damped blade settle to its steady state (module doc, step 1).

    The state is left in ``model.mbs`` as the initial state of the next run.
    """
    omega = model.case.rotor.omega_rad_s
    if omega <= 0.0:
        raise ValueError("rotating-frame frequencies need a rotating rotor (omega_rad_s > 0)")
    blade = model.blades[0]
    if blade.base_constraint is None and collective_rad != 0.0:
        raise ValueError("a collective needs a pitch link (the blade of this case has none)")
    period = 2.0 * np.pi / omega
    _set_settling_damping(model, settings)
    target = blade.horn_arm_m * np.sin(collective_rad)
    ramp_s = settings.ramp_revolutions * period
    mbs = model.mbs

    def pre_step(mbs_, t):
        if blade.base_constraint is not None:
            fraction = 1.0 if t >= ramp_s else 0.5 * (1.0 - np.cos(np.pi * t / ramp_s))
            mbs.SetObjectParameter(blade.base_constraint, "offset", float(target * fraction))
        return True

    mbs.SetPreStepUserFunction(pre_step)
    _solve(model, settings, 0.0, settings.settle_revolutions * period)
    return _steady_state(model, collective_rad)


def free_decay(model: RotorModel, sensors: NodeSensors, settings: FreeDecaySettings) -> RotatingRecord:
    """Undamped pulse response of the settled blade, in the rotating frame (module doc, steps 2-3)."""
    omega = model.case.rotor.omega_rad_s
    period = 2.0 * np.pi / omega
    _switch_off_damping(model)
    blade = model.blades[0]
    lumped = lumped_section_masses(blade.beam.geometry)
    masses = np.array([m.mass_kg for m in lumped])
    inertias = np.array([m.inertia_kgm2[0] for m in lumped])
    t0 = settings.settle_revolutions * period
    pulse_s = settings.pulse_revolutions * period
    forces, torques = pulse_amplitudes(masses, inertias, settings, pulse_s)
    mbs = model.mbs
    state = {"loaded": False}

    def pre_step(mbs_, t):
        tau = t - t0
        shape = np.sin(np.pi * tau / pulse_s) if 0.0 < tau < pulse_s else 0.0
        if shape != 0.0 or state["loaded"]:
            for load, value in zip(blade.node_forces, forces):
                mbs.SetLoadParameter(load, "loadVector", list(shape * value))
            for load, value in zip(blade.node_torques, torques):
                mbs.SetLoadParameter(load, "loadVector", list(shape * value))
            state["loaded"] = shape != 0.0
        return True

    mbs.SetPreStepUserFunction(pre_step)
    end = t0 + pulse_s + settings.record_revolutions * period
    _solve(model, settings, t0, end)
    return _rotating_record(model, sensors, t0 + pulse_s, masses, inertias)


def pulse_amplitudes(masses, inertias, settings: FreeDecaySettings, pulse_s: float):
    """Peak body-fixed nodal forces (n, 3) [N] and torques (n, 3) [N m] of the half-sine pulse.

    The pulse acts on the tip node (every flap, lag and torsion mode of a free-tipped blade moves
    there) and, with half the magnitude and the opposite sign, on the node nearest 60 % of the span.
    A half-sine of peak F and duration T has the impulse 2 F T / pi; the tip impulse is the blade
    mass times ``velocity_kick_m_s`` along the section's lead (y) and flap (z) axes, and the blade
    polar inertia times ``angular_kick_rad_s`` about its axis (x).
    """
    n = len(masses)
    scale = np.pi / (2.0 * pulse_s)
    weights = np.zeros(n)
    weights[-1] = 1.0
    weights[int(round(0.6 * (n - 1)))] = -0.5
    forces = np.zeros((n, 3))
    torques = np.zeros((n, 3))
    forces[:, 1] = forces[:, 2] = scale * masses.sum() * settings.velocity_kick_m_s * weights
    torques[:, 0] = scale * inertias.sum() * settings.angular_kick_rad_s * weights
    return forces, torques


def _solve(model: RotorModel, settings: FreeDecaySettings, t_start: float, t_end: float) -> None:
    """Generalized-alpha from ``t_start`` to ``t_end``; the final state becomes the initial state."""
    omega = model.case.rotor.omega_rad_s
    h = 2.0 * np.pi / (omega * settings.steps_per_rev)
    simulation = exu.SimulationSettings()
    integration = simulation.timeIntegration
    integration.startTime = t_start
    integration.endTime = t_end
    integration.numberOfSteps = int(round((t_end - t_start) / h))
    integration.generalizedAlpha.spectralRadius = settings.spectral_radius
    integration.newton.relativeTolerance = settings.newton_relative_tolerance
    integration.newton.modifiedNewtonJacUpdatePerStep = True
    integration.adaptiveStep = False
    integration.verboseMode = 0
    simulation.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    simulation.solution.file.write = False
    simulation.solution.sensors.writePeriod = 0.5 * h
    simulation.show.computationTime = False
    try:
        model.mbs.SolveDynamic(simulation, updateInitialValues=True)
    except (exu.SolverError, RuntimeError) as error:   # Exudyn raises on Newton failure
        t_fail = model.mbs.systemData.GetTime()
        revolution = t_fail * omega / (2.0 * np.pi)
        raise FreeDecayError(f"time integration failed at t = {t_fail:.5f} s ({revolution:.2f} rev): {error}") from error


# --- damping schedule ------------------------------------------------------------------------------


def _set_settling_damping(model: RotorModel, settings: FreeDecaySettings) -> None:
    """Hinge, pitch-link and element dampers of ``settle_damping_ratio`` of critical (module doc)."""
    mbs, omega, zeta = model.mbs, model.case.rotor.omega_rad_s, settings.settle_damping_ratio
    blade = model.blades[0]
    nu_flap, nu_lag = rigid_hinge_frequencies(model)
    if blade.bearing is not None:
        damping = np.array(blade.bearing_damping, dtype=float)
        damping[4, 4] += 2.0 * settings.settle_flap_damping_ratio * nu_flap * omega * model.flap_inertia_kgm2
        damping[5, 5] += 2.0 * zeta * nu_lag * omega * model.lag_inertia_kgm2
        mbs.SetObjectParameter(blade.bearing, "damping", damping)
    if blade.pitch_link is not None:
        inertia = _pitch_inertia(model)
        spring = model.case.root.control_stiffness_Nm_per_rad
        pitch_damping = 2.0 * zeta * np.sqrt(spring * inertia)
        mbs.SetObjectParameter(blade.pitch_link, "damping", pitch_damping / blade.horn_arm_m**2)
    beta = 2.0 * zeta / (settings.settle_reference_per_rev * omega)
    blade.structural_dampers.set_beta(mbs, beta)


def _switch_off_damping(model: RotorModel) -> None:
    mbs, blade = model.mbs, model.blades[0]
    if blade.bearing is not None:
        mbs.SetObjectParameter(blade.bearing, "damping", np.zeros((6, 6)))
    if blade.pitch_link is not None:
        mbs.SetObjectParameter(blade.pitch_link, "damping", 0.0)
    blade.structural_dampers.set_beta(mbs, 0.0)
    # The span dampers act only through the flight's pre-step function, which the free decay replaces.


def rigid_hinge_frequencies(model: RotorModel) -> tuple[float, float]:
    """Rigid-blade flap and lag frequencies [/rev] with the hinge springs (settling estimates).

    nu_beta^2 = 1 + e S / I + K_beta / (I Omega^2), nu_zeta^2 = e S / I + K_zeta / (I Omega^2), with
    S and I the first and second mass moments about the hinge (a floor of 0.1/rev for the lag).
    """
    modes = model.hinge_modes
    return modes.flap_per_rev, max(modes.lag_per_rev, 0.1)


def _pitch_inertia(model: RotorModel) -> float:
    """Polar mass moment of inertia of the blade about its pitch axis [kg m^2]."""
    geometry = model.blades[0].beam.geometry
    return float(sum(s.I_polar_kgm * length for s, length in zip(geometry.element_sections, geometry.element_lengths_m)))


# --- reading the state ------------------------------------------------------------------------------


def _frames(model: RotorModel) -> tuple[np.ndarray, np.ndarray]:
    """Precone P and root built-in twist R_tw of blade 1 (root_frame_R = P R_tw at azimuth 0)."""
    sections = model.case.blade.sections
    root_twist = rotation_about_x(sections.at(sections.r_m[0]).twist_rad)
    precone = model.blades[0].root_frame_R @ root_twist.T
    return precone, root_twist


def _steady_state(model: RotorModel, collective_rad: float) -> SteadyBladeState:
    mbs, blade = model.mbs, model.blades[0]
    psi = model.case.rotor.omega_rad_s * mbs.systemData.GetTime()
    precone, root_twist = _frames(model)
    rotation = np.asarray(mbs.GetNodeOutput(blade.beam.nodes[0], exu.OutputVariableType.RotationMatrix)).reshape(1, 3, 3)
    flap, lag, pitch = root_angles(rotation, np.array([psi]), root_twist, precone)
    link = 0.0
    if blade.pitch_link is not None:
        force = np.asarray(mbs.GetObjectOutput(blade.pitch_link, exu.OutputVariableType.Force)).reshape(1, 3)
        link = float(pitch_link_tension(force)[0])
    to_B = precone.T @ rotation_about_z(-psi)
    positions = np.array([to_B @ mbs.GetNodeOutput(n, exu.OutputVariableType.Position) for n in blade.beam.nodes])
    return SteadyBladeState(
        collective_rad=float(collective_rad), root_flap_rad=float(flap[0]), root_lag_rad=float(lag[0]),
        root_pitch_rad=float(pitch[0]), pitch_link_N=link, loads=read_sectional_loads(mbs, blade.beam),
        node_positions_B=positions,
    )


def _rotating_record(model: RotorModel, sensors: NodeSensors, t_from: float, masses, inertias) -> RotatingRecord:
    """Node displacements and rotations in B from the stored sensor data, from ``t_from`` on."""
    mbs = model.mbs
    omega = model.case.rotor.omega_rad_s
    precone, _ = _frames(model)
    first = mbs.GetSensorStoredData(sensors.positions[0])
    time_s = first[:, 0]
    keep = time_s >= t_from - 1e-9 * max(1.0, t_from)
    psi = omega * time_s[keep]
    to_B = np.einsum("ji,njk->nik", precone, np.array([rotation_about_z(-p) for p in psi]))

    def stored(sensor, columns):
        return mbs.GetSensorStoredData(sensor)[keep, 1:1 + columns]

    positions = np.array([np.einsum("nij,nj->ni", to_B, stored(s, 3)) for s in sensors.positions])
    frames = np.array([np.einsum("nij,njk->nik", to_B, stored(s, 9).reshape(-1, 3, 3)) for s in sensors.rotations])
    # Small rotation relative to the first recorded frame (linear in the deviation); the constant
    # offset from the steady frame drops out with the mean in the identification.
    relative = np.einsum("knij,kjl->knil", frames, np.swapaxes(frames[:, 0], 1, 2))
    torsion = 0.5 * (relative[:, :, 2, 1] - relative[:, :, 1, 2])
    displacement = positions - positions[:, :1]
    return RotatingRecord(
        time_s=time_s[keep] - time_s[keep][0], lag_m=displacement[:, :, 1], flap_m=displacement[:, :, 2],
        torsion_rad=torsion, node_mass_kg=np.asarray(masses), node_torsion_inertia_kgm2=np.asarray(inertias),
    )


# --- identification -----------------------------------------------------------------------------------


def identify_modes(
    record: RotatingRecord, omega_rad_s: float, settings: FreeDecaySettings = FreeDecaySettings()
) -> IdentifiedModes:
    """Modal frequencies, damping and types from a free-decay record (module doc, steps 4-5)."""
    dt_raw = float(np.median(np.diff(record.time_s)))
    samples_per_rev_raw = 2.0 * np.pi / (omega_rad_s * dt_raw)
    factor = max(int(samples_per_rev_raw // settings.samples_per_rev), 1)
    groups = (record.flap_m, record.lag_m, record.torsion_rad)
    decimated = [_decimate(g, factor) for g in groups]
    dt = dt_raw * factor
    scaled = np.vstack([g / _rms(g) for g in decimated])
    poles = esprit_poles(scaled, dt, settings.model_order, settings.components)
    residues = fit_residues(scaled, dt, poles)
    weights = (record.node_mass_kg, record.node_mass_kg, record.node_torsion_inertia_kgm2)
    physical = fit_residues(np.vstack(decimated), dt, poles)
    return _select_modes(poles, residues, physical, weights, omega_rad_s, settings)


def _rms(signals: np.ndarray) -> float:
    """Root mean square of a group of signals about their means (a floor keeps a silent group finite)."""
    return max(float(np.sqrt(np.mean((signals - signals.mean(axis=1, keepdims=True)) ** 2))), 1e-300)


def _decimate(signals: np.ndarray, factor: int) -> np.ndarray:
    """Zero-phase FIR low-pass and decimation by ``factor``; the filter's end transients are cut."""
    if factor == 1:
        return signals
    filtered = scipy.signal.decimate(signals, factor, ftype="fir", axis=1, zero_phase=True)
    trim = 20 // 2 + 1   # scipy's FIR has 20 * factor + 1 taps: half of them, in decimated samples
    return filtered[:, trim:-trim]


def esprit_poles(signals: np.ndarray, dt: float, order: int, components: int) -> np.ndarray:
    """Continuous-time poles s_k [1/s] of a multi-channel sum of damped exponentials (ESPRIT).

    ``signals`` (channels, samples) with a constant time step ``dt``. The channels (mean removed)
    are projected on their ``components`` leading principal directions; their block-Hankel matrix
    with about a third of the samples as block rows has the signal subspace U_s (``order`` leading
    left singular vectors); its shift invariance U_s[lower] = U_s[upper] Phi gives z_k = eig(Phi),
    s_k = log(z_k) / dt.
    """
    data = signals - signals.mean(axis=1, keepdims=True)
    u, singular, vt = np.linalg.svd(data, full_matrices=False)
    k = min(components, len(singular))
    reduced = singular[:k, None] * vt[:k]
    samples = reduced.shape[1]
    rows = samples // 3
    columns = samples - rows + 1
    hankel = np.vstack([reduced[:, i:i + columns] for i in range(rows)])
    left = np.linalg.svd(hankel, full_matrices=False)[0][:, :order]
    upper, lower = left[:-k], left[k:]
    shift = np.linalg.lstsq(upper, lower, rcond=None)[0]
    z = np.linalg.eigvals(shift).astype(complex)
    return np.log(z) / dt


def fit_residues(signals: np.ndarray, dt: float, poles: np.ndarray) -> np.ndarray:
    """Complex residues (poles, channels) of signals ~ mean + sum_k c_k exp(s_k t), least squares."""
    t = dt * np.arange(signals.shape[1])
    basis = np.exp(np.outer(t, poles))
    data = signals - signals.mean(axis=1, keepdims=True)
    basis = np.column_stack([basis, np.ones(len(t))])
    coefficients = np.linalg.lstsq(basis, data.T.astype(complex), rcond=None)[0]
    return coefficients[:-1]


def _select_modes(poles, residues, physical, weights, omega_rad_s, settings) -> IdentifiedModes:
    """Poles in the band, nearly undamped and carrying a share of the response; their types.

    The share of a pole is its kinetic-energy measure |s|^2 sum over the (scaled) channels of
    |c|^2, relative to the largest in the band: a velocity kick gives every mode a comparable
    kinetic energy, whereas displacement amplitudes fall as 1/omega. Fitted real poles (a slow
    trend, in pairs of large cancelling residues) lie outside the band.
    """
    frequency = poles.imag
    damping = -poles.real / np.maximum(np.abs(poles), 1e-300)
    low, high = settings.min_frequency_per_rev * omega_rad_s, settings.max_frequency_per_rev * omega_rad_s
    band = (frequency > low) & (frequency < high)
    kinetic = np.abs(poles) ** 2 * (np.abs(residues) ** 2).sum(axis=1)
    share = kinetic / max(float(kinetic[band].max(initial=0.0)), 1e-300)
    keep = np.flatnonzero(band & (np.abs(damping) < settings.max_damping_ratio) & (share > settings.min_energy_share))
    keep = keep[np.argsort(frequency[keep])]
    fractions = np.array([_energy_fractions(physical[k], weights) for k in keep]).reshape(-1, 3)
    types = tuple(MODE_TYPES[i] for i in np.argmax(fractions, axis=1))
    return IdentifiedModes(
        omega_rad_s=float(omega_rad_s), frequency_rad_s=frequency[keep], damping_ratio=damping[keep],
        energy_fractions=fractions, types=types, energy_share=share[keep],
    )


def _energy_fractions(residue: np.ndarray, weights) -> np.ndarray:
    """Kinetic-energy shares of flap, lag, torsion: sum of node mass (inertia) x |residue|^2."""
    parts, start = [], 0
    for w in weights:
        parts.append(float((w * np.abs(residue[start:start + len(w)]) ** 2).sum()))
        start += len(w)
    parts = np.array(parts)
    return parts / parts.sum()


# --- comparison ----------------------------------------------------------------------------------------


def pair_modes(identified: IdentifiedModes, reference_rad_s: np.ndarray, reference_types) -> np.ndarray:
    """For each reference mode the index of the identified mode of the same type nearest in frequency.

    Raises
    ------
    ValueError
        If a reference type has no identified mode, or two reference modes pick the same one.
    """
    chosen = []
    for frequency, kind in zip(reference_rad_s, reference_types):
        candidates = [i for i, t in enumerate(identified.types) if t == kind]
        if not candidates:
            raise ValueError(f"no identified {kind} mode (reference {frequency:.3f} rad/s); identified: "
                             f"{list(zip(np.round(identified.per_rev, 3), identified.types))}")
        chosen.append(min(candidates, key=lambda i: abs(identified.frequency_rad_s[i] - frequency)))
    if len(set(chosen)) != len(chosen):
        raise ValueError(f"reference modes share identified modes: {chosen}")
    return np.array(chosen, dtype=int)
