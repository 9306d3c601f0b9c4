"""Multibody blade frequencies (free decay in the rotating frame) and c.g. offsets against the FEM.

Every expectation is the other formulation (the classical FEM of ``rotor_exudyn.fem`` on the same
case file, collective and root springs) or an analytic signal; nothing compares the multibody code
with numbers it produced itself. The multibody blade has a pitch link of stiffness K / a^2 where the
FEM has the root torsion spring K; "collective" is the control angle at the link base (the spring
base), theta_c, in both.

Tolerances
    3 % on the first five frequencies: the project's target for the multibody blade.
    Steady torsion moments, 1 % of the largest: the multibody lumps the section mass at the nodes
        (loads exact at element mid-points for a uniform load, O((h/L)^2) = 0.25 % for the linear
        centrifugal load), and its pitch link deflects 1/cos^2(theta) = 6 % more than the spring
        (0.01 deg of root pitch, 0.1 % of the propeller moment).
    Torsion-frequency shift due to the c.g. offset (0 deg, no pitch-link kinematics), 25 % of the
        FEM's shift: without an offset the two formulations' torsion frequencies differ by
        0.0036/rev (discretisation); the offset changes the torsional inertia by 17 %, so that
        difference may change by about 0.0006/rev, 6 % of the 0.0095/rev shift; 25 % allows four
        times that. The shift itself is the small residue of the +17 % polar inertia (-7.4 % in
        frequency) and of the centrifugal flap-torsion coupling and propeller moment (+7.6 %).
    Flap energy share of the coupled torsion mode, 10 %: lumped node masses against the FEM's
        consistent mass matrix.
"""
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from rotor_exudyn.fem import build_model, modes, sectional_loads, steady_state
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.frequencies import (
    FreeDecaySettings,
    RotatingRecord,
    esprit_poles,
    identify_frequencies,
    identify_modes,
    pair_modes,
    zero_damping_case,
)

DATA = Path(__file__).parent / "data"
UH60A = Path(__file__).parent.parent / "data" / "uh60a" / "blade.toml"
FIRST_MODES = 5
TOLERANCE = 0.03                  # first five frequencies against the FEM
COLLECTIVES_DEG = (0.0, 14.5)     # 14.5 deg: the seed paper's Table 2 condition
CG_OFFSET_M = 0.05
NEGLIGIBLE_OFFSET_M = 1e-9        # switches the multibody to its lumped c.g.-offset masses, no physical effect


def _case(name: str):
    path = UH60A if name == "uh60a" else DATA / f"{name}.toml"
    # The articulated test blade has a lag damper; the FEM's frequencies are undamped ones.
    return zero_damping_case(load_case(path))


def _with_cg_offset(case, offset_m: float):
    """``case`` with a constant c.g. offset; I_polar about the elastic axis = I_flap + I_lag + m e^2."""
    sections = case.blade.sections
    i_polar = sections.I_flap_kgm + sections.I_lag_kgm + sections.mass_kg_per_m * offset_m**2
    sections = replace(sections, cg_offset_m=np.full_like(sections.r_m, offset_m), I_polar_kgm=i_polar)
    return replace(case, blade=replace(case.blade, sections=sections))


CASES = {
    "articulated_blade": lambda: _case("articulated_blade"),
    "uh60a": lambda: _case("uh60a"),
    "cg_offset_blade": lambda: _case("cg_offset_blade"),
    "cg_offset_blade_zero": lambda: _with_cg_offset(_case("cg_offset_blade"), NEGLIGIBLE_OFFSET_M),
}


@pytest.fixture(scope="module")
def runs():
    """Multibody free-decay identifications and FEM solutions, computed once per (case, collective)."""
    cache = {}

    def get(name: str, collective_deg: float):
        key = (name, collective_deg)
        if key not in cache:
            case = CASES[name]()
            collective = np.radians(collective_deg)
            fem = build_model(case)
            steady = steady_state(fem, collective)
            cache[key] = (identify_frequencies(case, collective), fem, steady, modes(fem, steady, FIRST_MODES + 1))
        return cache[key]

    return get


