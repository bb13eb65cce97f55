"""The ROS topics a scene needs, and its measurements and particles as CDR messages on them.

Shared by the headless run (which logs them) and the node (which publishes and logs them), so both
produce the same log. Only what the scene declares has a topic.
"""
import numpy as np

from . import messages as msg

FRAME = "sph_world"
CLOCK = "/clock"
PARTICLES = "/sph/particles"
JOINTS = "/sph/wavemaker/joint_states"
DIAGNOSTICS = "/diagnostics"
# QoS offered where it differs from the reliable default: the cloud is sensor data (REP 2003)
QOS = {PARTICLES: {"reliability": "best_effort", "depth": 5}}


def gauge_topic(name):
    return f"/sph/gauges/{name}"


def probe_topic(name):
    return f"/sph/probes/{name}"


def wrench_topic(name):
    return f"/sph/structures/{name}/wrench"


def command_topic(name):
    return f"/sph/wavemaker/{name}/command"


def published_topics(scene):
    """[(topic, ROS type)] of everything the solver publishes for this scene."""
    m = scene["measurements"]
    topics = [(CLOCK, msg.TYPES["clock"]), (PARTICLES, msg.TYPES["pointcloud2"]),
              (DIAGNOSTICS, msg.TYPES["diagnostic_array"])]
    topics += [(gauge_topic(g["name"]), msg.TYPES["point_stamped"]) for g in m["gauges"]]
    topics += [(probe_topic(p["name"]), msg.TYPES["vector3_stamped"]) for p in m["probes"]]
    topics += [(wrench_topic(s["name"]), msg.TYPES["wrench_stamped"]) for s in scene["structures"]]
    if scene["wavemakers"]:
        topics.append((JOINTS, msg.TYPES["joint_state"]))
    return topics


def command_topics(scene):
    """[(topic, ROS type)] the solver subscribes to (one per wavemaker)."""
    return [(command_topic(w["name"]), msg.TYPES["float64"]) for w in scene["wavemakers"]]


def record_messages(rec):
    """A measurement record (measure.Measurements.sample) as [(topic, cdr bytes)]."""
    t = rec["t"]
    out = [(CLOCK, msg.clock(t))]
    for name, (x, y, eta) in rec["gauges"].items():
        out.append((gauge_topic(name), msg.point_stamped(t, FRAME, x, y, eta)))
    for name, v in rec["probes"].items():
        out.append((probe_topic(name), msg.vector3_stamped(t, FRAME, *[float(c) for c in v])))
    for name, (force, moment) in rec["structures"].items():
        out.append((wrench_topic(name), msg.wrench_stamped(t, FRAME, force.tolist(), moment.tolist())))
    if rec["wavemakers"]:
        names = list(rec["wavemakers"])
        x, u, f = zip(*rec["wavemakers"].values())
        out.append((JOINTS, msg.joint_state(t, names, x, u, f)))
    return out


def cloud_fields(solver, include_boundary=False):
    """Particle fields for the PointCloud2 (x, y, z, vx, vy, vz, pressure, density, kind)."""
    n = solver.n_active if include_boundary else solver.n_fluid
    p = solver.p
    pos, vel = p.pos[:n], p.vel[:n]
    if solver.dim == 2:
        zero = np.zeros(n)
        pos = np.stack([pos[:, 0], zero, pos[:, 1]], axis=1)
        vel = np.stack([vel[:, 0], zero, vel[:, 1]], axis=1)
    return {"x": pos[:, 0], "y": pos[:, 1], "z": pos[:, 2], "vx": vel[:, 0], "vy": vel[:, 1], "vz": vel[:, 2],
            "pressure": solver.pressures()[:n], "density": p.rho[:n], "kind": p.kind[:n].astype(np.uint8)}


def cloud_message(t, fields):
    return msg.pointcloud2(t, FRAME, fields)


def diagnostics_message(t, stats):
    """stats: dict with status ('ok'|'warn'|'error'), message, and key -> value pairs."""
    level = {"ok": 0, "warn": 1, "error": 2}[stats["status"]]
    values = {k: (f"{v:.6g}" if isinstance(v, float) else str(v)) for k, v in stats.items()
              if k not in ("status", "message")}
    return msg.diagnostic_array(t, [("sph_ros: solver", level, stats["message"], values)])
