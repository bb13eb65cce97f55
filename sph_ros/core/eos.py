"""Tait equation of state and hydrostatic initial density (seed eqs. 14 and 17)."""
import math

from numba import njit


def tait_b(c0, rho0, gamma):
    """B = c0^2 rho0 / gamma (eq. 14)."""
    return c0 * c0 * rho0 / gamma


def seed_c0(g, depth, factor=10.0):
    """Speed of sound of the seed, B = 100 g H rho0 / gamma  <=>  c0 = 10 sqrt(g H)."""
    return factor * math.sqrt(g * depth)


@njit(cache=True, inline="always")
def pressure(rho, rho0, b, gamma):
    """Tait equation P = B [(rho/rho0)^gamma - 1] (eq. 14)."""
    return b * ((rho / rho0) ** gamma - 1.0)


@njit(cache=True, inline="always")
def sound_speed(rho, rho0, c0, gamma):
    """c = c0 (rho/rho0)^((gamma-1)/2), from c^2 = dP/drho of eq. 14."""
    return c0 * (rho / rho0) ** (0.5 * (gamma - 1.0))


@njit(cache=True, inline="always")
def state(rho, rho0, b, gamma, c0):
    """(P/rho^2, c) of one particle by eq. 14; for the usual gamma = 7, x^7 and x^3 by multiplication."""
    if gamma == 7.0:
        x = rho / rho0
        x3 = x * x * x
        return b * (x3 * x3 * x - 1.0) / (rho * rho), c0 * x3
    return pressure(rho, rho0, b, gamma) / (rho * rho), sound_speed(rho, rho0, c0, gamma)


def hydrostatic_density(depth_below_surface, rho0, g, b, gamma):
    """rho = rho0 (1 + rho0 g (H - z) / B)^(1/gamma) (eq. 17); numpy-vectorised."""
    return rho0 * (1.0 + rho0 * g * depth_below_surface / b) ** (1.0 / gamma)
