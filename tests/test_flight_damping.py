"""Flap and lag damping distributed along the span (rotor_exudyn.flight.damping) on the multibody blade.

Checks: the rigid flap mode gets the stated damping ratio (free decay, against the case's ratio);
the span-damper loads equal Exudyn's implicit connectors' and damp the velocity relative to the hub;
a blade at rest in the rotating frame feels no damping force; and, the reason the damping is
distributed, the moments about the feathering axis at the root balance harmonic by harmonic.
"""
from pathlib import Path

import numpy as np
import pytest
import exudyn as exu
import exudyn.itemInterface as eii

from rotor_exudyn.analysis.harmonics import harmonics
from rotor_exudyn.flight import FlightSettings, TrimTarget, solve_flight
from rotor_exudyn.flight.damping import distributed_dampers, rigid_hinge_modes
from rotor_exudyn.inputs import load_case
from rotor_exudyn.inputs.damping import DampingSpec
from rotor_exudyn.multibody.formulation import MultibodyFormulation
from rotor_exudyn.multibody.loads import BladeInputs, PitchLinkControl
from rotor_exudyn.flight.periodicity import complex_harmonics, periodic_change
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor
from rotor_exudyn.multibody.span_damping import SpanDamping

DATA = Path(__file__).parent / "data"
OMEGA = 27.0


def articulated_case(tmp_path: Path, pitch_link: bool = True, ei_scale: float = 1.0, elements: int = 20,
                     lag_spring_Nm_per_rad: float = 0.0) -> Path:
    """The uniform articulated test blade without its lag hinge dashpot (the lag damping is the
    span dampers' here); without the pitch link the pitch is locked; EI scaled by ``ei_scale``."""
    toml = (DATA / "articulated_blade.toml").read_text().replace("lag_damper_Nms_per_rad = 4400.0\n", "")
    toml = toml.replace("elements = 20", f"elements = {elements}").replace("[root]\n", f"[root]\nlag_spring_Nm_per_rad = {lag_spring_Nm_per_rad!r}\n")
    if not pitch_link:
        toml = toml.replace("control_stiffness_Nm_per_rad = 84673.0\n", "").replace("pitch_horn_arm_m = 0.1756\n", "")
    lines = (DATA / "articulated_blade.csv").read_text().splitlines()
    header = lines.index(next(line for line in lines if line.startswith("r_m,")))
    columns = lines[header].split(",")
    rows = []
    for line in lines[header + 1:]:
        values = line.split(",")
        for name in ("EI_flap_Nm2", "EI_lag_Nm2"):
            values[columns.index(name)] = repr(float(values[columns.index(name)]) * ei_scale)
        rows.append(",".join(values))
    (tmp_path / "articulated_blade.csv").write_text("\n".join(lines[:header + 1] + rows) + "\n")
    path = tmp_path / "blade.toml"
    path.write_text(toml)
    return path


def test_lumped_dampers_give_the_rigid_mode_exactly_the_stated_ratio():
    # A uniform blade in four lumps: C = sum c_j (r_j - e)^2 must equal 2 zeta nu Omega I.
    r, length, mass = np.array([1.0, 3.0, 5.0, 7.0]), np.full(4, 2.0), np.full(4, 20.0)
    modes = rigid_hinge_modes(r, mass, 0.5, OMEGA)
    c = distributed_dampers(r, length, 0.5, modes.inertia_kgm2, modes.flap_per_rev, OMEGA, 0.04)
    assert (c * (r - 0.5) ** 2).sum() == pytest.approx(2 * 0.04 * modes.flap_per_rev * OMEGA * modes.inertia_kgm2, rel=1e-12)
    # Weighted like blade-element damping: per unit length proportional to r.
    assert np.allclose(c / (r * length), c[0] / (r[0] * length[0]), rtol=1e-12)
    # nu_beta^2 = 1 + e S / I without a spring (a uniform blade hinged at e).
    assert modes.flap_per_rev**2 == pytest.approx(1.0 + 0.5 * (mass * (r - 0.5)).sum() / modes.inertia_kgm2, rel=1e-12)


