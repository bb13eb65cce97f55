"""The three integrators (time.integrator, core/stepping.py) against physics with known answers, each on
the modern scheme's options (Wendland C2, delta-SPH Fourtakas 0.1, no XSPH):

- still water for 10 s: at rest (speeds < 2 % of sqrt(g H), the still-water test's acceptance figure)
  with the pressure of the fluid at mid-depth at rho0 g H / 2 (5 %);
- a sloshing tank (a column collapsing in a closed box): the total energy kinetic + potential +
  internal (Tait, eq. 14) never rises (nothing in the scheme is a source; viscosity and impacts only
  dissipate) by more than 1 % of the potential energy released (the energy read at one step carries
  the integrator's O(dt^2) oscillation, largest for Verlet's leapfrog), and the volume sum m/rho
  stays within 1 % (Mach 0.1: c0 = 10 sqrt(g H), so density varies by about 1 %);
- the dam-break front against Koshizuka & Oka (1996), with the tolerances of test_physics_dam_break;
- the observed order in dt on a smooth problem (the first 0.04 s of a dam break with no artificial
  viscosity, fixed dt, against the same integrator at dt/32): 2 for the predictor-corrector, the
  symplectic scheme and Verlet's leapfrog; 1 for Verlet with its first-order step every 40 steps,
  whose local error O(dt^2) comes back every 40 dt.
"""
import math

import numpy as np
import pytest

from sph_ros.core.solver import Solver
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup
from sph_ros.validation import references

from conftest import CONFIG

INTEGRATORS = ["predictor_corrector", "verlet", "symplectic"]
MODERN = ["physics.profile=modern"]
G = 9.81


def _solver(scene, overrides):
    return Solver(build_setup(load_scene(scene, list(overrides))))


@pytest.mark.slow
@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_still_water_stays_at_rest_for_ten_seconds(integrator):
    s = _solver(CONFIG / "still_water_2d.yaml", MODERN + [f"time.integrator={integrator}", "resolution.dx=0.025"])
    H = 0.5
    vmax = 0.0
    while s.t < 10.0:
        s.step()
        if s.steps % 100 == 0:
            vmax = max(vmax, float(np.sqrt((s.fluid()[1] ** 2).sum(axis=1)).max()))
    assert vmax < 0.02 * math.sqrt(G * H)
    pos = s.fluid()[0]
    mid = np.abs(pos[:, 1] - 0.5 * H) < 0.05  # the fluid's own pressure, away from the boundary particles
    assert s.pressures()[:s.n_fluid][mid].mean() == pytest.approx(1000.0 * G * 0.5 * H, rel=0.05)


SLOSH = {"name": "slosh", "dimensions": 2, "resolution": {"dx": 0.015}, "time": {"t_end": 2.0},
         "tank": {"min": [0, 0], "max": [0.6, 0.4]}, "fluid": [{"min": [0, 0], "max": [0.3, 0.2]}]}


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_sloshing_tank_energy_never_rises_and_volume_holds(integrator):
    s = _solver(SLOSH, MODERN + [f"time.integrator={integrator}"])

    def total():
        k, p = s.energy()
        return k + p + s.elastic_energy()

    e0, pe0 = total(), s.energy()[1]
    vol0 = float((s.p.mass[:s.n_fluid] / s.p.rho[:s.n_fluid]).sum())
    rise, pe_min, vol_dev = 0.0, pe0, 0.0
    while s.t < 1.5:
        s.step()
        if s.steps % 20 == 0:
            rise = max(rise, total() - e0)
            pe_min = min(pe_min, s.energy()[1])
            vol = float((s.p.mass[:s.n_fluid] / s.p.rho[:s.n_fluid]).sum())
            vol_dev = max(vol_dev, abs(vol / vol0 - 1.0))
    released = pe0 - pe_min
    assert released > 0.25 * pe0  # the column collapsed (spread over the whole floor it would release half)
    assert rise < 1e-2 * released
    assert vol_dev < 0.01


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_dam_break_front_against_koshizuka_oka(integrator):
    L = 0.146
    scale = math.sqrt(2 * G / L)
    s = _solver(CONFIG / "dam_break_2d.yaml", MODERN + [f"time.integrator={integrator}"])
    track = []
    while s.t * scale < 4.2:
        s.step()
        pos = s.fluid()[0]
        track.append((s.t * scale, pos[pos[:, 1] < 0.3 * L, 0].max() / L))
    track = np.array(track)
    T, Z = references.dam_break_fronts()["koshizuka_oka_1996"]
    sel = (T > 0.5) & (T < 3.9)
    rel = (np.interp(T[sel], track[:, 0], track[:, 1]) - Z[sel]) / Z[sel]
    assert len(rel) >= 6
    assert abs(rel.mean()) < 0.15 and np.abs(rel).max() < 0.20


ORDER_DAM = {"name": "order", "dimensions": 2, "resolution": {"dx": 0.02}, "time": {"t_end": 1.0},
             "tank": {"min": [0, 0], "max": [1.2, 0.5]}, "fluid": [{"min": [0, 0], "max": [0.4, 0.3]}]}


def _state_at(integrator, dt, extra, t_end=0.04):
    s = _solver(ORDER_DAM, MODERN + [f"time.integrator={integrator}", f"time.dt={dt!r}", "physics.alpha=0"] + extra)
    for _ in range(int(round(t_end / dt))):
        s.step()
    o = np.argsort(s.p.pid[:s.n_fluid])
    return s.p.pos[:s.n_fluid][o], s.p.vel[:s.n_fluid][o]


@pytest.mark.slow
@pytest.mark.parametrize("integrator,extra,order", [
    ("predictor_corrector", [], 2.0), ("symplectic", [], 2.0),
    ("verlet", ["time.verlet_steps=10000"], 2.0),  # the leapfrog alone
    ("verlet", [], 1.0)])  # with its first-order step every 40 steps
def test_observed_order_in_dt(integrator, extra, order):
    dt0 = 2e-4  # a third of the acoustic limit 0.4 h / c0 = 6e-4 s at this dx
    ref_x, ref_v = _state_at(integrator, dt0 / 32, extra)
    errs = []
    for k in (1, 2, 4):
        x, v = _state_at(integrator, dt0 / k, extra)
        errs.append((np.abs(x - ref_x).max(), np.abs(v - ref_v).max()))
    e = np.array(errs)
    observed = np.log2(e[:-1] / e[1:])  # per halving of dt, positions and velocities
    if order == 2.0:
        assert observed.min() > 1.8, observed
    else:
        assert observed[:, 0].mean() > 0.9, observed  # positions: at least first order
