"""Turn a validated scene into particles: water lattices, tank walls, slopes, structures, pistons.

Boundary particles are laid in `boundary_layers` rows ds apart behind each wetted face, every other
row shifted ds/2 along the wall (the staggered rows of SPHysics' dynamic boundaries), the first row
ds/2 behind the face: water laid dx/2 in front of it then starts (dx + ds)/2 from the boundary, and
the boundary has the fluid's number density. Each carries
the unit normal pointing into the fluid and, on the wetted row, its tributary area.
"""
import numpy as np

from ..core.eos import hydrostatic_density
from ..core.particles import FLUID, PISTON, STRUCTURE, WALL, ParticleSet
from ..core.solver import SolverSetup
from ..core.wavemaker import PistonDrive
from .derived import domain_box, scheme_of, sound_speed, spacing, support, tank_box, water_depth
from .solids import solid_regions


def lattice(lo, hi, dx, staggered):
    """Points filling the box [lo, hi] at spacing dx, half a spacing in from each face; `staggered`
    shifts every other row (2D) or layer (3D, body-centred) by dx/2."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    n = np.maximum(np.floor((hi - lo) / dx + 1e-9).astype(int), 0)
    axes = [lo[d] + dx * (0.5 + np.arange(n[d])) for d in range(len(lo))]
    pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(lo))
    if staggered and len(pts):
        row = np.rint((pts[:, -1] - axes[-1][0]) / dx).astype(int) % 2 == 1
        pts[row, :-1] += 0.5 * dx
        pts = pts[np.all(pts <= hi - 0.5 * dx + 1e-9, axis=1)]
    return pts


def _face(origin, tangents, extents, normal, ds, layers):
    """Particles of a flat face: cell centres of a grid of pitch ~ds spanning `extents` along
    `tangents` from `origin`, in rows behind the face (against `normal`)."""
    counts = [max(1, int(round(e / ds))) for e in extents]
    pitch = [e / n if e > 0 else ds for e, n in zip(extents, counts)]
    grids = [(np.arange(n) + 0.5) * d for n, d in zip(counts, pitch)]
    uv = np.stack(np.meshgrid(*grids, indexing="ij"), axis=-1).reshape(-1, len(grids))
    pts, nrm, area, depth = [], [], [], []
    for k in range(layers):
        shift = (k % 2) * 0.5 * np.asarray(pitch)
        p = origin + (uv + shift) @ np.asarray(tangents) - (ds * (k + 0.5)) * np.asarray(normal)
        pts.append(p)
        nrm.append(np.tile(normal, (len(p), 1)))
        area.append(np.full(len(p), float(np.prod(pitch)) if k == 0 else 0.0))
        depth.append(np.full(len(p), ds * (k + 0.5)))
    return np.concatenate(pts), np.concatenate(nrm), np.concatenate(area), np.concatenate(depth)


def _dedupe(pts, nrm, area, depth, ds):
    """Merge points that fall within the same ds/2 cell (corners of meeting faces): the first one keeps
    its place, and the tributary area vectors A n of the merged points add up, so a corner cell shared
    by two wetted faces carries the area of both (the force sum -P A n then counts each face once)."""
    if not len(pts):
        return pts, nrm, area, depth
    key = np.floor(pts / (0.5 * ds) + 0.5).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    vec = np.zeros((len(first), pts.shape[1]))
    np.add.at(vec, inv.ravel(), area[:, None] * nrm)
    a = np.linalg.norm(vec, axis=1)
    n = np.where(a[:, None] > 0, vec / np.where(a > 0, a, 1.0)[:, None], nrm[first])
    order = np.argsort(first)
    return pts[first][order], n[order], a[order], depth[first][order]


class _Builder:
    def __init__(self, scene):
        self.scene = scene
        self.dim = scene["dimensions"]
        self.dx, self.ds, self.h, self.hb, self.layers = spacing(scene)
        self.lo, self.hi = tank_box(scene)
        self.parts = []  # (points, normals, areas, depths behind the face, kind, body, spacing, relax)

    def add(self, faces, kind, body=-1, ds=None, relax=False):
        ds = ds or self.ds
        p, n, a, d = (np.concatenate(x) for x in zip(*faces))
        self.parts.append((*_dedupe(p, n, a, d, ds=ds), kind, body, ds, relax))

    def faces_2d(self, a, b, normal, ds, extend=0.0):
        """A segment from a to b (2D) with its normal, extended by `extend` at both ends."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        t = (b - a) / np.linalg.norm(b - a)
        return _face(a - extend * t, [t], [np.linalg.norm(b - a) + 2 * extend], np.asarray(normal, float), ds,
                     self.layers)

    def tank(self):
        lo, hi, ds, L = self.lo, self.hi, self.ds, self.layers
        ext = ds * L
        walls = set(self.scene["tank"]["walls"])
        faces = []
        if self.dim == 2:
            if "bottom" in walls:
                faces.append(self.faces_2d(lo, [hi[0], lo[1]], [0, 1], ds, ext))
            if "left" in walls:
                faces.append(self.faces_2d([lo[0], lo[1]], [lo[0], hi[1]], [1, 0], ds))
            if "right" in walls:
                faces.append(self.faces_2d([hi[0], lo[1]], hi, [-1, 0], ds))
        else:
            e = hi - lo
            X, Y, Z = np.eye(3)
            spec = {"bottom": (lo - ext * (X + Y), [X, Y], [e[0] + 2 * ext, e[1] + 2 * ext], Z),
                    "left": (lo - ext * Y, [Y, Z], [e[1] + 2 * ext, e[2]], X),
                    "right": (np.array([hi[0], lo[1], lo[2]]) - ext * Y, [Y, Z], [e[1] + 2 * ext, e[2]], -X),
                    "front": (lo, [X, Z], [e[0], e[2]], Y),
                    "back": (np.array([lo[0], hi[1], lo[2]]), [X, Z], [e[0], e[2]], -Y)}
            faces = [_face(o, t, x, n, ds, self.layers) for w, (o, t, x, n) in spec.items() if w in walls]
        if faces:
            self.add(faces, WALL)

    def slopes(self):
        for s in self.scene["slopes"]:
            a, b = np.array(s["start"]), np.array(s["end"])
            t = (b - a) / np.linalg.norm(b - a)
            n = np.array([-t[1], t[0]]) if t[0] > 0 else np.array([t[1], -t[0]])  # pointing up, into the water
            if self.dim == 2:
                self.add([self.faces_2d(a, b, n, self.ds)], WALL)
            else:
                y0, y1 = self.lo[1], self.hi[1]
                origin = np.array([a[0], y0, a[1]])
                tx = np.array([t[0], 0.0, t[1]])
                n3 = np.array([n[0], 0.0, n[1]])
                self.add([_face(origin, [tx, np.array([0, 1.0, 0])], [np.linalg.norm(b - a), y1 - y0], n3,
                                self.ds, self.layers)], WALL)

    def structures(self):
        for k, s in enumerate(self.scene["structures"]):
            ds = s["dx"] or self.ds
            lo, hi = np.array(s["min"]), np.array(s["max"])
            faces = []
            for ax in range(self.dim):
                others = [d for d in range(self.dim) if d != ax]
                tangents = [np.eye(self.dim)[d] for d in others]
                extents = [hi[d] - lo[d] for d in others]
                for side, normal_sign in ((lo, -1.0), (hi, 1.0)):
                    if ax == self.dim - 1 and normal_sign < 0 and lo[ax] <= self.lo[ax] + ds:
                        continue  # face resting on the tank floor: not wetted
                    origin = lo.copy()
                    origin[ax] = side[ax]
                    n = normal_sign * np.eye(self.dim)[ax]
                    pts, nrm, area, depth = _face(origin, tangents, extents, n, ds, self.layers)
                    inside = np.all((pts >= lo - 1e-9) & (pts <= hi + 1e-9), axis=1)
                    faces.append((pts[inside], nrm[inside], area[inside], depth[inside]))
            if not s["hollow"]:
                core = lattice(lo + 0.5 * ds * self.layers, hi - 0.5 * ds * self.layers, ds, False)
                faces.append((core, np.zeros_like(core), np.zeros(len(core)), np.zeros(len(core))))
            self.add(faces, STRUCTURE, k, ds, s["density_relaxation"])

    def pistons(self):
        """The paddle reaches `layers` spacings into the floor, so water cannot slip under it as it
        moves (boundary particles do not interact with each other); only its wetted part has area."""
        below = self.layers * self.ds
        floor = self.lo[-1]
        for k, w in enumerate(self.scene["wavemakers"]):
            x = w["x"]
            if self.dim == 2:
                face = self.faces_2d([x, floor - below], [x, self.hi[1]], [1, 0], self.ds)
            else:
                Y, Z = np.eye(3)[1], np.eye(3)[2]
                o = np.array([x, self.lo[1], floor - below])
                e = self.hi - self.lo
                face = _face(o, [Y, Z], [e[1], e[2] + below], np.eye(3)[0], self.ds, self.layers)
            pts, nrm, area, depth = face
            self.add([(pts, nrm, np.where(pts[:, -1] > floor, area, 0.0), depth)], PISTON, k)

    def fluid(self):
        sc = self.scene
        pts = np.concatenate([lattice(b["min"], b["max"], self.dx, sc["resolution"]["lattice"] == "staggered")
                              for b in sc["fluid"]])
        keep = np.ones(len(pts), bool)
        m = 0.5 * self.dx * (1.0 - 1e-6)  # a point dx/2 from a face stays, whatever the rounding
        for s in sc["structures"]:
            keep &= ~np.all((pts > np.array(s["min"]) - m) & (pts < np.array(s["max"]) + m), axis=1)
        for w in sc["wavemakers"]:
            keep &= pts[:, 0] > w["x"] + m
        for s in sc["slopes"]:
            a, b = np.array(s["start"]), np.array(s["end"])
            t = (b - a) / np.linalg.norm(b - a)
            n = np.array([-t[1], t[0]]) if t[0] > 0 else np.array([t[1], -t[0]])
            xz = pts[:, [0, -1]]
            s_along = (xz - a) @ t
            under = ((xz - a) @ n < m) & (s_along > -m) & (s_along < np.linalg.norm(b - a) + m)
            keep &= ~under
        pts = pts[keep]
        key = np.floor(pts / (0.5 * self.dx)).astype(np.int64)
        _, first = np.unique(key, axis=0, return_index=True)
        return pts[np.sort(first)]

    def surface_above(self, pts):
        """Still-water level above each point (the top of the water block over it), or -inf if dry."""
        top = np.full(len(pts), -np.inf)
        for b in self.scene["fluid"]:
            lo, hi = np.array(b["min"]), np.array(b["max"])
            reach = support(self.scene) * self.h  # a point within the kernel support of the block
            over = np.all((pts[:, :-1] >= lo[:-1] - reach) & (pts[:, :-1] <= hi[:-1] + reach), axis=1)
            top[over] = np.maximum(top[over], hi[-1])
        return top