class _FlapPulse:
    """A normal load of 300 N/m for the first 60 deg of azimuth, then nothing: a free flap decay."""

    def at_points(self, r_m, qc_offset_m):
        return lambda psi: np.outer([0.0, 300.0 if psi < np.pi / 3 else 0.0, 0.0], np.ones(len(r_m)))


def _free_flap_decay(case_path, flap_ratio: float, revolutions: int = 6) -> np.ndarray:
    """Root flap angle [rad] over ``revolutions`` revolutions after the pulse, 1 deg steps."""
    model = build_rotor(load_case(case_path), MultibodyOptions(damping=DampingSpec(flap_ratio=flap_ratio)))
    settings = FlightSettings(max_revolutions=revolutions, settling_revolutions=0, ramp_revolutions=0.0, progress=False)
    formulation = MultibodyFormulation(model, BladeInputs(PitchLinkControl(), airloads=_FlapPulse()), settings)
    return np.concatenate([formulation.advance_revolution(np.zeros(3), None)[0].root_flap_rad for _ in range(revolutions)])


def damping_ratio(signal: np.ndarray, frequency_per_rev: float, start: int) -> float:
    """Damping ratio of a free decay: least-squares fit of c + A exp(-sigma psi) cos(nu_d psi + phi)."""
    from scipy.optimize import curve_fit

    psi = np.arange(start, len(signal)) * 2.0 * np.pi / 360.0
    x = signal[start:]

    def decay(psi, c, a, sigma, nu, phase):
        return c + a * np.exp(-sigma * (psi - psi[0])) * np.cos(nu * psi + phase)

    guess = (x.mean(), 0.5 * np.ptp(x), 0.0, frequency_per_rev, 0.0)
    best = min((curve_fit(decay, psi, x, p0=guess[:4] + (p,), maxfev=20000) for p in np.linspace(0, 2 * np.pi, 8, endpoint=False)),
               key=lambda fit: np.sum((decay(psi, *fit[0]) - x) ** 2))[0]
    sigma, nu = best[2], best[3]
    return float(sigma / np.hypot(sigma, nu))


def test_span_dampers_give_the_rigid_flap_mode_the_stated_damping_ratio(tmp_path):
    # A stiff blade (EI x 100, pitch locked) flapping freely after a 60 deg load pulse: its decay
    # is the rigid flap mode's. Measured 0.03991 for 0.04 (and 1e-5 for 0: the integrator's own
    # dissipation at 1/rev is nil); 1 % allows for the blade's residual elasticity and the fit.
    case = articulated_case(tmp_path, pitch_link=False, ei_scale=100.0, elements=10)
    nu = build_rotor(load_case(case)).hinge_modes.flap_per_rev
    assert damping_ratio(_free_flap_decay(case, 0.04), nu, start=90) == pytest.approx(0.04, rel=1e-2)


class _HarmonicAirloads:
    """Normal force, chord force and pitching moment with 0-5/rev content outboard of 1.5 m."""

    def at_points(self, r_m, qc_offset_m):
        outboard = (np.asarray(r_m) > 1.5).astype(float)

        def loads(psi):
            shape = 1.0 + 0.3 * np.cos(psi) - 0.2 * np.sin(2 * psi) + 0.1 * np.cos(3 * psi + 0.4) + 0.08 * np.sin(4 * psi) + 0.06 * np.cos(5 * psi)
            return np.outer([-20.0 * shape, 500.0 * shape, -15.0 * shape + 10.0 * np.sin(3 * psi)], outboard)

        return loads


