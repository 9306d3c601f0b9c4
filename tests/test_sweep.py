"""Sweeps: the same runs on a local process pool and on a real Dask cluster, resume after a kill,
failures recorded, and bad sweep files refused up front."""
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from rotor_exudyn.cli import main
from rotor_exudyn.inputs import CaseError
from rotor_exudyn.run import FORMULATIONS
from rotor_exudyn.sweep import Executor, load_sweep, run_sweep

ROOT = Path(__file__).resolve().parent.parent
UH60A = ROOT / "data" / "uh60a"
# Two revolutions per run keep a sweep to seconds: the runs are not converged (exit code 4), which
# is all these tests need; the physics of a run is tested elsewhere.
SMALL = f"""name = "small damping sweep"
blade = "{UH60A / 'blade.toml'}"
flight = "{UH60A / 'c8534' / 'case.toml'}"
max_revolutions = 2

[axes]
"damping.flap_ratio" = [0.02, 0.04]
"""


def sweep_file(tmp_path: Path, text: str = SMALL) -> Path:
    path = tmp_path / "sweep.toml"
    path.write_text(text)
    return path


def without_timing(rows):
    return [{k: v for k, v in row.items() if k != "wall_s"} for row in rows]


def test_a_dask_cluster_gives_the_same_manifest_as_the_process_pool(tmp_path):
    from distributed import LocalCluster

    sweep = load_sweep(sweep_file(tmp_path), FORMULATIONS)
    local = run_sweep(sweep, tmp_path / "pool", Executor(workers=2))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        distributed = run_sweep(sweep, tmp_path / "dask", Executor(scheduler=cluster.scheduler_address))
    assert [row["status"] for row in local.rows] == ["not converged", "not converged"]
    assert without_timing(distributed.rows) == without_timing(local.rows)
    manifest = json.loads((tmp_path / "dask" / "manifest.json").read_text())
    assert [run["param:damping.flap_ratio"] for run in manifest["runs"]] == [0.02, 0.04]
    assert (tmp_path / "dask" / "summary_root_flap_1rev_deg_vs_damping_flap_ratio.png").is_file()
    for run in ("run0", "run1"):
        assert (tmp_path / "dask" / "runs" / run / "summary.json").is_file()


