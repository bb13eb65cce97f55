"""Geometric and physical consistency of a validated scene, and its cost, before any particle is made.

`check_geometry(scene)` returns every problem as (field, message). The memory check counts every
source of particles and of memory the run would allocate (fluid, tank walls, slopes, structures at
their own spacing, pistons, the domain's cell grid, the neighbour list) against a budget
(`max_memory`, default `default_memory_budget()`), and names the largest part.
"""
import math
import os
import re
import warnings

import numpy as np

from ..core.wavemaker import Script
from ..core.stepping import acoustic_cfl
from .derived import boundary_h, domain_box, spacing, stable_dt_limit, support, tank_box, water_depth
from .structures import overlap

EPS = 1e-9
# Peak resident set per particle, measured at 300k-400k particles with h/dx = 1.3 (1050 B in 2D,
# 1150 B in 3D), less the neighbour list at that h/dx, which NEIGHBOUR_BYTES counts apart.
PARTICLE_BYTES = {2: 940, 3: 740}
NEIGHBOUR_BYTES = 4 * 1.05  # an int32 index per listed pair, and the 5 % the list may grow into
CELL_BYTES = 32  # the cell grid's start and fill arrays (int64, two entries per cell each)
RAM_SHARE = 0.7  # of the memory available to this process: the default budget


class UnstableDtWarning(UserWarning):
    """A fixed dt above the stability limit, run anyway because the scene allows it explicitly."""


class SchemeWarning(UserWarning):
    """A combination of scheme options known to misbehave (docs/stability.md says how)."""


class ThinStructureWarning(UserWarning):
    """A box one boundary row thick between two wetted faces: its force reads no load across it."""


def check_geometry(scene, max_memory=None):
    """Return a list of (field, message); empty when the scene is consistent and affordable."""
    problems = []
    tank = scene.tank
    if tank.min is None or tank.max is None:
        return [("tank", "missing: water needs a container; give tank.min and tank.max (walls: [] for free fluid)")]
    lo, hi = tank_box(scene)
    if np.any(hi <= lo):
        return [("tank.max", f"{tank.max} must exceed tank.min {tank.min} on every axis")]
    dlo, dhi = domain_box(scene)
    if np.any(dhi <= dlo):
        problems.append(("domain.max", f"{dhi.tolist()} must exceed domain.min {dlo.tolist()} on every axis"))
        return problems
    _boxes_inside(scene.fluid, "fluid", lo, hi, "the tank", problems)
    _boxes_inside(scene.fluid, "fluid", dlo, dhi, "the domain (fluid outside it is removed at once)", problems)
    _fluid_overlap(scene.fluid, problems)
    _structures(scene, dlo, dhi, problems)
    _unique_names(scene, problems)
    _wavemakers(scene, lo, hi, problems)
    for i, s in enumerate(scene.slopes):
        if np.allclose(s.start, s.end):
            problems.append((f"slopes[{i}].end", f"{s.end} equals start: a slope needs two distinct points"))
        for end in ("start", "end"):
            p = getattr(s, end)
            if not (dlo[0] - EPS <= p[0] <= dhi[0] + EPS and dlo[-1] - EPS <= p[1] <= dhi[-1] + EPS):
                problems.append((f"slopes[{i}].{end}", f"{p} lies outside the domain (x in [{dlo[0]:.4g}, "
                                                       f"{dhi[0]:.4g}], z in [{dlo[-1]:.4g}, {dhi[-1]:.4g}])"))
    _measurements(scene, lo, hi, dlo, dhi, problems)
    _physics(scene, problems)
    if not problems:
        _memory(scene, problems, max_memory)
    if not problems:
        _has_fluid(scene, problems)
    return problems


