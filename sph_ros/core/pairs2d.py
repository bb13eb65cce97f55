"""Particle-pair interactions in 2D (x-z plane): the rates of momentum, density and position.

Fluid rows gather over their neighbour list: momentum with Monaghan artificial viscosity (seed
eqs. 10-11), continuity (eq. 13), XSPH (eq. 16), optional tensile correction (Monaghan 2000) and
delta-SPH density diffusion (Molteni & Colagrossi 2009; Fourtakas et al. 2019). Boundary rows only
evolve their density (dynamic boundary, continuity with the fluid).

The pair bodies are branch-free: a listed pair beyond 2 h_ij (inside the skin) gets a zero kernel
gradient and a zero weight instead of a test, so it adds nothing.
"""
import math

from numba import njit, prange

from .kernel import NORM_2D, dshape, shape
from .terms import diffusion, reciprocals, tensile, viscosity


@njit(cache=True, inline="always")
def _fluid_pair(i, j, xi, zi, ui, wi, rhoi, hi, pos, vel, rho, mass, h, prho2, csound, prm, j_fluid):
    """Contributions of neighbour j to fluid row i: (a_x, a_z, drho/dt, XSPH sum x, z, |mu_ij|)."""
    alpha, eps, g, delta, dmode, c0, rho0, b, gamma, tens_on, dp = (
        prm[0], prm[1], prm[2], prm[3], prm[4], prm[5], prm[6], prm[7], prm[8], prm[9], prm[10])
    dx = xi - pos[j, 0]
    dz = zi - pos[j, 1]
    r2 = dx * dx + dz * dz
    rhoj = rho[j]
    r, inv_r, ih, inv_d, inv_rho = reciprocals(r2, hi, h[j], rhoi, rhoj)
    hij = 0.5 * (hi + h[j])
    inside = 1.0 if (r2 < 4.0 * hij * hij) & (r2 >= 1e-24) else 0.0
    q = r * ih
    fac = inside * NORM_2D * ih * ih * ih * dshape(q) * inv_r  # grad W = fac * r_ij (eq. 9)
    du = ui - vel[j, 0]
    dw = wi - vel[j, 1]
    vdotr = du * dx + dw * dz
    # approaching pairs only: with v_ij . r_ij clipped at 0, Pi_ij = 0 for receding ones
    pi_ij, mu = viscosity(min(vdotr, 0.0), hij, alpha, csound[i], csound[j], inv_d, inv_rho)
    pij = prho2[i] + prho2[j] + pi_ij
    if tens_on:
        pij += tensile(prho2[i], prho2[j], q, dp * ih)
    mj = mass[j]
    mf = mj * fac
    dr = mf * vdotr  # continuity, eq. 13
    if delta > 0.0:
        dr += diffusion(delta, dmode, hij, c0, rhoi, rhoj, mj, r2, fac, zi - pos[j, 1], rho0, g, b, gamma, j_fluid)
    sx = 0.0
    sz = 0.0
    if j_fluid:  # XSPH, eq. 16 (fluid neighbours only)
        xw = inside * mj * inv_rho * NORM_2D * ih * ih * shape(q)
        sx = -xw * du
        sz = -xw * dw
    return -mf * pij * dx, -mf * pij * dz, dr, sx, sz, inside * mu  # momentum, eq. 10


