"""The thread tuner of live runs (sph_ros/threads.py): it keeps the faster thread count, follows a change
in which one is faster, and switching counts mid-run changes no result."""
import numba
import numpy as np
import pytest

from sph_ros.core.solver import Solver
from sph_ros.paths import config_dir
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup
from sph_ros.threads import ThreadTuner

pytestmark = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs a pool of 2 threads")


def _drive(tuner, seconds_of, steps):
    for _ in range(steps):
        tuner.after_step(seconds_of[numba.get_num_threads()])


def test_the_faster_count_is_kept_and_a_change_is_followed():
    before = numba.get_num_threads()
    try:
        tuner = ThreadTuner(every=3600.0, trial_steps=5, choices=(1, 2))
        _drive(tuner, {1: 2e-3, 2: 1e-3}, 30)  # an idle machine: two threads are faster
        assert tuner.current == 2 and tuner.trials == 1
        tuner.next_trial = 0.0  # as if `every` seconds had passed
        _drive(tuner, {1: 2e-3, 2: 4e-2}, 30)  # another process takes a core: two threads collapse
        assert tuner.current == 1 and tuner.trials == 2
        s = tuner.summary()
        assert s["in_use"] == 1 and s["steps_by_threads"]["1"] > 0 and s["steps_by_threads"]["2"] > 0
    finally:
        numba.set_num_threads(before)


def test_switching_threads_changes_no_result():
    scene = load_scene(config_dir() / "dam_break_2d.yaml", ["resolution.dx=0.02", "physics.profile=modern"])
    runs = []
    before = numba.get_num_threads()
    try:
        for switching in (False, True):
            numba.set_num_threads(2)
            s = Solver(build_setup(scene))
            for k in range(60):
                if switching:
                    numba.set_num_threads(1 + k % 2)
                s.step()
            order = np.argsort(s.p.pid[:s.n_active])
            runs.append((s.p.pos[:s.n_active][order].copy(), s.p.rho[:s.n_active][order].copy(), s.t))
    finally:
        numba.set_num_threads(before)
    (x0, r0, t0), (x1, r1, t1) = runs
    assert t0 == t1 and np.array_equal(x0, x1) and np.array_equal(r0, r1)
