"""The four-blade multibody rotor on the swashplate-servo subsystem in Exudyn, against the
standalone swashplate model: the force transfer of a massless plate, the plate's free-decay
frequencies and the static control-system stiffness (paper Fig. 19)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import exudyn as exu
import exudyn.itemInterface as eii

from rotor_exudyn import swashplate as sp
from rotor_exudyn.airloads import load_flight_case
from rotor_exudyn.flight import FlightSettings, TrimTarget, damper_force, flight_airloads
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.formulation import MultibodyFormulation
from rotor_exudyn.multibody.loads import BladeInputs, ServoControl
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor
from rotor_exudyn.multibody.swashplate import SwashplateCoupling, add_swashplate

DATA = sp.DEFAULT_PARAMETERS.parent


@pytest.fixture(scope="module")
def params():
    return sp.load_parameters()


@pytest.fixture(scope="module")
def massless_run(params):
    """Two revolutions of counter 9017 on a massless plate: the servo loads and every blade's
    pitch-link load over the second, on blade 1's azimuth."""
    case, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / "c9017" / "case.toml")
    model = build_rotor(case, MultibodyOptions(damping=flight.spec.damping), swashplate=SwashplateCoupling(params, 0.0))
    inputs = BladeInputs(ServoControl(), damper_force(flight), flight_airloads(flight))
    formulation = MultibodyFormulation(model, inputs, FlightSettings(progress=False))
    controls = formulation.initial_controls(TrimTarget.from_controls(flight.spec.controls))
    for _ in range(2):
        loads = formulation.advance_revolution(controls, 0.9)
    n = loads[0].psi_rad.size
    # blade k's sample j is at its own azimuth 2 pi j / n, i.e. at blade 1's azimuth 2 pi (j - k n / 4) / n
    tensions = np.stack([np.roll(blade.pitch_link_N, -k * n // 4) for k, blade in enumerate(loads)], axis=1)
    return formulation.last_servo_loads, tensions


def test_a_massless_plate_passes_the_pitch_link_loads_to_the_servos_by_statics_alone(params, massless_run):
    """Three servos hold the three plate coordinates: without inertia, G^T R = sum_k g_k P_k cos i
    at every instant, whatever the servo stiffness or damping (the standalone transfer, eqs.
    3-5 and 15-17, of the run's own pitch-link loads). Checked at every step of a revolution that
    is still far from periodic; agreement to the Newton tolerance (1e-5 relative; 5e-6 measured)."""
    servo, tensions = massless_run
    pull = servo.pitch_link_pull_N
    # the pull is the tension times the cosine of the link's lean: 8.6 deg at rest, changed by the
    # horn's turning with the pitch (11 deg collective, 7 deg cyclic: 1 deg more lean at most)
    lean = np.degrees(np.arccos(pull / tensions))
    assert np.abs(lean - np.degrees(params.pitch_link.inclination_rad)).max() < 1.5
    net = sp.net_pitch_link_load(servo.psi_rad, pull, params.pitch_link_radius_m, params.pitch_link_phase_rad)
    standalone = sp.servo_loads_from_reactions(net.P_z_N, net.P_x_Nm, net.P_y_Nm, params.servo_radius_m,
                                               params.pitch_link_phase_rad)
    scale = np.abs(standalone).max()
    assert scale > 1e3
    np.testing.assert_allclose(servo.loads_N, standalone, rtol=0.0, atol=1e-5 * scale)


def matrix_pencil_frequencies(signals: np.ndarray, dt: float, order: int) -> np.ndarray:
    """Damped natural frequencies [rad/s] of a sum of ``order`` damped exponentials sampled at dt,
    (channels, n) (the matrix-pencil method: shift-invariance of the Hankel matrices' signal space)."""
    rows = signals.shape[1] // 2
    hankel = np.vstack([np.column_stack([s[i:i + rows] for i in range(signals.shape[1] - rows)]) for s in signals])
    u, _, _ = np.linalg.svd(hankel, full_matrices=False)
    u = u[:, :order].reshape(signals.shape[0], rows, order)
    upper, lower = u[:, :-1].reshape(-1, order), u[:, 1:].reshape(-1, order)
    roots = np.linalg.eigvals(np.linalg.lstsq(upper, lower, rcond=None)[0])
    return np.sort(np.abs(np.angle(roots[np.angle(roots) > 0]))) / dt


@pytest.mark.parametrize("mass_kg", [50.0, 75.0, 85.0])
def test_the_exudyn_plate_rings_at_the_standalone_models_frequencies(params, mass_kg):
    """Free decay of the Exudyn plate alone (servo damping off, gyroscopic coupling on) against
    ``swashplate frequencies`` (the eigenvalues of the same 3-DOF equations). Without numerical
    damping (spectral radius 1) Exudyn's generalized-alpha is the trapezoidal rule, which turns
    an eigenvalue s into z = (1 + s h / 2) / (1 - s h / 2): a mode of frequency omega rings at
    omega_d = (2 / h) arctan(omega h / 2), 0.9 % low at 33/rev with 360 steps per revolution;
    undone exactly, the frequencies agree to 1e-10."""
    undamped = dataclasses.replace(params, servo_damping_Ns_per_m=(0.0, 0.0, 0.0))
    expected = sp.natural_frequencies_per_rev(sp.build_dynamics(undamped, mass_kg))
    mbs = exu.SystemContainer().AddSystem()
    plate = add_swashplate(mbs, SwashplateCoupling(undamped, mass_kg), [], [])
    mbs.SetNodeParameter(plate.node, "initialCoordinates", [1e-4, 2e-4, -3e-4])
    mbs.Assemble()
    settings = exu.SimulationSettings()
    revolutions, steps = 2.0, 720
    settings.timeIntegration.numberOfSteps = steps
    settings.timeIntegration.endTime = revolutions * 2.0 * math.pi / params.omega_rad_s
    settings.timeIntegration.generalizedAlpha.spectralRadius = 1.0   # no numerical damping of the free decay
    settings.timeIntegration.verboseMode = 0
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = settings.timeIntegration.endTime / steps
    mbs.SolveDynamic(settings)
    data = mbs.GetSensorStoredData(plate.coordinates_sensor)
    h = data[1, 0] - data[0, 0]
    ringing = matrix_pencil_frequencies(data[:, 1:4].T, h, 6)
    frequencies = 2.0 / h * np.tan(ringing * h / 2.0) / params.omega_rad_s
    assert np.abs(ringing / params.omega_rad_s / expected - 1.0).max() > 5e-3   # the correction is not idle
    np.testing.assert_allclose(frequencies, expected, rtol=3e-10)   # 1.2e-10 measured


class StaticRotor:
    """The four-blade rotor on the swashplate at rest, flap and lag hinges held, root moments applied
    about each blade's pitch axis: Kufeld and Johnson's ground test that the paper's Fig. 19 simulates.

    At rest the hub's constant-speed constraint is replaced by a fixed hub; 4 blade elements suffice,
    the root pitch is read at the root node, inboard of any blade flexibility. Stiff hinge springs stand
    for the test's support of the blades (the standalone model has only the pitch degree of freedom).
    """

    def __init__(self, params):
        case = load_case(DATA / "blade.toml")
        held = dataclasses.replace(case.root, flap_spring_Nm_per_rad=1e10, lag_spring_Nm_per_rad=1e10)
        at_rest = dataclasses.replace(case, rotor=dataclasses.replace(case.rotor, omega_rad_s=1e-6),
                                      blade=dataclasses.replace(case.blade, elements=4), root=held)
        self.model = model = build_rotor(at_rest, swashplate=SwashplateCoupling(params, params.mass_kg))
        mbs = self.mbs = model.mbs
        for index in range(mbs.systemData.NumberOfObjects()):
            item = mbs.GetObject(index)
            if item["objectType"] == "ConnectorCoordinate" and item["velocityLevel"]:
                mbs.SetObjectParameter(index, "activeConnector", False)
        ground = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(eii.NodePointGround()), coordinate=0))
        spin = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=model.hub_node, coordinate=5))
        mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[ground, spin]))
        self.axes = [np.array([math.cos(b.azimuth_offset_rad), math.sin(b.azimuth_offset_rad), 0.0]) for b in model.blades]
        self.loads = [mbs.AddLoad(eii.LoadTorqueVector(markerNumber=mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=b.beam.nodes[0])),
                                                       loadVector=[0.0, 0.0, 0.0])) for b in model.blades]
        mbs.Assemble()
        self.settings = exu.SimulationSettings()
        self.settings.staticSolver.verboseMode = 0
        self.settings.staticSolver.newton.relativeTolerance = 1e-8
        self.settings.solution.file.write = False

    def root_pitch_rad(self, moments_Nm) -> np.ndarray:
        """Nose-up root pitch of blades 1-4 under nose-up root moments [N m]."""
        for load, moment, axis in zip(self.loads, moments_Nm, self.axes):
            self.mbs.SetLoadParameter(load, "loadVector", list(moment * axis))
        self.mbs.SolveStatic(self.settings)
        pitch = []
        for blade, axis in zip(self.model.blades, self.axes):
            now, ref = (np.asarray(self.mbs.GetNodeOutput(blade.beam.nodes[0], exu.OutputVariableType.RotationMatrix, kind)).reshape(3, 3)
                        for kind in (exu.ConfigurationType.Current, exu.ConfigurationType.Reference))
            turn = now @ ref.T
            pitch.append(0.5 * np.array([turn[2, 1] - turn[1, 2], turn[0, 2] - turn[2, 0], turn[1, 0] - turn[0, 1]]) @ axis)
        return np.array(pitch)

    def stiffness_Nm_per_rad(self, case: sp.StaticLoadCase, scale: float) -> float:
        """Delta M / Delta theta of the measured blade for ``scale`` times the case's moment increment,
        by central differences (+ and - the increment): the odd, first-order geometric terms cancel."""
        increment = scale * (np.array(case.moments_Nm) - np.array(case.baseline_Nm))
        response = 0.5 * (self.root_pitch_rad(increment) - self.root_pitch_rad(-increment))
        return float(increment[case.measured_blade] / response[case.measured_blade])


