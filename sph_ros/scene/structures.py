"""Structures as kinds with their own geometry: what the loader, the particle builder, the penetration
guard and the measurements ask of a structure, answered by each kind.

The typed scene model (scene/model.py) mixes these into the structure classes it generates from the
schema, so `scene.structures[0].bbox()` works whatever the kind:

- `bbox()`: (lo, hi) of the solid;
- `contains(points, margin)`: which points lie inside it, grown by margin;
- `surface()`, `volume()`: the measure of its faces and of its inside, for the memory estimate;
- `boundary(ds, layers, floor)`: its boundary particles as faces (points, unit normals out of the solid
  into the fluid, tributary area on the wetted row, depth behind the face), in the rows of SPHysics'
  dynamic boundary;
- `planes(tol)`: the convex set of half-spaces (normal out of the solid, offset) that the penetration
  guard tests, `tol` inside its faces;
- `centre()`, `z_range()`: default moment reference point and the height the force profile spans.

A **box** (2D or 3D) is axis-aligned, [min, max]. A **cylinder** (3D) is vertical and circular: axis
through `center` (x, y), radius `radius`, from z = `bottom` to `top` (a pile, a column).
"""
import math

import numpy as np

from .faces import lattice

CYLINDER_SIDES = 32  # sides of the polygon the penetration guard uses for a cylinder (inscribed)


def half_space(normal, point, tol=0.0):
    """(n, c) of the half-space n . x < c = n . point - tol (n pointing out of the solid)."""
    n = np.asarray(normal, float)
    return n, float(n @ np.asarray(point, float)) - tol


class StructureGeometry:
    """Behaviour every kind of structure shares."""

    def spacing(self, ds):
        """Its boundary spacing: its own dx, else the scene's boundary spacing ds."""
        return self.dx or ds

    def tolerance(self, ds):
        """How far behind its faces a fluid particle counts as past them: half a spacing (a quarter of
        the thinnest extent for a structure thinner than two spacings)."""
        lo, hi = self.bbox()
        return min(0.5 * self.spacing(ds), 0.25 * float(np.min(hi - lo)))

    def centre(self):
        lo, hi = self.bbox()
        return 0.5 * (lo + hi)

    def z_range(self):
        lo, hi = self.bbox()
        return float(lo[-1]), float(hi[-1])

    def estimate_particles(self, ds, layers):
        """Upper estimate of its boundary particles (faces in `layers` rows, plus the inside if filled)."""
        s = self.spacing(ds)
        dim = len(self.bbox()[0])
        n = self.surface() / s ** (dim - 1) * layers
        if not self.hollow:
            n += self.volume() / s ** dim
        return n


