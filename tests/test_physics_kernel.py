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


@pytest.mark.parametrize("kernel,h_over_dx", [("cubic_spline", 1.3), ("wendland_c2", 1.5), ("wendland_c2", 2 ** 0.5)])
@pytest.mark.parametrize("dim", [2, 3])
def test_the_lattice_gradient_is_exact_for_a_linear_field(kernel, h_over_dx, dim):
    # resolution.gradient: lattice divides grad W by the start lattice's gradient moment M (Quinlan, Basa &
    # Lastiwka 2006: on a lattice the SPH gradient of a linear field is M times the exact one, M != 1): then
    # sum_j V (f_j - f_i) grad_i W_ij of f = a . x is a on that lattice, to round-off, where the kernel's own
    # gradient is off by 1 - M (0.3 % for Wendland C2 at 1.5 dx in 2D, 1.1 % for the cubic spline at 1.3 dx).
    from sph_ros.scene.derived import gradient_scale
    from sph_ros.scene.faces import lattice as fill
    from sph_ros.scene.loader import load_scene

    dx = 0.01
    box = [0.6] * dim
    scene = {"name": "lattice", "dimensions": dim, "resolution": {"dx": dx, "kernel": kernel, "h_over_dx": h_over_dx,
                                                                  "gradient": "lattice"},
             "time": {"t_end": 0.1}, "tank": {"min": [0.0] * dim, "max": box},
             "fluid": [{"min": [0.0] * dim, "max": box}]}
    scale = gradient_scale(load_scene(scene))
    kern, h = KERNELS[kernel], h_over_dx * dx
    pts = fill(np.zeros(dim), np.full(dim, 0.2), dx, False)
    xi = pts[np.argmin(np.linalg.norm(pts - 0.1, axis=1))]
    a = np.array([0.7, -1.9, 0.4][:dim])
    e = xi - pts  # x_i - x_j
    r = np.linalg.norm(e, axis=1)
    near = (r > 0) & (r < kern.support * h)
    grad = np.array([kern.dw_dr(x, h, dim) / x for x in r[near]])[:, None] * e[near]  # grad_i W_ij
    plain = (dx ** dim * ((pts[near] - xi) @ a)[:, None] * grad).sum(axis=0)
    moment = plain @ a / (a @ a)
    assert abs(moment - 1.0) > 5e-4  # the kernel's own gradient is not exact on the lattice
    assert scale == pytest.approx(1.0 / moment, rel=1e-12)
    np.testing.assert_allclose(scale * plain, a, rtol=1e-10)
