"""Per-particle updates: equation of state pass, predictor-corrector advance, imposed boundary motion,
and the guards run after every step. Dimension-generic; O(N), parallel, no allocation."""
import math

import numpy as np
from numba import njit, prange

from .eos import pressure, sound_speed

OK = 0
NON_FINITE = 1
DENSITY_BAND = 2


@njit(parallel=True, cache=True)
def eos_pass(n_active, rho, rho0, b, gamma, c0, press, prho2, csound, rtens):
    """Pressure (eq. 14), P/rho^2, sound speed and the tensile-correction factor R_i (Monaghan 2000)."""
    for i in prange(n_active):
        p = pressure(rho[i], rho0, b, gamma)
        pr = p / (rho[i] * rho[i])
        press[i] = p
        prho2[i] = pr
        csound[i] = sound_speed(rho[i], rho0, c0, gamma)
        rtens[i] = 0.2 * -pr if p < 0.0 else 0.01 * pr


@njit(parallel=True, cache=True)
def advance(n_fluid, n_active, dt, pos_n, vel_n, rho_n, xsph, acc, drho, pos, vel, rho):
    """x = x^n + dt V, v = v^n + dt a, rho = rho^n + dt D: the predictor with dt/2 and, with the
    mid-step rates and the full dt, the corrector x^{n+1} = 2 x^{n+1/2} - x^n (Monaghan 1989)."""
    dim = pos.shape[1]
    for i in prange(n_active):
        rho[i] = rho_n[i] + dt * drho[i]
        if i < n_fluid:
            for d in range(dim):
                pos[i, d] = pos_n[i, d] + dt * xsph[i, d]
                vel[i, d] = vel_n[i, d] + dt * acc[i, d]


@njit(parallel=True, cache=True)
def move_pistons(n_fluid, n_active, kind, body, pos0, disp, speed, pos, vel):
    """Impose the wavemaker motion on piston particles: x = x0 + X(t), u = U(t) along x."""
    for i in prange(n_fluid, n_active):
        if kind[i] == 2:
            pos[i, 0] = pos0[i, 0] + disp[body[i]]
            vel[i, 0] = speed[body[i]]


@njit(cache=True)
def motion_bounds(n_active, pos, pos_built, vel):
    """Largest displacement since the neighbour list was built, and the largest speed."""
    dim = pos.shape[1]
    dmax = 0.0
    vmax = 0.0
    for i in range(n_active):
        d2 = 0.0
        v2 = 0.0
        for d in range(dim):
            e = pos[i, d] - pos_built[i, d]
            d2 += e * e
            v2 += vel[i, d] * vel[i, d]
        dmax = max(dmax, d2)
        vmax = max(vmax, v2)
    return math.sqrt(dmax), math.sqrt(vmax)


@njit(cache=True)
def guard(n_fluid, n_active, pos, vel, rho, kind, lo, hi, rho_lo, rho_hi):
    """Check every active particle. Fluid particles outside [lo, hi] are marked removed (kind -1).

    Returns (code, particle index, number removed): code NON_FINITE for a non-finite position,
    velocity or density, DENSITY_BAND for a density outside [rho_lo, rho_hi].
    """
    dim = pos.shape[1]
    removed = 0
    for i in range(n_active):
        r = rho[i]
        if not math.isfinite(r):
            return NON_FINITE, i, removed
        for d in range(dim):
            if not (math.isfinite(pos[i, d]) and math.isfinite(vel[i, d])):
                return NON_FINITE, i, removed
        if r < rho_lo or r > rho_hi:
            return DENSITY_BAND, i, removed
        if i < n_fluid:
            for d in range(dim):
                if pos[i, d] < lo[d] or pos[i, d] > hi[d]:
                    kind[i] = -1
                    removed += 1
                    break
    return OK, -1, removed


def min_dt(dtmin, n_fluid):
    """Smallest per-particle time-step bound (fluid rows)."""
    return float(np.min(dtmin[:n_fluid])) if n_fluid else math.inf
