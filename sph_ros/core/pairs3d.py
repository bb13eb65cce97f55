"""Particle-pair interactions in 3D (z up): the rates of momentum, density and position, with the same
equations and structure as pairs2d.

Each pair is evaluated once, from the fluid row that lists it (core/neighbours.py: a half list), and
added to both particles: momentum with Monaghan artificial viscosity (seed eqs. 10-11), continuity
(eq. 13), XSPH (eq. 16), optional tensile correction (Monaghan 2000) and delta-SPH density diffusion
(Molteni & Colagrossi 2009; Fourtakas et al. 2019). Boundary particles (dynamic boundary) only take
the density rate. The rows run tile by tile (core/neighbours.py), the tiles of one colour in
parallel and the four colours in turn, so the writes to the neighbour j never race.

The pair loops are compiled per Scheme (`build`): the kernel, the delta-SPH variant, the tensile
switch and XSPH on or off are constants of the compiled code. The pair bodies are branch-free: a
listed pair beyond the kernel's support (inside the skin) gets a zero kernel gradient and a zero
weight instead of a test, so it adds nothing.
"""
import math
from types import SimpleNamespace

import numpy as np
from numba import njit, prange

from .digest import SOURCES_DIGEST
from .eos import state
from .kernel import by_name, shape_of
from .neighbours import ONE, THREE, TWO, rows_flat
from .terms import boundary_pair_factors, constants, fluid_pair_factors

_CACHE = {}


@njit(cache=True, inline="always")
def _row(i, x, v, rho, mass, h, prho2, csound, ptr, split, cnt, nbr, prm, acc, drho, xsph, mumax, norm, kid, diff, tens,
         xs, support2):
    """Add every pair of fluid row i to i and to its neighbours: acc and xsph get the sums of eqs. 10 and
    16 (without gravity and the eps factor), drho eq. 13, mumax the largest |mu_ij| of each particle.
    x, v, acc, xsph are the (n, 3) arrays flattened and j is unsigned, as in pairs2d."""
    a = 3 * i
    xi = x[a]
    yi = x[a + 1]
    zi = x[a + 2]
    ui = v[a]
    vi = v[a + 1]
    wi = v[a + 2]
    rhoi = rho[i]
    hi = h[i]
    mi = mass[i]
    pri = prho2[i]
    ci = csound[i]
    ax = 0.0
    ay = 0.0
    az = 0.0
    dr = 0.0
    sx = 0.0
    sy = 0.0
    sz = 0.0
    mu_i = 0.0
    for k in range(ptr[i], split[i]):
        j = np.uint64(nbr[k])
        b = THREE * j
        dx = xi - x[b]
        dy = yi - x[b + ONE]
        dz = zi - x[b + TWO]
        du = ui - v[b]
        dv = vi - v[b + ONE]
        dw = wi - v[b + TWO]
        mj = mass[j]  # fluid particles share h, not always m (physics.mass)
        f, cv, di, dj, xw, mu = fluid_pair_factors(dx * dx + dy * dy + dz * dz, du * dx + dv * dy + dw * dz, dz, rhoi,
                                                   rho[j], pri, prho2[j], ci, csound[j], hi, mi, mj, prm, norm, 3,
                                                   kid, diff, tens, support2)
        ax -= mj * f * dx  # momentum, eq. 10: grad_i W = fac r_ij, grad_j W = -fac r_ij
        ay -= mj * f * dy
        az -= mj * f * dz
        acc[b] += mi * f * dx
        acc[b + ONE] += mi * f * dy
        acc[b + TWO] += mi * f * dz
        dr += mj * cv + di  # continuity, eq. 13 (v_ij . grad_i W = v_ji . grad_j W)
        drho[j] += mi * cv + dj
        if xs:  # XSPH, eq. 16
            sx -= mj * xw * du
            sy -= mj * xw * dv
            sz -= mj * xw * dw
            xsph[b] += mi * xw * du
            xsph[b + ONE] += mi * xw * dv
            xsph[b + TWO] += mi * xw * dw
        mu_i = max(mu_i, mu)
        mumax[j] = max(mumax[j], mu)
    for k in range(split[i], ptr[i] + cnt[i]):
        j = np.uint64(nbr[k])
        b = THREE * j
        dx = xi - x[b]
        dy = yi - x[b + ONE]
        dz = zi - x[b + TWO]
        mj = mass[j]
        vdotr = (ui - v[b]) * dx + (vi - v[b + ONE]) * dy + (wi - v[b + TWO]) * dz
        f, cv, di, dj, mu = boundary_pair_factors(i, j, dx * dx + dy * dy + dz * dz, vdotr, dz, rhoi, hi, mi, mj, rho,
                                                  h, prho2, csound, prm, norm, 3, kid, diff, tens, support2)
        ax -= mj * f * dx
        ay -= mj * f * dy
        az -= mj * f * dz
        dr += mj * cv + di
        drho[j] += mi * cv + dj  # the dynamic boundary's continuity, eq. 13
        mu_i = max(mu_i, mu)
    acc[a] += ax
    acc[a + 1] += ay
    acc[a + 2] += az
    drho[i] += dr
    if xs:
        xsph[a] += sx
        xsph[a + 1] += sy
        xsph[a + 2] += sz
    mumax[i] = max(mumax[i], mu_i)


