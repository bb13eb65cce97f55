"""Turn a validated scene into particles: water lattices, tank walls, slopes, structures, pistons.

Walls, slopes and pistons are laid in `boundary_layers` rows ds apart behind each wetted face, at pitch
ds along it, the first row ds/2 behind the face: water laid dx/2 in front of it then starts (dx + ds)/2
from the boundary, and the boundary has the fluid's number density. `boundary.layout: staggered` (the
seed profile's) shifts every other row ds/2 along the wall, as SPHysics' dynamic boundaries do;
`lattice` (the modern profile's, as DualSPHysics lays boundaries) keeps the rows on one lattice, which
with ds = dx is the water's own, continued through the wall. A box structure is its own lattice within
those rows of its faces (scene/structures.py), so that its edges and corners carry no stray or
overlapping rows. Each particle carries the unit normal pointing into the fluid, its depth behind the
face and, on the wetted row, its tributary area.
"""
import math

import numpy as np

from ..core.eos import hydrostatic_density
from ..core.particles import FLUID, PISTON, STRUCTURE, WALL, ParticleSet
from ..core.solver import SolverSetup
from ..core.wavemaker import PistonDrive
from .derived import (boundary_h, domain_box, gradient_scale, scheme_of, sound_speed, spacing, support, tank_box,
                      water_depth)
from .faces import dedupe as _dedupe
from .faces import face as _face
from .faces import lattice
from .solids import solid_regions

__all__ = ["build_setup", "fluid_points", "lattice"]


class _Builder:
    def __init__(self, scene):
        self.scene = scene
        self.dim = scene.dimensions
        self.dx, self.ds, self.h, self.hb, self.layers = spacing(scene)
        self.staggered = scene.boundary.layout == "staggered"
        self.lo, self.hi = tank_box(scene)
        self.parts = []  # (points, normals, areas, depths behind the face, volumes, kind, body, spacing, relax)

    def add(self, faces, kind, body=-1, ds=None, relax=False):
        """faces: (points, normals, areas, depths[, volumes]); a particle's volume (its mass / rho0) is
        ds^d unless its face gives it (a box's lattice: the product of its pitches)."""
        ds = ds or self.ds
        vol = np.concatenate([f[4] if len(f) > 4 else np.full(len(f[0]), ds ** self.dim) for f in faces])
        p, n, a, d = (np.concatenate(x) for x in zip(*(f[:4] for f in faces)))
        self.parts.append((*_dedupe(p, n, a, d, vol, ds=ds), kind, body, ds, relax))

    def faces_2d(self, a, b, normal, ds, extend=0.0):
        """A segment from a to b (2D) with its normal, extended by `extend` at both ends."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        t = (b - a) / np.linalg.norm(b - a)
        return _face(a - extend * t, [t], [np.linalg.norm(b - a) + 2 * extend], np.asarray(normal, float), ds,
                     self.layers, self.staggered)

    def tank(self):
        lo, hi, ds, L = self.lo, self.hi, self.ds, self.layers
        ext = ds * L
        walls = set(self.scene.tank.walls)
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
            faces = [_face(o, t, x, n, ds, self.layers, self.staggered) for w, (o, t, x, n) in spec.items()
                     if w in walls]
        if faces:
            self.add(faces, WALL)
            self._face_corners(self.parts[-1])

    def _face_corners(self, part):
        """Wall particles outside the tank's box on two axes or more (the blocks under a side wall's foot
        that the floor's extension fills, in place) face the corner or edge they sit behind: normal towards
        their nearest point of the box, depth their distance to it, so that mDBC mirrors their ghost node
        through the corner into the water, not into the side wall (the floor's normal put it there)."""
        pts, nrm, _, depth = part[:4]
        outside = (np.maximum(self.lo - pts, 0.0) + np.maximum(pts - self.hi, 0.0)) > 1e-12
        corner = np.count_nonzero(outside, axis=1) >= 2
        towards = np.clip(pts[corner], self.lo, self.hi) - pts[corner]
        d = np.linalg.norm(towards, axis=1)
        nrm[corner] = towards / d[:, None]
        depth[corner] = d

    def slopes(self):
        for s in self.scene.slopes:
            a, b = np.array(s.start), np.array(s.end)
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
                                self.ds, self.layers, self.staggered)], WALL)

    def structures(self):
        for k, s in enumerate(self.scene.structures):
            ds = s.spacing(self.ds)
            self.add(s.boundary(ds, self.layers, self.lo[-1]), STRUCTURE, k, ds, s.density_relaxation)

    def pistons(self):
        """The paddle reaches `layers` spacings into the floor, so water cannot slip under it as it
        moves (boundary particles do not interact with each other); only its wetted part has area."""
        below = self.layers * self.ds
        floor = self.lo[-1]
        for k, w in enumerate(self.scene.wavemakers):
            x = w.x
            if self.dim == 2:
                face = self.faces_2d([x, floor - below], [x, self.hi[1]], [1, 0], self.ds)
            else:
                Y, Z = np.eye(3)[1], np.eye(3)[2]
                o = np.array([x, self.lo[1], floor - below])
                e = self.hi - self.lo
                face = _face(o, [Y, Z], [e[1], e[2] + below], np.eye(3)[0], self.ds, self.layers, self.staggered)
            pts, nrm, area, depth = face
            self.add([(pts, nrm, np.where(pts[:, -1] > floor, area, 0.0), depth)], PISTON, k)

    def fluid(self):
        return fluid_points(self.scene)

    def surface_above(self, pts):
        """Still-water level above each point (the top of the water block over it), or -inf if dry."""
        top = np.full(len(pts), -np.inf)
        reach = support(self.scene) * self.h  # a point within the kernel support of the block
        for b in self.scene.fluid:
            lo, hi = np.array(b.min), np.array(b.max)
            over = np.all((pts[:, :-1] >= lo[:-1] - reach) & (pts[:, :-1] <= hi[:-1] + reach), axis=1)
            top[over] = np.maximum(top[over], hi[-1])
        return top


