"""Modified dynamic boundary condition, mDBC (English, Dominguez, Vacondio, Crespo, Stansby, Lind,
Chiapponi, Gomez-Gesteira 2022; DualSPHysics 5.x).

Each boundary particle b, a distance d_b behind the wetted face along its normal n_b (which points
into the fluid), has a ghost node x_g = x_b + 2 d_b n_b mirrored into the fluid across the face. The
fluid around x_g gives the density there and its gradient by a first-order corrected interpolation:

    [sum V W,        sum V (x_j - x_g)^T W      ] [rho_g     ]   [sum m W   ]
    [sum V grad W,   sum V grad W (x_j - x_g)^T ] [grad rho_g] = [sum m grad W]      (V = m/rho),

a (d+1) x (d+1) system solved in closed form (the Schur complement on its symmetric gradient block,
branch-free: the pass 10 % faster than by Gauss elimination on a 3D dam break); where it is ill-conditioned
(|det| below DET_LIMIT, as DualSPHysics gates it: a ghost under a thin layer or a free surface) the Shepard
value sum m W / sum V W is taken with no gradient, as the density at the water's centroid about the ghost,
carried from there to the face and the particle along the Tait column at rest through it (without the gate,
the extrapolation from a thin layer over the beach of the stability suite's flume gave boundary densities of 2
rho0 and shot fluid particles off at 30-260 m/s), and where the ghost sees almost no fluid the particle stays
a dynamic (DBC) one, its density floored at rho0 as well. Where its Shepard sum is under the wet share
(solver.MDBC_WET, 0.7 of a full support: a ghost by the free surface) the face still takes the ghost's value,
but the particle keeps its dynamic density: imposed there, the extrapolation through the deeper water set the
wall beside the water's top row to the hydrostatic value while that row, short of neighbours above, settled
denser, and the two pushed the top particle off each side wall (still water at 2.55 % of sqrt(g H), against
0.73 % with the dynamic density, docs/stability.md). The boundary particle gets the value extrapolated back to
itself, rho_b = rho_g + (x_b - x_g) . grad rho_g, floored at rho0 (a wall pushes, it does not pull the water:
DualSPHysics does the same), and the face the value at the face point x_b + d_b n_b, which is what the force
on a solid is computed from. With `boundary.interpolation: shepard` (the default without density diffusion,
scene/profiles.py) every ghost takes the Shepard value so carried, and the gradient rows are not computed: the
gradient of a density field that no diffusion smooths is mostly its particle noise, and extrapolated over 2
d_b it set the seed's still water moving at 18 % of sqrt(g H), against 0.66 % with the Shepard values
(docs/stability.md). Optionally the velocity is extrapolated too: no-slip v_b = 2 v_wall - v_g, free-slip v_b
= v_g - 2 ((v_g - v_wall) . n) n; pistons keep their imposed motion in v_wall.

The pass is compiled per kernel, dimension and interpolation (constants of the code, as in the pair loops).
Fluid particles share h (the solver asserts it), not always m (physics.mass `hydrostatic`): the kernel's
factors alpha_D h^-d (row 0) and alpha_D h^-(d+1) (the gradient rows) are applied once per ghost, not per
pair, and a pair costs one division, for 1/rho_j (two with the cubic spline, whose f'/r needs 1/r). With every
neighbour rebuild (`rebuild`) each ghost gets the list of fluid particles within the kernel's reach plus half
the skin (plus the skin for a piston's: nothing moves more than half the skin before the next rebuild, so the
list holds every neighbour until then; an empty list is a dry ghost), and the rows are cut into BLOCKS runs of
about equal work (list lengths), which the threads share: the boundary rows are sorted by cell, so equal-sized
runs left one thread with the wet walls and the other with the dry ones. The lists are built in the same
blocks (the last rebuild's), each candidate written to the row's next slot while the row has room and kept
only if near; a ghost in a cell with no fluid in the 3^dim cells about it is dry without a scan, and each
column of 3 cells about a wet one is scanned only over the slices of its cells (ZBINS a cell along the last
axis, sorted so by the NeighbourList) within the reach left at the column's distance across: a rebuild of the
lists 4.3 -> 2.1 ms on the bench's 3D state. Each ghost's neighbours are first copied into contiguous scratch
rows, so that the sums' loop, branch-free, vectorises without gathers: with AVX2 only (no gathers worth using)
it had stayed scalar, and the values took 7.9-8.3 ms a rate evaluation on the bench's 3D state against 4.3-4.5
ms now (docs/performance.md, session of 2026-12-25). Scanning the ghost's 3^dim cells at every rate evaluation
instead, mDBC cost 1.66x DBC's step in a 3D dam break of 10 688 particles and 1.51x at 51 104
(docs/performance.md).
"""
import math

