"""Particle layouts shared by every solid: a lattice filling a box, the rows of a flat face, and the
merge of points that meet at corners (scene/geometry.py and scene/structures.py use them)."""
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


def face(origin, tangents, extents, normal, ds, layers):
    """Particles of a flat face: cell centres of a grid of pitch ~ds spanning `extents` along
    `tangents` from `origin`, in rows behind the face (against `normal`). Returns (points, normals,
    areas, depths): the area is the tributary area on the wetted row (0 behind it), the depth the
    distance behind the face, (k + 1/2) ds for row k (mDBC mirrors its ghost node across the face)."""
    counts = [max(1, int(round(e / ds))) for e in extents]
    pitch = [e / n if e > 0 else ds for e, n in zip(extents, counts)]
    grids = [(np.arange(n) + 0.5) * d for n, d in zip(counts, pitch)]
    uv = np.stack(np.meshgrid(*grids, indexing="ij"), axis=-1).reshape(-1, len(grids))
    pts, nrm, area, depth = [], [], [], []
    for k in range(layers):
        shift = (k % 2) * 0.5 * np.asarray(pitch)
        p = origin + (uv + shift) @ np.asarray(tangents) - (ds * (k + 0.5)) * np.asarray(normal)
        pts.append(p)
        nrm.append(np.tile(normal, (len(p), 1)))
        area.append(np.full(len(p), float(np.prod(pitch)) if k == 0 else 0.0))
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


