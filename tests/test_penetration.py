"""The guard's cell filter (core/penetration.py near_cells): a fluid particle is tested only against the
solids near its cell, from the last sort. The filter must never drop a solid a particle is inside, even
after it and a piston have moved up to half the neighbour skin since that sort."""
import numpy as np

from sph_ros.core.neighbours import Grid
from sph_ros.core.penetration import near_cells, solid_bit
from sph_ros.paths import config_dir
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup


def _inside(sol, disp, x):
    """Whether each point of x is inside each solid (points x solids): c_k + n_k,x X - n_k . x > 0 on all
    its planes."""
    e = sol.offset[None, :] - x @ sol.normal.T
    moving = sol.body >= 0
    e[:, moving] += sol.normal[moving, 0] * disp[sol.body[moving]]
    return np.stack([(e[:, sol.ptr[s]:sol.ptr[s + 1]] > 0.0).all(axis=1) for s in range(len(sol.ptr) - 1)], axis=1)


def _cells(grid, x):
    ic = np.clip(((x - grid.origin) / grid.cell).astype(np.int64), 1, grid.shape - 2)
    return ic @ grid.strides


def test_no_particle_inside_a_solid_is_filtered_out():
    scene = load_scene(config_dir() / "wave_flume_deck_2d.yaml")  # walls, a slope, a deck and a piston
    setup = build_setup(scene)
    sol = setup.solids
    cell = 0.1
    skin = 0.01
    grid = Grid(setup.domain_lo, setup.domain_hi, cell)
    rng = np.random.default_rng(3)
    disp = np.array([0.05])
    near = np.zeros(grid.ncells, np.uint64)
    x = rng.uniform(setup.domain_lo, setup.domain_hi, size=(200_000, 2))
    start = np.zeros(grid.ncells + 1, np.int64)  # fluid cell starts, as the sort leaves them
    start[1:] = np.cumsum(np.bincount(_cells(grid, x), minlength=grid.ncells))
    near_cells(sol.normal, sol.offset, sol.body, sol.ptr, disp, grid.origin, grid.cell, grid.strides, grid.cell,
               start, near)
    step = rng.normal(size=x.shape)
    step *= (0.5 * skin * rng.uniform(size=len(x)) / np.linalg.norm(step, axis=1))[:, None]
    later = x + step  # where each point may be by the next sort
    moved = disp + rng.uniform(-0.5 * skin, 0.5 * skin)  # and the piston
    inside = _inside(sol, moved, later)
    cells = _cells(grid, x)
    for s in range(inside.shape[1]):
        assert inside[:, s].sum() > 100, sol.names[s]  # the sample reaches into every solid
        assert (near[cells[inside[:, s]]] & solid_bit(s)).all(), sol.names[s]
    assert (near != 0).mean() < 0.9  # and the filter leaves cells out
    assert np.mean([bin(int(m)).count("1") for m in near[near != 0]]) < 2  # and most solids of a near cell
