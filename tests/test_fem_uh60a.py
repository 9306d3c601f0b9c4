"""UH-60A blade data (data/uh60a) and its frequencies against the seed paper's Table 2."""
import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from rotor_exudyn.cli import main
from rotor_exudyn.conventions import DEG, FT, FT_LBF_PER_DEG
from rotor_exudyn.fem import build_model, modes, steady_state
from rotor_exudyn.fem.fanplot import fan_plot, load_reference_fan_plot, plot_fan, write_fan_csv
from rotor_exudyn.inputs import TipSweep, load_case
from rotor_exudyn.validation.uh60a_frequencies import TABLE_2
from rotor_exudyn.validation.uh60a_torsion import span_means, torsion_only_frequencies, uniform_blade_torsion

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "data" / "uh60a" / "blade.toml"
REFERENCE = ROOT / "data" / "uh60a" / "sources"   # the published tables, shipped with the project


@pytest.fixture(scope="module")
def uh60a_modes():
    model = build_model(load_case(CASE))
    return model, modes(model, steady_state(model, 14.5 * DEG), 10)


def test_case_matches_the_paper_geometry():
    case = load_case(CASE)
    assert case.rotor.radius_m == pytest.approx(26.83 * FT, abs=1e-3)
    assert case.rotor.hinge_offset_m / case.rotor.radius_m == pytest.approx(0.0466, abs=1e-4)
    assert case.rotor.root == "articulated" and case.blade.elements == 20
    assert case.root.control_stiffness_Nm_per_rad == pytest.approx(1090 * FT_LBF_PER_DEG, rel=1e-4)
    # pitch-link stiffness 2.745e6 N/m on the horn arm: K = k a^2 (seed paper)
    assert case.root.control_stiffness_Nm_per_rad / case.root.pitch_horn_arm_m**2 == pytest.approx(2.745e6, rel=1e-3)
    assert case.tip.start_m / case.rotor.radius_m == pytest.approx(0.93, abs=0.002)


def test_blade_mass_equals_the_source_tables():
    """Davis stepwise mass from the hinge to Yeo's first station plus Yeo's piecewise-linear mass outboard."""
    davis = np.loadtxt(REFERENCE / "uh60a_davis1981" / "mass.dat")
    yeo = np.genfromtxt(REFERENCE / "uh60a_yeo_section_properties.csv", delimiter=",", names=True)
    yeo_root = 8.178 - yeo["s_m"][-1]
    r, m = davis[:, 0] / 1000.0, davis[:, 1]
    inboard = sum((min(b, yeo_root) - a) * fa for a, b, fa, fb in zip(r[:-1], r[1:], m[:-1], m[1:])
                  if b > a and fa == fb and a < yeo_root)
    outboard = np.trapezoid(yeo["m_kg_per_m"], yeo["s_m"])
    table = load_case(CASE).blade.sections
    # the CSV joins the two sets over 0.5 mm (1338 kg/m ramps are area-preserving): 0.05 kg allowance
    assert table.total_mass_kg() == pytest.approx(inboard + outboard, abs=0.05)


@pytest.mark.parametrize("index", range(9))
def test_frequency_within_5_percent_of_table_2(uh60a_modes, index):
    model, result = uh60a_modes
    kind, per_rev = TABLE_2[index]
    assert result.types[index] == kind
    assert result.per_rev[index] == pytest.approx(per_rev, rel=0.05)


@pytest.mark.xfail(strict=True, reason=(
    "second torsion 14.2/rev vs 12.93/rev (+10 %), confirmed by an independent torsion-only model (14.1/rev): set by "
    "the public data's root-region GJ/inertia distribution, not by the conversion or the numerics. Would be resolved "
    "by the seed paper's (NASA master database) root data: pitch inertia of the root hardware and inboard GJ/inertia "
    "(e.g. ~0.35 kg m^2 more root pitch inertia gives 4.45 and 12.94/rev); docs/uh60a_frequencies.md"))
