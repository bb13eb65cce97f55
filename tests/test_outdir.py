"""The output folder: one run at a time (a lock), a folder that holds a run refused unless --overwrite
(which leaves no old file beside the new ones), a file or an unwritable place refused as bad input
before anything runs, and the default folder always a sanitised child of runs/."""
import json
import os
import subprocess

import pytest
import yaml

from sph_ros import exit_codes
from sph_ros.cli import main as cli_main
from sph_ros.outdir import LOCK, OutputError, OutputFolder, default_out, folder_name
from sph_ros.run import run
from tests.test_bad_input import BASE


def _scene(tmp_path, **changes):
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump({**BASE, **changes}))
    return path


def _run(*args):
    return cli_main(["run", *map(str, args), "--quiet", "--t-end", "0.005"])


def test_a_folder_in_use_is_refused(tmp_path, capsys):
    out = tmp_path / "run"
    held = OutputFolder(out).claim()  # another run holds it (flock: per open file, so this process too)
    try:
        assert _run(_scene(tmp_path), "--out", out) == exit_codes.BAD_INPUT
        err = capsys.readouterr().err
        assert f"output folder {out} is in use by another run (pid {os.getpid()})" in err
        assert sorted(p.name for p in out.iterdir()) == [LOCK]  # nothing written beside the lock
    finally:
        held.release()
    assert not (out / LOCK).exists()
    assert _run(_scene(tmp_path), "--out", out) == exit_codes.STABLE
    assert not (out / LOCK).exists()  # released at the end of the run


def test_a_folder_that_holds_a_run_is_refused_unless_overwrite(tmp_path, capsys):
    out = tmp_path / "run"
    scene = _scene(tmp_path)
    assert _run(scene, "--out", out, "--set", "output.mcap=true") == exit_codes.STABLE
    first = json.loads((out / "summary.json").read_text())
    assert (out / "log").is_dir()
    (out / "notes.txt").write_text("mine")  # not a run's file: kept whatever happens
    assert _run(scene, "--out", out) == exit_codes.BAD_INPUT
    assert "already holds a run (log, measurements.csv, summary.json); pass --overwrite" in capsys.readouterr().err
    assert json.loads((out / "summary.json").read_text()) == first  # untouched
    assert _run(scene, "--out", out, "--overwrite") == exit_codes.STABLE  # this time without the MCAP log
    assert not (out / "log").exists()  # no old log beside the new summary
    assert (out / "notes.txt").read_text() == "mine"
    assert sorted(p.name for p in out.iterdir()) == ["measurements.csv", "notes.txt", "summary.json"]


def test_out_is_a_file(tmp_path, capsys):
    out = tmp_path / "file"
    out.write_text("x")
    assert _run(_scene(tmp_path), "--out", out) == exit_codes.BAD_INPUT
    assert f"output folder {out} is a file, not a folder" in capsys.readouterr().err
    assert out.read_text() == "x"


def test_out_in_a_read_only_place(tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    mounted = os.geteuid() == 0 and subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=1m", "tmpfs", str(ro)],
                                                   capture_output=True).returncode == 0
    if not mounted:
        if os.geteuid() == 0:
            pytest.skip("root without mount: file modes do not stop root")
        ro.chmod(0o500)
    try:
        assert _run(_scene(tmp_path), "--out", ro / "run") == exit_codes.BAD_INPUT
        err = capsys.readouterr().err
        assert f"cannot create the output folder {ro / 'run'}" in err and "Traceback" not in err
        if mounted:  # an existing folder there: the lock file cannot be written
            subprocess.run(["mount", "-o", "remount,rw", str(ro)], check=True)
            (ro / "run").mkdir()
            subprocess.run(["mount", "-o", "remount,ro", str(ro)], check=True)
            assert _run(_scene(tmp_path), "--out", ro / "run") == exit_codes.BAD_INPUT
            assert f"cannot write in the output folder {ro / 'run'}" in capsys.readouterr().err
    finally:
        if mounted:
            subprocess.run(["umount", str(ro)], check=True)
        else:
            ro.chmod(0o700)


@pytest.mark.parametrize("name, folder", [
    ("../../escape", "escape"), ("/etc/passwd", "etc_passwd"), ("a b/c", "a_b_c"), ("..", "scene"),
    (".hidden", "hidden"), ("d\u00e9j\u00e0 vu", "d_j_vu"), ("x" * 100, "x" * 64), ("", "scene"),
])
def test_default_folder_is_a_sanitised_child_of_runs(name, folder):
    assert folder_name(name) == folder
    path = default_out(name)
    assert path.parent.name == "runs" and path.name == folder


def test_run_without_out_writes_under_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    summary = run(_scene(tmp_path, name="../../../etc/x y"), t_end=0.005, progress=False)
    assert summary["verdict"] == "stable"
    assert (tmp_path / "runs" / "etc_x_y" / "summary.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs", "scene.yaml"]


def test_simulation_replaces_a_previous_run_by_default(tmp_path):
    """The Python API used by the node and the validation (Simulation) overwrites, and leaves nothing old."""
    from sph_ros.scene import load_scene
    from sph_ros.simulation import Simulation

    out = tmp_path / "run"
    sim = Simulation(load_scene(dict(BASE), ["output.mcap=true"]), out)
    sim.close()
    assert (out / "log").exists()
    sim = Simulation(load_scene(dict(BASE)), out)
    with pytest.raises(OutputError, match="in use by another run"):
        Simulation(load_scene(dict(BASE)), out)
    sim.close()
    assert not (out / "log").exists() and (out / "summary.json").exists()
    with pytest.raises(OutputError, match="already holds a run"):
        Simulation(load_scene(dict(BASE)), out, overwrite=False)


def test_overwrite_removes_only_a_run_s_files(tmp_path):
    out = tmp_path / "run"
    (out / "log").mkdir(parents=True)
    (out / "log" / "server.log").write_text("another program's log")
    OutputFolder(out, overwrite=True).claim().release()  # not a run's log/: kept, and not a reason to refuse
    OutputFolder(out).claim().release()
    assert (out / "log" / "server.log").exists()