def _boxes_inside(boxes, field, lo, hi, where, problems):
    for i, b in enumerate(boxes):
        bl, bh = np.array(b.min), np.array(b.max)
        if np.any(bh <= bl):
            if where.startswith("the tank"):
                problems.append((f"{field}[{i}].max", f"{b.max} must exceed {field}[{i}].min {b.min} on every axis"))
        elif np.any(bl < lo - EPS) or np.any(bh > hi + EPS):
            problems.append((f"{field}[{i}]", f"box {b.min}..{b.max} lies outside {where} "
                                              f"{lo.tolist()}..{hi.tolist()}"))


def _fluid_overlap(blocks, problems):
    """Blocks may touch, not overlap: the lattice of each fills its own box, so an overlap would hold
    two lattices, twice the mass, in the shared volume."""
    for i, a in enumerate(blocks):
        for j in range(i):
            b = blocks[j]
            if np.all(np.array(a.min) < np.array(b.max) - EPS) and np.all(np.array(b.min) < np.array(a.max) - EPS):
                problems.append((f"fluid[{i}]", f"box {a.min}..{a.max} overlaps fluid[{j}] {b.min}..{b.max}: "
                                                "blocks may touch but not overlap (the shared volume would hold "
                                                "twice the water); split them"))


def _structures(scene, dlo, dhi, problems):
    dim = scene.dimensions
    ds = spacing(scene)[1]
    ok = []
    for i, s in enumerate(scene.structures):
        f = f"structures[{i}]"
        if s.kind == "cylinder":
            if dim != 3:
                problems.append((f"{f}.kind", "'cylinder' needs a 3D scene (in the x-z plane of a 2D scene a "
                                              "vertical cylinder is a box: use kind box)"))
                continue
            sds = s.spacing(ds)
            if s.top <= s.bottom:
                problems.append((f"{f}.top", f"{s.top} must exceed {f}.bottom {s.bottom}"))
                continue
            if s.radius < sds or s.top - s.bottom < sds:
                problems.append((f"{f}.radius", f"radius {s.radius} m and height {s.top - s.bottom:.4g} m must be "
                                                f"at least the boundary spacing {sds:g} m (its particles' rows)"))
                continue
        else:
            if np.any(np.array(s.max) <= np.array(s.min)):
                problems.append((f"{f}.max", f"{s.max} must exceed {f}.min {s.min} on every axis"))
                continue
            _thin_box(s, f, ds, scene.tank.min[-1])
        slo, shi = s.bbox()
        if np.any(slo < dlo - EPS) or np.any(shi > dhi + EPS):
            problems.append((f, f"{s.kind} {slo.tolist()}..{shi.tolist()} lies outside the domain "
                                f"{dlo.tolist()}..{dhi.tolist()}"))
            continue
        for j, other in ok:
            if overlap(s, other):
                problems.append((f, f"'{s.name}' overlaps structures[{j}] '{other.name}'"))
        ok.append((i, s))


def _thin_box(s, f, ds, floor):
    """Warn when a box is a single row of boundary particles between two wetted faces (a thin deck): the
    row's two area vectors cancel (scene/structures.py), so its force reads no load across it."""
    sds = s.spacing(ds)
    for d, e in enumerate(np.subtract(s.max, s.min)):
        standing = d == len(s.min) - 1 and s.min[d] <= floor + sds
        if not standing and round(e / sds) < 2:
            axis = ("xyz" if len(s.min) == 3 else "xz")[d]
            warnings.warn(f"{f} '{s.name}' is one boundary row thick along {axis} ({e:g} m at spacing {sds:g} m): "
                          f"its force reads no load across it; make it at least {1.5 * sds:g} m thick or give it "
                          f"dx <= {e / 2:g}", ThinStructureWarning, stacklevel=4)


def _unique_names(scene, problems):
    """Names are checked against the ROS topic grammar by the schema (schema.NAME); here: each once."""
    m = scene.measurements
    lists = [("structures", scene.structures), ("wavemakers", scene.wavemakers)] + [
        (f"measurements.{k}", m[k]) for k in m]
    for field, items in lists:
        seen = set()
        for i, it in enumerate(items):
            if it.name in seen:
                problems.append((f"{field}[{i}].name", f"{it.name!r} is used twice"))
            seen.add(it.name)