def test_a_killed_sweep_resumes_where_it_stopped(tmp_path):
    path, out = sweep_file(tmp_path), tmp_path / "out"
    command = [sys.executable, "-c", "from rotor_exudyn.cli import main; raise SystemExit(main())",
               "sweep", str(path), "--out", str(out), "--workers", "1"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        process.wait(timeout=0.1)
    except subprocess.TimeoutExpired:
        pass
    while process.poll() is None and not (out / "runs" / "run0").is_dir():
        try:
            process.wait(timeout=0.2)
        except subprocess.TimeoutExpired:
            pass
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    assert (out / "runs" / "run0" / "record.json").is_file() and not (out / "runs" / "run1").exists()
    first = (out / "runs" / "run0" / "record.json").stat().st_mtime_ns
    assert main(["sweep", str(path), "--out", str(out), "--workers", "1", "--resume"]) == 4
    assert (out / "runs" / "run0" / "record.json").stat().st_mtime_ns == first   # kept, not re-run
    rows = json.loads((out / "manifest.json").read_text())["runs"]
    assert [row["run"] for row in rows] == ["run0", "run1"] and all(row["status"] == "not converged" for row in rows)
    # Without --resume the folder of an earlier sweep is refused, not mixed.
    assert main(["sweep", str(path), "--out", str(out), "--workers", "1"]) == 2


def test_a_failing_run_is_recorded_and_the_sweep_goes_on(tmp_path, monkeypatch, capsys):
    from rotor_exudyn import run as run_module

    real = run_module.run_flight

    def flaky(blade, flight, *args, **kwargs):
        if "flap_ratio = 0.04" in Path(flight).read_text():
            raise RuntimeError("simulated solver crash")
        return real(blade, flight, *args, **kwargs)

    monkeypatch.setattr(run_module, "run_flight", flaky)
    out = tmp_path / "out"
    assert main(["sweep", str(sweep_file(tmp_path)), "--out", str(out), "--workers", "1"]) == 3
    rows = json.loads((out / "manifest.json").read_text())["runs"]
    assert rows[0]["status"] == "not converged"
    assert rows[1]["status"] == "failed" and "simulated solver crash" in rows[1]["error"]
    assert (out / "runs" / "run1" / "error.txt").is_file()
    assert "run1 failed: RuntimeError: simulated solver crash" in capsys.readouterr().err


@pytest.mark.parametrize("change, message", [
    (('"damping.flap_ratio" = [0.02, 0.04]', '"damping.flap_ratio" = [0.02, 4.0]'),
     ["[axes]", "run1 (damping.flap_ratio = 4.0)", "damping.flap_ratio", "fraction of critical"]),
    (('"damping.flap_ratio"', '"damping.flap_damping"'), ["run0", "damping.flap_damping", "did you mean"]),
    (('"damping.flap_ratio"', '"rotor.radius_m"'), ["axes.rotor.radius_m", "flight_case.rotor.KEY"]),
    (("max_revolutions = 2", "max_revolutions = 2\nmax_revolution = 3"), ["sweep.max_revolution", "did you mean"]),
    (("max_revolutions = 2", 'max_revolutions = 2\ncombine = "zip"\n[axes.x]'), ["axes.x", "non-empty array"]),
    (("[axes]", '[axes]\n"controls.theta_0_deg" = [10.0]\n'), None),
    (("max_revolutions = 2", 'max_revolutions = 2\nperiodic = "shooting"'), ["sweep.periodic", "march, newton-picard"]),
    (("max_revolutions = 2", 'max_revolutions = 2\nperiodic = "newton-picard"\nformulation = "fem"'),
     ["sweep.periodic", "corrects the multibody formulation, not fem"]),
])
def test_bad_sweep_files_are_refused_up_front_naming_the_axis_and_value(tmp_path, capsys, change, message):
    text = SMALL.replace(*change)
    if message is None:   # zip of unequal lengths
        text = text.replace("max_revolutions = 2", 'max_revolutions = 2\ncombine = "zip"')
        message = ["combine = \"zip\" needs axes of equal length"]
    out = tmp_path / "out"
    code = main(["sweep", str(sweep_file(tmp_path, text)), "--out", str(out), "--workers", "1"])
    err = capsys.readouterr().err
    assert code == 2 and all(fragment in err for fragment in message), err
    assert not (out / "runs").exists() or not any((out / "runs").iterdir())


def test_a_flight_file_axis_and_zip_pair_the_values(tmp_path):
    text = SMALL.replace('"damping.flap_ratio" = [0.02, 0.04]',
                         f'flight_case = ["{UH60A / "c8534" / "case.toml"}", "{UH60A / "c9017" / "case.toml"}"]\n'
                         '"damping.flap_ratio" = [0.04, 0.05]').replace("max_revolutions = 2", 'max_revolutions = 2\ncombine = "zip"')
    runs = load_sweep(sweep_file(tmp_path, text), FORMULATIONS).runs()
    assert [(Path(r["flight_case"]).parent.name, r["damping.flap_ratio"]) for r in runs] == [("c8534", 0.04), ("c9017", 0.05)]
    with pytest.raises(CaseError, match="axes.flight_case: every entry must name an existing flight-case file"):
        load_sweep(sweep_file(tmp_path, text.replace("c9017", "c0000")), FORMULATIONS)


def test_a_newton_picard_sweep_runs_each_case_with_the_corrections(tmp_path):
    """``periodic = "newton-picard"`` reaches every run: its summary names the method and the modal
    FEM's multipliers (two revolutions: settling only, not converged)."""
    text = SMALL.replace("max_revolutions = 2", 'max_revolutions = 2\nperiodic = "newton-picard"')
    out = tmp_path / "out"
    assert main(["sweep", str(sweep_file(tmp_path, text)), "--out", str(out), "--workers", "1"]) == 4
    for run in ("run0", "run1"):
        summary = json.loads((out / "runs" / run / "summary.json").read_text())
        assert summary["periodic_method"] == "newton-picard" and len(summary["newton_picard_multipliers"]) > 0
        assert summary["newton_picard_map"] == "modal FEM"    # the blade's own comes from the sixth revolution
