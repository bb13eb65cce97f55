"""Quantities every part of the program derives the same way from a validated scene."""
import math

import numpy as np

from ..core.eos import seed_c0
from ..core.kernel import by_name
from ..core.scheme import Scheme
from ..core.stepping import acoustic_cfl

BYTES_PER_PARTICLE = {2: 1050, 3: 1150}  # peak resident set per particle, measured at 300k-400k


def spacing(scene):
    """(dx, boundary dx, h fluid, h boundary, boundary layers)."""
    r = scene["resolution"]
    dx = r["dx"]
    ds = r["boundary_dx"] or dx
    h = r["h_over_dx"] * dx
    hb = (r["boundary_h_over_dx"] or r["h_over_dx"]) * ds
    return dx, ds, h, hb, r["boundary_layers"]


def tank_box(scene):
    t = scene["tank"]
    return np.array(t["min"]), np.array(t["max"])


def domain_box(scene):
    """The region particles may occupy; a fluid particle outside it is removed from the run."""
    d = scene["domain"]
    if d["min"] is not None and d["max"] is not None:
        return np.array(d["min"]), np.array(d["max"])
    lo, hi = tank_box(scene)
    dx, ds, h, hb, layers = spacing(scene)
    pad = layers * ds + support(scene) * max(h, hb)
    lo, hi = lo - pad, hi + pad
    hi[-1] += 0.5 * (tank_box(scene)[1][-1] - tank_box(scene)[0][-1])
    return lo, hi


def water_depth(scene):
    """Reference depth H: the scene's, or the tallest water block above the tank floor."""
    ref = scene["physics"]["reference_depth"]
    if ref:
        return ref
    floor = scene["tank"]["min"][-1]
    return max(b["max"][-1] - floor for b in scene["fluid"])


def sound_speed(scene):
    p = scene["physics"]
    return p["c0"] or seed_c0(p["gravity"], water_depth(scene), p["c0_factor"])


def scheme_of(scene):
    """The compile-time options of the scene's pair loops (core/scheme.py)."""
    p = scene["physics"]
    diffusion = p["diffusion_variant"] if p["density_diffusion"] > 0.0 else "none"
    return Scheme(kernel=scene["resolution"]["kernel"], diffusion=diffusion, tensile=p["tensile_correction"])


def support(scene):
    """The kernel's support radius in units of h."""
    return by_name(scene["resolution"]["kernel"]).support


def stable_dt_limit(scene):
    """Largest fixed dt that the acoustic criterion of the scene's integrator allows before the run
    starts: C h / c0, C from core/stepping.py (0.4 for the predictor-corrector)."""
    dx, ds, h, hb, layers = spacing(scene)
    return acoustic_cfl(scene["time"]["integrator"]) * h / sound_speed(scene)


def estimate_particles(scene):
    """Rough (fluid, boundary) particle counts, for the memory check before anything is built."""
    dim = scene["dimensions"]
    dx, ds, h, hb, layers = spacing(scene)
    fluid = sum(float(np.prod(np.array(b["max"]) - np.array(b["min"]))) for b in scene["fluid"]) / dx ** dim
    lo, hi = tank_box(scene)
    ext = hi - lo
    if dim == 2:
        surface = ext[0] + 2 * ext[1]
    else:
        surface = ext[0] * ext[1] + 2 * ext[2] * (ext[0] + ext[1])
    for s in scene["structures"]:
        e = np.array(s["max"]) - np.array(s["min"])
        surface += 2 * (e.sum() if dim == 2 else e[0] * e[1] + e[1] * e[2] + e[0] * e[2])
    boundary = surface / ds ** (dim - 1) * layers
    return int(math.ceil(fluid)), int(math.ceil(boundary))
