"""Scheme profiles (`physics.profile`): the defaults of the scheme fields a scene leaves null.

- `seed`: the paper's scheme (SPHysics; Gomez-Gesteira, Dalrymple, Crespo et al.): cubic spline,
  no density diffusion, Monaghan's predictor-corrector.
- `modern`: Wendland C2, delta-SPH after Fourtakas et al. (2019) with delta = 0.1, and the Verlet
  integrator (one rate evaluation per step), as DualSPHysics runs by default.

A field set in the scene (or by an override) wins over its profile.
"""

PROFILES = {
    "seed": {("resolution", "kernel"): "cubic_spline",
             ("physics", "density_diffusion"): 0.0,
             ("physics", "diffusion_variant"): "molteni",
             ("time", "integrator"): "predictor_corrector"},
    "modern": {("resolution", "kernel"): "wendland_c2",
               ("physics", "density_diffusion"): 0.1,
               ("physics", "diffusion_variant"): "fourtakas",
               ("time", "integrator"): "verlet"},
}
PROFILE_NAMES = tuple(PROFILES)


def apply_profile(scene):
    """Fill the scheme fields the scene left null from its profile (in place); returns the scene."""
    for (section, key), value in PROFILES[scene["physics"]["profile"]].items():
        if scene[section][key] is None:
            scene[section][key] = value
    return scene