def particle_masses(physics, rho, vol):
    """Each particle's mass from its start density rho and its volume vol: rho0 vol (physics.mass
    `uniform`) or rho vol (`hydrostatic`)."""
    return (rho if physics.mass == "hydrostatic" else physics.rho0) * vol


def build_setup(scene):
    """Scene -> SolverSetup with every particle in place, densities hydrostatic (seed eq. 17), masses rho0
    times each particle's volume (physics.mass `uniform`) or its start density times it (`hydrostatic`:
    m / rho is then the space the particle fills at t = 0, so the lattice and the densities agree)."""
    bld = _Builder(scene)
    bld.tank()
    bld.slopes()
    bld.structures()
    bld.pistons()
    dim = scene.dimensions
    phys = scene.physics
    rho0, g, gamma = phys.rho0, phys.gravity, phys.gamma
    c0 = sound_speed(scene)
    b = c0 * c0 * rho0 / gamma
    groups = []
    fl = bld.fluid()
    groups.append((fl, np.zeros_like(fl), np.zeros(len(fl)), np.zeros(len(fl)), np.full(len(fl), bld.dx ** dim),
                   FLUID, -1, bld.dx, False))
    groups += bld.parts
    sets = []
    for pts, nrm, area, behind, vol, kind, body, ds, relax in groups:
        n = len(pts)
        depth = np.maximum(bld.surface_above(pts) - pts[:, -1], 0.0)
        h = bld.h if kind == FLUID else boundary_h(scene, ds)
        rho = hydrostatic_density(depth, rho0, g, b, gamma) if g > 0 else np.full(n, rho0)
        sets.append(ParticleSet(
            pos=pts.astype(np.float64), vel=np.zeros((n, dim)), rho=rho, mass=particle_masses(phys, rho, vol),
            h=np.full(n, h),
            kind=np.full(n, kind, np.int8), body=np.full(n, body, np.int32), normal=nrm.astype(np.float64),
            area=area.astype(np.float64), depth=behind.astype(np.float64), relax=np.full(n, 1 if relax else 0, np.int8),
            pos0=pts.astype(np.float64), pid=np.zeros(n, np.int64)))
    parts = ParticleSet.concat(sets)
    parts.pid = np.arange(parts.n, dtype=np.int64)
    lo, hi = domain_box(scene)
    depth = water_depth(scene)
    drives = [PistonDrive(w.name, w, depth, g) for w in scene.wavemakers]
    t = scene.time
    return SolverSetup(
        particles=parts, domain_lo=lo, domain_hi=hi, rho0=rho0, g=g, c0=c0, gamma=gamma, alpha=phys.alpha,
        xsph_eps=phys.xsph_eps, dp=bld.dx, dt=t.dt, cfl=t.cfl, density=phys.density,
        scheme=scheme_of(scene), delta=phys.density_diffusion, gradient_scale=gradient_scale(scene),
        integrator=t.integrator, verlet_steps=t.verlet_steps, boundary=scene.boundary.method,
        boundary_velocity=scene.boundary.velocity, boundary_interpolation=scene.boundary.interpolation,
        density_floor=scene.boundary.density_floor,
        rho_band=tuple(scene.guards.density_band), drives=drives, solids=solid_regions(scene))


def slope_normal(start, end):
    """Unit tangent and normal (pointing up, into the water) of a slope from start to end (x, z)."""
    a, b = np.asarray(start, float), np.asarray(end, float)
    t = (b - a) / np.linalg.norm(b - a)
    return t, (np.array([-t[1], t[0]]) if t[0] > 0 else np.array([t[1], -t[0]]))


def fluid_points(scene, report=False):
    """The fluid particles' positions: each block's lattice, less the points inside a structure, behind a
    piston or under a slope (within dx/2 of their faces). report=True also returns how many points each
    solid took ({"structures[0] 'deck'": n, ...})."""
    dx = scene.resolution.dx
    staggered = scene.resolution.lattice == "staggered"
    pts = np.concatenate([lattice(b.min, b.max, dx, staggered) for b in scene.fluid] or
                         [np.zeros((0, scene.dimensions))])
    keep = np.ones(len(pts), bool)
    removed = {}
    m = 0.5 * dx * (1.0 - 1e-6)  # a point dx/2 from a face stays, whatever the rounding

    def take(what, inside):
        removed[what] = int(np.count_nonzero(keep & inside))
        keep[inside] = False

    for i, s in enumerate(scene.structures):
        take(f"structures[{i}] '{s.name}'", s.contains(pts, m))
    for i, w in enumerate(scene.wavemakers):
        take(f"behind wavemakers[{i}] '{w.name}'", pts[:, 0] <= w.x + m)
    for i, s in enumerate(scene.slopes):
        a = np.asarray(s.start, float)
        t, n = slope_normal(s.start, s.end)
        xz = pts[:, [0, -1]]
        s_along = (xz - a) @ t
        take(f"under slopes[{i}]", ((xz - a) @ n < m) & (s_along > -m) & (s_along < math.dist(s.start, s.end) + m))
    pts = pts[keep]
    if len(pts):
        key = np.floor(pts / (0.5 * dx)).astype(np.int64)
        _, first = np.unique(key, axis=0, return_index=True)
        pts = pts[np.sort(first)]
    return (pts, removed) if report else pts
