"""`sph-ros sweep`: a tiny grid of 2D dam breaks onto a block, run on a Dask cluster bound to loopback,
with one run that fails; the table, the plot, and a second pass that skips what is complete."""
import csv
import json

import pytest
import yaml

from sph_ros import sweep

SCENE = {
    "name": "tiny_block", "dimensions": 2,
    "resolution": {"dx": 0.04, "h_over_dx": 1.3},
    "physics": {"alpha": 0.05},
    "time": {"t_end": 0.4, "cfl": 0.2},
    "tank": {"min": [0.0, 0.0], "max": [1.0, 0.5], "walls": ["bottom", "left", "right"]},
    "fluid": [{"min": [0.0, 0.0], "max": [0.3, 0.3]}],
    "structures": [{"name": "block", "min": [0.4, 0.0], "max": [0.5, 0.16], "reference_point": [0.45, 0.0]}],
    "output": {"sample_every": 0.01, "particles_every": 0.1, "rerun": False},
}


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    (d / "tiny.yaml").write_text(yaml.safe_dump(SCENE))
    spec = {
        "name": "tiny", "params": {"dx": 0.04}, "profiles": {"fine": {"dx": 0.02}},
        "set": ["resolution.dx={dx}"],
        "measure": {"structure": "block", "moment_axis": "y", "smooth": 0.02},
        "blocks": [
            {"scene": "tiny.yaml", "params": {"kind": "ok"}, "axes": {"height": [0.2, 0.3]},
             "set": ["fluid[0].max[1]={height}"]},
            {"scene": "tiny.yaml", "params": {"kind": "bad"}, "set": ["resolution.dx={-dx}"]},
        ],
    }
    (d / "tiny_sweep.yaml").write_text(yaml.safe_dump(spec))
    return d / "tiny_sweep.yaml"


@pytest.fixture(scope="module")
def cluster():
    c = sweep.local_cluster(workers=2, threads=1)
    yield c
    c.close()


def test_the_local_cluster_listens_on_loopback_only(cluster):
    assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    workers = cluster.scheduler_info["workers"]
    assert len(workers) == 2 and all(addr.startswith("tcp://127.0.0.1:") for addr in workers)


def test_a_sweep_runs_reports_failures_and_skips_what_is_complete(sweep_file, cluster, tmp_path):
    out = tmp_path / "out"
    lines = []
    rows, plots = sweep.run_sweep(sweep_file, out, scheduler=cluster.scheduler_address, log=lines.append)
    by_run = {r["run"]: r for r in rows}
    assert set(by_run) == {"kind=ok_height=0.2", "kind=ok_height=0.3", "kind=bad"}
    bad = by_run["kind=bad"]
    assert bad["status"] == "failed" and "resolution.dx" in bad["reason"]
    for rid in ("kind=ok_height=0.2", "kind=ok_height=0.3"):
        r = by_run[rid]
        assert r["status"] == "stable"
        assert (out / rid / "run.log").is_file() and (out / rid / "summary.json").is_file()
        assert r["peak_force_N"] > 0  # the surge pushes the block downstream (+x)
    with open(out / sweep.TABLE) as f:
        table = list(csv.DictReader(f))
    assert [t["run"] for t in table] == [r["run"] for r in rows] and table[2]["status"] == "failed"
    assert plots == ["sweep_height.png"] and (out / "sweep_height.png").stat().st_size > 0

    stamp = {rid: (out / rid / "summary.json").stat().st_mtime_ns for rid in by_run if rid != "kind=bad"}
    lines.clear()
    rows2, _ = sweep.run_sweep(sweep_file, out, scheduler=cluster.scheduler_address, log=lines.append)
    assert "kind=ok_height=0.2: complete, skipped" in lines and "kind=ok_height=0.3: complete, skipped" in lines
    assert any(line.startswith("kind=bad: failed") for line in lines)  # a failed run is tried again
    for rid, t in stamp.items():
        assert (out / rid / "summary.json").stat().st_mtime_ns == t
    assert [r["peak_force_N"] for r in rows2[:2]] == [r["peak_force_N"] for r in rows[:2]]


