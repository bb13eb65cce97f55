"""Cubic spline kernel (Monaghan & Lattanzio 1985), support 2h, as in SPHysics (seed eq. 9).

Scalar functions, compiled with Numba and inlined into the pair loops.
"""
import math

from numba import njit

# alpha_D of eq. 9 without the h^-d factor, for d = 1, 2, 3.
NORM_1D = 2.0 / 3.0
NORM_2D = 10.0 / (7.0 * math.pi)
NORM_3D = 1.0 / math.pi


@njit(cache=True, inline="always")
def shape(q):
    """Dimensionless kernel shape f(q), W = alpha_D h^-d f(q) (eq. 9), written branch-free:
    f = (2 - q)_+^3 / 4 - (1 - q)_+^3, which is 1 - 3/2 q^2 + 3/4 q^3 on [0, 1) and (2 - q)^3 / 4 on [1, 2)."""
    a = max(2.0 - q, 0.0)
    b = max(1.0 - q, 0.0)
    return 0.25 * a * a * a - b * b * b


@njit(cache=True, inline="always")
def dshape(q):
    """df/dq of the kernel shape (derivative of eq. 9): -3/4 (2 - q)_+^2 + 3 (1 - q)_+^2, branch-free."""
    a = max(2.0 - q, 0.0)
    b = max(1.0 - q, 0.0)
    return 3.0 * b * b - 0.75 * a * a


@njit(cache=True)
def w(r, h, dim):
    """Kernel value W(r, h) in 1, 2 or 3 dimensions (eq. 9)."""
    q = r / h
    if dim == 1:
        return NORM_1D / h * shape(q)
    if dim == 2:
        return NORM_2D / (h * h) * shape(q)
    return NORM_3D / (h * h * h) * shape(q)


@njit(cache=True)
def dw_dr(r, h, dim):
    """Radial derivative dW/dr (eq. 9); grad W = dW/dr * r_vec / r."""
    q = r / h
    if dim == 1:
        return NORM_1D / (h * h) * dshape(q)
    if dim == 2:
        return NORM_2D / (h * h * h) * dshape(q)
    return NORM_3D / (h * h * h * h) * dshape(q)
