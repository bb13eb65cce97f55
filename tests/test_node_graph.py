"""The solver node in one process, a listener in this one: topics and types, sim-time stamps, bad
commands, the /sph/ services, and a clean log after SIGTERM. One coarse, paced node for the module."""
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
DOMAIN = 10 + (os.getpid() * 7 + 1) % 90


def stamp(t):
    return t.sec + 1e-9 * t.nanosec


def clock_times(listener):
    return [stamp(msg.decode(msg.TYPES["clock"], d).clock) for d in listener.messages(tp.CLOCK)]


@pytest.fixture(scope="module")
def graph(tmp_path_factory):
    from sph_ros.node.listener import Listener

    tmp = tmp_path_factory.mktemp("node_graph")
    params = tmp / "params.yaml"
    params.write_text("sph_solver:\n  ros__parameters:\n    real_time_factor: 1.0\n"
                      "    rates:\n      particles: 10.0\n      gauges: 10.0\n")
    env = {**os.environ, "ROS_DOMAIN_ID": str(DOMAIN), "PYTHONPATH": ROOT, "RCUTILS_LOGGING_BUFFERED_STREAM": "0"}
    cmd = [sys.executable, "-m", "sph_ros.cli", "solver", "--scene", SCENE, "--out", str(tmp / "run")]
    cmd += [a for o in OVERRIDES for a in ("--set", o)] + ["--ros-args", "--params-file", str(params)]
    stderr = open(tmp / "stderr.txt", "w+")
    proc = subprocess.Popen(cmd, env=env, stdout=stderr, stderr=subprocess.STDOUT)
    scene = load_scene(SCENE, OVERRIDES)
    listener = Listener(DOMAIN)
    for topic, typ in tp.published_topics(scene):
        listener.subscribe(topic, typ)
    try:
        listener.wait_until(lambda: all(listener.messages(t) for t, _ in tp.published_topics(scene)), 120,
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
    expected = dict(tp.published_topics(scene) + tp.command_topics(scene))
    assert "/sph/wavemaker/piston/command" in expected and "/sph/structures/deck/wrench" in expected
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
    pub = listener.publisher(tp.command_topic("piston"), msg.TYPES["float64"])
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
    stroke = graph["scene"]["wavemakers"][0]["limits"]["stroke"]
    for d in listener.messages(tp.JOINTS):
        assert abs(msg.decode(msg.TYPES["joint_state"], d).position[0]) <= stroke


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
            for topic, typ in tp.published_topics(graph["scene"]):
                assert topics[topic] == typ
            counts = {}
            for conn, _t, raw in reader.messages():
                reader.deserialize(raw, conn.msgtype)
                counts[conn.topic] = counts.get(conn.topic, 0) + 1
            assert all(counts.get(t) for t, _ in tp.published_topics(graph["scene"]))
        assert (folder / "recording.rrd").stat().st_size > 0
        assert '"verdict": "interrupted"' in (folder / "summary.json").read_text()
