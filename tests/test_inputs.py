"""Tests of the input-file layer: sectional-property CSV and rotor case TOML.

Valid inputs are checked for SI values, defaults and the exactness of the piecewise-linear
integrals; every validation rule has one test asserting a CaseError whose message names the
file, the key / row / column, and the offending value.
"""
from __future__ import annotations

import json
import math
import pickle
import re
from pathlib import Path

import numpy as np
import pytest

from rotor_exudyn.inputs import (
    CaseError,
    RotorCase,
    Section,
    SectionTable,
    load_case,
    load_section_table,
)

DATA = Path(__file__).parent / "data"
CSV_NAME = "props.csv"
TOML_NAME = "case.toml"
HEADER = "r_m,mass_kg_per_m,EI_flap_Nm2,EI_lag_Nm2,GJ_Nm2,EA_N"
ROWS = ("0.5,10,2e5,4e6,1e5,1e8", "6.0,10,2e5,4e6,1e5,1e8")
VALID_ROTOR = {"name": "test rotor", "blades": 4, "radius_m": 6.0, "omega_rad_s": 27.0,
               "root": "articulated", "hinge_offset_m": 0.3, "precone_deg": 2.0}
VALID_BLADE = {"properties": CSV_NAME, "elements": 10}
DELETE = object()  # override value meaning "leave this key out"


# --- helpers -----------------------------------------------------------------------------------

def contains_all(*fragments: str) -> str:
    """Regex (for pytest.raises match=) requiring every fragment, literally, in any order."""
    return "(?s)" + "".join(f"(?=.*{re.escape(fragment)})" for fragment in fragments)


def write_csv(tmp_path: Path, header: str = HEADER, rows=ROWS, name: str = CSV_NAME) -> Path:
    path = tmp_path / name
    path.write_text("\n".join([header, *rows]) + "\n")
    return path


def toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a valid TOML basic string
    return repr(value)            # int, float (repr of inf/nan is TOML too)


def toml_table(name: str, values: dict, overrides: dict | None) -> str:
    merged = {**values, **(overrides or {})}
    lines = [f"[{name}]"] + [f"{key} = {toml_value(value)}"
                             for key, value in merged.items() if value is not DELETE]
    return "\n".join(lines) + "\n"


def write_case(tmp_path: Path, rotor: dict | None = None, blade: dict | None = None,
               extra: str = "", csv_rows=ROWS, csv_header: str = HEADER) -> Path:
    """A valid case plus its CSV in tmp_path, with [rotor]/[blade] keys overridden."""
    write_csv(tmp_path, csv_header, csv_rows)
    path = tmp_path / TOML_NAME
    path.write_text(toml_table("rotor", VALID_ROTOR, rotor) + "\n"
                    + toml_table("blade", VALID_BLADE, blade) + "\n" + extra)
    return path


def table(r, mass, **columns) -> SectionTable:
    """A SectionTable built directly; unspecified columns are uniform, valid values."""
    n = len(r)
    defaults = dict(EI_flap_Nm2=1.0, EI_lag_Nm2=1.0, GJ_Nm2=1.0, EA_N=1.0, twist_rad=0.0,
                    cg_offset_m=0.0, tc_offset_m=0.0, I_flap_kgm=0.0, I_lag_kgm=0.0,
                    I_polar_kgm=0.0)
    arrays = {key: np.full(n, value) for key, value in defaults.items()}
    arrays.update({key: np.asarray(value, dtype=float) for key, value in columns.items()})
    return SectionTable(source=Path("memory.csv"), r_m=np.asarray(r, float),
                        mass_kg_per_m=np.asarray(mass, float), **arrays)


# --- valid inputs ------------------------------------------------------------------------------

