"""Every user error ends in a one-line message and its documented exit code, never a traceback;
nothing wrong passes silently; outputs are written whole or not at all (README, "Exit codes").

Each test calls the CLI's ``main`` in-process: an exception escaping it would fail the test.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from rotor_exudyn.cli import main, synopsis_lines

ROOT = Path(__file__).resolve().parent.parent
UH60A = ROOT / "data" / "uh60a"
C8534 = UH60A / "c8534" / "case.toml"


def run_cli(args, capsys):
    """(exit code, stderr) of ``rotor-exudyn ARGS``; argparse's own errors exit through SystemExit."""
    try:
        code = main([str(a) for a in args])
    except SystemExit as exit_:
        code = exit_.code
    return code, capsys.readouterr().err


def copied_blade(tmp_path, **changes) -> Path:
    """The UH-60A blade file beside a copy of its table, with [rotor] keys replaced."""
    folder = tmp_path / "blade"
    folder.mkdir()
    shutil.copy(UH60A / "blade_properties.csv", folder)
    text = (UH60A / "blade.toml").read_text()
    for key, value in changes.items():
        text = "\n".join(f"{key} = {value}" if line.startswith(f"{key} ") else line for line in text.splitlines())
    path = folder / "blade.toml"
    path.write_text(text)
    return path


def copied_flight(tmp_path, airload_scale: float = 1.0) -> Path:
    """Counter 8534 in a folder of its own, its airloads scaled (a unit slip when 1000)."""
    folder = tmp_path / "flight"
    shutil.copytree(C8534.parent, folder)
    if airload_scale != 1.0:
        lines = (folder / "airloads.csv").read_text().splitlines()
        body = [line if line.startswith("#") or line.startswith("psi_deg") else
                ",".join(line.split(",")[:2] + [repr(float(v) * airload_scale) for v in line.split(",")[2:]]) for line in lines]
        (folder / "airloads.csv").write_text("\n".join(body) + "\n")
    return folder / "case.toml"


# --- no tracebacks: inconsistent files --------------------------------------------------------------

@pytest.mark.parametrize("change, key", [(None, "rotor.radius_m"), ({"omega_rad_s": 25.0}, "rotor.omega_rad_s"),
                                         ({"blades": 3}, "rotor.blades")])
def test_blade_and_flight_files_that_disagree_are_input_errors(tmp_path, capsys, change, key):
    # The 8 m test blade against the 8.178 m UH-60A flight; the UH-60A blade at another speed or blade count.
    blade = ROOT / "tests" / "data" / "articulated_blade.toml" if change is None else copied_blade(tmp_path, **change)
    code, err = run_cli(["run", C8534, "--blade", blade, "--out", tmp_path / "out"], capsys)
    assert code == 2 and key in err and "differs from the flight case" in err
    assert not (tmp_path / "out").exists()


# --- no tracebacks: bad options ---------------------------------------------------------------------

@pytest.mark.parametrize("args, message", [
    (["run", "--max-revolutions", "0"], "must be >= 1"),
    (["run", "--max-revolutions", "-3"], "must be >= 1"),
    (["run", "--tolerance", "0"], "must be a finite number > 0"),
    (["run", "--threads", "0"], "must be >= 1"),
    (["run", "--threads", "two"], "--threads"),
    (["run", "--processes", "0"], "must be >= 1"),
    (["run", "--tolerance=-1e-3"], "must be a finite number > 0"),
    (["frequencies", UH60A / "blade.toml", "--modes", "0"], "must lie in [1, 60]"),
    (["airloads", C8534, "--harmonics", "500"], "must lie in [0, 180]"),
    (["airloads", C8534, "--harmonics", "-1"], "must lie in [0, 180]"),
    (["airloads", C8534, "--harmonics", "40"], "resolve at most 35"),
])
def test_out_of_range_options_are_input_errors(tmp_path, capsys, args, message):
    code, err = run_cli(args + ["--out", tmp_path / "o"] if args[0] == "run" else args, capsys)
    assert code == 2 and message in err


def test_a_binary_pitch_link_file_is_an_input_error(tmp_path, capsys):
    binary = tmp_path / "loads.csv"
    binary.write_bytes(bytes(range(256)) * 4)
    code, err = run_cli(["swashplate", "servo-loads", "--pitch-link-loads", binary, "--mass-kg", "0", "--json", tmp_path / "s.json"], capsys)
    assert code == 2 and "cannot read as a text CSV file" in err


