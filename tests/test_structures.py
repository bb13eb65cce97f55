"""Structures as kinds with their own geometry (scene/structures.py): the box and the vertical cylinder
answer bbox, contains, surface, volume, planes and boundary the same way, the particle builder and the
penetration guard use them, and the solver's pair loop with a cylinder agrees with a direct O(N^2)
evaluation (as tests/test_core_pairs.py does for the tank)."""
import math
from pathlib import Path

import numpy as np
import pytest

import sph_ros
from sph_ros.core.particles import FLUID, STRUCTURE
from sph_ros.core.solver import Solver
from sph_ros.scene import SceneError, load_scene
from sph_ros.scene.geometry import build_setup
from sph_ros.scene.structures import CYLINDER_SIDES
from tests.test_core_pairs import _reference_rates

TANK3 = {"name": "pile_tank", "dimensions": 3, "resolution": {"dx": 0.025}, "time": {"t_end": 1.0},
         "tank": {"min": [0, 0, 0], "max": [0.6, 0.3, 0.5]}, "fluid": [{"min": [0, 0, 0], "max": [0.6, 0.3, 0.3]}],
         "output": {"mcap": False, "rerun": False}}
PILE = {"name": "pile", "kind": "cylinder", "center": [0.3, 0.15], "radius": 0.075, "bottom": 0.0, "top": 0.4}


def _scene(*structures, **changes):
    doc = {**TANK3, "structures": list(structures), **changes}
    return load_scene(doc)


def test_cylinder_geometry():
    s = _scene(PILE).structures[0]
    assert type(s).__name__ == "Cylinder" and s.kind == "cylinder"
    lo, hi = s.bbox()
    np.testing.assert_allclose(lo, [0.225, 0.075, 0.0])
    np.testing.assert_allclose(hi, [0.375, 0.225, 0.4])
    assert s["min"] == lo.tolist() and s["max"] == hi.tolist()  # readable like a box's
    assert s.volume() == pytest.approx(math.pi * 0.075 ** 2 * 0.4)
    assert s.surface() == pytest.approx(2 * math.pi * 0.075 * 0.4 + 2 * math.pi * 0.075 ** 2)
    pts = np.array([[0.3, 0.15, 0.2], [0.3 + 0.074, 0.15, 0.2], [0.3 + 0.053, 0.15 + 0.053, 0.2],
                    [0.3 + 0.054, 0.15 + 0.054, 0.2], [0.3, 0.15, 0.41]])
    assert s.contains(pts).tolist() == [True, True, True, False, False]  # 0.053 * sqrt 2 < R < 0.054 * sqrt 2
    np.testing.assert_allclose(s.centre(), [0.3, 0.15, 0.2])
    assert s.z_range() == (0.0, 0.4)


def test_cylinder_boundary_areas_add_up_to_its_faces():
    # The wetted ring's tributary areas are 2 pi R h on the curved face and pi R^2 on the top (the foot on
    # the bed is not wetted), as area vectors: the horizontal parts on the curved face, the vertical on top.
    sc = _scene(PILE)
    setup = build_setup(sc)
    p = setup.particles
    sel = (p.kind == STRUCTURE) & (p.area > 0)
    av = p.area[sel][:, None] * p.normal[sel]
    assert np.hypot(av[:, 0], av[:, 1]).sum() == pytest.approx(2 * math.pi * 0.075 * 0.4, rel=1e-12)
    assert av[:, 2].sum() == pytest.approx(math.pi * 0.075 ** 2, rel=1e-12)
    np.testing.assert_allclose(av[:, :2].sum(axis=0), 0.0, atol=1e-12)  # rings of equal pitch
    pos = p.pos[p.kind == STRUCTURE]
    r = np.hypot(pos[:, 0] - 0.3, pos[:, 1] - 0.15)
    assert np.all(r < 0.075) and np.all(pos[:, 2] > 0.0) and np.all(pos[:, 2] <= 0.4)  # inside the solid
    fluid = p.pos[p.kind == FLUID]
    rf = np.hypot(fluid[:, 0] - 0.3, fluid[:, 1] - 0.15)
    assert np.all(rf > 0.075 + 0.5 * 0.025 * (1 - 1e-6)) or np.all(fluid[rf <= 0.075, 2] > 0.4)  # none inside