def test_example_case_loads_with_si_values():
    case = load_case(DATA / "uniform_beam.toml")
    assert isinstance(case, RotorCase)
    assert case.source == (DATA / "uniform_beam.toml").resolve()
    rotor = case.rotor
    assert (rotor.name, rotor.blades, rotor.root) == ("uniform beam", 1, "hingeless")
    assert rotor.radius_m == 6.096
    assert rotor.omega_rad_s == 0.0 and rotor.hinge_offset_m == 0.0 and rotor.precone_rad == 0.0
    assert case.blade.elements == 20
    assert case.blade.properties_path == (DATA / "uniform_beam.csv").resolve()
    sections = case.blade.sections
    np.testing.assert_array_equal(sections.r_m, [0.0, 6.096])
    np.testing.assert_array_equal(sections.EI_flap_Nm2, [2.0e5, 2.0e5])
    assert sections.length_m == 6.096
    assert sections.total_mass_kg() == pytest.approx(10.0 * 6.096, rel=1e-15)


def test_degree_keys_are_converted_to_radians(tmp_path):
    rows = ("0.5,10,2e5,4e6,1e5,1e8,-8", "6.0,10,2e5,4e6,1e5,1e8,2")
    case = load_case(write_case(tmp_path, rotor={"precone_deg": 2.0},
                                csv_header=HEADER + ",twist_deg", csv_rows=rows))
    assert case.rotor.precone_rad == pytest.approx(2.0 * math.pi / 180.0, rel=1e-15)
    np.testing.assert_allclose(case.blade.sections.twist_rad, np.array([-8.0, 2.0]) * math.pi / 180)
    assert case.rotor.radius_m == 6.0 and case.rotor.hinge_offset_m == 0.3


def test_optional_toml_keys_take_defaults(tmp_path):
    case = load_case(write_case(tmp_path, rotor={"name": DELETE, "hinge_offset_m": DELETE,
                                                 "precone_deg": DELETE}))
    assert case.rotor.name == "case"  # the file stem
    assert case.rotor.hinge_offset_m == 0.0 and case.rotor.precone_rad == 0.0


def test_integer_accepted_where_a_float_is_expected(tmp_path):
    assert load_case(write_case(tmp_path, rotor={"radius_m": 6})).rotor.radius_m == 6.0


def test_optional_columns_take_defaults(tmp_path):
    sections = load_section_table(write_csv(tmp_path))
    for name in ("twist_rad", "cg_offset_m", "tc_offset_m", "I_flap_kgm", "I_lag_kgm",
                 "I_polar_kgm"):
        np.testing.assert_array_equal(getattr(sections, name), [0.0, 0.0], err_msg=name)


def test_polar_inertia_defaults_to_perpendicular_axis_sum_and_explicit_value_wins(tmp_path):
    rows = ("0.5,10,2e5,4e6,1e5,1e8,0.01,0.3", "6.0,10,2e5,4e6,1e5,1e8,0.02,0.5")
    summed = load_section_table(write_csv(tmp_path, HEADER + ",I_flap_kgm,I_lag_kgm", rows))
    np.testing.assert_allclose(summed.I_polar_kgm, [0.31, 0.52])
    rows = ("0.5,10,2e5,4e6,1e5,1e8,0.01,0.3,0.4", "6.0,10,2e5,4e6,1e5,1e8,0.02,0.5,0.6")
    given = load_section_table(
        write_csv(tmp_path, HEADER + ",I_flap_kgm,I_lag_kgm,I_polar_kgm", rows, "given.csv"))
    np.testing.assert_array_equal(given.I_polar_kgm, [0.4, 0.6])


def test_comments_blank_lines_spaces_and_column_order_are_accepted(tmp_path):
    path = tmp_path / CSV_NAME
    path.write_text("# provenance: hand-made\n"
                    " cg_offset_m , r_m,mass_kg_per_m,EI_flap_Nm2,EI_lag_Nm2,GJ_Nm2,EA_N\n"
                    "# inboard station\n"
                    "0.01, 0.5,10,2e5,4e6,1e5,1e8\n"
                    "\n"
                    "  # outboard station\n"
                    "-0.02,6.0,10,2e5,4e6,1e5,1e8\n")
    sections = load_section_table(path)
    np.testing.assert_array_equal(sections.r_m, [0.5, 6.0])
    np.testing.assert_array_equal(sections.cg_offset_m, [0.01, -0.02])


