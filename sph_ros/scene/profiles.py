"""Scheme profiles (`physics.profile`): the defaults of the scheme fields a scene leaves null.

- `seed`: the paper's scheme (SPHysics; Gomez-Gesteira, Dalrymple, Crespo et al.): cubic spline with
  h = 1.3 dx, no density diffusion, XSPH with eps = 0.5, Monaghan's predictor-corrector.
- `modern`: Wendland C2 with h = 1.5 dx (at 1.3 dx this kernel let still water reach 5 % of sqrt(g H) in
  10 s; at DualSPHysics' 2D default sqrt(2) dx its lattice gradient moment, 0.992, left the water at rest
  1.3 % over-pressured and the piston's waves 12-14 % below Biesel at every dx from 3 to 0.75 cm; at
  1.5 dx, moment 0.997, 0.8 % and 6-7.5 %, for 3.5-3.9 % more run time: docs/validation.md; but at 1 cm
  its square start lattice rearranges, still water 1.14 % of sqrt(g H) against 0.37 %: docs/stability.md),
  delta-SPH after Fourtakas et al. (2019) with delta = 0.1, no XSPH (as DualSPHysics), and the symplectic
  (position Verlet) integrator: one rate evaluation per step like Verlet, but second order in dt where
  Verlet's periodic first-order step makes it first order (tests/test_integrators.py; the measurements
  in docs/validation.md).
  Its variable step takes CFL 0.3 where the seed's takes 0.2: the quick validation's errors are the
  same at 0.2, 0.3 and 0.4 (docs/validation.md), and 0.3 is the largest at which the stability
  suite's modern rows run as at 0.2 (at 0.4 mDBC's impact onto a wall is caught). With
  `time.integrator: verlet` it is capped at 0.2 (apply_profile). Its walls are one lattice
  (`boundary.layout: lattice`, as DualSPHysics lays them) where the seed's are SPHysics' staggered rows:
  still water (the stability suite's row, dx = 2 cm) then stays within 0.53 % of sqrt(g H) in 10 s,
  against 1.22 % with staggered rows at the same spacing (docs/stability.md). Its particles' masses are
  `hydrostatic` (each the start density times its volume, so that m / rho is the space it fills at
  t = 0) where the seed's are `uniform` (rho0 times the volume, as before): with uniform masses on a
  hydrostatic start the water settles about 2 % over-pressured (docs/validation.md). Its boundary particles'
  densities never fall below rho0 (`boundary.density_floor`, as DualSPHysics floors them, so that a wall
  pushes and never pulls): without the floor the wall rows above the water went into tension and drew
  the water's top row through the walls (37 particles past the Yeh & Petroff flume's walls at 3 cm,
  docs/validation.md).

Both take the kernel's own gradient (`resolution.gradient: kernel`): the lattice-exact one takes the
hydrostatic loads under mDBC to second order but raised the quick wall pressure's noise over 0.3 at
H/40 (docs/validation.md), so it is the scene's choice.

Under `boundary.method: mdbc` two boundary fields left null follow from the scheme rather than from the
profile (`apply_profile`):
- `boundary.layout` is `lattice`: mDBC mirrors each boundary particle onto the water's side of its face, and
  with the walls' rows on the water's lattice the start's transient in still water is 0.6 % of sqrt(g H) where
  the seed's staggered rows gave 1.2 % at the corners (dx = 2 cm, docs/stability.md);
- `boundary.interpolation` is `first_order` (the ghost's value corrected to first order, English et al.
  2022) with density diffusion, `shepard` (its Shepard value, carried along the water column at rest)
  without: the first-order correction extrapolates the density's gradient over 2 d_b, and without density
  diffusion that gradient carries the unsmoothed noise of the water's density: under the seed's scheme still
  water reached 18 % of sqrt(g H) in 10 s with it and stays within 0.66 % with the Shepard value (dx = 2 cm,
  docs/stability.md).

A field set in the scene (or by an override) wins over its profile.
"""
from ..core.stepping import acoustic_cfl

PROFILES = {
    "seed": {("resolution", "kernel"): "cubic_spline",
             ("resolution", "h_over_dx"): 1.3,
             ("resolution", "gradient"): "kernel",
             ("physics", "density_diffusion"): 0.0,
             ("physics", "diffusion_variant"): "molteni",
             ("physics", "xsph_eps"): 0.5,
             ("physics", "mass"): "uniform",
             ("time", "integrator"): "predictor_corrector",
             ("time", "cfl"): 0.2,
             ("boundary", "method"): "dbc",
             ("boundary", "layout"): "staggered",
             ("boundary", "density_floor"): False},
    "modern": {("resolution", "kernel"): "wendland_c2",
               ("resolution", "h_over_dx"): 1.5,
               ("resolution", "gradient"): "kernel",
               ("physics", "density_diffusion"): 0.1,
               ("physics", "diffusion_variant"): "fourtakas",
               ("physics", "xsph_eps"): 0.0,
               ("physics", "mass"): "hydrostatic",
               ("time", "integrator"): "symplectic",
               ("time", "cfl"): 0.3,
               ("boundary", "method"): "dbc",
               ("boundary", "layout"): "lattice",
               ("boundary", "density_floor"): True},
}
PROFILE_NAMES = tuple(PROFILES)


def apply_profile(scene):
    """Fill the scheme fields the scene left null from its profile (in place); returns the scene. A CFL
    number the profile fills in is capped at the integrator's own limit (core/stepping.py acoustic_cfl:
    0.2 for Verlet, whose leapfrog is stable only to 0.2 h / c0), so that choosing the integrator alone
    never makes the profile's step unstable; a CFL number the scene sets is its own. Under mDBC a null
    wall layout is `lattice` and a null interpolation follows the density diffusion (module docstring)."""
    from_profile = scene["time"]["cfl"] is None
    profile = PROFILES[scene["physics"]["profile"]]
    bnd = scene["boundary"]
    mdbc = (bnd["method"] or profile[("boundary", "method")]) == "mdbc"
    if mdbc and bnd["layout"] is None:
        bnd["layout"] = "lattice"
    for (section, key), value in profile.items():
        if scene[section][key] is None:
            scene[section][key] = value
    if from_profile:
        scene["time"]["cfl"] = min(scene["time"]["cfl"], acoustic_cfl(scene["time"]["integrator"]))
    if bnd["interpolation"] is None:
        bnd["interpolation"] = "first_order" if scene["physics"]["density_diffusion"] > 0 else "shepard"
    return scene
