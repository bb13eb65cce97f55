"""Kernel sums of the fluid at arbitrary points, through the solver's cell grid (seed eqs. 23-26)."""
import math

from numba import njit

from ..core.digest import SOURCES_DIGEST
from ..core.eos import sound_speed
from ..core.kernel import dshape_of, shape_of
from ..core.neighbours import cell_of
from ..core.terms import viscosity

_CACHE = {}


def point_sums_of(kernel):
    """point_sums compiled for one kernel (core/kernel.py): its id, norm and support are constants (only
    numbers in the closure, so Numba's disk cache finds it again)."""
    if kernel.name in _CACHE:
        return _CACHE[kernel.name]
    kid = kernel.kid
    norms = kernel.norms
    support2 = kernel.support * kernel.support
    digest = SOURCES_DIGEST  # captured: a change to any inlined source gives new cache entries

    @njit(cache=True)
    def point_sums(points, normals, pos, vel, rho, press, mass, h, start, origin, inv_cell, shape, strides, offsets,
                   out):
        """For each point: out[:, 0] = sum m W (eq. 23), out[:, 1] = sum m/rho W, out[:, 2] = sum m/rho P W,
        out[:, 3:3+dim] = sum m/rho v W. Fluid only (the first block of the cell-sorted particles).
        When `normals` has a row per point, only fluid in front of the point, (x_j - x) . n > 0, counts
        (the water a boundary face sees, not the water behind a thin wall)."""
        if digest == 0:  # never: keeps the sources' digest in this closure's cache key
            return
        dim = pos.shape[1]
        sided = normals.shape[0] == points.shape[0]
        for p in range(points.shape[0]):
            for c in range(out.shape[1]):
                out[p, c] = 0.0
            c0, inside = cell_of(points[p], origin, inv_cell, shape, strides)
            if not inside:
                continue
            for o in offsets:
                cc = c0 + o
                for j in range(start[cc], start[cc + 1]):
                    r2 = 0.0
                    ahead = 0.0
                    for d in range(dim):
                        e = points[p, d] - pos[j, d]
                        r2 += e * e
                        if sided:
                            ahead -= e * normals[p, d]
                    if r2 >= support2 * h[j] * h[j] or (sided and ahead <= 0.0):
                        continue
                    wv = norms[dim - 1] / h[j] ** dim * shape_of(kid, math.sqrt(r2) / h[j])
                    vol = mass[j] / rho[j] * wv
                    out[p, 0] += mass[j] * wv
                    out[p, 1] += vol
                    out[p, 2] += vol * press[j]
                    for d in range(dim):
                        out[p, 3 + d] += vol * vel[j, d]

    _CACHE[kernel.name] = point_sums
    return point_sums


_PAIR_CACHE = {}


def pair_loads_of(kernel):
    """pair_loads compiled for one kernel (core/kernel.py), cached like point_sums_of."""
    if kernel.name in _PAIR_CACHE:
        return _PAIR_CACHE[kernel.name]
    kid = kernel.kid
    norms = kernel.norms
    support2 = kernel.support * kernel.support
    digest = SOURCES_DIGEST

    @njit(cache=True)
    def pair_loads(rows, pos, vel, rho, press, mass, h, alpha, rho0, c0, gamma, start, origin, inv_cell, shape,
                   strides, offsets, out):
        """The force the fluid exerts on each boundary particle b in rows through the dynamic boundary's
        pair terms of the momentum equation (seed eqs. 10-11), out[k] = sum_j m_j m_b (P_j/rho_j^2 +
        P_b/rho_b^2 + Pi_jb) grad_j W_jb, over the fluid j within the support of h_jb = (h_j + h_b)/2: minus
        the rate of the water's momentum that b causes, i.e. the load the simulated water actually feels
        from the body (boundary particles carry no momentum of their own)."""
        if digest == 0:  # never (see point_sums)
            return
        dim = pos.shape[1]
        for k in range(rows.shape[0]):
            b = rows[k]
            for d in range(dim):
                out[k, d] = 0.0
            home, inside = cell_of(pos[b], origin, inv_cell, shape, strides)
            if not inside:
                continue
            pb = press[b] / (rho[b] * rho[b])
            cb = sound_speed(rho[b], rho0, c0, gamma)
            for o in offsets:
                cc = home + o
                for j in range(start[cc], start[cc + 1]):
                    hij = 0.5 * (h[j] + h[b])
                    r2 = 0.0
                    vr = 0.0
                    for d in range(dim):
                        e = pos[j, d] - pos[b, d]
                        r2 += e * e
                        vr += e * (vel[j, d] - vel[b, d])
                    if r2 >= support2 * hij * hij or r2 < 1e-24:
                        continue
                    r = math.sqrt(r2)
                    fac = norms[dim - 1] / hij ** (dim + 1) * dshape_of(kid, r / hij) / r
                    # Monaghan viscosity (eq. 11), approaching pairs only, as in the solver's pair terms
                    visc, _ = viscosity(min(vr, 0.0), hij, alpha, sound_speed(rho[j], rho0, c0, gamma), cb,
                                        1.0 / (r2 + 0.01 * hij * hij), 2.0 / (rho[j] + rho[b]))
                    w = mass[j] * mass[b] * (press[j] / (rho[j] * rho[j]) + pb + visc) * fac
                    for d in range(dim):
                        out[k, d] += w * (pos[j, d] - pos[b, d])

    _PAIR_CACHE[kernel.name] = pair_loads
    return pair_loads