def test_arrays_are_read_only(tmp_path):
    sections = load_section_table(write_csv(tmp_path))
    with pytest.raises(ValueError):
        sections.mass_kg_per_m[0] = 1.0


def test_at_interpolates_linearly_and_rejects_radius_outside_table():
    sections = table([1.0, 3.0], [10.0, 20.0], EI_flap_Nm2=[4.0, 8.0])
    section = sections.at(2.5)
    assert isinstance(section, Section)
    assert section.r_m == 2.5
    assert section.mass_kg_per_m == pytest.approx(17.5)
    assert section.EI_flap_Nm2 == pytest.approx(7.0)
    assert sections.at(3.0).mass_kg_per_m == 20.0  # station values are reproduced exactly
    with pytest.raises(ValueError, match="outside") as raised:
        sections.at(3.5)
    assert not isinstance(raised.value, CaseError)  # a programming error, not bad input


def test_average_of_linear_ramp_is_exact_mean():
    # m(r) = 2 + 3 r on collinear stations; the mean over [a, b] is m((a + b) / 2).
    r = np.array([0.0, 1.0, 2.5, 4.0])
    sections = table(r, 2.0 + 3.0 * r)
    a, b = 0.3, 3.7
    mean = sections.average(a, b)
    assert mean.r_m == pytest.approx(0.5 * (a + b))
    assert mean.mass_kg_per_m == pytest.approx(2.0 + 3.0 * 0.5 * (a + b), rel=1e-14)


def test_average_across_breakpoint_equals_hand_integral():
    # Stations r = 0, 1, 2 with m = 1, 3, 2. Over [0.5, 1.5]:
    #   [0.5, 1]: m from 2 to 3 -> 0.5 * 2.5 = 1.25;  [1, 1.5]: m from 3 to 2.5 -> 0.5 * 2.75
    #   = 1.375; mean = (1.25 + 1.375) / 1.0 = 2.625 (the midpoint value would be 3).
    sections = table([0.0, 1.0, 2.0], [1.0, 3.0, 2.0], GJ_Nm2=[5.0, 5.0, 5.0])
    mean = sections.average(0.5, 1.5)
    assert mean.mass_kg_per_m == pytest.approx(2.625, rel=1e-14)
    assert mean.GJ_Nm2 == pytest.approx(5.0, rel=1e-14)
    assert mean.r_m == 1.0


def test_average_needs_ordered_interval_inside_table():
    sections = table([0.0, 1.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="r_a < r_b"):
        sections.average(0.8, 0.2)
    with pytest.raises(ValueError, match="outside"):
        sections.average(-0.5, 0.5)


def test_total_mass_of_linear_distribution_is_exact(tmp_path):
    rows = ("0.5,10,2e5,4e6,1e5,1e8", "2.0,8.0,2e5,4e6,1e5,1e8", "6.0,4,2e5,4e6,1e5,1e8")
    sections = load_section_table(write_csv(tmp_path, rows=rows))
    # Piecewise linear: 1.5 * (10 + 8) / 2 + 4 * (8 + 4) / 2 = 13.5 + 24 = 37.5 kg.
    assert sections.total_mass_kg() == pytest.approx(37.5, rel=1e-15)
    assert sections.length_m == 5.5


def test_case_error_is_value_error_and_pickles():
    error = CaseError("case.toml", "rotor.blades", "must be >= 1", 0)
    assert isinstance(error, ValueError)
    assert str(error) == "case.toml: rotor.blades: must be >= 1 (got 0)"
    assert str(pickle.loads(pickle.dumps(error))) == str(error)


@pytest.mark.parametrize("name", ["controls", "damping", "flight", "rotors"])
def test_unknown_top_level_tables_are_errors(tmp_path, name):
    # The damping and the controls belong to the flight case: in the blade file they are typos.
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, f"[{name}]", "unknown top-level table")):
        load_case(write_case(tmp_path, extra=f"[{name}]\nanything = 1\n"))