def test_the_coupled_rotors_static_control_stiffness_is_the_standalone_models(params):
    """Collective, reactionless and the two cyclic cases (Fig. 19) at psi = 0, Exudyn (blades, leaning
    links, plate on its servos) against ``swashplate static`` (vertical links on the linear plate).
    They differ by the geometry of finite rotation only: the difference falls as the load squared
    (3e-3 at the paper's 1824 ft lb for collective, 3e-5 at a tenth of it, measured)."""
    rotor = StaticRotor(params)
    errors = {}
    for scale in (0.25, 0.1):
        for case in sp.STATIC_CASES:
            standalone = sp.static_response(case, [0.0], params).stiffness_Nm_per_rad[0]
            errors[case.name, scale] = rotor.stiffness_Nm_per_rad(case, scale) / standalone - 1.0
    for case in sp.STATIC_CASES:
        assert abs(errors[case.name, 0.1]) < 5e-5, case.name
        # second order in the load: a 2.5 times larger load, a 6.25 times larger difference
        assert errors[case.name, 0.25] / errors[case.name, 0.1] == pytest.approx(6.25, rel=0.05), case.name


@pytest.fixture(scope="module")
def periodic_run():
    """Counter 9017 on the 75 kg plate, marched to the periodicity test, which watches the servo
    loads too (35 revolutions, about 100 s: the one converged march of the four-blade rotor in the
    suite)."""
    from rotor_exudyn.run import run_flight

    params = sp.load_parameters()
    return run_flight(DATA / "blade.toml", DATA / "c9017" / "case.toml", "multibody", FlightSettings(progress=False),
                      swashplate=SwashplateCoupling(params, 75.0))


