"""The solver node's ROS parameters: descriptors (description, range, read-only), their declaration,
their values read into one Settings object, and the run-time changes the node accepts.

Rates are per second of simulated time. 0 for a rate means "the scene's own" (rates.sample,
rates.particles) or "every message generated" (the per-topic live rates). An integer is accepted
wherever a number is expected (`-p real_time_factor:=1`). What can change at run time
(`real_time_factor`, the rates) is applied at once; the rest is read when the scene is loaded (at
start-up; for the managed node, at configure) and is read-only for the plain node."""
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.parameter import Parameter

from .. import paths
from ..io import topics as tp
from ..io.frames import SPH_WORLD, WORLD, Frames

MAX_RATE = 10_000.0  # Hz of simulated time


@dataclass(frozen=True)
class Spec:
    default: object
    description: str
    lo: float | None = None  # range of a number (inclusive)
    hi: float | None = None
    dynamic: bool = False  # applied at run time

    @property
    def type(self):
        if self.default == []:
            return Parameter.Type.STRING_ARRAY  # rclpy cannot infer it from an empty list
        return Parameter.Type.from_parameter_value(self.default)

    @property
    def numeric(self):
        return self.type in (Parameter.Type.DOUBLE, Parameter.Type.DOUBLE_ARRAY)

    def descriptor(self, name, read_only):
        d = ParameterDescriptor(name=name, description=self.description, read_only=read_only and not self.dynamic,
                                type=self.type.value)
        if self.lo is not None:
            d.floating_point_range = [FloatingPointRange(from_value=self.lo, to_value=self.hi, step=0.0)]
        return d


def _rate(what, default_means):
    return Spec(0.0, f"Hz: {what}; 0: {default_means}", 0.0, MAX_RATE, dynamic=True)


PARAMETERS = {
    "scene": Spec("", f"scene file (YAML); default: the shipped {paths.DEFAULT_SCENE}; reports the scene in use"),
    "overrides": Spec([], "scene overrides key.path=value, as `sph-ros run --set`"),
    "out_dir": Spec("", "output folder (log/, recording.rrd, summary.json); default: runs/<scene>_<UTC time>"),
    "t_end": Spec(0.0, "simulated seconds to run; 0: the scene's time.t_end", 0.0, 1e6),
    "exit_at_end": Spec(True, "exit when t_end is reached or the run blows up; false: stay up, paused, "
                              "until sph/reset starts a new episode"),
    "real_time_factor": Spec(0.0, "pacing: simulated seconds per wall second (1.0 = wall clock); 0: as fast as "
                                  "possible; /diagnostics warns below 90 % of it", 0.0, 1000.0, dynamic=True),
    "lockstep": Spec(False, "wait at each sample (control period) for a command on every wavemaker's topic"),
    "lockstep_timeout": Spec(1.0, "wall seconds to wait for a command in lockstep before stepping on with a warning",
                             1e-3, 3600.0),
    "include_boundary": Spec(False, "add boundary particles to sph/particles (also true if the scene says so)"),
    "rerun_connect": Spec("", "stream the Rerun mirror to a viewer at this URL, e.g. rerun+http://127.0.0.1:9876/proxy"),
    "rerun_serve": Spec(False, "host a Rerun gRPC server on 127.0.0.1:9876 for viewers to connect to"),
    "frames.world": Spec(WORLD, "the common parent frame of the static transform to sph_world"),
    "frames.sph_world": Spec(SPH_WORLD, "the scene's frame (particles, gauges, probes, markers)"),
    "frames.prefix": Spec("", "prepended to sph_world and the structure frames, e.g. tank1/ for a second solver"),
    "frames.origin": Spec([0.0, 0.0, 0.0], "x, y, z (m) of sph_world's origin in the world frame"),
    "rates.sample": _rate("measurements, /clock, the control period and the log", "the scene's output.sample_every"),
    "rates.particles": _rate("sph/particles and /diagnostics", "the scene's output.particles_every"),
    **{f"rates.{r}": _rate("live " + ", ".join(t.pattern for t in tp.REGISTRY if t.rate == r), "every message")
       for r in tp.LIVE_RATES},
}
DYNAMIC = tuple(n for n, s in PARAMETERS.items() if s.dynamic)


class SettingsError(ValueError):
    """A parameter outside its allowed range; the message names it."""


