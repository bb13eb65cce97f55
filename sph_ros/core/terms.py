"""Pair terms shared by the 2D and 3D loops, as scalar functions inlined into them. The kernel id, the
delta-SPH variant, the tensile switch and XSPH on or off are arguments here; the pair loops
(core/pairs2d.py) pass them as constants of their compiled code (one compilation per Scheme), so the
tests on them fold away and an option that is off leaves no code in the pair loop. Numeric parameters
come from the named record Params (core/scheme.py) at run time."""
import math

from numba import njit

from .kernel import by_name, dshape_over_r, shape_of
from .scheme import DIFFUSION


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


NO_DIFFUSION, MOLTENI, FOURTAKAS = 0, 1, 2  # delta-SPH variants (core/scheme.py DIFFUSION, in order)


def constants(scheme):
    """(kernel id, diffusion id, tensile, xsph): the compile-time constants of one Scheme's pair loops."""
    return by_name(scheme.kernel).kid, DIFFUSION.index(scheme.diffusion), bool(scheme.tensile), bool(scheme.xsph)


@njit(cache=True)  # not inlined: an option, off by default, kept out of the hot loop's code size
def tensile(pri, prj, q, q_dp, kid):
    """Tensile-instability term R_ij f_ij^4, f_ij = W(r)/W(dp), R_ij = R_i + R_j with R = -0.2 P/rho^2 where
    P < 0, else 0.01 P/rho^2 (Monaghan 2000), from pri = P_i/rho_i^2 and prj = P_j/rho_j^2."""
    f = shape_of(kid, q) / shape_of(kid, q_dp)
    f2 = f * f
    ri = -0.2 * pri if pri < 0.0 else 0.01 * pri
    rj = -0.2 * prj if prj < 0.0 else 0.01 * prj
    return (ri + rj) * f2 * f2


@njit(cache=True, inline="always")
def _pair_terms(r2, r, inv_r, ih, inv_d, inv_rho, hij, vdotr, zij, rhoi, rhoj, pri, prj, ci, cj, mi, mj, prm, norm,
                dim, both_fluid, kid, diff, tens, support2):
    """(f, cv, d_i, d_j, |mu_ij|, W_ij / rho_ij) with grad_i W = fac r_ij, f = (P_i/rho_i^2 + P_j/rho_j^2
    + Pi_ij [+ R f^4]) fac (eq. 10), cv = fac v_ij . r_ij (eq. 13), d_i, d_j the delta-SPH diffusion of
    rho_i and rho_j. kid, diff, tens, support2: the Scheme's constants (`constants`)."""
    inside = 1.0 if (r2 < support2 * hij * hij) & (r2 >= 1e-24) else 0.0
    q = r * ih
    ihd = ih * ih if dim == 2 else ih * ih * ih
    # grad_i W = fac r_ij, times gscale: 1 / the start lattice's gradient moment (resolution.gradient: lattice)
    fac = inside * prm.gscale * norm * ihd * ih * dshape_over_r(kid, q, ih, inv_r)
    # approaching pairs only: with v_ij . r_ij clipped at 0, Pi_ij = 0 for receding ones
    pi_ij, mu = viscosity(min(vdotr, 0.0), hij, prm.alpha, ci, cj, inv_d, inv_rho)
    pij = pri + prj + pi_ij
    if tens:
        pij += tensile(pri, prj, q, prm.dp * ih, kid)
    d_i = 0.0
    d_j = 0.0
    if diff == FOURTAKAS or (diff == MOLTENI and both_fluid):
        # delta-SPH: D_i += 2 delta h c0 (rho_j - rho_i - rho^H_ji) (r_ji . grad_i W) / (r^2 + eta^2) V_j
        # (Molteni & Colagrossi 2009), with r_ji . grad_i W = -fac r^2; Fourtakas et al. (2019) remove the
        # hydrostatic part, linearised: rho^H_ji = rho0 g z_ij / c0^2 (eq. 17 to first order). V_j = m_j /
        # rho_j to first order in e = rho_j / rho0 - 1, m_j (1 - e) / rho0 (off by e^2: 0.25 % at 5 %): the
        # term has no division of its own.
        drho = rhoj - rhoi
        if diff == FOURTAKAS:
            drho -= prm.hydro * zij
        psi = prm.diffuse * hij * drho * fac * r2 * inv_d
        d_i = -psi * mj * (2.0 - rhoj / prm.rho0)  # -psi V_j rho0
        d_j = psi * mi * (2.0 - rhoi / prm.rho0)
    return pij * fac, fac * vdotr, d_i, d_j, inside * mu, inside * inv_rho * norm * ihd * shape_of(kid, q)


@njit(cache=True, inline="always")
def boundary_pair_factors(i, j, r2, vdotr, zij, rhoi, hi, mi, mj, rho, h, prho2, csound, prm, norm, dim, kid, diff,
                          tens, support2):
    """What the pair of fluid particle i and boundary particle j adds, evaluated once for both, with h_ij
    the mean smoothing length: (f, cv, d_i, d_j, |mu_ij|) of _pair_terms (delta-SPH: the Fourtakas
    variant only; Molteni's is between fluid particles)."""
    rhoj = rho[j]
    r, inv_r, ih, inv_d, inv_rho = reciprocals(r2, hi, h[j], rhoi, rhoj)
    f, cv, d_i, d_j, mu, _ = _pair_terms(r2, r, inv_r, ih, inv_d, inv_rho, 0.5 * (hi + h[j]), vdotr, zij, rhoi,
                                         rhoj, prho2[i], prho2[j], csound[i], csound[j], mi, mj, prm, norm, dim,
                                         False, kid, diff, tens, support2)
    return f, cv, d_i, d_j, mu


@njit(cache=True, inline="always")
def fluid_pair_factors(r2, vdotr, zij, rhoi, rhoj, pri, prj, ci, cj, h, mi, mj, prm, norm, dim, kid, diff, tens,
                       support2):
    """What the pair of fluid particles i and j adds, evaluated once for both: _pair_terms with h_ij = h
    (fluid particles share it: one lattice, scene/geometry.py) and masses mi, mj, including xw = W_ij / rho_ij
    for XSPH (eq. 16). Returns (f, cv, d_i, d_j, xw, |mu_ij|); one division for 1/r, 1/(r^2 + eta^2) and
    1/rho_ij, and nothing of j loaded but its state and mass."""
    r = math.sqrt(max(r2, 1e-24))
    d = r2 + 0.01 * h * h
    rs = rhoi + rhoj
    t = 1.0 / (r * d * rs)
    f, cv, d_i, d_j, mu, xw = _pair_terms(r2, r, t * d * rs, 1.0 / h, t * r * rs, 2.0 * t * r * d, h, vdotr, zij,
                                          rhoi, rhoj, pri, prj, ci, cj, mi, mj, prm, norm, dim, True, kid, diff, tens,
                                          support2)
    return f, cv, d_i, d_j, xw, mu