def _wavemakers(scene, lo, hi, problems):
    dx, ds, h, hb, layers = spacing(scene)
    g = scene.physics.gravity
    for i, w in enumerate(scene.wavemakers):
        f = f"wavemakers[{i}]"
        lim = w.limits
        if not lo[0] < w.x < hi[0]:
            problems.append((f"{f}.x", f"{w.x} is outside the tank ({lo[0]}, {hi[0]})"))
            continue
        back = w.x - lim.stroke - layers * ds
        if back < lo[0] - EPS:
            problems.append((f"{f}.limits.stroke", f"{lim.stroke} m: the paddle would reach x = {back:.4g} m, "
                                                   f"behind the tank wall at {lo[0]} m (at most "
                                                   f"{w.x - lo[0] - layers * ds:.4g} m)"))
        if w.script is None or not scene.fluid:
            continue
        script = Script(w.script, water_depth(scene), g)
        ts = np.linspace(0.0, scene.time.t_end, 2001)
        xs = np.array([script.displacement(t) for t in ts])
        if np.max(np.abs(xs)) > lim.stroke * (1 + 1e-6):
            problems.append((f"{f}.script", f"reaches |X| = {np.max(np.abs(xs)):.4g} m, beyond limits.stroke = "
                                            f"{lim.stroke} m"))
        us = np.gradient(xs, ts)
        if np.max(np.abs(us)) > lim.velocity * 1.01:
            problems.append((f"{f}.script", f"reaches |U| = {np.max(np.abs(us)):.4g} m/s, beyond limits.velocity "
                                            f"= {lim.velocity} m/s"))


def _measurements(scene, lo, hi, dlo, dhi, problems):
    """A gauge outside the tank, or a probe outside the domain, would read a constant for ever."""
    m = scene.measurements
    for i, g in enumerate(m.gauges):
        if not lo[0] <= g.x <= hi[0]:
            problems.append((f"measurements.gauges[{i}].x", f"{g.x} is outside the tank [{lo[0]}, {hi[0]}]"))
        if scene.dimensions == 3 and not lo[1] <= g.y <= hi[1]:
            problems.append((f"measurements.gauges[{i}].y", f"{g.y} is outside the tank [{lo[1]}, {hi[1]}]"))
        if scene.dimensions == 2 and g.y != 0.0:
            problems.append((f"measurements.gauges[{i}].y", f"{g.y}: a 2D scene has no y (leave it out)"))
    for kind in ("probes", "pressure_probes"):
        for i, p in enumerate(m[kind]):
            if np.any(np.array(p.point) < dlo) or np.any(np.array(p.point) > dhi):
                problems.append((f"measurements.{kind}[{i}].point", f"{p.point} is outside the domain "
                                                                    f"{dlo.tolist()}..{dhi.tolist()}"))


def _physics(scene, problems):
    phys, time = scene.physics, scene.time
    if phys.gravity == 0.0 and not phys.c0:
        problems.append(("physics.c0", "required when physics.gravity is 0 (c0 = 10 sqrt(g H) needs g)"))
        return
    band = scene.guards.density_band
    if len(band) != 2 or not band[0] < 1.0 < band[1]:
        problems.append(("guards.density_band", f"{band}: expected [low, high] with low < 1 < high (rho/rho0)"))
    if time.dt is not None:
        limit = stable_dt_limit(scene)
        rule = f"{acoustic_cfl(time.integrator):g} h / c0 for {time.integrator}"
        if time.dt > limit and not time.allow_unstable_dt:
            problems.append(("time.dt", f"{time.dt:g} s exceeds the stability limit {limit:.4g} s "
                                        f"({rule}); lower it, leave it null for the variable step, or set "
                                        f"time.allow_unstable_dt: true"))
        elif time.dt > limit:
            warnings.warn(f"time.dt = {time.dt:g} s exceeds the stability limit {limit:.4g} s ({rule}); "
                          f"running anyway (time.allow_unstable_dt: true)", UnstableDtWarning, stacklevel=3)
    if scene.boundary.method == "mdbc" and scene.boundary.interpolation == "first_order" and not phys.density_diffusion:
        warnings.warn("boundary.interpolation first_order without density diffusion (physics.density_diffusion 0): "
                      "water at rest starts to move (the seed's scheme: 18 % of sqrt(g H) within 10 s, against 0.66 % "
                      "with boundary.interpolation shepard, the default without density diffusion; "
                      "docs/stability.md)", SchemeWarning, stacklevel=3)
    if time.dt is not None and time.dt > time.t_end:
        problems.append(("time.dt", f"{time.dt:g} s is longer than time.t_end = {time.t_end:g} s"))


