"""Structural damping of the multibody beam (rotor_exudyn.multibody.structural_damping).

Checks against the definition: the dampers are beta times the element stiffness on the strain
rates, C = beta K, so every mode has zeta = beta omega / 2 (free decay of a cantilever in
extension, torsion and flap bending, each from its first mode shape); a blade turning at rest in
the rotating frame feels no structural damper force.
"""
import numpy as np
import pytest
import exudyn as exu
import exudyn.itemInterface as eii
from exudyn.rigidBodyUtilities import RotationMatrix2EulerParameters

from rotor_exudyn.conventions import rotation_about_x
from rotor_exudyn.flight import FlightSettings, TrimTarget, solve_flight
from rotor_exudyn.inputs import Section, load_case
from rotor_exudyn.inputs.damping import DampingSpec
from rotor_exudyn.multibody.beam import add_beam, clamp_node_to_ground, uniform_beam_geometry
from rotor_exudyn.multibody.formulation import MultibodyFormulation
from rotor_exudyn.multibody.loads import BladeInputs, PitchLinkControl
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor
from rotor_exudyn.multibody.structural_damping import add_structural_dampers

L = 2.0
SECTION = Section(
    r_m=0.0, mass_kg_per_m=5.0, EI_flap_Nm2=1.0e4, EI_lag_Nm2=2.0e5, GJ_Nm2=5.0e3, EA_N=1.0e8,
    twist_rad=0.0, cg_offset_m=0.0, tc_offset_m=0.0, I_flap_kgm=1e-4, I_lag_kgm=1e-2, I_polar_kgm=1.01e-2,
)
SHEAR = (3.0e7, 3.0e7)
ELEMENTS = 20
ZETA = 0.02
STEPS_PER_PERIOD = 100
PERIODS = 12


