"""The seed's cases ship as scenes that load, build and step at their own (the seed's) resolution, and
measure what their descriptions promise."""
from pathlib import Path

import numpy as np
import pytest

from sph_ros.core.solver import Solver
from sph_ros.measure import Measurements, still_level
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup

SEED = sorted(Path("config/seed").glob("*.yaml"))
VALIDATION = sorted(Path("sph_ros/validation/scenes").glob("*.yaml"))


def test_every_seed_case_is_shipped():
    names = {p.stem for p in SEED}
    assert {"green_water_deck_2d", "green_water_no_deck_2d", "large_wave_deck_2d", "yeh_petroff_dry_3d",
            "yeh_petroff_wet_3d", "protection_alone_3d", "protection_dike_3d", "protection_columns_3d"} <= names


@pytest.mark.parametrize("path", SEED + VALIDATION, ids=lambda p: p.stem)
def test_scene_builds_steps_and_measures(path):
    scene = load_scene(path)
    solver = Solver(build_setup(scene))
    meas = Measurements(scene, solver)
    for _ in range(3):
        solver.step()
    rec = meas.sample()
    assert solver.density_error() < 0.05
    for name, (_, _, eta) in rec["gauges"].items():
        assert abs(eta) < 2 * scene["resolution"]["dx"], name  # still water at t ~ 0
    for name, (force, moment) in rec["structures"].items():
        assert np.all(np.isfinite(force)) and np.all(np.isfinite(moment)), name


def test_green_water_deck_matches_the_seed_set_up():
    s = load_scene("config/seed/green_water_deck_2d.yaml")
    deck = s["structures"][0]
    assert s["tank"]["max"][0] - s["tank"]["min"][0] == pytest.approx(17.3)
    # The seed's 0.65 m of water is not a whole number of 3.5 cm rows: the lattice holds 19 (0.665 m),
    # and the deck's underside must stand the seed's 5.25 cm above the water the lattice actually holds.
    dx = s["resolution"]["dx"]
    still = still_level(s, s["measurements"]["gauges"][0])
    assert s["tank"]["max"][1] == pytest.approx(1.08) and abs(still - 0.65) <= dx / 2
    assert still == pytest.approx(s["fluid"][0]["max"][1])  # whole rows: the block's top is the water's
    assert deck["max"][0] - deck["min"][0] == pytest.approx(0.61)
    assert deck["max"][1] - deck["min"][1] == pytest.approx(0.0115)
    assert deck["min"][1] - still == pytest.approx(0.0525)
    assert deck["min"][0] - s["wavemakers"][0]["x"] == pytest.approx(8.0)
    assert deck["density_relaxation"]
    r, p = s["resolution"], s["physics"]
    assert r["dx"] == 0.035 and r["h_over_dx"] * r["dx"] == pytest.approx(0.0455)
    assert r["boundary_h_over_dx"] * r["boundary_dx"] == pytest.approx(0.009, abs=1e-4)
    assert p["alpha"] == 0.05 and p["xsph_eps"] == 0.5 and s["time"]["dt"] == 4e-4
    gauges = [g["x"] for g in s["measurements"]["gauges"]]
    assert gauges == pytest.approx(np.arange(4.5, 11.51, 0.5))
    segs = s["wavemakers"][0]["script"]["segments"]
    assert [(g["period"], g["cycles"]) for g in segs] == [(1.0, 2), (1.5, 2.5)]
    assert segs[1]["stroke"] > segs[0]["stroke"]


def test_yeh_petroff_matches_the_experiment():
    s = load_scene("config/seed/yeh_petroff_dry_3d.yaml")
    col = s["structures"][0]
    water = s["fluid"][0]
    assert np.subtract(water["max"], water["min"]) == pytest.approx([0.4, 0.61, 0.3])
    assert col["min"][0] - water["max"][0] == pytest.approx(0.5) and col["min"][1] == pytest.approx(0.24)
    assert np.subtract(col["max"], col["min"])[:2] == pytest.approx([0.12, 0.12])
    assert col["dx"] == 0.01125 and col["hollow"]
    assert s["resolution"]["dx"] * s["resolution"]["h_over_dx"] == pytest.approx(0.0331, abs=1e-4)
    wet = load_scene("config/seed/yeh_petroff_wet_3d.yaml")
    assert len(wet["fluid"]) == 2 and wet["fluid"][1]["max"][2] <= 0.0225 + 1e-12
