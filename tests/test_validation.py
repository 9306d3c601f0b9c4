"""Elastica and Princeton-beam validations at the foundation issue's acceptance tolerances."""
import json
from dataclasses import replace

import numpy as np
import pytest

from rotor_exudyn.cli import main
from rotor_exudyn.validation import elastica, princeton


@pytest.fixture(scope="module")
def elastica_result():
    return elastica.run()


def test_elastica_tip_force_within_half_percent(elastica_result):
    for point in elastica_result.tip_force:
        assert point.displacement_error <= 0.005, point
        assert point.rotation_error <= 0.005, point


def test_elastica_tip_moment_circle_within_tenth_percent(elastica_result):
    case = elastica_result.case
    assert elastica_result.tip_moment.radius_m == pytest.approx(case.bending_stiffness_Nm2 / case.tip_moment_Nm)
    assert elastica_result.tip_moment.max_node_distance_from_circle_m <= 0.001 * case.length_m
    assert elastica_result.tip_moment.tip_position_error_m <= 0.001 * case.length_m


def test_elastica_paper_circle_radius_is_3_6_ft(elastica_result):
    assert elastica_result.tip_moment.radius_m == pytest.approx(3.6 * 0.3048, rel=1e-12)


def test_elastica_converges_at_second_order():
    # Two-node elements with constant curvature: error ~ h^2, so halving h divides it by ~4.
    case = replace(elastica.PAPER_CASE, load_parameters=(2.0, 10.0))
    rows = elastica.convergence(case, element_counts=(10, 20, 40))
    errors = np.array([row.max_displacement_error for row in rows])
    rates = np.log2(errors[:-1] / errors[1:])
    assert np.all(rates > 1.8), rates


@pytest.fixture(scope="module")
def princeton_result():
    return princeton.run(table1_loads_N=princeton.TABLE1_LOADS_N[:1])


def test_princeton_matches_ansys_reference_within_one_percent(princeton_result):
    assert len(princeton_result.reference_errors) == 14
    assert max(princeton_result.reference_errors) <= 0.01


def test_princeton_limits_are_linear_bending_at_small_load():
    # At pitch 0 the load bends the flexible axis only, at 90 deg the stiff axis only; a small
    # load must give the Timoshenko cantilever values and no twist.
    strip = princeton.TABLE1
    load = 1e-4
    for pitch, field, stiffness in ((0.0, "tip_flap_m", strip.section(0).EI_flap_Nm2), (90.0, "tip_lag_m", strip.section(0).EI_lag_Nm2)):
        case = princeton.solve_case(strip, load, pitch)
        expected = load * strip.length_m**3 / (3 * stiffness) + load * strip.length_m / strip.shear_stiffness_N[0]
        assert getattr(case, field) == pytest.approx(expected, rel=2e-3)
        assert abs(case.tip_twist_deg) < 1e-6


def test_rectangle_torsion_constant_matches_paper_factor():
    # The paper's J = 0.2807 b h^3 for b/h = 4 is the Saint-Venant value (0.2808 b h^3).
    assert princeton.rectangle_torsion_constant(4.0, 1.0) == pytest.approx(0.2807 * 4.0, rel=1e-3)


def test_measured_file_needs_provenance(tmp_path):
    path = tmp_path / "measured.csv"
    path.write_text("configuration,load_N,pitch_deg,tip_flap_m,tip_lag_m,tip_twist_deg\ntable1,4.448,0,0.1,0,0\n")
    with pytest.raises(ValueError, match="provenance"):
        princeton.load_measured(path)
    path.write_text("# provenance: measured, test file\nconfiguration,load_N,pitch_deg,tip_flap_m,tip_lag_m,tip_twist_deg\ntable1,x,0,0.1,0,0\n")
    with pytest.raises(ValueError, match="data row 1"):
        princeton.load_measured(path)


def test_cli_validate_writes_the_documented_json(tmp_path):
    out = tmp_path / "elastica.json"
    assert main(["validate", "elastica", "--out", str(tmp_path), "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert {"load_parameter", "w_over_L", "u_over_L", "tip_rotation_rad"} <= set(data["tip_force"][0])
    assert {"radius_m", "max_node_distance_from_circle_m", "tip_position_error_m"} <= set(data["tip_moment"])
    assert (tmp_path / "elastica.png").exists()


def test_cli_validate_princeton_json_has_every_case(tmp_path):
    out = tmp_path / "princeton.json"
    assert main(["validate", "princeton", "--out", str(tmp_path), "--json", str(out)]) == 0
    cases = json.loads(out.read_text())["cases"]
    keys = {"configuration", "load_N", "pitch_deg", "tip_flap_m", "tip_lag_m", "tip_twist_deg"}
    assert all(keys <= set(c) for c in cases)
    assert {c["configuration"] for c in cases} == {"table1", "ansys_reference"}
    assert len([c for c in cases if c["configuration"] == "table1"]) == 4 * 7


def test_cli_validate_rotating_beam_and_table_2_write_their_json_and_figures(tmp_path):
    """The rotating-beam check passes against the Ritz reference; the Table 2 check passes with its
    one documented known failure (mode 10), which must still be failing."""
    for name, figure in (("rotating_beam", "rotating_beam.png"), ("uh60a_frequencies", "uh60a_fan_plot.png")):
        out = tmp_path / f"{name}.json"
        assert main(["validate", name, "--out", str(tmp_path / name), "--json", str(out)]) == 0
        assert (tmp_path / name / figure).exists()
    rows = json.loads((tmp_path / "rotating_beam.json").read_text())["rows"]
    assert [row["lambda"] for row in rows] == [0.0, 1.0, 3.0, 6.0, 9.0, 12.0]
    modes = json.loads((tmp_path / "uh60a_frequencies.json").read_text())["modes"]
    assert [m["mode"] for m in modes if not m["passed"]] == [10] and modes[9]["known_failure"]
