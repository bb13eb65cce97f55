"""The solver node's ROS parameters, their defaults and checks, read into one Settings object.

Rates are per second of simulated time. 0 for a rate means "the scene's own" (rates.sample,
rates.particles) or "every message generated" (the per-topic live rates)."""
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.exceptions import ParameterUninitializedException
from rclpy.parameter import Parameter

from .. import paths


#: name -> (default or Parameter.Type, description)
PARAMETERS = {
    "scene": ("", f"scene file (YAML); empty: the shipped {paths.DEFAULT_SCENE}"),
    "overrides": (Parameter.Type.STRING_ARRAY, "scene overrides key.path=value, as `sph-ros run --set`"),
    "out_dir": ("", "output folder (log/, recording.rrd, summary.json); empty: runs/<scene>_<UTC time>"),
    "t_end": (0.0, "simulated seconds to run; 0: the scene's time.t_end"),
    "exit_at_end": (True, "exit when t_end is reached or the run blows up; false: stay up, paused, "
                          "until /sph/reset starts a new episode"),
    "real_time_factor": (0.0, "pacing: simulated seconds per wall second (1.0 = wall clock); 0: as fast as possible"),
    "lockstep": (False, "wait at each sample (control period) for a command on every wavemaker's topic"),
    "lockstep_timeout": (1.0, "wall seconds to wait for a command in lockstep before stepping on with a warning"),
    "include_boundary": (False, "add boundary particles to /sph/particles (also true if the scene says so)"),
    "rerun_connect": ("", "stream the Rerun mirror to a viewer at this URL, e.g. rerun+http://127.0.0.1:9876/proxy"),
    "rerun_serve": (False, "host a Rerun gRPC server on 127.0.0.1:9876 for viewers to connect to"),
    "rates.sample": (0.0, "Hz: measurements, /clock, the control period and the log; 0: the scene's output.sample_every"),
    "rates.particles": (0.0, "Hz: /sph/particles and /diagnostics; 0: the scene's output.particles_every"),
    "rates.gauges": (0.0, "Hz: live /sph/gauges/*; 0: every sample"),
    "rates.probes": (0.0, "Hz: live /sph/probes/*; 0: every sample"),
    "rates.wrenches": (0.0, "Hz: live /sph/structures/*/wrench; 0: every sample"),
    "rates.joint_states": (0.0, "Hz: live /sph/wavemaker/joint_states; 0: every sample"),
    "rates.diagnostics": (0.0, "Hz: live /diagnostics; 0: every particle frame"),
}
LIVE_RATES = ("gauges", "probes", "wrenches", "joint_states", "diagnostics")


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
    sample_rate: float
    particles_rate: float
    live_rates: dict = field(default_factory=dict)

    def scene_overrides(self):
        """The overrides that carry these settings into the scene (validated with the scene)."""
        out = list(self.overrides)
        if self.t_end:
            out.append(f"time.t_end={self.t_end!r}")
        if self.sample_rate:
            out.append(f"output.sample_every={1.0 / self.sample_rate!r}")
        if self.particles_rate:
            out.append(f"output.particles_every={1.0 / self.particles_rate!r}")
        if self.include_boundary:
            out.append("output.include_boundary=true")
        return out


def declare(node):
    for name, (default, description) in PARAMETERS.items():
        node.declare_parameter(name, default, ParameterDescriptor(description=description))


def read(node, default_scene):
    """Settings from the node's parameters; raises SettingsError naming a bad one."""
    def get(name):
        try:
            return node.get_parameter(name).value
        except ParameterUninitializedException:
            return []

    def rate(name):
        v = float(get(name))
        if not math.isfinite(v) or v < 0.0:
            raise SettingsError(f"parameter {name} = {v!r}: expected a rate >= 0 Hz (0 = default)")
        return v

    def non_negative(name, strictly=False):
        v = float(get(name))
        if not math.isfinite(v) or v < 0.0 or (strictly and v == 0.0):
            raise SettingsError(f"parameter {name} = {v!r}: expected a number {'>' if strictly else '>='} 0")
        return v

    scene = get("scene") or str(default_scene)
    out_dir = get("out_dir") or f"runs/{Path(scene).stem}_{time.strftime('%Y%m%d-%H%M%S', time.gmtime())}"
    return Settings(
        scene=scene, overrides=list(get("overrides")), out_dir=Path(out_dir), t_end=non_negative("t_end"),
        exit_at_end=bool(get("exit_at_end")), real_time_factor=non_negative("real_time_factor"),
        lockstep=bool(get("lockstep")), lockstep_timeout=non_negative("lockstep_timeout", strictly=True),
        include_boundary=bool(get("include_boundary")), rerun_connect=get("rerun_connect"),
        rerun_serve=bool(get("rerun_serve")), sample_rate=rate("rates.sample"),
        particles_rate=rate("rates.particles"), live_rates={k: rate(f"rates.{k}") for k in LIVE_RATES})


def parameter_list(**values):
    """rclpy Parameters for Node(parameter_overrides=...), e.g. parameter_list(scene='a.yaml', t_end=1.0)."""
    out = []
    for name, value in values.items():
        name = name.replace("__", ".")
        if name not in PARAMETERS:
            raise SettingsError(f"unknown parameter {name} (known: {', '.join(PARAMETERS)})")
        typ = Parameter.Type.STRING_ARRAY if name == "overrides" else Parameter.Type.from_parameter_value(value)
        out.append(Parameter(name, typ, list(value) if name == "overrides" else value))
    return out