def _frequency_table(identified, reference, pairs) -> str:
    rows = [f"{'type':8s} {'FEM /rev':>9s} {'MB /rev':>9s} {'diff %':>8s}"]
    for k, i in enumerate(pairs):
        mb, fem = identified.per_rev[i], reference.per_rev[k]
        rows.append(f"{reference.types[k]:8s} {fem:9.4f} {mb:9.4f} {100 * (mb / fem - 1):8.3f}")
    return "\n".join(rows)


# --- the identification method on an analytic signal ---------------------------------------------


def test_esprit_recovers_the_poles_of_an_analytic_multichannel_signal():
    # Three lightly damped modes, two of them 2 % apart, on five channels with a constant offset and
    # 1e-6 white noise: the poles are known exactly; the noise moves them by about 1e-8 (relative).
    rng = np.random.default_rng(0)
    dt = 1.875e-3
    t = dt * np.arange(800)
    poles = np.array([-0.02 + 7.0j, -0.1 + 120.0j, -0.1 + 122.4j])
    shapes = rng.normal(size=(3, 5))
    signals = 0.3 + sum(np.outer(shape, np.exp(p * t)).real for p, shape in zip(poles, shapes))
    signals = signals + 1e-6 * rng.normal(size=signals.shape)
    found = esprit_poles(signals, dt, order=8, components=5)
    found = found[found.imag > 1.0]
    for pole in poles:
        nearest = found[np.argmin(np.abs(found - pole))]
        assert abs(nearest - pole) < 1e-6 * abs(pole)


def test_identified_types_follow_the_energy_of_each_field():
    # A record with one pure lag, one pure flap and one pure torsion oscillation: each must come out
    # with its own type and its analytic frequency.
    t = np.linspace(0.0, 2.0, 2001)
    n = 6
    frequencies = {"lag": 7.0, "flap": 28.0, "torsion": 120.0}
    shape = np.linspace(0.0, 1.0, n)[:, None]
    lag = 1e-3 * shape * np.sin(frequencies["lag"] * t)
    flap = 1e-3 * shape * np.sin(frequencies["flap"] * t + 0.3)
    torsion = 1e-4 * shape * np.sin(frequencies["torsion"] * t + 1.0)
    record = RotatingRecord(t, lag, flap, torsion, np.full(n, 3.0), np.full(n, 0.05))
    identified = identify_modes(record, omega_rad_s=27.0, settings=FreeDecaySettings(samples_per_rev=60))
    for kind, frequency in frequencies.items():
        (index,) = [i for i, k in enumerate(identified.types) if k == kind]
        assert identified.frequency_rad_s[index] == pytest.approx(frequency, rel=1e-6)


# --- first five frequencies against the FEM -------------------------------------------------------


@pytest.mark.parametrize("collective_deg", COLLECTIVES_DEG)
@pytest.mark.parametrize("name", ["articulated_blade", "uh60a"])
def test_first_five_frequencies_match_the_fem(runs, name, collective_deg):
    identification, _, _, reference = runs(name, collective_deg)
    wanted = slice(0, FIRST_MODES)
    pairs = pair_modes(identification.modes, reference.frequency_rad_s[wanted], reference.types[wanted])
    ratio = identification.modes.frequency_rad_s[pairs] / reference.frequency_rad_s[wanted]
    assert np.all(np.abs(ratio - 1.0) < TOLERANCE), _frequency_table(identification.modes, reference, pairs)


# --- chordwise c.g. offset against the FEM's flap-torsion coupling ------------------------------------