def test_hingeless_accepts_nonzero_unused_hinge_offset(tmp_path):
    case = load_case(write_case(tmp_path, rotor={"root": "hingeless", "hinge_offset_m": 0.4}))
    assert case.rotor.hinge_offset_m == 0.4


def test_last_station_within_a_tenth_of_a_per_cent_of_radius_is_accepted(tmp_path):
    radius = 6.0 * (1.0 - 0.9e-3)
    assert load_case(write_case(tmp_path, rotor={"radius_m": radius})).rotor.radius_m == radius


# --- CSV error rules -----------------------------------------------------------------------------

def test_csv_missing_file(tmp_path):
    with pytest.raises(CaseError, match=contains_all("absent.csv", "not found")):
        load_section_table(tmp_path / "absent.csv")


@pytest.mark.parametrize("text", ["", "# only a comment\n\n"])
def test_csv_empty_table(tmp_path, text):
    path = tmp_path / CSV_NAME
    path.write_text(text)
    with pytest.raises(CaseError, match=contains_all(CSV_NAME, "empty table")):
        load_section_table(path)


def test_csv_header_without_stations(tmp_path):
    with pytest.raises(CaseError, match=contains_all(CSV_NAME, "line 1", "no stations")):
        load_section_table(write_csv(tmp_path, rows=()))


def test_csv_fewer_than_two_stations(tmp_path):
    with pytest.raises(CaseError, match=contains_all(CSV_NAME, "data row 1", "fewer than 2",
                                                     "(got 1)")):
        load_section_table(write_csv(tmp_path, rows=ROWS[:1]))


def test_csv_missing_required_column(tmp_path):
    header = HEADER.replace(",GJ_Nm2", "")
    rows = [row.replace(",1e5,", ",") for row in ROWS]
    with pytest.raises(CaseError, match=contains_all(CSV_NAME, "line 1", "missing required",
                                                     "'GJ_Nm2'")):
        load_section_table(write_csv(tmp_path, header, rows))


def test_csv_unknown_column_lists_allowed(tmp_path):
    rows = [row + ",0" for row in ROWS]
    with pytest.raises(CaseError, match=contains_all(
            CSV_NAME, "line 1", "unknown column", "did you mean 'twist_deg'", "allowed are",
            "I_polar_kgm", "(got 'twist_degs')")):
        load_section_table(write_csv(tmp_path, HEADER + ",twist_degs", rows))


def test_csv_duplicate_column(tmp_path):
    rows = [row + ",10" for row in ROWS]
    with pytest.raises(CaseError, match=contains_all(CSV_NAME, "line 1", "duplicate column",
                                                     "(got 'mass_kg_per_m')")):
        load_section_table(write_csv(tmp_path, HEADER + ",mass_kg_per_m", rows))


def test_csv_wrong_number_of_cells(tmp_path):
    rows = (ROWS[0], ROWS[1] + ",7")
    with pytest.raises(CaseError, match=contains_all(CSV_NAME, "line 3 (data row 2)",
                                                     "expected 6 cells", "found 7")):
        load_section_table(write_csv(tmp_path, rows=rows))


def test_csv_cell_not_a_number(tmp_path):
    rows = (ROWS[0], "6.0,10,2e5,4e6,abc,1e8")
    with pytest.raises(CaseError, match=contains_all(
            CSV_NAME, "line 3 (data row 2), column 'GJ_Nm2'", "not a number", "(got 'abc')")):
        load_section_table(write_csv(tmp_path, rows=rows))


