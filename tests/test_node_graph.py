"""The solver node in one process, a listener in this one: topics and types, sim-time stamps, bad
commands and their counts, parameters over the parameter services, the real-time warning, the sph/
services, and a clean log after SIGTERM. One coarse, paced node for the module."""
import json
import math
import os
import signal
import subprocess
import sys
import time

import pytest

from sph_ros import ros_env

ros_env.apply_defaults()

from rosbags.highlevel import AnyReader  # noqa: E402

from sph_ros.io import messages as msg  # noqa: E402
from sph_ros.io import topics as tp  # noqa: E402
from sph_ros.scene import load_scene  # noqa: E402

pytestmark = pytest.mark.ros
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "config", "wave_flume_deck_2d.yaml")
# 10 particles per metre of depth (dx = 0.05 m): coarse but a full scene, fast enough to run paced.
OVERRIDES = ["resolution.dx=0.05", "time.t_end=600"]
DOMAIN = 61


def stamp(t):
    return t.sec + 1e-9 * t.nanosec


def clock_times(listener):
    return [stamp(msg.decode(msg.TYPES["clock"], d).clock) for d in listener.messages(tp.CLOCK)]


def live_topics(scene):
    """[(name, type)] the node publishes live (tf2_msgs is not on PyPI: /tf_static is in the log only)."""
    return [(n, t.type) for n, t, _ in tp.SceneTopics(scene).published() if t.key != "tf_static"]


def diagnostics(listener):
    """The solver's statuses heard so far: [(level, message, {key: value})]."""
    out = []
    for d in listener.messages(tp.DIAGNOSTICS):
        for s in msg.decode(msg.TYPES["diagnostic_array"], d).status:
            out.append((s.level, s.message, {v.key: v.value for v in s.values}))
    return out


def parameters(listener):
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(listener.node, "/sph_solver")
    assert client.wait_for_services(timeout_sec=30)

    def call(future):
        listener.wait_until(future.done, 30, "a parameter service answer")
        return future.result()
    return client, call


@pytest.fixture(scope="module")
def graph(tmp_path_factory):
    from sph_ros.node.listener import Listener

    tmp = tmp_path_factory.mktemp("node_graph")
    params = tmp / "params.yaml"
    params.write_text("/**:\n  ros__parameters:\n    real_time_factor: 1\n"  # an integer for a double
                      "    rates:\n      particles: 10.0\n      gauges: 10.0\n")
    env = {**os.environ, "ROS_DOMAIN_ID": str(DOMAIN), "PYTHONPATH": ROOT, "RCUTILS_LOGGING_BUFFERED_STREAM": "0"}
    cmd = [sys.executable, "-m", "sph_ros.cli", "solver", "--scene", SCENE, "--out", str(tmp / "run")]
    cmd += [a for o in OVERRIDES for a in ("--set", o)] + ["--ros-args", "--params-file", str(params)]
    stderr = open(tmp / "stderr.txt", "w+")
    proc = subprocess.Popen(cmd, env=env, stdout=stderr, stderr=subprocess.STDOUT)
    scene = load_scene(SCENE, OVERRIDES)
    listener = Listener(DOMAIN)
    for topic, typ in live_topics(scene):
        listener.subscribe(topic, typ)
    try:
        listener.wait_until(lambda: all(listener.messages(t) for t, _ in live_topics(scene)), 120,
                            "a message on every topic")
        yield {"proc": proc, "listener": listener, "scene": scene, "out": tmp / "run", "stderr": stderr}
    finally:
        listener.close()
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        stderr.close()


def test_every_topic_appears_with_its_type(graph):
    scene, listener = graph["scene"], graph["listener"]
    expected = dict(live_topics(scene) + [(n, t.type) for n, t, _ in tp.SceneTopics(scene).subscribed()])
    assert "/sph/wavemaker/piston/command" in expected and "/sph/structures/deck/wrench" in expected
    assert "/sph/pressure/bed_g2" in expected and "/sph/scene" in expected
    listener.wait_until(lambda: all(t in listener.topic_types() for t in expected), 30, "every topic in the graph")
    types = listener.topic_types()
    for topic, typ in expected.items():
        assert types[topic] == [typ], topic
    services = dict(listener.node.get_service_names_and_types())
    for name in ("/sph/pause", "/sph/resume", "/sph/reset"):
        assert services[name] == ["std_srvs/srv/Trigger"]


