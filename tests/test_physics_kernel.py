"""Cubic spline kernel (seed eq. 9): unit integral and consistent gradient in 1D, 2D and 3D."""
import math

import numpy as np
import pytest

from sph_ros.core.kernel import dw_dr, w

H = 0.1


def _grid(dim, n=200):
    """Midpoint quadrature over the cube [-2h, 2h]^dim (the kernel's support)."""
    x = (np.arange(n) + 0.5) / n * 4 * H - 2 * H
    pts = np.stack(np.meshgrid(*[x] * dim, indexing="ij"), axis=-1).reshape(-1, dim)
    return pts, (4 * H / n) ** dim


@pytest.mark.parametrize("dim,n", [(1, 4000), (2, 400), (3, 120)])
def test_kernel_integrates_to_one(dim, n):
    pts, dv = _grid(dim, n)
    r = np.linalg.norm(pts, axis=1)
    total = sum(w(ri, H, dim) for ri in r) * dv
    assert total == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("dim,n", [(1, 4000), (2, 300), (3, 80)])
def test_gradient_is_consistent(dim, n):
    """int grad W dV = 0 and int x (x) grad W dV = -I: a linear field's gradient is reproduced."""
    pts, dv = _grid(dim, n)
    r = np.linalg.norm(pts, axis=1)
    g = np.array([dw_dr(ri, H, dim) / ri if ri > 0 else 0.0 for ri in r])[:, None] * pts
    assert np.abs(g.sum(axis=0) * dv).max() < 1e-3 / H
    moment = pts.T @ g * dv
    np.testing.assert_allclose(moment, -np.eye(dim), atol=1e-3)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_derivative_matches_finite_difference(dim):
    for r in np.linspace(0.01, 1.99, 37) * H:
        e = 1e-7
        fd = (w(r + e, H, dim) - w(r - e, H, dim)) / (2 * e)
        assert dw_dr(r, H, dim) == pytest.approx(fd, rel=1e-5, abs=1e-6 / H ** (dim + 1))


def test_support_is_two_h():
    assert w(2.0 * H, H, 2) == 0.0 and w(1.999 * H, H, 2) > 0.0
    assert w(0.0, H, 2) == pytest.approx(10.0 / (7.0 * math.pi * H * H))
