"""Tests of the flight-case layer: file formats, Fourier/spanwise interpolation, rotor integrals.

Expected values come from analytic fields and closed-form integrals computed in the tests (or by
scipy's adaptive quadrature), never from numbers the code under test produced. Every validation
rule of docs/flight_case_format.md has one test asserting a CaseError naming the problem.
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from rotor_exudyn.airloads import (
    CHORD,
    FLIGHT_TEST_STATIONS_R_OVER_R,
    MOMENT,
    NORMAL,
    AirloadField,
    AirloadGrid,
    FourierSeries,
    Provenance,
    gauss_points,
    integrate_rotor,
    load_airload_grid,
    load_damper_force,
    load_flight_case,
    load_flight_case_spec,
    moment_about_axis,
    write_airload_grid,
)
from rotor_exudyn.cli import main
from rotor_exudyn.inputs import CaseError

REPO = Path(__file__).resolve().parents[1]
SHIPPED = {"8534": REPO / "data/uh60a/c8534/case.toml", "9017": REPO / "data/uh60a/c9017/case.toml"}

# A small test rotor (not the UH-60A): round numbers so the analytic integrals are easy to read.
BLADES, RADIUS, CHORD_M, CUTOUT, OMEGA = 4, 8.0, 0.5, 1.0, 27.0
MU, RHO, CW_SIGMA = 0.3, 1.2, 0.08
STATIONS = (0.25, 0.4, 0.55, 0.7, 0.85, 0.95)
HEADER = "psi_deg,r_over_R,normal_force_N_per_m,chord_force_N_per_m,pitching_moment_Nm_per_m"
PROVENANCE_LINE = "# provenance: synthetic (analytic test field)"
KNOT = 1852.0 / 3600.0


# --- helpers -----------------------------------------------------------------------------------

def contains_all(*fragments: str) -> str:
    """Regex (for pytest.raises match=) requiring every fragment, literally, in any order."""
    return "(?s)" + "".join(f"(?=.*{re.escape(fragment)})" for fragment in fragments)


def weight_N() -> float:
    sigma = BLADES * CHORD_M / (math.pi * RADIUS)
    return CW_SIGMA * sigma * RHO * math.pi * RADIUS**2 * (OMEGA * RADIUS)**2


def case_toml(theta_0_deg: float = 0.0, extra_rotor: str = "", flight: dict | None = None,
              top: str = 'provenance = "synthetic (test case)"\n', airloads_file: str = "airloads.csv",
              moment_axis: str = "quarter_chord") -> str:
    values = {"speed_kt": MU * OMEGA * RADIUS / KNOT, "advance_ratio": MU, "CW_sigma": CW_SIGMA,
              "density_kg_m3": RHO, "temperature_K": 288.15, "omega_rad_s": OMEGA,
              "weight_N": weight_N()}
    values.update(flight or {})
    flight_lines = "\n".join(f"{key} = {value!r}" for key, value in values.items())
    return (f"{top}[rotor]\nblades = {BLADES}\nradius_m = {RADIUS}\nchord_m = {CHORD_M}\n"
            f"root_cutout_m = {CUTOUT}\n{extra_rotor}\n[flight]\n{flight_lines}\n\n"
            f"[controls]\ntheta_0_deg = {theta_0_deg}\ntheta_1c_deg = 0.0\ntheta_1s_deg = 0.0\n\n"
            f'[airloads]\nfile = "{airloads_file}"\nmoment_axis = "{moment_axis}"\n\n'
            '[damper]\nfile = "damper.csv"\n')


def airload_csv(field, n_psi: int = 24, stations=STATIONS, provenance: str = PROVENANCE_LINE) -> str:
    """CSV text of field(r_m, psi_rad) -> (F_n, F_c, M), written with repr (exact floats)."""
    lines = [provenance, HEADER]
    for j in range(n_psi):
        psi_deg = 360.0 * j / n_psi
        for x in stations:
            loads = field(x * RADIUS, math.radians(psi_deg))
            lines.append(",".join([repr(psi_deg), repr(x)] + [repr(float(v)) for v in loads]))
    return "\n".join(lines) + "\n"


def damper_csv(n_psi: int = 36, provenance: str = PROVENANCE_LINE) -> str:
    rows = [f"{360.0 * j / n_psi!r},{1000.0 * math.sin(2 * math.pi * j / n_psi)!r}"
            for j in range(n_psi)]
    return "\n".join([provenance, "psi_deg,damper_force_N", *rows]) + "\n"


def write_case(tmp_path: Path, field=None, airloads: str | None = None, damper: str | None = None,
               **toml) -> Path:
    if airloads is None:
        airloads = airload_csv(field or (lambda r, psi: (1000.0, 0.0, 0.0)))
    (tmp_path / "airloads.csv").write_text(airloads)
    (tmp_path / "damper.csv").write_text(damper if damper is not None else damper_csv())
    path = tmp_path / "case.toml"
    path.write_text(case_toml(**toml))
    return path


def tent(r: float) -> float:
    """Piecewise linear in r with kinks only at r_root, the station 0.7 R and R: zero at the ends.

    This is inside the exact class of the spanwise interpolation (linear between the knots
    r_root, stations, R), so interpolating it must reproduce it to round-off.
    """
    peak = 0.7 * RADIUS
    if r <= CUTOUT or r >= RADIUS:
        return 0.0
    return (r - CUTOUT) / (peak - CUTOUT) if r <= peak else (RADIUS - r) / (RADIUS - peak)


def azimuth_shape(psi: float) -> float:
    """A trigonometric polynomial of degree 3 (exactly represented by >= 3 harmonics)."""
    return 1.0 + 0.4 * math.cos(psi) - 0.3 * math.sin(2 * psi) + 0.15 * math.cos(3 * psi + 0.5)


def analytic_field(r: float, psi: float) -> tuple[float, float, float]:
    g, h = tent(r), azimuth_shape(psi)
    return 3000.0 * g * h, -150.0 * g * h * h, 40.0 * g * math.sin(psi)


def trapezoid_profile(r: float) -> float:
    """The spanwise shape the interpolation gives a uniform unit load: ramps to zero at the ends."""
    first, last = STATIONS[0] * RADIUS, STATIONS[-1] * RADIUS
    if r <= CUTOUT or r >= RADIUS:
        return 0.0
    if r < first:
        return (r - CUTOUT) / (first - CUTOUT)
    if r > last:
        return (RADIUS - r) / (RADIUS - last)
    return 1.0


def first_moment_of_profile() -> float:
    """int r g(r) dr of the trapezoid profile, by adaptive quadrature (independent of the code)."""
    kinks = [STATIONS[0] * RADIUS, STATIONS[-1] * RADIUS]
    return quad(lambda r: r * trapezoid_profile(r), CUTOUT, RADIUS, points=kinks,
                epsabs=1e-12, epsrel=1e-13)[0]


# --- representation: Fourier in azimuth, linear in span ----------------------------------------

def test_analytic_field_survives_write_read_interpolate(tmp_path):
    case = load_flight_case(write_case(tmp_path, field=analytic_field))
    # Degree <= 6 in psi (F_c has h^2): 24 azimuths resolve up to 12 harmonics exactly.
    field = AirloadField.from_grid(case.airloads, case.spec.rotor, case.spec.moment_axis)
    rng = np.random.default_rng(1)
    r = np.concatenate([rng.uniform(0.5, RADIUS + 0.5, 400), [CUTOUT, RADIUS, 0.7 * RADIUS]])
    psi = rng.uniform(-1.0, 8.0, r.size)
    expected = np.array([analytic_field(ri, pi) for ri, pi in zip(r, psi)]).T
    scale = np.abs(expected).max()
    np.testing.assert_allclose(field.evaluate(r, psi), expected, rtol=0, atol=1e-10 * scale)
    evaluator = field.at_points(r)
    for angle in (0.0, 1.0, 4.0):
        at_angle = np.array([analytic_field(ri, angle) for ri in r]).T
        np.testing.assert_allclose(evaluator(angle), at_angle, rtol=0, atol=1e-10 * scale)


def test_writer_round_trips_a_grid_exactly(tmp_path):
    case = load_flight_case(write_case(tmp_path, field=analytic_field))
    path = write_airload_grid(tmp_path / "copy.csv", case.airloads, RADIUS, ("a comment",),
                              digits=17)
    copy = load_airload_grid(path, case.spec.rotor)
    for name in ("psi_rad", "r_m", "normal_N_per_m", "chord_N_per_m", "moment_Nm_per_m"):
        np.testing.assert_array_equal(getattr(copy, name), getattr(case.airloads, name), name)
    assert copy.provenance == case.airloads.provenance


@pytest.mark.parametrize("n", [72, 75])
def test_fourier_series_reproduces_the_samples(n):
    samples = np.random.default_rng(n).normal(size=(3, 5, n))
    series = FourierSeries.from_samples(samples)
    psi = 2 * np.pi * np.arange(n) / n
    np.testing.assert_allclose(series.evaluate(psi), samples, rtol=0, atol=1e-12)


def test_truncated_series_recovers_known_harmonics():
    n = 72
    psi = 2 * np.pi * np.arange(n) / n
    samples = 2.0 + 3.0 * np.cos(psi) - 1.5 * np.sin(2 * psi) + 0.5 * np.cos(5 * psi - 0.3)
    series = FourierSeries.from_samples(samples, n_harmonics=5)
    a = [2.0, 3.0, 0.0, 0.0, 0.0, 0.5 * math.cos(0.3)]
    b = [0.0, 0.0, -1.5, 0.0, 0.0, 0.5 * math.sin(0.3)]
    np.testing.assert_allclose(series.cos_coefficients, a, atol=1e-13)
    np.testing.assert_allclose(series.sin_coefficients, b, atol=1e-13)


def test_harmonic_table_follows_the_amplitude_phase_convention(tmp_path):
    # f = A_0 + A_2 cos(2 psi + phi_2): the table must return A_2 >= 0 and phi_2 as written.
    amplitude, phase = 700.0, math.radians(-130.0)
    field_fn = (lambda r, psi: (tent(r) * (100.0 + amplitude * math.cos(2 * psi + phase)), 0.0, 0.0))
    case = load_flight_case(write_case(tmp_path, field=field_fn))
    table = AirloadField.from_grid(case.airloads, case.spec.rotor, "quarter_chord").harmonics(NORMAL)
    g = np.array([tent(x * RADIUS) for x in STATIONS])
    np.testing.assert_allclose(table.amplitude[:, 0], 100.0 * g, atol=1e-9)
    np.testing.assert_allclose(table.amplitude[:, 2], amplitude * g, atol=1e-9)
    loaded = g > 0
    np.testing.assert_allclose(table.phase_rad[loaded, 2], phase, atol=1e-12)


def test_loads_vanish_at_root_cutout_tip_and_outside(tmp_path):
    case = load_flight_case(write_case(tmp_path))          # uniform 1000 N/m at the stations
    field = AirloadField.from_grid(case.airloads, case.spec.rotor, "quarter_chord")
    r = np.array([0.0, 0.5, CUTOUT, RADIUS, RADIUS + 0.1, 0.5 * (CUTOUT + 0.25 * RADIUS)])
    values = field.evaluate(r, 0.3)[NORMAL]
    np.testing.assert_array_equal(values[:5], 0.0)
    assert values[5] == pytest.approx(500.0, rel=1e-14)  # halfway up the root ramp


def test_gauss_points_integrate_polynomials_of_degree_five_exactly():
    edges = np.array([0.4, 1.0, 2.5, 3.0])
    r, w = gauss_points(edges, 3)
    assert r.size == 9 and np.all((r > 0.4) & (r < 3.0))
    assert np.sum(w * (r**5 - 2 * r**2)) == pytest.approx((3.0**6 - 0.4**6) / 6
                                                          - 2 * (3.0**3 - 0.4**3) / 3, rel=1e-14)


def test_moment_transfer_to_an_axis_aft_is_nose_up_for_upward_force():
    assert moment_about_axis(-10.0, 200.0, 0.05) == pytest.approx(0.0)


# --- integrated rotor quantities ---------------------------------------------------------------

def test_uniform_normal_force_gives_the_exact_thrust(tmp_path):
    load = 1234.5
    case = load_flight_case(write_case(tmp_path, field=lambda r, psi: (load, 0.0, 0.0)))
    result = integrate_rotor(AirloadField.from_grid(case.airloads, case.spec.rotor, "quarter_chord"),
                             case.spec)
    first, last = STATIONS[0] * RADIUS, STATIONS[-1] * RADIUS
    # Trapezoid profile: ramps of half weight at both ends, plateau between first and last station.
    span = 0.5 * (first - CUTOUT) + (last - first) + 0.5 * (RADIUS - last)
    assert result.thrust_N == pytest.approx(BLADES * load * span, rel=1e-13)
    np.testing.assert_allclose(result.thrust_history_N, BLADES * load * span, rtol=1e-13)
    assert abs(result.hub_roll_moment_Nm) < 1e-9 * result.thrust_N * RADIUS
    assert abs(result.hub_pitch_moment_Nm) < 1e-9 * result.thrust_N * RADIUS
    assert result.torque_Nm == pytest.approx(0.0, abs=1e-9)
    sigma = BLADES * CHORD_M / (math.pi * RADIUS)
    scale = RHO * math.pi * RADIUS**2 * (OMEGA * RADIUS)**2 * sigma
    assert result.CT_sigma == pytest.approx(BLADES * load * span / scale, rel=1e-13)
    assert result.CW_sigma == pytest.approx(CW_SIGMA, rel=1e-13)


def test_pitch_resolves_normal_and_chord_forces_into_thrust_and_torque(tmp_path):
    load, drag, theta = 1000.0, 30.0, math.radians(10.0)
    case = load_flight_case(write_case(tmp_path, field=lambda r, psi: (load, drag, 0.0),
                                       theta_0_deg=10.0))
    result = integrate_rotor(AirloadField.from_grid(case.airloads, case.spec.rotor, "quarter_chord"),
                             case.spec)
    span = quad(trapezoid_profile, CUTOUT, RADIUS, points=[STATIONS[0] * RADIUS,
                                                           STATIONS[-1] * RADIUS])[0]
    vertical = load * math.cos(theta) - drag * math.sin(theta)
    in_plane = load * math.sin(theta) + drag * math.cos(theta)
    assert result.thrust_N == pytest.approx(BLADES * vertical * span, rel=1e-12)
    assert result.torque_Nm == pytest.approx(BLADES * in_plane * first_moment_of_profile(),
                                             rel=1e-12)


def test_more_lift_on_the_advancing_side_rolls_the_rotor_left(tmp_path):
    # F_n = F eps sin(psi) g(r): M_roll = -N_b F eps / 2 int r g dr (< 0: advancing side up).
    load, eps = 2000.0, 0.3
    case = load_flight_case(write_case(tmp_path, field=lambda r, psi: (load * eps * math.sin(psi),
                                                                       0.0, 0.0)))
    result = integrate_rotor(AirloadField.from_grid(case.airloads, case.spec.rotor, "quarter_chord"),
                             case.spec)
    expected = -BLADES * load * eps / 2.0 * first_moment_of_profile()
    assert result.hub_roll_moment_Nm == pytest.approx(expected, rel=1e-12)
    np.testing.assert_allclose(result.roll_history_Nm, expected, rtol=1e-12)  # 4 blades: steady
    assert abs(result.hub_pitch_moment_Nm) < 1e-9 * abs(expected)


def test_more_lift_over_the_tail_pitches_the_nose_down(tmp_path):
    load, eps = 2000.0, 0.3
    case = load_flight_case(write_case(tmp_path, field=lambda r, psi: (load * eps * math.cos(psi),
                                                                       0.0, 0.0)))
    result = integrate_rotor(AirloadField.from_grid(case.airloads, case.spec.rotor, "quarter_chord"),
                             case.spec)
    expected = -BLADES * load * eps / 2.0 * first_moment_of_profile()
    assert result.hub_pitch_moment_Nm == pytest.approx(expected, rel=1e-12)
    assert abs(result.hub_roll_moment_Nm) < 1e-9 * abs(expected)


# --- shipped flight cases ----------------------------------------------------------------------

@pytest.mark.parametrize("counter, speed_kt, mu, cw_sigma, controls", [
    # The seed paper's flight conditions and root pitch controls.
    ("8534", 158.0, 0.368, 0.0783, (14.31, 4.5, -10.5)),
    ("9017", 101.0, 0.237, 0.135, (12.0, 7.0, -7.0)),
])
def test_shipped_cases_hold_the_paper_conditions_and_synthetic_data(counter, speed_kt, mu,
                                                                    cw_sigma, controls):
    case = load_flight_case(SHIPPED[counter])
    spec = case.spec
    assert spec.flight.speed_m_s == pytest.approx(speed_kt * KNOT)
    assert spec.flight.advance_ratio == mu and spec.flight.CW_sigma == cw_sigma
    angles = (spec.controls.theta_0_rad, spec.controls.theta_1c_rad, spec.controls.theta_1s_rad)
    np.testing.assert_allclose(np.degrees(angles), controls, rtol=1e-14)
    assert spec.rotor.radius_m == 8.178 and spec.rotor.blades == 4
    assert spec.rotor.solidity == pytest.approx(4 * 0.527 / (math.pi * 8.178))
    assert spec.moment_axis == "quarter_chord"
    np.testing.assert_allclose(case.airloads.r_m / 8.178, FLIGHT_TEST_STATIONS_R_OVER_R)
    assert 360.0 / case.airloads.psi_rad.size <= 5.0
    for provenance in (case.airloads.provenance, case.damper.provenance):
        assert provenance.is_synthetic and "not UH-60A flight-test data" in provenance.text
    assert spec.provenance.kind == "measured"


# --- CLI ---------------------------------------------------------------------------------------

def test_cli_airloads_writes_the_integrated_quantities(tmp_path, capsys):
    out = tmp_path / "out.json"
    assert main(["airloads", str(SHIPPED["8534"]), "--json", str(out), "--harmonics", "12"]) == 0
    data = json.loads(out.read_text())
    for key in ("provenance", "thrust_N", "CT_sigma", "CW_sigma", "hub_roll_moment_Nm",
                "hub_pitch_moment_Nm", "torque_Nm", "stations_r_over_R", "azimuth_points"):
        assert key in data, key
    assert data["provenance"].startswith("synthetic (")
    assert data["azimuth_points"] == 72 and data["harmonics"] == 12
    assert data["stations_r_over_R"] == pytest.approx(FLIGHT_TEST_STATIONS_R_OVER_R)
    assert "SYNTHETIC" in capsys.readouterr().out


def test_cli_airloads_bad_file_exits_2_with_its_message(tmp_path, capsys):
    bad = airload_csv(analytic_field).replace(",0.4,", ",nan,", 1)
    case = write_case(tmp_path, airloads=bad)
    assert main(["airloads", str(case)]) == 2
    assert "NaN or infinite value not allowed" in capsys.readouterr().err


def test_plots_say_synthetic_in_every_title(tmp_path):
    from rotor_exudyn.plots import (
        plot_airloads_vs_azimuth,
        plot_damper_force,
        plot_harmonics_vs_radius,
        title_for,
    )

    case = load_flight_case(SHIPPED["9017"])
    field = AirloadField.from_grid(case.airloads, case.spec.rotor, case.spec.moment_axis, 10)
    figures = [plot_airloads_vs_azimuth(case, field, MOMENT),
               plot_harmonics_vs_radius(case, field, CHORD), plot_damper_force(case, case.damper)]
    for fig in figures:
        titles = [fig.get_suptitle()] + [ax.get_title() for ax in fig.axes]
        assert any("SYNTHETIC" in t for t in titles)
    fig = figures[1]
    fig.savefig(tmp_path / "harmonics.png")
    assert (tmp_path / "harmonics.png").stat().st_size > 0
    assert "SYNTHETIC" not in title_for("x", Provenance("measured", "measured"))


# --- bad files: one test per rule --------------------------------------------------------------

def valid_rows(n_psi: int = 24) -> list[str]:
    return airload_csv(analytic_field, n_psi).splitlines()


def load_bad(tmp_path: Path, text: str):
    case = write_case(tmp_path, airloads=text)
    return load_flight_case(case)


def test_missing_provenance_is_an_error(tmp_path):
    text = "\n".join(valid_rows()[1:]) + "\n"
    with pytest.raises(CaseError, match=contains_all("airloads.csv", "missing provenance")):
        load_bad(tmp_path, text)


def test_unknown_provenance_kind_is_an_error(tmp_path):
    text = "\n".join(["# provenance: estimated from a picture"] + valid_rows()[1:]) + "\n"
    with pytest.raises(CaseError, match=contains_all("line 1 (provenance)", "provenance must be",
                                                     "estimated from a picture")):
        load_bad(tmp_path, text)


def test_synthetic_provenance_must_say_how_it_was_made(tmp_path):
    text = "\n".join(["# provenance: synthetic"] + valid_rows()[1:]) + "\n"
    with pytest.raises(CaseError, match=contains_all("synthetic (how made)")):
        load_bad(tmp_path, text)


def test_duplicate_provenance_is_an_error(tmp_path):
    rows = valid_rows()
    text = "\n".join(rows[:1] + ["# provenance: measured"] + rows[1:]) + "\n"
    with pytest.raises(CaseError, match=contains_all("line 2", "duplicate provenance")):
        load_bad(tmp_path, text)


def test_wrong_units_in_the_header_are_an_error(tmp_path):
    rows = valid_rows()
    rows[1] = rows[1].replace("normal_force_N_per_m", "normal_force_lbf_per_ft")
    with pytest.raises(CaseError, match=contains_all("line 2 (header)", "wrong or missing unit",
                                                     "'normal_force_N_per_m'",
                                                     "normal_force_lbf_per_ft")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_azimuth_in_radians_is_a_wrong_unit(tmp_path):
    rows = valid_rows()
    rows[1] = rows[1].replace("psi_deg", "psi_rad")
    with pytest.raises(CaseError, match=contains_all("wrong or missing unit", "'psi_deg'")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_unknown_column_is_an_error(tmp_path):
    rows = valid_rows()
    rows[1] += ",lift_coefficient"
    rows[2:] = [row + ",0" for row in rows[2:]]
    with pytest.raises(CaseError, match=contains_all("unknown column", "lift_coefficient")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_missing_column_is_an_error(tmp_path):
    rows = [",".join(row.split(",")[:4]) if not row.startswith("#") else row
            for row in valid_rows()]
    with pytest.raises(CaseError, match=contains_all("missing required column",
                                                     "'pitching_moment_Nm_per_m'")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_nan_is_an_error(tmp_path):
    rows = valid_rows()
    cells = rows[5].split(",")
    cells[2] = "NaN"
    rows[5] = ",".join(cells)
    with pytest.raises(CaseError, match=contains_all("line 6 (data row 4)",
                                                     "column 'normal_force_N_per_m'",
                                                     "NaN or infinite value not allowed")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_text_in_a_number_cell_is_an_error(tmp_path):
    rows = valid_rows()
    rows[3] = rows[3].replace(",0.4,", ",0.4m,")
    with pytest.raises(CaseError, match=contains_all("line 4", "column 'r_over_R'",
                                                     "not a number", "0.4m")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_unsorted_stations_are_an_error(tmp_path):
    rows = valid_rows()
    rows[3], rows[4] = rows[4], rows[3]          # 0.55 before 0.4 at psi = 0
    with pytest.raises(CaseError, match=contains_all("line 5 (data row 3)", "unsorted stations",
                                                     "(got 0.4)")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_stations_must_repeat_in_every_azimuth(tmp_path):
    rows = valid_rows()
    first_of_second_azimuth = 2 + len(STATIONS)
    del rows[first_of_second_azimuth + 2]        # drop one station at psi = 15
    with pytest.raises(CaseError, match=contains_all("stations differ")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_station_beyond_the_tip_is_an_error(tmp_path):
    text = airload_csv(analytic_field, stations=STATIONS[:-1] + (1.0,))
    with pytest.raises(CaseError, match=contains_all("strictly between the root cut-out")):
        load_bad(tmp_path, text)


def test_rows_out_of_azimuth_order_are_an_error(tmp_path):
    rows = valid_rows()
    n = len(STATIONS)
    block_1, block_2 = rows[2 + n:2 + 2 * n], rows[2 + 2 * n:2 + 3 * n]
    rows[2 + n:2 + 3 * n] = block_2 + block_1
    with pytest.raises(CaseError, match=contains_all("sorted by increasing azimuth")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_gappy_azimuth_is_an_error(tmp_path):
    rows = valid_rows()
    n = len(STATIONS)
    del rows[2 + 5 * n:2 + 6 * n]                # psi = 75 deg missing
    with pytest.raises(CaseError, match=contains_all("gappy or non-uniform azimuth",
                                                     "from psi = 60 deg")):
        load_bad(tmp_path, "\n".join(rows) + "\n")


def test_closing_azimuth_360_is_non_periodic(tmp_path):
    rows = valid_rows(24)
    n = len(STATIONS)
    closing = [row.replace("0.0,", "360.0,", 1) for row in rows[2:2 + n]]
    with pytest.raises(CaseError, match=contains_all("non-periodic azimuth", "psi = 360 deg "
                                                     "repeats psi = 0")):
        load_bad(tmp_path, "\n".join(rows + closing) + "\n")


def test_partial_revolution_is_non_periodic(tmp_path):
    rows = valid_rows(24)
    n = len(STATIONS)
    with pytest.raises(CaseError, match=contains_all("non-periodic azimuth", "12 azimuths",
                                                     "not one revolution")):
        load_bad(tmp_path, "\n".join(rows[:2 + 12 * n]) + "\n")


def test_first_azimuth_must_be_zero(tmp_path):
    rows = valid_rows(24)
    n = len(STATIONS)
    with pytest.raises(CaseError, match=contains_all("first azimuth must be 0 deg")):
        load_bad(tmp_path, "\n".join(rows[:2] + rows[2 + n:]) + "\n")


def test_damper_file_errors_name_the_damper_file(tmp_path):
    bad = damper_csv().replace("# provenance: synthetic (analytic test field)\n", "")
    with pytest.raises(CaseError, match=contains_all("damper.csv", "missing provenance")):
        load_flight_case(write_case(tmp_path, damper=bad))
    lines = damper_csv().splitlines()
    del lines[7]
    (tmp_path / "damper.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(CaseError, match=contains_all("damper.csv", "gappy")):
        load_damper_force(tmp_path / "damper.csv")
    lines = damper_csv().splitlines()
    lines[4] = "30.0,inf"
    (tmp_path / "damper.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(CaseError, match=contains_all("column 'damper_force_N'", "NaN or infinite")):
        load_damper_force(tmp_path / "damper.csv")


# --- bad case TOML -----------------------------------------------------------------------------

def test_case_without_provenance_is_an_error(tmp_path):
    with pytest.raises(CaseError, match=contains_all("case.toml", "provenance",
                                                     "missing required key")):
        load_flight_case_spec(write_case(tmp_path, top=""))


def test_inconsistent_advance_ratio_is_an_error(tmp_path):
    with pytest.raises(CaseError, match=contains_all("flight.advance_ratio", "inconsistent")):
        load_flight_case_spec(write_case(tmp_path, flight={"advance_ratio": 0.35}))


def test_inconsistent_weight_is_an_error(tmp_path):
    with pytest.raises(CaseError, match=contains_all("flight.weight_N", "inconsistent")):
        load_flight_case_spec(write_case(tmp_path, flight={"weight_N": 1.05 * weight_N()}))


def test_unknown_flight_key_is_an_error(tmp_path):
    with pytest.raises(CaseError, match=contains_all("flight.speed_knots", "did you mean")):
        load_flight_case_spec(write_case(tmp_path, flight={"speed_knots": 100.0}))


def test_bad_moment_axis_is_an_error(tmp_path):
    with pytest.raises(CaseError, match=contains_all("airloads.moment_axis", "quarter_chord")):
        load_flight_case_spec(write_case(tmp_path, moment_axis="half_chord"))


def test_missing_airload_file_is_an_error(tmp_path):
    with pytest.raises(CaseError, match=contains_all("missing.csv", "airload file not found")):
        load_flight_case(write_case(tmp_path, airloads_file="missing.csv"))


def test_twist_arrays_must_match(tmp_path):
    with pytest.raises(CaseError, match=contains_all("rotor.twist_deg", "as many entries")):
        load_flight_case_spec(write_case(tmp_path, extra_rotor="twist_radius_m = [1.0, 8.0]\n"
                                                               "twist_deg = [5.0]"))


def test_in_memory_grid_with_synthetic_provenance_is_flagged():
    grid = AirloadGrid(source=Path("x.csv"), provenance=Provenance("synthetic", "synthetic (x)"),
                       psi_rad=np.zeros(1), r_m=np.ones(1), normal_N_per_m=np.zeros((1, 1)),
                       chord_N_per_m=np.zeros((1, 1)), moment_Nm_per_m=np.zeros((1, 1)))
    assert grid.provenance.is_synthetic and grid.stacked().shape == (3, 1, 1)


# --- [damping] ---------------------------------------------------------------------------------

def write_damped_case(tmp_path: Path, damping: str) -> Path:
    path = write_case(tmp_path)
    path.write_text(path.read_text() + f"\n[damping]\n{damping}\n")
    return path


def test_damping_table_is_read_and_absent_keys_take_the_documented_defaults(tmp_path):
    spec = load_flight_case_spec(write_damped_case(tmp_path, "flap_ratio = 0.04\nstructural_ratio = 0.01"))
    assert (spec.damping.flap_ratio, spec.damping.lag_ratio) == (0.04, 0.0)
    assert (spec.damping.structural_ratio, spec.damping.structural_frequency_per_rev) == (0.01, 5.0)


def test_a_case_without_damping_table_adds_no_damping(tmp_path):
    damping = load_flight_case_spec(write_case(tmp_path)).damping
    assert (damping.flap_ratio, damping.lag_ratio, damping.structural_ratio) == (0.0, 0.0, 0.0)


def test_shipped_cases_state_the_paper_flap_damping():
    # Seed paper: 4 % critical in flap for counter 8534 (Fig. 7), 5 % for 9017 (Fig. 14).
    assert load_flight_case_spec(SHIPPED["8534"]).damping.flap_ratio == 0.04
    assert load_flight_case_spec(SHIPPED["9017"]).damping.flap_ratio == 0.05


@pytest.mark.parametrize("line, key, problem", [
    ("flap_ratio = 4.0", "damping.flap_ratio", "fraction of critical"),
    ("lag_ratio = -0.01", "damping.lag_ratio", "must lie in [0, 1)"),
    ("structural_ratio = 'one'", "damping.structural_ratio", "must be a number"),
    ("structural_frequency_per_rev = 0.0", "damping.structural_frequency_per_rev", "must be > 0"),
    ("flap_damping = 0.04", "damping.flap_damping", "did you mean"),
])
def test_bad_damping_values_name_the_key_and_value(tmp_path, line, key, problem):
    with pytest.raises(CaseError, match=contains_all("case.toml", key, problem)):
        load_flight_case_spec(write_damped_case(tmp_path, line))