def test_second_torsion_within_5_percent_of_table_2(uh60a_modes):
    _, result = uh60a_modes
    assert result.types[9] == "torsion"
    assert result.per_rev[9] == pytest.approx(12.93, rel=0.05)


def test_independent_torsion_only_model_confirms_the_fem_torsion_modes():
    """validation/uh60a_torsion.py shares no code with the FEM. Without c.g. offset and sweep (no inertial
    coupling) both give the same torsion frequencies; with the real data the torsion-only model also puts the
    second torsion 9 % above Table 2, so the +10 % is in the data, not in the FEM."""
    case = load_case(CASE)
    sections = case.blade.sections
    omega, k_c = case.rotor.omega_rad_s, case.root.control_stiffness_Nm_per_rad
    uncoupled = dataclasses.replace(case, tip=TipSweep(), blade=dataclasses.replace(
        case.blade, sections=dataclasses.replace(sections, cg_offset_m=np.zeros(sections.n_stations))))
    model = build_model(uncoupled)
    result = modes(model, steady_state(model, 14.5 * DEG), 10)
    fem = [p for p, t in zip(result.per_rev, result.types) if t == "torsion"]
    independent = torsion_only_frequencies(uncoupled.blade.sections, TipSweep(), omega, k_c, 14.5 * DEG)
    assert fem[0] == pytest.approx(independent[0], rel=5e-3)
    assert fem[-1] == pytest.approx(independent[1], rel=5e-3)
    with_data = torsion_only_frequencies(sections, case.tip, omega, k_c, 14.5 * DEG)
    assert with_data[1] / 12.93 - 1.0 > 0.08


def test_uniform_blade_with_the_mean_properties_gives_table_2_torsion_pair():
    """The uniform blade (mean I_p, mean propeller coefficient, mid-span GJ, 1090 ft lb/deg) gives Table 2's
    4.38 and 12.93/rev within 1.2 %: the gap is set by the spanwise distribution, not the totals."""
    case = load_case(CASE)
    means = span_means(case.blade.sections, case.tip)
    first, second = uniform_blade_torsion(7.04e4, means["I_p_mean_kgm"], means["P_mean_kgm"], means["length_m"],
                                          case.root.control_stiffness_Nm_per_rad, case.rotor.omega_rad_s,
                                          np.cos(29.0 * DEG))
    # The total pitch inertia, independently from the table: the exact integral of its piecewise-linear
    # I_polar plus what the swept tip's offset e = -(r - r_s) tan(sweep) adds, int m ((cg + e)^2 - cg^2) dr.
    table = case.blade.sections
    r = np.linspace(case.tip.start_m, table.r_m[-1], 4001)
    mass, cg = np.interp(r, table.r_m, table.mass_kg_per_m), np.interp(r, table.r_m, table.cg_offset_m)
    e = -(r - case.tip.start_m) * np.tan(case.tip.sweep_rad)
    expected = np.trapezoid(table.I_polar_kgm, table.r_m) + np.trapezoid(mass * ((cg + e) ** 2 - cg**2), r)
    assert means["I_p_total_kgm2"] == pytest.approx(expected, rel=2e-3)
    assert first == pytest.approx(4.38, rel=0.012) and second == pytest.approx(12.93, rel=0.012)


def test_frequencies_cli_writes_json(tmp_path, capsys):
    out = tmp_path / "f.json"
    assert main(["frequencies", str(CASE), "--collective-deg", "14.5", "--modes", "4", "--json", str(out)]) == 0
    payload = json.loads(out.read_text())
    assert payload["omega_rad_s"] == 27.0
    assert [m["index"] for m in payload["modes"]] == [1, 2, 3, 4]
    assert payload["modes"][0]["type"] == "lag"
    first = payload["modes"][0]
    assert first["per_rev"] == pytest.approx(2 * np.pi * first["frequency_hz"] / 27.0)
    assert "lag" in capsys.readouterr().out


