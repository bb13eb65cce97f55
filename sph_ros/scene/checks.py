"""Geometric and physical consistency of a validated scene, before any particle is made."""
import os
import warnings

import numpy as np

from ..core.wavemaker import Script
from ..core.stepping import acoustic_cfl
from .derived import BYTES_PER_PARTICLE, domain_box, estimate_particles, spacing, stable_dt_limit, water_depth

EPS = 1e-9


class UnstableDtWarning(UserWarning):
    """A fixed dt above the stability limit, run anyway because the scene allows it explicitly."""


def check_geometry(scene):
    """Return a list of (field, message); empty when the scene is consistent."""
    problems = []
    tank = scene["tank"]
    if tank["min"] is None or tank["max"] is None:
        return [("tank", "missing: water needs a container; give tank.min and tank.max (walls: [] for free fluid)")]
    lo, hi = np.array(tank["min"]), np.array(tank["max"])
    if np.any(hi <= lo):
        return [("tank.max", f"{tank['max']} must exceed tank.min {tank['min']} on every axis")]
    dlo, dhi = domain_box(scene)
    if np.any(dhi <= dlo):
        problems.append(("domain.max", f"{dhi.tolist()} must exceed domain.min {dlo.tolist()} on every axis"))
    _boxes_inside(scene["fluid"], "fluid", lo, hi, "the tank", problems)
    _boxes_inside(scene["structures"], "structures", dlo, dhi, "the domain", problems)
    _no_overlap(scene["structures"], problems)
    _unique_names(scene, problems)
    _wavemakers(scene, lo, hi, problems)
    for i, s in enumerate(scene["slopes"]):
        if np.allclose(s["start"], s["end"]):
            problems.append((f"slopes[{i}].end", f"{s['end']} equals start: a slope needs two distinct points"))
    for i, g in enumerate(scene["measurements"]["gauges"]):
        if not lo[0] <= g["x"] <= hi[0]:
            problems.append((f"measurements.gauges[{i}].x", f"{g['x']} is outside the tank [{lo[0]}, {hi[0]}]"))
    for kind in ("probes", "pressure_probes"):
        for i, p in enumerate(scene["measurements"][kind]):
            if np.any(np.array(p["point"]) < dlo) or np.any(np.array(p["point"]) > dhi):
                problems.append((f"measurements.{kind}[{i}].point", f"{p['point']} is outside the domain"))
    _physics(scene, problems)
    if not problems:
        _memory(scene, problems)
    return problems


def _boxes_inside(boxes, field, lo, hi, where, problems):
    for i, b in enumerate(boxes):
        bl, bh = np.array(b["min"]), np.array(b["max"])
        if np.any(bh <= bl):
            problems.append((f"{field}[{i}].max", f"{b['max']} must exceed {field}[{i}].min {b['min']} on every axis"))
        elif np.any(bl < lo - EPS) or np.any(bh > hi + EPS):
            problems.append((f"{field}[{i}]", f"box {b['min']}..{b['max']} lies outside {where} "
                                              f"{lo.tolist()}..{hi.tolist()}"))


def _no_overlap(structures, problems):
    for i, a in enumerate(structures):
        for j in range(i):
            b = structures[j]
            if np.all(np.array(a["min"]) < np.array(b["max"])) and np.all(np.array(b["min"]) < np.array(a["max"])):
                problems.append((f"structures[{i}]", f"'{a['name']}' overlaps structures[{j}] '{b['name']}'"))


def _unique_names(scene, problems):
    lists = [("structures", scene["structures"]), ("wavemakers", scene["wavemakers"])] + [
        (f"measurements.{k}", v) for k, v in scene["measurements"].items()]
    for field, items in lists:
        seen = set()
        for i, it in enumerate(items):
            name = it["name"]
            if not name or not all(c.isalnum() or c == "_" for c in name):
                problems.append((f"{field}[{i}].name", f"{name!r}: use letters, digits and _ (it names a ROS topic)"))
            if name in seen:
                problems.append((f"{field}[{i}].name", f"{name!r} is used twice"))
            seen.add(name)


def _wavemakers(scene, lo, hi, problems):
    dx, ds, h, hb, layers = spacing(scene)
    g = scene["physics"]["gravity"]
    for i, w in enumerate(scene["wavemakers"]):
        f = f"wavemakers[{i}]"
        lim = w["limits"]
        if not lo[0] < w["x"] < hi[0]:
            problems.append((f"{f}.x", f"{w['x']} is outside the tank ({lo[0]}, {hi[0]})"))
            continue
        back = w["x"] - lim["stroke"] - layers * ds
        if back < lo[0] - EPS:
            problems.append((f"{f}.limits.stroke", f"{lim['stroke']} m: the paddle would reach x = {back:.4g} m, "
                                                   f"behind the tank wall at {lo[0]} m (at most "
                                                   f"{w['x'] - lo[0] - layers * ds:.4g} m)"))
        if w["script"] is None:
            continue
        script = Script(w["script"], water_depth(scene), g)
        ts = np.linspace(0.0, scene["time"]["t_end"], 2001)
        xs = np.array([script.displacement(t) for t in ts])
        if np.max(np.abs(xs)) > lim["stroke"] * (1 + 1e-6):
            problems.append((f"{f}.script", f"reaches |X| = {np.max(np.abs(xs)):.4g} m, beyond limits.stroke = "
                                            f"{lim['stroke']} m"))
        us = np.gradient(xs, ts)
        if np.max(np.abs(us)) > lim["velocity"] * 1.01:
            problems.append((f"{f}.script", f"reaches |U| = {np.max(np.abs(us)):.4g} m/s, beyond limits.velocity "
                                            f"= {lim['velocity']} m/s"))


def _physics(scene, problems):
    phys, time = scene["physics"], scene["time"]
    if phys["gravity"] == 0.0 and not phys["c0"]:
        problems.append(("physics.c0", "required when physics.gravity is 0 (c0 = 10 sqrt(g H) needs g)"))
        return
    band = scene["guards"]["density_band"]
    if len(band) != 2 or not band[0] < 1.0 < band[1]:
        problems.append(("guards.density_band", f"{band}: expected [low, high] with low < 1 < high (rho/rho0)"))
    if time["dt"] is not None:
        limit = stable_dt_limit(scene)
        rule = f"{acoustic_cfl(time['integrator']):g} h / c0 for {time['integrator']}"
        if time["dt"] > limit and not time["allow_unstable_dt"]:
            problems.append(("time.dt", f"{time['dt']:g} s exceeds the stability limit {limit:.4g} s "
                                        f"({rule}); lower it, leave it null for the variable step, or set "
                                        f"time.allow_unstable_dt: true"))
        elif time["dt"] > limit:
            warnings.warn(f"time.dt = {time['dt']:g} s exceeds the stability limit {limit:.4g} s ({rule}); "
                          f"running anyway (time.allow_unstable_dt: true)", UnstableDtWarning, stacklevel=2)
    if time["dt"] is not None and time["dt"] > time["t_end"]:
        problems.append(("time.dt", f"{time['dt']:g} s is longer than time.t_end = {time['t_end']:g} s"))


def _memory(scene, problems):
    nf, nb = estimate_particles(scene)
    need = (nf + nb) * BYTES_PER_PARTICLE[scene["dimensions"]]
    avail = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    if need > 0.7 * avail:
        problems.append(("resolution.dx", f"{scene['resolution']['dx']:g} m gives about {nf + nb:.3g} particles, "
                                          f"needing {need / 2**30:.3g} GiB; {0.7 * avail / 2**30:.3g} GiB may be "
                                          f"used here: increase dx"))
