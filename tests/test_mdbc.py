"""mDBC (core/mdbc.py, English et al. 2022): the ghost-node interpolation against a direct evaluation
over every fluid particle, and the boundary pressures of a tank at rest against hydrostatics.

The reference is written from the paper's equations with numpy (no cell grid, no blocks): the first-
order corrected system at the ghost node x_g = x_b + 2 d_b n_b, solved with numpy's solver, the value
extrapolated back to the particle and to its face, floored at rho0, or where the system's determinant is
under the gate DET_LIMIT (and everywhere under `boundary.interpolation: shepard`) the Shepard value, which
stands at the water's centroid about the ghost, carried to the ghost and back by the Tait column's
hydrostatic column through it, (rho/rho0)^(gamma-1) linear in z; a ghost node whose Shepard sum
is under the dry share keeps the particle's dynamic density, floored at rho0, and one under the wet share
(a ghost by the free surface) gives the face its value and leaves the particle its dynamic density.
Agreement to round-off (1e-9 relative).
"""
from pathlib import Path

import numpy as np
import pytest

from sph_ros.core.kernel import KERNELS
from sph_ros.core.mdbc import DET_LIMIT
from sph_ros.core.particles import FLUID, PISTON, WALL
from sph_ros.core.solver import MDBC_DRY, MDBC_WET, Solver
from sph_ros.paths import config_dir
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup

TANK = {"name": "mdbc", "dimensions": 2, "resolution": {"dx": 0.02}, "time": {"t_end": 1.0},
        "boundary": {"method": "mdbc"},
        "tank": {"min": [0, 0], "max": [0.8, 0.5]}, "fluid": [{"min": [0, 0], "max": [0.3, 0.3]}]}
TANK_3D = {"name": "mdbc3", "dimensions": 3, "resolution": {"dx": 0.04}, "time": {"t_end": 1.0},
           "boundary": {"method": "mdbc"},
           "tank": {"min": [0, 0, 0], "max": [0.8, 0.3, 0.5]}, "fluid": [{"min": [0, 0, 0], "max": [0.3, 0.3, 0.3]}]}


def _reference(s):
    """(rho_b, face rho_b) of every active boundary row by direct evaluation (NaN face: dry ghost)."""
    p, nf, na, dim = s.p, s.n_fluid, s.n_active, s.dim
    kern = KERNELS[s.setup.scheme.kernel]
    norm = kern.norm(dim)
    xf, mf, rf, hf = p.pos[:nf], p.mass[:nf], p.rho[:nf], p.h[:nf]
    rho, face = np.maximum(p.rho[nf:na], s.setup.rho0), np.full(na - nf, np.nan)
    for k, b in enumerate(range(nf, na)):
        xg = p.pos[b] + 2.0 * p.depth[b] * p.normal[b]
        e = xf - xg
        r = np.linalg.norm(e, axis=1)
        q = r / hf
        near = q < kern.support
        if not near.any():
            continue
        e, r, q, m, v, hj = e[near], r[near], q[near], mf[near], (mf / rf)[near], hf[near]
        w = norm / hj ** dim * np.array([kern.shape(x) for x in q])
        dw = norm / hj ** (dim + 1) * np.array([kern.dshape(x) for x in q])
        grad = -(dw / np.where(r > 0, r, 1.0))[:, None] * e  # grad_g W_gj
        a = np.zeros((dim + 1, dim + 1))
        a[0, 0] = (v * w).sum()
        a[0, 1:] = (v[:, None] * e * w[:, None]).sum(axis=0)
        a[1:, 0] = (v[:, None] * grad).sum(axis=0)
        a[1:, 1:] = np.einsum("j,jd,jk->dk", v, grad, e)
        rhs = np.concatenate([[(m * w).sum()], (m[:, None] * grad).sum(axis=0)])
        if a[0, 0] < MDBC_DRY:
            continue
        if s.setup.boundary_interpolation == "first_order" and abs(np.linalg.det(a)) >= DET_LIMIT:
            sol = np.linalg.solve(a, rhs)
            back = -2.0 * p.depth[b] * p.normal[b] @ sol[1:]
            r_face, r_part = sol[0] + 0.5 * back, sol[0] + back
        else:  # Shepard: from the water's centroid along the Tait column, (rho/rho0)^(gamma-1) linear in z
            shepard, gam, rho0 = rhs[0] / a[0, 0], s.setup.gamma, s.prm.rho0
            zc = a[0, -1] / a[0, 0]  # the centroid's height over the ghost: sum V W e_z / sum V W
            dz_face, dz_part = -p.depth[b] * p.normal[b, -1] - zc, -2.0 * p.depth[b] * p.normal[b, -1] - zc
            u = (shepard / rho0) ** (gam - 1.0)
            slope = (gam - 1.0) * s.prm.g / s.prm.c0 ** 2
            r_face, r_part = (rho0 * (u - slope * dz) ** (1.0 / (gam - 1.0)) for dz in (dz_face, dz_part))
        face[k] = max(r_face, s.setup.rho0)
        if a[0, 0] >= MDBC_WET:  # else a ghost by the free surface: the particle keeps its dynamic density
            rho[k] = max(r_part, s.setup.rho0)
    return rho, face


