"""`sph-ros controller` / `ros2 run sph_ros controller`: an example external controller.

It listens to /clock and, for each simulated time t it hears (or at `rate` Hz of simulated time),
publishes the target paddle displacement X(t + lead) of a scripted signal on
sph/wavemaker/<wavemaker>/command (std_msgs/Float64; relative, so that it follows the node's namespace). The signals are those of the scene files
(sph_ros.core.wavemaker.Script): a tanh-ramped sinusoid, the seed's tanh-blended multi-frequency
segments (eqs. 19-22) and Goring's solitary-wave paddle trajectory. With `-p scene:=FILE` the signal,
water depth and gravity come from that scene's wavemaker entry; otherwise from the parameters.
In lockstep the solver waits for the answer to each /clock message.
"""
import math

from .. import ros_env

ros_env.apply_defaults()

from rcl_interfaces.msg import ParameterDescriptor  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from ..core.wavemaker import Script  # noqa: E402
from ..io import topics as tp  # noqa: E402
from ..scene import load_scene  # noqa: E402
from ..scene.derived import water_depth  # noqa: E402
from ..scene.schema import SCRIPTS, OneOf, validate  # noqa: E402
from .ros_types import qos_profile  # noqa: E402

#: name -> (default, description)
PARAMETERS = {
    "wavemaker": ("piston", "name of the wavemaker to drive (its topic is sph/wavemaker/<name>/command)"),
    "scene": ("", "take the signal, depth and gravity from this scene's wavemaker entry (overrides the rest)"),
    "signal": ("sine", "sine | segments | solitary | none"),
    "stroke": (0.12, "sine: full stroke (m)"),
    "period": (1.2, "sine: period (s)"),
    "ramp": (1.0, "sine: tanh ramp-in time (s); 0 = none"),
    "segments.period": ([1.2], "segments: period of each segment (s)"),
    "segments.stroke": ([0.12], "segments: full stroke of each segment (m)"),
    "segments.cycles": ([4.0], "segments: cycles of each segment"),
    "blend": (0.25, "segments: tanh blending width between segments (s)"),
    "height": (0.1, "solitary: wave height (m)"),
    "delay": (0.0, "solitary: start time (s)"),
    "depth": (0.4, "water depth at the paddle (m), for the solitary wave"),
    "gravity": (9.81, "gravity (m/s^2), for the solitary wave"),
    "lead": (0.02, "publish the target for t + lead (s); one control period keeps the paddle on time"),
    "rate": (0.0, "Hz of simulated time; 0 = answer every /clock message"),
    "t_end": (0.0, "exit once /clock reaches this time (s); 0 = run until stopped"),
}


class ParameterError(ValueError):
    """A controller parameter outside its allowed range; the message names it."""


def script_from(get):
    """(wavemaker name, Script) from a parameter getter."""
    name = get("wavemaker")
    if get("scene"):
        scene = load_scene(get("scene"))
        entry = next((w for w in scene["wavemakers"] if w["name"] == name), None)
        if entry is None:
            known = ", ".join(w["name"] for w in scene["wavemakers"]) or "none"
            raise ParameterError(f"parameter wavemaker = {name!r}: not in {get('scene')} (its wavemakers: {known})")
        return name, Script(entry["script"], water_depth(scene), scene["physics"]["gravity"])
    kind = get("signal")
    spec = {"kind": kind}
    if kind == "sine":
        spec.update(stroke=get("stroke"), period=get("period"), ramp=get("ramp"))
    elif kind == "segments":
        cols = [list(get(f"segments.{k}")) for k in ("period", "stroke", "cycles")]
        if len({len(c) for c in cols}) != 1:
            raise ParameterError("parameters segments.period, segments.stroke, segments.cycles need equal lengths, "
                                 f"got {[len(c) for c in cols]}")
        spec.update(segments=[dict(period=p, stroke=s, cycles=c) for p, s, c in zip(*cols)], blend=get("blend"))
    elif kind == "solitary":
        spec.update(height=get("height"), delay=get("delay"))
    problems = []
    spec = validate(spec, OneOf(SCRIPTS), "", 2, problems)
    if problems:
        names = {"kind": "signal", "": "signal"}
        raise ParameterError("; ".join(f"parameter {names.get(p, p)}: {m}" for p, m in problems))
    for k in ("depth", "gravity"):
        if not (math.isfinite(get(k)) and get(k) > 0):
            raise ParameterError(f"parameter {k} = {get(k)!r}: expected a number > 0")
    return name, Script(spec, get("depth"), get("gravity"))


class ControllerNode(Node):
    def __init__(self, **node_kwargs):
        super().__init__("sph_controller", **node_kwargs)
        for name, (default, description) in PARAMETERS.items():
            self.declare_parameter(name, default, ParameterDescriptor(description=description))

        def get(name):
            return self.get_parameter(name).value

        self.wavemaker, self.script = script_from(get)
        self.lead, self.rate, self.t_end = get("lead"), get("rate"), get("t_end")
        if not math.isfinite(self.rate) or self.rate < 0:
            raise ParameterError(f"parameter rate = {self.rate!r}: expected a rate >= 0 Hz")
        commands, clock = tp.BY_KEY["commands"], tp.BY_KEY["clock"]
        self.pub = self.create_publisher(Float64, commands.name(self.wavemaker), qos_profile(commands.qos))
        self.topic = self.pub.topic_name
        self.create_subscription(Clock, clock.name(), self._on_clock, qos_profile(clock.qos))
        self.next_t = -math.inf
        self.done = False
        self.sent = 0
        self.get_logger().info(f"driving {self.topic} with a {self.script.kind} signal")

    def _on_clock(self, clock):
        t = clock.clock.sec + 1e-9 * clock.clock.nanosec
        if self.t_end and t >= self.t_end:
            self.done = True
        if self.rate:
            if self.next_t - 1.0 / self.rate <= t < self.next_t - 1e-9:
                return  # not due yet (a jump back in time, as after /sph/reset, is due at once)
            self.next_t = t + 1.0 / self.rate
        self.pub.publish(Float64(data=float(self.script.displacement(t + self.lead))))
        self.sent += 1