@njit(parallel=True, fastmath=True, cache=True)
def fluid_rates(n_fluid, pos, vel, rho, mass, h, prho2, csound, ptr, split, nbr, prm, acc, drho, xsph, dtmin):
    """prm = (alpha, eps_xsph, g, delta, delta_mode, c0, rho0, b, gamma, tensile_on, dp)."""
    eps, g = prm[1], prm[2]
    for i in prange(n_fluid):
        xi = pos[i, 0]
        zi = pos[i, 1]
        ui = vel[i, 0]
        wi = vel[i, 1]
        rhoi = rho[i]
        hi = h[i]
        ax = 0.0
        az = 0.0
        dr = 0.0
        sx = 0.0
        sz = 0.0
        mumax = 0.0
        for k in range(ptr[i], split[i]):
            fx, fz, d, x, z, mu = _fluid_pair(i, nbr[k], xi, zi, ui, wi, rhoi, hi, pos, vel, rho, mass, h, prho2,
                                              csound, prm, True)
            ax += fx
            az += fz
            dr += d
            sx += x
            sz += z
            mumax = max(mumax, mu)
        for k in range(split[i], ptr[i + 1] - 1):
            fx, fz, d, x, z, mu = _fluid_pair(i, nbr[k], xi, zi, ui, wi, rhoi, hi, pos, vel, rho, mass, h, prho2,
                                              csound, prm, False)
            ax += fx
            az += fz
            dr += d
            mumax = max(mumax, mu)
        acc[i, 0] = ax
        acc[i, 1] = az - g
        drho[i] = dr
        xsph[i, 0] = ui + eps * sx
        xsph[i, 1] = wi + eps * sz
        amag = math.sqrt(ax * ax + (az - g) * (az - g))
        dtf = math.sqrt(hi / amag) if amag > 0.0 else 1e30
        dtmin[i] = min(dtf, hi / (csound[i] + mumax))  # force and CFL-viscous criteria (Monaghan 1992)


@njit(parallel=True, fastmath=True, cache=True)
def boundary_rates(n_fluid, n_active, pos, vel, rho, mass, h, ptr, nbr, prm, drho):
    """Density rate of dynamic boundary particles from their fluid neighbours (eq. 13)."""
    delta, dmode, c0, rho0, g, b, gamma = prm[3], prm[4], prm[5], prm[6], prm[2], prm[7], prm[8]
    for i in prange(n_fluid, n_active):
        xi = pos[i, 0]
        zi = pos[i, 1]
        ui = vel[i, 0]
        wi = vel[i, 1]
        rhoi = rho[i]
        hi = h[i]
        dr = 0.0
        for k in range(ptr[i], ptr[i + 1] - 1):
            j = nbr[k]
            dx = xi - pos[j, 0]
            dz = zi - pos[j, 1]
            r2 = dx * dx + dz * dz
            hs = hi + h[j]
            hij = 0.5 * hs
            inside = 1.0 if (r2 < hs * hs) & (r2 >= 1e-24) else 0.0
            r = math.sqrt(max(r2, 1e-24))
            t = 1.0 / (r * hs)  # one division for 1/r and 1/h_ij
            ih = 2.0 * t * r
            fac = inside * NORM_2D * ih * ih * ih * dshape(r * ih) * t * hs
            vdotr = (ui - vel[j, 0]) * dx + (wi - vel[j, 1]) * dz
            dr += mass[j] * vdotr * fac  # continuity, eq. 13
            if delta > 0.0 and dmode == 1.0:
                dr += diffusion(delta, dmode, hij, c0, rhoi, rho[j], mass[j], r2, fac, zi - pos[j, 1], rho0, g, b,
                                gamma, True)
        drho[i] = dr


@njit(parallel=True, fastmath=True, cache=True)
def kernel_sums(lo, hi, pos, rho, mass, h, ptr, split, nbr, fluid_only, num, den):
    """num = sum m_j W_ij (incl. self), den = sum m_j/rho_j W_ij over rows lo..hi (eqs. 12, 18);
    fluid_only: the fluid neighbours only (those a row lists before split[i]), without the self term."""
    for i in prange(lo, hi):
        w0 = NORM_2D / (h[i] * h[i]) * shape(0.0)
        s = mass[i] * w0 if not fluid_only else 0.0
        t = mass[i] / rho[i] * w0 if not fluid_only else 0.0
        for k in range(ptr[i], split[i] if fluid_only else ptr[i + 1] - 1):
            j = nbr[k]
            dx = pos[i, 0] - pos[j, 0]
            dz = pos[i, 1] - pos[j, 1]
            hij = 0.5 * (h[i] + h[j])
            wv = NORM_2D / (hij * hij) * shape(math.sqrt(dx * dx + dz * dz) / hij)
            s += mass[j] * wv
            t += mass[j] / rho[j] * wv
        num[i] = s
        den[i] = t