@pytest.mark.parametrize("interpolation", ["first_order", "shepard"])
@pytest.mark.parametrize("scene,kernel", [(TANK, "cubic_spline"), (TANK, "wendland_c2"), (TANK_3D, "wendland_c2")])
def test_ghost_interpolation_matches_direct_evaluation(scene, kernel, interpolation):
    s = Solver(build_setup(load_scene(scene, [f"resolution.kernel={kernel}", "physics.density_diffusion=0.1",
                                              "physics.diffusion_variant=fourtakas",
                                              f"boundary.interpolation={interpolation}"])))
    for _ in range(30):  # a collapsing column: wet, dry and partly wet ghosts
        s.step()
    s._boundary_values()
    rho, face = _reference(s)
    nf, na = s.n_fluid, s.n_active
    wet = np.isfinite(face)
    assert wet.sum() > 20 and (~wet).sum() > 20
    assert (wet & (s.imposed[nf:na] == 0)).sum() > 5  # ghosts by the free surface: face value, dynamic density
    np.testing.assert_array_equal(np.isfinite(s.face_rho[nf:na]), wet)
    np.testing.assert_allclose(s.p.rho[nf:na], rho, rtol=1e-9)
    np.testing.assert_allclose(s.face_rho[nf:na][wet], face[wet], rtol=1e-9)


@pytest.mark.parametrize("scene", [TANK, TANK_3D, "piston flume"])
def test_ghost_lists_hold_exactly_the_fluid_within_reach(scene):
    """Right after a rebuild each ghost's list is the set of fluid particles within the kernel's reach
    plus half the skin of its node (the whole skin for a moving piston's), by brute force over every fluid
    particle (the scan skips the cells and the slices of cells out of reach), and the sort keeps each
    cell's particles in slice order."""
    if scene == "piston flume":  # walls, a beach and a piston under way
        scene = load_scene(config_dir() / "stability" / "wave_flume.yaml", ["boundary.method=mdbc"])
        steps = 300
    else:
        scene, steps = load_scene(scene), 30
    s = Solver(build_setup(scene))
    for _ in range(steps):
        s.step()
    s._rebuild()
    p, nf, na, g, nl = s.p, s.n_fluid, s.n_active, s.ghost, s.nl
    reach = s.kernel.support * p.h[0]
    ghosts = p.pos[nf:na] + 2.0 * p.depth[nf:na, None] * p.normal[nf:na]
    for r, x in enumerate(ghosts):
        near = reach + (s.skin if p.kind[nf + r] == PISTON else 0.5 * s.skin)
        d2 = ((p.pos[:nf] - x) ** 2).sum(axis=1)
        listed = g.nbr[g.first[r]:g.first[r] + g.count[r]]
        assert len(set(listed.tolist())) == len(listed)
        np.testing.assert_array_equal(np.sort(listed), np.nonzero(d2 < near ** 2)[0])
    assert (g.count > 0).sum() > 20 and (g.count == 0).sum() > 20
    z = (p.pos[:nf, -1] - nl.grid.origin[-1]) / nl.grid.cell
    within = np.clip(np.floor(z * nl.zbins) - nl.zbins * np.clip(np.floor(z), 1, None), 0, nl.zbins - 1)
    keys = nl.keys[:nf] * nl.zbins + within
    assert np.all(np.diff(keys) >= 0)


FULL_TANK = {**TANK, "fluid": [{"min": [0, 0], "max": [0.8, 0.3]}]}  # H = 0.3 m over the whole floor


def _bottom_ratios(s, rho0=1000.0, g=9.81, H=0.3):
    """P / rho0 g (H - z) at every wetted-row bottom particle away from the corners, and at its face
    point, in x order."""
    s._boundary_values()
    p, na = s.p, s.n_active
    bottom = (p.kind[:na] == WALL) & (p.area[:na] > 0) & (p.normal[:na, 1] > 0.9)
    bottom &= (p.pos[:na, 0] > 0.1) & (p.pos[:na, 0] < 0.7)
    order = np.argsort(p.pos[:na, 0][bottom])
    face_z = (p.pos[:na, 1] + p.depth[:na] * p.normal[:na, 1])[bottom]
    return ((s.pressures()[bottom] / (rho0 * g * (H - p.pos[:na, 1][bottom])))[order],
            (s.face_pressures()[bottom] / (rho0 * g * (H - face_z)))[order])


