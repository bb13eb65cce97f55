"""The loads the wrench topics carry under dynamic boundaries (DBC): the momentum the water exchanges with
a body's particles through the pair terms (Measurements.loads), read on a tank of water left to settle.
At t = 0 the boundary particles' densities have not yet taken up the load, so unlike tests/test_measure.py
these run the solver first (1 s at dx = 5 cm) and average over its second half."""
import numpy as np
import pytest

from sph_ros.core.particles import PISTON, STRUCTURE
from sph_ros.core.solver import Solver
from sph_ros.measure import Measurements
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup

RHO, G = 1000.0, 9.81
H = 0.5  # water depth
DX = 0.05
T_END, T_MEAN = 1.0, 0.5  # run 1 s, average from 0.5 s
WALL = {"name": "wall", "min": [1.0, 0.0], "max": [1.1, 0.7], "reference_point": [1.0, 0.0]}
BOX = {"name": "box", "min": [0.4, 0.0], "max": [0.6, 0.1], "reference_point": [0.5, 0.0]}
PISTON_AT_REST = {"name": "piston", "x": 0.0, "script": {"kind": "none"}, "limits": {"stroke": 0.1}}


def settled(profile):
    """(scene, solver, measurements, [records over the averaging window]) of water at rest against a wall,
    over a box and behind a piston that does not move."""
    scene = load_scene({
        "name": "settled", "dimensions": 2, "resolution": {"dx": DX}, "physics": {"profile": profile},
        "time": {"t_end": T_END}, "tank": {"min": [-0.3, 0.0], "max": [1.1, 0.7], "walls": ["bottom"]},
        "fluid": [{"min": [-0.3, 0.0], "max": [1.0, H]}], "structures": [WALL, BOX], "wavemakers": [PISTON_AT_REST],
        "output": {"mcap": False, "rerun": False}})
    solver = Solver(build_setup(scene))
    m = Measurements(scene, solver, profiles=False)
    records = []
    while solver.t < T_END:
        solver.step()
        if solver.t >= T_MEAN and solver.steps % 10 == 0:
            records.append((m.sample(), m.pair_loads(np.arange(solver.n_fluid, solver.n_active)).sum(axis=0)))
    return scene, solver, m, records


@pytest.fixture(scope="module", params=["seed", "modern"])
def tank(request):
    return settled(request.param)


def test_the_boundary_carries_the_water_s_weight(tank):
    # Newton's third law and equilibrium: the pair terms between fluid particles cancel, so the force the
    # water puts on every boundary particle together is its weight less the rate of its own momentum. At
    # rest that rate averages to M dv/dt over the window, with the centre of mass's velocity within the
    # still-water criterion (1 % of sqrt(g H), tests/test_stability.py): |dv| <= 2 % sqrt(g H) over 0.5 s,
    # under 1 % of g.
    scene, s, m, records = tank
    weight = s.p.mass[:s.n_fluid].sum() * G
    total = np.mean([f for _, f in records], axis=0)
    assert total[-1] == pytest.approx(-weight, rel=0.01)
    assert abs(total[0]) < 0.01 * weight  # the piston, the wall and the tank's left end balance


def test_the_topic_s_loads_are_hydrostatic_once_settled(tank):
    # F_x = rho0 g H^2 / 2 on the wall, -rho0 g H^2 / 2 on the piston, F_z = -rho0 g (H - 0.1) 0.2 on the
    # box. Each body's particles carry what the water within a kernel of them pushes on: at a wall's or the
    # piston's foot a share of the corner goes to the bed's particles beside it, at most the corner's
    # pressure rho0 g H over the kernel's reach 2 h, i.e. 4 h / H of rho0 g H^2 / 2; the box's top, whose
    # corners are its own, reads the pressure within a kernel of its face, within rho0 g h over its 0.2 m
    # (the bound of the face-pressure estimate, tests/test_measure.py). Measured: 4.5-4.8 % low on the wall
    # and 2.8-3.6 % on the piston, the box within 0.5 % (docs/validation.md).
    scene, s, m, records = tank
    h = m.h
    wall = np.mean([r["structures"]["wall"][0][0] for r, _ in records])
    box = np.mean([r["structures"]["box"][0][2] for r, _ in records])
    piston = np.mean([r["wavemakers"]["piston"][2] for r, _ in records])
    thrust = 0.5 * RHO * G * H ** 2
    assert abs(wall / thrust - 1.0) < 4 * h / H
    assert abs(piston / -thrust - 1.0) < 4 * h / H
    assert abs(box + RHO * G * (H - 0.1) * 0.2) < RHO * G * h * 0.2


def test_the_topic_s_load_is_the_sum_of_the_pair_forces(tank):
    # Under DBC the wrench is the resultant of Measurements.pair_loads over every particle of the body
    # (all its layers), its moment taken about the structure's reference point; the one-sided fluid average
    # rides beside it as the records' second estimate.
    scene, s, m, _ = tank
    rec = m.sample()
    na = s.n_active
    rows = np.flatnonzero((s.p.kind[:na] == STRUCTURE) & (s.p.body[:na] == 0))
    f = m.pair_loads(rows)
    force, moment = rec["structures"]["wall"]
    np.testing.assert_allclose(force[[0, 2]], f.sum(axis=0), rtol=1e-12, atol=1e-9)
    arm = s.p.pos[rows] - np.array([1.0, 0.0])
    np.testing.assert_allclose(moment[1], np.sum(arm[:, 1] * f[:, 0] - arm[:, 0] * f[:, 1]), rtol=1e-9, atol=1e-9)
    assert set(rec["structures_fluid_side"]) == {"wall", "box"}
    rows = np.flatnonzero((s.p.kind[:na] == PISTON) & (s.p.body[:na] == 0))
    assert rec["wavemakers"]["piston"][2] == pytest.approx(m.pair_loads(rows)[:, 0].sum(), rel=1e-12)
