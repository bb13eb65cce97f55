"""Particle-pair interactions in 3D: the same equations as pairs2d (seed eqs. 10-13, 16), z up,
with the same branch-free pair bodies (pairs in the skin get a zero gradient and weight)."""
import math

from numba import njit, prange

from .kernel import NORM_3D, dshape, shape
from .terms import diffusion, reciprocals, tensile, viscosity


@njit(cache=True, inline="always")
def _fluid_pair(i, j, xi, yi, zi, ui, vi, wi, rhoi, hi, pos, vel, rho, mass, h, prho2, csound, prm, j_fluid):
    """Contributions of neighbour j to fluid row i: (a_x, a_y, a_z, drho/dt, XSPH sum x, y, z, |mu_ij|)."""
    alpha, eps, g, delta, dmode, c0, rho0, b, gamma, tens_on, dp = (
        prm[0], prm[1], prm[2], prm[3], prm[4], prm[5], prm[6], prm[7], prm[8], prm[9], prm[10])
    dx = xi - pos[j, 0]
    dy = yi - pos[j, 1]
    dz = zi - pos[j, 2]
    r2 = dx * dx + dy * dy + dz * dz
    rhoj = rho[j]
    r, inv_r, ih, inv_d, inv_rho = reciprocals(r2, hi, h[j], rhoi, rhoj)
    hij = 0.5 * (hi + h[j])
    inside = 1.0 if (r2 < 4.0 * hij * hij) & (r2 >= 1e-24) else 0.0
    q = r * ih
    fac = inside * NORM_3D * ih * ih * ih * ih * dshape(q) * inv_r  # grad W = fac * r_ij (eq. 9)
    du = ui - vel[j, 0]
    dv = vi - vel[j, 1]
    dw = wi - vel[j, 2]
    vdotr = du * dx + dv * dy + dw * dz
    # approaching pairs only: with v_ij . r_ij clipped at 0, Pi_ij = 0 for receding ones
    pi_ij, mu = viscosity(min(vdotr, 0.0), hij, alpha, csound[i], csound[j], inv_d, inv_rho)
    pij = prho2[i] + prho2[j] + pi_ij
    if tens_on:
        pij += tensile(prho2[i], prho2[j], q, dp * ih)
    mj = mass[j]
    mf = mj * fac
    dr = mf * vdotr  # continuity, eq. 13
    if delta > 0.0:
        dr += diffusion(delta, dmode, hij, c0, rhoi, rhoj, mj, r2, fac, zi - pos[j, 2], rho0, g, b, gamma, j_fluid)
    sx = 0.0
    sy = 0.0
    sz = 0.0
    if j_fluid:  # XSPH, eq. 16 (fluid neighbours only)
        xw = inside * mj * inv_rho * NORM_3D * ih * ih * ih * shape(q)
        sx = -xw * du
        sy = -xw * dv
        sz = -xw * dw
    return -mf * pij * dx, -mf * pij * dy, -mf * pij * dz, dr, sx, sy, sz, inside * mu  # momentum, eq. 10


@njit(parallel=True, fastmath=True, cache=True)
def fluid_rates(n_fluid, pos, vel, rho, mass, h, prho2, csound, ptr, split, nbr, prm, acc, drho, xsph, dtmin):
    """prm = (alpha, eps_xsph, g, delta, delta_mode, c0, rho0, b, gamma, tensile_on, dp)."""
    eps, g = prm[1], prm[2]
    for i in prange(n_fluid):
        xi = pos[i, 0]
        yi = pos[i, 1]
        zi = pos[i, 2]
        ui = vel[i, 0]
        vi = vel[i, 1]
        wi = vel[i, 2]
        rhoi = rho[i]
        hi = h[i]
        ax = 0.0
        ay = 0.0
        az = 0.0
        dr = 0.0
        sx = 0.0
        sy = 0.0
        sz = 0.0
        mumax = 0.0
        for k in range(ptr[i], split[i]):
            fx, fy, fz, d, x, y, z, mu = _fluid_pair(i, nbr[k], xi, yi, zi, ui, vi, wi, rhoi, hi, pos, vel, rho,
                                                     mass, h, prho2, csound, prm, True)
            ax += fx
            ay += fy
            az += fz
            dr += d
            sx += x
            sy += y
            sz += z
            mumax = max(mumax, mu)
        for k in range(split[i], ptr[i + 1] - 1):
            fx, fy, fz, d, x, y, z, mu = _fluid_pair(i, nbr[k], xi, yi, zi, ui, vi, wi, rhoi, hi, pos, vel, rho,
                                                     mass, h, prho2, csound, prm, False)
            ax += fx
            ay += fy
            az += fz
            dr += d
            mumax = max(mumax, mu)
        acc[i, 0] = ax
        acc[i, 1] = ay
        acc[i, 2] = az - g
        drho[i] = dr
        xsph[i, 0] = ui + eps * sx
        xsph[i, 1] = vi + eps * sy
        xsph[i, 2] = wi + eps * sz
        amag = math.sqrt(ax * ax + ay * ay + (az - g) * (az - g))
        dtf = math.sqrt(hi / amag) if amag > 0.0 else 1e30
        dtmin[i] = min(dtf, hi / (csound[i] + mumax))  # force and CFL-viscous criteria (Monaghan 1992)


