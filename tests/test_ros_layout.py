"""The colcon (ament_python) layout that `ros2 run sph_ros solver` needs, built the way colcon builds it."""
import os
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
    site = next(prefix.glob("lib/python3*/site-packages"))
    assert (site / "sph_ros" / "data" / "fastdds_profile.xml").is_file()
    assert (site / "sph_ros" / "node" / "solver_node.py").is_file()
    # `ros2 run sph_ros solver --help` runs this script with the install on the Python path
    r = subprocess.run([str(prefix / "lib" / "sph_ros" / "solver"), "--help"], capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(site)}, cwd=tmp_path, timeout=120)
    assert r.returncode == 0 and "--ros-args" in r.stdout, r.stderr
