"""Exudyn's threads (``FlightSettings.threads``) change the rotor's answer by round-off only."""
from __future__ import annotations

import numpy as np
import pytest

from rotor_exudyn import swashplate as sp
from rotor_exudyn.airloads import load_flight_case
from rotor_exudyn.flight import FlightSettings, TrimTarget, damper_force, flight_airloads
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.formulation import MultibodyFormulation
from rotor_exudyn.multibody.loads import BladeInputs, ServoControl
from rotor_exudyn.multibody.rotor import MultibodyOptions, build_rotor
from rotor_exudyn.multibody.swashplate import SwashplateCoupling

DATA = sp.DEFAULT_PARAMETERS.parent
# Round-off bounds, each about four times the largest of five runs' difference after one
# revolution, of the output's largest value: flap 2.1e-11, chord 1.5e-10, torsion 4.3e-10, pitch
# link 4.8e-10 (measured). Torsion, pitch link and servo loads carry the most: in this settling
# revolution the elements' extension dampers (the settling's 90 % of critical at 5/rev) dominate
# the residual that Newton scales its tolerance by, so it stops after two iterations, and the
# reordered sums move the iterate it stops at (one Jacobian per step).
BLADE_BOUNDS = {"flap_moment_Nm": 8.5e-11, "chord_moment_Nm": 6e-10, "torsion_Nm": 1.7e-9, "pitch_link_N": 2e-9}
SERVO_BOUND = 4.5e-11    # the largest of five: 1.1e-11


def first_revolution(threads: int):
    """Every blade's loads and the servo loads of the first revolution of counter 9017, four
    blades on the 75 kg plate, with ``threads`` threads."""
    case, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / "c9017" / "case.toml")
    model = build_rotor(case, MultibodyOptions(damping=flight.spec.damping), swashplate=SwashplateCoupling(sp.load_parameters(), 75.0))
    inputs = BladeInputs(ServoControl(), damper_force(flight), flight_airloads(flight))
    formulation = MultibodyFormulation(model, inputs, FlightSettings(progress=False, threads=threads))
    loads = formulation.advance_revolution(formulation.initial_controls(TrimTarget.from_controls(flight.spec.controls)), 0.9)
    assert formulation.threads_used == threads
    formulation.close()
    return loads, formulation.last_servo_loads.loads_N


def test_two_threads_give_the_one_threads_loads_to_round_off():
    """The threads only reorder Exudyn's sums over the bodies and connectors, and the order
    changes from run to run: the bounds (above) are round-off, the section moments' largest as
    they come from differences of neighbouring nodes' states, which amplify the 5e-14 of the
    coordinates. A race between threads would show as differences of the loads' own size. Each
    run checks that Exudyn ran with the threads asked for."""
    one, servo_one = first_revolution(1)
    two, servo_two = first_revolution(2)
    for name, bound in BLADE_BOUNDS.items():
        a, b = (np.array([getattr(blade, name) for blade in run]) for run in (one, two))
        assert np.abs(a - b).max() <= bound * np.abs(a).max(), name
    assert np.abs(servo_one - servo_two).max() <= SERVO_BOUND * np.abs(servo_one).max()


@pytest.mark.parametrize("threads", [0, -1, 1.5, True])
def test_a_thread_count_that_is_not_a_positive_integer_is_refused(threads):
    with pytest.raises(ValueError, match="threads must be an integer >= 1"):
        FlightSettings(threads=threads)
