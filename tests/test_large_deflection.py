"""The moderate-deflection FEM against the exact elastica: where it departs (validation.large_deflection).

A dead tip force on a cantilever: the second-order FEM has no geometric stiffening for it (the free
tip carries no tension), so it must give linear theory, w/L = (P L^2 / EI) / 3, to the accuracy of
its cubic elements (exact for a tip load); the exact elastica stiffens as the tip foreshortens.
The seed paper states that its moderate-deflection formulation holds for tip deflections below
15 % R: the 2 % onset must lie just below that.
"""
from __future__ import annotations

import pytest

from rotor_exudyn.validation.large_deflection import onset, study


@pytest.fixture(scope="module")
def points(tmp_path_factory):
    return study(tmp_path_factory.mktemp("elastica"), (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6))


def test_the_fem_gives_linear_theory_under_a_dead_tip_force(points):
    for p in points:
        # cubic Hermite elements are exact for a tip load, and a transverse dead load puts no tension
        # in the beam; what is left grows as the load squared (7e-11 at P L^2/EI = 0.05, 9.7e-9 at
        # 0.6): a second-order coupling through the finite EA, not Newton's tolerance
        assert p.fem_w_over_L == pytest.approx(p.load_parameter / 3.0, rel=3e-8)


def test_the_fem_is_within_half_a_percent_of_the_elastica_below_seven_percent_tip_deflection(points):
    # measured 0.46 % at w/L = 6.6 %; the elastica's first correction grows as (w/L)^2
    for p in points:
        if p.exact_w_over_L < 0.07:
            assert p.fem_deflection_error < 0.005


def test_the_fem_departs_by_two_percent_just_below_fifteen_percent_tip_deflection(points):
    w = onset(points)
    assert w is not None and 0.12 < w < 0.15   # measured 0.137


def test_the_multibody_beam_follows_the_elastica_at_every_load(points):
    for p in points:
        assert p.multibody_deflection_error < 1e-3   # measured 6e-4 (20 linear elements)
