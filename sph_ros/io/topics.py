"""The one registry of sph_ros topics, and the messages a scene puts on them.

Each topic is declared once, in REGISTRY: its name (relative, so that a namespace or a remapping
moves it; /clock, /diagnostics and /tf_static stay global as ROS expects), its message type, QoS,
what it is built from and when, its live-rate parameter, what the message carries and its builder,
whether it is logged, and how it is mirrored to Rerun (from what the message carries, not from the
message decoded again). The node, the headless run, the log, the Rerun mirror, replay and the README
table all read it: adding a topic means adding an entry here and its builder.

`SceneTopics` applies the registry to one scene (only what the scene declares has a topic) under one
namespace and set of frames.
"""
import re
from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import messages as msg
from .frames import Frames, static_transforms
from .scene_markers import scene_markers

#: QoS profiles by name, in rosbag2's offered_qos_profiles keys (the node builds rclpy profiles from them).
QOS = {
    "reliable": {"history": "keep_last", "depth": 10, "reliability": "reliable", "durability": "volatile"},
    "sensor": {"history": "keep_last", "depth": 5, "reliability": "best_effort", "durability": "volatile"},
    "latched": {"history": "keep_last", "depth": 1, "reliability": "reliable", "durability": "transient_local"},
}
#: When each source is published: measurement records at each sample, the cloud and the solver's
#: statistics at each particle frame, the scene once at the start of an episode; commands are received.
SCHEDULE = {"record": "sample", "cloud": "particles", "stats": "particles", "scene": "once", "command": "received"}
P_ATM = 101_325.0  # Pa: FluidPressure is absolute; the solver's pressure is 0 at the free surface


def _one(scene):
    return [None]


def _named(*path):
    def names(scene):
        section = scene
        for key in path:
            section = section[key]
        return [item["name"] for item in section]
    return names


def _if_wavemakers(scene):
    return [None] if scene["wavemakers"] else []


def _as_is(ctx, data, name):
    return data


@dataclass(frozen=True)
class Topic:
    """One entry of the registry. `content(ctx, data, name)` is what the message carries, from the data
    of its source (ctx: the SceneTopics); `build(ctx, t, content, name) -> CDR bytes` packs it and
    `mirror(rerun, t, content, name)` logs the same to Rerun under `series`; `unpack(decoded message)`
    gives the content back from a logged message (replay has only the CDR)."""
    key: str
    pattern: str  # "{name}" stands for the instance (gauge, probe, structure, wavemaker)
    type: str
    source: str  # a key of SCHEDULE
    what: str
    instances: Callable = _one
    build: Callable | None = None
    qos: str = "reliable"
    rate: str | None = None  # live rate parameter rates.<rate>; None: every message
    logged: bool = True
    mirror: Callable | None = None
    series: str | None = None  # Rerun time-series root the mirror writes under
    content: Callable = _as_is
    unpack: Callable | None = None  # decoded message -> content, for the mirror of a log

    @property
    def subscribed(self):
        return self.source == "command"

    @property
    def qos_profile(self):
        return QOS[self.qos]

    def name(self, instance=None):
        """The unresolved name of one instance."""
        return self.pattern.format(name=instance) if instance is not None else self.pattern

    def regex(self):
        """Matches this topic's resolved names under any namespace; group `name` is the instance."""
        body = re.escape(self.pattern).replace(re.escape("{name}"), "(?P<name>[^/]+)")
        return re.compile(("^" if self.pattern.startswith("/") else "^(?:/[^/]+)*/") + body + "$")


# --- what the messages carry, from their sources' data ----------------------------------------------------
def _gauge_point(ctx, rec, name):
    """The gauge's x, y and the height of the surface over it (still water + eta)."""
    x, y, eta = rec["gauges"][name]
    return float(x), float(y), float(ctx.still[name] + eta)


def _probe_velocity(ctx, rec, name):
    return [float(c) for c in rec["probes"][name]]


def _absolute_pressure(ctx, rec, name):
    return float(rec["pressure_probes"][name] + P_ATM)


