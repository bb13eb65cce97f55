"""Where the solids are, for the guard that finds fluid particles past a boundary face.

Each solid (a tank wall, a slope, a structure, a piston) is a convex set of half-spaces: a point x
is inside it, deeper than the solid's tolerance, when c_k - n_k . x > 0 for every plane k of that
solid (n_k: unit normal pointing out of the solid). A piston's planes move with its displacement X
along x: c_k + n_k,x X. Testing a particle costs a few multiply-adds per solid, and the first plane
it lies outside of ends the test. Only particles in cells near some solid are tested, and only against
the solids near their cell (`near_cells`, refreshed with the neighbour list): on the default scene the
test of every particle against every solid was a tenth of a step.
"""
from typing import NamedTuple

import numpy as np
from numba import njit

ONE_BIT = np.uint64(1)
LAST_BIT = 63  # solids from the 64th on share the last bit of a cell's mask


@njit(cache=True, inline="always")
def solid_bit(s):
    """The bit of solid s in a cell's mask of near solids."""
    return ONE_BIT << np.uint64(min(s, LAST_BIT))


class SolidRegions(NamedTuple):
    normal: np.ndarray  # (planes, dim) unit normals pointing out of the solid
    offset: np.ndarray  # (planes,) c_k, the tolerance already taken off on wetted faces
    body: np.ndarray  # (planes,) wavemaker index whose displacement moves the plane, else -1
    ptr: np.ndarray  # (solids + 1,) planes of solid s are ptr[s]:ptr[s + 1]
    names: tuple  # a readable name per solid, e.g. "tank wall left", "structure deck"
    stop_after: int | None = None  # stop the run once more particles than this have crossed

    @staticmethod
    def none(dim):
        return SolidRegions(np.zeros((0, dim)), np.zeros(0), np.zeros(0, np.int64), np.zeros(1, np.int64), ())

    @staticmethod
    def of(solids, dim, stop_after=None):
        """solids: [(name, [(normal, c, body), ...])] -> SolidRegions."""
        planes = [p for _, ps in solids for p in ps]
        if not planes:
            return SolidRegions.none(dim)._replace(stop_after=stop_after)
        ptr = np.cumsum([0] + [len(ps) for _, ps in solids]).astype(np.int64)
        return SolidRegions(np.array([p[0] for p in planes], dtype=np.float64),
                            np.array([p[1] for p in planes], dtype=np.float64),
                            np.array([p[2] for p in planes], dtype=np.int64), ptr,
                            tuple(name for name, _ in solids), stop_after)


@njit(cache=True)
def near_cells(normal, offset, body, ptr, disp, origin, cell, strides, margin, start, near):
    """near[c] (uint64) gets, for every grid cell holding fluid (start[c] < start[c + 1], the sorted fluid's
    cell starts), the bit (solid_bit) of every solid its box may come within margin of; 0 for the other
    cells. A box is far from a solid when one of its planes has the whole box at least margin outside
    it: c_k + margin - min over the box of n_k . x <= 0 (a test that may keep a far solid, never drops a
    near one). Cells without fluid are skipped: a fluid particle's cell is the one it was sorted into."""
    dim = origin.shape[0]
    lo = np.empty(dim)  # the cell's lower corner
    near[:] = 0
    for c in range(near.shape[0]):
        if start[c + 1] == start[c]:
            continue
        rest = c
        for d in range(dim):
            ic = rest // strides[d]
            rest -= ic * strides[d]
            lo[d] = origin[d] + ic * cell
        for s in range(ptr.shape[0] - 1):
            inside = True
            for k in range(ptr[s], ptr[s + 1]):
                e = offset[k] + margin
                if body[k] >= 0:
                    e += normal[k, 0] * disp[body[k]]
                for d in range(dim):
                    e -= normal[k, d] * (lo[d] + (cell if normal[k, d] < 0.0 else 0.0))  # the box's min of n . x
                if e <= 0.0:
                    inside = False
                    break
            if inside:
                near[c] |= solid_bit(s)
