"""The per-step guards: a fluid particle past a boundary face is found and counted once (and stops
the run when guards.max_penetrations says so); fluid leaving the domain is removed and counted."""
import numpy as np
import pytest

from sph_ros.core.particles import FLUID
from sph_ros.core.solver import BlowUp, Solver
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup

SCENE = {
    "name": "guards", "dimensions": 2, "resolution": {"dx": 0.02}, "time": {"t_end": 0.1},
    "tank": {"min": [0.0, 0.0], "max": [1.0, 0.5]},
    "fluid": [{"min": [0.0, 0.0], "max": [1.0, 0.2]}],
    "structures": [{"name": "block", "min": [0.4, 0.0], "max": [0.6, 0.1]}],
    "output": {"mcap": False, "rerun": False},
}


def _solver(overrides=(), place=None):
    """Solver of SCENE with fluid particle 0 moved to `place` (a point), at rest."""
    setup = build_setup(load_scene(SCENE, list(overrides)))
    p = setup.particles
    if place is not None:
        i = int(np.nonzero(p.kind == FLUID)[0][0])
        p.pos[i] = p.pos0[i] = place
        pid = int(p.pid[i])  # before the solver, which takes over the particles and reorders them
        return Solver(setup), pid
    return Solver(setup), None


@pytest.mark.parametrize("point, solid", [([0.5, 0.05], "structure block"), ([0.5, -0.03], "tank wall bottom"),
                                          ([1.025, 0.1], "tank wall right")])
def test_particle_inside_a_solid_is_counted_once(point, solid):
    s, pid = _solver(place=point)
    s.step()
    assert s.penetrations == 1
    assert s.first_penetration[2] == pid and s.first_penetration[3] == solid
    s.step()
    assert s.penetrations == 1  # the same particle is not counted again


def test_water_at_rest_is_not_counted():
    """Water laid dx/2 off every face, including over the block's convex corners, is never past a face."""
    s, _ = _solver()
    for _ in range(20):
        s.step()
    assert s.penetrations == 0


def test_stop_after_max_penetrations():
    s, pid = _solver(["guards.max_penetrations=0"], place=[0.5, 0.05])
    with pytest.raises(BlowUp) as err:
        s.step()
    assert err.value.criterion == "boundary penetration" and err.value.particle == pid
    assert "structure block" in str(err.value) and "step 1" in str(err.value)


def test_leaving_the_domain_is_removed_and_counted():
    """With walls: [bottom] the water spills off both ends of the floor and falls out of the domain."""
    s, _ = _solver(["tank.walls=[bottom]"])
    n0 = s.n_fluid
    while s.t < 0.6:
        s.step()
    assert s.removed > 0 and s.n_fluid == n0 - s.removed
    assert np.all(s.p.kind[:s.n_fluid] == FLUID)
    pos = s.p.pos[:s.n_fluid]
    assert np.all((pos >= s.setup.domain_lo) & (pos <= s.setup.domain_hi))
