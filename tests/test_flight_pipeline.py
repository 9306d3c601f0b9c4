"""The flight pipeline on a formulation with a known answer (no Exudyn, no FEM): trim, the
remaining-error estimate, failures and interrupts, and the settling schedule.

The toy formulation is a blade whose root pitch follows its controls through a known static gain
and whose loads carry a transient that decays by a known factor rho per revolution.
"""
import dataclasses

import numpy as np
import pytest

from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.analysis.servo_loads import ServoLoads
from rotor_exudyn.flight import FlightInterrupted, FlightSettings, FlightSolutionError, FormulationFailure, TrimTarget, solve_flight
from rotor_exudyn.flight.periodicity import contraction, remaining_error
from rotor_exudyn.flight.trim import pitch_harmonics

STEPS = 72
PSI = 2.0 * np.pi * np.arange(STEPS) / STEPS


class ToyBlade:
    """theta(psi) = gain (c_0 + c_1c cos psi + c_1s sin psi); a pitch-link-like load with a
    1/rev part and a 3/rev transient of amplitude A rho^k in revolution k."""

    name = "toy"
    control_unit = "rad"

    def __init__(self, gain=0.9, rho=0.8, fail_at=None, interrupt_at=None):
        self.gain, self.rho, self.fail_at, self.interrupt_at = gain, rho, fail_at, interrupt_at
        self.revolution = 0
        self.settling = []

    def initial_controls(self, target):
        return target.as_array()

    def trim_jacobian(self, loads):
        return self.gain * np.eye(3)

    def advance_revolution(self, controls, settling_ratio, on_azimuth=None):
        self.revolution += 1
        self.settling.append(settling_ratio)
        if self.revolution == self.fail_at:
            raise FormulationFailure(f"toy solver failed in revolution {self.revolution}")
        if self.revolution == self.interrupt_at:
            raise KeyboardInterrupt
        c0, c1c, c1s = controls
        theta = self.gain * (c0 + c1c * np.cos(PSI) + c1s * np.sin(PSI))
        link = 1000.0 * np.cos(PSI) + 100.0 * self.rho ** self.revolution * np.cos(3 * PSI)
        zero = np.zeros((1, STEPS))
        return (BladeLoads(PSI, 0.0 * PSI, 0.0 * PSI, theta, link, np.array([0.5]), zero + 1.0, zero + 1.0, zero + 1.0),)

    @property
    def newton_iterations_per_step(self):
        return float("nan")


SETTINGS = FlightSettings(steps_per_rev=STEPS, max_revolutions=60, settling_revolutions=2, progress=False)
TARGET = TrimTarget(*np.radians([10.0, 2.0, -5.0]))


class ToyRotorOnPlate(ToyBlade):
    """The toy blade on a swashplate: three equal servo loads, steady -8 kN and 300 N at 4/rev,
    with a 4/rev transient of 30 rho_s^k N that decays more slowly than the blade's."""

    def __init__(self, servo_rho=0.85, **kwargs):
        super().__init__(**kwargs)
        self.servo_rho = servo_rho
        self.last_servo_loads = None

    def servo_4_per_rev_N(self, revolution):
        return 300.0 + 30.0 * self.servo_rho ** revolution

    def advance_revolution(self, controls, settling_ratio, on_azimuth=None):
        loads = super().advance_revolution(controls, settling_ratio, on_azimuth)
        servo = -8000.0 + self.servo_4_per_rev_N(self.revolution) * np.cos(4 * PSI)
        self.last_servo_loads = ServoLoads(PSI, np.column_stack([servo] * 3), np.zeros((STEPS, 4)))
        return loads


def test_the_trim_reaches_the_target_through_the_formulations_jacobian():
    solution = solve_flight(ToyBlade(), TARGET, SETTINGS)
    assert solution.converged and solution.formulation == "toy"
    assert solution.trim.trimmed_within_rad < SETTINGS.trim_tolerance_rad
    # gain 0.9: the controls end at target / 0.9, the root pitch at the target.
    assert np.allclose(solution.trim.controls, TARGET.as_array() / 0.9, atol=1e-6)


def test_the_remaining_error_estimate_is_exact_for_a_geometric_transient():
    # Changes c_k = A rho^(k-1) (1 - rho): the distance still to go, A rho^k, is c_k rho / (1 - rho).
    rho, amplitude = 0.85, 3.0
    changes = [amplitude * rho ** (k - 1) * (1.0 - rho) for k in range(1, 8)]
    assert contraction(changes) == pytest.approx(rho, rel=1e-12)
    assert remaining_error(changes) == pytest.approx(amplitude * rho**7, rel=1e-12)
    assert remaining_error([1.0, 2.0]) == np.inf   # no contraction, no estimate


