"""The rows of the stiff and extreme suite: a scene of config/stability/, the overrides that make
the row, what it must do (stay stable, be caught by a named guard, or be refused at load) and, for
the wavemaker rows, the external controller that drives the piston."""
import math
from dataclasses import dataclass, field

from ..paths import config_dir
from ..scene import load_scene
from ..scene.derived import stable_dt_limit

SCENES = config_dir() / "stability"

STABLE = "stable"
REFUSED = "refused"
EITHER = "either"  # between the load-time limit and the observed onset: reported, not asserted
DENSITY = "density outside the allowed band"
NON_FINITE = "non-finite state"
BLOW_UP = (DENSITY, NON_FINITE)  # either guard may see an acoustic blow-up first


@dataclass
class Case:
    name: str
    group: str
    scene: str  # file stem in config/stability/
    what: str
    expect: object  # STABLE, REFUSED, or a tuple of guard criteria that may catch it
    quick: list = field(default_factory=list)  # overrides for --quick
    full: list = field(default_factory=list)  # overrides for the full suite
    both: list = field(default_factory=list)
    dt_factor: float | None = None  # fixed dt as a multiple of the scene's stability limit
    control: object = None  # f(solver, track) called before every step
    settle: float = 0.0  # start of the window for speed and surface statistics (s)
    sample_every: float | None = None  # sampling of speed and surface (s)
    checks: tuple = ()  # (row key, upper bound on its absolute value, why that bound)
    known: str = ""  # why a check fails today (the test expects that failure until it is fixed)
    known_full: str = ""  # why a check fails today in the full suite only (its finer resolution)
    full_only: bool = False  # run by the full suite only

    def known_in(self, quick):
        """The known failure of this row in the quick or the full suite ("" if none)."""
        return self.known or ("" if quick else self.known_full)

    def scene_path(self):
        return SCENES / f"{self.scene}.yaml"

    def overrides(self, quick):
        ov = list(self.both) + list(self.quick if quick else self.full)
        if self.dt_factor is not None:
            limit = stable_dt_limit(load_scene(self.scene_path(), ov + ["time.dt=null"]))
            ov.append(f"time.dt={self.dt_factor * limit!r}")
        return ov


class StepCommands:
    """An external controller sending set-points at 50 Hz that jump between rest and +-90% of the
    stroke every second: the drive must follow within its velocity and acceleration limits."""

    rate = 50.0

    def __init__(self, levels=(0.0, 0.9, -0.9, 0.9, 0.0), hold=1.0, extra=()):
        self.levels, self.hold, self.extra = levels, hold, extra
        self.next = 0.0

    def __call__(self, solver, track):
        t = solver.t
        if t < self.next:
            return
        self.next += 1.0 / self.rate
        drive = solver.setup.drives[0]
        k = min(int(t / self.hold), len(self.levels) - 1)
        targets = [self.levels[k] * drive.stroke] + [x * drive.stroke for x in self.extra]
        for target in targets:
            reason = drive.command(target, t)
            if reason:
                track.rejected.append((t, reason))


def at_limits():
    """Bang-bang at exactly +-stroke every 0.4 s, with out-of-range, infinite and NaN commands in
    between that the drive must reject (and keep its last valid target)."""
    return StepCommands(levels=(1.0, -1.0) * 5, hold=0.4, extra=(1.5, math.inf, math.nan))


def _hammer(k):
    """Water hammer: an impact at speed U raises the density by at most U/c0; with U = 2 sqrt(g H), the
    Ritter front speed, and 1.5 x for jets faster than the front, |rho/rho0 - 1| < 3 / k for c0 = k sqrt(g H)."""
    return ("max_density_error", "<", 3.0 / k, f"water hammer U/c0 with U = 1.5 x 2 sqrt(gH), c0 = {k:g} sqrt(gH)")