class BoxGeometry(StructureGeometry):
    def bbox(self):
        return np.array(self.min, float), np.array(self.max, float)

    def contains(self, pts, margin=0.0):
        lo, hi = self.bbox()
        return np.all((pts > lo - margin) & (pts < hi + margin), axis=1)

    def surface(self):
        e = np.subtract(self.max, self.min)
        return float(2 * e.sum()) if len(e) == 2 else float(2 * (e[0] * e[1] + e[1] * e[2] + e[0] * e[2]))

    def volume(self):
        return float(np.prod(np.subtract(self.max, self.min)))

    def planes(self, tol):
        lo, hi = self.bbox()
        e = np.eye(len(lo))
        return [half_space(e[d], hi, tol) for d in range(len(lo))] + [half_space(-e[d], lo, tol)
                                                                          for d in range(len(lo))]

    def boundary(self, ds, layers, floor):
        """The box's own lattice (pitch e / round(e / ds) along each axis, half a pitch in from every face)
        within `layers` rows of a wetted face, or all of it when filled; the foot is not a wetted face
        when it stands on the floor. One lattice for every face, so the rows of two faces meet at an edge
        or a corner as they do along a face (rows laid face by face, staggered, overlapped there, and the
        end of a staggered row sat on the next face, half a spacing from its water). A particle's normal
        is that of its nearest wetted face (in rows; the normalised sum of the nearest ones where faces
        tie, at an edge or a corner), its depth the distance along that normal to the surface,
        max_k d_k / (n . n_k) over the tied faces (the distance to the corner there, so that mDBC
        mirrors its ghost node through the corner), its area the tributary area of each wetted face it
        is on the wetted row of (both, at a corner: an area vector), its volume (mass / rho0) the product
        of the pitches. A box one row thin between two wetted faces (a deck one spacing thick) has
        a single row, whose two faces' area vectors cancel: it gets no load across its thickness (give it
        its own `dx` of half its thickness or less). Inside the rows (filled boxes): no normal, no depth."""
        lo, hi = self.bbox()
        dim = len(lo)
        wetted = [(d, sign) for d in range(dim) for sign in (-1.0, 1.0)
                  if not (d == dim - 1 and sign < 0 and lo[d] <= floor + ds)]
        counts = np.maximum(np.rint((hi - lo) / ds).astype(int), 1)
        pitch = (hi - lo) / counts
        axes = [lo[d] + pitch[d] * (0.5 + np.arange(counts[d])) for d in range(dim)]
        pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dim)
        share = float(np.prod(pitch))  # each particle's share of the box's volume
        if not wetted:
            return [(pts, np.zeros_like(pts), np.zeros(len(pts)), np.zeros(len(pts)), np.full(len(pts), share))]
        behind = np.stack([hi[d] - pts[:, d] if sign > 0 else pts[:, d] - lo[d] for d, sign in wetted], axis=1)
        row = np.rint(behind / pitch[[d for d, _ in wetted]] - 0.5).astype(int)
        first = row.min(axis=1)
        shell = first < layers
        keep = shell | (not self.hollow)
        pts, behind, row, first, shell = pts[keep], behind[keep], row[keep], first[keep], shell[keep]
        normals = np.array([sign * np.eye(dim)[d] for d, sign in wetted])
        tie = (row == first[:, None]) & shell[:, None]
        faces_area = np.array([np.prod(np.delete(pitch, d)) for d, _ in wetted])
        vec = (tie & (first[:, None] == 0)) * faces_area  # area of each wetted face a particle carries
        area_vec = vec @ normals
        area = np.linalg.norm(area_vec, axis=1)
        nrm = tie @ normals
        size = np.linalg.norm(nrm, axis=1)
        # the middle row between two opposite faces (an odd count) sums to nothing: the first face's normal
        single = normals[np.argmax(tie, axis=1)] * shell[:, None]
        nrm = np.where((size > 0.5)[:, None], nrm / np.maximum(size, 0.5)[:, None], single)
        nrm = np.where(area[:, None] > 0, area_vec / np.where(area > 0, area, 1.0)[:, None], nrm)
        cos = nrm @ normals.T
        ahead = tie & (cos > 1e-6)  # the tied faces the normal leaves by
        depth = np.where(ahead, behind / np.where(ahead, cos, 1.0), 0.0).max(axis=1)
        return [(pts, nrm, area, depth, np.full(len(pts), share))]