def test_an_implausible_stiffness_is_an_input_error_naming_the_row(tmp_path, capsys):
    blade = copied_blade(tmp_path)
    table = blade.parent / "blade_properties.csv"
    lines = table.read_text().splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("r_m,"))
    cells = lines[header + 5].split(",")
    cells[2] = "1e300"
    lines[header + 5] = ",".join(cells)
    table.write_text("\n".join(lines) + "\n")
    code, err = run_cli(["frequencies", blade], capsys)
    assert code == 2 and "data row 5" in err and "EI_flap_Nm2" in err and "implausibly large" in err


def test_measured_princeton_file_missing_or_without_provenance(tmp_path, capsys):
    code, err = run_cli(["validate", "princeton", "--measured", tmp_path / "none.csv", "--out", tmp_path / "v"], capsys)
    assert code == 2 and "no such file" in err
    unlabelled = tmp_path / "measured.csv"
    unlabelled.write_text("configuration,load_N,pitch_deg,tip_flap_m,tip_lag_m,tip_twist_deg\n")
    code, err = run_cli(["validate", "princeton", "--measured", unlabelled, "--out", tmp_path / "v"], capsys)
    assert code == 2 and "provenance" in err


# --- no tracebacks: output paths, for every command that writes ------------------------------------

WRITERS = [
    (["run"], "--out"), (["validate", "elastica"], "--out"), (["fanplot", UH60A / "blade.toml"], "--out"),
    (["airloads", C8534], "--plots"), (["synth-airloads", C8534], "--out-dir"),
]
FILE_WRITERS = [
    (["run"], "--json"), (["validate", "elastica"], "--json"), (["frequencies", UH60A / "blade.toml"], "--json"),
    (["airloads", C8534], "--json"), (["swashplate", "static"], "--json"),
]


@pytest.mark.parametrize("command, option", WRITERS)
def test_an_output_folder_that_is_a_file_is_refused_before_any_work(tmp_path, capsys, command, option):
    existing = tmp_path / "taken"
    existing.write_text("not a folder")
    code, err = run_cli(command + [option, existing], capsys)
    assert code == 2 and "exists and is not a folder" in err
    assert existing.read_text() == "not a folder"


@pytest.mark.parametrize("command, option", FILE_WRITERS)
def test_an_output_file_that_is_a_folder_or_below_a_file_is_refused(tmp_path, capsys, command, option):
    code, err = run_cli(command + [option, tmp_path], capsys)
    assert code == 2 and "is a folder, expected a file name" in err
    blocker = tmp_path / "plain"
    blocker.write_text("x")
    code, err = run_cli(command + [option, blocker / "sub" / "out.json"], capsys)
    assert code == 2 and "is a file, not a folder" in err


# --- nothing wrong passes silently -----------------------------------------------------------------

def test_airloads_far_from_the_weight_are_an_error_unless_accepted_and_recorded(tmp_path, capsys):
    case = copied_flight(tmp_path, airload_scale=1000.0)   # kN/m written under N/m headers
    code, err = run_cli(["run", case, "--out", tmp_path / "out"], capsys)
    assert code == 2 and "thrust" in err and "times the flight's weight_N" in err and "--allow-thrust-mismatch" in err
    halved = copied_flight(tmp_path / "half", airload_scale=0.5)
    code, _ = run_cli(["run", halved, "--out", tmp_path / "half_out", "--max-revolutions", "1", "--allow-thrust-mismatch"], capsys)
    assert code == 4
    check = json.loads((tmp_path / "half_out" / "summary.json").read_text())["thrust_check"]
    assert check["enforced"] is False and check["ratio"] == pytest.approx(0.5, rel=1e-3)


def test_synth_airloads_does_not_overwrite_the_case_files_unless_asked(tmp_path, capsys):
    case = copied_flight(tmp_path)
    before = (case.parent / "airloads.csv").read_bytes()
    code, err = run_cli(["synth-airloads", case], capsys)
    assert code == 2 and "--overwrite" in err
    assert (case.parent / "airloads.csv").read_bytes() == before


def test_version(capsys):
    code, _ = run_cli(["--version"], capsys)
    assert code == 0


# --- README truth ---------------------------------------------------------------------------------