@pytest.mark.parametrize("cell", ["nan", "inf", "-Infinity"])
def test_csv_nan_or_inf(tmp_path, cell):
    rows = (f"0.5,{cell},2e5,4e6,1e5,1e8", ROWS[1])
    with pytest.raises(CaseError, match=contains_all(
            CSV_NAME, "line 2 (data row 1), column 'mass_kg_per_m'", "NaN or infinite",
            f"(got '{cell}')")):
        load_section_table(write_csv(tmp_path, rows=rows))


@pytest.mark.parametrize("second_radius", ["3.0", "2.0"])
def test_csv_stations_not_strictly_increasing_names_both_rows(tmp_path, second_radius):
    rows = (ROWS[0], "3.0,10,2e5,4e6,1e5,1e8", f"{second_radius},10,2e5,4e6,1e5,1e8")
    with pytest.raises(CaseError, match=contains_all(
            CSV_NAME, "data rows 2 and 3", "lines 3 and 4", "'r_m'", "not strictly increasing",
            f"(got (3.0, {float(second_radius)!r}))")):
        load_section_table(write_csv(tmp_path, rows=rows))


def test_csv_negative_radius(tmp_path):
    rows = ("-0.5,10,2e5,4e6,1e5,1e8", ROWS[1])
    with pytest.raises(CaseError, match=contains_all(
            CSV_NAME, "line 2 (data row 1), column 'r_m'", "negative radius", "(got -0.5)")):
        load_section_table(write_csv(tmp_path, rows=rows))


@pytest.mark.parametrize("value", ["0", "-1"])
@pytest.mark.parametrize("column", ["mass_kg_per_m", "EI_flap_Nm2", "EI_lag_Nm2", "GJ_Nm2",
                                    "EA_N"])
def test_csv_non_positive_mass_or_stiffness(tmp_path, column, value):
    cells = ROWS[1].split(",")
    cells[HEADER.split(",").index(column)] = value
    rows = (ROWS[0], ",".join(cells))
    with pytest.raises(CaseError, match=contains_all(
            CSV_NAME, f"line 3 (data row 2), column {column!r}", "must be positive",
            f"(got {float(value)!r})")):
        load_section_table(write_csv(tmp_path, rows=rows))


@pytest.mark.parametrize("column", ["I_flap_kgm", "I_lag_kgm", "I_polar_kgm"])
def test_csv_negative_inertia(tmp_path, column):
    rows = (ROWS[0] + ",0.1", ROWS[1] + ",-0.2")
    with pytest.raises(CaseError, match=contains_all(
            CSV_NAME, f"line 3 (data row 2), column {column!r}", "must not be negative",
            "(got -0.2)")):
        load_section_table(write_csv(tmp_path, f"{HEADER},{column}", rows))


# --- TOML error rules ----------------------------------------------------------------------------

def test_case_missing_file(tmp_path):
    with pytest.raises(CaseError, match=contains_all("absent.toml", "not found")):
        load_case(tmp_path / "absent.toml")


def test_case_toml_syntax_error(tmp_path):
    path = tmp_path / TOML_NAME
    path.write_text("[rotor]\nblades = = 4\n")
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, "TOML syntax error", "line 2")):
        load_case(path)


@pytest.mark.parametrize("name", ["rotor", "blade"])
def test_case_missing_table(tmp_path, name):
    path = write_case(tmp_path)
    other = {"rotor": ("blade", VALID_BLADE), "blade": ("rotor", VALID_ROTOR)}[name]
    path.write_text(toml_table(other[0], other[1], None))   # only the other table
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, f"[{name}]", "missing")):
        load_case(path)


def test_case_table_that_is_not_a_table(tmp_path):
    path = tmp_path / TOML_NAME
    path.write_text('rotor = 5\n[blade]\nproperties = "props.csv"\nelements = 2\n')
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, "rotor", "must be a table",
                                                     "(got 5)")):
        load_case(path)


