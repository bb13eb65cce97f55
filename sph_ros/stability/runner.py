"""Run one row of the stability suite: load its scene with the row's overrides, step the solver
(no outputs written), and measure what the table reports."""
import math
import time
import traceback

import numpy as np

from ..core.solver import BlowUp, Solver
from ..measure import Measurements
from ..scene import SceneError, load_scene
from ..scene.derived import sound_speed, stable_dt_limit, water_depth
from ..scene.geometry import build_setup


def _fluid_energy(solver, floor):
    """Kinetic + potential energy of the fluid (potential from the tank floor), as finite numbers or None."""
    ek, ep = solver.energy()
    ep -= solver.setup.g * float(np.sum(solver.p.mass[:solver.n_fluid])) * floor
    e = ek + ep
    return e if math.isfinite(e) else None


def run_case(case, quick):
    """Returns the row: the case's expectation and what happened."""
    overrides = case.overrides(quick)
    row = {"name": case.name, "group": case.group, "scene": case.scene, "overrides": overrides,
           "expect": case.expect, "what": case.what, "known": case.known_in(quick), "checks": []}
    try:
        scene = load_scene(case.scene_path(), overrides)
    except SceneError as e:
        row.update(outcome="refused", stable=False, criterion="refused at load", step=None, t=None,
                   message=str(e), fields=[f for f, _ in e.problems])
        return row
    solver = Solver(build_setup(scene))
    meas = Measurements(scene, solver)
    depth = water_depth(scene)
    floor = scene["tank"]["min"][-1]
    t_end = scene["time"]["t_end"]
    e0 = _fluid_energy(solver, floor)
    probes = [p["point"] for p in scene["measurements"]["pressure_probes"]]
    track = Track(case, scene, solver, meas, depth)
    max_rho = 0.0
    outcome, criterion, message = "stable", None, ""
    wall = time.perf_counter()
    try:
        while solver.t < t_end - 1e-12:
            if case.control:
                case.control(solver, track)
            solver.step()
            max_rho = max(max_rho, solver.density_error())
            if probes:
                track.pressure.append((solver.t, *meas.probe_values(np.array(probes))[1]))
            track.every_step()
    except BlowUp as e:
        outcome, criterion, message = "caught", e.criterion, str(e)
        row.update(step=e.step, t=e.t, particle=e.particle)
    except Exception as e:  # a crash is a finding of the suite, not the end of it
        outcome, criterion, message = "crashed", type(e).__name__, traceback.format_exc(limit=-3)
        row.update(step=solver.steps, t=solver.t, particle=None)
    wall = time.perf_counter() - wall
    e1 = _fluid_energy(solver, floor)
    row.update(
        outcome=outcome, stable=outcome == "stable", criterion=criterion, message=message,
        steps=solver.steps, sim_time=solver.t, t_end=t_end, wall_s=wall,
        particles_fluid=int(solver.n_fluid), particles_total=int(solver.p.n),
        max_density_error=max_rho,
        energy_drift=(e1 - e0) / e0 if e0 and e1 is not None else None,
        penetrations=int(solver.penetrations), first_penetration=solver.first_penetration,
        penetrations_by={n: int(k) for n, k in zip(solver.setup.solids.names, solver.penetrations_by) if k},
        particles_lost=int(solver.removed),
        dt_limit=stable_dt_limit(scene), h=scene["resolution"]["dx"] * scene["resolution"]["h_over_dx"],
        c0=sound_speed(scene), sqrt_gH=math.sqrt(scene["physics"]["gravity"] * depth),
        dt_fixed=scene["time"]["dt"], last_dt=solver.dt)
    row.update(track.results())
    for name, k in zip(solver.setup.solids.names, solver.penetrations_by):  # e.g. penetrations_deck
        row[f"penetrations_{name.split()[-1]}"] = int(k)
    row["checks"] = [check(row, *c) for c in case.checks]
    return row


def check(row, key, op, bound, why):
    """A bound on a row value: op '<' bounds its magnitude from above, '>' the value from below."""
    v = row.get(key)
    ok = v is not None and (abs(v) < bound if op == "<" else v > bound)
    return {"key": key, "op": op, "value": v, "bound": bound, "why": why, "ok": ok}


class Track:
    """Per-step measurements a row asks for, beyond the ones every row reports."""

    def __init__(self, case, scene, solver, meas, depth):
        self.case, self.scene, self.solver, self.meas, self.depth = case, scene, solver, meas, depth
        self.pressure = []  # (t, p at each pressure probe)
        self.speed = []  # (t, max fluid speed)
        self.level = []  # (t, surface at the first gauge)
        self.rejected = []  # (t, reason) of controller commands the drive refused
        self.next_sample = 0.0
        self.sample_every = case.sample_every

    def every_step(self):
        s = self.solver
        if not self.sample_every:
            return
        vel = s.p.vel[:s.n_fluid]
        self.speed.append((s.t, float(np.sqrt(np.max(np.sum(vel * vel, axis=1)))) if len(vel) else 0.0))
        if s.t >= self.next_sample:
            self.next_sample += self.sample_every
            gauges = self.scene["measurements"]["gauges"]
            if gauges:
                g = gauges[0]
                self.level.append((s.t, self.meas.surface(g["x"], g["y"])))

    def results(self):
        out = {}
        g, rho0 = self.scene["physics"]["gravity"], self.scene["physics"]["rho0"]
        if self.pressure:
            t = np.array([p[0] for p in self.pressure])
            p = np.array([p[1] for p in self.pressure]) / (rho0 * g * self.depth)
            out.update(pressure_peak=float(np.nanmax(p)) if np.isfinite(p).any() else None,
                       pressure_noise=pressure_noise(t, p))
        if self.speed:
            settle = self.case.settle
            sp = [v for t, v in self.speed if t >= settle]
            out["max_speed_over_sqrt_gH"] = max(sp) / math.sqrt(g * self.depth) if sp else None
        if self.level:
            settle = self.case.settle
            lv = [z for t, z in self.level if t >= settle]
            if lv:
                out.update(surface_start=lv[0], surface_end=lv[-1], surface_drift=lv[-1] - lv[0],
                           surface_range=max(lv) - min(lv))
        if self.case.control:
            out["commands_rejected"] = len(self.rejected)
            out["rejections"] = sorted({r for _, r in self.rejected})[:3]
        return out


def pressure_noise(t, p, window=0.02):
    """RMS of the pressure signal about its running mean over `window` seconds, while the probe is
    wet (p not NaN): the high-frequency acoustic noise of weakly compressible SPH."""
    ok = np.isfinite(p)
    if ok.sum() < 10:
        return None
    t, p = t[ok], p[ok]
    csum = np.concatenate([[0.0], np.cumsum(p)])
    lo = np.searchsorted(t, t - 0.5 * window)
    hi = np.searchsorted(t, t + 0.5 * window, side="right")
    mean = (csum[hi] - csum[lo]) / (hi - lo)
    return float(np.sqrt(np.mean((p - mean) ** 2)))