@pytest.mark.parametrize(
    "name", ["articulated_blade", "cg_offset_blade"]
)
def test_steady_torsion_moments_at_collective_match_the_fem(runs, name):
    # Propeller moment (and, with the offset, the centrifugal moment of the offset mass) at 14.5 deg.
    identification, fem, steady, _ = runs(name, 14.5)
    loads = identification.steady.loads
    radii = loads.radius_m
    expected = sectional_loads(fem, steady.q, radii).torsion_Nm
    scale = np.abs(expected).max()
    assert scale > 10.0   # the check is not vacuous: the propeller moment is there
    assert np.abs(loads.torsion_Nm - expected).max() < 0.01 * scale, np.column_stack([radii, loads.torsion_Nm, expected])


def test_cg_offset_blade_frequencies_match_the_fem(runs):
    identification, _, _, reference = runs("cg_offset_blade", 14.5)
    wanted = slice(0, FIRST_MODES)
    pairs = pair_modes(identification.modes, reference.frequency_rad_s[wanted], reference.types[wanted])
    ratio = identification.modes.frequency_rad_s[pairs] / reference.frequency_rad_s[wanted]
    assert np.all(np.abs(ratio - 1.0) < TOLERANCE), _frequency_table(identification.modes, reference, pairs)


def test_cg_offset_couples_flap_into_the_torsion_mode_as_in_the_fem(runs):
    identification, _, _, reference = runs("cg_offset_blade", 0.0)
    torsion = reference.types.index("torsion")
    (pair,) = pair_modes(identification.modes, reference.frequency_rad_s[[torsion]], ["torsion"])
    flap_share_fem = reference.energy_fractions[torsion, 0]
    assert flap_share_fem > 0.05   # the offset does couple flap into the torsion mode
    assert identification.modes.energy_fractions[pair, 0] == pytest.approx(flap_share_fem, rel=0.10)


def test_torsion_frequency_shift_due_to_cg_offset_matches_the_fem(runs):
    shifts = []
    for formulation in ("multibody", "fem"):
        frequency = []
        for name in ("cg_offset_blade_zero", "cg_offset_blade"):
            identification, _, _, reference = runs(name, 0.0)
            torsion = reference.types.index("torsion")
            if formulation == "fem":
                frequency.append(reference.frequency_rad_s[torsion])
            else:
                (pair,) = pair_modes(identification.modes, reference.frequency_rad_s[[torsion]], ["torsion"])
                frequency.append(identification.modes.frequency_rad_s[pair])
        shifts.append(frequency[1] - frequency[0])
    multibody, fem = shifts
    message = f"torsion shift: multibody {multibody:+.4f} rad/s, FEM {fem:+.4f} rad/s"
    assert multibody == pytest.approx(fem, rel=0.25), message


# --- modes 6-10 of the UH-60A blade ------------------------------------------------------------------

# The identification band widened to 16/rev (more samples, poles and components for the five more
# modes; the poles of the high modes carry the generalized-alpha dissipation, about 1e-3 at 12-14/rev).
HIGH_MODES = replace(FreeDecaySettings(), max_frequency_per_rev=16.0, samples_per_rev=90, model_order=64,
                     components=32, max_damping_ratio=5e-3)


def test_uh60a_modes_six_to_ten_match_the_fem():
    """Measured -0.81, -0.95, -0.09, -0.92, -0.85 % (flap 5.18, flap 7.77, flap 11.19, lag 12.19,
    torsion 14.17/rev against 5.22, 7.84, 11.20, 12.30, 14.29): the 20 linear elements with lumped
    masses and rotary inertia sit just below the cubic FEM in the higher modes. Tolerance 1.5 %."""
    case = _case("uh60a")
    collective = np.radians(14.5)
    fem = build_model(case)
    reference = modes(fem, steady_state(fem, collective), 10)
    identified = identify_frequencies(case, collective, HIGH_MODES)
    pairs = pair_modes(identified.modes, reference.frequency_rad_s, reference.types)
    for k in range(5, 10):
        assert pairs[k] >= 0, f"mode {k + 1} ({reference.types[k]}) not identified"
        assert identified.modes.per_rev[pairs[k]] == pytest.approx(reference.per_rev[k], rel=0.015)