import numpy as np
from numba import njit, prange

from .digest import SOURCES_DIGEST
from .kernel import dshape_over_r, shape_of
from .neighbours import ONE, TWO, cell_of, rows_flat
from .particles import PISTON

VELOCITY = ("wall", "no_slip", "free_slip")  # boundary.velocity
INTERPOLATION = ("first_order", "shepard")  # boundary.interpolation
DET_LIMIT = 1e-3  # |det| of the ghost's moment matrix below which its Shepard value is taken (DualSPHysics' default)
ZBINS = 4  # slices of a cell along the last axis the ghosts' scans skip out of reach (NeighbourList zbins)
BLOCKS = 64  # runs of boundary rows of about equal work, shared between the threads
_CACHE = {}


@njit(cache=True, inline="always")
def _corrected(three, a, sa, sb, sc, ta, tb, tc, r0, ra, rb, rc, ma, mb, mc, md, me, mf):
    """Solve the ghost's first-order system [a, s^T; t, M] [rho; g] = [r0; r] (M the symmetric gradient
    moments ma mb mc / md me / mf, the third row and column unused in 2D) by the Schur complement on M,
    with adj(M) in closed form, branch-free: (det of the whole system, rho, g0, g1, g2); rho and g are
    meaningless where the det or det(M) vanishes (the caller gates on det)."""
    if three:  # adj(M) y = adj(M) t, z = adj(M) r
        c00 = md * mf - me * me
        c01 = mc * me - mb * mf
        c02 = mb * me - mc * md
        c11 = ma * mf - mc * mc
        c12 = mb * mc - ma * me
        c22 = ma * md - mb * mb
        detm = ma * c00 + mb * c01 + mc * c02
        y0, y1, y2 = c00 * ta + c01 * tb + c02 * tc, c01 * ta + c11 * tb + c12 * tc, c02 * ta + c12 * tb + c22 * tc
        z0, z1, z2 = c00 * ra + c01 * rb + c02 * rc, c01 * ra + c11 * rb + c12 * rc, c02 * ra + c12 * rb + c22 * rc
    else:
        detm = ma * md - mb * mb
        y0, y1, y2 = md * ta - mb * tb, ma * tb - mb * ta, 0.0
        z0, z1, z2 = md * ra - mb * rb, ma * rb - mb * ra, 0.0
    det = detm * a - (sa * y0 + sb * y1 + sc * y2)  # det [a, s^T; t, M] = det(M) (a - s^T M^-1 t)
    rho = (detm * r0 - (sa * z0 + sb * z1 + sc * z2)) / det if det != 0.0 else 0.0
    im = 1.0 / detm if detm != 0.0 else 0.0
    return det * (detm != 0.0), rho, im * (z0 - y0 * rho), im * (z1 - y1 * rho), im * (z2 - y2 * rho)


