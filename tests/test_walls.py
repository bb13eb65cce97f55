"""The tank's walls (scene/geometry.py, scene/faces.py): rows at the water's own spacing whatever the
tank's size, staggered (the seed's SPHysics layout) or one lattice with the water (`boundary.layout:
lattice`, the modern profile's), and water that starts at rest beside them."""
import numpy as np
import pytest

from sph_ros.core.particles import FLUID, WALL
from sph_ros.core.solver import Solver
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup

DX = 0.02
TANK = {"name": "walls", "dimensions": 2, "resolution": {"dx": DX}, "time": {"t_end": 1.0},
        "tank": {"min": [0.0, 0.0], "max": [0.6, 0.35]},  # 17.5 spacings tall: not a whole number of rows
        "fluid": [{"min": [0.0, 0.0], "max": [0.6, 0.2]}], "output": {"mcap": False, "rerun": False}}


def _setup(layout, profile="modern"):
    return build_setup(load_scene(TANK, [f"physics.profile={profile}", f"boundary.layout={layout}"]))


@pytest.mark.parametrize("layout", ["staggered", "lattice"])
def test_wall_rows_have_the_water_spacing(layout):
    # A wall with more particles per length than the water is denser than it and pushes it off; rows at
    # pitch ds from the wall's start keep the boundary's number density the water's. Under `lattice` the
    # side wall's rows sit at the heights of the water's rows: the water's lattice continued.
    p = _setup(layout).particles
    wall = (p.kind == WALL) & (p.pos[:, 0] < 0) & (p.pos[:, 1] > 0)
    fluid_z = np.unique(np.round(p.pos[p.kind == FLUID, 1], 9))
    for depth in (0.5 * DX, 1.5 * DX):
        z = np.sort(p.pos[wall & np.isclose(p.pos[:, 0], -depth), 1])
        np.testing.assert_allclose(np.diff(z), DX, rtol=1e-9)
        if layout == "lattice":
            np.testing.assert_allclose(z[:len(fluid_z)], fluid_z, atol=1e-12)


@pytest.mark.parametrize("layout, profile", [("staggered", "seed"), ("lattice", "modern")])
def test_water_beside_the_walls_starts_at_rest(layout, profile):
    # Hydrostatic start (seed eq. 17): at rest the net acceleration is zero. The even lattice's set-up error
    # is vertical and a few % of g (docs/validation.md); the column beside a side wall (above the corner)
    # must not be pushed off it on average by more than 3 % of g (walls cut to the tank's height pushed it
    # at 11 % of g). One lattice has no hole at the corners either (staggered rows leave one, and the
    # water there is pulled in at ~0.3 g): no particle anywhere beyond 0.2 g.
    s = Solver(_setup(layout, profile))
    s.step()
    na = s.n_active
    fluid = s.p.kind[:na] == FLUID
    x, z = s.p.pos[:na, 0], s.p.pos[:na, 1]
    a = s.p.vel[:na] / s.t
    for beside, away in ((x < DX), 1.0), ((x > 0.6 - DX), -1.0):
        push = away * a[fluid & beside & (z > DX), 0].mean()
        assert abs(push) < 0.03 * 9.81
    if layout == "lattice":
        assert np.linalg.norm(a[fluid], axis=1).max() < 0.2 * 9.81


@pytest.mark.parametrize("dim", [2, 3])
def test_corner_blocks_face_the_corner(dim):
    # The floor's extension fills the blocks under the side walls' feet. Their particles' nearest water is
    # across the corner (2D) or the edge (3D): mDBC must mirror their ghost nodes x + 2 d n through it
    # (their nearest point of the tank's box), not through the floor's plane into the side wall.
    doc = TANK if dim == 2 else {**TANK, "dimensions": 3, "tank": {"min": [0, 0, 0], "max": [0.3, 0.2, 0.3]},
                                  "fluid": [{"min": [0, 0, 0], "max": [0.3, 0.2, 0.1]}]}
    p = build_setup(load_scene(doc, ["physics.profile=modern"])).particles
    lo, hi = np.array(doc["tank"]["min"], float), np.array(doc["tank"]["max"], float)
    wall = p.kind == WALL
    outside = (np.maximum(lo - p.pos, 0) + np.maximum(p.pos - hi, 0)) > 1e-12
    corner = wall & (np.count_nonzero(outside, axis=1) >= 2)
    assert corner.sum() >= 4 * 2 ** (dim - 2)
    nearest = np.clip(p.pos[corner], lo, hi)
    ghost = p.pos[corner] + 2 * p.depth[corner][:, None] * p.normal[corner]
    np.testing.assert_allclose(ghost, 2 * nearest - p.pos[corner], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(p.normal[corner], axis=1), 1.0)