@pytest.mark.parametrize("layers", [2, 3])
def test_cylinder_boundary_depth_is_the_distance_behind_its_face(layers):
    # mDBC mirrors each boundary particle across its face, to x + 2 d n (core/mdbc.py): d must be the
    # distance behind the face the particle belongs to, (k + 1/2) ds for ring or row k, R - r on the
    # curved face, top - z under the top; the mirrored node then lies that far in front of the face.
    ds, R = 0.025, 0.1  # R > layers ds: the top has rings of its own inside the curved ones
    sc = _scene({**PILE, "radius": R}, resolution={"dx": ds, "boundary_layers": layers})
    p = build_setup(sc).particles
    sel = p.kind == STRUCTURE
    pos, nrm, d = p.pos[sel], p.normal[sel], p.depth[sel]
    k = d / ds - 0.5
    np.testing.assert_allclose(k, np.round(k), atol=1e-9)
    assert set(np.round(k).astype(int)) == set(range(layers))
    r = np.hypot(pos[:, 0] - 0.3, pos[:, 1] - 0.15)
    curved = np.abs(nrm[:, 2]) < 1e-12
    top = np.isclose(nrm[:, 2], 1.0)
    assert curved.sum() > 0 and top.sum() > 0 and curved.sum() + top.sum() < sel.sum()  # the rim's end rows tilt
    np.testing.assert_allclose(d[curved], R - r[curved], atol=1e-12)
    np.testing.assert_allclose(d[top], 0.4 - pos[top, 2], atol=1e-12)
    np.testing.assert_allclose(d[~(curved | top)], 0.5 * ds)  # the wetted ring's end rows
    ghost = pos + 2.0 * d[:, None] * nrm
    gr = np.hypot(ghost[:, 0] - 0.3, ghost[:, 1] - 0.15)
    np.testing.assert_allclose(gr[curved] - R, d[curved], atol=1e-12)
    np.testing.assert_allclose(ghost[top, 2] - 0.4, d[top], atol=1e-12)


def test_filled_cylinder_has_an_inside_and_a_raised_one_a_wetted_foot():
    hollow = build_setup(_scene(PILE)).particles
    filled = build_setup(_scene({**PILE, "hollow": False})).particles
    assert (filled.kind == STRUCTURE).sum() > (hollow.kind == STRUCTURE).sum()
    raised = build_setup(_scene({**PILE, "bottom": 0.1, "top": 0.25})).particles
    sel = (raised.kind == STRUCTURE) & (raised.area > 0)
    az = raised.area[sel] * raised.normal[sel][:, 2]
    assert az[az > 0].sum() == pytest.approx(math.pi * 0.075 ** 2) and az[az < 0].sum() == pytest.approx(
        -math.pi * 0.075 ** 2)  # top and foot, each pi R^2


def test_cylinder_planes_never_count_a_particle_in_front_of_its_face():
    # The penetration guard's prism is inscribed in the circle of radius R - tol: a point it holds is at
    # least tol behind the curved face; a point deeper than (R - tol) cos(pi / sides) always is held.
    s = _scene(PILE).structures[0]
    tol = s.tolerance(0.025)
    planes = s.planes(tol)
    assert len(planes) == CYLINDER_SIDES + 2
    rng = np.random.default_rng(1)
    n = 20000
    pts = np.column_stack([rng.uniform(0.2, 0.4, n), rng.uniform(0.05, 0.25, n), rng.uniform(-0.05, 0.45, n)])
    inside = np.all([pts @ n < c for n, c in planes], axis=0)
    r = np.hypot(pts[:, 0] - 0.3, pts[:, 1] - 0.15)
    assert np.all(r[inside] < 0.075 - tol) and np.all((pts[inside, 2] > tol) & (pts[inside, 2] < 0.4 - tol))
    deep = (r < (0.075 - tol) * math.cos(math.pi / CYLINDER_SIDES) - 1e-12) & (pts[:, 2] > tol + 1e-12) & (
        pts[:, 2] < 0.4 - tol - 1e-12)
    assert np.all(inside[deep]) and deep.sum() > 100