@dataclass
class Settings:
    scene: str
    overrides: list
    out_dir: Path
    t_end: float
    exit_at_end: bool
    real_time_factor: float
    lockstep: bool
    lockstep_timeout: float
    include_boundary: bool
    rerun_connect: str
    rerun_serve: bool
    frames: Frames
    sample_rate: float
    particles_rate: float
    live_rates: dict = field(default_factory=dict)

    def scene_overrides(self):
        """The overrides that carry these settings into the scene (validated with the scene)."""
        out = list(self.overrides)
        if self.t_end:
            out.append(f"time.t_end={self.t_end!r}")
        if self.include_boundary:
            out.append("output.include_boundary=true")
        return out

    def apply(self, name, value):
        """Take the new value of a run-time parameter (one of DYNAMIC)."""
        if name == "real_time_factor":
            self.real_time_factor = value
        elif name == "rates.sample":
            self.sample_rate = value
        elif name == "rates.particles":
            self.particles_rate = value
        else:
            self.live_rates[name.removeprefix("rates.")] = value


def _as_double(value):
    """An integer (or a list of them) as the double the parameter holds; anything else unchanged."""
    if isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, int) and not isinstance(v, bool)
                                                          for v in value):
        return [float(v) for v in value]
    return value


def declare(node, read_only=True):
    """Declare every parameter on the node, with the values the node will use for `scene` and
    `out_dir`. A number is declared dynamically typed first, so that an integer override is taken,
    then pinned to double with its range. Raises SettingsError naming a bad value."""
    for name, spec in PARAMETERS.items():
        default = spec.default
        if name == "scene":
            default = str(paths.default_scene())
        elif name == "out_dir":
            stem = Path(node.get_parameter("scene").value).stem
            default = f"runs/{stem}_{time.strftime('%Y%m%d-%H%M%S', time.gmtime())}"
        final = spec.descriptor(name, read_only)
        try:
            if spec.numeric:
                node.declare_parameter(name, default, ParameterDescriptor(dynamic_typing=True))
                value = node.get_parameter(name).value
                if _as_double(value) is not value:
                    node.set_parameters([Parameter(name, spec.type, _as_double(value))])
            elif default == []:
                node.declare_parameter(name, spec.type)
                if node.get_parameter_or(name).type_ == Parameter.Type.NOT_SET:
                    node.set_parameters([Parameter(name, spec.type, [])])
            else:
                node.declare_parameter(name, default, ParameterDescriptor(type=final.type))
            node.set_descriptor(name, final)
        except (InvalidParameterTypeException, InvalidParameterValueException) as e:
            raise SettingsError(f"parameter {name}: expected {spec.type.name.lower().replace('_', ' ')}"
                                + (f" in [{spec.lo:g}, {spec.hi:g}]" if spec.lo is not None else "")
                                + f" ({e})") from None
        if not node.get_parameter(name).value and name in ("scene", "out_dir"):
            raise SettingsError(f"parameter {name} is empty; leave it out for the default")


def read(node):
    """Settings from the node's parameters; raises SettingsError naming a bad one."""
    def get(name):
        return node.get_parameter(name).value

    origin = list(get("frames.origin"))
    if len(origin) != 3 or not all(math.isfinite(c) for c in origin):
        raise SettingsError(f"parameter frames.origin = {origin!r}: expected 3 finite numbers x, y, z")
    frames = Frames(world=get("frames.world"), sph_world=get("frames.sph_world"), prefix=get("frames.prefix"),
                    origin=tuple(origin))
    return Settings(
        scene=get("scene"), overrides=list(get("overrides")), out_dir=Path(get("out_dir")), t_end=get("t_end"),
        exit_at_end=get("exit_at_end"), real_time_factor=get("real_time_factor"), lockstep=get("lockstep"),
        lockstep_timeout=get("lockstep_timeout"), include_boundary=get("include_boundary"),
        rerun_connect=get("rerun_connect"), rerun_serve=get("rerun_serve"), frames=frames,
        sample_rate=get("rates.sample"), particles_rate=get("rates.particles"),
        live_rates={r: get(f"rates.{r}") for r in tp.LIVE_RATES})


def integers_as_doubles(parameters):
    """Pre-set callback: an integer for a number parameter becomes a double (`ros2 param set ... 1`)."""
    out = []
    for p in parameters:
        spec = PARAMETERS.get(p.name)
        if spec is not None and spec.numeric and _as_double(p.value) is not p.value:
            p = Parameter(p.name, spec.type, _as_double(p.value))
        out.append(p)
    return out


def parameter_list(**values):
    """rclpy Parameters for Node(parameter_overrides=...), e.g. parameter_list(scene='a.yaml', t_end=1.0)."""
    out = []
    for name, value in values.items():
        name = name.replace("__", ".")
        if name not in PARAMETERS:
            raise SettingsError(f"unknown parameter {name} (known: {', '.join(PARAMETERS)})")
        spec = PARAMETERS[name]
        out.append(Parameter(name, spec.type, _as_double(value) if spec.numeric else list(value)
                             if spec.default == [] else value))
    return out
