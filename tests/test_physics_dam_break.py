"""2D dam break on a dry bed: the surge front against Koshizuka & Oka (1996) and Martin & Moyce (1952).

Tolerance: the two experiments disagree with each other by up to ~12% at equal T (KO's front lags
MM's; MM's two column sizes differ by ~5-10%), and both lag an ideal dam break because the gate is
lifted in finite time and the bed has friction: SPH, MPS and VOF solutions of this case published
since (Koshizuka & Oka 1996 Fig. 6; Colagrossi & Landrini 2003; Crespo et al. 2007) run 5-15% ahead
of the data. We require a mean relative difference within 15% and every point within 20%, and
the front never faster than Ritter's inviscid solution x_front = 2 sqrt(g H) t.
"""
import math

import numpy as np
import pytest

from sph_ros.core.solver import Solver
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup
from sph_ros.validation import references

from conftest import CONFIG

L, G = 0.146, 9.81
T_SCALE = math.sqrt(2 * G / L)  # T = t sqrt(2 g / L)
T_WALL = 4.2  # the front meets the far wall (0.8 m = 5.5 L) soon after


@pytest.fixture(scope="module")
def front():
    s = Solver(build_setup(load_scene(CONFIG / "dam_break_2d.yaml")))
    out = []
    while s.t * T_SCALE < T_WALL:
        s.step()
        pos, _, _ = s.fluid()
        out.append((s.t * T_SCALE, pos[pos[:, 1] < 0.3 * L, 0].max() / L))
    return np.array(out)


def _compare(front, T, Z):
    sel = (T > 0.5) & (T < T_WALL - 0.3)
    sph = np.interp(T[sel], front[:, 0], front[:, 1])
    return (sph - Z[sel]) / Z[sel]


def test_front_against_koshizuka_oka(front):
    T, Z = references.dam_break_fronts()["koshizuka_oka_1996"]
    rel = _compare(front, T, Z)
    assert len(rel) >= 6
    assert abs(rel.mean()) < 0.15 and np.abs(rel).max() < 0.20


@pytest.mark.parametrize("series", ["a1.125in", "a2.25in"])
def test_front_against_martin_moyce(front, series):
    T, Z = references.dam_break_fronts()[f"martin_moyce_1952_{series}"]
    rel = _compare(front, T, Z)
    assert len(rel) >= 5
    assert abs(rel.mean()) < 0.15 and np.abs(rel).max() < 0.20


def test_front_slower_than_ritter(front):
    # Ritter: x = L + 2 sqrt(g 2L) t, i.e. Z = 1 + 2 T in these units
    assert np.all(front[:, 1] <= 1.0 + 2.0 * front[:, 0] + 0.05)
