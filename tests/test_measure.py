"""Measurements against cases with a known answer: water at rest started from the hydrostatic density
(seed eq. 17), so that the exact pressure field is rho0 g (H - z), and a uniform flow imposed on it.
Nothing is time-stepped: these test the measurement, not the solver (the validation runs do that)."""
import numpy as np
import pytest

from sph_ros.core.particles import PISTON, STRUCTURE
from sph_ros.core.solver import Solver
from sph_ros.measure import Measurements
from sph_ros.measure.sampler import force_profile
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup

RHO, G = 1000.0, 9.81
H = 0.5  # water depth, a multiple of every dx used here


def still_tank(dx, structures=(), wavemakers=(), gauges=(), probes=(), pressure=(), dim=2):
    lo, hi = ([0.0, 0.0], [1.1, 0.7]) if dim == 2 else ([0.0, 0.0, 0.0], [0.6, 0.3, 0.7])
    fluid_hi = [1.0, H] if dim == 2 else [0.6, 0.3, H]
    scene = {"name": "still", "dimensions": dim, "resolution": {"dx": dx, "h_over_dx": 1.3},
             "time": {"t_end": 1.0}, "tank": {"min": lo, "max": hi, "walls": ["bottom", "left"] if dim == 2 else
                                                ["bottom", "left", "right", "front", "back"]},
             "fluid": [{"min": list(lo), "max": fluid_hi}], "structures": list(structures),
             "wavemakers": list(wavemakers),
             "measurements": {"gauges": list(gauges), "probes": list(probes), "pressure_probes": list(pressure)},
             "output": {"mcap": False, "rerun": False}}
    if wavemakers:
        scene["tank"]["min"][0] = -0.3
        scene["fluid"][0]["min"][0] = -0.3
    sc = load_scene(scene)
    solver = Solver(build_setup(sc))
    return sc, solver, Measurements(sc, solver)


WALL = {"name": "wall", "min": [1.0, 0.0], "max": [1.1, 0.7], "reference_point": [1.0, 0.0]}
BOX = {"name": "box", "min": [0.4, 0.0], "max": [0.6, 0.1], "reference_point": [0.5, 0.0]}


@pytest.mark.parametrize("dx", [0.025, 0.0125])
def test_gauge_finds_the_still_surface_to_h_over_50(dx):
    # The kernel mass sum (eq. 23) of water filling z < H falls to rho0/2 at z = H (the kernel is
    # symmetric); the gauge must place the surface there to the h/50 the issue asks for.
    sc, s, m = still_tank(dx, gauges=[{"name": f"g{k}", "x": x} for k, x in enumerate((0.13, 0.5, 0.77))])
    rec = m.sample()
    h = 1.3 * dx
    for name, (_, _, eta) in rec["gauges"].items():
        assert abs(eta) < h / 50, (name, eta)


def bisected_surface(m, x, y=0.0):
    """The surface over one column as the seed states eq. 23's search: a scan at h/2 from the top, then
    bisection of the wet-to-dry step to h/100 (the reference the batched search is held to)."""
    press = m.solver.pressures()
    point = (lambda z: [x, z]) if m.dim == 2 else (lambda z: [x, y, z])
    wet = lambda z: m._sums(np.array([point(z)]), press)[0, 0] >= 0.5 * RHO
    zs = m.scan_z
    k = next((i for i, z in enumerate(zs) if wet(z)), None)
    if k is None or k == 0:
        return m.floor if k is None else zs[0]
    lo, hi = zs[k], zs[k - 1]
    while hi - lo > m.h / 100:
        lo, hi = ((0.5 * (lo + hi), hi) if wet(0.5 * (lo + hi)) else (lo, 0.5 * (lo + hi)))
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("dim", [2, 3])
def test_batched_gauges_agree_with_bisection_and_the_still_level(dim):
    # All gauges of a sample are found together (one scan, one fine grid of spacing h/128); each must be
    # within h/100 (the resolution eq. 23's search is asked for) of the one-gauge bisection, within h/50
    # of the still level H where the kernel mass sum of a half-space of water is rho0/2 (as above), and
    # at the floor over the dry wall.
    dx = 0.025
    if dim == 2:
        columns = [(0.13, 0.0), (0.5, 0.0), (0.77, 0.0), (1.05, 0.0)]  # the last: over the wall, dry
        sc, s, m = still_tank(dx, structures=[WALL], gauges=[{"name": f"g{k}", "x": x} for k, (x, _) in
                                                              enumerate(columns)])
    else:
        columns = [(0.13, 0.1), (0.3, 0.15), (0.45, 0.2)]
        sc, s, m = still_tank(dx, gauges=[{"name": f"g{k}", "x": x, "y": y} for k, (x, y) in enumerate(columns)],
                              dim=3)
    h = 1.3 * dx
    z = m.surfaces(m.gauge_columns)
    for k, (x, y) in enumerate(columns):
        assert abs(z[k] - bisected_surface(m, x, y)) <= h / 100, (k, z[k])
        if x < 1.0:
            assert abs(z[k] - H) < h / 50, (k, z[k])
        else:
            assert z[k] == m.floor