def test_readme_synopsis_and_options_match_the_parsers():
    readme = (ROOT / "README.md").read_text()
    block = readme.split("## Command line", 1)[1].split("```")[1].strip().splitlines()
    assert block == ["rotor-exudyn --version"] + synopsis_lines()
    table = readme.split("## Command line", 1)[1].split("## ", 1)[0]
    for line in synopsis_lines():
        command = line.split()[1] if line.split()[1] != "swashplate" else " ".join(line.split()[1:3])
        for token in line.split()[2:]:
            flag = token.strip("[]")
            if flag.startswith("--"):
                assert f"| `{command}` | `{flag}` |" in table, (command, flag)


# --- outputs whole or not at all -------------------------------------------------------------------

def test_two_identical_runs_write_identical_folders_and_a_rerun_replaces_the_folder(tmp_path, capsys):
    first, second = tmp_path / "a", tmp_path / "b"
    second.mkdir()
    (second / "stale.csv").write_text("from an earlier run")
    for out in (first, second):
        assert run_cli(["run", "--out", out, "--max-revolutions", "2"], capsys)[0] == 4
    assert not (second / "stale.csv").exists()
    names = sorted(p.name for p in first.iterdir())
    assert names == sorted(p.name for p in second.iterdir())
    for name in names:
        if name != "run_info.json":   # wall times and locations, by design
            assert (first / name).read_bytes() == (second / name).read_bytes(), name


def test_ctrl_c_writes_the_last_complete_revolution_marked_partial(tmp_path, capsys, monkeypatch):
    import numpy as np

    from rotor_exudyn import run as run_module

    class Interrupt:
        """What Ctrl-C does: a KeyboardInterrupt in the middle of revolution 2."""

        def at_points(self, r_m, qc_offset_m):
            def loads(psi):
                if psi > 2.0 * np.pi + 1.0:
                    raise KeyboardInterrupt
                return np.zeros((3, len(r_m)))
            return loads

    monkeypatch.setattr(run_module, "flight_airloads", lambda flight: Interrupt())
    out = tmp_path / "out"
    code, err = run_cli(["run", "--out", out, "--max-revolutions", "4"], capsys)
    assert code == 130 and "interrupted in revolution 2" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"].startswith("PARTIAL") and summary["revolutions"] == 1


def test_a_killed_run_leaves_no_folder_that_looks_complete(tmp_path):
    out = tmp_path / "out"
    command = [sys.executable, "-c", "from rotor_exudyn.cli import main; raise SystemExit(main())",
               "run", "--out", str(out), "--max-revolutions", "6"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True, text=True)
    # Kill it in the middle of the march: after its first revolution (a progress line), well before the end.
    first_line = process.stdout.readline() if process.stdout else ""
    assert "revolution   1" in first_line, first_line
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    assert process.returncode == -signal.SIGKILL
    assert not out.exists() or (out / "summary.json").exists() and (out / "run_info.json").exists()
    # What it leaves is a hidden staging folder, never a folder that looks like results.
    assert [p.name for p in tmp_path.iterdir() if not p.name.startswith(".out.incomplete-")] == []


def test_a_formulation_that_cannot_model_the_files_is_an_input_error(tmp_path, capsys):
    """Hinge damping ratios on a hingeless blade: exit 2 with the file named, for every formulation."""
    blade = tmp_path / "blade.toml"
    text = (ROOT / "data" / "uh60a" / "blade.toml").read_text()
    blade.write_text(text.replace('root = "articulated"', 'root = "hingeless"').replace(
        'properties = "blade_properties.csv"', f'properties = "{ROOT / "data" / "uh60a" / "blade_properties.csv"}"'))
    for formulation in ("multibody", "fem"):
        code, err = run_cli(["run", "--blade", blade, "--formulation", formulation, "--out", tmp_path / formulation], capsys)
        assert code == 2
        assert "hingeless root" in err and "blade.toml" in err


@pytest.mark.parametrize("args, message", [
    (["run", "--swashplate-mass-kg", "50"], "--swashplate-mass-kg needs --swashplate"),
    (["run", "--swashplate", "--swashplate-mass-kg", "-1"], "must be a finite number >= 0"),
    (["run", "--swashplate", "--formulation", "fem"], "couples the multibody rotor"),
])
def test_swashplate_options_that_cannot_work_are_input_errors(tmp_path, capsys, args, message):
    code, err = run_cli(args + ["--out", tmp_path / "o"], capsys)
    assert code == 2 and message in err