def test_identical_blades_load_the_servos_at_4n_per_rev_only(periodic_run):
    """Four identical blades, each a quarter revolution behind the one before: every servo load is
    periodic in a quarter revolution. The blades are identical only to what the march has left:
    it stops once the servo loads change by less than 2e-3 of their largest oscillatory harmonic
    in a revolution, and the blades' differences decay with the rest of the transient (estimated
    remaining error 3.7e-3, which overstates the error 2-5 times); the servo loads' other
    harmonics are 1.5e-3 of their largest 4n/rev one (measured at 75 kg)."""
    run = periodic_run
    assert run.solution.converged
    _, four, other = _servo_harmonics(run)
    assert other < 3e-3 * four
    assert run.solution.estimated_error < 1e-2


@pytest.fixture(scope="module")
def newton_picard_run():
    """The same flight with ``--periodic newton-picard``: every blade and the plate corrected at
    the end of every quarter revolution with the rotor's quarter map, linearised along the first
    quarter after the settling; the linearised quarter shared with a forked copy of the process
    (``FlightSettings.processes``, as ``run`` does on two cores)."""
    from rotor_exudyn.run import run_flight

    return run_flight(DATA / "blade.toml", DATA / "c9017" / "case.toml", "multibody",
                      FlightSettings(progress=False, periodic_method="newton-picard", processes=2),
                      swashplate=SwashplateCoupling(sp.load_parameters(), 75.0))