# --- cost -------------------------------------------------------------------------------------------
def _ball(r, dim):
    return math.pi * r * r if dim == 2 else 4.0 / 3.0 * math.pi * r ** 3


def memory_parts(scene):
    """What the run would allocate, before anything is: [(field, what, particles, bytes)], fluid first.
    Upper estimates: the fluid's lattice before solids take their share, every tank wall, every face of
    every structure at its own spacing (and its inside when filled), slopes across the tank in 3D,
    pistons from below the floor to the tank top, the domain's cell grid, and the neighbour list."""
    dim = scene.dimensions
    dx, ds, h, hb, layers = spacing(scene)
    per = PARTICLE_BYTES[dim]
    lo, hi = tank_box(scene)
    ext = hi - lo
    parts = []
    n_fluid = 0.0
    for b in scene.fluid:
        n_fluid += float(np.prod(np.floor(np.maximum(np.subtract(b.max, b.min), 0.0) / dx + 1e-9)))
    parts.append(("resolution.dx", f"the fluid ({n_fluid:.3g} particles at dx = {dx:g} m)", n_fluid, n_fluid * per))
    walls = set(scene.tank.walls)
    if dim == 2:
        surface = (ext[0] + 2 * layers * ds) * ("bottom" in walls) + ext[1] * (("left" in walls) + ("right" in walls))
    else:
        surface = ((ext[0] + 2 * layers * ds) * (ext[1] + 2 * layers * ds) * ("bottom" in walls)
                   + ext[1] * ext[2] * (("left" in walls) + ("right" in walls))
                   + ext[0] * ext[2] * (("front" in walls) + ("back" in walls)))
    n = surface / ds ** (dim - 1) * layers
    parts.append(("resolution.boundary_dx", f"the tank walls ({n:.3g} particles at {ds:g} m)", n, n * per))
    width = 1.0 if dim == 2 else ext[1]
    for i, s in enumerate(scene.slopes):
        length = math.dist(s.start, s.end) + 2 * layers * ds
        n = length * width / ds ** (dim - 1) * layers
        parts.append((f"slopes[{i}]", f"slopes[{i}] ({length:.4g} m long: {n:.3g} particles)", n, n * per))
    h_max = max(h, hb)
    for i, s in enumerate(scene.structures):
        n = s.estimate_particles(ds, layers)
        h_max = max(h_max, boundary_h(scene, s.spacing(ds)))
        parts.append((f"structures[{i}]", f"structures[{i}] '{s.name}' ({n:.3g} particles at "
                                          f"{s.spacing(ds):g} m)", n, n * per))
    for i, w in enumerate(scene.wavemakers):
        n = (ext[-1] + layers * ds) * width / ds ** (dim - 1) * layers
        parts.append((f"wavemakers[{i}]", f"wavemakers[{i}] '{w.name}' ({n:.3g} particles)", n, n * per))
    dlo, dhi = domain_box(scene)
    cell = 1.1 * support(scene) * h_max  # the solver's: the kernel's support and a skin of 10 %
    cells = float(np.prod(np.ceil((dhi - dlo) / cell) + 2))
    parts.append(("domain", f"the cell grid of the domain ({cells:.3g} cells of {cell:.3g} m)", 0.0,
                  cells * CELL_BYTES))
    nbrs = _ball(cell, dim) / dx ** dim  # fluid and boundary neighbours within the support + skin, a full ball
    parts.append(("resolution.h_over_dx", f"the neighbour list ({nbrs:.3g} neighbours per fluid particle at "
                                          f"h/dx = {scene.resolution.h_over_dx:g})", 0.0,
                  n_fluid * nbrs * NEIGHBOUR_BYTES))
    return parts