def test_the_march_reports_its_remaining_error_after_the_settling_phases():
    solution = solve_flight(ToyBlade(rho=0.8), TARGET, SETTINGS)
    # The 3/rev transient (100 rho^k N against the 1000 N group scale) decays by 0.8 per revolution:
    # the estimate is 4 times the last change, which is below the tolerance.
    assert solution.last_change < SETTINGS.periodic_tolerance
    assert solution.estimated_error == pytest.approx(4.0 * solution.last_change, rel=1e-6)


def test_an_error_tolerance_keeps_the_march_going_until_the_estimate_is_below_it():
    """rho = 0.9: the estimate is 9 times the last change, so the change test alone stops with an
    estimated error near 9 x 2e-3; with error_tolerance 2e-3 the march goes on until the estimate,
    exact for this geometric transient, is below it."""
    plain = solve_flight(ToyBlade(rho=0.9), TARGET, SETTINGS)
    assert plain.converged and plain.estimated_error > SETTINGS.periodic_tolerance
    strict = solve_flight(ToyBlade(rho=0.9), TARGET, dataclasses.replace(SETTINGS, error_tolerance=2e-3))
    assert strict.converged and strict.estimated_error < 2e-3
    # the transient left, 100 rho^k N of the 1000 N group scale, is what the estimate says
    assert strict.estimated_error == pytest.approx(0.1 * 0.9 ** strict.revolutions, rel=1e-6)
    assert strict.revolutions > plain.revolutions


def test_a_rotor_on_a_plate_is_periodic_once_its_servo_loads_are_on_their_oscillatory_scale():
    """The servo loads join the periodicity test, scaled by their largest oscillatory harmonic
    (300 N), not by the steady load (8 kN, against which their transient would pass at once)."""
    blade = solve_flight(ToyBlade(), TARGET, SETTINGS)
    rotor = ToyRotorOnPlate()
    plate = solve_flight(rotor, TARGET, SETTINGS)
    assert blade.converged and plate.converged and plate.revolutions > blade.revolutions
    k = plate.revolutions
    servo_change = (rotor.servo_4_per_rev_N(k - 1) - rotor.servo_4_per_rev_N(k)) / rotor.servo_4_per_rev_N(k)
    blade_change = 100.0 * 0.8 ** (k - 1) * 0.2 / 1000.0
    assert plate.last_change == pytest.approx(max(servo_change, blade_change), rel=1e-9)
    assert servo_change < SETTINGS.periodic_tolerance < servo_change / rotor.servo_rho


def test_settling_damping_is_full_then_halved_then_off():
    blade = ToyBlade()
    solve_flight(blade, TARGET, SETTINGS)
    ratio = SETTINGS.settling_damping_ratio
    schedule = blade.settling
    assert schedule[:2] == [ratio, ratio]
    ramp = [s for s in schedule if s is not None and s < ratio]
    assert ramp == [ratio / 2, ratio / 4]
    assert schedule[-1] is None


def test_a_solver_failure_carries_the_last_complete_revolution():
    with pytest.raises(FlightSolutionError, match="toy solver failed in revolution 4; last good revolution 3") as error:
        solve_flight(ToyBlade(fail_at=4), TARGET, SETTINGS)
    assert error.value.partial.revolutions == 3 and not error.value.partial.converged


def test_an_interrupt_carries_the_last_complete_revolution():
    with pytest.raises(FlightInterrupted, match="interrupted in revolution 3; last complete revolution 2") as error:
        solve_flight(ToyBlade(interrupt_at=3), TARGET, SETTINGS)
    assert error.value.partial.revolutions == 2


class ToyAccelerator:
    """Records when it is called; its control step is the trim error through the toy's gain."""

    settling_revolutions = 3

    def __init__(self, blade):
        self.blade, self.begun, self.finished = blade, [], []

    def begin_revolution(self):
        self.begun.append(self.blade.revolution + 1)

    def finish_revolution(self, loads, target, trim_jacobian):
        self.finished.append(self.blade.revolution)
        error = target.as_array() - pitch_harmonics(loads.root_pitch_rad)
        return dataclasses.make_dataclass("Step", ["control_step"])(np.linalg.solve(trim_jacobian, error))


def test_an_accelerator_settles_then_corrects_every_revolution_at_nominal_damping():
    blade = ToyBlade()
    accelerator = ToyAccelerator(blade)
    solution = solve_flight(blade, TARGET, SETTINGS, accelerator=accelerator)
    settle = accelerator.settling_revolutions
    assert blade.settling == [SETTINGS.settling_damping_ratio] * settle + [None] * (solution.revolutions - settle)
    nominal = list(range(settle + 1, solution.revolutions + 1))
    assert accelerator.begun == nominal and accelerator.finished == nominal
    assert solution.converged
    np.testing.assert_allclose(solution.trim.error_rad, 0.0, atol=1e-12)