@njit(parallel=True, fastmath=True, cache=True)
def boundary_rates(n_fluid, n_active, pos, vel, rho, mass, h, ptr, nbr, prm, drho):
    """Density rate of dynamic boundary particles from their fluid neighbours (eq. 13)."""
    delta, dmode, c0, rho0, g, b, gamma = prm[3], prm[4], prm[5], prm[6], prm[2], prm[7], prm[8]
    for i in prange(n_fluid, n_active):
        xi = pos[i, 0]
        yi = pos[i, 1]
        zi = pos[i, 2]
        ui = vel[i, 0]
        vi = vel[i, 1]
        wi = vel[i, 2]
        rhoi = rho[i]
        hi = h[i]
        dr = 0.0
        for k in range(ptr[i], ptr[i + 1] - 1):
            j = nbr[k]
            dx = xi - pos[j, 0]
            dy = yi - pos[j, 1]
            dz = zi - pos[j, 2]
            r2 = dx * dx + dy * dy + dz * dz
            hs = hi + h[j]
            hij = 0.5 * hs
            inside = 1.0 if (r2 < hs * hs) & (r2 >= 1e-24) else 0.0
            r = math.sqrt(max(r2, 1e-24))
            t = 1.0 / (r * hs)  # one division for 1/r and 1/h_ij
            ih = 2.0 * t * r
            fac = inside * NORM_3D * ih * ih * ih * ih * dshape(r * ih) * t * hs
            vdotr = (ui - vel[j, 0]) * dx + (vi - vel[j, 1]) * dy + (wi - vel[j, 2]) * dz
            dr += mass[j] * vdotr * fac  # continuity, eq. 13
            if delta > 0.0 and dmode == 1.0:
                dr += diffusion(delta, dmode, hij, c0, rhoi, rho[j], mass[j], r2, fac, zi - pos[j, 2], rho0, g, b,
                                gamma, True)
        drho[i] = dr


@njit(parallel=True, fastmath=True, cache=True)
def kernel_sums(lo, hi, pos, rho, mass, h, ptr, split, nbr, fluid_only, num, den):
    """num = sum m_j W_ij (incl. self), den = sum m_j/rho_j W_ij over rows lo..hi (eqs. 12, 18);
    fluid_only: the fluid neighbours only (those a row lists before split[i]), without the self term."""
    for i in prange(lo, hi):
        w0 = NORM_3D / (h[i] * h[i] * h[i]) * shape(0.0)
        s = mass[i] * w0 if not fluid_only else 0.0
        t = mass[i] / rho[i] * w0 if not fluid_only else 0.0
        for k in range(ptr[i], split[i] if fluid_only else ptr[i + 1] - 1):
            j = nbr[k]
            dx = pos[i, 0] - pos[j, 0]
            dy = pos[i, 1] - pos[j, 1]
            dz = pos[i, 2] - pos[j, 2]
            hij = 0.5 * (h[i] + h[j])
            wv = NORM_3D / (hij * hij * hij) * shape(math.sqrt(dx * dx + dy * dy + dz * dz) / hij)
            s += mass[j] * wv
            t += mass[j] / rho[j] * wv
        num[i] = s
        den[i] = t
