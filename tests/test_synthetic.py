"""Tests of the synthetic flight-case generator (rotor_exudyn.airloads.synthetic, rotor-exudyn synth-airloads).

The shipped files must be reproduced bit for bit; the thrust of each synthetic dataset must meet
the flight's C_W/sigma within 5 % (checked with a trapezoid rule written here, independent of the
code's quadrature); the sub-models are checked against their defining formulas at chosen points.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rotor_exudyn.airloads import (
    AirloadField,
    integrate_rotor,
    load_airload_grid,
    load_damper_force,
    load_flight_case_spec,
)
from rotor_exudyn.cli import main
from rotor_exudyn.inputs import CaseError
from rotor_exudyn.airloads.synthetic import (
    AirfoilModel,
    DamperModel,
    drees_coefficients,
    generate,
    load_synthetic_spec,
    momentum_inflow,
)

REPO = Path(__file__).resolve().parents[1]
CASES = {"8534": REPO / "data/uh60a/c8534/case.toml", "9017": REPO / "data/uh60a/c9017/case.toml"}
THRUST_TOLERANCE = 0.05   # the acceptance criterion


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory):
    """Both cases regenerated through the CLI into a temporary folder: {counter: folder}."""
    folders = {}
    for counter, case in CASES.items():
        folder = tmp_path_factory.mktemp(f"c{counter}")
        assert main(["synth-airloads", str(case), "--out-dir", str(folder)]) == 0
        folders[counter] = folder
    return folders


@pytest.mark.parametrize("counter", sorted(CASES))
def test_synth_airloads_reproduces_the_shipped_files_bit_for_bit(regenerated, counter):
    for name in ("airloads.csv", "damper.csv"):
        shipped = (CASES[counter].parent / name).read_bytes()
        assert (regenerated[counter] / name).read_bytes() == shipped, name


@pytest.mark.parametrize("counter", sorted(CASES))
def test_synthetic_thrust_meets_the_flight_weight_coefficient(regenerated, counter):
    spec = load_flight_case_spec(CASES[counter])
    grid = load_airload_grid(regenerated[counter] / "airloads.csv", spec.rotor)
    # Independent estimate: normal force only (pitch resolution neglected), trapezoid rule over the
    # knots r_root, stations, R with zero end loads, revolution mean times the number of blades.
    knots = np.concatenate(([spec.rotor.root_cutout_m], grid.r_m, [spec.rotor.radius_m]))
    mean_load = np.concatenate(([0.0], grid.normal_N_per_m.mean(axis=0), [0.0]))
    thrust = spec.rotor.blades * np.sum(0.5 * (mean_load[1:] + mean_load[:-1]) * np.diff(knots))
    assert abs(thrust / spec.flight.weight_N - 1.0) < THRUST_TOLERANCE
    # The package's own check (pitch-resolved, Fourier in azimuth).
    field = AirloadField.from_grid(grid, spec.rotor, spec.moment_axis)
    integrals = integrate_rotor(field, spec)
    assert abs(integrals.CT_sigma / spec.flight.CW_sigma - 1.0) < THRUST_TOLERANCE


@pytest.mark.parametrize("counter", sorted(CASES))
def test_every_output_is_labelled_synthetic(regenerated, counter):
    for name in ("airloads.csv", "damper.csv"):
        text = (regenerated[counter] / name).read_text()
        assert text.startswith("# provenance: synthetic (")
        assert "NOT UH-60A flight-test data" in text
    spec = load_flight_case_spec(CASES[counter])
    assert load_damper_force(regenerated[counter] / "damper.csv").provenance.is_synthetic
    provenance = load_airload_grid(regenerated[counter] / "airloads.csv", spec.rotor).provenance
    assert "inflow (disc tilt) was adjusted" in provenance.text


def test_generated_flapping_balances_the_datasets_flap_moments():
    # The reported beta_0, beta_1c, beta_1s must satisfy the harmonic balance of
    # I Omega^2 (beta'' + nu^2 beta) = int (r - e) F_z dr for the dataset the generator returns.
    spec = load_flight_case_spec(CASES["9017"])
    synthetic = load_synthetic_spec(CASES["9017"])
    result = generate(spec, synthetic)
    integrals = integrate_rotor(AirloadField.from_grid(result.airloads, spec.rotor, "quarter_chord"),
                                spec)
    e, inertia = synthetic.flap.hinge_offset_m, synthetic.flap.inertia_kg_m2
    moment = integrals.blade_vertical_moment_Nm - e * integrals.blade_vertical_force_N
    psi, scale = integrals.psi_rad, inertia * spec.flight.omega_rad_s**2
    nu2 = 1.0 + e * synthetic.flap.first_moment_kg_m / inertia
    trim = result.trim
    assert nu2 * trim.beta_0_rad == pytest.approx(np.mean(moment) / scale, rel=1e-6)
    assert (nu2 - 1) * trim.beta_1c_rad == pytest.approx(2 * np.mean(moment * np.cos(psi)) / scale,
                                                         abs=1e-8)
    assert (nu2 - 1) * trim.beta_1s_rad == pytest.approx(2 * np.mean(moment * np.sin(psi)) / scale,
                                                         abs=1e-8)
    assert trim.lock_number == pytest.approx(0.7218 * 5.73 * 0.527 * 8.178**4 / 2055.7)


def test_momentum_inflow_hover_limit_and_forward_flight_equation():
    ct = 0.008
    total, induced = momentum_inflow(ct, 0.0, 0.0)
    assert induced == pytest.approx(math.sqrt(ct / 2.0), rel=1e-12)   # hover: sqrt(C_T / 2)
    mu, tilt = 0.3, math.radians(4.0)
    total, induced = momentum_inflow(ct, mu, tilt)
    assert total == pytest.approx(mu * math.tan(tilt) + induced, rel=1e-14)
    assert induced == pytest.approx(ct / (2.0 * math.hypot(mu, total)), rel=1e-12)


def test_drees_coefficients_at_an_edgewise_wake():
    # chi = 90 deg (lambda = 0): k_x = 4/3 (1 - 1.8 mu^2), k_y = -2 mu (Drees).
    kx, ky = drees_coefficients(0.2, 0.0)
    assert kx == pytest.approx(4.0 / 3.0 * (1.0 - 1.8 * 0.04), rel=1e-14)
    assert ky == pytest.approx(-0.4, rel=1e-14)


AIRFOIL = AirfoilModel(lift_slope_per_rad=5.73, mach_cap=0.85, cl_max=1.45, cl_max_mach_start=0.3,
                       cl_max_per_mach=1.5, cl_max_min=0.85, post_stall_slope_per_rad=2.0,
                       cd0=0.01, cd_alpha2_per_rad2=0.4, cm0=-0.01,
                       cm_stall_range_rad=math.radians(10.0))


def test_airfoil_attached_flow_and_compressibility():
    cl, cd, cm = AIRFOIL.coefficients(math.radians(4.0), 0.0)
    assert cl == pytest.approx(5.73 * math.radians(4.0), rel=1e-14)
    assert cd == pytest.approx(0.01 + 0.4 * math.radians(4.0)**2, rel=1e-14)
    assert cm == -0.01
    compressible = AIRFOIL.coefficients(math.radians(4.0), 0.6)[0]
    assert compressible == pytest.approx(cl / math.sqrt(1.0 - 0.36), rel=1e-14)   # 1/sqrt(1-M^2)
    capped = AIRFOIL.coefficients(math.radians(1.0), 0.95)[0]
    assert capped == pytest.approx(5.73 * math.radians(1.0) / math.sqrt(1.0 - 0.85**2), rel=1e-14)


@pytest.mark.parametrize("mach", [0.2, 0.5, 0.7])
def test_airfoil_stalls_at_cl_max_and_breaks_nose_down(mach):
    cl_max = min(1.45, max(0.85, 1.45 - 1.5 * (mach - 0.3)))
    stall = cl_max / (5.73 / math.sqrt(1.0 - mach**2))
    below, above = AIRFOIL.coefficients(np.array([stall - 1e-9, stall + 1e-9]), mach)[0]
    assert below == pytest.approx(cl_max, abs=1e-7) and above == pytest.approx(cl_max, abs=1e-7)
    # Forward flow (|alpha| <= 90 deg): c_l never exceeds c_lmax, not even on the flat-plate floor.
    alpha = np.radians(np.linspace(-90.0, 90.0, 1801))
    cl, cd, cm = AIRFOIL.coefficients(alpha, mach)
    assert np.abs(cl).max() <= cl_max + 1e-12 and np.all(cd > 0.0)
    deep = stall + math.radians(12.0)
    cl_deep, cd_deep, cm_deep = AIRFOIL.coefficients(deep, mach)
    assert cl_deep < cl_max and cd_deep > 0.1
    cn = cl_deep * math.cos(deep) + cd_deep * math.sin(deep)
    assert cm_deep == pytest.approx(-0.01 - 0.25 * cn, rel=1e-12)   # centre of pressure at mid chord


def test_airfoil_in_reversed_flow_is_a_flat_plate():
    alpha = math.radians(160.0)
    cl, cd, cm = AIRFOIL.coefficients(alpha, 0.1)
    assert cl == pytest.approx(math.sin(2 * alpha), rel=1e-14)
    assert cd == pytest.approx(0.01 + 2 * math.sin(alpha)**2, rel=1e-14)


def test_damper_is_linear_below_blowoff_and_continuous_at_it():
    damper = DamperModel(arm_m=0.24, linear_damping_N_s_per_m=6e4, blowoff_force_N=4000.0,
                         post_blowoff_damping_N_s_per_m=5e3, lag_harmonics_rad=(0.0, 0.0, 0.0, 0.0))
    knee = 4000.0 / 6e4
    assert damper.force(0.5 * knee) == pytest.approx(6e4 * 0.5 * knee, rel=1e-14)
    assert damper.force(knee * (1 + 1e-12)) == pytest.approx(4000.0, rel=1e-9)
    assert damper.force(knee + 0.1) == pytest.approx(4000.0 + 5e3 * 0.1, rel=1e-14)
    assert damper.force(-(knee + 0.1)) == pytest.approx(-(4000.0 + 5e3 * 0.1), rel=1e-14)


@pytest.mark.parametrize("counter", sorted(CASES))
def test_synthetic_damper_force_is_a_few_kilonewtons(regenerated, counter):
    force = load_damper_force(regenerated[counter] / "damper.csv").force_N
    assert 2e3 < np.abs(force).max() < 1e4
    assert abs(force.mean()) < 0.2 * np.abs(force).max()


def test_missing_or_bad_synthetic_table_is_an_error(tmp_path):
    text = CASES["8534"].read_text()
    head = text[:text.index("[synthetic]")]
    path = tmp_path / "case.toml"
    path.write_text(head)
    with pytest.raises(CaseError, match="missing required table"):
        load_synthetic_spec(path)
    path.write_text(text.replace("azimuth_points = 72", "azimuth_points = 36"))
    with pytest.raises(CaseError, match=r"synthetic\.azimuth_points: must be >= 72"):
        load_synthetic_spec(path)
    path.write_text(text.replace("cd0 = 0.010", "cd_0 = 0.010"))
    with pytest.raises(CaseError, match=r"synthetic\.airfoil\.cd_0: unknown key"):
        load_synthetic_spec(path)