@njit(cache=True, inline="always")
def _tait_column(rho_c, dz, rho0, hydro, gamma):
    """The density dz above a point of density rho_c in water at rest under eq. 14: dP = -rho g dz with
    P = B ((rho/rho0)^gamma - 1) integrates to (rho/rho0)^(gamma-1) = (rho_c/rho0)^(gamma-1) - (gamma - 1)
    (hydro / rho0) dz (hydro = rho0 g / c0^2; rho_c exp(-(hydro / rho0) dz) for gamma = 1)."""
    k = hydro / rho0 * dz
    if gamma == 1.0:
        return rho_c * math.exp(-k)
    u = (rho_c / rho0) ** (gamma - 1.0) - (gamma - 1.0) * k
    return rho0 * max(u, 0.0) ** (1.0 / (gamma - 1.0))


def _compile(kernel, dim, first_order):
    """(ghost_lists, ghost_values) for one kernel and dimension, compiled once per process."""
    key = (kernel.name, dim, first_order)
    if key in _CACHE:
        return _CACHE[key]
    kid, norm, support = kernel.kid, kernel.norm(dim), kernel.support
    three = dim == 3
    digest = SOURCES_DIGEST  # captured: a change to any inlined source gives new cache entries

    @njit(parallel=True, cache=True)
    def ghost_lists(n_fluid, bounds, pos, normal, depth, kind, zstart, zbins, origin, cell, shape, strides, runs,
                    sides, wet, reach2, reach2_moving, first, cap, nbr, count):
        """count[b - n_fluid]: the fluid particles within sqrt(reach2) of boundary row b's ghost node (of
        sqrt(reach2_moving) for a piston's), 0 where it lies at the grid's edge or in a cell with no fluid in
        the 3^dim cells about it (wet[cell] 0: dry); the first cap[b - n_fluid] of them written to nbr from
        first[b - n_fluid] on. The rows run in the blocks of bounds. Each of the 3^(dim-1) columns of 3 cells
        about the ghost (runs, their sides -1 / 0 / +1 across in sides) is scanned over the slices along the
        last axis (zstart, zbins a cell) within the reach left at the column's distance across."""
        if digest == 0:  # never: keeps the sources' digest in this closure's cache key
            return
        last = dim - 1
        x = rows_flat(pos)
        inv_cell = 1.0 / cell
        inv_fine = inv_cell * zbins  # as neighbours.cell_keys: the slice of z is int((z - origin) * inv_fine)
        for blk in prange(bounds.shape[0] - 1):
            for b in range(bounds[blk], bounds[blk + 1]):
                r = b - n_fluid
                twice = 2.0 * depth[b]
                g0 = pos[b, 0] + twice * normal[b, 0]
                g1 = pos[b, 1] + twice * normal[b, 1]
                g2 = pos[b, -1] + twice * normal[b, -1]
                if three:  # a tuple, not an array: no allocation per row
                    c0, inside = cell_of((g0, g1, g2), origin, inv_cell, shape, strides)
                else:
                    c0, inside = cell_of((g0, g1), origin, inv_cell, shape, strides)
                k = 0
                base, room = first[r], cap[r]
                near2 = reach2_moving if kind[b] == PISTON else reach2
                if inside and wet[c0]:
                    gz = g2 if three else g1
                    iz = int((gz - origin[last]) * inv_cell)
                    a0 = int((g0 - origin[0]) * inv_cell)  # the ghost's cell across (x; and y in 3D)
                    a1 = int((g1 - origin[1]) * inv_cell)
                    lo_s, hi_s = (iz - 1) * zbins, (iz + 2) * zbins - 1  # the column's slices
                    for o in range(runs.shape[0]):
                        # the squared distance across from the ghost to the column
                        lo = origin[0] + (a0 + sides[o, 0]) * cell
                        gap = max(lo - g0, g0 - lo - cell, 0.0)
                        across2 = gap * gap
                        if three:
                            lo = origin[1] + (a1 + sides[o, 1]) * cell
                            gap = max(lo - g1, g1 - lo - cell, 0.0)
                            across2 += gap * gap
                        if across2 >= near2:
                            continue
                        # the reach along the column, and a sliver for a particle clipped into its cell's slices
                        w = math.sqrt(near2 - across2) + 1e-9 * cell
                        s0 = max(int((gz - w - origin[last]) * inv_fine), lo_s)
                        s1 = min(int((gz + w - origin[last]) * inv_fine), hi_s)
                        col = (c0 + runs[o] - iz) * zbins  # the column's slice 0
                        for jj in range(zstart[col + s0], zstart[col + s1 + 1]):
                            j = np.uint64(jj)
                            q = np.uint64(dim) * j
                            e0 = x[q] - g0
                            e1 = x[q + ONE] - g1
                            dist2 = e0 * e0 + e1 * e1
                            if three:
                                e2 = x[q + TWO] - g2
                                dist2 += e2 * e2
                            if k < room:  # compaction as neighbours._scan (write, count if near), in the room
                                nbr[base + k] = jj
                            k += dist2 < near2
                count[r] = k

    @njit(parallel=True, fastmath=True, cache=True)
    def ghost_values(n_fluid, bounds, first, count, nbr, pos, vel, rho, mass, h, normal, depth, kind, body, speed, rho0,
                     hydro, gamma, velocity_mode, dry_share, wet_share, face_rho, imposed, width):
        """Density (and, with velocity_mode 1 no-slip / 2 free-slip, velocity) of every boundary particle
        from its ghost node; face_rho gets the density at the particle's face point. A ghost node whose
        Shepard sum sum V W is below dry_share (1 for a full support) counts as dry: face_rho is NaN there
        and the particle keeps its dynamic-boundary density (continuity, as DBC), so the corners and the
        covered faces where no water reaches the ghost still push back. Below wet_share (a ghost by a free
        surface) the face still gets the ghost's value but the particle keeps its dynamic density: imposed[i]
        is 1 where the ghost set the particle's density, else 0. The wall velocity is the
        piston's speed along x for piston particles, else zero. hydro: rho0 g / c0^2, and gamma: eq. 14's
        exponent, for the Tait column a Shepard value is carried along (_tait_column)."""
        if digest == 0:  # never: keeps the sources' digest in this closure's cache key
            return
        ih = 1.0 / h[0]  # every fluid particle's smoothing length
        cw = norm * ih ** dim  # W = cw f(q)
        cg = cw * ih  # grad_g W_gj = -cg f'(q) (x_j - x_g) / r
        reach2 = (support * h[0]) ** 2
        for blk in prange(bounds.shape[0] - 1):
            # each ghost's neighbours, gathered into rows of one block's scratch (width: the longest list): the
            # sums' loop then reads contiguous rows, which LLVM vectorises without gathers
            ex, ey, ez, mm, rr, ww = np.empty((6, width))
            for i in range(bounds[blk], bounds[blk + 1]):
                ux = speed[body[i]] if kind[i] == PISTON else 0.0  # the wall's velocity (along x)
                k0 = first[i - n_fluid]
                k1 = k0 + count[i - n_fluid]
                imposed[i] = 0
                if k0 == k1:  # no water near the ghost: the particle stays a dynamic one (DBC)
                    face_rho[i] = np.nan
                    rho[i] = max(rho[i], rho0)  # pushes, never pulls (DualSPHysics floors boundaries so)
                    if velocity_mode > 0:
                        vel[i, :] = 0.0
                        vel[i, 0] = ux
                    continue
                n0, n1, n2 = normal[i, 0], normal[i, 1], normal[i, -1]
                twice = 2.0 * depth[i]
                g0 = pos[i, 0] + twice * n0
                g1 = pos[i, 1] + twice * n1
                g2 = pos[i, -1] + twice * n2
                sw = 0.0  # sum m f                 (r[0] / cw)
                svw = 0.0  # sum m f / rho          (a[0, 0] / cw)
                s0 = s1 = s2 = 0.0  # sum m f e / rho          (a[0, 1:] / cw)
                t0 = t1 = t2 = 0.0  # sum m f'/r e / rho       (a[1:, 0] / -cg)
                u0 = u1 = u2 = 0.0  # sum m f'/r e             (r[1:] / -cg)
                m00 = m01 = m02 = m11 = m12 = m22 = 0.0  # sum m f'/r e e^T / rho   (a[1:, 1:] / -cg)
                v0 = v1 = v2 = 0.0  # sum m f v / rho
                n = k1 - k0
                for k in range(n):
                    j = nbr[k0 + k]
                    ex[k] = pos[j, 0] - g0
                    ey[k] = pos[j, 1] - g1
                    if three:
                        ez[k] = pos[j, 2] - g2
                    mm[k] = mass[j]
                    rr[k] = rho[j]
                for k in range(n):
                    e0 = ex[k]
                    e1 = ey[k]
                    dist2 = e0 * e0 + e1 * e1
                    e2 = 0.0
                    if three:
                        e2 = ez[k]
                        dist2 += e2 * e2
                    # branch-free: both shapes are 0 beyond the support, and at r = 0 (a ghost on a
                    # particle) f'/r is finite for Wendland C2 and 0 for the cubic spline (f'(0) = 0)
                    dist = math.sqrt(dist2)
                    qg = dist * ih
                    mj = mm[k]
                    fw = mj * shape_of(kid, qg)
                    vj = 1.0 / rr[k]
                    vw = vj * fw
                    ww[k] = vw
                    sw += fw
                    svw += vw
                    s0 += vw * e0
                    s1 += vw * e1
                    if three:
                        s2 += vw * e2
                    if first_order:  # the gradient rows (a constant of the compiled code)
                        fr = mj * dshape_over_r(kid, qg, ih, 1.0 / max(dist, 1e-30))
                        vf = vj * fr
                        t0 += vf * e0
                        t1 += vf * e1
                        u0 += fr * e0
                        u1 += fr * e1
                        m00 += vf * e0 * e0
                        m01 += vf * e0 * e1
                        m11 += vf * e1 * e1
                        if three:
                            t2 += vf * e2
                            u2 += fr * e2
                            m02 += vf * e0 * e2
                            m12 += vf * e1 * e2
                            m22 += vf * e2 * e2
                if velocity_mode > 0:
                    for k in range(n):
                        j = nbr[k0 + k]
                        v0 += ww[k] * vel[j, 0]
                        v1 += ww[k] * vel[j, 1]
                        if three:
                            v2 += ww[k] * vel[j, 2]
                if cw * svw < dry_share:  # the Shepard sum sum V W: too little water at the ghost
                    face_rho[i] = np.nan
                    rho[i] = max(rho[i], rho0)
                    if velocity_mode > 0:
                        vel[i, :] = 0.0
                        vel[i, 0] = ux
                    continue
                rg = sw / svw  # Shepard: sum m W / sum V W
                det = rho_c = gx = gy = gz = 0.0  # set under first_order only
                if first_order:
                    # the moment system A_g (rho_g, grad rho_g) = b_g of the module docstring, m (A_g, b_g) in
                    # the kernel's own units (cw for row 0, -cg for the gradient rows)
                    det, rho_c, gx, gy, gz = _corrected(three, cw * svw, cw * s0, cw * s1, cw * s2, -cg * t0,
                                                        -cg * t1, -cg * t2, cw * sw, -cg * u0, -cg * u1, -cg * u2,
                                                        -cg * m00, -cg * m01, -cg * m02, -cg * m11, -cg * m12,
                                                        -cg * m22)
                # first-order correction where the moment matrix is well conditioned, |det A_g| >= DET_LIMIT,
                # else (and always under `shepard`) the Shepard value (English et al. 2022; DualSPHysics'
                # determlimit)
                if first_order and abs(det) >= DET_LIMIT:
                    back = -twice * (n0 * gx + n1 * gy + (n2 * gz if three else 0.0))  # (x_b - x_g) . grad rho
                    r_face = rho_c + 0.5 * back
                    r_part = rho_c + back
                else:
                    # the Shepard value stands at the water's centroid about the ghost, offset c = sum V W e /
                    # sum V W, and is carried from there to the face and to the particle along the Tait
                    # column through it (_tait_column). A ghost above the surface or by a corner then reads
                    # the surface's density, not the mean of the deeper water under it (which pushed the top
                    # particle off the side walls)
                    cz = (s2 if three else s1) / svw
                    r_face = _tait_column(rg, -0.5 * twice * n2 - cz, rho0, hydro, gamma)
                    r_part = _tait_column(rg, -twice * n2 - cz, rho0, hydro, gamma)
                face_rho[i] = max(r_face, rho0)
                if cw * svw >= wet_share:
                    rho[i] = max(r_part, rho0)
                    imposed[i] = 1
                else:  # a ghost by the free surface: the particle's own (DBC) density balances the top row
                    rho[i] = max(rho[i], rho0)
                if velocity_mode > 0:
                    v0 /= svw
                    v1 /= svw
                    v2 /= svw
                    vn = (v0 - ux) * n0 + v1 * n1 + (v2 * n2 if three else 0.0)
                    if velocity_mode == 1:  # no-slip: v_b = 2 v_wall - v_g
                        vel[i, 0] = 2.0 * ux - v0
                        vel[i, 1] = -v1
                        if three:
                            vel[i, 2] = -v2
                    else:  # free-slip: v_b = v_g - 2 ((v_g - v_wall) . n) n
                        vel[i, 0] = v0 - 2.0 * vn * n0
                        vel[i, 1] = v1 - 2.0 * vn * n1
                        if three:
                            vel[i, 2] = v2 - 2.0 * vn * n2

    _CACHE[key] = ghost_lists, ghost_values
    return ghost_lists, ghost_values


