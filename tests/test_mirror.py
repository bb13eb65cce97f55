"""The Rerun mirror logs what each message carries. A run mirrors a topic's content (io.topics.Topic)
without decoding its message: what it logs must equal what the same calls log with the values of the
CDR message, decoded here; and replay, which has only the CDR, must log the same from the decoded
message (Topic.unpack)."""
from pathlib import Path

import numpy as np
import pytest

from sph_ros.io import messages as msg
from sph_ros.io import topics as tp
from sph_ros.io.rerun_log import RerunLog
from sph_ros.scene import load_scene

SCENE = Path(__file__).resolve().parent.parent / "config" / "wave_flume_deck_2d.yaml"
T = 1.25
MARKER_KINDS = {1: "CUBE", 5: "LINE_LIST", 7: "SPHERE_LIST", 11: "TRIANGLE_LIST"}
POINT_FIELD_DTYPES = {7: "<f4", 2: "u1"}  # PointField FLOAT32, UINT8


class Stream:
    """Stands in for rerun's RecordingStream: keeps every log call as (time or None if static, entity,
    {component: values as Rerun receives them})."""

    def __init__(self):
        self.time, self.logged = None, []

    def set_time(self, timeline, duration):
        self.time = duration

    def log(self, path, archetype, static=False):
        components = {b.component_descriptor().component: b.as_arrow_array().to_pylist()
                      for b in archetype.as_component_batches()}
        self.logged.append((None if static else self.time, path, components))


def logged(log_with):
    """What `log_with(RerunLog)` hands to Rerun."""
    log = RerunLog.__new__(RerunLog)
    log.rec = Stream()
    log_with(log)
    return log.rec.logged


# --- what each topic's mirror must log, from its decoded message ----------------------------------------------
def _cloud(log, t, d, name):
    dtype = np.dtype({"names": [f.name for f in d.fields], "offsets": [f.offset for f in d.fields],
                      "formats": [POINT_FIELD_DTYPES[f.datatype] for f in d.fields], "itemsize": d.point_step})
    c = np.frombuffer(bytes(d.data), dtype=dtype, count=d.width)
    speed = np.sqrt(c["vx"].astype(float) ** 2 + c["vy"] ** 2 + c["vz"] ** 2)
    log.particles(t, np.stack([c["x"], c["y"], c["z"]], axis=1), speed, c["pressure"], c["kind"])


def _markers(log, t, d, name):
    log.markers([{"ns": mk.ns, "id": mk.id, "kind": MARKER_KINDS[mk.type],
                  "rgba": (mk.color.r, mk.color.g, mk.color.b, mk.color.a),
                  "centre": (mk.pose.position.x, mk.pose.position.y, mk.pose.position.z),
                  "size": (mk.scale.x, mk.scale.y, mk.scale.z), "points": [(p.x, p.y, p.z) for p in mk.points]}
                 for mk in d.markers])


def _wrench(log, t, d, name):
    f, q = d.wrench.force, d.wrench.torque
    log.scalar(t, f"forces/{name}/force", [f.x, f.y, f.z])
    log.scalar(t, f"forces/{name}/moment", [q.x, q.y, q.z])


def _joints(log, t, d, name):
    for i, joint in enumerate(d.name):
        log.scalar(t, f"wavemaker/{joint}", [d.position[i], d.velocity[i], d.effort[i]])


FROM_MESSAGE = {
    "particles": _cloud,
    "gauges": lambda log, t, d, name: log.scalar(t, f"gauges/{name}", d.point.z),
    "probes": lambda log, t, d, name: log.scalar(t, f"probes/{name}", [d.vector.x, d.vector.y, d.vector.z]),
    "pressure": lambda log, t, d, name: log.scalar(t, f"pressure/{name}", d.fluid_pressure),
    "wrenches": _wrench,
    "commands": lambda log, t, d, name: log.scalar(t, f"wavemaker/{name}/command", d.data),
    "joint_states": _joints,
    "scene": _markers,
}


