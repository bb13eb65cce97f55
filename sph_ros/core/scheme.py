"""The numerical scheme of a run, in two named records.

`Scheme` holds the structural choices. Each distinct Scheme compiles its own pair loops
(core/pairs2d.py, core/pairs3d.py), so an option a scene leaves off is not in its compiled code.
`Params` holds the numbers the compiled loops read by name at run time (changing one does not
recompile). Adding an option touches its schema line (scene/schema.py), its field here and its term.
"""
from typing import NamedTuple

DIFFUSION = ("none", "molteni", "fourtakas")


class Scheme(NamedTuple):
    """Compile-time options of the pair loops."""

    kernel: str = "cubic_spline"  # core/kernel.py KERNELS
    diffusion: str = "none"  # delta-SPH: none, molteni (Molteni & Colagrossi 2009), fourtakas (Fourtakas 2019)
    tensile: bool = False  # Monaghan (2000) tensile correction
    xsph: bool = True  # XSPH (eq. 16); off when its factor is 0, and then not in the pair loop


class Params(NamedTuple):
    """Run-time numbers of the pair loops (SI units)."""

    alpha: float  # artificial viscosity (eq. 11)
    eps_xsph: float  # XSPH factor (eq. 16)
    g: float  # gravity, along -z
    c0: float  # reference speed of sound
    rho0: float  # reference density
    b: float  # Tait B = c0^2 rho0 / gamma (eq. 14)
    gamma: float  # Tait exponent
    dp: float  # particle spacing (the tensile term's W(dp))
    hydro: float  # rho0 g / c0^2: the linearised hydrostatic density gradient of Fourtakas' term
    diffuse: float  # 2 delta c0 / rho0, delta the delta-SPH coefficient: the diffusion term's factor (core/terms.py)
    gscale: float  # the kernel gradient's factor: 1, or 1 / the start lattice's gradient moment (resolution.gradient)
