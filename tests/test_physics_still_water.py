"""A tank at rest stays at rest (hydrostatic start, seed eq. 17; dynamic boundaries).

Tolerances are the issue's acceptance figures, from the analytical state u = 0, p = rho0 g (H - z).
"""
import math

import numpy as np
import pytest

from sph_ros.core.particles import WALL
from sph_ros.scene import load_scene
from sph_ros.simulation import Simulation

from conftest import CONFIG

G, H, RHO0 = 9.81, 0.5, 1000.0


@pytest.fixture(scope="module")
def still_run(tmp_path_factory):
    scene = load_scene(CONFIG / "still_water_2d.yaml", ["output.mcap=false", "output.rerun=false"])
    sim = Simulation(scene, tmp_path_factory.mktemp("still"))
    vmax = 0.0
    while sim.t < 2.0:
        sim.step()
        if sim.solver.steps % 50 == 0:
            _, vel, _ = sim.solver.fluid()
            vmax = max(vmax, float(np.sqrt((vel ** 2).sum(axis=1)).max()))
    sim.close()
    return sim, vmax


def test_spurious_speeds_below_two_percent_of_shallow_water_speed(still_run):
    _, vmax = still_run
    assert vmax < 0.02 * math.sqrt(G * H)


def test_bottom_pressure_is_hydrostatic(still_run):
    sim, _ = still_run
    s = sim.solver
    na = s.n_active
    p = s.p
    bottom = (p.kind[:na] == WALL) & (p.area[:na] > 0) & (p.normal[:na, 1] > 0.9)
    bottom &= (p.pos[:na, 0] > 0.1) & (p.pos[:na, 0] < 0.9)  # away from the corners
    assert s.pressures()[bottom].mean() == pytest.approx(RHO0 * G * H, rel=0.05)


def test_pressure_probe_and_surface_gauge(still_run):
    sim, _ = still_run
    rec = sim.records[-1]
    z = 0.052
    assert rec["pressure_probes"]["near_bed"] == pytest.approx(RHO0 * G * (H - z), rel=0.05)
    # the surface stays put: within one particle spacing (dx = 0.02 m) of the still level
    assert abs(rec["gauges"]["centre"][2]) < 0.02