@pytest.mark.parametrize("table_name, key", [("rotor", "blades"), ("rotor", "radius_m"),
                                             ("rotor", "omega_rad_s"), ("rotor", "root"),
                                             ("blade", "properties"), ("blade", "elements")])
def test_case_missing_key(tmp_path, table_name, key):
    path = write_case(tmp_path, **{table_name: {key: DELETE}})
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, f"{table_name}.{key}",
                                                     "missing required key")):
        load_case(path)


@pytest.mark.parametrize("table_name, key, hint", [("rotor", "radius", "radius_m"),
                                                   ("blade", "element", "elements")])
def test_case_unknown_key_lists_allowed(tmp_path, table_name, key, hint):
    path = write_case(tmp_path, **{table_name: {key: 1}})
    with pytest.raises(CaseError, match=contains_all(
            TOML_NAME, f"{table_name}.{key}", f"unknown key in [{table_name}]",
            f"did you mean {hint!r}", "allowed are", hint, f"(got {key!r})")):
        load_case(path)


def test_case_unknown_top_level_table(tmp_path):
    path = write_case(tmp_path, extra="[rooot]\nlag = 1.0\n")
    with pytest.raises(CaseError, match=contains_all(
            TOML_NAME, "[rooot]", "unknown top-level table", "did you mean 'root'",
            "allowed are", "tip", "(got 'rooot')")):
        load_case(path)


def test_case_unknown_top_level_key(tmp_path):
    path = write_case(tmp_path)
    path.write_text("blade_count = 4\n" + path.read_text())
    with pytest.raises(CaseError, match=contains_all(
            TOML_NAME, "blade_count", "unknown top-level key", "allowed are",
            "(got 'blade_count')")):
        load_case(path)


@pytest.mark.parametrize("table_name, key, value, expected", [
    ("rotor", "radius_m", "6.0", "must be a number, not a string"),
    ("rotor", "blades", 4.0, "must be an integer, not a float"),
    ("rotor", "blades", True, "must be an integer, not a boolean"),
    ("rotor", "omega_rad_s", False, "must be a number, not a boolean"),
    ("rotor", "root", 1, "must be a string, not an integer"),
    ("blade", "properties", 3, "must be a string, not an integer"),
    ("blade", "elements", 10.0, "must be an integer, not a float"),
])
def test_case_wrong_type(tmp_path, table_name, key, value, expected):
    path = write_case(tmp_path, **{table_name: {key: value}})
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, f"{table_name}.{key}", expected,
                                                     f"(got {value!r})")):
        load_case(path)


@pytest.mark.parametrize("key, value", [("radius_m", math.inf), ("omega_rad_s", math.nan)])
def test_case_non_finite_number(tmp_path, key, value):
    path = write_case(tmp_path, rotor={key: value})
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, f"rotor.{key}", "must be finite",
                                                     f"(got {value!r})")):
        load_case(path)


@pytest.mark.parametrize("blades", [0, -2])
def test_case_blades_below_one(tmp_path, blades):
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, "rotor.blades", ">= 1",
                                                     f"(got {blades})")):
        load_case(write_case(tmp_path, rotor={"blades": blades}))


@pytest.mark.parametrize("radius", [0.0, -6.0])
def test_case_radius_not_positive(tmp_path, radius):
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, "rotor.radius_m", "> 0",
                                                     f"(got {radius!r})")):
        load_case(write_case(tmp_path, rotor={"radius_m": radius}))


def test_case_negative_rotor_speed(tmp_path):
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, "rotor.omega_rad_s", ">= 0",
                                                     "(got -27.0)")):
        load_case(write_case(tmp_path, rotor={"omega_rad_s": -27.0}))