def build_setup(scene):
    """Scene -> SolverSetup with every particle in place, densities hydrostatic (seed eq. 17)."""
    bld = _Builder(scene)
    bld.tank()
    bld.slopes()
    bld.structures()
    bld.pistons()
    dim = scene["dimensions"]
    phys = scene["physics"]
    rho0, g, gamma = phys["rho0"], phys["gravity"], phys["gamma"]
    c0 = sound_speed(scene)
    b = c0 * c0 * rho0 / gamma
    groups = []
    fl = bld.fluid()
    groups.append((fl, np.zeros_like(fl), np.zeros(len(fl)), np.zeros(len(fl)), FLUID, -1, bld.dx, False))
    groups += bld.parts
    sets = []
    for pts, nrm, area, behind, kind, body, ds, relax in groups:
        n = len(pts)
        depth = np.maximum(bld.surface_above(pts) - pts[:, -1], 0.0)
        h = bld.h if kind == FLUID else (scene["resolution"]["boundary_h_over_dx"] or scene["resolution"]["h_over_dx"]) * ds
        sets.append(ParticleSet(
            pos=pts.astype(np.float64), vel=np.zeros((n, dim)),
            rho=hydrostatic_density(depth, rho0, g, b, gamma) if g > 0 else np.full(n, rho0),
            mass=np.full(n, rho0 * (bld.dx if kind == FLUID else ds) ** dim), h=np.full(n, h),
            kind=np.full(n, kind, np.int8), body=np.full(n, body, np.int32), normal=nrm.astype(np.float64),
            area=area.astype(np.float64), depth=behind.astype(np.float64), relax=np.full(n, 1 if relax else 0, np.int8), pos0=pts.astype(np.float64),
            pid=np.zeros(n, np.int64)))
    parts = ParticleSet.concat(sets)
    parts.pid = np.arange(parts.n, dtype=np.int64)
    lo, hi = domain_box(scene)
    depth = water_depth(scene)
    drives = [PistonDrive(w["name"], w, depth, g) for w in scene["wavemakers"]]
    t = scene["time"]
    return SolverSetup(
        particles=parts, domain_lo=lo, domain_hi=hi, rho0=rho0, g=g, c0=c0, gamma=gamma, alpha=phys["alpha"],
        xsph_eps=phys["xsph_eps"], dp=bld.dx, dt=t["dt"], cfl=t["cfl"], density=phys["density"],
        scheme=scheme_of(scene), delta=phys["density_diffusion"], integrator=t["integrator"],
        verlet_steps=t["verlet_steps"], boundary=scene["boundary"]["method"],
        boundary_velocity=scene["boundary"]["velocity"],
        rho_band=tuple(scene["guards"]["density_band"]), drives=drives, solids=solid_regions(scene))
