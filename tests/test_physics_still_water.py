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


@pytest.mark.parametrize("mass,spread", [("hydrostatic", 1e-6), ("uniform", None)])
def test_hydrostatic_masses_make_the_lattice_and_the_start_densities_agree(mass, spread):
    # physics.mass: with hydrostatic masses m_i = rho_i V_i, the kernel sum sum_j m_j W_ij of the interior
    # water over its start density rho_i is one number at every depth (the lattice's sum V W); with uniform
    # masses rho0 V it falls with depth as rho0 / rho_i, by g H / c0^2 over the column (seed eq. 17 to
    # first order: 1 % at c0 = 10 sqrt(g H)).
    from sph_ros.core.solver import Solver
    from sph_ros.scene.geometry import build_setup

    scene = load_scene(CONFIG / "still_water_2d.yaml", [f"physics.mass={mass}"])
    s = Solver(build_setup(scene))
    p, nl, nf = s.p, s.nl, s.n_fluid
    num, den = np.zeros(p.n), np.zeros(p.n)
    s.pairs.kernel_sums(nf, s.n_active, nl.seg_lo, nl.seg_hi, nl.bins, p.pos, p.rho, p.mass, p.h, nl.ptr, nl.split,
                        nl.cnt, nl.nbr, num, den)
    x, z = p.pos[:nf, 0], p.pos[:nf, 1]
    reach = 2.0 * s.kernel.support * p.h[0]
    inner = (x > reach) & (x < 1.0 - reach) & (z > reach) & (z < H - reach)  # the tank is 1 m wide
    ratio = num[:nf][inner] / p.rho[:nf][inner]
    assert inner.sum() > 50
    depth = H - z[inner]
    slope = np.polyfit(depth, ratio, 1)[0] * H  # relative change of the ratio over the column's depth
    c0 = s.setup.c0
    if spread is not None:
        assert np.ptp(ratio) / ratio.mean() < spread
    else:
        assert slope / ratio.mean() == pytest.approx(-G * H / c0 ** 2, rel=0.2)