def _servo_harmonics(run):
    harmonics = run.servo_loads.harmonics()
    four = max(h.amplitude[n] for h in harmonics.values() for n in (4, 8, 12))
    other = max(h.amplitude[n] for h in harmonics.values() for n in range(1, 13) if n % 4)
    return harmonics, four, other


def test_newton_picard_on_the_plate_converges_with_identical_blades_to_the_marchs_loads(newton_picard_run, periodic_run):
    """Newton-Picard on the rotor on the plate: periodic after 9 revolutions, servo loads included
    (the march: 35). Against a march of 97 revolutions trimmed to 1e-3 deg, Newton-Picard's
    harmonics of blade 1 are within 5.0e-5 of the group scale and its servo loads' within 5.0e-4 of
    their largest oscillatory one (docs/periodic_solution.md)."""
    from rotor_exudyn.flight.periodicity import complex_harmonics, periodic_change

    run, march = newton_picard_run, periodic_run
    assert run.solution.converged and run.solution.revolutions <= 9
    assert run.multipliers_of == "rotor on the plate, quarter revolution (linearised)"
    harmonics, four, other = _servo_harmonics(run)
    # Measured 3.7e-4 (the march 1.5e-3): every blade is corrected every quarter, so the blades'
    # differences fall with the rest of the change, which the last quarter corrections take
    # down faster than a revolution at a time.
    assert other < 8e-4 * four
    ours, theirs = run.solution.loads[0], march.solution.loads[0]
    difference = periodic_change([complex_harmonics(r, 10) for r in theirs.monitored()],
                                 [complex_harmonics(r, 10) for r in ours.monitored()], theirs.signal_groups())
    # Measured 4.4e-4: the march's own remaining transient (Newton-Picard is within 5.0e-5 of the
    # long march).
    assert difference < 1e-3, difference
    # The 4/rev servo loads, the plate's sum of four blades: 333.50 / 35.39 / 181.78 N against the
    # march's 333.16 / 35.24 / 181.75 N (1.02e-3 of the largest apart) and the long march's
    # 333.41 / 35.34 / 181.75 N. The march is 7.5e-4 of the largest from the long one and
    # Newton-Picard 2.7e-4 on the other side: the bound is their sum and a margin for the march's
    # remaining transient.
    march_harmonics, march_four, _ = _servo_harmonics(march)
    for name, h in harmonics.items():
        assert abs(h.amplitude[4] - march_harmonics[name].amplitude[4]) < 1.3e-3 * march_four, name


