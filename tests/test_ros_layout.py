"""The colcon (ament_python) layout that `ros2 run sph_ros solver` and `ros2 launch sph_ros
solver.launch.py` need, built the way colcon builds it; the launch file and the piston's URDF; only
`sph-ros` on PATH for pip."""
import ast
import importlib.metadata
import os
import xml.etree.ElementTree as ET
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_setup_install_gives_the_colcon_layout(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(".git", ".venv", "runs", "build", "install", "log",
                                                             "*.egg-info", "__pycache__", ".pytest_cache"))
    prefix = tmp_path / "install"
    subprocess.run([sys.executable, "setup.py", "-q", "install", "--prefix", str(prefix),
                    "--single-version-externally-managed", "--record", str(tmp_path / "record.txt")],
                   cwd=src, check=True, capture_output=True, timeout=300)
    for script in ("solver", "controller", "sph-ros"):
        assert os.access(prefix / "lib" / "sph_ros" / script, os.X_OK), script
    assert (prefix / "share" / "sph_ros" / "package.xml").is_file()
    assert (prefix / "share" / "ament_index" / "resource_index" / "packages" / "sph_ros").is_file()
    assert (prefix / "share" / "sph_ros" / "config" / "wave_flume_deck_2d.yaml").is_file()
    assert (prefix / "share" / "sph_ros" / "config" / "solver_params.yaml").is_file()
    assert (prefix / "share" / "sph_ros" / "launch" / "solver.launch.py").is_file()
    assert (prefix / "share" / "sph_ros" / "urdf" / "piston.urdf").is_file()
    site = next(prefix.glob("lib/python3*/site-packages"))
    assert (site / "sph_ros" / "data" / "fastdds_profile.xml").is_file()
    assert (site / "sph_ros" / "node" / "solver_node.py").is_file()
    assert not (prefix / "bin" / "solver").exists() and not (prefix / "bin" / "controller").exists()
    # `ros2 run sph_ros solver --help` runs this script (#!/usr/bin/env python3) with the install on the path
    r = subprocess.run([sys.executable, str(prefix / "lib" / "sph_ros" / "solver"), "--help"], capture_output=True,
                       text=True, env={**os.environ, "PYTHONPATH": str(site), "AMENT_PREFIX_PATH": str(prefix)},
                       cwd=tmp_path, timeout=120)  # as colcon's setup.sh sets them
    assert r.returncode == 0 and "--ros-args" in r.stdout and "--managed" in r.stdout, r.stderr


def test_pip_puts_only_sph_ros_on_path():
    scripts = [e.name for e in importlib.metadata.distribution("sph_ros").entry_points if e.group == "console_scripts"]
    assert scripts == ["sph-ros"]


def _calls(tree, name):
    return [n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", None) == name]


def _keyword(call, name):
    return next((k.value for k in call.keywords if k.arg == name), None)


def test_launch_file_names_existing_executables_and_parameters():
    """launch_ros is not on PyPI: the file is compiled and its nodes checked against the package."""
    from sph_ros.node import controller, settings

    source = (ROOT / "launch" / "solver.launch.py").read_text()
    tree = ast.parse(source)
    compile(tree, "solver.launch.py", "exec")
    known = {"solver": set(settings.PARAMETERS), "controller": set(controller.PARAMETERS)}
    nodes = _calls(tree, "Node") + _calls(tree, "LifecycleNode")
    ours = [n for n in nodes if isinstance(_keyword(n, "package"), ast.Name)]  # package=PACKAGE
    assert len(ours) == 3
    for node in ours:
        executable = _keyword(node, "executable").value
        assert (ROOT / "scripts" / executable).is_file(), executable
        for d in ast.walk(_keyword(node, "parameters")):
            if isinstance(d, ast.Dict):
                assert {k.value for k in d.keys} <= known[executable], executable
        if _keyword(node, "arguments") is not None:
            assert [a.value for a in _keyword(node, "arguments").elts] == ["--managed"]
    assert "PACKAGE = \"sph_ros\"" in source and "solver_params.yaml" in source
    assert (ROOT / "config" / "solver_params.yaml").is_file() and (ROOT / "urdf" / "piston.urdf").is_file()


def test_piston_urdf_is_the_default_scenes_piston():
    from sph_ros import paths
    from sph_ros.io import topics as tp
    from sph_ros.scene import load_scene

    scene = load_scene(paths.default_scene())
    (wm,) = scene["wavemakers"]
    robot = ET.parse(ROOT / "urdf" / "piston.urdf").getroot()
    (joint,) = robot.findall("joint")
    assert joint.get("name") == wm["name"] and joint.get("type") == "prismatic"  # as in joint_states
    assert joint.find("parent").get("link") == "sph_world"
    assert [float(v) for v in joint.find("origin").get("xyz").split()] == [wm["x"], 0.0, 0.0]
    assert joint.find("axis").get("xyz") == "1 0 0"
    limit = joint.find("limit")
    assert float(limit.get("upper")) == -float(limit.get("lower")) == wm["limits"]["stroke"]
    assert float(limit.get("velocity")) == wm["limits"]["velocity"]
    assert tp.BY_KEY["joint_states"].pattern == "sph/wavemaker/joint_states"  # the launch file's remapping