@pytest.mark.parametrize("profile", ["seed", "modern"])
def test_boundary_pressure_from_a_hydrostatic_field_is_hydrostatic(profile):
    # At t = 0 the water holds the hydrostatic density (seed eq. 17): the corrected interpolation (the
    # modern profile's) is exact for a linear density, and the Tait profile's curvature rho'' = -(6/49) rho0
    # (rho0 g / B)^2 over the 2 d_b of the extrapolation adds about 0.05 % of rho0 g H at dx = 2 cm; the
    # Shepard value (the seed's, without density diffusion) is carried along the column at rest, dP = -rho g
    # dz, where eq. 17 has dP = -rho0 g dz: over a carry of about 1.5 dx they part by g H / c0^2 = 1 % of
    # its pressure change, about 0.1 % of rho0 g H at the bed. Within 0.1 %.
    s = Solver(build_setup(load_scene(FULL_TANK, [f"physics.profile={profile}", "boundary.method=mdbc"])))
    rows, faces = _bottom_ratios(s)
    assert len(rows) > 20
    np.testing.assert_allclose(rows, 1.0, atol=1e-3)
    np.testing.assert_allclose(faces, 1.0, atol=1e-3)


@pytest.mark.parametrize("overrides", [
    pytest.param(["physics.profile=seed", "physics.mass=hydrostatic"], id="seed-hydrostatic-mass"),
    pytest.param(["physics.profile=modern"], id="modern"),
])
def test_boundary_pressure_of_a_tank_at_rest_is_hydrostatic(overrides):
    # rho0 g (H - z), averaged over 0.2-0.6 s, at every wetted-row bottom particle away from the corners
    # and at their face points, within 1 % (the figure). What a weakly compressible column settles
    # to lies above it by about g H / (2 c0^2) at the bed (0.5 % at c0 = 10 sqrt(g H)), and by 1 - M more
    # where the kernel's lattice gradient moment M falls short of 1 (Wendland C2: 0.992 at sqrt(2) dx, which
    # read +1.3 % here, 0.997 at the modern profile's 1.5 dx).
    s = Solver(build_setup(load_scene(FULL_TANK, overrides)))
    rows, faces = [], []
    while s.t < 0.6:
        s.step()
        if s.t > 0.2 and s.steps % 20 == 0:  # time mean: the start's acoustic sloshing averages out
            row, face = _bottom_ratios(s)
            rows.append(row)
            faces.append(face)
    np.testing.assert_allclose(np.mean(rows, axis=0), 1.0, atol=0.01)
    np.testing.assert_allclose(np.mean(faces, axis=0), 1.0, atol=0.01)
    assert not (s.p.kind[:s.n_fluid] != FLUID).any()


@pytest.mark.parametrize("profile", ["seed", "modern"])
def test_water_at_rest_stands_within_0_6_dx_of_the_walls(profile):
    # Issue 15: with mDBC no fluid particle stands further than 0.6 dx from a wall at rest (the lattice puts
    # the first row at dx/2; a dynamic boundary's repulsion can hold it off by up to h). Still water 0.2 m
    # deep at dx = 2 cm after 1 s: the nearest particle of every dx-wide strip along the bed and the side
    # walls, away from the corners.
    sc = load_scene(Path(__file__).resolve().parents[1] / "config" / "stability" / "still_water.yaml",
                    [f"physics.profile={profile}", "boundary.method=mdbc"])
    s = Solver(build_setup(sc))
    while s.t < 1.0:
        s.step()
    dx, length, depth = sc.resolution.dx, sc.tank.max[0], 0.2
    fluid = s.p.kind[:s.n_active] == FLUID
    x, z = s.p.pos[:s.n_active, 0][fluid], s.p.pos[:s.n_active, 1][fluid]
    strips = np.arange(2 * dx, length - 2 * dx, dx)
    bed = [z[(x > a) & (x < a + dx)].min() for a in strips]
    rows = np.arange(2 * dx, depth - 2 * dx, dx)
    left = [x[(z > a) & (z < a + dx)].min() for a in rows]
    right = [length - x[(z > a) & (z < a + dx)].max() for a in rows]
    assert max(bed + left + right) <= 0.6 * dx