HINTS = {"resolution.dx": "increase dx", "resolution.boundary_dx": "increase resolution.boundary_dx or dx",
         "domain": "shrink domain.min..max or leave it out (the tank and a margin)",
         "resolution.h_over_dx": "lower h_over_dx or increase dx"}


def _memory(scene, problems, max_memory):
    parts = memory_parts(scene)
    need = sum(p[3] for p in parts)
    budget = default_memory_budget() if max_memory is None else max_memory
    if need <= budget:
        return
    field, what, _, largest = max(parts, key=lambda p: p[3])
    hint = HINTS.get(field) or ("increase its dx" if field.startswith("structures") else
                                "shorten it" if field.startswith("slopes") else "increase resolution.boundary_dx")
    problems.append((field, f"the run would need about {_gib(need)} of memory, more than the {_gib(budget)} it may "
                            f"use (--max-memory); the largest part is {what}: {_gib(largest)}; {hint}"))


def _gib(n):
    return f"{n / 2 ** 30:.3g} GiB" if n < 2 ** 90 else f"{n:.3g} bytes"


def default_memory_budget():
    """RAM_SHARE of the memory this process may use: the system's available memory (MemAvailable),
    or the cgroup's limit when that is lower."""
    avail = None
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    avail = int(line.split()[1]) * 1024
    except (OSError, ValueError):
        pass
    if avail is None:
        avail = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    try:
        with open("/sys/fs/cgroup/memory.max") as f:
            limit = f.read().strip()
        with open("/sys/fs/cgroup/memory.current") as f:
            used = int(f.read().strip())
        if limit != "max":
            avail = min(avail, int(limit) - used)
    except (OSError, ValueError):
        pass
    return RAM_SHARE * max(avail, 0)


_SIZE = re.compile(r"\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*([kKmMgGtT]?)(i?[bB])?\s*")


def parse_size(text):
    """'8G', '512 MiB', '2e9' -> bytes (k, M, G, T are powers of 1024); ValueError otherwise."""
    m = _SIZE.fullmatch(str(text))
    if not m:
        raise ValueError(f"{text!r} is not a size; expected e.g. 8G, 512M or a number of bytes")
    value = float(m.group(1)) * 1024 ** "_KMGT".index(m.group(2).upper() or "_")
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"{text!r}: a memory budget is a positive size")
    return value


def _has_fluid(scene, problems):
    """The lattice must hold fluid once the solids (structures, pistons, slopes) have taken theirs."""
    from .geometry import fluid_points  # the particle builder; imported late (it imports the core)

    pts, removed = fluid_points(scene, report=True)
    if len(pts):
        return
    dx = scene.resolution.dx
    if not removed:
        sizes = "; ".join(f"fluid[{i}] is {' x '.join(f'{e:.4g}' for e in np.subtract(b.max, b.min))} m"
                          for i, b in enumerate(scene.fluid))
        problems.append(("fluid", f"holds no fluid particle: at dx = {dx:g} m no lattice point fits in a block "
                                  f"({sizes}); lower resolution.dx or enlarge the blocks"))
        return
    by = ", ".join(f"{what} ({n})" for what, n in removed.items() if n)
    problems.append(("fluid", f"holds no fluid particle: every point of its lattice lies inside a solid: {by}"))
