"""Pair terms shared by the 2D and 3D loops, as scalar functions inlined by Numba (the optional tensile
and diffusion terms are called instead, to keep the compiled loop small)."""
import math

from numba import njit

from .kernel import dshape, shape


@njit(cache=True, inline="always")
def viscosity(vdotr, hij, alpha, ci, cj, inv_d, inv_rho):
    """Monaghan artificial viscosity Pi_ij = -alpha c_ij mu_ij / rho_ij, mu_ij = h v_ij.r_ij / (r^2 + eta^2),
    eta^2 = 0.01 h^2 (eq. 11), from the reciprocals inv_d = 1/(r^2 + eta^2) and inv_rho = 1/rho_ij.

    Returns (Pi_ij, |mu_ij|). Only approaching pairs are viscous: callers pass min(v_ij . r_ij, 0), which
    gives Pi_ij = 0 and mu_ij = 0 for receding ones.
    """
    mu = hij * vdotr * inv_d
    return -alpha * 0.5 * (ci + cj) * mu * inv_rho, -mu


@njit(cache=True, inline="always")
def reciprocals(r2, hi, hj, rhoi, rhoj):
    """(r, 1/r, 1/h_ij, 1/(r^2 + eta^2), 1/rho_ij) for h_ij, rho_ij the pair means and eta^2 = 0.01 h_ij^2,
    with one division for all four reciprocals (each is the product of the others over the whole)."""
    r = math.sqrt(max(r2, 1e-24))
    hs = hi + hj
    hij = 0.5 * hs
    d = r2 + 0.01 * hij * hij
    rs = rhoi + rhoj
    a = r * d
    b = rs * hs
    t = 1.0 / (a * b)
    return r, t * d * b, 2.0 * t * a * rs, t * r * b, 2.0 * t * a * hs


@njit(cache=True)  # not inlined: an option, off by default, kept out of the hot loop's code size
def tensile(pri, prj, q, q_dp):
    """Tensile-instability term R_ij f_ij^4, f_ij = W(r)/W(dp), R_ij = R_i + R_j with R = -0.2 P/rho^2 where
    P < 0, else 0.01 P/rho^2 (Monaghan 2000), from pri = P_i/rho_i^2 and prj = P_j/rho_j^2."""
    f = shape(q) / shape(q_dp)
    f2 = f * f
    ri = -0.2 * pri if pri < 0.0 else 0.01 * pri
    rj = -0.2 * prj if prj < 0.0 else 0.01 * prj
    return (ri + rj) * f2 * f2


@njit(cache=True)  # not inlined, as tensile
def diffusion(delta, mode, hij, c0, rhoi, rhoj, mj, r2, fac, zij, rho0, g, b, gamma, both_fluid):
    """delta-SPH density diffusion: delta h c0 sum 2 (rho_j - rho_i) (r_ji . grad W)/r^2 V_j.

    mode 0: Molteni & Colagrossi (2009), fluid pairs only; mode 1: Fourtakas et al. (2019), the
    dynamic part rho - rho_hydrostatic, fluid and boundary neighbours.
    """
    if mode == 0.0 and not both_fluid:
        return 0.0
    drho = rhoj - rhoi
    if mode == 1.0:
        drho -= rho0 * ((1.0 + rho0 * g * zij / b) ** (1.0 / gamma) - 1.0)
    # r_ji . grad_i W = -fac r2, so the term is -2 drho fac V_j
    return -delta * hij * c0 * 2.0 * drho * fac * r2 / (r2 + 0.01 * hij * hij) * mj / rhoj


