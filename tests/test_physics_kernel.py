"""The kernels, cubic spline (seed eq. 9) and Wendland C2 (Wendland 1995): unit integral, consistent
gradient, zero beyond the support radius, in 1D, 2D and 3D."""
import math

import numpy as np
import pytest

from sph_ros.core.kernel import CUBIC_SPLINE, KERNELS, WENDLAND_C2

H = 0.1
ALL = pytest.mark.parametrize("kern", list(KERNELS.values()), ids=list(KERNELS))


def _grid(dim, n=200):
    """Midpoint quadrature over the cube [-2h, 2h]^dim (the kernel's support)."""
    x = (np.arange(n) + 0.5) / n * 4 * H - 2 * H
    pts = np.stack(np.meshgrid(*[x] * dim, indexing="ij"), axis=-1).reshape(-1, dim)
    return pts, (4 * H / n) ** dim


@ALL
@pytest.mark.parametrize("dim,n", [(1, 4000), (2, 400), (3, 120)])
def test_kernel_integrates_to_one(kern, dim, n):
    pts, dv = _grid(dim, n)
    r = np.linalg.norm(pts, axis=1)
    total = sum(kern.w(ri, H, dim) for ri in r) * dv
    assert total == pytest.approx(1.0, abs=1e-3)


@ALL
@pytest.mark.parametrize("dim,n", [(1, 4000), (2, 300), (3, 80)])
def test_gradient_is_consistent(kern, dim, n):
    """int grad W dV = 0 and int x (x) grad W dV = -I: a linear field's gradient is reproduced."""
    pts, dv = _grid(dim, n)
    r = np.linalg.norm(pts, axis=1)
    g = np.array([kern.dw_dr(ri, H, dim) / ri if ri > 0 else 0.0 for ri in r])[:, None] * pts
    assert np.abs(g.sum(axis=0) * dv).max() < 1e-3 / H
    moment = pts.T @ g * dv
    np.testing.assert_allclose(moment, -np.eye(dim), atol=1e-3)


@ALL
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_derivative_matches_finite_difference(kern, dim):
    for r in np.linspace(0.01, 1.99, 37) * H:
        e = 1e-7
        fd = (kern.w(r + e, H, dim) - kern.w(r - e, H, dim)) / (2 * e)
        assert kern.dw_dr(r, H, dim) == pytest.approx(fd, rel=1e-5, abs=1e-6 / H ** (dim + 1))


@ALL
def test_nothing_beyond_the_support_radius(kern):
    rq = kern.support * H
    for dim in (1, 2, 3):
        assert kern.w(rq, H, dim) == 0.0 and kern.w(1.5 * rq, H, dim) == 0.0 and kern.w(0.999 * rq, H, dim) > 0.0
        assert kern.dw_dr(rq, H, dim) == 0.0 and kern.dw_dr(1.5 * rq, H, dim) == 0.0


def test_central_values_are_the_published_ones():
    assert CUBIC_SPLINE.w(0.0, H, 2) == pytest.approx(10.0 / (7.0 * math.pi * H * H))  # eq. 9
    assert WENDLAND_C2.w(0.0, H, 2) == pytest.approx(7.0 / (4.0 * math.pi * H * H))  # alpha_D = 7/(4 pi h^2)
    assert WENDLAND_C2.w(0.0, H, 3) == pytest.approx(21.0 / (16.0 * math.pi * H ** 3))
