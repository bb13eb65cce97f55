"""Free-surface gauges (eq. 23), velocity and pressure probes (eqs. 24/26), forces and moments on
structures with their distribution over height, and the fluid force on each piston. Vectors are
reported in 3D (a 2D scene's x-z plane is the y = 0 plane of REP 103).

A record (`Measurements.sample`) holds, per structure, `structures[name] = (force, moment)` (under DBC the
momentum the water exchanges with the body's particles, under mDBC the corrected boundary pressures:
`Measurements.loads`), `structures_fluid_side[name]` (the second estimate, the one-sided fluid average
of the pressure at its faces) and `structure_profiles[name] = (z, f)`: the centres z of the height bins
and the force per unit height f (one row per bin, columns x, y, z), whose sum times the bin height is
the force."""
import numpy as np

from ..core.particles import PISTON, STRUCTURE
from ..scene.derived import spacing, tank_box
from .kernel_sums import pair_loads_of, point_sums_of


WET_FACE = 0.1  # sum (m/rho) W of the water in front of a face particle: 0.24 on a wetted wall
FINE = 64  # steps of the gauges' fine grid in one scan step of h/2: spacing h/128 <= h/100

def to3(v, dim):
    """Embed an x-z vector (2D) in x, y, z."""
    v = np.asarray(v, float)
    return v if dim == 3 else np.array([v[0], 0.0, v[1]])


def still_level(scene, g):
    """Still-water level at gauge g, the zero of its elevation: the top of the water the lattice actually
    fills over it at t = 0 (whole rows of dx from the block's foot, which is the block's top when its
    height is a multiple of dx), else the floor."""
    dx = scene.resolution.dx
    over = [b for b in scene.fluid if b.min[0] <= g.x <= b.max[0]
            and (scene.dimensions == 2 or b.min[1] <= g.y <= b.max[1])]
    levels = [b.min[-1] + dx * np.floor((b.max[-1] - b.min[-1]) / dx + 1e-9) for b in over]
    return max(levels, default=tank_box(scene)[0][-1])


def resultant(r, fb, ref):
    """Force F = sum F_b and moment M = sum (r_b - ref) x F_b of point forces F_b at r_b (the cross
    product written out: np.cross's own set-up costs more than the products for a body's particles)."""
    d = r - ref
    m = np.stack([d[:, 1] * fb[:, 2] - d[:, 2] * fb[:, 1], d[:, 2] * fb[:, 0] - d[:, 0] * fb[:, 2],
                  d[:, 0] * fb[:, 1] - d[:, 1] * fb[:, 0]], axis=1)
    return fb.sum(axis=0), m.sum(axis=0)


def force_profile(r, fb, edges):
    """Force per unit height f(z) = sum of F_b over the particles in each height bin / the bin's height
    (N/m in 3D, N/m per metre of width in 2D), so that sum f dz = F; rows are bins, columns x, y, z."""
    k = np.clip(np.searchsorted(edges, r[:, 2], side="right") - 1, 0, len(edges) - 2)
    f = np.stack([np.bincount(k, weights=fb[:, c], minlength=len(edges) - 1) for c in range(3)], axis=1)
    return f / np.diff(edges)[:, None]


