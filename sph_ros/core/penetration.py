"""Where the solids are, for the guard that finds fluid particles past a boundary face.

Each solid (a tank wall, a slope, a structure, a piston) is a convex set of half-spaces: a point x
is inside it, deeper than the solid's tolerance, when c_k - n_k . x > 0 for every plane k of that
solid (n_k: unit normal pointing out of the solid). A piston's planes move with its displacement X
along x: c_k + n_k,x X. Testing a particle costs a few multiply-adds per solid, and the first plane
it lies outside of ends the test, so the guard runs every step at negligible cost.
"""
from typing import NamedTuple

import numpy as np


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
