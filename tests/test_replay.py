"""`sph-ros replay` republishes a log (from a headless run) with its stamps, in order, and with its
timing, leaving out the command topics unless asked, with --ros-args remappings; `--to-rerun`
converts it to a Rerun recording; `sph-ros recover` repairs a cut-off log; the log's starting_time
is a date."""
import math
import os
import subprocess
import sys
import time

import pytest
import yaml

from sph_ros import ros_env

ros_env.apply_defaults()

from sph_ros.io import messages as msg  # noqa: E402
from sph_ros.io import topics as tp  # noqa: E402
from sph_ros.io.mcap_log import Rosbag2Log, read_messages  # noqa: E402
from sph_ros.run import run as headless_run  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "config", "wave_flume_deck_2d.yaml")
DOMAIN = 62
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


COMMAND = "/sph/wavemaker/piston/command"


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    """A headless run's log, with three piston commands (one of them NaN) written as the node does."""
    out = tmp_path_factory.mktemp("replay") / "run"
    started = time.time_ns()
    headless_run(SCENE, out, ["resolution.dx=0.05"], t_end=0.4, progress=False)
    folder = out / "log"
    with Rosbag2Log(tmp_path_factory.mktemp("replay") / "log", time_origin_ns=started, chunk_size=1 << 15) as log:
        for m in read_messages(folder):
            log.add_topic(m.topic, m.type_name, tp.match(m.topic)[0].qos_profile)
        log.add_topic(COMMAND, msg.TYPES["float64"])
        commands = iter([(0.1, 0.01), (0.2, math.nan), (0.3, 0.02)])
        due = next(commands)
        for m in read_messages(folder):
            while due and m.log_time * 1e-9 >= due[0]:
                log.write(COMMAND, due[0], msg.float64(due[1]))
                due = next(commands, None)
            log.write(m.topic, m.log_time * 1e-9, m.data)
    return log.folder, list(read_messages(log.folder)), started


@pytest.mark.ros
def test_replay_reproduces_the_log_in_order_with_stamps(logged):
    from sph_ros.node.listener import Listener

    folder, messages, _ = logged
    messages = [m for m in messages if m.topic != COMMAND]  # left out without --include-commands
    topics = {m.topic: m.type_name for m in messages if m.topic != "/tf_static"}  # tf2_msgs: not on PyPI
    listener = Listener(DOMAIN)
    try:
        for topic, typ in topics.items():
            listener.subscribe(topic, typ)
        env = {**os.environ, "ROS_DOMAIN_ID": str(DOMAIN), "PYTHONPATH": ROOT}
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "sph_ros.cli", "replay", str(folder), "--rate", str(RATE),
                        "--wait", "60"], env=env, check=True, timeout=120)
        wall = time.perf_counter() - t0
        listener.subscribe(COMMAND, msg.TYPES["float64"])
        reliable = [t for t in topics if t != tp.PARTICLES]  # the cloud is best effort: it may drop, not reorder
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
        assert not listener.messages(COMMAND)
    finally:
        listener.close()
    # original timing: the log's span, played at RATE, cannot take less wall time than span / RATE
    span = (messages[-1].log_time - messages[0].log_time) * 1e-9
    assert wall >= span / RATE
    clocks = [msg.decode(msg.TYPES["clock"], m.data).clock for m in messages if m.topic == tp.CLOCK]
    assert [c.sec * 10**9 + c.nanosec for c in clocks] == [m.log_time for m in messages if m.topic == tp.CLOCK]


def test_replay_to_rerun(logged, tmp_path):
    from rerun.chunk import RrdReader

    folder, messages, _ = logged
    out = tmp_path / "replay.rrd"
    r = subprocess.run([sys.executable, "-m", "sph_ros.cli", "replay", str(folder), "--to-rerun", str(out)],
                       env={**os.environ, "PYTHONPATH": ROOT}, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    n_clouds = sum(m.topic == tp.PARTICLES for m in messages)
    assert f"{n_clouds} sensor_msgs/msg/PointCloud2" in r.stdout
    entities = {c.entity_path for c in RrdReader(out).stream() if not c.is_static}
    assert {"/particles", "/gauges/g1", "/probes/deck_front", "/forces/deck/force", "/forces/deck/moment",
            "/wavemaker/piston", "/pressure/bed_g2", "/wavemaker/piston/command"} <= entities
    static = {c.entity_path for c in RrdReader(out).stream() if c.is_static}
    assert {"/scene/tank/0", "/scene/structures/0", "/scene/wavemakers/0"} <= static


@pytest.mark.ros
def test_replay_with_commands_and_a_remapping(logged):
    from sph_ros.node.listener import Listener

    folder, messages, _ = logged
    listener = Listener(DOMAIN)
    try:
        listener.subscribe("/elsewhere/command", msg.TYPES["float64"])
        env = {**os.environ, "ROS_DOMAIN_ID": str(DOMAIN), "PYTHONPATH": ROOT}
        subprocess.run([sys.executable, "-m", "sph_ros.cli", "replay", str(folder), "--rate", "4", "--wait", "5",
                        "--include-commands", "--ros-args", "-r", f"{COMMAND}:=/elsewhere/command"],
                       env=env, check=True, timeout=120)
        listener.wait_until(lambda: len(listener.messages("/elsewhere/command")) == 3, 30, "the three commands")
        values = [msg.decode(msg.TYPES["float64"], d).data for d in listener.messages("/elsewhere/command")]
        assert values[0] == 0.01 and math.isnan(values[1]) and values[2] == 0.02
    finally:
        listener.close()


def test_starting_time_is_the_runs_start(logged):
    folder, messages, started = logged
    info = yaml.safe_load((folder / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert 0 <= info["starting_time"]["nanoseconds_since_epoch"] - started < 600e9  # a date, not 1970
    assert messages[0].log_time == 0  # read back as simulated time


def test_recover_command(logged, tmp_path):
    folder, messages, _ = logged
    cut = tmp_path / "cut"
    cut.mkdir()
    mcap = next(folder.glob("*.mcap"))
    (cut / "cut_0.mcap").write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    (cut / "metadata.yaml").write_text((folder / "metadata.yaml").read_text())
    r = subprocess.run([sys.executable, "-m", "sph_ros.cli", "recover", str(cut)], env={**os.environ, "PYTHONPATH": ROOT},
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    kept = list(read_messages(cut))
    assert 0 < len(kept) < len(messages) and f"{len(kept)} messages kept" in r.stdout
    assert [m.data for m in kept] == [m.data for m in messages[:len(kept)]]