def test_a_profile_replaces_the_params(sweep_file):
    _, runs = sweep.load_sweep(sweep_file, profile="fine")
    assert runs[0]["overrides"][0] == "resolution.dx=0.02"
    with pytest.raises(sweep.SweepError, match="profiles"):
        sweep.load_sweep(sweep_file, profile="nope")


@pytest.mark.parametrize("expr", ["__import__('os').getcwd()", "dx ** 2", "open"])
def test_override_templates_only_do_arithmetic(expr):
    with pytest.raises(sweep.SweepError):
        sweep.fill("resolution.dx={" + expr + "}", {"dx": 0.04})
    assert sweep.fill("structures[1].max[0]={0.9 - d}", {"d": 0.2}) == "structures[1].max[0]=0.7"


def test_bad_sweep_files_name_the_field(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(json.dumps({"blocks": [{"scene": "missing.yaml"}]}))
    with pytest.raises(sweep.SweepError, match=r"blocks\[0\]\.scene"):
        sweep.load_sweep(p)
    p.write_text(json.dumps({"blocks": [], "colour": 1}))
    with pytest.raises(sweep.SweepError, match="blocks"):
        sweep.load_sweep(p)


def test_the_shipped_sweeps_expand_to_valid_scenes():
    from sph_ros.scene import load_scene

    for name, n, profiles in (("fig20_protection", 7, (None, "seed")), ("fig21_unprotected", 6, (None, "seed")),
                              ("fig9_jet_height", 4, (None, "fine"))):
        for profile in profiles:
            _, runs = sweep.load_sweep(f"config/sweeps/{name}.yaml", profile)
            assert len(runs) == n
            for r in runs:
                load_scene(r["scene"], r["overrides"])  # raises SceneError if a variant is invalid


def test_the_jet_is_the_highest_surface_behind_the_deck_above_its_top(tmp_path):
    # jet height = max over time and the leeward gauges of (eta + still level) - the deck's top.
    from sph_ros.scene import load_scene

    _, runs = sweep.load_sweep("config/sweeps/fig9_jet_height.yaml")
    r = runs[0]
    scene = load_scene(r["scene"], r["overrides"])
    top = scene["structures"][0]["max"][1]
    still = 0.4  # 16 whole rows of 2.5 cm
    lee = ["lee_310", "behind_deck"]
    eta = {"lee_310": [0.0, 0.12, 0.05], "behind_deck": [0.01, 0.08, 0.15]}
    with open(tmp_path / "measurements.csv", "w") as f:
        f.write("t," + ",".join(f"gauge.{g}.eta" for g in lee) + "\n")
        for k, t in enumerate((1.0, 1.5, 2.0)):
            f.write(f"{t}," + ",".join(str(eta[g][k]) for g in lee) + "\n")
    height, t, x = sweep.jet_height(tmp_path, scene, "deck", lee)
    assert height == pytest.approx(0.15 + still - top) and t == 2.0 and x == 3.3
    with pytest.raises(KeyError, match="measure.jet.gauges: 'deck_mid' at x = 2.5 is not behind 'deck'"):
        sweep.jet_height(tmp_path, scene, "deck", ["deck_mid"])


def test_a_bad_jet_measure_names_the_field(tmp_path):
    p = tmp_path / "s.yaml"
    for measure, field in (({"jet": {"structure": "deck", "gauges": []}}, "measure.jet.gauges"),
                           ({"jet": "deck"}, "measure.jet"), ({"peak": 1}, "measure: unknown field")):
        p.write_text(json.dumps({"measure": measure, "blocks": [{"scene": "x.yaml"}]}))
        with pytest.raises(sweep.SweepError, match=field):
            sweep.load_sweep(p)