def _wrench_values(ctx, rec, name):
    """(force, moment) as lists of floats."""
    force, moment = rec["structures"][name]
    return [float(c) for c in force[:3]], [float(c) for c in moment[:3]]


def _joint_values(ctx, rec, name):
    """{joint: (position, velocity, effort)} of every piston."""
    return {joint: tuple(float(v) for v in xuf) for joint, xuf in rec["wavemakers"].items()}


# --- builders ------------------------------------------------------------------------------------------
def _wrench(ctx, t, wrench, name):
    return msg.wrench_stamped(t, ctx.frames.structure(name), *wrench)


def _joints(ctx, t, joints, name):
    x, u, f = zip(*joints.values())
    return msg.joint_state(t, list(joints), x, u, f)


def _diagnostics(ctx, t, stats, name):
    """stats: dict with status ('ok'|'warn'|'error'), message, and key -> value pairs."""
    level = {"ok": 0, "warn": 1, "error": 2}[stats["status"]]
    values = {k: (f"{v:.6g}" if isinstance(v, float) else str(v)) for k, v in stats.items()
              if k not in ("status", "message")}
    return msg.diagnostic_array(t, [(ctx.diagnostic_name, level, stats["message"], values)])


# --- Rerun mirrors, and the content of a decoded message for them ----------------------------------------------
def _mirror_cloud(rr, t, points, name):
    """points: the cloud's structured array (messages.cloud_array)."""
    pos = np.stack([points["x"], points["y"], points["z"]], axis=1)
    speed = np.sqrt(points["vx"].astype(float) ** 2 + points["vy"] ** 2 + points["vz"] ** 2)
    kinds = points["kind"] if "kind" in points.dtype.names else np.zeros(len(points), np.uint8)
    rr.particles(t, pos, speed, points["pressure"], kinds)


def _mirror_wrench(rr, t, wrench, name):
    force, moment = wrench
    rr.scalar(t, f"forces/{name}/force", force)
    rr.scalar(t, f"forces/{name}/moment", moment)


def _mirror_joints(rr, t, joints, name):
    for joint, values in joints.items():
        rr.scalar(t, f"wavemaker/{joint}", list(values))


def _unpack_wrench(d):
    f, q = d.wrench.force, d.wrench.torque
    return [f.x, f.y, f.z], [q.x, q.y, q.z]


def _unpack_joints(d):
    return {joint: (d.position[i], d.velocity[i], d.effort[i]) for i, joint in enumerate(d.name)}