@pytest.fixture(scope="module")
def trimmed_cyclic(tmp_path_factory):
    """The articulated test blade trimmed to 10 deg collective and 2 / -5 deg cyclic under
    harmonic airloads and a 1-2/rev lag-damper force, with 4 % flap and 5 % lag damping."""
    case = load_case(articulated_case(tmp_path_factory.mktemp("cyclic")))
    model = build_rotor(case, MultibodyOptions(damping=DampingSpec(flap_ratio=0.04, lag_ratio=0.05, structural_ratio=0.01)))
    inputs = BladeInputs(PitchLinkControl(), damper_force_N=lambda psi: 2000.0 * np.cos(psi) + 800.0 * np.sin(2 * psi),
                         airloads=_HarmonicAirloads())
    settings = FlightSettings(max_revolutions=60, progress=False)
    solution = solve_flight(MultibodyFormulation(model, inputs, settings), TrimTarget(*np.radians([10.0, 2.0, -5.0])), settings)
    return model, solution


def _last_revolution(mbs, sensor, steps=360):
    data = mbs.GetSensorStoredData(sensor)
    _, unique = np.unique(data[:, 0], return_index=True)
    return data[unique][-steps:]


def test_moments_about_the_feathering_axis_balance_harmonic_by_harmonic(trimmed_cyclic):
    # Free body: the root node. About the feathering axis (its x axis) through the hinge point act
    # the pitch-link force at the horn, the torque of the first beam element and nothing else: the
    # joint carries forces only, the span damper of the root node and its airload act at the node,
    # the bearing has no pitch spring or damper here. A hinge dashpot put a third moment here.
    model, solution = trimmed_cyclic
    assert solution.converged
    mbs, blade = model.mbs, model.blades[0]
    rotation = _last_revolution(mbs, blade.root_rotation_sensor)[:, 1:].reshape(-1, 3, 3)
    link = _last_revolution(mbs, blade.pitch_link_force_sensor)[:, 1:4]
    horn_arm = np.einsum("nij,j->ni", rotation, blade.horn_local_m)
    # Exudyn reports f v with v from the link's base to the horn and f tension +: the horn feels -f v.
    horn_moment = np.einsum("ni,ni->n", np.cross(horn_arm, -link), rotation[:, :, 0])
    # The section torsion: the element's elastic resultant plus its structural damper's torque.
    first, second = (_last_revolution(mbs, s)[:, 1] + _last_revolution(mbs, d)[:, 1]
                     for s, d in zip(blade.element_moment_sensors[:2], blade.damper_moment_sensors[:2]))
    root_torsion = 1.5 * first - 0.5 * second   # mid-element resultants extrapolated to the root
    balance, torsion = harmonics(root_torsion + horn_moment, 5), harmonics(root_torsion, 5)
    scale = np.abs(torsion.amplitude).max()
    # Measured 4.9e-4 of the scale (at 5/rev; 0-2/rev below 1e-4): the rotary inertia of the root
    # node itself, 0.03 kg m^2 times the pitch acceleration, which the element torques do not see.
    # The flap-hinge dashpot this damping replaced left 0.5-0.6 kN m at 1-2/rev on the UH-60A.
    assert np.abs(balance.amplitude).max() < 1e-3 * scale, (balance.amplitude / scale)


def test_a_blade_at_rest_in_the_rotating_frame_feels_no_span_damper_force(tmp_path):
    # Steady collective state of the test blade: every span damper force is zero, although each
    # node moves through space at Omega r (the damper sees the velocity relative to the hub).
    case = load_case(articulated_case(tmp_path))
    model = build_rotor(case, MultibodyOptions(damping=DampingSpec(flap_ratio=0.04, lag_ratio=0.05)))
    inputs = BladeInputs(PitchLinkControl(), airloads=_SteadyAirloads())
    settings = FlightSettings(max_revolutions=40, progress=False)
    solution = solve_flight(MultibodyFormulation(model, inputs, settings), TrimTarget(np.radians(8.0), 0.0, 0.0), settings)
    assert solution.converged
    span = model.blades[0].span_damping
    forces = np.array([model.mbs.GetLoadParameter(load, "loadVector") for load in span.loads])
    transport = span.lag_N_s_per_m * OMEGA * np.linalg.norm(span.reference_m[:, :2], axis=1)
    assert transport.max() > 500.0   # what the tangential damper would feel on the absolute velocity [N]
    # Measured 2.8e-5: the blade is at rest only to the march's periodicity tolerance (2e-3).
    assert np.abs(forces).max() < 1e-4 * transport.max(), np.abs(forces).max() / transport.max()


