"""Quantities every part of the program derives the same way from a validated scene."""
import numpy as np

from ..core.eos import seed_c0
from ..core.kernel import by_name
from ..core.scheme import Scheme
from ..core.stepping import acoustic_cfl
from .faces import lattice


def spacing(scene):
    """(dx, boundary dx, h fluid, h boundary, boundary layers)."""
    r = scene.resolution
    dx = r.dx
    ds = r.boundary_dx or dx
    h = r.h_over_dx * dx
    hb = (r.boundary_h_over_dx or r.h_over_dx) * ds
    return dx, ds, h, hb, r.boundary_layers


def boundary_h(scene, ds):
    """Smoothing length of boundary particles laid at spacing ds."""
    r = scene.resolution
    return (r.boundary_h_over_dx or r.h_over_dx) * ds


def tank_box(scene):
    return np.array(scene.tank.min, float), np.array(scene.tank.max, float)


def domain_box(scene):
    """The region particles may occupy; a fluid particle outside it is removed from the run."""
    d = scene.domain
    if d.min is not None and d.max is not None:
        return np.array(d.min, float), np.array(d.max, float)
    lo, hi = tank_box(scene)
    dx, ds, h, hb, layers = spacing(scene)
    pad = layers * ds + support(scene) * max(h, hb)
    height = hi[-1] - lo[-1]
    lo, hi = lo - pad, hi + pad
    hi[-1] += 0.5 * height
    return lo, hi


def water_depth(scene):
    """Reference depth H: the scene's, or the tallest water block above the tank floor."""
    ref = scene.physics.reference_depth
    if ref:
        return ref
    floor = scene.tank.min[-1]
    return max(b.max[-1] - floor for b in scene.fluid)


def sound_speed(scene):
    p = scene.physics
    return p.c0 or seed_c0(p.gravity, water_depth(scene), p.c0_factor)


def scheme_of(scene):
    """The compile-time options of the scene's pair loops (core/scheme.py)."""
    p = scene.physics
    diffusion = p.diffusion_variant if p.density_diffusion > 0.0 else "none"
    return Scheme(kernel=scene.resolution.kernel, diffusion=diffusion, tensile=p.tensile_correction,
                  xsph=p.xsph_eps > 0.0)


def support(scene):
    """The kernel's support radius in units of h."""
    return by_name(scene.resolution.kernel).support


def stable_dt_limit(scene):
    """Largest fixed dt that the acoustic criterion of the scene's integrator allows before the run
    starts: C h / c0, C from core/stepping.py (0.4 for the predictor-corrector)."""
    dx, ds, h, hb, layers = spacing(scene)
    return acoustic_cfl(scene.time.integrator) * h / sound_speed(scene)


BYTES_PER_PARTICLE = {2: 1050, 3: 1150}  # peak resident set per particle, measured at 300k-400k (h/dx = 1.3)


def estimate_particles(scene):
    """Upper estimates of the (fluid, boundary) particle counts, from the memory check's inventory
    (checks.memory_parts: fluid, tank walls, slopes, structures at their own spacing, pistons)."""
    from .checks import memory_parts  # checks imports this module

    parts = memory_parts(scene)
    fluid = sum(n for f, _, n, _ in parts if f == "resolution.dx")
    return int(fluid), int(sum(n for f, _, n, _ in parts if f != "resolution.dx"))


def gradient_scale(scene):
    """The factor of every pair's kernel gradient: 1 (`resolution.gradient: kernel`, the kernel's own), or
    1 / M (`lattice`), M the gradient moment of the scene's start lattice (core/kernel.py gradient_moment),
    so that on that lattice the SPH gradient of a linear field is exact. M is 0.997 for Wendland C2 at
    h = 1.5 dx in 2D and 1.0006 in 3D, 1.011 for the cubic spline at 1.3 dx in 2D."""
    r = scene.resolution
    if r.gradient != "lattice":
        return 1.0
    dim, dx, h = scene.dimensions, r.dx, r.h_over_dx * r.dx
    kern = by_name(r.kernel)
    reach = (int(np.ceil(kern.support * h / dx)) + 2) * dx
    pts = lattice(np.full(dim, -reach), np.full(dim, reach), dx, r.lattice == "staggered")
    centre = pts[np.argmin(np.linalg.norm(pts, axis=1))]
    return 1.0 / kern.gradient_moment(pts - centre, dx ** dim, h)