@pytest.mark.parametrize("args, message", [
    (["--formulation", "fem"], "not --formulation fem"),
    (["--formulation", "modal"], "not --formulation modal"),
])
def test_newton_picard_on_what_it_cannot_correct_is_a_usage_error(tmp_path, capsys, args, message):
    code, err = run_cli(["run", "--periodic", "newton-picard", *args, "--out", tmp_path / "o"], capsys)
    assert code == 2 and message in err and not (tmp_path / "o").exists()


def test_newton_picard_on_a_blade_the_modal_fem_cannot_model_is_an_input_error(tmp_path, capsys):
    """With the hinge inboard of the first table station the FEM cannot model the blade (it puts
    the hinges at the beam root), so there is no map to correct the multibody blade with: exit 2
    naming the blade file, nothing written."""
    blade = copied_blade(tmp_path, hinge_offset_m="0.35")
    code, err = run_cli(["run", "--blade", blade, "--periodic", "newton-picard", "--out", tmp_path / "o"], capsys)
    assert code == 2 and "newton-picard" in err and "blade.toml" in err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("key, value", [("control_stiffness_Nm_per_rad", "0.0"), ("pitch_horn_arm_m", "0.0")])
def test_a_multibody_flight_without_a_pitch_link_is_an_input_error(tmp_path, capsys, key, value):
    """The multibody blade is trimmed through its pitch link; without one: exit 2 naming the file."""
    blade = copied_blade(tmp_path, **{key: value})
    code, err = run_cli(["run", "--blade", blade, "--periodic", "march", "--out", tmp_path / "o"], capsys)
    assert code == 2 and "pitch link" in err and "blade.toml" in err
    assert not (tmp_path / "o").exists()


def test_the_default_periodic_method_marches_a_blade_the_modal_fem_cannot_model_and_says_so(tmp_path, capsys):
    """``--periodic auto`` (the default) would correct a single multibody blade; where the modal FEM
    has no map of it (it puts the hinges at the first station of the table, the multibody blade
    need not), the run marches instead and the summary names the march."""
    blade = copied_blade(tmp_path, hinge_offset_m="0.35")
    code = main(["run", "--blade", str(blade), "--max-revolutions", "1", "--out", str(tmp_path / "o")])
    out = capsys.readouterr().out
    assert code == 4 and "marching instead" in out and "newton-picard corrects the blade" in out
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["periodic_method"] == "march"


@pytest.mark.parametrize("formulation, method", [("multibody", "newton-picard"), ("fem", "march"), ("modal", "march")])
def test_the_default_periodic_method_corrects_only_the_multibody_rotor(formulation, method):
    from rotor_exudyn.cli.run import periodic_method

    assert periodic_method("auto", formulation) == method
    assert periodic_method("march", formulation) == "march"


@pytest.mark.parametrize("formulation, recorded", [("multibody", True), ("fem", False)])
def test_the_threads_and_processes_asked_for_are_recorded_for_exudyn_only(tmp_path, capsys, formulation, recorded):
    """``--threads`` and ``--processes`` are the multibody solver's: its summary records them, the
    FEM's has no such keys."""
    code, _ = run_cli(["run", "--formulation", formulation, "--periodic", "march", "--threads", "2", "--processes", "3",
                       "--max-revolutions", "1", "--out", tmp_path / "o"], capsys)
    assert code == 4
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert (summary.get("threads"), summary.get("processes")) == ((2, 3) if recorded else (None, None))


def test_a_rotor_case_whose_pitch_links_differ_from_the_swashplate_files_is_an_input_error(tmp_path, capsys):
    """The pitch links are stated once, in the rotor case the swashplate file names; a run with
    another rotor case must agree with it or stop before any work."""
    import shutil

    shutil.copy(UH60A / "blade_properties.csv", tmp_path / "blade_properties.csv")
    text = (UH60A / "blade.toml").read_text().replace("pitch_link_length_m = 0.45", "pitch_link_length_m = 0.50")
    (tmp_path / "blade.toml").write_text(text)
    code, err = run_cli(["run", "--blade", tmp_path / "blade.toml", "--swashplate", "--out", tmp_path / "o"], capsys)
    assert code == 2 and "state the pitch links once" in err and "swashplate.toml" in err
    assert not (tmp_path / "o").exists()
