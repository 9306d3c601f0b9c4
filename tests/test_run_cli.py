"""``rotor-exudyn run`` on the bundled UH-60A case: the documented outputs exist and say what they are."""
import json

import pytest

from rotor_exudyn.cli import main


def test_run_writes_summary_tables_and_plots(tmp_path, capsys, monkeypatch):
    from rotor_exudyn import run as run_module

    titles = []
    real_plots = run_module.write_blade_load_plots
    monkeypatch.setattr(run_module, "write_blade_load_plots", lambda loads, title, folder: titles.append(title) or real_plots(loads, title, folder))
    out = tmp_path / "run"
    # Three revolutions cannot reach periodicity: the exit code says so (4) and results are still
    # written, marked NOT CONVERGED in the summary, every CSV and every plot title.
    status = main(["run", "--out", str(out), "--max-revolutions", "3"])
    assert status == 4
    summary = json.loads((out / "summary.json").read_text())
    for key in ("case", "converged", "revolutions", "root_pitch_deg", "pitch_link_load_N", "stations", "estimated_error"):
        assert key in summary
    assert summary["status"] == "NOT CONVERGED"
    assert "wall_s" in json.loads((out / "run_info.json").read_text())
    assert summary["converged"] is False and summary["revolutions"] == 3
    assert set(summary["root_pitch_deg"]) == {"theta_0", "theta_1c", "theta_1s"}
    harmonics = summary["pitch_link_load_N"]["harmonics"]
    assert [row[0] for row in harmonics] == list(range(11))
    assert len(summary["stations"]) == 9
    assert summary["synthetic_inputs"] is True
    for name in ("waveforms.csv", "harmonics.csv", "steady.csv", "root_angles.png", "flap_moment.png", "pitch_link.png"):
        assert (out / name).exists()
    assert "SYNTHETIC" in capsys.readouterr().out
    header = (out / "waveforms.csv").read_text().splitlines()
    assert header[0].startswith("# provenance of the inputs:") and "synthetic" in header[0]
    assert header[1] == "# NOT CONVERGED"
    assert header[3].startswith("psi_deg,root_flap_deg,root_lag_deg,root_pitch_deg,pitch_link_N,flap_moment_11.3R_Nm")
    for name in ("steady.csv", "harmonics.csv"):
        assert "# NOT CONVERGED" in (out / name).read_text().splitlines()[:3]
    assert titles and all("NOT CONVERGED" in title and "SYNTHETIC" in title for title in titles)


def test_run_writes_partial_results_when_newton_fails(tmp_path, monkeypatch, capsys):
    import numpy as np

    from rotor_exudyn import run as run_module

    class SuddenOverload:
        """5 MN/m switched on 1 rad into the third revolution: no Newton iteration can follow."""

        def at_points(self, r_m, qc_offset_m):
            return lambda psi: np.outer([0.0, 5e6 if psi > 4.0 * np.pi + 1.0 else 0.0, 0.0], np.ones(len(r_m)))

    monkeypatch.setattr(run_module, "flight_airloads", lambda flight: SuddenOverload())
    out = tmp_path / "failed"
    assert main(["run", "--out", str(out), "--max-revolutions", "5"]) == 3
    summary = json.loads((out / "summary.json").read_text())
    assert "Newton failed" in summary["failure"] and "last good revolution 2" in summary["failure"]
    assert summary["revolutions"] == 2 and summary["converged"] is False
    assert (out / "waveforms.csv").exists()
    captured = capsys.readouterr()
    assert "last complete revolution (2)" in captured.err
    # Exudyn's own failure banner stays out of the user's way; its content is in the message.
    assert "SOLVER FAILED" not in captured.out + captured.err and "showHints" not in captured.out + captured.err
    assert summary["status"].startswith("PARTIAL")


def test_run_uses_the_damping_of_the_flight_case_it_is_given(tmp_path):
    # A copy of counter 8534 in a folder of another name, with its own flap damping: the run must
    # take the damping from this file (no lookup by folder name) and say so in the summary.
    import shutil
    from pathlib import Path

    source = Path(__file__).resolve().parent.parent / "data" / "uh60a" / "c8534"
    case_dir = tmp_path / "my_flight"
    shutil.copytree(source, case_dir)
    case = case_dir / "case.toml"
    case.write_text(case.read_text().replace("flap_ratio = 0.04", "flap_ratio = 0.02"))
    out = tmp_path / "run"
    assert main(["run", str(case), "--out", str(out), "--max-revolutions", "2"]) == 4
    summary = json.loads((out / "summary.json").read_text())
    assert summary["damping"]["flap_ratio"] == 0.02 and summary["damping"]["lag_ratio"] == 0.05
    assert json.loads((out / "run_info.json").read_text())["flight_case_file"] == str(case.resolve())


