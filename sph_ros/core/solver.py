"""The time loop of one simulation: neighbour upkeep, rates, the integrator's step (core/stepping.py),
guards."""
import importlib
import math
from dataclasses import dataclass, field

import numpy as np

from . import integrator as itg
from . import mdbc
from .kernel import by_name
from .neighbours import Grid, NeighbourList
from .penetration import SolidRegions, near_cells
from .particles import FLUID, PISTON, ParticleSet
from .scheme import Params, Scheme
from .stepping import INTEGRATORS


@dataclass
class SolverSetup:
    """Everything the solver needs, resolved from a scene (SI units)."""

    particles: ParticleSet
    domain_lo: np.ndarray
    domain_hi: np.ndarray
    rho0: float
    g: float
    c0: float
    gamma: float
    alpha: float
    xsph_eps: float
    dp: float
    dt: float | None  # fixed step, or None for the variable step
    cfl: float
    density: str = "continuity"  # or "summation" (eq. 12)
    scheme: Scheme = Scheme()  # kernel, delta-SPH variant, tensile correction, XSPH: compiled per value
    delta: float = 0.0  # delta-SPH coefficient (scheme.diffusion != "none")
    gradient_scale: float = 1.0  # every pair's kernel gradient times this (resolution.gradient, scene/derived.py)
    integrator: str = "predictor_corrector"  # core/stepping.py
    boundary: str = "dbc"  # dynamic boundary particles (seed), or "mdbc" (core/mdbc.py)
    boundary_velocity: str = "wall"  # mdbc: the wall's own velocity, or "no_slip" / "free_slip" extrapolated
    boundary_interpolation: str = "first_order"  # mdbc: the ghost's value to first order, or "shepard"
    density_floor: bool = False  # boundary particles' density never below rho0: a wall pushes, never pulls
    verlet_steps: int = 40  # Verlet: a first-order step every this many steps
    rho_band: tuple = (0.5, 2.0)  # allowed rho/rho0 before the run is stopped
    skin_factor: float = 0.1  # neighbour skin as a fraction of the largest support radius
    drives: list = field(default_factory=list)  # PistonDrive per wavemaker, indexed by body
    solids: SolidRegions | None = None  # for the boundary-penetration guard

    @property
    def b(self):
        return self.c0 * self.c0 * self.rho0 / self.gamma  # eq. 14

    def params(self):
        """The run-time numbers of the pair loops, by name."""
        return Params(alpha=self.alpha, eps_xsph=self.xsph_eps, g=self.g, c0=self.c0, rho0=self.rho0, b=self.b,
                      gamma=self.gamma, dp=self.dp, hydro=self.rho0 * self.g / (self.c0 * self.c0),
                      diffuse=2.0 * self.delta * self.c0 / self.rho0, gscale=self.gradient_scale)


MDBC_DRY = 0.1  # mDBC: a ghost node whose Shepard sum is below this share of a full kernel counts as dry
MDBC_WET = 0.7  # mDBC: below this share (a ghost by the free surface) the particle keeps its dynamic density


class BlowUp(RuntimeError):
    """The run cannot go on: names the simulated time, the step, the particle and the criterion."""

    def __init__(self, t, step, particle, criterion, detail):
        self.t, self.step, self.particle, self.criterion = t, step, particle, criterion
        super().__init__(f"stopped at t = {t:.6g} s, step {step}: {criterion} at particle {particle} ({detail})")