@njit(cache=True, inline="always")
def _pair_terms(r2, r, inv_r, ih, inv_d, inv_rho, hij, vdotr, zij, rhoi, rhoj, pri, prj, ci, cj, mi, mj, prm, norm,
                dim, both_fluid):
    """The terms both kinds of pair share, from the reciprocals of the pair: (f, cv, d_i, d_j, |mu_ij|,
    W_ij / rho_ij) with grad_i W = fac r_ij (eq. 9), f = (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij [+ R f^4]) fac
    (eq. 10), cv = fac v_ij . r_ij (eq. 13), d_i, d_j the delta-SPH diffusion of rho_i and rho_j, from
    pri = P_i/rho_i^2, prj = P_j/rho_j^2 and the sound speeds ci, cj. prm = (alpha, eps_xsph, g, delta,
    delta_mode, c0, rho0, b, gamma, tensile_on, dp); norm = alpha_D of the dimension dim."""
    alpha, g, delta, dmode, c0, rho0, b, gamma, tens_on, dp = (
        prm[0], prm[2], prm[3], prm[4], prm[5], prm[6], prm[7], prm[8], prm[9], prm[10])
    inside = 1.0 if (r2 < 4.0 * hij * hij) & (r2 >= 1e-24) else 0.0
    q = r * ih
    ihd = ih * ih if dim == 2 else ih * ih * ih
    fac = inside * norm * ihd * ih * dshape(q) * inv_r
    # approaching pairs only: with v_ij . r_ij clipped at 0, Pi_ij = 0 for receding ones
    pi_ij, mu = viscosity(min(vdotr, 0.0), hij, alpha, ci, cj, inv_d, inv_rho)
    pij = pri + prj + pi_ij
    if tens_on:
        pij += tensile(pri, prj, q, dp * ih)
    d_i = 0.0
    d_j = 0.0
    if delta > 0.0:
        d_i = diffusion(delta, dmode, hij, c0, rhoi, rhoj, mj, r2, fac, zij, rho0, g, b, gamma, both_fluid)
        d_j = diffusion(delta, dmode, hij, c0, rhoj, rhoi, mi, r2, fac, -zij, rho0, g, b, gamma, both_fluid)
    return pij * fac, fac * vdotr, d_i, d_j, inside * mu, inside * inv_rho * norm * ihd * shape(q)


@njit(cache=True, inline="always")
def boundary_pair_factors(i, j, r2, vdotr, zij, rhoi, hi, mi, mj, rho, h, prho2, csound, prm, norm, dim):
    """What the pair of fluid particle i and boundary particle j adds, evaluated once for both, with h_ij
    the mean smoothing length: (f, cv, d_i, d_j, |mu_ij|) of _pair_terms (delta-SPH: the Fourtakas
    variant only; Molteni's is between fluid particles)."""
    rhoj = rho[j]
    r, inv_r, ih, inv_d, inv_rho = reciprocals(r2, hi, h[j], rhoi, rhoj)
    f, cv, d_i, d_j, mu, _ = _pair_terms(r2, r, inv_r, ih, inv_d, inv_rho, 0.5 * (hi + h[j]), vdotr, zij, rhoi,
                                         rhoj, prho2[i], prho2[j], csound[i], csound[j], mi, mj, prm, norm, dim,
                                         False)
    return f, cv, d_i, d_j, mu


@njit(cache=True, inline="always")
def fluid_pair_factors(r2, vdotr, zij, rhoi, rhoj, pri, prj, ci, cj, h, m, prm, norm, dim):
    """What the pair of fluid particles i and j adds, evaluated once for both: _pair_terms with h_ij = h
    and m_j = m (fluid particles share them: one lattice, scene/geometry.py), including xw = W_ij / rho_ij
    for XSPH (eq. 16). Returns (f, cv, d_i, d_j, xw, |mu_ij|); one division for 1/r, 1/(r^2 + eta^2) and
    1/rho_ij, and nothing of j loaded but its state."""
    r = math.sqrt(max(r2, 1e-24))
    d = r2 + 0.01 * h * h
    rs = rhoi + rhoj
    t = 1.0 / (r * d * rs)
    f, cv, d_i, d_j, mu, xw = _pair_terms(r2, r, t * d * rs, 1.0 / h, t * r * rs, 2.0 * t * r * d, h, vdotr, zij,
                                          rhoi, rhoj, pri, prj, ci, cj, m, m, prm, norm, dim, True)
    return f, cv, d_i, d_j, xw, mu