def _first_mode(direction: str, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """(displacement (n, 3), rotation angles about the section axes (n, 3), circular frequency
    [rad/s]) of the continuous cantilever's first mode in ``direction``, amplitude 1e-3 at the tip
    (small: a linear free decay)."""
    displacement, rotation = np.zeros((x.size, 3)), np.zeros((x.size, 3))
    if direction == "extension":
        displacement[:, 0] = 1e-3 * np.sin(0.5 * np.pi * x / L)
        return displacement, rotation, 0.5 * np.pi / L * np.sqrt(SECTION.EA_N / SECTION.mass_kg_per_m)
    if direction == "torsion":
        rotation[:, 0] = 1e-3 * np.sin(0.5 * np.pi * x / L)
        return displacement, rotation, 0.5 * np.pi / L * np.sqrt(SECTION.GJ_Nm2 / SECTION.I_polar_kgm)
    # Flap bending: phi(x) = cosh - cos - s (sinh - sin), with beta L = 1.8751; a tip-up slope is a
    # rotation about -y.
    k = 1.875104068711961 / L
    s = (np.cosh(k * L) + np.cos(k * L)) / (np.sinh(k * L) + np.sin(k * L))
    shape = np.cosh(k * x) - np.cos(k * x) - s * (np.sinh(k * x) - np.sin(k * x))
    slope = k * (np.sinh(k * x) + np.sin(k * x) - s * (np.cosh(k * x) - np.cos(k * x)))
    scale = 1e-3 / shape[-1]
    displacement[:, 2], rotation[:, 1] = scale * shape, -scale * slope
    return displacement, rotation, k**2 * np.sqrt(SECTION.EI_flap_Nm2 / SECTION.mass_kg_per_m)


def _free_decay(direction: str, zeta_at_mode: float) -> tuple[float, float, float]:
    """(measured damping ratio, measured circular frequency [rad/s], beta [s]) of a clamped
    cantilever released from its first mode shape, with beta giving ``zeta_at_mode`` at the
    continuous beam's first frequency. Generalized-alpha at spectral radius 1 (the trapezoidal
    rule): no numerical damping."""
    geometry = uniform_beam_geometry(L, SECTION, ELEMENTS, SHEAR)
    x = geometry.node_positions_m[:, 0]
    displacement, rotation, omega = _first_mode(direction, x)
    beta = 2.0 * zeta_at_mode / omega
    mbs = exu.SystemContainer().AddSystem()
    beam = add_beam(mbs, geometry)
    for node, u, angles in zip(beam.nodes, displacement, rotation):
        reference = np.asarray(mbs.GetNodeParameter(node, "referenceCoordinates"))
        turn = rotation_about_x(angles[0]) @ _about_y(angles[1])
        parameters = np.asarray(RotationMatrix2EulerParameters(turn))   # reference frames are the identity
        mbs.SetNodeParameter(node, "initialCoordinates", list(u) + list(parameters - reference[3:]))
    clamp_node_to_ground(mbs, beam.nodes[0])
    add_structural_dampers(mbs, beam, beta)
    output = {"extension": (exu.OutputVariableType.Displacement, 0), "torsion": (exu.OutputVariableType.Rotation, 0),
              "flap": (exu.OutputVariableType.Displacement, 2)}[direction]
    sensor = mbs.AddSensor(eii.SensorNode(nodeNumber=beam.nodes[-1], outputVariableType=output[0], storeInternal=True, writeToFile=False))
    mbs.Assemble()
    settings = exu.SimulationSettings()
    period = 2.0 * np.pi / omega
    settings.timeIntegration.numberOfSteps = STEPS_PER_PERIOD * PERIODS
    settings.timeIntegration.endTime = PERIODS * period
    settings.timeIntegration.generalizedAlpha.spectralRadius = 1.0
    settings.timeIntegration.newton.relativeTolerance = 1e-10
    settings.timeIntegration.verboseMode = 0
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = 0.0
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    exu.SolveDynamic(mbs, settings)
    data = mbs.GetSensorStoredData(sensor)
    t, signal = data[:, 0], data[:, 1 + output[1]]
    zeta, measured_omega = _decay_of_peaks(t, signal)
    return zeta, measured_omega, beta


def _about_y(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _decay_of_peaks(t: np.ndarray, signal: np.ndarray) -> tuple[float, float]:
    """Damping ratio and circular frequency from the positive peaks after the first two periods
    (the higher modes, more damped, have died down): each peak refined by a parabola through
    its three samples, ln(peak) fitted linearly in time."""
    i = np.flatnonzero((signal[1:-1] > signal[:-2]) & (signal[1:-1] >= signal[2:]) & (signal[1:-1] > 0.0)) + 1
    left, centre, right = signal[i - 1], signal[i], signal[i + 1]
    shift = 0.5 * (left - right) / (left - 2.0 * centre + right)
    h = t[1] - t[0]
    times, peaks = t[i] + shift * h, centre - 0.25 * (left - right) * shift
    keep = times > 2.0 * (times[1] - times[0])
    period = np.mean(np.diff(times[keep]))
    slope = np.polyfit(times[keep], np.log(peaks[keep]), 1)[0]
    omega_d = 2.0 * np.pi / period
    decay = -slope
    return decay / np.hypot(omega_d, decay), np.hypot(omega_d, decay)


@pytest.mark.parametrize("direction", ["extension", "torsion", "flap"])
def test_every_strain_is_damped_with_zeta_beta_omega_over_two(direction):
    # C = beta K: the mode decays with beta omega / 2 at its own (discrete) frequency. The
    # trapezoidal rule's relative error in the decay at 100 steps a period is (omega h)^2 / 12 =
    # 3.3e-4; measured -2.6e-4 (extension), -3.3e-4 (torsion), -7.2e-4 (flap, whose strain energy
    # is partly in the undamped shear: -1.5e-3 with a third of the shear stiffness, -4.7e-4 at 200
    # steps a period). Without the axial dampers the extension decays not at all.
    zeta, omega, beta = _free_decay(direction, ZETA)
    assert zeta == pytest.approx(0.5 * beta * omega, rel=1.5e-3)


@pytest.mark.parametrize("direction", ["extension", "torsion", "flap"])
def test_without_beta_the_cantilever_does_not_decay(direction):
    # The decay above is the dampers': the integrator at spectral radius 1 adds none (measured
    # below 1e-6).
    zeta, _, _ = _free_decay(direction, 0.0)
    assert abs(zeta) < 1e-5


def test_a_blade_at_rest_in_the_rotating_frame_feels_no_structural_damper_force(tmp_path):
    # The test blade's steady collective state: each element turns at Omega, but its strain
    # rates, which the dampers see, vanish. The scales are what the dampers would feel on the
    # whole relative velocity of their nodes (Omega times the chord: a damper along a node's axis
    # sees part of it when the axis is off the chord) and on the absolute angular velocity Omega.
    from test_flight_damping import OMEGA, _SteadyAirloads, articulated_case

    case = load_case(articulated_case(tmp_path))
    damping = DampingSpec(flap_ratio=0.04, lag_ratio=0.05, structural_ratio=0.01)
    model = build_rotor(case, MultibodyOptions(damping=damping))
    settings = FlightSettings(max_revolutions=40, progress=False)
    inputs = BladeInputs(PitchLinkControl(), airloads=_SteadyAirloads())
    solution = solve_flight(MultibodyFormulation(model, inputs, settings), TrimTarget(np.radians(8.0), 0.0, 0.0), settings)
    assert solution.converged
    mbs, blade = model.mbs, model.blades[0]
    dampers = blade.structural_dampers
    beta = 2.0 * damping.structural_ratio / (damping.structural_frequency_per_rev * OMEGA)
    axial = np.array([np.linalg.norm(mbs.GetObjectOutput(d, exu.OutputVariableType.Force)) for d in dampers.axial])
    axial_scale = beta * np.array(dampers.axial_unit) * OMEGA * blade.beam.geometry.element_lengths_m
    torque = np.array([np.linalg.norm(mbs.GetObjectOutput(d, exu.OutputVariableType.TorqueLocal)) for d in dampers.rotational])
    torque_scale = beta * np.array([np.abs(unit).max() for unit in dampers.rotational_unit]) * OMEGA
    # Measured 2.3e-9 and 7.7e-8: the blade is at rest only to the march's periodicity tolerance
    # (2e-3). A damper along a node axis 1 deg off the chord would feel 1.7e-2.
    assert (axial / axial_scale).max() < 1e-8
    assert (torque / torque_scale).max() < 3e-7
