"""Reset restores the initial state exactly, whichever fields Solver keeps for it (positions come from
pos0 where they equal it, all-zero velocities are not copied), and a run after a reset repeats the first."""
import numpy as np
import pytest

from sph_ros.core.solver import Solver
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup


def _state(s):
    o = np.argsort(s.p.pid, kind="stable")
    return {f: getattr(s.p, f)[o].copy() for f in s.p.FIELDS}


@pytest.mark.parametrize("moving", [False, True])
def test_reset_restores_the_initial_state_and_repeats_the_run(moving):
    setup = build_setup(load_scene("config/dam_break_2d.yaml", ["resolution.dx=0.04"]))
    if moving:  # a start with velocities (kept) and positions off pos0 (kept)
        setup.particles.vel[:] = 0.01 * np.arange(setup.particles.n)[:, None] % 0.3
        fl = setup.particles.kind == 0
        setup.particles.pos[fl] += 1e-4
    s = Solver(setup)
    first = _state(s)
    for _ in range(30):
        s.step()
    ran = _state(s)
    assert not np.array_equal(ran["pos"], first["pos"])
    s.reset()
    again = _state(s)
    for f in s.p.FIELDS:
        assert np.array_equal(again[f], first[f]), f
    assert s.t == 0.0 and s.steps == 0
    for _ in range(30):
        s.step()
    for f, a in _state(s).items():
        assert np.array_equal(a, ran[f]), f