class Solver:
    """Steps one scene. Particles are kept sorted: fluid [0, n_fluid), boundary [n_fluid, n_active)."""

    RESET_FIELDS = ("pos", "vel", "rho", "kind")  # what a run changes in the particle set, besides the order

    def __init__(self, setup: SolverSetup):
        parts = setup.particles
        # The solver takes over setup.particles: it reorders and advances them in place (build a new
        # setup for another solver). For reset it keeps only the fields a run changes, in pid order, and
        # of those not the positions where they are the base positions pos0 (a run leaves pos0 as it is)
        # nor the velocities where all are zero.
        fl = parts.kind == FLUID
        if fl.any() and np.ptp(parts.h[fl]) > 0.0:
            raise ValueError("fluid particles must share one smoothing length (one lattice): the fluid pair loop "
                             "and mDBC's ghost pass assume it")
        del fl
        self.setup = setup
        self.p = parts
        order = np.argsort(parts.pid, kind="stable")
        self.initial = {}
        for f in self.RESET_FIELDS:
            a = getattr(parts, f)
            if f == "pos" and np.array_equal(a, parts.pos0):
                self.initial[f] = "pos0"  # reset copies pos0
            elif f == "vel" and not a.any():
                self.initial[f] = 0.0
            else:
                self.initial[f] = a[order]
        del order
        self.dim = parts.dim
        if setup.integrator not in INTEGRATORS:
            raise ValueError(f"unknown integrator {setup.integrator!r}; one of {', '.join(INTEGRATORS)}")
        self.kernel = by_name(setup.scheme.kernel)
        # Only the pair loops of the scene's dimension and Scheme are imported and compiled.
        self.pairs = importlib.import_module(f"sph_ros.core.pairs{self.dim}d").build(setup.scheme)
        h_max = float(parts.h.max())
        support = self.kernel.support * h_max
        self.skin = setup.skin_factor * support
        self.grid = Grid(setup.domain_lo, setup.domain_hi, support + self.skin)
        self.prm = setup.params()
        # mDBC's ghost-node interpolation is compiled only when the scene asks for it
        self.ghost = (mdbc.build(self.kernel, setup.boundary_interpolation == "first_order")
                      if setup.boundary == "mdbc" else None)
        self.velocity_mode = mdbc.VELOCITY.index(setup.boundary_velocity)
        self.relaxing = bool(parts.relax.any())
        self.solids = setup.solids if setup.solids is not None else SolidRegions.none(self.dim)  # for the guard
        # the position updates keep every boundary particle's density at or above this (0: no floor); with
        # a floor a dynamic boundary cannot pull the water in at its waterline (DualSPHysics floors so)
        self.rho_floor = setup.rho0 if setup.density_floor else 0.0
        self.reset()

    def reset(self):
        """Back to the scene's initial state. The per-row arrays of the last run are released before the
        new ones are made, so that a reset needs no more memory than the first start."""
        self.nl = self.integrator = self.acc = self.xsph = self.drho = self.prho2 = self.csound = None
        self.dtmin = self.num = self.den = self.crossed = self.face_rho = self.imposed = None
        order = np.argsort(self.p.pid, kind="stable")
        if np.any(order != np.arange(self.p.n)):
            self.p.permute(order)
        del order
        for f, a in self.initial.items():
            getattr(self.p, f)[...] = getattr(self.p, a) if isinstance(a, str) else a
        n, dim = self.p.n, self.dim
        self.nl = NeighbourList(self.grid, self.kernel.support, self.skin, n, wide_start=self.ghost is not None,
                                zbins=mdbc.ZBINS if self.ghost else 1)
        self.acc = np.zeros((n, dim))
        # the position velocity V (eq. 16); without XSPH it is the velocity itself, not a copy (the pair
        # loops then do not write it, and the position updates read it before they write the velocity)
        self.xsph = np.zeros((n, dim)) if self.setup.scheme.xsph else self.p.vel
        self.drho = np.zeros(n)
        self.prho2 = np.zeros(n)
        self.csound = np.zeros(n)
        self.dtmin = np.zeros(n)
        self.bounds = np.zeros(itg.CHUNKS)  # per row block: largest squared displacement since the build
        self.moved = 0.0  # largest displacement since the neighbour list was built
        sums = self.setup.density == "summation" or self.relaxing
        self.num = np.zeros(n) if sums else None  # kernel sums of _sums, only where they are used
        self.den = np.zeros(n) if sums else None
        nb = max(len(self.setup.drives), 1)
        self.disp = np.zeros(nb)
        self.speed = np.zeros(nb)
        self.disp_half = np.zeros(nb)  # the drives' state at the middle of the step being taken
        self.speed_half = np.zeros(nb)
        for d in self.setup.drives:
            d.reset()
        self.t = 0.0
        self.steps = 0
        self.dt = self.setup.dt or 0.0
        self.removed = 0
        self.crossed = np.zeros(n, np.bool_)  # by pid: fluid particles found past a boundary face
        self.penetrations = 0
        self.penetrations_by = np.zeros(max(len(self.setup.solids.names) if self.setup.solids else 0, 1),
                                        np.int64)  # per solid of setup.solids
        self.first_penetration = None  # (t, step, pid, solid name)
        self.guard_scratch = np.zeros((itg.CHUNKS, itg.GUARD_SLOTS + len(self.penetrations_by)), np.int64)
        self.integrator = INTEGRATORS[self.setup.integrator](self)
        self.face_rho = np.zeros(n) if self.ghost else None  # mdbc: the density at each face point
        self.imposed = np.zeros(n, np.uint8) if self.ghost else None  # mdbc: 1 where the ghost set the density
        self.near = np.zeros(self.grid.ncells, np.uint64)  # per cell: the solids a particle there may be inside
        self.bound = math.inf  # the time-step bound of the last rates (before the CFL factor)
        self._rebuild()
        self.integrator.start(self)

    @property
    def n_boundary(self):
        return self.n_active - self.n_fluid

    def _rebuild(self):
        """Sort the particles (and the integrator's per-row arrays) by cell and list their neighbours."""
        rows = self.integrator.carried + ((self.face_rho,) if self.ghost else ())
        self.n_fluid, nb = self.nl.sort(self.p, rows)
        self.n_active = self.n_fluid + nb
        self.pairs_listed = self.nl.build(self.p, self.n_fluid, self.n_active)
        if self.ghost:  # mDBC: each ghost node's list of fluid neighbours, and the share-out of the rows
            self.ghost.rebuild(self.n_fluid, self.n_active, self.p, self.nl, self.skin)
        sol, g = self.solids, self.grid
        # a particle stays within half the skin of its cell until the next build, and so does a piston:
        # a margin of one cell (> the skin) keeps every particle that can reach a solid
        near_cells(sol.normal, sol.offset, sol.body, sol.ptr, self.disp, g.origin, g.cell, g.strides, g.cell,
                   self.nl.start, self.near)
        self.moved = 0.0

    def _keep_list_valid(self, moved):
        """After a position update that moved some particle by `moved` since the last build: rebuild once
        that is half the skin, so that every pair within the kernel's support of each other is listed
        wherever the rates are next evaluated."""
        self.moved = moved
        if moved >= 0.5 * self.skin:
            self._rebuild()

    def _rates(self):
        p, nl = self.p, self.nl
        if self.ghost:
            self._boundary_values()
        self.bound = self.pairs.rates(self.n_fluid, self.n_active, nl.seg_lo, nl.seg_hi, nl.bins, p.pos, p.vel, p.rho,
                                      p.mass, p.h, self.prho2, self.csound, nl.ptr, nl.split, nl.cnt, nl.nbr, self.prm,
                                      self.acc, self.drho, self.xsph, self.dtmin)
        if self.ghost:  # mDBC: the densities of boundary particles with a wet ghost come from it
            nb = slice(self.n_fluid, self.n_active)
            self.drho[nb][self.imposed[nb] == 1] = 0.0

    def _boundary_values(self):
        """mDBC: every boundary particle's density (and velocity, if asked) from its ghost node."""
        self.ghost(self.n_fluid, self.p, self.speed, self.setup.rho0, self.prm.hydro, self.setup.gamma,
                   self.velocity_mode, MDBC_DRY, MDBC_WET, self.face_rho, self.imposed)

    def face_pressures(self):
        """mDBC: the pressure (eq. 14) at the face point of every active boundary row (NaN for fluid rows)."""
        out = np.full(self.n_active, np.nan)
        face = np.nan_to_num(self.face_rho[self.n_fluid:self.n_active], nan=self.setup.rho0)  # a dry face: no load
        out[self.n_fluid:] = self._tait(face)
        return out

    def time_step_bound(self):
        """The smallest force / viscous bound of the last rates (Monaghan 1992), before the CFL factor."""
        return self.bound

    def _choose_dt(self):
        """The scene's fixed dt, or CFL times the bound of the last rates; a BlowUp if it is not usable."""
        s = self.setup
        dt = s.dt if s.dt else s.cfl * self.time_step_bound()
        if not math.isfinite(dt) or dt <= 0.0:
            raise BlowUp(self.t, self.steps, int(np.argmin(self.dtmin[:self.n_fluid])), "time step", f"dt = {dt}")
        self.dt = dt
        return dt

    def _advance_drives(self, dt):
        """Every wavemaker to t + dt: self.disp, self.speed, and the mid-step state disp_half, speed_half."""
        for k, drive in enumerate(self.setup.drives):
            x, u = drive.advance(self.t + dt, dt)
            self.disp_half[k] = 0.5 * (self.disp[k] + x)
            self.speed_half[k] = 0.5 * (self.speed[k] + u)
            self.disp[k], self.speed[k] = x, u

    def pistons(self, half=False):
        """What the position updates need to impose the pistons' motion: (kind, body, pos0, X, U), with the
        drives' state at the end of the step, or at its middle (half)."""
        p = self.p
        if half:
            return p.kind, p.body, p.pos0, self.disp_half, self.speed_half
        return p.kind, p.body, p.pos0, self.disp, self.speed

    def step(self):
        """Advance one time step with the scene's integrator."""
        s, p = self.setup, self.p
        dt = self.integrator.step(self)
        nf = self.n_fluid
        if s.density == "summation" or self.relaxing:
            self._sums()
        if s.density == "summation":
            p.rho[:nf] = self.num[:nf]  # density summation, eq. 12
        if self.relaxing:
            self._relax_boundary()
        self.t += dt
        self.steps += 1
        self._guard()

    def _sums(self):
        """Kernel sums of every active particle: over all neighbours for fluid rows, fluid ones for boundary."""
        p, nl = self.p, self.nl
        self.pairs.kernel_sums(self.n_fluid, self.n_active, nl.seg_lo, nl.seg_hi, nl.bins, p.pos, p.rho, p.mass, p.h,
                               nl.ptr, nl.split, nl.cnt, nl.nbr, self.num, self.den)

    def _relax_boundary(self):
        """Deck density relaxation (seed eq. 18, as we read it): a flagged boundary particle takes the
        Shepard-averaged density of its fluid neighbours, sum m W / sum (m/rho) W, and rho0 when dry."""
        sel = slice(self.n_fluid, self.n_active)
        flag = self.p.relax[sel] == 1
        wet = self.den[sel] > 1e-3 * self.num[sel].max(initial=0.0) / self.setup.rho0
        rho = self.p.rho[sel]
        rho[flag & wet] = self.num[sel][flag & wet] / self.den[sel][flag & wet]
        rho[flag & ~wet] = self.setup.rho0

    def _guard(self):
        s, p = self.setup, self.p
        sol = self.solids
        code, i, removed, crossings, ci, cs = itg.guard(
            self.n_fluid, self.n_active, p.pos, p.vel, p.rho, p.kind, p.pid, s.domain_lo, s.domain_hi,
            s.rho_band[0] * s.rho0, s.rho_band[1] * s.rho0, sol.normal, sol.offset, sol.body, sol.ptr, self.disp,
            self.nl.keys, self.near, self.crossed, self.penetrations_by, self.guard_scratch)
        self.removed += removed
        if crossings:
            if not self.penetrations:
                self.first_penetration = (self.t, self.steps, int(p.pid[ci]), sol.names[cs])
            self.penetrations += crossings
        if code == itg.NON_FINITE:
            raise BlowUp(self.t, self.steps, int(p.pid[i]), "non-finite state",
                         f"x = {p.pos[i].tolist()}, u = {p.vel[i].tolist()}, rho = {p.rho[i]}")
        if code == itg.DENSITY_BAND:
            raise BlowUp(self.t, self.steps, int(p.pid[i]), "density outside the allowed band",
                         f"rho/rho0 = {p.rho[i] / s.rho0:.4f}, allowed [{s.rho_band[0]}, {s.rho_band[1]}]")
        if sol.stop_after is not None and self.penetrations > sol.stop_after:
            raise BlowUp(self.t, self.steps, int(p.pid[ci]), "boundary penetration",
                         f"{self.penetrations} fluid particles found past a boundary face (last: {sol.names[cs]} at "
                         f"x = {p.pos[ci].tolist()}), allowed {sol.stop_after}")
        if removed:
            self._rebuild()  # after the messages above: it reorders the particles

    # --- read-only views for measurements and outputs -------------------------------------------
    def fluid(self):
        nf = self.n_fluid
        return self.p.pos[:nf], self.p.vel[:nf], self.p.rho[:nf]

    def density_error(self):
        """max |rho/rho0 - 1| over the fluid."""
        rho = self.p.rho[:self.n_fluid]
        return float(np.max(np.abs(rho / self.setup.rho0 - 1.0))) if rho.size else 0.0

    def energy(self):
        """Kinetic and gravitational potential energy of the fluid (J, or J/m in 2D)."""
        pos, vel, _ = self.fluid()
        m = self.p.mass[:self.n_fluid]
        return float(0.5 * np.sum(m * np.sum(vel * vel, axis=1))), float(self.setup.g * np.sum(m * pos[:, -1]))

    def elastic_energy(self):
        """Internal energy of the weakly compressible fluid, sum m e(rho) with de = P/rho^2 drho and the
        Tait P of eq. 14: e = B [(rho^(g-1) - rho0^(g-1)) / ((g-1) rho0^g) + 1/rho - 1/rho0] (J, or J/m)."""
        s = self.setup
        rho = self.p.rho[:self.n_fluid]
        g1 = s.gamma - 1.0
        e = s.b * ((rho ** g1 - s.rho0 ** g1) / (g1 * s.rho0 ** s.gamma) + 1.0 / rho - 1.0 / s.rho0)
        return float(np.sum(self.p.mass[:self.n_fluid] * e))

    def pressures(self):
        """Pressure of every active particle by eq. 14 (refreshed from the current density)."""
        return self._tait(self.p.rho[:self.n_active])

    def _tait(self, rho):
        """P = B [(rho/rho0)^gamma - 1] (eq. 14) of an array of densities."""
        s = self.setup
        return s.b * ((rho / s.rho0) ** s.gamma - 1.0)

    def is_piston(self):
        return self.p.kind[:self.n_active] == PISTON

    def is_fluid(self):
        return self.p.kind[:self.n_active] == FLUID
