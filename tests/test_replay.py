"""`sph-ros replay` republishes a log (from a headless run) with its stamps, in order, and with its
timing; `--to-rerun` converts it to a Rerun recording."""
import os
import subprocess
import sys
import time

import pytest

from sph_ros import ros_env

ros_env.apply_defaults()

from sph_ros.io import messages as msg  # noqa: E402
from sph_ros.io import topics as tp  # noqa: E402
from sph_ros.io.mcap_log import read_messages  # noqa: E402
from sph_ros.run import run as headless_run  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "config", "wave_flume_deck_2d.yaml")
DOMAIN = 10 + (os.getpid() * 7 + 3) % 90
RATE = 2.0


def same_cdr(received, logged):
    """The same CDR message: equal bytes, but for the zero padding the middleware may add to make the
    payload a multiple of 4 bytes."""
    pad = len(received) - len(logged)
    return 0 <= pad < 4 and received[:len(logged)] == logged and not any(received[len(logged):])


def _in_order_subset(heard, logged_data):
    """Every message heard is one of the logged ones, in the logged order."""
    it = iter(logged_data)
    return all(any(same_cdr(got, want) for want in it) for got in heard)


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    out = tmp_path_factory.mktemp("replay") / "run"
    headless_run(SCENE, out, ["resolution.dx=0.05"], t_end=0.4, progress=False)
    return out / "log", list(read_messages(out / "log"))


@pytest.mark.ros
def test_replay_reproduces_the_log_in_order_with_stamps(logged):
    from sph_ros.node.listener import Listener

    folder, messages = logged
    topics = {m.topic: m.type_name for m in messages}
    listener = Listener(DOMAIN)
    try:
        for topic, typ in topics.items():
            listener.subscribe(topic, typ)
        env = {**os.environ, "ROS_DOMAIN_ID": str(DOMAIN), "PYTHONPATH": ROOT}
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "sph_ros.cli", "replay", str(folder), "--rate", str(RATE),
                        "--wait", "60"], env=env, check=True, timeout=120)
        wall = time.perf_counter() - t0
        reliable = [t for t in topics if t not in tp.QOS]  # the cloud is best effort: it may drop, not reorder
        total = sum(m.topic in reliable for m in messages)
        listener.wait_until(lambda: sum(len(listener.messages(t)) for t in reliable) >= total, 30,
                            "every message on the reliable topics")
        for topic in topics:
            heard = listener.messages(topic)
            logged_data = [m.data for m in messages if m.topic == topic]
            if topic in reliable:
                assert len(heard) == len(logged_data), topic
                assert all(same_cdr(got, want) for got, want in zip(heard, logged_data)), topic
            else:
                assert heard and _in_order_subset(heard, logged_data), topic
    finally:
        listener.close()
    # original timing: the log's span, played at RATE, cannot take less wall time than span / RATE
    span = (messages[-1].log_time - messages[0].log_time) * 1e-9
    assert wall >= span / RATE
    clocks = [msg.decode(msg.TYPES["clock"], m.data).clock for m in messages if m.topic == tp.CLOCK]
    assert [c.sec * 10**9 + c.nanosec for c in clocks] == [m.log_time for m in messages if m.topic == tp.CLOCK]


def test_replay_to_rerun(logged, tmp_path):
    from rerun.chunk import RrdReader

    folder, messages = logged
    out = tmp_path / "replay.rrd"
    r = subprocess.run([sys.executable, "-m", "sph_ros.cli", "replay", str(folder), "--to-rerun", str(out)],
                       env={**os.environ, "PYTHONPATH": ROOT}, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    n_clouds = sum(m.topic == tp.PARTICLES for m in messages)
    assert f"{n_clouds} sensor_msgs/msg/PointCloud2" in r.stdout
    entities = {c.entity_path for c in RrdReader(out).stream() if not c.is_static}
    assert {"/particles", "/gauges/g1", "/probes/deck_front", "/forces/deck/force", "/forces/deck/moment",
            "/wavemaker/piston"} <= entities