@pytest.mark.parametrize("structures, field, allowed", [
    ([PILE, {**PILE, "name": "b", "center": [0.4, 0.15]}], "structures[1]", "overlaps structures[0] 'pile'"),
    ([PILE, {"name": "b", "min": [0.36, 0.1, 0.0], "max": [0.5, 0.2, 0.1]}], "structures[1]", "overlaps"),
    ([{**PILE, "radius": 0.01}], "structures[0].radius", "at least the boundary spacing"),
    ([{**PILE, "top": -0.1}], "structures[0].top", "must exceed structures[0].bottom"),
    ([{**PILE, "center": [0.3, 0.15, 0.0]}], "structures[0].center", "expected a list of 2 numbers (x, y)"),
    ([{**PILE, "radius": 0.0}], "structures[0].radius", "expected a number in (0, 1000]"),
    ([{**PILE, "center": [0.8, 0.15]}], "structures[0]", "lies outside the domain"),
    ([{**PILE, "min": [0, 0, 0]}], "structures[0].min", "unknown field (allowed: name, hollow"),
    ([{**PILE, "kind": "sphere"}], "structures[0].kind", "'sphere' is not allowed; one of box, cylinder"),
])
def test_bad_cylinders_are_refused(structures, field, allowed):
    with pytest.raises(SceneError) as err:
        _scene(*structures)
    msgs = {f: m for f, m in err.value.problems}
    assert field in msgs and allowed in msgs[field], err.value.problems


def test_cylinder_needs_a_3d_scene():
    doc = {"name": "c2", "dimensions": 2, "resolution": {"dx": 0.02}, "time": {"t_end": 1.0},
           "tank": {"min": [0, 0], "max": [1, 0.5]}, "fluid": [{"min": [0, 0], "max": [0.3, 0.3]}],
           "structures": [{**PILE, "center": [0.6, 0.0]}]}
    with pytest.raises(SceneError, match=r"structures\[0\]\.kind: 'cylinder' needs a 3D scene"):
        load_scene(doc)


def test_pair_rates_with_a_cylinder_match_direct_evaluation():
    # The O(N^2) reference of tests/test_core_pairs.py (eqs. 9-11, 13, 16 over every pair, with numpy)
    # with a pile of its own spacing (boundary particles of another h) standing in the water.
    doc = {"name": "pairs_pile", "dimensions": 3, "resolution": {"dx": 0.04}, "time": {"t_end": 1.0},
           "tank": {"min": [0, 0, 0], "max": [0.48, 0.32, 0.4], "walls": ["bottom"]},
           "fluid": [{"min": [0, 0, 0], "max": [0.48, 0.32, 0.2]}],
           "structures": [{"name": "pile", "kind": "cylinder", "center": [0.24, 0.16], "radius": 0.07,
                           "bottom": 0.0, "top": 0.3, "dx": 0.03}]}
    s = Solver(build_setup(load_scene(doc)))
    for _ in range(20):
        s.step()
    s._rates()
    nf, na = s.n_fluid, s.n_active
    assert len(np.unique(s.p.h[nf:na])) == 2  # the pile's h differs from the bed's
    acc, drho, xsph = _reference_rates(s)  # every active row (acc and xsph meaningful for fluid rows)
    assert np.abs(s.acc[:nf] - acc[:nf]).max() < 1e-9 * np.abs(acc[:nf]).max()
    assert np.abs(s.drho[:nf] - drho[:nf]).max() < 1e-9 * np.abs(drho[:nf]).max()
    assert np.abs(s.xsph[:nf] - xsph[:nf]).max() < 1e-9 * np.abs(xsph[:nf]).max()
    assert np.abs(s.drho[nf:na] - drho[nf:na]).max() < 1e-9 * np.abs(drho[nf:na]).max()


