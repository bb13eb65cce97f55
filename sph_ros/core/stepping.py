"""The time integrators (`time.integrator`), each with its stable-step rule.

- `predictor_corrector`: Monaghan (1989), the seed's: two rate evaluations per step.
- `verlet`: Monaghan (1994), as DualSPHysics: one rate evaluation per step, leapfrog over 2 dt with a
  first-order step every `verlet_steps` steps.
- `symplectic`: position Verlet (drift-kick-drift, Leimkuhler & Reich): one rate evaluation per step,
  at the half step, from a state extrapolated with the last rates.

Variable dt for all three: dt = CFL min(sqrt(h / |a|), h / (c + max |mu|)) (Monaghan 1992), from the
last rates. A fixed dt must stay below acoustic_cfl h / c0, with omega ~ c0 / h the fastest acoustic
frequency: the drift-kick-drift pair is stable on an undamped oscillation for omega dt < 2 and the
leapfrog over 2 dt for omega dt < 1, so with a margin of 5, 0.4 (symplectic) and 0.2 (Verlet); the
predictor-corrector (explicit midpoint) grows an undamped oscillation by 1 + (omega dt)^4 / 8 a step
at any dt, which the artificial viscosity outweighs: 0.4, the seed's limit, which the stability
suite's dt sweep brackets (stable at 1x, caught at 1.5x).
"""
import numpy as np

from . import integrator as itg


class PredictorCorrector:
    """Monaghan (1989): rates at t^n, x^{n+1/2} = x^n + dt/2 V^n, rates at t^{n+1/2}, corrector."""

    name = "predictor_corrector"
    evaluations = 2
    acoustic_cfl = 0.4

    def __init__(self, s):
        n, dim = s.p.n, s.dim
        self.pos_n = np.empty((n, dim))
        self.vel_n = np.empty((n, dim))
        self.rho_n = np.empty(n)
        self.carried = (self.pos_n, self.vel_n, self.rho_n)

    def start(self, s):
        pass

    def step(self, s):
        p = s.p
        s._rates()
        dt = s._choose_dt()
        s._advance_drives(dt)
        nf, na = s.n_fluid, s.n_active
        s._keep_list_valid(itg.advance(nf, na, 0.5 * dt, self.pos_n, self.vel_n, self.rho_n, s.xsph, s.acc, s.drho,
                                       p.pos, p.vel, p.rho, s.nl.pos_built, s.bounds, True,
                                       *s.pistons(half=True), s.rho_floor))  # predictor; saves t^n
        s._rates()
        s._keep_list_valid(itg.advance(s.n_fluid, s.n_active, dt, self.pos_n, self.vel_n, self.rho_n, s.xsph, s.acc,
                                       s.drho, p.pos, p.vel, p.rho, s.nl.pos_built, s.bounds, False,
                                       *s.pistons(), s.rho_floor))  # corrector
        return dt


class Verlet:
    """Monaghan (1994) Verlet: one rate evaluation at t^n; every verlet_steps-th step is first order."""

    name = "verlet"
    evaluations = 1
    acoustic_cfl = 0.2

    def __init__(self, s):
        n, dim = s.p.n, s.dim
        self.every = s.setup.verlet_steps
        self.vel_m1 = np.empty((n, dim))
        self.rho_m1 = np.empty(n)
        self.carried = (self.vel_m1, self.rho_m1)

    def start(self, s):
        pass  # the first step is a first-order one: it needs no state at t^{-1}

    def step(self, s):
        p = s.p
        s._rates()
        dt = s._choose_dt()
        s._advance_drives(dt)
        euler = s.steps % self.every == 0
        s._keep_list_valid(itg.verlet_advance(s.n_fluid, s.n_active, dt, euler, p.pos, p.vel, p.rho, self.vel_m1,
                                              self.rho_m1, s.xsph, s.acc, s.drho, s.nl.pos_built, s.bounds,
                                              *s.pistons(), s.rho_floor))
        return dt


class Symplectic:
    """Position Verlet: drift dt/2, rates at t^{n+1/2}, kick dt, drift dt/2. The step size comes from the
    last rates (those of the previous half step; at the start, rates at t = 0)."""

    name = "symplectic"
    evaluations = 1
    acoustic_cfl = 0.4

    def __init__(self, s):
        n, dim = s.p.n, s.dim
        self.vel_n = np.empty((n, dim))
        self.rho_n = np.empty(n)
        self.xs = s.setup.scheme.xsph
        self.corr = np.zeros((n if self.xs else 0, dim))  # XSPH correction of the last rates (none without XSPH)
        self.carried = (self.vel_n, self.rho_n) + ((self.corr,) if self.xs else ()) + (s.acc, s.drho)

    def start(self, s):
        s._rates()
        nf = s.n_fluid
        if self.xs:
            self.corr[:nf] = s.xsph[:nf] - s.p.vel[:nf]

    def step(self, s):
        p = s.p
        dt = s._choose_dt()
        s._advance_drives(dt)
        s._keep_list_valid(itg.symplectic_drift(s.n_fluid, s.n_active, dt, p.pos, p.vel, p.rho, self.vel_n,
                                                self.rho_n, self.xs, self.corr, s.acc, s.drho, s.nl.pos_built,
                                                s.bounds, *s.pistons(half=True), s.rho_floor))
        s._rates()
        s._keep_list_valid(itg.symplectic_kick_drift(s.n_fluid, s.n_active, dt, p.pos, p.vel, p.rho, self.vel_n,
                                                     self.rho_n, self.xs, self.corr, s.xsph, s.acc, s.drho,
                                                     s.nl.pos_built, s.bounds, *s.pistons(), s.rho_floor))
        return dt


INTEGRATORS = {c.name: c for c in (PredictorCorrector, Verlet, Symplectic)}


def acoustic_cfl(name):
    """The fixed-dt limit factor C of dt <= C h / c0 for the integrator name."""
    return INTEGRATORS[name].acoustic_cfl