class GhostPass:
    """mDBC's ghost-node pass of one solver: `rebuild` with every neighbour rebuild (each ghost's list of
    fluid neighbours and the share-out of the rows), then a call with every rate evaluation."""

    def __init__(self, kernel, first_order=True):
        self.kernel = kernel
        self.count = np.zeros(0, np.int64)  # per boundary row: the fluid particles in its ghost's list
        self.cap = np.zeros(0, np.int64)  # the room each row's list has in nbr ...
        self.first = np.zeros(0, np.int64)  # ... from here on
        self.nbr = np.zeros(0, np.int32)
        self.bounds = np.zeros(BLOCKS + 1, np.int64)  # block k: boundary rows bounds[k]:bounds[k + 1]
        self.width = 0  # the longest list: the values' scratch rows
        self.runs = self.sides = None  # the grid's columns of cells (_runs), with the first rebuild
        self.compiled = None
        self.first_order = first_order

    def _room(self, cap):
        """Lay the rows' lists out with room for cap entries each."""
        self.cap = cap
        self.first = np.concatenate(([0], np.cumsum(cap)[:-1])) if cap.shape[0] else cap.copy()
        if self.nbr.shape[0] < cap.sum():
            self.nbr = np.zeros(int(1.25 * cap.sum()) + 1, np.int32)

    @staticmethod
    def _runs(grid):
        """The columns of cells about a cell along the last axis: (the offset of each one's cell level with
        it, its sides -1 / 0 / +1 in the other axes)."""
        st = grid.strides
        sides = np.array(np.meshgrid(*[[-1, 0, 1]] * (len(st) - 1), indexing="ij")).reshape(len(st) - 1, -1).T
        return (sides @ st[:-1]).astype(np.int64), np.ascontiguousarray(sides, dtype=np.int64)

    @staticmethod
    def _wet_cells(nl):
        """Per cell of nl's grid: 1 where one of the 3^dim cells about it holds a fluid particle (the fluid
        block's cells dilated by one cell along each axis; the grid's padding keeps the shifts inside)."""
        g = nl.grid
        wet = (np.diff(nl.start[:g.ncells + 1]) > 0).reshape(tuple(g.shape))
        for axis in range(wet.ndim):
            grown = wet.copy()
            lo = [slice(None)] * wet.ndim
            hi = [slice(None)] * wet.ndim
            lo[axis], hi[axis] = slice(None, -1), slice(1, None)
            grown[tuple(lo)] |= wet[tuple(hi)]
            grown[tuple(hi)] |= wet[tuple(lo)]
            wet = grown
        return wet.reshape(-1).view(np.uint8)

    def rebuild(self, n_fluid, n_active, p, nl, skin):
        """After the particles are sorted (by the NeighbourList nl, with ZBINS slices a cell): each ghost's
        fluid neighbours within the kernel's reach plus half the skin, the whole skin for a piston's (no
        particle, piston included, moves half the skin before the next rebuild), and the BLOCKS runs of rows
        of about equal work. Each row has room for its count at
        the last layout plus a half (at least 32), so that one scan does (a quarter and 16 re-laid 3 of 9
        rebuilds of a flowing 3D dam break); a row that outgrew its room makes a second scan, with every
        row's room laid out anew."""
        if self.compiled is None:
            self.compiled = _compile(self.kernel, p.dim, self.first_order)
            self.runs, self.sides = self._runs(nl.grid)
        nb = n_active - n_fluid
        if self.count.shape[0] != nb:  # the work of each row is not known yet: equal shares
            self.count = np.zeros(nb, np.int64)
            self.bounds[:] = n_fluid + (nb * np.arange(BLOCKS + 1)) // BLOCKS
        else:  # the last rebuild's shares of work, for the rows' scans too (fluid rows may have gone since)
            self.bounds += n_fluid - self.bounds[0]
        # until the next rebuild a fluid particle moves less than half the skin, and so does a piston's
        # ghost: a fixed ghost's list needs the reach plus half the skin, a moving one's the whole skin
        reach = self.kernel.support * float(p.h[0])
        g = nl.grid
        args = (n_fluid, self.bounds, p.pos, p.normal, p.depth, p.kind, nl.zstart, nl.zbins, g.origin, g.cell,
                g.shape, g.strides, self.runs, self.sides, self._wet_cells(nl), (reach + 0.5 * skin) ** 2,
                (reach + skin) ** 2)
        if self.cap.shape[0] != nb:
            self._room(np.full(nb, 32, np.int64))
        self.compiled[0](*args, self.first, self.cap, self.nbr, self.count)
        if np.any(self.count > self.cap):
            self._room(self.count + np.maximum(self.count // 2, 32))
            self.compiled[0](*args, self.first, self.cap, self.nbr, self.count)
        self.width = int(self.count.max()) if nb else 0
        done = np.cumsum(self.count + 1)
        total = done[-1] if nb else 0
        self.bounds[:] = n_fluid + np.searchsorted(done, total * np.arange(BLOCKS + 1) / BLOCKS, side="right")

    def __call__(self, n_fluid, p, speed, rho0, hydro, gamma, velocity_mode, dry_share, wet_share, face_rho,
                 imposed):
        """Every boundary row's density (velocity with velocity_mode > 0), face density, and whether the
        ghost imposed the density (imposed)."""
        self.compiled[1](n_fluid, self.bounds, self.first, self.count, self.nbr, p.pos, p.vel, p.rho, p.mass, p.h,
                         p.normal, p.depth, p.kind, p.body, speed, rho0, hydro, gamma, velocity_mode, dry_share,
                         wet_share,
                         face_rho, imposed, self.width)


def build(kernel, first_order=True):
    """A solver's mDBC pass for this kernel, with the first-order correction or (first_order False) the
    Shepard value only (the compiled code is shared between solvers)."""
    return GhostPass(kernel, first_order)