BOXES = [  # (min, max, floor): floating and standing, 2D and 3D, extents that are and are not multiples of ds
    ([0.4, 0.1], [0.6, 0.2], 0.0), ([0.4, 0.0], [0.6, 0.1], 0.0), ([0.0, 0.1], [0.31, 0.163], 0.0),
    ([0.1, 0.1, 0.1], [0.22, 0.2, 0.3], 0.0), ([0.1, 0.1, 0.0], [0.22, 0.2, 0.3], 0.0)]


@pytest.mark.parametrize("lo, hi, floor", BOXES)
def test_box_boundary_is_one_lattice_with_each_face_area_once(lo, hi, floor):
    # Every particle lies at least half a pitch inside every face (a particle on a face sits half a spacing
    # from the water there and kicks it off), no two closer than a pitch, the wetted rows' area vectors add
    # up to each wetted face's area, and a corner's face point x + d n is the corner (even pitches).
    ds = 0.025
    box = {"name": "b", "min": lo, "max": hi}
    doc = {**TANK3, "structures": [box]} if len(lo) == 3 else {
        "name": "t2", "dimensions": 2, "resolution": {"dx": ds}, "time": {"t_end": 1.0},
        "tank": {"min": [0, 0], "max": [1.0, 0.5]}, "fluid": [{"min": [0, 0], "max": [0.3, 0.05]}],
        "structures": [box], "output": {"mcap": False, "rerun": False}}
    s = load_scene(doc).structures[0]
    (pts, nrm, area, depth, vol), = s.boundary(ds, 2, floor)
    lo, hi = np.array(lo, float), np.array(hi, float)
    pitch = (hi - lo) / np.maximum(np.rint((hi - lo) / ds), 1)
    assert np.all(pts >= lo + 0.5 * pitch - 1e-12) and np.all(pts <= hi - 0.5 * pitch + 1e-12)
    gaps = np.linalg.norm(pts[:, None] - pts[None], axis=-1) + np.eye(len(pts))
    assert gaps.min() >= pitch.min() - 1e-12
    np.testing.assert_allclose(vol, np.prod(pitch))
    vec = area[:, None] * nrm
    dim = len(lo)
    for d in range(dim):
        across = np.prod(np.delete(hi - lo, d))
        assert vec[:, d][vec[:, d] > 0].sum() == pytest.approx(across)
        standing = d == dim - 1 and lo[d] <= floor + ds
        assert -vec[:, d][vec[:, d] < 0].sum() == pytest.approx(0.0 if standing else across)
    corner = np.argmin(np.linalg.norm(pts - hi, axis=1))  # the particle at the top corner (a vertex in 3D)
    face_point = pts[corner] + depth[corner] * nrm[corner]
    if np.allclose(pitch, pitch[0]):  # even pitches: the normal is the diagonal, the face point the corner
        np.testing.assert_allclose(face_point, hi)
    else:  # the area-weighted normal: the face point is where it has left the solid through every face
        assert np.all(face_point >= hi - 1e-12) and np.isclose(face_point - hi, 0.0).any()


@pytest.mark.parametrize("profile", ["seed", "modern"])
def test_water_around_a_submerged_box_starts_at_rest(profile):
    # Hydrostatic start (seed eq. 17) around a box on the bed: the water at its faces and corners must
    # not be kicked off. In equilibrium the net acceleration is zero; the even lattice's set-up error
    # is a few % of g (docs/validation.md), so after one step every fluid particle must have gained less
    # than 0.3 g dt of speed (a particle half a spacing from a boundary particle got ~10 g).
    sc = load_scene(Path(sph_ros.__file__).parent / "validation" / "scenes" / "hydrostatic_2d.yaml",
                    [f"physics.profile={profile}"])
    s = Solver(build_setup(sc))
    s.step()
    fluid = s.p.kind[:s.n_active] == FLUID
    near_box = fluid & (np.abs(s.p.pos[:s.n_active, 0] - 0.5) < 0.2) & (s.p.pos[:s.n_active, 1] < 0.2)
    speed = np.linalg.norm(s.p.vel[:s.n_active][near_box], axis=1)
    assert near_box.sum() > 20
    assert speed.max() < 0.3 * 9.81 * s.t