# --- the messages of one scene -----------------------------------------------------------------------------------
def record(scene):
    """A measurement record as measure.Measurements.sample gives it (numpy values where it has them)."""
    m = scene["measurements"]
    return {"t": T, "gauges": {g["name"]: (g["x"], g["y"], np.float64(0.0312) * (k + 1))
                               for k, g in enumerate(m["gauges"])},
            "probes": {p["name"]: np.array([0.1234, 0.0, -0.2]) for p in m["probes"]},
            "pressure_probes": {p["name"]: 2987.654 for p in m["pressure_probes"]},
            "structures": {s["name"]: (np.array([10.25, 0.0, 5.5]), np.array([0.0, -2.125, 0.0]))
                           for s in scene["structures"]},
            "structure_profiles": {}, "wavemakers": {w["name"]: (0.0101, 0.1032, -50.5) for w in scene["wavemakers"]}}


def cloud_fields(n=40):
    """Particle fields as topics.cloud_fields gives them (float64 but the kind), fluid and walls."""
    rng = np.random.default_rng(3)
    fields = {k: rng.normal(size=n) for k in ("x", "y", "z", "vx", "vy", "vz", "pressure", "density")}
    fields["kind"] = np.where(np.arange(n) % 4 == 0, 1, 0).astype(np.uint8)
    return fields


def messages(scene):
    """[(Topic, instance, content, CDR)] of every mirrored topic of the scene."""
    topics = tp.SceneTopics(scene)
    out = []
    for source, data in (("record", record(scene)), ("cloud", cloud_fields()), ("scene", scene)):
        out += [(*topics.by_name[n], content, cdr) for n, content, cdr in topics.messages(source, T, data)]
    for _, topic, instance in topics.subscribed():  # a command as received: its value and its CDR
        out.append((topic, instance, 0.0123, msg.float64(0.0123)))
    return [(topic, instance, content, cdr) for topic, instance, content, cdr in out if topic.mirror]


@pytest.fixture(scope="module")
def scene_messages():
    return messages(load_scene(SCENE))


def test_every_mirrored_topic_is_checked(scene_messages):
    assert {t.key for t in tp.REGISTRY if t.mirror} == set(FROM_MESSAGE)
    assert {topic.key for topic, _, _, _ in scene_messages} == set(FROM_MESSAGE)


@pytest.mark.parametrize("key", sorted(FROM_MESSAGE))
def test_the_mirror_logs_what_the_message_carries(scene_messages, key):
    for topic, instance, content, cdr in (m for m in scene_messages if m[0].key == key):
        decoded = msg.decode(topic.type, cdr)
        mirrored = logged(lambda log: topic.mirror(log, T, content, instance))
        assert mirrored, f"{key} {instance}: nothing logged"
        assert mirrored == logged(lambda log: FROM_MESSAGE[key](log, T, decoded, instance)), (key, instance)
        # replay: the same from the decoded message
        assert mirrored == logged(lambda log: topic.mirror(log, T, topic.unpack(decoded), instance)), (key, instance)


def test_the_mirror_keeps_the_message_s_precision(scene_messages):
    """The cloud's float32 and the markers' float32 colours are mirrored as the message rounds them."""
    by_key = {}
    for topic, instance, content, cdr in scene_messages:
        by_key.setdefault(topic.key, logged(lambda log: topic.mirror(log, T, content, instance)))
    (_, _, cloud), = by_key["particles"]
    x = cloud_fields()["x"]
    assert [p[0] for p in cloud["Points3D:positions"]] == x.astype(np.float32).tolist() != x.tolist()
    deck = next(c for _, path, c in by_key["scene"] if path == "scene/structures/0")
    assert deck["Boxes3D:colors"] == [(229 << 24) | (128 << 16) | (26 << 8) | 204]  # (0.9, 0.5, 0.1, 0.8) in float32