NO_LEAK = ("penetrations", "<", 1, "no fluid particle found past a wall, structure or piston face")
PISTON_LEAK = ("under bang-bang set-points at the velocity and acceleration limits (1 m/s, 10 m/s^2), 1-2 fluid "
               "particles end up past the piston face during the fastest reversals; not yet diagnosed (the "
               "leak under the paddle's foot is gone since the paddle reaches into the floor)")


def cases():
    rows = []
    for f in (10, 20, 40, 80):
        rows.append(Case(f"c0 = {f} sqrt(gH)", "stiff equation of state", "dam_break",
                         f"dam break, variable dt (CFL 0.2), c0 = {f} sqrt(g H)", STABLE,
                         both=[f"physics.c0_factor={f}"], full=["resolution.dx=0.0073"],
                         checks=(_hammer(f), NO_LEAK)))
    for f, expect in ((0.5, STABLE), (1.0, STABLE), (1.5, BLOW_UP), (2.0, BLOW_UP), (3.0, BLOW_UP)):
        rows.append(Case(f"dt = {f:g} x limit", "fixed dt sweep", "dam_break",
                         f"dam break, fixed dt = {f:g} x the load-time limit 0.4 h/c0 (predictor-corrector; "
                         f"allow_unstable_dt)", expect,
                         both=["time.allow_unstable_dt=true"], dt_factor=f,
                         checks=(_hammer(10),) if expect == STABLE else ()))
    for scene in ("dam_break", "still_water"):
        for f in (1.1, 1.2, 1.3, 1.4):
            rows.append(Case(f"{scene.replace('_', ' ')}, dt = {f:g} x limit", "fixed dt sweep", scene,
                             f"{scene.replace('_', ' ')}, fixed dt = {f:g} x the limit, where the onset lies",
                             EITHER, both=["time.allow_unstable_dt=true"], dt_factor=f, full_only=True))
    rows.append(Case("dt = 1.5 x limit, not allowed", "fixed dt sweep", "dam_break",
                     "dam break, fixed dt above the limit without allow_unstable_dt", REFUSED, dt_factor=1.5))
    rest = (("max_speed_over_sqrt_gH", "<", 0.01, "spurious speeds below 1% of sqrt(g H), the issue's criterion"),
            ("surface_drift", "<", 0.002, "surface within 2 mm = 1% of H = 0.1 dx of where it started"),
            ("max_density_error", "<", 0.02, "hydrostatic compression g H / c0^2 = 1%, twice that"))
    for f, expect in ((1.0, STABLE), (1.5, BLOW_UP)):
        rows.append(Case(f"still water, dt = {f:g} x limit", "fixed dt sweep", "still_water",
                         f"still water 10 s, fixed dt = {f:g} x the load-time limit", expect,
                         both=["time.allow_unstable_dt=true"], dt_factor=f,
                         checks=rest[2:] if expect == STABLE else ()))
    for r in (1.0, 1.3, 1.5, 2.0):
        rows.append(Case(f"h/dx = {r:g}", "resolution", "dam_break", f"dam break, h = {r:g} dx", STABLE,
                         both=[f"resolution.h_over_dx={r}"], checks=(_hammer(10), NO_LEAK)))
    rows.append(Case("coarse L/10", "resolution", "dam_break", "dam break, dx = L/10 = 14.6 mm", STABLE,
                     both=["resolution.dx=0.0146"], checks=(_hammer(10), NO_LEAK)))
    rows.append(Case("fine L/20", "resolution", "dam_break", "dam break, dx = L/20 = 7.3 mm", STABLE,
                     quick=["resolution.dx=0.0073"], full=["resolution.dx=0.00365"],
                     checks=(_hammer(10), NO_LEAK)))
    for name, scene in (("onto a wall", "tall_dam_break_wall"), ("onto a column", "tall_dam_break_column")):
        rows.append(Case(f"H = 0.6 m {name}", "violent impact", scene, f"tall dam break {name}", STABLE,
                         full=["resolution.dx=0.01"], checks=(_hammer(10), NO_LEAK)))
    for d in ("molteni", "fourtakas"):
        rows.append(Case(f"onto a wall, delta-SPH {d}", "stabilisers", "tall_dam_break_wall",
                         f"tall dam break onto a wall, density diffusion delta = 0.1 ({d})", STABLE,
                         full=["resolution.dx=0.01"], checks=(_hammer(10), NO_LEAK),
                         both=["physics.density_diffusion=0.1", f"physics.diffusion_variant={d}"]))
    rows.append(Case("onto a wall, tensile correction", "stabilisers", "tall_dam_break_wall",
                     "tall dam break onto a wall with the Monaghan (2000) tensile correction", STABLE,
                     full=["resolution.dx=0.01"], both=["physics.tensile_correction=true"],
                     checks=(_hammer(10), NO_LEAK),
                     known="with the correction a splashing particle's density falls below 0.5 rho0 near t = 0.95 s "
                           "and the density band stops the run (on one version of the core it stayed stable, at "
                           "31% peak compression); without the correction the same run is stable at 21%"))
    deck = "structures=[{name: deck, min: [1.2, 0.22], max: [1.5, 0.24], density_relaxation: %s}]"
    for relax in ("false", "true"):
        on = "on" if relax == "true" else "off"
        rows.append(Case(f"deck, relaxation {on}", "stabilisers", "wave_flume",
                         f"waves of amplitude ~ depth slamming a 2 cm deck 2 cm above still water, deck density "
                         f"relaxation (seed eq. 18) {on}", STABLE, quick=["time.t_end=3.0"], both=[deck % relax],
                         checks=(("penetrations_deck", "<", 1, "no fluid particle passes into the deck"),),
                         known=("the 2 cm deck is a single row of boundary particles at dx = 2 cm, and 2-3 "
                                "slamming particles get past its front end by t = 3 s (x = 1.20-1.21 m); it held "
                                "only while each end carried a stray particle on the deck's top face (the end "
                                "face's staggered second row, gone since a box's particles are one lattice)")
                         if relax == "false" else
                         "the 2 cm deck is a single row of boundary particles at dx = 2 cm and slamming waves push "
                         "particles into it; relaxed to the density of the water around it, it pushes back no harder "
                         "than water, and more get in"))
    rows.append(Case("deck, stop on penetration", "stabilisers", "wave_flume",
                     "the relaxed deck with guards.max_penetrations = 0: the run stops at the first particle found "
                     "past any face", ("boundary penetration",), quick=["time.t_end=3.0"],
                     both=[deck % "true", "guards.max_penetrations=0"]))
    rows.append(Case("amplitude 0.9 depth", "extreme wavemaker", "wave_flume",
                     "sine, amplitude 0.18 m in 0.2 m of water, T = 2 s", STABLE, quick=["time.t_end=3.0"],
                     checks=(NO_LEAK,)))
    rows.append(Case("abrupt command steps", "extreme wavemaker", "wave_flume",
                     "external set-points jumping 0 -> +0.9 -> -0.9 -> +0.9 -> 0 x stroke, 50 Hz", STABLE,
                     both=["wavemakers[0].script={kind: none}", "time.t_end=5.0"], control=StepCommands(),
                     checks=(NO_LEAK,)))
    rows.append(Case("commands at the limits", "extreme wavemaker", "wave_flume",
                     "bang-bang at +-stroke every 0.4 s, at 1 m/s and 10 m/s^2, plus out-of-range, inf and NaN "
                     "commands", STABLE, both=["wavemakers[0].script={kind: none}"], control=at_limits(),
                     checks=(("commands_rejected", ">", 0, "out-of-range, inf and NaN set-points are refused"),
                             NO_LEAK), known=PISTON_LEAK))
    speed_known = ("under the seed's staggered wall rows spurious speeds reach 1.2% of sqrt(gH) at dx = 2 cm and "
                   "1.6% at 1 cm with this density diffusion (0.9% and 0.35% with the walls one lattice, "
                   "boundary.layout: lattice, as the modern profile lays them)")
    rows.append(Case("still water 10 s", "long rest", "still_water",
                     "0.2 m of still water for 10 s: speed < 1% sqrt(gH), surface fixed", STABLE,
                     full=["resolution.dx=0.01"], sample_every=0.01, checks=rest,
                     known_full="under the seed's staggered wall rows spurious speeds reach 1.8% of sqrt(gH) at "
                                "dx = 1 cm (0.98% at 2 cm, since the walls have the water's spacing)"))
    for d in ("fourtakas", "molteni"):
        rows.append(Case(f"still water, delta-SPH {d}", "long rest", "still_water",
                         f"still water with {d} density diffusion, delta = 0.1", STABLE,
                         full=["resolution.dx=0.01"], sample_every=0.01, checks=rest[:2],
                         known=speed_known if d == "fourtakas" else
                         "the Molteni & Colagrossi term diffuses the hydrostatic density gradient itself (the "
                         "reason for the Fourtakas et al. 2019 variant): the water sinks and circulates",
                         both=["physics.density_diffusion=0.1", f"physics.diffusion_variant={d}"]))
    rows.append(Case("1 cm wet bed", "thin layers", "wet_bed", "column onto a 1 cm wet bed, two particles deep",
                     STABLE, checks=(_hammer(10), NO_LEAK)))
    lattice_known = ("at dx = 1 cm the square start lattice rearranges at t = 1.0-1.7 s under the profile's "
                     "h = 1.5 dx: spurious speeds reach 1.14% of sqrt(gH) under DBC and 1.00% under mDBC, "
                     "against the 1% criterion (0.37% at h = sqrt(2) dx; 0.68% / 0.73% at 2 cm); h = 1.5 dx halves "
                     "the piston wave's error (docs/validation.md)")
    for label, extra in (("modern", []), ("modern + mDBC", ["boundary.method=mdbc"])):
        ov = ["physics.profile=modern", *extra]
        rows.append(Case(f"{label}: H = 0.6 m onto a wall", "scheme profiles", "tall_dam_break_wall",
                         f"tall dam break onto a wall under the {label} scheme", STABLE, both=ov,
                         full=["resolution.dx=0.01"], checks=(_hammer(10), NO_LEAK)))
        rows.append(Case(f"{label}: still water 10 s", "scheme profiles", "still_water",
                         f"0.2 m of still water for 10 s under the {label} scheme", STABLE, both=ov,
                         full=["resolution.dx=0.01"], sample_every=0.01, checks=rest, known_full=lattice_known))
        rows.append(Case(f"{label}: piston waves", "scheme profiles", "wave_flume",
                         f"the flume's piston waves under the {label} scheme", STABLE, both=ov,
                         quick=["time.t_end=3.0"], checks=(NO_LEAK,)))
    rows.append(Case("seed + mDBC: still water 10 s", "scheme profiles", "still_water",
                     "0.2 m of still water for 10 s under the seed's scheme with mDBC", STABLE,
                     both=["boundary.method=mdbc"], full=["resolution.dx=0.01"], sample_every=0.01, checks=rest,
                     known_full="at dx = 1 cm the seed's scheme leaves still water moving at 1.7% of sqrt(gH) under "
                                "mDBC (its Shepard values; 0.66% at 2 cm) as under DBC (1.77%, 1.63% with the walls "
                                "one lattice: the row 'still water 10 s')"))
    rows.append(Case("1 cm wet bed, 3D", "thin layers", "wet_bed_3d",
                     "3D slice of the seed's 3D case: column onto a 1 cm wet bed, one particle deep", STABLE,
                     full=["resolution.dx=0.005"], checks=(_hammer(10), NO_LEAK)))
    rows.append(Case("dry bed", "thin layers", "dry_bed", "column onto a dry bed", STABLE,
                     checks=(_hammer(10), NO_LEAK)))
    rows.append(Case("open tank (no side walls)", "thin layers", "dry_bed",
                     "column on a floor with no side walls: the water runs off the ends and leaves the domain",
                     STABLE, both=["tank.walls=[bottom]", "time.t_end=1.0"],
                     checks=(("particles_lost", ">", 0, "water leaving the domain is removed and counted"),)))
    return rows