REGISTRY = (
    Topic("clock", "/clock", msg.TYPES["clock"], "record", "simulated time (global: one per ROS domain)",
          build=lambda ctx, t, rec, name: msg.clock(t)),
    Topic("particles", "sph/particles", msg.TYPES["pointcloud2"], "cloud",
          "x, y, z, vx, vy, vz, pressure, density (float32), kind (uint8: 0 fluid) in `sph_world`",
          content=lambda ctx, fields, name: msg.cloud_array(fields),
          build=lambda ctx, t, points, name: msg.pointcloud2_points(t, ctx.frames.sim, points), qos="sensor",
          mirror=_mirror_cloud, unpack=msg.cloud_points),
    Topic("gauges", "sph/gauges/{name}", msg.TYPES["point_stamped"], "record",
          "the free surface over the gauge in `sph_world`: x, y of the gauge, z = surface height "
          "(the elevation above still water is `gauge.<name>.eta` in measurements.csv)",
          _named("measurements", "gauges"), lambda ctx, t, xyz, name: msg.point_stamped(t, ctx.frames.sim, *xyz),
          rate="gauges", series="gauges", content=_gauge_point,
          mirror=lambda rr, t, xyz, name: rr.scalar(t, f"gauges/{name}", xyz[2]),
          unpack=lambda d: (d.point.x, d.point.y, d.point.z)),
    Topic("probes", "sph/probes/{name}", msg.TYPES["vector3_stamped"], "record",
          "kernel-averaged fluid velocity (m/s) at the probe, in `sph_world`",
          _named("measurements", "probes"), lambda ctx, t, v, name: msg.vector3_stamped(t, ctx.frames.sim, *v),
          rate="probes", series="probes", content=_probe_velocity,
          mirror=lambda rr, t, v, name: rr.scalar(t, f"probes/{name}", v),
          unpack=lambda d: [d.vector.x, d.vector.y, d.vector.z]),
    Topic("pressure", "sph/pressure/{name}", msg.TYPES["fluid_pressure"], "record",
          f"absolute pressure (Pa): the solver's (0 at the free surface, `pressure.<name>` in measurements.csv) "
          f"+ {P_ATM:g} Pa; NaN where no water is within reach",
          _named("measurements", "pressure_probes"),
          lambda ctx, t, pa, name: msg.fluid_pressure(t, ctx.frames.sim, pa), rate="pressure", series="pressure",
          content=_absolute_pressure, mirror=lambda rr, t, pa, name: rr.scalar(t, f"pressure/{name}", pa),
          unpack=lambda d: d.fluid_pressure),
    Topic("wrenches", "sph/structures/{name}/wrench", msg.TYPES["wrench_stamped"], "record",
          "force (N; N/m in 2D) and moment about the structure's reference point, in frame `<name>` (origin there): "
          "under DBC the momentum the water exchanges with the structure's particles, under mDBC the corrected "
          "boundary pressures over its faces (`docs/validation.md`, Measurements; the one-sided fluid average is "
          "`structure.<name>.F*_fluid_side` in measurements.csv)",
          _named("structures"), _wrench, rate="wrenches", series="forces", content=_wrench_values,
          mirror=_mirror_wrench, unpack=_unpack_wrench),
    Topic("commands", "sph/wavemaker/{name}/command", msg.TYPES["float64"], "command",
          "target piston displacement (m)", _named("wavemakers"), series="wavemaker",
          mirror=lambda rr, t, value, name: rr.scalar(t, f"wavemaker/{name}/command", value),
          unpack=lambda d: d.data),
    Topic("joint_states", "sph/wavemaker/joint_states", msg.TYPES["joint_state"], "record",
          "each piston as a prismatic joint (urdf/piston.urdf): position (m), velocity (m/s), effort = fluid force (N)",
          _if_wavemakers, _joints, rate="joint_states", series="wavemaker", content=_joint_values,
          mirror=_mirror_joints, unpack=_unpack_joints),
    Topic("diagnostics", "/diagnostics", msg.TYPES["diagnostic_array"], "stats",
          "steps/s, real-time factor asked and achieved, particles, rejected commands by reason, stability",
          build=_diagnostics, rate="diagnostics"),
    Topic("scene", "sph/scene", msg.TYPES["marker_array"], "scene",
          "the set-up in `sph_world`: tank, slopes, structures, gauges, probes, pistons",
          content=lambda ctx, scene, name: scene_markers(scene),
          build=lambda ctx, t, markers, name: msg.marker_array(t, ctx.frames.sim, markers),
          qos="latched", mirror=lambda rr, t, markers, name: rr.markers(markers), unpack=msg.marker_dicts),
    Topic("tf_static", "/tf_static", msg.TYPES["tf_message"], "scene",
          "`world` -> `sph_world` -> each structure's frame (live only where tf2_msgs is installed)",
          build=lambda ctx, t, scene, name: msg.tf_message(t, static_transforms(scene, ctx.frames)), qos="latched"),
)
BY_KEY = {topic.key: topic for topic in REGISTRY}
#: Rerun time-series roots, in registry order (the blueprint's time-series views).
SERIES_ROOTS = tuple(dict.fromkeys(t.series for t in REGISTRY if t.series))
LIVE_RATES = tuple(dict.fromkeys(t.rate for t in REGISTRY if t.rate))
_REGEX = [(topic, topic.regex()) for topic in REGISTRY]


def root_name(key, instance=None):
    """A topic's name in the root namespace, as a headless run logs it (e.g. /sph/particles)."""
    name = BY_KEY[key].name(instance)
    return name if name.startswith("/") else "/" + name


CLOCK = root_name("clock")
PARTICLES = root_name("particles")
DIAGNOSTICS = root_name("diagnostics")