def build(scheme):
    """The 3D pair loops of one Scheme (core/scheme.py), compiled once per Scheme (and cached on disk):
    a namespace with rates and kernel_sums. The closures capture only the Scheme's constants (numbers),
    so Numba's cache key is the same in every process."""
    if scheme in _CACHE:
        return _CACHE[scheme]
    kern = by_name(scheme.kernel)
    kid, diff, tens, xs = constants(scheme)
    norm = kern.norm(3)
    support2 = kern.support * kern.support
    digest = SOURCES_DIGEST  # captured: a change to any inlined source gives new cache entries

    @njit(parallel=True, fastmath=True, cache=True)
    def rates(n_fluid, n_active, seg_lo, seg_hi, bins, pos, vel, rho, mass, h, prho2, csound, ptr, split, cnt, nbr, prm,
              acc, drho, xsph, dtmin):
        """P/rho^2 and the sound speed of every active particle (eq. 14), then acc, drho and the XSPH velocity
        of every fluid particle, drho of every boundary particle, and the per-particle time-step bound
        dtmin; returns the smallest bound of a fluid particle. prm is a Params record (core/scheme.py).
        With XSPH off xsph is not written: the solver passes the velocities themselves."""
        if digest == 0:  # never: keeps the sources' digest in this closure's cache key
            return 0.0
        x, v, af, sf = rows_flat(pos), rows_flat(vel), rows_flat(acc), rows_flat(xsph)
        eps, g = prm.eps_xsph, prm.g
        for i in prange(n_active):
            prho2[i], csound[i] = state(rho[i], prm.rho0, prm.b, prm.gamma, prm.c0)
            for d in range(3):
                acc[i, d] = 0.0
                if xs:
                    xsph[i, d] = 0.0
            drho[i] = 0.0
            dtmin[i] = 0.0  # the largest |mu_ij| until the last pass
        for colour in range(4):
            for t in prange(bins.shape[1] - 1):
                for sg in range(bins[colour, t], bins[colour, t + 1]):
                    for i in range(seg_lo[sg], seg_hi[sg]):
                        _row(i, x, v, rho, mass, h, prho2, csound, ptr, split, cnt, nbr, prm, af, drho, sf, dtmin, norm,
                             kid, diff, tens, xs, support2)
        bound = math.inf
        for i in prange(n_fluid):
            hi = h[i]
            acc[i, 2] -= g
            if xs:
                for d in range(3):
                    xsph[i, d] = vel[i, d] + eps * xsph[i, d]
            amag = math.sqrt(acc[i, 0] * acc[i, 0] + acc[i, 1] * acc[i, 1] + acc[i, 2] * acc[i, 2])
            dtf = math.sqrt(hi / amag) if amag > 0.0 else 1e30
            dtmin[i] = min(dtf, hi / (csound[i] + dtmin[i]))  # force and CFL-viscous criteria (Monaghan 1992)
            bound = min(bound, dtmin[i])
        return bound


    @njit(parallel=True, fastmath=True, cache=True)
    def kernel_sums(n_fluid, n_active, seg_lo, seg_hi, bins, pos, rho, mass, h, ptr, split, cnt, nbr, num, den):
        """num = sum m_j W_ij, den = sum m_j/rho_j W_ij (eqs. 12, 18): over all neighbours and the particle
        itself for fluid rows, over the fluid neighbours only for boundary rows."""
        if digest == 0:  # never (see rates)
            return
        for i in prange(n_active):
            w0 = norm / (h[i] * h[i] * h[i]) * shape_of(kid, 0.0) if i < n_fluid else 0.0
            num[i] = mass[i] * w0
            den[i] = mass[i] / rho[i] * w0
        for colour in range(4):
            for t in prange(bins.shape[1] - 1):
                for sg in range(bins[colour, t], bins[colour, t + 1]):
                    for i in range(seg_lo[sg], seg_hi[sg]):
                        for k in range(ptr[i], ptr[i] + cnt[i]):
                            j = nbr[k]
                            dx = pos[i, 0] - pos[j, 0]
                            dy = pos[i, 1] - pos[j, 1]
                            dz = pos[i, 2] - pos[j, 2]
                            hij = 0.5 * (h[i] + h[j])
                            wv = norm / (hij * hij * hij) * shape_of(kid, math.sqrt(dx * dx + dy * dy + dz * dz) / hij)
                            num[i] += mass[j] * wv
                            den[i] += mass[j] / rho[j] * wv
                            num[j] += mass[i] * wv
                            den[j] += mass[i] / rho[i] * wv

    out = SimpleNamespace(rates=rates, kernel_sums=kernel_sums)
    _CACHE[scheme] = out
    return out