def test_run_writes_the_same_outputs_for_the_fem_formulations(tmp_path):
    names = {}
    for formulation in ("modal", "fem"):
        out = tmp_path / formulation
        assert main(["run", "--formulation", formulation, "--out", str(out), "--max-revolutions", "1"]) == 4
        summary = json.loads((out / "summary.json").read_text())
        assert summary["formulation"].startswith({"modal": "modal FEM", "fem": "full FEM"}[formulation])
        assert summary["trim_controls"]["unit"] == "rad"
        names[formulation] = sorted(p.name for p in out.iterdir())
    assert names["modal"] == names["fem"]
    assert set(names["fem"]) >= {"summary.json", "waveforms.csv", "harmonics.csv", "steady.csv", "pitch_link.png"}


def test_compare_writes_the_documented_json_tables_and_figures(tmp_path, capsys):
    out = tmp_path / "compare"
    status = main(["compare", "--formulations", "multibody,modal", "--out", str(out), "--max-revolutions", "2",
                   "--json", str(tmp_path / "compare.json")])
    assert status == 4   # two revolutions cannot converge
    document = json.loads((tmp_path / "compare.json").read_text())
    assert document == json.loads((out / "compare.json").read_text())
    assert set(document) >= {"case", "formulations", "differences"}
    assert document["synthetic_inputs"] is True and "SYNTHETIC" in (out / "comparison.md").read_text()
    assert set(document["formulations"]) == {"multibody", "modal"}
    for entry in document["formulations"].values():
        assert set(entry) >= {"wall_s", "revolutions", "converged"} and entry["converged"] is False
    quantities = {row["quantity"] for row in document["differences"]}
    assert quantities == {"flap_moment_Nm", "chord_moment_Nm", "torsion_Nm", "pitch_link_N"}
    assert {row["formulation"] for row in document["differences"]} == {"modal"}
    assert all(len(row["harmonics_rel"]) == 5 for row in document["differences"])
    # 9 stations x 3 moments + the pitch link
    assert len(document["differences"]) == 28
    for name in ("compare_flap_moment.png", "compare_pitch_link.png", "compare_torsion_Nm.csv", "comparison.md",
                 "multibody/summary.json", "modal/summary.json"):
        assert (out / name).exists(), name
    header = (out / "compare_flap_moment_Nm.csv").read_text().splitlines()[2]
    assert header.startswith("station_r_over_R,formulation,peak_to_peak_Nm,A1_Nm")


def test_compare_rejects_an_unknown_formulation(tmp_path, capsys):
    assert main(["compare", "--formulations", "multibody,beam", "--out", str(tmp_path / "x")]) == 2
    assert "--formulations" in capsys.readouterr().err


def test_run_on_the_swashplate_writes_servo_loads_and_the_pitch_link_load_the_standalone_model_reads(tmp_path, capsys):
    """Two revolutions of the four-blade rotor on the swashplate (not converged, exit 4): the
    documented files and summary keys, and the pitch-link file read back by the swashplate model."""
    import numpy as np
    from rotor_exudyn import swashplate as sp

    out = tmp_path / "run"
    status = main(["run", "--out", str(out), "--max-revolutions", "2", "--swashplate", "--swashplate-mass-kg", "50"])
    assert status == 4
    summary = json.loads((out / "summary.json").read_text())
    assert summary["blades"] == 4 and summary["swashplate"]["mass_kg"] == 50.0
    assert set(summary["servo_loads_N"]) == {"forward", "lateral", "aft"}
    for servo in summary["servo_loads_N"].values():
        assert [row[0] for row in servo["harmonics"]] == list(range(13)) and servo["peak_to_peak"] > 0.0
    assert set(summary["trim_controls"]) == {"unit", "forward_servo", "lateral_servo", "aft_servo"}
    assert [blade["blade"] for blade in summary["per_blade"]] == [1, 2, 3, 4]
    assert summary["per_blade"][0]["pitch_link_load_N"]["peak_to_peak"] == pytest.approx(summary["pitch_link_load_N"]["peak_to_peak"])
    header = (out / "blades.csv").read_text().splitlines()[2].split(",")
    assert header[0] == "psi_deg" and len(header) == 1 + 4 * 4 and header[-1] == "blade_4_pitch_link_N"
    lines = (out / "servo_loads.csv").read_text().splitlines()
    assert lines[0].startswith("# provenance: NOT CONVERGED") and lines[1] == "psi_deg,forward_N,lateral_N,aft_N"
    assert len(lines) == 2 + 360
    table = sp.load_pitch_link_loads(out / "pitch_link_load.csv")
    assert table.psi_rad.size == 360 and "vertical pull" in table.provenance and "NOT CONVERGED" in table.provenance
    # the whole load, steady value included, as the plate carries it: blade 1's link tension times the
    # cosine of the link's lean, 8.6 deg at rest; the horn turns with the root pitch (up to 24 deg in
    # these start-up revolutions), which moves the lean by h (1 - cos 24 deg) / L = 2 deg and more
    tension = np.loadtxt(out / "blades.csv", delimiter=",", comments="#", skiprows=3)[:, 4]
    lean = np.degrees(np.arccos(table.load_N / tension))
    assert np.abs(lean - summary["swashplate"]["pitch_link_lean_deg"]).max() < 5.0
