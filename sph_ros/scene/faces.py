"""Particle layouts shared by every solid: a lattice filling a box, the rows of a flat face, and the
merge of points that meet at corners (scene/geometry.py and scene/structures.py use them)."""
import math

import numpy as np


def lattice(lo, hi, dx, staggered):
    """Points filling the box [lo, hi] at spacing dx, half a spacing in from each face; `staggered`
    shifts every other row (2D) or layer (3D, body-centred) by dx/2."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    n = np.maximum(np.floor((hi - lo) / dx + 1e-9).astype(int), 0)
    axes = [lo[d] + dx * (0.5 + np.arange(n[d])) for d in range(len(lo))]
    pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(lo))
    if staggered and len(pts):
        row = np.rint((pts[:, -1] - axes[-1][0]) / dx).astype(int) % 2 == 1
        pts[row, :-1] += 0.5 * dx
        pts = pts[np.all(pts <= hi - 0.5 * dx + 1e-9, axis=1)]
    return pts


def face(origin, tangents, extents, normal, ds, layers, staggered=True):
    """Particles of a flat face: cell centres of a grid of pitch ds from `origin` along `tangents`,
    covering `extents` (the last cell may reach past the end by less than ds), in rows behind the face
    (against `normal`); `staggered` shifts every other row by half a pitch (SPHysics' layout), else the
    rows are one lattice. The pitch is ds itself, not the extent cut into equal parts: a wall's particles
    have the fluid's spacing, so its boundary is as dense as the water (a tank 0.35 m tall at 2 cm cut
    into 18 rows had its side walls 2.8 % denser, and they pushed the water beside them at ~0.1 g at
    rest), and a wall starting where the water's lattice starts continues it. Returns (points, normals,
    areas, depths): the area is the tributary area on the wetted row (0 behind it), the depth the
    distance behind the face, (k + 1/2) ds for row k (mDBC mirrors its ghost node across the face)."""
    counts = [max(1, math.ceil(e / ds - 1e-9)) for e in extents]
    grids = [(np.arange(n) + 0.5) * ds for n in counts]
    uv = np.stack(np.meshgrid(*grids, indexing="ij"), axis=-1).reshape(-1, len(grids))
    pts, nrm, area, depth = [], [], [], []
    for k in range(layers):
        shift = (k % 2) * 0.5 * ds if staggered else 0.0
        p = origin + (uv + shift) @ np.asarray(tangents) - (ds * (k + 0.5)) * np.asarray(normal)
        pts.append(p)
        nrm.append(np.tile(normal, (len(p), 1)))
        area.append(np.full(len(p), ds ** len(grids) if k == 0 else 0.0))
        depth.append(np.full(len(p), ds * (k + 0.5)))
    return np.concatenate(pts), np.concatenate(nrm), np.concatenate(area), np.concatenate(depth)


def dedupe(pts, nrm, area, depth, vol, ds):
    """Merge points that fall within the same ds/2 cell (corners of meeting faces): the first one keeps
    its place, and the tributary area vectors A n of the merged points add up, so a corner cell shared
    by two wetted faces carries the area of both (the force sum -P A n then counts each face once). A
    merged wetted point's depth is its distance along the merged normal n to the solid's surface,
    max_k d_k / (n . n_k) over its faces (a convex corner's: the distance to the corner, d sqrt(2) for two
    faces at a right angle), so that its face point x + d n is the corner and its mDBC ghost the mirror
    image through it; any other merged point keeps the depth of the first, and each its volume."""
    if not len(pts):
        return pts, nrm, area, depth, vol
    key = np.floor(pts / (0.5 * ds) + 0.5).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    vec = np.zeros((len(first), pts.shape[1]))
    np.add.at(vec, inv.ravel(), area[:, None] * nrm)
    a = np.linalg.norm(vec, axis=1)
    n = np.where(a[:, None] > 0, vec / np.where(a > 0, a, 1.0)[:, None], nrm[first])
    wet = area > 0
    reach = np.zeros(len(first))  # max_k d_k / (n . n_k) over each merged point's wetted faces
    cos = np.einsum("ij,ij->i", n[inv.ravel()], nrm)
    np.maximum.at(reach, inv.ravel()[wet], depth[wet] / np.maximum(cos[wet], 1e-6))
    d = np.where(reach > 0, reach, depth[first])
    order = np.argsort(first)
    return pts[first][order], n[order], a[order], d[order], vol[first][order]