def test_messages_are_stamped_in_simulated_time(graph):
    listener = graph["listener"]
    gauges = [stamp(msg.decode(msg.TYPES["point_stamped"], d).header.stamp) for d in listener.messages("/sph/gauges/g1")]
    pressure = msg.decode(msg.TYPES["fluid_pressure"], listener.messages("/sph/pressure/bed_g2")[0])
    assert pressure.header.frame_id == "sph_world" and pressure.fluid_pressure > 101_325.0  # 0.33 m under water
    wrench = msg.decode(msg.TYPES["wrench_stamped"], listener.messages("/sph/structures/deck/wrench")[0])
    assert wrench.header.frame_id == "deck"
    clocks = clock_times(listener)  # read second: it holds every sample time of the gauges read before
    assert clocks == sorted(clocks) and clocks[0] < 60.0  # simulated seconds since the start, not wall time
    assert set(gauges) <= set(clocks)
    cloud = msg.decode(msg.TYPES["pointcloud2"], listener.messages(tp.PARTICLES)[0])
    assert cloud.header.frame_id == "sph_world"
    assert [f.name for f in cloud.fields] == ["x", "y", "z", "vx", "vy", "vz", "pressure", "density", "kind"]


def test_live_rates_decimate_and_the_log_keeps_every_sample(graph):
    every = graph["scene"]["output"]["sample_every"]  # 50 Hz; rates.gauges asks for 10 Hz: every 5th sample
    listener = graph["listener"]
    listener.wait_until(lambda: len(listener.messages("/sph/gauges/g1")) >= 4, 60, "four gauge messages")
    g1 = [stamp(msg.decode(msg.TYPES["point_stamped"], d).header.stamp) for d in listener.messages("/sph/gauges/g1")]
    probe = [stamp(msg.decode(msg.TYPES["vector3_stamped"], d).header.stamp)
             for d in listener.messages("/sph/probes/deck_front")]
    gaps = [b - a for a, b in zip(g1, g1[1:])]
    assert gaps and all(abs(g - 5 * every) < every / 2 for g in gaps)  # a sample falls within one step of k*every
    assert len(probe) >= 4 * len(g1) - 5  # probes stay at every sample


def test_bad_commands_are_rejected_and_the_node_keeps_running(graph):
    proc, listener = graph["proc"], graph["listener"]
    pub = listener.publisher("/sph/wavemaker/piston/command", msg.TYPES["float64"])
    listener.wait_until(lambda: pub.get_subscription_count() > 0, 30, "the solver subscribed to the command")
    from std_msgs.msg import Float64

    for bad in (math.nan, math.inf, -math.inf, 1.0):  # the scene's stroke limit is 0.2 m
        pub.publish(Float64(data=bad))
    n = len(listener.messages(tp.CLOCK))
    listener.wait_until(lambda: len(listener.messages(tp.CLOCK)) > n + 10, 60, "the clock going on")
    assert proc.poll() is None
    graph["stderr"].seek(0)
    log = graph["stderr"].read()
    assert "/sph/wavemaker/piston/command rejected" in log and "not finite" in log
    assert "rejected so far" in log
    listener.wait_until(lambda: any(v.get("rejected_commands") == "4" for _, _, v in diagnostics(listener)), 30,
                        "the rejected commands counted in /diagnostics")
    counted = next(v for _, _, v in diagnostics(listener) if v.get("rejected_commands") == "4")
    assert counted["rejected_commands.not_finite"] == "3" and counted["rejected_commands.outside_stroke"] == "1"
    stroke = graph["scene"]["wavemakers"][0]["limits"]["stroke"]
    for d in listener.messages("/sph/wavemaker/joint_states"):
        assert abs(msg.decode(msg.TYPES["joint_state"], d).position[0]) <= stroke


