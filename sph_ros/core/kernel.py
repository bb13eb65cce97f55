"""Smoothing kernels: the cubic spline of SPHysics (Monaghan & Lattanzio 1985, seed eq. 9) and the
Wendland C2 kernel (Wendland 1995), both W = alpha_D h^-d f(q), q = r/h.

Each kernel owns its support radius, `support` in units of h: every cut-off, cell size and skin in the
program is `kernel.support * h`. The shape functions are scalar, branch-free, compiled with Numba
and inlined into the pair loops, which are compiled per kernel (core/pairs2d.py): the kernel id is a
constant there, so shape_of's test on it folds away.
"""
import math
from dataclasses import dataclass

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def cubic_shape(q):
    """Cubic spline f(q) (eq. 9), branch-free: f = (2 - q)_+^3 / 4 - (1 - q)_+^3, i.e.
    1 - 3/2 q^2 + 3/4 q^3 on [0, 1) and (2 - q)^3 / 4 on [1, 2)."""
    a = max(2.0 - q, 0.0)
    b = max(1.0 - q, 0.0)
    return 0.25 * a * a * a - b * b * b


@njit(cache=True, inline="always")
def cubic_dshape(q):
    """df/dq of the cubic spline (derivative of eq. 9): -3/4 (2 - q)_+^2 + 3 (1 - q)_+^2."""
    a = max(2.0 - q, 0.0)
    b = max(1.0 - q, 0.0)
    return 3.0 * b * b - 0.75 * a * a


@njit(cache=True, inline="always")
def wendland_shape(q):
    """Wendland C2 f(q) = (1 - q/2)_+^4 (2 q + 1) on [0, 2] (Wendland 1995; the form of DualSPHysics)."""
    a = max(1.0 - 0.5 * q, 0.0)
    a2 = a * a
    return a2 * a2 * (2.0 * q + 1.0)


@njit(cache=True, inline="always")
def wendland_dshape(q):
    """df/dq of the Wendland C2 kernel: -5 q (1 - q/2)_+^3."""
    a = max(1.0 - 0.5 * q, 0.0)
    return -5.0 * q * a * a * a


CUBIC, WENDLAND = 0, 1  # kernel ids: compile-time constants of the pair loops


@njit(cache=True, inline="always")
def shape_of(kid, q):
    """f(q) of kernel kid; kid is a compile-time constant where this is inlined, so the test folds away."""
    if kid == WENDLAND:
        return wendland_shape(q)
    return cubic_shape(q)


@njit(cache=True, inline="always")
def dshape_of(kid, q):
    """df/dq of kernel kid (see shape_of)."""
    if kid == WENDLAND:
        return wendland_dshape(q)
    return cubic_dshape(q)


@njit(cache=True, inline="always")
def dshape_over_r(kid, q, ih, inv_r):
    """(df/dq) / r, what grad W = alpha_D h^-d h^-1 (df/dq) r_vec / r needs. For Wendland C2 it is
    -5 (1 - q/2)_+^3 / h (df/dq = -5 q (1 - q/2)^3 and q / r = 1 / h), with no 1/r: the pair loops
    then compute no 1/r at all."""
    if kid == WENDLAND:
        a = max(1.0 - 0.5 * q, 0.0)
        return -5.0 * a * a * a * ih
    return cubic_dshape(q) * inv_r


@dataclass(frozen=True)
class Kernel:
    """A kernel: its name, support radius (units of h), alpha_D per dimension (without h^-d), and its
    compiled shape f(q) and derivative df/dq."""

    name: str
    kid: int  # CUBIC or WENDLAND
    support: float
    norms: tuple  # alpha_D for d = 1, 2, 3
    shape: object
    dshape: object

    def norm(self, dim):
        return self.norms[dim - 1]

    def w(self, r, h, dim):
        """W(r, h) in dim dimensions (Python scalar; for set-up, tests and measurements off the hot path)."""
        return self.norm(dim) / h ** dim * self.shape(r / h)

    def dw_dr(self, r, h, dim):
        """Radial derivative dW/dr; grad W = dW/dr r_vec / r."""
        return self.norm(dim) / h ** (dim + 1) * self.dshape(r / h)

    def gradient_moment(self, offsets, volume, h):
        """The gradient moment of a particle's neighbours at `offsets` (x_j - x_i, each of `volume`): the mean
        diagonal entry of sum_j V x_ji (grad_i W_ij)^T, which is 1 where the discrete gradient
        sum_j V (f_j - f_i) grad_i W_ij of a linear f is exact (Quinlan, Basa & Lastiwka 2006)."""
        offsets = np.asarray(offsets, float)
        r = np.linalg.norm(offsets, axis=1)
        near = (r > 0.0) & (r < self.support * h)
        e, r = offsets[near], r[near]
        dim = offsets.shape[1]
        dw = np.array([self.dw_dr(x, h, dim) for x in r])
        # x_ji = e and grad_i W_ij = -dW/dr e / r, so each diagonal entry is -sum V e_d^2 dW/dr / r
        return float(-(volume * (e * e).sum(axis=1) * dw / r).sum() / dim)


CUBIC_SPLINE = Kernel("cubic_spline", CUBIC, 2.0, (2.0 / 3.0, 10.0 / (7.0 * math.pi), 1.0 / math.pi),
                      cubic_shape, cubic_dshape)
WENDLAND_C2 = Kernel("wendland_c2", WENDLAND, 2.0, (0.75, 7.0 / (4.0 * math.pi), 21.0 / (16.0 * math.pi)),
                     wendland_shape, wendland_dshape)
KERNELS = {k.name: k for k in (CUBIC_SPLINE, WENDLAND_C2)}


def by_name(name):
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(f"unknown kernel {name!r}; one of {', '.join(KERNELS)}") from None