def test_newton_picard_on_a_massless_plate_converges_and_keeps_its_statics(params):
    """Counter 9017 on a massless plate, corrected every quarter revolution: periodic after 9
    revolutions, and in the last one, at every step, the servo loads are still the statics of the
    run's own pitch-link pulls (the standalone transfer, as in the march above): the corrections
    written into the plate's state at the quarters' ends leave no step out of equilibrium, to the
    Newton tolerance (1e-5 relative; 5.5e-6 measured)."""
    from rotor_exudyn.run import run_flight

    run = run_flight(DATA / "blade.toml", DATA / "c9017" / "case.toml", "multibody",
                     FlightSettings(progress=False, periodic_method="newton-picard", processes=2),
                     swashplate=SwashplateCoupling(params, 0.0))
    assert run.solution.converged and run.solution.revolutions <= 9
    servo = run.servo_loads
    net = sp.net_pitch_link_load(servo.psi_rad, servo.pitch_link_pull_N, params.pitch_link_radius_m, params.pitch_link_phase_rad)
    standalone = sp.servo_loads_from_reactions(net.P_z_N, net.P_x_Nm, net.P_y_Nm, params.servo_radius_m,
                                               params.pitch_link_phase_rad)
    scale = np.abs(standalone).max()
    np.testing.assert_allclose(servo.loads_N, standalone, rtol=0.0, atol=1e-5 * scale)


def test_the_seven_dof_model_and_the_exudyn_rotor_need_the_same_servo_strokes(periodic_run):
    """Both trim blade 1 to the flight's root pitch. The Exudyn rotor's servo strokes, put into the
    7-DOF model with the airloads' root pitching moment, give that root pitch to within 1 deg
    (measured 0.72, 0.94 and -0.55 deg on theta_0, theta_1c, theta_1s; a wrong sign or phase of the
    coupling would be off by the 7-14 deg of the controls themselves). What is left is the 7-DOF
    blade: one rigid torsion degree of freedom loaded by the aerodynamic moment alone, without the
    elastic blade's inertial and centrifugal torsion moments; its pitch-link load is 7960 N peak to
    peak against the Exudyn blade's 1120 N, and the difference times the control compliance is
    about 1 deg."""
    from rotor_exudyn.models.swashplate_uh60a import airload_root_moment

    run = periodic_run
    model = sp.build_coupled_model(run.swashplate.params, run.swashplate.mass_kg)
    moment, _ = airload_root_moment(DATA / "c9017" / "case.toml")
    strokes = run.solution.trim.controls
    seven_dof = sp.solve_coupled_periodic(model, moment, strokes).root_pitch_controls_rad()
    difference = np.degrees(seven_dof - run.solution.trim.achieved_rad)
    assert np.abs(difference).max() < 1.0
    assert run.solution.trim.trimmed_within_rad < run.settings.trim_tolerance_rad   # 1.3e-3 deg measured


