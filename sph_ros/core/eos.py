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


def hydrostatic_density(depth_below_surface, rho0, g, b, gamma):
    """rho = rho0 (1 + rho0 g (H - z) / B)^(1/gamma) (eq. 17); numpy-vectorised."""
    return rho0 * (1.0 + rho0 * g * depth_below_surface / b) ** (1.0 / gamma)