class _SteadyAirloads:
    def at_points(self, r_m, qc_offset_m):
        values = np.outer([0.0, 500.0, 0.0], (np.asarray(r_m) > 1.5).astype(float))
        return lambda psi: values


def test_flap_damping_changes_the_root_flapping_and_leaves_the_loads_on_counter_8534():
    # Seed paper (Fig. 7b, "High-Speed Flight"): the flap damping acts on the 1/rev rigid flapping,
    # and "the structural loads due to bending remain unaffected". Measured with the synthetic
    # 8534 inputs, 1 % against 4 %: 1/rev root flap 3.95 against 3.39 deg (+16.5 %); pitch-link
    # peak to peak +4.2 %; flap and chord moments within 5.6 % and 4.8 % of their group's largest
    # peak to peak (the largest change at 11.3 % R, where the damping forces outboard change the
    # shear). The hinge dashpot this damping replaced changed the pitch-link load by 52 % and the
    # flap moment at 11.3 % R by 2.6 times the group's largest.
    from rotor_exudyn.validation.flap_damping_effect import run

    light, nominal = run(ratios=(0.01, 0.04)).runs
    assert light.converged and nominal.converged
    flap_1rev = [harmonics(item.loads.root_flap_rad, 1).amplitude[1] for item in (light, nominal)]
    assert flap_1rev[0] / flap_1rev[1] - 1.0 > 0.10
    assert np.ptp(light.loads.pitch_link_N) == pytest.approx(np.ptp(nominal.loads.pitch_link_N), rel=0.06)
    for kind in ("flap_moment_Nm", "chord_moment_Nm"):
        a, b = getattr(light.loads, kind), getattr(nominal.loads, kind)
        group = np.ptp(b, axis=1).max()
        assert np.abs(np.ptp(a, axis=1) - np.ptp(b, axis=1)).max() < 0.08 * group, kind


class _OneNode:
    """Just enough of an Exudyn system for ``SpanDamping.locate``: one node at ODE2 index 0."""

    @staticmethod
    def GetNodeODE2Index(node):
        return 0


def _one_node_damper(position_m) -> SpanDamping:
    radial = np.array([position_m[0], position_m[1], 0.0]) / np.hypot(*position_m[:2])
    span = SpanDamping(nodes=(0,), loads=(0,), reference_m=np.array([position_m]), tangential=np.cross([0.0, 0.0, 1.0], radial)[None],
                       flap_unit_N_s_per_m=np.array([300.0]), lag_unit_N_s_per_m=np.array([200.0]))
    span.locate(_OneNode())
    span.set_ratios(0.5, 2.0)   # c_flap 150, c_lag 400 N s/m
    return span


def test_a_span_damper_damps_the_velocity_relative_to_the_hub_along_the_tangent_and_the_shaft():
    span = _one_node_damper([3.0, 4.0, 0.1])
    angle = np.radians(30.0)
    turn = np.array([[np.cos(angle), -np.sin(angle), 0.0], [np.sin(angle), np.cos(angle), 0.0], [0.0, 0.0, 1.0]])
    r = turn @ np.array([3.0, 4.0, 0.1])
    spin = np.array([0.0, 0.0, OMEGA])
    v, a = np.cross(spin, r), np.cross(spin, np.cross(spin, r))
    q = r - np.array([3.0, 4.0, 0.1])
    # Carried round by the hub: no force, also after the prediction over a step (h (a - Omega x v) = 0).
    assert np.abs(span.forces(q, v, a, angle, OMEGA, 6.5e-4)).max() < 1e-9
    # Moving relative to the hub: -c_lag u_t along the hub's tangent at the node, -c_flap u_z along the shaft.
    tangent = turn @ span.tangential[0]
    u = 0.7 * tangent + 0.3 * (turn @ np.array([0.6, 0.8, 0.0])) - 0.2 * np.array([0.0, 0.0, 1.0])
    force = span.forces(q, v + u, a, angle, OMEGA, 0.0)[0]
    assert np.allclose(force, -400.0 * 0.7 * tangent + 150.0 * 0.2 * np.array([0.0, 0.0, 1.0]), rtol=0.0, atol=1e-12)