def test_parameters_over_the_parameter_services(graph):
    from rclpy.parameter import Parameter

    from sph_ros.node import settings

    client, call = parameters(graph["listener"])
    names = set(call(client.list_parameters()).result.names)
    assert set(settings.PARAMETERS) <= names
    values = call(client.get_parameters(sorted(settings.PARAMETERS))).values
    assert len(values) == len(settings.PARAMETERS)  # every one has a value, overrides too
    got = dict(zip(sorted(settings.PARAMETERS), values))
    assert got["scene"].string_value == SCENE and got["real_time_factor"].double_value == 1.0  # the integer 1
    assert list(got["overrides"].string_array_value) == OVERRIDES
    described = {d.name: d for d in call(client.describe_parameters(["scene", "real_time_factor"])).descriptors}
    assert described["scene"].read_only and not described["real_time_factor"].read_only
    assert described["real_time_factor"].floating_point_range[0].from_value == 0.0
    refused = call(client.set_parameters([Parameter("real_time_factor", value=-1.0)])).results[0]
    assert not refused.successful and "out of range" in refused.reason
    refused = call(client.set_parameters([Parameter("scene", value="other.yaml")])).results[0]
    assert not refused.successful and "read-only" in refused.reason
    assert call(client.set_parameters([Parameter("rates.gauges", value=25)])).results[0].successful  # an integer
    assert call(client.get_parameters(["rates.gauges"])).values[0].double_value == 25.0


def test_diagnostics_warn_when_the_real_time_factor_is_not_reached(graph):
    from rclpy.parameter import Parameter

    listener = graph["listener"]
    client, call = parameters(listener)
    assert call(client.set_parameters([Parameter("rates.diagnostics", value=0.0),
                                       Parameter("real_time_factor", value=1000.0)])).results[0].successful
    try:
        def warned():
            return [v for level, text, v in diagnostics(listener)
                    if level == 1 and "below 90 %" in text and v["real_time_factor_asked"] == "1000"]
        listener.wait_until(warned, 60, "a WARN on /diagnostics")
        assert float(warned()[0]["real_time_factor_recent"]) < 900
    finally:
        assert call(client.set_parameters([Parameter("real_time_factor", value=1.0)])).results[0].successful


def test_pause_resume_reset(graph):
    listener = graph["listener"]
    ok, text = listener.call("/sph/pause")
    assert ok, text
    time.sleep(0.5)  # messages already on their way when the pause was answered
    n = len(listener.messages(tp.CLOCK))
    time.sleep(1.0)
    assert len(listener.messages(tp.CLOCK)) == n, "the clock advanced while paused"
    ok, text = listener.call("/sph/resume")
    assert ok, text
    listener.wait_until(lambda: len(listener.messages(tp.CLOCK)) > n + 5, 60, "the clock going on after resume")
    before = max(clock_times(listener))
    ok, text = listener.call("/sph/reset")
    assert ok and "episode 1" in text, text
    listener.wait_until(lambda: clock_times(listener)[-1] < before, 60, "the clock back near 0 after reset")
    assert (graph["out"] / "summary.json").is_file()  # the first episode was closed


def test_sigterm_leaves_valid_logs(graph):
    proc = graph["proc"]
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) == 0
    for folder in (graph["out"], graph["out"] / "reset_1"):
        with AnyReader([folder / "log"]) as reader:
            topics = {c.topic: c.msgtype for c in reader.connections}
            published = [(n, t.type) for n, t, _ in tp.SceneTopics(graph["scene"]).published()]
            for topic, typ in published:
                assert topics[topic] == typ
            counts = {}
            for conn, _t, raw in reader.messages():
                reader.deserialize(raw, conn.msgtype)
                counts[conn.topic] = counts.get(conn.topic, 0) + 1
            assert all(counts.get(t) for t, _ in published)
            assert folder != graph["out"] or counts.get("/sph/wavemaker/piston/command", 0) >= 4  # logged too
        assert (folder / "recording.rrd").stat().st_size > 0
        summary = json.loads((folder / "summary.json").read_text())
        assert summary["verdict"] == "interrupted"
    assert summary_of(graph["out"])["rejected_commands"] == {"not_finite": 3, "outside_stroke": 1}


def summary_of(folder):
    return json.loads((folder / "summary.json").read_text())
