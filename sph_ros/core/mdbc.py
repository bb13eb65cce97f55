"""Modified dynamic boundary condition, mDBC (English, Dominguez, Vacondio, Crespo, Stansby, Lind,
Chiapponi, Gomez-Gesteira 2022; DualSPHysics 5.x).

Each boundary particle b, a distance d_b behind the wetted face along its normal n_b (which points
into the fluid), has a ghost node x_g = x_b + 2 d_b n_b mirrored into the fluid across the face. The
fluid around x_g gives the density there and its gradient by a first-order corrected interpolation:

    [sum V W,        sum V (x_j - x_g)^T W      ] [rho_g     ]   [sum m W   ]
    [sum V grad W,   sum V grad W (x_j - x_g)^T ] [grad rho_g] = [sum m grad W]      (V = m/rho),

a (d+1) x (d+1) system solved here by Gauss elimination; where it is near-singular (few fluid
neighbours) the Shepard value sum m W / sum V W is taken with no gradient, and where the ghost sees
almost no fluid the particle stays a dynamic (DBC) one. The boundary particle gets the value extrapolated back to
itself, rho_b = rho_g + (x_b - x_g) . grad rho_g, floored at rho0 (a wall pushes, it does not pull
the water: DualSPHysics does the same), and the face the value at the face point x_b + d_b n_b, which
is what the force on a solid is computed from. Optionally the velocity is extrapolated too: no-slip
v_b = 2 v_wall - v_g, free-slip v_b = v_g - 2 ((v_g - v_wall) . n) n; pistons keep their imposed motion
in v_wall. Compiled per kernel, as the pair loops; parallel over blocks of boundary particles.
"""
import math

import numpy as np
from numba import njit, prange

from .digest import SOURCES_DIGEST
from .kernel import dshape_of, shape_of
from .neighbours import cell_of

VELOCITY = ("wall", "no_slip", "free_slip")  # boundary.velocity
_CACHE = {}


@njit(cache=True, inline="always")
def _solve(a, b, n):
    """Solve a x = b in place (b gets x) for the leading n x n block by Gauss elimination with partial
    pivoting; returns False when a pivot is below 1e-12 of the largest diagonal entry (near-singular)."""
    scale = 0.0
    for i in range(n):
        scale = max(scale, abs(a[i, i]))
    if scale == 0.0:
        return False
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(a[r, c]) > abs(a[p, c]):
                p = r
        if abs(a[p, c]) < 1e-12 * scale:
            return False
        if p != c:
            for k in range(n):
                a[c, k], a[p, k] = a[p, k], a[c, k]
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, n):
            f = a[r, c] / a[c, c]
            for k in range(c, n):
                a[r, k] -= f * a[c, k]
            b[r] -= f * b[c]
    for c in range(n - 1, -1, -1):
        s = b[c]
        for k in range(c + 1, n):
            s -= a[c, k] * b[k]
        b[c] = s / a[c, c]
    return True


def build(kernel):
    """ghost_values compiled for one kernel (its id, norms and support are constants of the closure)."""
    if kernel.name in _CACHE:
        return _CACHE[kernel.name]
    kid, norms, support2 = kernel.kid, kernel.norms, kernel.support * kernel.support
    digest = SOURCES_DIGEST  # captured: a change to any inlined source gives new cache entries

    @njit(parallel=True, fastmath=True, cache=True)
    def ghost_values(n_fluid, n_active, pos, vel, rho, mass, h, normal, depth, kind, body, speed, start, origin,
                     inv_cell, shape, strides, offsets, rho0, velocity_mode, dry_share, face_rho):
        """Density (and, with velocity_mode 1 no-slip / 2 free-slip, velocity) of every boundary particle
        from its ghost node; face_rho gets the density at the particle's face point. A ghost node whose
        Shepard sum sum V W is below dry_share (1 for a full support) counts as dry: face_rho is NaN there
        and the particle keeps its dynamic-boundary density (continuity, as DBC), so the corners and the
        covered faces where no water reaches the ghost still push back. The wall velocity is the
        piston's speed along x for piston particles (kind 2), else zero."""
        if digest == 0:  # never: keeps the sources' digest in this closure's cache key
            return
        dim = pos.shape[1]
        nd = dim + 1
        nb = n_active - n_fluid
        blocks = 64
        size = (nb + blocks - 1) // blocks
        for blk in prange(blocks):
            a = np.empty((4, 4))
            r = np.empty(4)
            xg = np.empty(3)
            e = np.empty(3)
            vg = np.empty(3)
            vw = np.empty(3)
            for b in range(n_fluid + blk * size, min(n_fluid + (blk + 1) * size, n_active)):
                a[:, :] = 0.0
                r[:] = 0.0
                vg[:] = 0.0
                vw[:] = 0.0
                if kind[b] == 2:
                    vw[0] = speed[body[b]]
                for d in range(dim):
                    xg[d] = pos[b, d] + 2.0 * depth[b] * normal[b, d]
                c0, inside = cell_of(xg, origin, inv_cell, shape, strides)
                if inside:
                    for o in offsets:
                        cc = c0 + o
                        for j in range(start[cc], start[cc + 1]):
                            hj = h[j]
                            q2 = 0.0
                            for d in range(dim):
                                e[d] = pos[j, d] - xg[d]
                                q2 += e[d] * e[d]
                            if q2 >= support2 * hj * hj:
                                continue
                            dist = math.sqrt(q2)
                            ih = 1.0 / hj
                            ihd = ih ** dim
                            wv = norms[dim - 1] * ihd * shape_of(kid, dist * ih)
                            # grad of W_gj with respect to x_g: dW/dr (x_g - x_j) / r
                            gfac = norms[dim - 1] * ihd * ih * dshape_of(kid, dist * ih) / dist if dist > 0.0 else 0.0
                            vol = mass[j] / rho[j]
                            a[0, 0] += vol * wv
                            r[0] += mass[j] * wv
                            for d in range(dim):
                                a[0, d + 1] += vol * e[d] * wv
                                gd = -gfac * e[d]
                                a[d + 1, 0] += vol * gd
                                r[d + 1] += mass[j] * gd
                                for k in range(dim):
                                    a[d + 1, k + 1] += vol * e[k] * gd
                                vg[d] += vol * wv * vel[j, d]
                shep = a[0, 0]
                if shep < dry_share:  # no water at the ghost: the particle stays a dynamic one (DBC)
                    face_rho[b] = np.nan
                    if velocity_mode > 0:
                        for d in range(dim):
                            vel[b, d] = vw[d]
                    continue
                rg = r[0] / shep
                back = 0.0  # (x_b - x_g) . grad rho = -2 d_b n . grad rho
                if _solve(a, r, nd):
                    rg = r[0]
                    for d in range(dim):
                        back -= 2.0 * depth[b] * normal[b, d] * r[d + 1]
                rho[b] = max(rg + back, rho0)
                face_rho[b] = max(rg + 0.5 * back, rho0)
                if velocity_mode > 0:
                    vn = 0.0
                    for d in range(dim):
                        vg[d] /= shep
                        vn += (vg[d] - vw[d]) * normal[b, d]
                    for d in range(dim):
                        if velocity_mode == 1:
                            vel[b, d] = 2.0 * vw[d] - vg[d]
                        else:
                            vel[b, d] = vg[d] - 2.0 * vn * normal[b, d]

    _CACHE[kernel.name] = ghost_values
    return ghost_values