def _add_hub_point_dampers(model) -> None:
    """The span dampers as Exudyn's implicit connectors instead: from a hub point at each node's
    reference position to the node, in the node's (radial, tangential, shaft) hub frame, with a
    tangential stiffness -c_lag Omega per radial displacement that removes the transport term
    Omega x d of the connector's velocity difference (d the node's offset from its hub point)."""
    mbs, span = model.mbs, model.blades[0].span_damping
    hub_body = next(i for i in range(mbs.systemData.NumberOfObjects())
                    if int(mbs.GetObject(i).get("nodeNumber", -1)) == int(model.hub_node))
    for node, position, c_flap, c_lag in zip(span.nodes, span.reference_m, span.flap_N_s_per_m, span.lag_N_s_per_m):
        radial = np.array([position[0], position[1], 0.0]) / np.hypot(*position[:2])
        frame = np.column_stack([radial, np.cross([0.0, 0.0, 1.0], radial), [0.0, 0.0, 1.0]])
        hub_point = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=hub_body, localHT=exu.HT(rotation=frame, translation=position)))
        stiffness, damping = np.zeros((6, 6)), np.zeros((6, 6))
        damping[1, 1], damping[2, 2], stiffness[1, 0] = c_lag, c_flap, -c_lag * OMEGA
        mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[hub_point, mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=node))], stiffness=stiffness, damping=damping))
    span.flap_unit_N_s_per_m = span.lag_unit_N_s_per_m = np.zeros(len(span.nodes))   # the loads off, settling included
    span.set_ratios(0.0, 0.0)
    mbs.Assemble()


def test_the_span_damper_loads_give_the_loads_of_implicit_hub_point_connectors(tmp_path):
    # The same blade, harmonic airloads, fixed controls, 12 revolutions from the same start: the
    # loads with the explicit span-damper loads against Exudyn's implicit connectors. The damping
    # sets the 1/rev flap response (4 % flap, 5 % lag, near flap resonance).
    case = load_case(articulated_case(tmp_path))
    damping = DampingSpec(flap_ratio=0.04, lag_ratio=0.05, structural_ratio=0.01)
    settings = FlightSettings(progress=False)
    runs = []
    for implicit in (False, True):
        model = build_rotor(case, MultibodyOptions(damping=damping))
        if implicit:
            _add_hub_point_dampers(model)
        inputs = BladeInputs(PitchLinkControl(), damper_force_N=lambda psi: 2000.0 * np.cos(psi), airloads=_HarmonicAirloads())
        formulation = MultibodyFormulation(model, inputs, settings)
        controls = formulation.initial_controls(TrimTarget(*np.radians([10.0, 2.0, -5.0])))
        for _ in range(12):
            loads = formulation.advance_revolution(controls, None)[0]
        runs.append(loads)
    explicit, implicit = runs
    groups = explicit.signal_groups()
    coefficients = [[complex_harmonics(row, 10) for row in loads.monitored()] for loads in runs]
    difference = periodic_change(*coefficients, groups)
    flap_1rev = harmonics(implicit.root_flap_rad, 1).amplitude[1]
    assert flap_1rev > np.radians(0.5)   # the damping matters: a resonant 1/rev flapping
    # Measured 4.0e-4 of the group scale, the start-up transient included (from the start-of-step
    # state without the prediction over the step: 9.3e-3).
    assert difference < 1e-3, difference