def rigid_body_plate_frequencies(params, mass_kg: float, steps_per_rev: int = 720) -> np.ndarray:
    """Free decay of a plate built from Exudyn rigid bodies instead of the 3-DOF equations: a
    stationary ring (heave and tilt only) on three vertical servo springs, and on a bearing in it a
    rotating ring held at Omega; the masses and tilt inertias split by ``rotating_mass_fraction``,
    each ring a thin disk (polar inertia twice the diametral one). Frequencies [per rev] of heave and
    the stationary ring's normal, matrix pencil, trapezoidal shift undone."""
    fraction, inertia, omega = params.rotating_mass_fraction, params.tilt_inertia_kgm2(mass_kg), params.omega_rad_s
    mbs = exu.SystemContainer().AddSystem()
    ground = mbs.AddObject(eii.ObjectGround())
    still = mbs.AddNode(eii.NodeRigidBodyEP(referenceCoordinates=[0.0] * 3 + [1.0, 0.0, 0.0, 0.0]))
    spinning = mbs.AddNode(eii.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6, initialVelocities=[0.0] * 5 + [omega]))
    rings = [mbs.AddObject(eii.ObjectRigidBody(nodeNumber=node, mass=share * mass_kg,
                                               inertia=[share * inertia, share * inertia, 2.0 * share * inertia, 0.0, 0.0, 0.0]))
             for node, share in ((still, 1.0 - fraction), (spinning, fraction))]
    frames = [mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body)) for body in (ground, *rings)]
    mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=frames[:2], constrainedAxes=[1, 1, 0, 0, 0, 1]))   # heave, tilt
    mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=frames[1:], constrainedAxes=[1, 1, 1, 1, 1, 0]))   # the bearing
    fixed = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(eii.NodePointGround()), coordinate=0))
    spin = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=spinning, coordinate=5))
    mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[fixed, spin], offset=omega, velocityLevel=True))
    for azimuth, stiffness in zip(params.servo_azimuth_rad, params.servo_stiffness_N_per_m):
        point = params.servo_radius_m * np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
        top = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=rings[0], localPosition=list(point)))
        foot = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=ground, localPosition=list(point - [0.0, 0.0, 0.5])))
        mbs.AddObject(eii.ObjectConnectorSpringDamper(markerNumbers=[foot, top], stiffness=stiffness, referenceLength=0.5))
    mbs.SetNodeParameter(still, "initialCoordinates", [0.0, 0.0, 1e-5, 0.0, 0.0, 0.0, 0.0])
    mbs.SetNodeParameter(still, "initialVelocities", [0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.0])   # starts every mode
    position, rotation = (mbs.AddSensor(eii.SensorNode(nodeNumber=still, outputVariableType=kind, storeInternal=True))
                          for kind in (exu.OutputVariableType.Position, exu.OutputVariableType.RotationMatrix))
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.timeIntegration.numberOfSteps = 2 * steps_per_rev
    settings.timeIntegration.endTime = 2 * 2.0 * math.pi / omega
    settings.timeIntegration.generalizedAlpha.spectralRadius = 1.0
    settings.timeIntegration.newton.relativeTolerance = 1e-7
    settings.timeIntegration.verboseMode = 0
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = settings.timeIntegration.endTime / settings.timeIntegration.numberOfSteps
    mbs.SolveDynamic(settings)
    heave = mbs.GetSensorStoredData(position)
    normal = mbs.GetSensorStoredData(rotation)[:, 1:].reshape(-1, 3, 3)[:, :, 2]
    h = heave[1, 0] - heave[0, 0]
    ringing = matrix_pencil_frequencies(np.vstack([heave[:, 3] - heave[:, 3].mean(), normal[:, 0], normal[:, 1]]), h, 6)
    return 2.0 / h * np.tan(ringing * h / 2.0) / omega


@pytest.mark.parametrize("mass_kg", [50.0, 75.0])
def test_a_rigid_body_plate_rings_at_the_derived_gyroscopic_frequencies_not_the_papers(params, mass_kg):
    """The 3-DOF model's rotation terms against Exudyn's own rigid-body dynamics of two rings: the
    derived gyroscopic form agrees to the step error left after the trapezoidal correction (finite
    rotations and the index-3 bearing: 1.8e-6 at 720 steps per revolution, 1.2e-7 at 4000, measured);
    the paper's form (I Omega^2 added to the tilt stiffness) is 0.4 % (50 kg) and 0.6 % (75 kg) off the first
    frequency, a thousand times the tolerance."""
    undamped = dataclasses.replace(params, servo_damping_Ns_per_m=(0.0, 0.0, 0.0))
    rigid = rigid_body_plate_frequencies(undamped, mass_kg)
    derived = sp.natural_frequencies_per_rev(sp.build_dynamics(undamped, mass_kg, sp.RotationTerms.GYROSCOPIC))
    paper = sp.natural_frequencies_per_rev(sp.build_dynamics(undamped, mass_kg, sp.RotationTerms.PAPER))
    np.testing.assert_allclose(rigid, derived, rtol=3e-6)
    assert np.abs(rigid / paper - 1.0).max() > 3e-3