def test_fan_plot_table_plot_and_reference(tmp_path):
    model = build_model(load_case(CASE), elements=8)
    fan = fan_plot(model, 14.5 * DEG, n_modes=4, speed_fractions=[0.0, 0.5, 1.0])
    # flap 1 of an articulated blade rises from its spring frequency to about 1/rev
    flap = [f[list(t).index("flap")] for f, t in zip(fan.frequency_hz, fan.types)]
    assert flap[0] < flap[1] < flap[2]
    path = write_fan_csv(fan, tmp_path / "fan.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header[:3] == ["rotor_speed_fraction", "omega_rad_s", "mode1_frequency_Hz"]
    reference = load_reference_fan_plot(CASE.parent / "fanplot_reference.csv")
    assert reference.description == "computed by another code (Bowen-Davies thesis), digitized"
    assert reference.labels[0] == "lag1" and reference.frequency_hz.shape == (11, 7)
    figure = plot_fan(fan, reference)
    assert len(figure.axes) == 2


def test_frequencies_cli_on_the_nonrotating_test_beam(tmp_path):
    """tests/data/fem_uniform_beam.toml: first flap = 1.8751^2 sqrt(EI/(m L^4)) / 2 pi; no per-rev at Omega = 0."""
    out = tmp_path / "beam.json"
    case = ROOT / "tests" / "data" / "fem_uniform_beam.toml"
    assert main(["frequencies", str(case), "--modes", "1", "--json", str(out)]) == 0
    first = json.loads(out.read_text())["modes"][0]
    assert first["type"] == "flap" and first["per_rev"] is None
    assert first["frequency_hz"] == pytest.approx(1.8751040687**2 * np.sqrt(2.0e5 / (10.0 * 6.096**4)) / (2 * np.pi), rel=1e-6)


def test_the_shipped_property_table_is_the_conversion_of_the_shipped_sources(tmp_path):
    import runpy
    import sys

    out = tmp_path / "blade_properties.csv"
    argv, sys.argv = sys.argv, ["convert_blade_properties.py", "--source", str(REFERENCE), "--out", str(out)]
    try:
        runpy.run_path(str(ROOT / "data" / "uh60a" / "convert_blade_properties.py"), run_name="__main__")
    except SystemExit as exit_:
        assert not exit_.code
    finally:
        sys.argv = argv
    assert out.read_bytes() == (ROOT / "data" / "uh60a" / "blade_properties.csv").read_bytes()


def test_the_root_hardware_estimate_adds_the_shell_inertia_of_the_tabulated_mass():
    """The geometric estimate (data/uh60a/README.md) adds m k^2 - I_table over 0.386-0.818 m,
    k^2 = (a^2 + b^2) / 2 of the stated shell: 47.92 kg/m x (0.13175^2 + 0.02503^2) / 2 over 0.432 m
    minus the table's own 0.021-0.082 kg m there, about 0.172 kg m^2."""
    from rotor_exudyn.validation.uh60a_torsion import ROOT_HARDWARE, with_root_hardware

    estimate = ROOT_HARDWARE[0]
    # data/uh60a/README.md states k = 95 mm for this shell (to its printed millimetre)
    assert estimate.gyration_m == pytest.approx(0.095, abs=5e-4)
    case = load_case(CASE)
    _, added = with_root_hardware(case, estimate)
    s = case.blade.sections
    r = np.linspace(0.386, estimate.end_m, 20001)    # the 47.92 kg/m plateau, outside the horn lump's ramp
    expected = np.trapezoid(np.interp(r, s.r_m, s.mass_kg_per_m) * estimate.gyration_m**2 - np.interp(r, s.r_m, s.I_polar_kgm), r)
    # the table's piecewise-linear ramps at the two ends add about half a mm of m k^2, 2e-4 kg m^2 (measured 2.1e-4)
    assert added == pytest.approx(expected, abs=3e-4)