def test_gauge_is_at_the_floor_where_dry():
    sc, s, m = still_tank(0.025, structures=[WALL])
    assert m.surface(1.05) == m.floor  # over the wall, with no water above it


@pytest.mark.parametrize("dx", [0.025, 0.0125])
def test_pressure_probes_read_hydrostatic_pressure(dx):
    # Shepard interpolation (eq. 26) reproduces a linear field exactly where the kernel is full and the
    # lattice symmetric about the point; probes are kept 2h below the surface and from the walls.
    depths = [0.1, 0.2, 0.3, 0.4]
    pts = [{"name": f"p{k}", "point": [0.5, H - d]} for k, d in enumerate(depths)]
    sc, s, m = still_tank(dx, pressure=pts)
    rec = m.sample()
    for k, d in enumerate(depths):
        assert rec["pressure_probes"][f"p{k}"] == pytest.approx(RHO * G * d, rel=2e-3)


def test_velocity_probes_reproduce_a_uniform_flow_anywhere_in_the_water():
    # The Shepard normalisation (sum (m/rho) v W / sum (m/rho) W) is exact for a uniform field even where
    # the kernel is cut by the surface or a wall; an unnormalised sum would read low there.
    pts = [[0.5, 0.25], [0.5, H - 0.01], [0.02, 0.02], [0.98, 0.3]]
    sc, s, m = still_tank(0.025, probes=[{"name": f"u{k}", "point": p} for k, p in enumerate(pts)])
    u = np.array([0.3, -0.1])
    s.p.vel[:s.n_fluid] = u
    rec = m.sample()
    for k in range(len(pts)):
        np.testing.assert_allclose(rec["probes"][f"u{k}"], [u[0], 0.0, u[1]], rtol=1e-12, atol=1e-12)


def test_probe_is_nan_where_there_is_no_water():
    sc, s, m = still_tank(0.025, probes=[{"name": "air", "point": [0.5, 0.65]}])
    assert np.all(np.isnan(m.sample()["probes"]["air"][[0, 2]]))


@pytest.mark.parametrize("dx", [0.05, 0.025, 0.0125])
def test_force_and_moment_on_a_wall_are_hydrostatic(dx):
    # F_x = rho0 g H^2 / 2 per metre of width, acting at H/3: M_y about the wall's foot = rho0 g H^3 / 6.
    # The wetted row's cell-centred tributary lengths integrate the linear pressure exactly (midpoint
    # rule); what is left is the surface: the face cells within h of it read the one-sided mean of the
    # water below them, some rho0 g h over a height h, an excess O(rho0 g h^2) on rho0 g H^2 / 2, i.e.
    # (h/H)^2 relative, and 3 times that on the moment, whose arm there is H instead of H/3.
    sc, s, m = still_tank(dx, structures=[WALL])
    force, moment = m.sample()["structures_fluid_side"]["wall"]
    rel = (1.3 * dx / H) ** 2
    assert force[0] == pytest.approx(0.5 * RHO * G * H ** 2, rel=rel)
    assert moment[1] == pytest.approx(RHO * G * H ** 3 / 6, rel=4 * rel)
    assert abs(force[2]) < 1e-9 and abs(force[1]) < 1e-12


