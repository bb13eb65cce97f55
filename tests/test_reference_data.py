"""The experimental series ship inside the package: a wheel built from the tree carries every reference
file, and the installed (non-editable) package finds them with nothing beside it."""
import os
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest

from sph_ros.validation import references

from conftest import ROOT


def test_every_reference_file_is_read_with_its_header(monkeypatch):
    monkeypatch.delenv("SPH_ROS_REFERENCE_DIR", raising=False)
    for name in references.FILES:
        text = (references.reference_dir() / name).read_text(encoding="utf-8")
        header = [ln for ln in text.splitlines() if ln.startswith("#")]
        joined = " ".join(header)
        for word in ("Source:", "Digitization:", "Time origin:", "Units:"):
            assert word in joined, f"{name}: header lacks {word!r}"
        assert len(references.read_csv(name)) >= 2
    fronts = references.dam_break_fronts()
    assert set(fronts) == {"koshizuka_oka_1996", "martin_moyce_1952_a1.125in", "martin_moyce_1952_a2.25in"}


def test_override_folder_must_exist(monkeypatch, tmp_path):
    monkeypatch.setenv("SPH_ROS_REFERENCE_DIR", str(tmp_path / "missing"))
    with pytest.raises(FileNotFoundError, match="SPH_ROS_REFERENCE_DIR"):
        references.reference_dir()


@pytest.mark.slow
def test_installed_wheel_finds_every_reference_file(tmp_path):
    # a copy of the tree, so the build leaves nothing in the checkout and reads nothing stale from it
    src = tmp_path / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(".venv", ".git", "runs", "build", "*.egg-info",
                                                             "__pycache__", ".pytest_cache", ".hypothesis"))
    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
                    "-w", str(wheels), str(src)], check=True, cwd=tmp_path)
    (wheel,) = wheels.glob("sph_ros-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for name in references.FILES:
        assert f"sph_ros/validation/data/{name}" in names
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-index",
                    "--target", str(target), str(wheel)], check=True, cwd=tmp_path)
    # -I: no cwd, no PYTHONPATH; the installed copy goes first, ahead of the editable checkout
    probe = (f"import sys, pathlib; sys.path.insert(0, {str(target)!r}); "
             "import sph_ros.validation.references as r; "
             f"assert pathlib.Path(r.__file__).is_relative_to({str(target)!r}), r.__file__; "
             "print(sum(len(r.read_csv(n)) > 0 for n in r.FILES))")
    env = {k: v for k, v in os.environ.items() if k != "SPH_ROS_REFERENCE_DIR"}
    out = subprocess.run([sys.executable, "-I", "-c", probe], check=True, cwd=tmp_path, env=env,
                         capture_output=True, text=True)
    assert out.stdout.strip() == str(len(references.FILES))


@pytest.mark.parametrize("masses", ["uniform", "hydrostatic"])
def test_the_tait_column_is_in_equilibrium_and_holds_its_mass(masses):
    # The weakly compressible reference of the hydrostatic case: dP/dz = -rho(P) g with rho from the Tait
    # equation, the mass of the column its start's, and at an incompressible speed of sound rho0 g (H - z).
    rho0, g, H, gamma = 1000.0, 9.81, 0.5, 7.0
    col = references.TaitColumn(rho0, g, H, 10 * np.sqrt(g * H), gamma, masses)
    z = np.linspace(0.0, col.height, 20001)
    p = col.pressure(z)
    rho = rho0 * (1.0 + p / col.B) ** (1.0 / gamma)  # eq. 14 inverted
    assert np.trapezoid(rho, z) == pytest.approx(col.M, rel=1e-8)
    assert np.gradient(p, z)[1:-1] == pytest.approx(-rho[1:-1] * g, rel=1e-6)
    assert np.trapezoid(p, z) == pytest.approx(col.wall_force(), rel=1e-8)
    assert p[0] == pytest.approx(g * col.M, rel=1e-12)  # the bed carries the column's weight
    if masses == "uniform":
        assert col.M == rho0 * H
    stiff = references.TaitColumn(rho0, g, H, 1e4, gamma, masses)  # Mach ~ 2e-4: incompressible
    assert stiff.wall_force() == pytest.approx(0.5 * rho0 * g * H * H, rel=1e-6)
    assert stiff.pressure(0.1) == pytest.approx(rho0 * g * (H - 0.1), rel=1e-6)