def match(name):
    """(Topic, instance) of a resolved name under any namespace, e.g. /tank1/sph/gauges/g1; None if
    it is no sph_ros topic."""
    for topic, rx in _REGEX:
        m = rx.match(name)
        if m:
            return topic, m.groupdict().get("name")
    return None


class SceneTopics:
    """The registry applied to one scene. `resolve` turns a relative name into the node's (its
    namespace and remappings); the default is the root namespace of a headless run."""

    def __init__(self, scene, resolve=None, frames=Frames(), diagnostic_name="sph_ros: solver"):
        self.scene = scene
        self.frames = frames
        self.diagnostic_name = diagnostic_name
        from ..measure.sampler import still_level  # here: importing the sampler loads Numba

        self.still = {g["name"]: float(still_level(scene, g)) for g in scene["measurements"]["gauges"]}
        resolve = resolve or (lambda n: n if n.startswith("/") else "/" + n)
        self.entries = [(resolve(t.name(i)), t, i) for t in REGISTRY for i in t.instances(scene)]
        self.by_name = {name: (t, i) for name, t, i in self.entries}
        self.by_source = {source: [(n, t, i) for n, t, i in self.entries if t.source == source] for source in SCHEDULE}

    def published(self):
        """[(resolved name, Topic, instance)] of what the solver publishes."""
        return [(n, t, i) for n, t, i in self.entries if not t.subscribed]

    def subscribed(self):
        """[(resolved name, Topic, instance)] of what the solver subscribes to."""
        return [(n, t, i) for n, t, i in self.entries if t.subscribed]

    def logged(self):
        return [(n, t) for n, t, _ in self.entries if t.logged]

    def name(self, key, instance=None):
        return next(n for n, t, i in self.entries if t.key == key and i == instance)

    def messages(self, source, t, data):
        """[(resolved name, content, CDR bytes)] of every topic built from `source` (a key of SCHEDULE):
        what each message carries (Topic.content, for the mirror) and the message."""
        out = []
        for n, topic, i in self.by_source[source]:
            content = topic.content(self, data, i)
            out.append((n, content, topic.build(self, t, content, i)))
        return out


def cloud_fields(solver, include_boundary=False):
    """Particle fields for the PointCloud2 (x, y, z, vx, vy, vz, pressure, density, kind)."""
    n = solver.n_active if include_boundary else solver.n_fluid
    p = solver.p
    pos, vel = p.pos[:n], p.vel[:n]
    if solver.dim == 2:  # the x-z plane is y = 0
        zero = np.zeros(n)
        x, y, z, vx, vy, vz = pos[:, 0], zero, pos[:, 1], vel[:, 0], zero, vel[:, 1]
    else:
        x, y, z, vx, vy, vz = pos[:, 0], pos[:, 1], pos[:, 2], vel[:, 0], vel[:, 1], vel[:, 2]
    return {"x": x, "y": y, "z": z, "vx": vx, "vy": vy, "vz": vz,
            "pressure": solver.pressures()[:n], "density": p.rho[:n], "kind": p.kind[:n].astype(np.uint8)}


# --- the README's topic table ------------------------------------------------------------------------------
def _when(topic):
    if topic.subscribed:
        return "subscribed"
    if topic.source == "scene":
        return "once per episode"
    when = f"each {'sample' if SCHEDULE[topic.source] == 'sample' else 'particle frame'} (rates.{SCHEDULE[topic.source]})"
    return when + (f"; live: rates.{topic.rate}" if topic.rate else "")


def readme_table():
    """The Markdown table of every topic, as the README carries it."""
    rows = ["| topic | type | QoS | published | log / Rerun | what |", "| --- | --- | --- | --- | --- | --- |"]
    for t in REGISTRY:
        name = t.pattern.replace("{name}", "<name>")
        kept = ", ".join(x for x, on in (("log", t.logged), ("Rerun", t.mirror)) if on) or "-"
        rows.append(f"| `{name}` | {t.type.replace('/msg/', '/')} | {t.qos} | {_when(t)} | {kept} | {t.what} |")
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    print(readme_table(), end="")