@pytest.mark.parametrize("dx", [0.05, 0.025, 0.0125])
def test_force_per_unit_height_on_a_wall_is_hydrostatic(dx):
    # f_x(z) = rho0 g (H - z) per metre of width below the surface, 0 above it (hydrostatics, dp/dz = -rho0 g).
    # One bin per row of the face (the wall's own spacing), each row's pressure a one-sided kernel average:
    # more than 2h from the bed and the surface the kernel is full and symmetric about the row, and the
    # Shepard average is exact for the linear field (the 2e-3 of the pressure probes); where the bed or
    # the surface cuts it, the water it averages lies within 2h and its centroid within h of the row,
    # so the reading is off by at most rho0 g h there (the bound of the box test below).
    sc, s, m = still_tank(dx, structures=[WALL])
    rec = m.sample()
    z = m.profile_z[0]
    f = force_profile(*m._particle_loads(STRUCTURE, 0, fluid_side=True), m.profile_edges[0])
    h = 1.3 * dx
    dz = np.diff(m.profile_edges[0])
    assert dz == pytest.approx(np.full(len(z), dx))  # 0.7 m of wall in rows of dx
    exact = RHO * G * np.maximum(H - z, 0.0)
    assert np.all(np.abs(f[:, 0] - exact) <= RHO * G * h)
    inner = (z > 2 * h) & (z < H - 2 * h)
    assert inner.sum() >= 3
    np.testing.assert_allclose(f[inner, 0], exact[inner], rtol=2e-3)
    assert np.all(f[z > H + 2 * h, 0] == 0.0)  # no water within the kernel's reach: no load
    force, _ = rec["structures_fluid_side"]["wall"]
    np.testing.assert_allclose((f * dz[:, None]).sum(axis=0), force, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("dim", [2, 3])
def test_force_profile_bins_sum_to_the_resultant_force(dim):
    # The bins partition the structure's wetted particles (top and side faces alike), so sum f dz = F exactly.
    box = BOX if dim == 2 else {"name": "box", "min": [0.2, 0.1, 0.0], "max": [0.4, 0.2, 0.1]}
    sc, s, m = still_tank(0.025, structures=[box], dim=dim)
    rec = m.sample()
    z, f = rec["structure_profiles"]["box"]
    force, _ = rec["structures"]["box"]
    assert len(z) == 4 and z[0] > 0.0 and z[-1] < 0.1  # 0.1 m in rows of 2.5 cm
    np.testing.assert_allclose((f * np.diff(m.profile_edges[0])[:, None]).sum(axis=0), force, rtol=1e-12, atol=1e-9)


def test_force_profiles_only_where_asked():
    # A run that streams its records (the messages and the CSV carry the resultants) does not make them.
    sc, s, m = still_tank(0.025, structures=[BOX])
    streaming = Measurements(sc, s, profiles=False).sample()
    assert streaming["structure_profiles"] == {} and list(m.sample()["structure_profiles"]) == ["box"]
    np.testing.assert_array_equal(streaming["structures"]["box"][0], m.sample()["structures"]["box"][0])


@pytest.mark.parametrize("dx", [0.025, 0.0125])
def test_force_on_a_submerged_box_is_the_weight_of_the_water_above_it(dx):
    # Its sides cancel and its foot, on the bed, is not wetted: F = (0, -rho0 g (H - 0.1) 0.2). The face
    # pressure is a kernel average over the water within 2h in front of the face, whose centroid lies
    # within h of it: the pressure read differs by at most rho0 g h, the force by rho0 g h x 0.2.
    sc, s, m = still_tank(dx, structures=[BOX])
    force, moment = m.sample()["structures_fluid_side"]["box"]
    exact = -RHO * G * (H - 0.1) * 0.2
    assert abs(force[2] - exact) < RHO * G * 1.3 * dx * 0.2
    assert abs(force[0]) < 2e-3 * abs(exact)  # the sides cancel, to the rounding of the lattice
    assert abs(moment[1]) < 2e-3 * abs(exact)  # symmetric about its reference point


def test_force_on_a_submerged_box_in_3d():
    box = {"name": "box", "min": [0.2, 0.1, 0.0], "max": [0.4, 0.2, 0.1], "reference_point": [0.3, 0.15, 0.0]}
    dx = 0.025
    sc, s, m = still_tank(dx, structures=[box], dim=3)
    force, moment = m.sample()["structures_fluid_side"]["box"]
    exact = -RHO * G * (H - 0.1) * 0.2 * 0.1
    assert abs(force[2] - exact) < RHO * G * 1.3 * dx * 0.2 * 0.1
    assert np.all(np.abs(force[:2]) < 5e-3 * abs(exact))  # the sides cancel, to the lattice's rounding


def test_a_dry_face_behind_a_thin_wall_carries_no_load():
    # A wall thinner than the kernel's reach (2h = 6.5 cm here, the wall 5 cm): the water in front of it
    # must not load its back face, or the net force would vanish.
    thin = {"name": "wall", "min": [1.0, 0.0], "max": [1.05, 0.7]}
    sc, s, m = still_tank(0.025, structures=[thin])
    force, _ = m.sample()["structures_fluid_side"]["wall"]
    assert force[0] == pytest.approx(0.5 * RHO * G * H ** 2, rel=0.01)


def test_piston_force_is_the_hydrostatic_thrust():
    # The water pushes the paddle back (-x) with rho0 g H^2 / 2 per metre, less the strip between the
    # floor and the piston's first row, which the bed's boundary holds: within rho0 g H dx.
    dx = 0.025
    wm = {"name": "piston", "x": 0.0, "script": {"kind": "none"}, "limits": {"stroke": 0.1}}
    sc, s, m = still_tank(dx, wavemakers=[wm])
    force = m.fluid_side_loads(PISTON, 0, np.zeros(3))[0][0]
    assert abs(force + 0.5 * RHO * G * H ** 2) < RHO * G * H * dx


def test_loads_only_count_the_body_asked_for():
    sc, s, m = still_tank(0.025, structures=[WALL, BOX])
    f_wall, _ = m.fluid_side_loads(STRUCTURE, 0, np.zeros(3))
    f_box, _ = m.fluid_side_loads(STRUCTURE, 1, np.zeros(3))
    assert f_wall[0] > 0 and abs(f_wall[2]) < 1e-9
    assert f_box[2] < 0 and abs(f_box[0]) < 2e-3 * abs(f_box[2])


# --- a vertical cylinder (a pile) ------------------------------------------------------------------
PILE_R, PILE_TOP = 0.075, 0.2  # a pile of radius 3 dx (dx = 2.5 cm) standing on the bed, 0.3 m under water
PILE = {"name": "pile", "kind": "cylinder", "center": [0.3, 0.15], "radius": PILE_R, "bottom": 0.0, "top": PILE_TOP}


@pytest.mark.parametrize("dx", [0.025, 0.0125])
def test_force_on_a_submerged_cylinder_is_the_weight_of_the_water_above_it(dx):
    # Like the submerged box: its curved face cancels, its foot on the bed is not wetted, so
    # F = (0, 0, -rho0 g (H - top) pi R^2); the face pressure is a kernel average over the water within 2h
    # in front of the face, its centroid within h of it: the pressure read is within rho0 g h, the force
    # within rho0 g h pi R^2.
    sc, s, m = still_tank(dx, structures=[PILE], dim=3)
    force, moment = m.sample()["structures_fluid_side"]["pile"]
    exact = -RHO * G * (H - PILE_TOP) * np.pi * PILE_R ** 2
    assert abs(force[2] - exact) < RHO * G * 1.3 * dx * np.pi * PILE_R ** 2
    assert np.all(np.abs(force[:2]) < 2e-3 * abs(exact))  # the curved face cancels (rings of equal pitch)
    assert np.all(np.abs(moment) < 2e-3 * abs(exact) * PILE_R)  # about its centre, on its axis


@pytest.mark.parametrize("dx", [0.025, 0.0125])
def test_pressure_on_a_cylinder_s_curved_face_is_hydrostatic(dx):
    # The horizontal pushes on the curved face cancel in the resultant; their magnitudes add up to the
    # hydrostatic thrust on it, rho0 g 2 pi R (H top - top^2 / 2) (the integral of rho0 g (H - z) over
    # 2 pi R dz from the bed to the top), each particle's pressure within rho0 g h (as above).
    sc, s, m = still_tank(dx, structures=[PILE], dim=3)
    r, fb = m._particle_loads(STRUCTURE, 0)
    thrust = np.hypot(fb[:, 0], fb[:, 1]).sum()
    exact = RHO * G * 2 * np.pi * PILE_R * (H * PILE_TOP - PILE_TOP ** 2 / 2)
    assert abs(thrust - exact) < RHO * G * 1.3 * dx * 2 * np.pi * PILE_R * PILE_TOP
    z, f = m.sample()["structure_profiles"]["pile"]
    assert len(z) == round(PILE_TOP / dx) and z[0] > 0 and z[-1] < PILE_TOP  # a bin per row of its own spacing


def test_force_on_a_cylinder_against_a_direct_sum_over_every_fluid_particle():
    # The O(N^2) reference of the face pressure (Measurements.face_pressures, through the cell grid):
    # for every wetted particle b of the pile, P_b = sum m/rho P W / max(sum m/rho W, WET_FACE) over every
    # fluid particle j in front of it ((x_j - x_b) . n_b > 0) within 2 h, summed with numpy over all pairs,
    # and F = -sum P_b A_b n_b. The two must agree to round-off.
    from sph_ros.measure.sampler import WET_FACE

    sc, s, m = still_tank(0.025, structures=[PILE], dim=3)
    p, nf, na = s.p, s.n_fluid, s.n_active
    sel = np.nonzero((p.kind[:na] == STRUCTURE) & (p.area[:na] > 0))[0]
    xb, nb, ab = p.pos[sel], p.normal[sel], p.area[sel]
    xj, hj = p.pos[:nf], p.h[:nf]
    vol = p.mass[:nf] / p.rho[:nf]
    press = s.pressures()[:nf]
    d = xj[None, :, :] - xb[:, None, :]
    r = np.sqrt((d * d).sum(axis=-1))
    q = r / hj[None, :]
    w = np.where(q < 1, 1 - 1.5 * q ** 2 + 0.75 * q ** 3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
    w = w / (np.pi * hj[None, :] ** 3)  # cubic spline, 3D normalisation 1 / (pi h^3) (eq. 9)
    ahead = (d * nb[:, None, :]).sum(axis=-1) > 0
    w = np.where(ahead, w, 0.0)
    pb = (w * (vol * press)[None, :]).sum(axis=1) / np.maximum((w * vol[None, :]).sum(axis=1), WET_FACE)
    direct = -(pb * ab)[:, None] * nb
    r3, fb = m._particle_loads(STRUCTURE, 0)
    np.testing.assert_allclose(fb, direct, rtol=1e-9, atol=1e-9 * np.abs(direct).max())
    force, _ = m.sample()["structures_fluid_side"]["pile"]
    np.testing.assert_allclose(force, direct.sum(axis=0), rtol=1e-9, atol=1e-9 * np.abs(direct).sum())


def test_loads_of_a_box_and_a_cylinder_side_by_side():
    # Each body's force counts its own particles only: the pile's and the box's weights of water above.
    box = {"name": "box", "min": [0.05, 0.05, 0.0], "max": [0.15, 0.25, 0.1]}
    sc, s, m = still_tank(0.025, structures=[box, PILE], dim=3)
    rec = m.sample()["structures_fluid_side"]
    exact_box = -RHO * G * (H - 0.1) * 0.1 * 0.2
    exact_pile = -RHO * G * (H - PILE_TOP) * np.pi * PILE_R ** 2
    assert abs(rec["box"][0][2] - exact_box) < RHO * G * 1.3 * 0.025 * 0.1 * 0.2
    assert abs(rec["pile"][0][2] - exact_pile) < RHO * G * 1.3 * 0.025 * np.pi * PILE_R ** 2


def test_resultant_moment_is_the_cross_product_sum():
    # The moment is written out component by component; it must be sum (r_b - ref) x F_b exactly.
    from sph_ros.measure.sampler import resultant

    rng = np.random.default_rng(3)
    for n in (0, 1, 40):
        r, fb, ref = rng.normal(size=(n, 3)), rng.normal(size=(n, 3)), rng.normal(size=3)
        force, moment = resultant(r, fb, ref)
        np.testing.assert_array_equal(force, fb.sum(axis=0))
        np.testing.assert_array_equal(moment, np.cross(r - ref, fb).sum(axis=0))