class Measurements:
    def __init__(self, scene, solver, profiles=True):
        """profiles: give each structure's force profile in the records (only a caller that keeps the
        records reads it: the messages and measurements.csv carry the resultants)."""
        self.scene, self.solver = scene, solver
        self.profiles = profiles
        self.dim = scene.dimensions
        m = scene.measurements
        self.gauges = m.gauges
        self.probes = m.probes
        self.pressure_probes = m.pressure_probes
        self.structures = scene.structures
        self.wavemakers = scene.wavemakers
        dx, self.ds, h, hb, layers = spacing(scene)
        self.h = h
        lo, hi = tank_box(scene)
        self.floor, self.top = lo[-1], hi[-1]
        self.still = {g.name: still_level(scene, g) for g in self.gauges}
        self.gauge_points = [(g.name, g.x, g.y) for g in self.gauges]
        self.gauge_columns = np.array([[x, y][:self.dim - 1] for _, x, y in self.gauge_points], float).reshape(
            -1, self.dim - 1)
        self.still_levels = np.array([self.still[g.name] for g in self.gauges], float)
        self.scan_z = np.arange(self.top + solver.kernel.support * h, self.floor, -0.5 * h)  # the gauges' scan
        self.fine_steps = np.arange(FINE + 1) / FINE
        self.probe_points = np.array([p.point for p in self.probes], float).reshape(-1, self.dim)
        self.pressure_points = np.array([p.point for p in self.pressure_probes], float).reshape(-1, self.dim)
        self.probe_all = np.concatenate([self.probe_points, self.pressure_points])  # one kernel-sum call
        self._no_normals = np.zeros((0, self.dim))
        self._point_sums = point_sums_of(solver.kernel)
        self.references = [to3(st.reference_point or st.centre(), self.dim) for st in self.structures]
        self.profile_edges = [self.profile_bins(k) for k in range(len(self.structures))]
        self.profile_z = [0.5 * (e[1:] + e[:-1]) for e in self.profile_edges]  # bin centres

    def _sums(self, points, press, normals=None):
        """Kernel sums of the fluid at points (kernel_sums.point_sums: eqs. 23-26), with press the
        pressure of every active particle; one-sided where normals has a row per point."""
        s = self.solver
        g, nl, p = s.grid, s.nl, s.p
        out = np.empty((len(points), 3 + self.dim))
        normals = self._no_normals if normals is None else np.ascontiguousarray(normals, dtype=np.float64)
        self._point_sums(np.ascontiguousarray(points, dtype=np.float64), normals, p.pos, p.vel, p.rho, press,
                         p.mass, p.h, nl.start, g.origin, 1.0 / g.cell, g.shape, g.strides, g.offsets, out)
        return out

    def surface(self, x, y=0.0):
        """The free surface over one gauge at (x, y) (see surfaces)."""
        return float(self.surfaces(np.array([[x, y][:self.dim - 1]], float))[0])

    def surfaces(self, columns, press=None):
        """Highest z where the kernel mass sum (eq. 23) reaches rho0/2 over each (x[, y]) of columns: a scan
        at h/2 from the top, then a grid of spacing h/(2 FINE) inside the scan's step from wet to dry
        (_refine); the floor where a column is dry. Two kernel-sum calls for all columns together.
        press: the particles' pressures (only the mass sum is read; default: the solver's now)."""
        press = self.solver.pressures() if press is None else press
        zs = self.scan_z
        sums = self._sums(_columns(columns, zs), press)[:, 0].reshape(len(columns), len(zs))
        wet = sums >= 0.5 * self.scene.physics.rho0  # eq. 23
        first = np.argmax(wet, axis=1)  # the first wet point from the top
        found = wet.any(axis=1)
        out = np.where(found, zs[first], self.floor)
        cut = np.nonzero(found & (first > 0))[0]
        if len(cut):
            out[cut] = self._refine(columns[cut], zs[first[cut]], zs[first[cut] - 1], press)
        return out

    def _refine(self, columns, lo, hi, press):
        """The surface in [lo, hi] (wet at lo, dry at hi) over each column: the mid-point of the highest
        step of a grid of FINE steps whose lower end is wet (FINE = 64: the interval bisection to h/100
        ends on, which it equals wherever the mass sum crosses rho0/2 once in the interval)."""
        z = lo[:, None] + (hi - lo)[:, None] * self.fine_steps[None, 1:-1]  # the interior points
        sums = self._sums(_columns(columns, z), press)[:, 0].reshape(z.shape)
        inner = sums >= 0.5 * self.scene.physics.rho0  # eq. 23
        z = np.concatenate([lo[:, None], z, hi[:, None]], axis=1)
        wet = np.concatenate([np.ones((len(lo), 1), bool), inner, np.zeros((len(lo), 1), bool)], axis=1)
        k = FINE - np.argmax(wet[:, ::-1], axis=1)  # the highest wet point
        rows = np.arange(len(lo))
        return 0.5 * (z[rows, k] + z[rows, k + 1])

    def probe_values(self, points, press=None):
        """Shepard-normalised velocity and pressure at points: sum (m/rho) f W / sum (m/rho) W (eq. 26);
        the normalisation reproduces a uniform field exactly even where the kernel is truncated.
        NaN where no fluid is within reach. press: the particles' pressures (default: the solver's now)."""
        if not len(points):
            return np.zeros((0, self.dim)), np.zeros(0)
        out = self._sums(points, self.solver.pressures() if press is None else press)
        den = out[:, 1]
        with np.errstate(invalid="ignore", divide="ignore"):
            wet = den > 1e-6  # sum (m/rho) W is dimensionless, about 1 inside the water
            vel = np.where(wet[:, None], out[:, 3:] / den[:, None], np.nan)
            p = np.where(wet, out[:, 2] / den, np.nan)
        return vel, p

    def face_pressures(self, points, normals, press=None):
        """Pressure the water exerts at boundary particles on a face: sum (m/rho) P W / max(sum (m/rho) W,
        WET_FACE) over the water in front of each particle, (x_j - x_b) . n_b > 0. Where the water fills
        the kernel's front half this is the Shepard average (eq. 26); where only a film or a splash
        reaches the face, its pressure counts in proportion to the kernel it fills (no single particle's
        pressure stands for a wetted face), and a dry face reads 0. Not the boundary particle's own
        density: under dynamic boundaries that is the repulsion's working variable, and on the
        hydrostatic test (dx = 2.5 cm, 0.3 s) it gave 20 % of rho0 g H^2/2 on a wall where this gives
        88-112 %; one-sided, because the water behind a wall thinner than 2 h must not load it.
        press: the particles' pressures (default: the solver's now)."""
        out = self._sums(points, self.solver.pressures() if press is None else press, normals)
        return out[:, 2] / np.maximum(out[:, 1], WET_FACE)

    def pair_loads(self, rows, press=None):
        """Force on each boundary particle of rows (indices among the active particles) through the dynamic
        boundary's pair terms: the momentum the water exchanges with it in the solver (kernel_sums.pair_loads).
        press: the particles' pressures (default: the solver's now)."""
        s = self.solver
        g, nl, p, su = s.grid, s.nl, s.p, s.setup
        out = np.zeros((len(rows), self.dim))
        pair_loads_of(s.kernel)(np.ascontiguousarray(rows, dtype=np.int64), p.pos, p.vel, p.rho,
                                s.pressures() if press is None else press, p.mass, p.h, su.alpha, su.rho0, su.c0,
                                su.gamma, nl.start, g.origin, 1.0 / g.cell, g.shape, g.strides, g.offsets, out)
        return out

    def _particle_loads(self, kind, body, fluid_side=False, press=None, face=None):
        """Positions r_b (in 3D) and forces F_b = -P_b A_b n_b of a body's wetted-row boundary particles
        (A_b their tributary area; N, per metre of width in 2D). P_b: under mDBC the corrected boundary
        value at the face point x_b + d_b n_b (core/mdbc.py; face: the solver's face_pressures() of this
        sample, default computed), where the force then acts; else, or with fluid_side=True, the
        one-sided fluid average of face_pressures at x_b (press: the particles' pressures)."""
        s = self.solver
        na = s.n_active
        p = s.p
        sel = (p.kind[:na] == kind) & (p.body[:na] == body) & (p.area[:na] > 0)
        pos, nrm = p.pos[:na][sel], p.normal[:na][sel]
        if s.ghost is not None and not fluid_side:
            pb = (s.face_pressures() if face is None else face)[sel]
            pos = pos + p.depth[:na][sel][:, None] * nrm
        else:
            pb = self.face_pressures(pos, nrm, press)
        fb = -(pb * p.area[:na][sel])[:, None] * nrm
        return self._in3d(pos, fb)

    def _pair_particle_loads(self, kind, body, press=None):
        """Positions r_b (in 3D) and forces F_b of every particle of a body (all layers), F_b the pair force
        of the momentum equation (pair_loads): what the simulated water feels, whatever share of it the
        boundary particles' own pressure (eq. 14 of their density) carries. Under DBC this is the load
        that conserves momentum; the face-pressure estimate (_particle_loads) reads only the water's
        pressure, which next to a DBC face can be a fraction of it (the Yeh & Petroff column under the
        modern profile at dx = 3 cm: 6 N against 17 N over the plateau). Not in equilibrium at t = 0 (the
        boundary densities have not yet taken up the load)."""
        s = self.solver
        na = s.n_active
        p = s.p
        rows = np.flatnonzero((p.kind[:na] == kind) & (p.body[:na] == body))
        return self._in3d(p.pos[rows], self.pair_loads(rows, press))

    def _in3d(self, pos, fb):
        if self.dim == 2:
            return (np.stack([pos[:, 0], np.zeros(len(pos)), pos[:, 1]], axis=1),
                    np.stack([fb[:, 0], np.zeros(len(fb)), fb[:, 1]], axis=1))
        return pos, fb

    def loads(self, kind, body, press=None, face=None):
        """Positions r_b (in 3D) and forces F_b of the estimate the records' `structures`, the wavemakers'
        force and the wrench topics carry: under mDBC the corrected boundary values at the face points
        (_particle_loads), under DBC the momentum the water exchanges with the body's particles
        (_pair_particle_loads: the one-sided fluid average misses the share the boundary particles' own
        pressure carries, and read the Yeh & Petroff plateau 82 % low under the modern profile at 2.25 cm).
        press, face as for _particle_loads."""
        if self.solver.ghost is not None:
            return self._particle_loads(kind, body, press=press, face=face)
        return self._pair_particle_loads(kind, body, press)

    def body_loads(self, kind, body, ref, press=None, face=None):
        """Force F = sum F_b of a body (the estimate of `loads`) and its moment about ref (N and N m; per
        metre of width in 2D)."""
        return resultant(*self.loads(kind, body, press, face), ref)

    def fluid_side_loads(self, kind, body, ref, press=None):
        """The second estimate under both boundary methods: F and its moment from the one-sided fluid
        average of face_pressures at the body's wetted-row particles."""
        return resultant(*self._particle_loads(kind, body, fluid_side=True, press=press), ref)

    def profile_bins(self, k):
        """Edges of the height bins of structure k's force profile: its height [min z, max z] cut into
        round(height / spacing) equal bins (its own boundary spacing, so each row of a vertical face
        sits at a bin's centre)."""
        st = self.structures[k]
        z0, z1 = st.z_range()
        n = max(1, int(round((z1 - z0) / st.spacing(self.ds))))
        return z0 + (z1 - z0) * np.arange(n + 1) / n

    def sample(self):
        """One record of every measurement the scene declares, at the solver's current time. The
        particles' pressures (and under mDBC the face pressures) are computed once for all of it."""
        s = self.solver
        press = s.pressures()
        face = s.face_pressures() if s.ghost is not None and (self.structures or self.wavemakers) else None
        rec = {"t": s.t, "gauges": {}, "probes": {}, "pressure_probes": {}, "structures": {},
               "structures_fluid_side": {}, "structure_profiles": {}, "wavemakers": {}}
        if len(self.gauges):
            eta = self.surfaces(self.gauge_columns, press) - self.still_levels
            for k, (name, x, y) in enumerate(self.gauge_points):
                rec["gauges"][name] = (x, y, float(eta[k]))
        self._sample_probes(rec, press)
        for k, st in enumerate(self.structures):
            r, fb = self.loads(STRUCTURE, k, press, face)
            rec["structures"][st.name] = resultant(r, fb, self.references[k])
            rec["structures_fluid_side"][st.name] = self.fluid_side_loads(STRUCTURE, k, self.references[k], press)
            if self.profiles:
                rec["structure_profiles"][st.name] = (self.profile_z[k], force_profile(r, fb, self.profile_edges[k]))
        for k, wm in enumerate(self.wavemakers):
            force, _ = self.body_loads(PISTON, k, np.zeros(3), press, face)
            rec["wavemakers"][wm.name] = (float(s.disp[k]), float(s.speed[k]), float(force[0]))
        return rec

    def _sample_probes(self, rec, press):
        """The velocity probes' and the pressure probes' values of a record, from one kernel-sum call."""
        if not len(self.probe_all):
            return
        vel, pb = self.probe_values(self.probe_all, press)
        for k, pr in enumerate(self.probes):
            rec["probes"][pr.name] = to3(vel[k], self.dim)
        for k, pr in enumerate(self.pressure_probes, start=len(self.probes)):
            rec["pressure_probes"][pr.name] = float(pb[k])


def _columns(columns, z):
    """Points (x[, y], z) of vertical columns: every z of a shared 1-D z, or row k of a 2-D z over column k;
    column by column."""
    z = np.broadcast_to(z, (len(columns), np.shape(z)[-1]))
    xy = np.repeat(columns, z.shape[1], axis=0)
    return np.concatenate([xy, z.reshape(-1, 1)], axis=1)