class CylinderGeometry(StructureGeometry):
    _derived = ("min", "max")  # readable as s["min"], s["max"] (its bounding box), like a box

    @property
    def min(self):
        return [self.center[0] - self.radius, self.center[1] - self.radius, self.bottom]

    @property
    def max(self):
        return [self.center[0] + self.radius, self.center[1] + self.radius, self.top]

    def bbox(self):
        return np.array(self.min, float), np.array(self.max, float)

    def contains(self, pts, margin=0.0):
        pts = np.asarray(pts, float)
        r2 = (pts[:, 0] - self.center[0]) ** 2 + (pts[:, 1] - self.center[1]) ** 2
        return (r2 < (self.radius + margin) ** 2) & (pts[:, 2] > self.bottom - margin) & (pts[:, 2] < self.top + margin)

    def surface(self):
        return 2 * math.pi * self.radius * (self.top - self.bottom) + 2 * math.pi * self.radius ** 2

    def volume(self):
        return math.pi * self.radius ** 2 * (self.top - self.bottom)

    def tolerance(self, ds):
        return min(0.5 * self.spacing(ds), 0.25 * min(2 * self.radius, self.top - self.bottom))

    def planes(self, tol):
        """The prism on the regular polygon inscribed in the circle of radius R - tol (so a particle
        counted as inside is at least tol behind the curved face), between bottom + tol and top - tol."""
        cx, cy = self.center
        d = (self.radius - tol) * math.cos(math.pi / CYLINDER_SIDES)
        out = []
        for k in range(CYLINDER_SIDES):
            a = 2 * math.pi * k / CYLINDER_SIDES
            n = np.array([math.cos(a), math.sin(a), 0.0])
            out.append((n, float(n[0] * cx + n[1] * cy + d)))
        out.append(half_space([0, 0, 1.0], [0, 0, self.top], tol))
        out.append(half_space([0, 0, -1.0], [0, 0, self.bottom], tol))
        return out

    def boundary(self, ds, layers, floor):
        """The curved face in `layers` rings ds apart (the first ds/2 inside the face, every other ring
        turned by half a pitch and raised by half a row), round(h / ds) rows of equal height; the top
        (and the bottom unless it stands on the floor) in rings of about ds inside the innermost ring.
        The wetted ring's row next to a flat face also carries the annulus of that face the rings do not
        reach, as an area vector (as the merged corner of a box does): the tributary areas add up to
        2 pi R h on the curved face and pi R^2 on each flat one. Depth: the distance behind the face a
        ring belongs to, (k + 1/2) ds for ring k of the curved face (R - r) and for row k of a flat one."""
        cx, cy = self.center
        R, z0, z1 = self.radius, self.bottom, self.top
        nz = max(1, int(round((z1 - z0) / ds)))
        dz = (z1 - z0) / nz
        n0 = max(3, int(round(2 * math.pi * R / ds)))
        faces = []
        rim = None  # (points, area vectors) of the wetted ring
        for k in range(layers):
            r = R - (k + 0.5) * ds
            if r < 0.25 * ds:
                break
            n = n0 if k == 0 else max(3, int(round(2 * math.pi * r / ds)))
            th = (np.arange(n) + 0.5 * (k % 2)) * 2 * math.pi / n
            zs = z0 + (np.arange(nz) + 0.5 + 0.5 * (k % 2)) * dz
            zs = zs[zs <= z1 + 1e-9]
            T, Z = np.meshgrid(th, zs, indexing="ij")
            c, s = np.cos(T).ravel(), np.sin(T).ravel()
            pts = np.stack([cx + r * c, cy + r * s, Z.ravel()], axis=1)
            nrm = np.stack([c, s, np.zeros_like(c)], axis=1)
            area = np.full(len(pts), 2 * math.pi * R / n * dz if k == 0 else 0.0)
            if k == 0:
                rim = [pts, nrm * area[:, None]]  # area vectors, completed below
            else:
                faces.append((pts, nrm, area, np.full(len(pts), R - r)))
        r_in = R - layers * ds  # the flat faces' rings stay inside every curved ring
        nr = max(1, int(round(R / ds)))
        dr = R / nr
        rings = [(i + 0.5) * dr for i in range(nr) if (i + 1) * dr <= r_in + 1e-9]
        r_cut = len(rings) * dr  # the flat face's rings cover r < r_cut, the wetted ring's row the rest
        flat = [(z1, 1.0)] + ([(z0, -1.0)] if z0 > floor + ds else [])
        for zf, sign in flat:
            for k in range(layers):
                z = zf - sign * (k + 0.5) * ds
                pts, area = [], []
                for rho in rings:
                    m = max(1, int(round(2 * math.pi * rho / ds)))
                    a = (np.arange(m) + 0.5 * (k % 2)) * 2 * math.pi / m
                    pts.append(np.stack([cx + rho * np.cos(a), cy + rho * np.sin(a), np.full(m, z)], axis=1))
                    ring_area = math.pi * ((rho + 0.5 * dr) ** 2 - (rho - 0.5 * dr) ** 2)
                    area.append(np.full(m, ring_area / m if k == 0 else 0.0))
                if pts:
                    pts, area = np.concatenate(pts), np.concatenate(area)
                    faces.append((pts, np.tile([0.0, 0.0, sign], (len(pts), 1)), area,
                                  np.full(len(pts), (k + 0.5) * ds)))
            if rim is not None:  # the annulus r_cut < r < R of this flat face, on the wetted ring's end row
                row = np.isclose(rim[0][:, 2], (z1 - 0.5 * dz) if sign > 0 else (z0 + 0.5 * dz))
                rim[1][row, 2] += sign * math.pi * (R ** 2 - r_cut ** 2) / np.count_nonzero(row)
        if rim is not None:
            a = np.linalg.norm(rim[1], axis=1)
            faces.insert(0, (rim[0], rim[1] / a[:, None], a, np.full(len(a), 0.5 * ds)))
        if not self.hollow and r_in > 0.5 * ds:
            lo = np.array([cx - r_in, cy - r_in, z0 + layers * ds])
            hi = np.array([cx + r_in, cy + r_in, z1 - layers * ds])
            core = lattice(lo, hi, ds, False) if np.all(hi > lo) else np.zeros((0, 3))
            core = core[(core[:, 0] - cx) ** 2 + (core[:, 1] - cy) ** 2 < r_in ** 2]
            faces.append((core, np.zeros_like(core), np.zeros(len(core)), np.zeros(len(core))))
        return faces


def overlap(a, b):
    """True when structures a and b share a volume (touching is allowed)."""
    alo, ahi = a.bbox()
    blo, bhi = b.bbox()
    if not (np.all(alo < bhi) and np.all(blo < ahi)):
        return False
    if a.kind == "box" and b.kind == "box":
        return True
    if a.kind == "cylinder" and b.kind == "cylinder":
        return math.dist(a.center, b.center) < a.radius + b.radius
    cyl, box = (a, b) if a.kind == "cylinder" else (b, a)
    lo, hi = box.bbox()
    nearest = np.clip(cyl.center, lo[:2], hi[:2])  # the box's point (in x, y) nearest the axis
    return math.dist(nearest, cyl.center) < cyl.radius


GEOMETRY = {"box": BoxGeometry, "cylinder": CylinderGeometry}
