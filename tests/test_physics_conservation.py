"""Symmetry and momentum: a symmetric setup stays symmetric; an isolated blob in free fall gains
exactly M g t of momentum (pair forces are antisymmetric, so internal forces cancel: Newton's third
law holds to round-off in the SPH momentum equation, seed eq. 10)."""
import numpy as np
import pytest

from sph_ros.core.solver import Solver
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup

G = 9.81


def _solver(doc):
    return Solver(build_setup(load_scene(doc)))


def test_free_falling_blob_conserves_momentum():
    s = _solver({
        "name": "blob", "dimensions": 2, "resolution": {"dx": 0.01}, "physics": {"reference_depth": 0.1},
        "time": {"t_end": 1.0}, "tank": {"min": [0, 0], "max": [1, 1], "walls": []},
        "fluid": [{"min": [0.4, 0.6], "max": [0.6, 0.8]}]})
    m = s.p.mass[:s.n_fluid]
    total = m.sum()
    while s.t < 0.08:
        s.step()
        _, vel, _ = s.fluid()
        px, pz = (m[:, None] * vel).sum(axis=0)
        assert abs(px) < 1e-9 * total * G * s.t
        assert pz == pytest.approx(-total * G * s.t, rel=1e-9)


def test_symmetric_collapse_stays_symmetric():
    """A column in the middle of a tank spreads both ways: the picture mirrors about x = 0.5."""
    s = _solver({
        "name": "sym", "dimensions": 2, "resolution": {"dx": 0.01}, "physics": {"alpha": 0.05},
        "time": {"t_end": 1.0}, "tank": {"min": [0, 0], "max": [1, 0.4]},
        "fluid": [{"min": [0.4, 0.0], "max": [0.6, 0.2]}]})
    while s.t < 0.15:
        s.step()
    pos, vel, _ = s.fluid()
    left, right = pos[pos[:, 0] < 0.5], pos[pos[:, 0] > 0.5]
    assert len(left) == len(right)
    mirrored = np.sort(np.round((1.0 - right[:, 0]) * 1e6) + 1j * np.round(right[:, 1] * 1e6))
    own = np.sort(np.round(left[:, 0] * 1e6) + 1j * np.round(left[:, 1] * 1e6))
    assert np.abs(mirrored - own).max() < 1e-6 * 1e6  # to 1 micrometre
    assert abs((s.p.mass[:s.n_fluid] * vel[:, 0]).sum()) < 1e-9
    assert pos[:, 0].max() - 0.5 == pytest.approx(0.5 - pos[:, 0].min(), abs=1e-6)