def test_case_unknown_root_type(tmp_path):
    with pytest.raises(CaseError, match=contains_all(
            TOML_NAME, "rotor.root", "'hingeless', 'articulated'", "(got 'gimbal')")):
        load_case(write_case(tmp_path, rotor={"root": "gimbal"}))


@pytest.mark.parametrize("elements", [0, -1])
def test_case_elements_below_one(tmp_path, elements):
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, "blade.elements", ">= 1",
                                                     f"(got {elements})")):
        load_case(write_case(tmp_path, blade={"elements": elements}))


@pytest.mark.parametrize("precone", [30.0, -30.0, 45.0])
def test_case_precone_out_of_range(tmp_path, precone):
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, "rotor.precone_deg", "(-30, 30)",
                                                     f"(got {precone!r})")):
        load_case(write_case(tmp_path, rotor={"precone_deg": precone}))


def test_case_negative_hinge_offset(tmp_path):
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, "rotor.hinge_offset_m",
                                                     "hinge outside the blade", "(got -0.1)")):
        load_case(write_case(tmp_path, rotor={"hinge_offset_m": -0.1}))


def test_case_hinge_outboard_of_beam_root(tmp_path):
    # First station at r = 0.5 m: a hinge at 0.6 m would sit on the flexible beam.
    with pytest.raises(CaseError, match=contains_all(
            TOML_NAME, "rotor.hinge_offset_m", "hinge outside the blade", "0.5", CSV_NAME,
            "(got 0.6)")):
        load_case(write_case(tmp_path, rotor={"hinge_offset_m": 0.6}))


@pytest.mark.parametrize("radius, where", [(6.0 * (1.0 - 2e-3), "beyond"), (6.0 * (1.0 + 2e-3), "short of")])
def test_case_last_station_must_be_the_tip(tmp_path, radius, where):
    with pytest.raises(CaseError, match=contains_all(
            TOML_NAME, "rotor.radius_m", f"{where} the rotor radius", "6.0", CSV_NAME, "must reach the tip",
            f"(got {radius!r})")):
        load_case(write_case(tmp_path, rotor={"radius_m": radius}))


@pytest.mark.parametrize("rows, column, problem", [
    # A mass per length 10^6 times the table's median: a unit slip (g/m for kg/m).
    (("0.0,10,2e5,4e6,1e5,1e8", "3.0,1e7,2e5,4e6,1e5,1e8", "6.0,10,2e5,4e6,1e5,1e8"), "mass_kg_per_m", "implausibly large"),
    # A GJ 50000 times the others': below the ceiling, caught against the median.
    (("0.0,10,2e5,4e6,1e5,1e8", "3.0,10,2e5,4e6,5e9,1e8", "6.0,10,2e5,4e6,1e5,1e8"), "GJ_Nm2", "times the column's median"),
    # EI = 1e300 everywhere: no median test can see it, the ceiling does.
    (("0.0,10,1e300,4e6,1e5,1e8", "6.0,10,1e300,4e6,1e5,1e8"), "EI_flap_Nm2", "implausibly large"),
])
def test_implausible_property_values_name_the_row(tmp_path, rows, column, problem):
    with pytest.raises(CaseError, match=contains_all(CSV_NAME, f"column '{column}'", problem)):
        load_case(write_case(tmp_path, csv_rows=rows))


def test_case_properties_file_missing(tmp_path):
    with pytest.raises(CaseError, match=contains_all(TOML_NAME, "blade.properties", "not found",
                                                     "(got 'nowhere.csv')")):
        load_case(write_case(tmp_path, blade={"properties": "nowhere.csv"}))


def test_case_csv_errors_propagate_naming_the_csv(tmp_path):
    rows = (ROWS[0], "6.0,10,2e5,4e6,1e5,oops")
    with pytest.raises(CaseError, match=contains_all(
            CSV_NAME, "data row 2", "column 'EA_N'", "not a number", "(got 'oops')")):
        load_case(write_case(tmp_path, csv_rows=rows))
