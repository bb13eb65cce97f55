"""Every shipped scene validates and runs headless; a scene builds only what it declares."""
import json
import sys

import pytest

from sph_ros.cli import main as cli_main
from sph_ros.io.topics import SceneTopics
from sph_ros.scene import SceneError, load_scene

from conftest import CONFIG

SCENES = sorted(p for p in CONFIG.rglob("*.yaml") if "name:" in p.read_text() and "dimensions:" in p.read_text())


@pytest.mark.parametrize("path", SCENES, ids=lambda p: str(p.relative_to(CONFIG)))
def test_shipped_scene_validates(path):
    scene = load_scene(path)
    assert scene["name"]


@pytest.mark.parametrize("name", ["dam_break_2d", "dam_break_3d", "still_water_2d", "wave_flume_deck_2d"])
def test_headless_run_writes_summary(name, tmp_path):
    out = tmp_path / name
    code = cli_main(["run", str(CONFIG / f"{name}.yaml"), "--out", str(out), "--t-end", "0.02", "--quiet"])
    summary = json.loads((out / "summary.json").read_text())
    assert code == 0 and summary["verdict"] == "stable"
    assert summary["particles"]["fluid"] > 0 and summary["steps"] > 0
    assert summary["sim_time_s"] == pytest.approx(0.02, abs=summary["last_dt_s"])
    assert (out / "log" / "metadata.yaml").exists() and (out / "recording.rrd").exists()


def test_scene_declares_what_is_built():
    """No wavemaker: no command topic, no joint states; no structure: no wrench; 2D: no 3D kernels."""
    dam = load_scene(CONFIG / "dam_break_2d.yaml")
    topics = [t for t, _, _ in SceneTopics(dam).published()]
    assert SceneTopics(dam).subscribed() == []
    assert not any("wrench" in t or "wavemaker" in t for t in topics)
    flume = SceneTopics(load_scene(CONFIG / "wave_flume_deck_2d.yaml"))
    assert [t for t, _, _ in flume.subscribed()] == ["/sph/wavemaker/piston/command"]
    assert "/sph/structures/deck/wrench" in [t for t, _, _ in flume.published()]


def test_2d_run_never_imports_3d_kernels(tmp_path):
    import subprocess
    code = ("import sys; from sph_ros.run import run; "
            f"run('{CONFIG / 'dam_break_2d.yaml'}', '{tmp_path}', ['output.mcap=false', 'output.rerun=false'], 0.002,"
            " progress=False); print('sph_ros.core.pairs3d' in sys.modules, 'sph_ros.core.pairs2d' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.split()[-2:] == ["False", "True"]


def test_override_goes_through_validation():
    with pytest.raises(SceneError, match=r"physics\.alpha.*out of range"):
        load_scene(CONFIG / "dam_break_2d.yaml", ["physics.alpha=-1"])
    scene = load_scene(CONFIG / "dam_break_2d.yaml", ["physics.alpha=0.02", "fluid[0].max=[0.1, 0.2]"])
    assert scene["physics"]["alpha"] == 0.02 and scene["fluid"][0]["max"] == [0.1, 0.2]


def test_bad_scene_writes_nothing(tmp_path):
    out = tmp_path / "never"
    code = cli_main(["run", str(CONFIG / "dam_break_2d.yaml"), "--out", str(out), "--set", "resolution.dx=0"])
    assert code == 2 and not out.exists()
