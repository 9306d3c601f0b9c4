"""Cross-formulation tests on the uniform articulated test blade of ``validation.cross_formulation``:
the multibody blade, the full FEM and the modal FEM under the same analytic 0-5/rev airloads,
trimmed to the same root pitch, with the same damping.

Each expectation is another formulation or an exact solution of the same equations:

* the modal FEM's harmonic balance is the exact periodic solution of the modal equations, so the
  modal HHT march must converge onto it at second order in the step;
* the modal FEM must converge onto the full FEM as modes are added;
* the three formulations agree within their stated modelling differences.

Differences are measured on each load's group scale: the largest peak to peak of that load over
the stations of the reference (so that a station where a moment changes sign does not turn a small
absolute difference into a large relative one).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rotor_exudyn.analysis.comparison import group_differences
from rotor_exudyn.validation.cross_formulation import (
    SETTINGS, TARGET, HarmonicAirloads, formulation, solve, uniform_test_blade, with_elements,
)


def harmonic_difference(loads, reference) -> dict[str, float]:
    """quantity -> largest |c_n - c_n,ref| (n = 1..5) over the stations, over the group scale."""
    return {quantity: max(entry["harmonics"]) for quantity, entry in group_differences(loads, reference).items()}


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    return uniform_test_blade(tmp_path_factory.mktemp("cross_blade"), elements=10)


@pytest.fixture(scope="module")
def airloads():
    return HarmonicAirloads()


def test_the_modal_march_converges_onto_the_harmonic_balance_at_second_order(case, airloads):
    balance = formulation("modal", case, airloads).harmonic_balance(TARGET)
    assert balance.change < 1e-9
    errors = []
    for steps in (180, 360):
        settings = dataclasses.replace(SETTINGS, steps_per_rev=steps, periodic_tolerance=1e-5, max_revolutions=100)
        march, _ = solve("modal", case, airloads, settings)
        assert march.converged
        reference = formulation("modal", case, airloads, settings).harmonic_balance(TARGET).loads
        errors.append(max(harmonic_difference(march.loads[0], reference).values()))
    # HHT's period error (omega h)^2 / 12 at 5/rev is 6e-4 at 360 steps, amplified at most 14 times
    # by the first torsion mode at 4.82/rev (omega^2 / |omega_k^2 - omega^2|): 9e-3 if all the
    # response were 5/rev; measured 1.74e-3 (6.8e-3 at 180 steps), the periodicity tolerance 1e-5
    # leaving a floor far below.
    assert errors[1] < 2.5e-3
    assert np.log2(errors[0] / errors[1]) == pytest.approx(2.0, abs=0.15)


@pytest.fixture(scope="module")
def marches(case, airloads):
    """The trimmed periodic loads of the three formulations: FEM and modal FEM on 10 cubic elements,
    the multibody blade on 20 linear ones (its default)."""
    out = {}
    for name, blade in (("fem", case), ("modal", case), ("multibody", with_elements(case, 20))):
        solution, _ = solve(name, blade, airloads)
        assert solution.converged and solution.trim.trimmed_within_rad < SETTINGS.trim_tolerance_rad
        out[name] = solution.loads[0]
    return out


def test_the_three_formulations_agree_on_the_test_blade(marches):
    """Largest 1-5/rev complex-harmonic difference from the full FEM, of the group scale.

    Multibody (measured 2.2 % flap, 22 % chord, 0.75 % torsion, 1.3 % pitch link):
    * flap 3 %: the multibody 1/rev flapping is 2.7 % larger (1.46 against 1.42 deg), with 20, 40 or
      60 elements alike, so it is the formulations', not the mesh's;
    * chord: a known, unexplained difference, asserted apart (the next test);
    * torsion 1.2 % and pitch link 2 %: the 5/rev torsion, which the linear elements' lumped pitch
      inertia places differently near the first torsion mode (4.5/rev).
    Modal (measured 0.66 % flap, 7.8 % chord, 0.59 % torsion, 0.26 % pitch link): the constant
    coefficients lose the principal-axis rotation with the cyclic pitch, which shows in the chord
    moment (10 %), and the 10 modes truncate the rest (1 %, 0.5 % for the pitch link).
    """
    reference = marches["fem"]
    multibody = harmonic_difference(marches["multibody"], reference)
    modal = harmonic_difference(marches["modal"], reference)
    assert multibody["flap_moment_Nm"] < 0.03
    assert multibody["torsion_Nm"] < 0.012
    assert multibody["pitch_link_N"] < 0.02
    assert modal["flap_moment_Nm"] < 0.01
    assert modal["chord_moment_Nm"] < 0.10
    assert modal["torsion_Nm"] < 0.01
    assert modal["pitch_link_N"] < 0.005


def test_the_test_blades_chord_moment_differs_by_a_known_unexplained_amount(marches):
    """KNOWN DISCREPANCY, not agreement: the test blade's 1/rev chord moment (about 50 N m) is a
    small in-plane effect of the flapping that the multibody model and the FEM give 36 % apart
    under a lift alone, while under a chord force alone they agree within 1 %. Not explained yet
    (what was ruled out: docs/formulation_comparison.md). The bound, set at the measured 22 % of
    the group scale, only keeps the difference from growing unnoticed."""
    multibody = harmonic_difference(marches["multibody"], marches["fem"])
    assert multibody["chord_moment_Nm"] < 0.25


def test_the_modal_fem_approaches_the_full_fem_as_modes_are_added(case, airloads, marches):
    """Harmonic balance with 3, 6 and 12 modes against the full FEM march: the torsion difference
    falls with the modes (measured 26 %, 1.8 %, 0.8 %: three modes miss the first torsion mode); the
    flap difference sits on its floor from the start (0.81, 0.71, 0.70 %: the constant coefficients
    and the march's period error, not the truncation)."""
    errors = []
    for modes in (3, 6, 12):
        balance = formulation("modal", case, airloads, modes=modes).harmonic_balance(TARGET)
        difference = harmonic_difference(balance.loads, marches["fem"])
        errors.append((difference["flap_moment_Nm"], difference["torsion_Nm"]))
    flap, torsion = zip(*errors)
    assert torsion[0] > 10 * torsion[1] and torsion[2] < 0.6 * torsion[1]
    assert flap[2] <= flap[1] <= flap[0]
    assert flap[2] < 0.01 and torsion[2] < 0.012


def test_the_fem_rejects_hinge_damping_on_a_hingeless_blade_as_the_multibody_model_does(tmp_path):
    from rotor_exudyn.validation import cross_formulation

    case = uniform_test_blade(tmp_path, elements=4)
    hingeless = dataclasses.replace(case, rotor=dataclasses.replace(case.rotor, root="hingeless", hinge_offset_m=0.0))
    for name in ("fem", "modal", "multibody"):
        with pytest.raises(ValueError, match="hingeless root"):
            formulation(name, hingeless, HarmonicAirloads())
    assert cross_formulation.DAMPING.flap_ratio > 0.0
