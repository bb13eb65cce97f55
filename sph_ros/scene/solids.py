"""The solid regions of a scene (tank walls, slopes, structures, pistons) as sets of half-spaces,
for the guard that counts fluid particles found past a boundary face (core/penetration.py).

A wall, slope or piston is the slab of its boundary layers behind the wetted face; a structure is
the solid of its kind (scene/structures.py: a box, or the prism on a polygon inscribed in a
cylinder). A particle counts as past the face when it is deeper than half a boundary spacing behind
it, i.e. beyond the first row of boundary particles (a quarter of the thickness for a structure
thinner than one spacing): fluid held off by the dynamic boundary never gets there.
"""
import numpy as np

from ..core.penetration import SolidRegions
from .derived import spacing, tank_box


def _plane(normal, point, tol=0.0, body=-1):
    """Half-space n . x < n . point - tol, n pointing out of the solid."""
    n = np.asarray(normal, float)
    return n, float(n @ np.asarray(point, float)) - tol, body


def _slab(dim, axis, face, sign, depth, tol, lo, hi, body=-1):
    """Solid behind the face `axis = face`, fluid on the side `sign` (+1: fluid at larger coordinate),
    `depth` thick, bounded by [lo, hi] on the other axes (None: unbounded)."""
    e = np.eye(dim)
    point = np.zeros(dim)
    point[axis] = face
    back = point.copy()
    back[axis] = face - sign * depth
    planes = [_plane(sign * e[axis], point, tol, body), _plane(-sign * e[axis], back, 0.0, body)]
    for d in range(dim):  # ends and top, taken in by tol too: water running round an end is not inside
        if d != axis:
            if lo[d] is not None:
                planes.append(_plane(-e[d], np.where(np.arange(dim) == d, lo[d], 0.0), tol))
            if hi[d] is not None:
                planes.append(_plane(e[d], np.where(np.arange(dim) == d, hi[d], 0.0), tol))
    return planes


def solid_regions(scene):
    dim = scene.dimensions
    dx, ds, h, hb, layers = spacing(scene)
    lo, hi = tank_box(scene)
    thick = layers * ds
    tol = 0.5 * ds
    walls = set(scene.tank.walls)
    solids = []
    free = [None] * dim
    # tank walls: floor under the whole tank and the walls' feet; side walls up to the tank top
    if "bottom" in walls:
        blo, bhi = list(lo - thick), list(hi + thick)
        solids.append(("tank wall bottom", _slab(dim, dim - 1, lo[-1], 1.0, thick, tol, blo, bhi)))
    up = list(free)
    up[-1] = hi[-1]
    for name, axis, face, sign in (("left", 0, lo[0], 1.0), ("right", 0, hi[0], -1.0),
                                   ("front", 1, lo[1], 1.0), ("back", 1, hi[1], -1.0)):
        if name in walls and axis < dim - 1:
            solids.append((f"tank wall {name}", _slab(dim, axis, face, sign, thick, tol, free, up)))
    for k, s in enumerate(scene.slopes):
        a, b = np.array(s.start), np.array(s.end)
        t = (b - a) / np.linalg.norm(b - a)
        n = np.array([-t[1], t[0]]) if t[0] > 0 else np.array([t[1], -t[0]])  # up, into the water
        if dim == 3:
            a, b, t, n = (np.array([v[0], 0.0, v[1]]) for v in (a, b, t, n))
        solids.append((f"slope {k}", [_plane(n, a, tol), _plane(-n, a - thick * n), _plane(-t, a), _plane(t, b)]))
    for s in scene.structures:
        tol_s = s.tolerance(ds)
        solids.append((f"structure {s.name}", [(n, c, -1) for n, c in s.planes(tol_s)]))
    for k, w in enumerate(scene.wavemakers):
        solids.append((f"wavemaker {w.name}", _slab(dim, 0, w.x, 1.0, thick, tol, free, up, body=k)))
    return SolidRegions.of(solids, dim, scene.guards.max_penetrations)
