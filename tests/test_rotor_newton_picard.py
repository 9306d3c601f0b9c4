"""Newton-Picard for the rotor on the swashplate (``rotor_exudyn.flight.rotor_newton_picard``):
the correction's algebra and the plate's state written with the link bases it carries."""
from __future__ import annotations

import numpy as np
import exudyn as exu

from rotor_exudyn import swashplate as sp
from rotor_exudyn.airloads import load_flight_case
from rotor_exudyn.flight.rotor_newton_picard import written_fixed_point
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor
from rotor_exudyn.multibody.swashplate import SwashplateCoupling, read_plate_state, write_plate_state

DATA = sp.DEFAULT_PARAMETERS.parent


def test_the_written_correction_makes_a_linear_rotor_periodic_in_one_revolution():
    """A linear model of the corrected march: state s, a revolution s -> F s + f, a write adds
    W y, a read is C s. With A = C F W and R = C W, the correction written at the end of one
    revolution makes the next revolution's change vanish (to round-off, 3e-16 of the last), where
    the single blade's R = I form leaves 23 % of it (R here 0.31 rms from the identity, the
    multibody blade's write and read 0.27, measured)."""
    rng = np.random.default_rng(3)
    n = 30
    F = 0.9 * np.linalg.qr(rng.standard_normal((n, n)))[0] @ np.diag(rng.uniform(0.2, 1.0, n))
    W = np.eye(n) + 0.3 * rng.standard_normal((n, n)) / np.sqrt(n)
    C = np.eye(n) + 0.1 * rng.standard_normal((n, n)) / np.sqrt(n)
    f, s0 = rng.standard_normal(n), rng.standard_normal(n)
    A, R = C @ F @ W, C @ W

    def next_change(round_trip):
        end = F @ s0 + f
        revolution, fixed_point = written_fixed_point(A, round_trip, C @ end - C @ s0)
        corrected = end + W @ (fixed_point - revolution)
        return np.linalg.norm(C @ (F @ corrected + f) - C @ corrected) / np.linalg.norm(C @ end - C @ s0)

    assert next_change(R) < 1e-12
    assert next_change(np.eye(n)) > 0.15          # the round trip ignored: not a fixed point


def test_the_plate_written_carries_the_link_bases_with_it():
    """A plate state written into the four-blade rotor at azimuth 37 deg: every pitch-link base is
    at the height g . q of its foot, and moves at the rate of g(t) . q(t) (the row turns with the
    rotor), differenced over 1e-6 s to 1e-9 of the rate: the constraints hold after the write."""
    case, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / "c9017" / "case.toml")
    params = sp.load_parameters()
    model = build_rotor(case, MultibodyOptions(damping=flight.spec.damping), blades=4,
                        swashplate=SwashplateCoupling(params, 75.0))
    model.mbs.Assemble()
    plate, omega = model.swashplate, case.rotor.omega_rad_s
    t = np.radians(37.0) / omega
    q, q_t = np.array([3e-3, -0.02, 0.015]), np.array([0.05, 0.4, -0.3])
    write_plate_state(model.mbs, plate, [b.base_node for b in model.blades], q, q_t, t, omega)
    read_q, read_q_t = read_plate_state(model.mbs, plate)
    np.testing.assert_array_equal(read_q, q)
    np.testing.assert_array_equal(read_q_t, q_t)
    data = model.mbs.systemData
    x, x_t = (np.array(get(exu.ConfigurationType.Current)) for get in (data.GetODE2Coordinates, data.GetODE2Coordinates_t))

    def foot_height(time):
        a = omega * time + np.asarray(plate.blade_azimuths_rad) + params.pitch_link_phase_rad
        return sp.disk_rows(a, params.pitch_link_radius_m) @ (q + (time - t) * q_t)

    bases = [model.mbs.GetNodeODE2Index(b.base_node) + 2 for b in model.blades]
    np.testing.assert_allclose(x[bases], foot_height(t), rtol=0, atol=1e-15)
    dt = 1e-6
    rate = (foot_height(t + dt) - foot_height(t - dt)) / (2 * dt)
    np.testing.assert_allclose(x_t[bases], rate, rtol=1e-9)


def test_the_quarter_maps_slots_follow_the_blades_and_a_write_stays_in_its_slot():
    """The rotor's quarter map reads and writes by azimuth slot. After a revolution (azimuth 0) the
    blade with offset k 90 deg is in slot k, a quarter revolution later in slot k + 1. What is
    written into a slot is read back from that slot alone, and the plate's state as written: the
    round trip R, differenced on the write, is block diagonal (exactly: the blades' and the plate's
    coordinates are apart; before the differencing's base was a write of nothing, the renormalised
    Euler parameters put 6e-4 of the diagonal into every block), the plate's block the identity to
    round-off."""
    from rotor_exudyn.flight import FlightSettings, TrimTarget
    from rotor_exudyn.flight.rotor_newton_picard import QUARTERS, RotorNewtonPicard
    from rotor_exudyn.multibody.tangent import CURRENT
    from rotor_exudyn.run import build_formulation, newton_picard

    case, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / "c9017" / "case.toml")
    settings = FlightSettings(progress=False)
    rotor = build_formulation("multibody", case, flight, settings, 4, swashplate=SwashplateCoupling(sp.load_parameters(), 75.0))
    target = TrimTarget.from_controls(flight.spec.controls)
    corrector = newton_picard(rotor, case, flight, settings, target)
    assert isinstance(corrector, RotorNewtonPicard)
    rotor.advance_revolution(np.array(rotor.initial_controls(target)), 0.9)   # no correction while settling
    blades = rotor.model.blades
    slot_of = {id(b): int(round(np.degrees(b.azimuth_offset_rad) / 90.0)) % QUARTERS for b in blades}
    assert sorted(slot_of.values()) == [0, 1, 2, 3]
    assert {s: id(b) for s, b in corrector._slots().items()} == {s: i for i, s in slot_of.items()}
    data = rotor.model.mbs.systemData
    now = data.GetTime(CURRENT)
    data.SetTime(now + 0.25 * rotor.period_s, CURRENT)
    assert {s: id(b) for s, b in corrector._slots().items()} == {(s + 1) % QUARTERS: i for i, s in slot_of.items()}
    data.SetTime(now, CURRENT)

    start = corrector._read()
    R = corrector._differenced(lambda: corrector._read_relative(start))
    n = (corrector.unknowns - 6) // QUARTERS
    block = {(a, b): R[a * n:(a + 1) * n, b * n:(b + 1) * n] for a in range(QUARTERS + 1) for b in range(QUARTERS + 1)}
    for (a, b), entries in block.items():
        if a != b:
            assert np.all(entries == 0.0), (a, b)
    for a in range(QUARTERS):
        assert 0.5 < np.abs(np.diag(block[a, a])).min()     # each slot reads what was written into it
    # (q + y) - q over y: the round-off of q (1e-2) against y (1e-6); 1.0e-12 measured
    np.testing.assert_allclose(R[-6:, -6:], np.eye(6), rtol=0, atol=3e-12)
