"""rosbag2/MCAP log: read back with independent readers, crash recovery."""

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader

from sph_ros.io import messages as m
from sph_ros.io.mcap_log import Rosbag2Log, read_messages, recover

ROOT = Path(__file__).resolve().parents[1]
FLOATS = ("x", "y", "z", "vx", "vy", "vz", "pressure", "density")


def write_all_types(folder, steps=3, **kw):
    """One message of every type per step, at t = 0.1 * (step + 1)."""
    with Rosbag2Log(folder, **kw) as log:
        for name, type_name in m.TYPES.items():
            log.add_topic(f"/{name}", type_name)
        for i in range(steps):
            t = 0.1 * (i + 1)
            cloud = {k: np.full(5, i, float) for k in FLOATS} | {"kind": np.arange(5)}
            log.write("/clock", t, m.clock(t))
            log.write("/pointcloud2", t, m.pointcloud2(t, "world", cloud))
            log.write("/point_stamped", t, m.point_stamped(t, "tank", i, 0, 0))
            log.write("/vector3_stamped", t, m.vector3_stamped(t, "tank", 0, i, 0))
            log.write("/wrench_stamped", t, m.wrench_stamped(t, "box", (i, 0, 0), (0, 0, i)))
            log.write("/joint_state", t, m.joint_state(t, ["piston"], [i], [0.0], [0.0]))
            log.write("/float64", t, m.float64(i))
            log.write("/diagnostic_array", t, m.diagnostic_array(t, [("solver", 0, "ok", {"step": str(i)})]))
            log.write("/fluid_pressure", t, m.fluid_pressure(t, "tank", i))
            log.write("/marker_array", t, m.marker_array(t, "tank", [
                {"ns": "box", "id": i, "kind": "CUBE", "rgba": (1, 0, 0, 1), "size": (1, 1, 1)}]))
            log.write("/tf_message", t, m.tf_message(t, [("world", "sph_world", (i, 0, 0))]))
    return log


def check_values(topic, msg, i, t_ns):
    """Works for rosbags and mcap_ros2 message objects alike."""
    stamp = {"/clock": lambda: msg.clock, "/float64": lambda: None, "/marker_array": lambda: msg.markers[0].header.stamp,
             "/tf_message": lambda: msg.transforms[0].header.stamp}.get(topic, lambda: msg.header.stamp)()
    if stamp is not None:
        assert stamp.sec * 1_000_000_000 + stamp.nanosec == t_ns
    value = {
        "/clock": lambda: i, "/float64": lambda: msg.data, "/point_stamped": lambda: msg.point.x,
        "/vector3_stamped": lambda: msg.vector.y, "/wrench_stamped": lambda: msg.wrench.torque.z,
        "/joint_state": lambda: msg.position[0], "/diagnostic_array": lambda: int(msg.status[0].values[0].value),
        "/pointcloud2": lambda: np.frombuffer(bytes(msg.data), dtype=np.float32, count=1)[0],
        "/fluid_pressure": lambda: msg.fluid_pressure, "/marker_array": lambda: msg.markers[0].id,
        "/tf_message": lambda: msg.transforms[0].transform.translation.x,
    }[topic]()
    assert value == i


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_anyreader_reads_every_type(tmp_path, compression):
    write_all_types(tmp_path / "bag", compression=compression)
    with AnyReader([tmp_path / "bag"]) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == {f"/{k}": v for k, v in m.TYPES.items()}
        seen = {}
        times = []
        for conn, t_ns, raw in reader.messages():
            i = seen[conn.topic] = seen.get(conn.topic, -1) + 1
            check_values(conn.topic, reader.deserialize(raw, conn.msgtype), i, t_ns)
            assert t_ns == round(0.1 * (i + 1) * 1e9)
            times.append(t_ns)
        assert times == sorted(times) and seen == {f"/{k}": 2 for k in m.TYPES}


def test_mcap_ros2_decoder_reads_every_type(tmp_path):
    log = write_all_types(tmp_path / "bag")
    with open(log.path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        order = []
        for schema, channel, message, msg in reader.iter_decoded_messages(log_time_order=False):
            assert (schema.encoding, channel.message_encoding) == ("ros2msg", "cdr")
            assert schema.name == m.TYPES[channel.topic[1:]]
            assert message.publish_time == message.log_time
            check_values(channel.topic, msg, message.sequence, message.log_time)
            order.append((message.log_time, channel.topic))
        assert [t for t, _ in order] == sorted(t for t, _ in order)
        assert order[:len(m.TYPES)] == [(100_000_000, f"/{k}") for k in m.TYPES]
    with open(log.path, "rb") as f:
        meta = {r.name: r.metadata for r in make_reader(f).iter_metadata()}
    assert yaml.safe_load(meta["rosbag2"]["serialized_metadata"])["message_count"] == 3 * len(m.TYPES)


def test_metadata_yaml(tmp_path):
    log = write_all_types(tmp_path / "run")
    info = yaml.safe_load((tmp_path / "run" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert (info["version"], info["storage_identifier"], info["ros_distro"]) == (9, "mcap", "jazzy")
    assert info["relative_file_paths"] == ["run_0.mcap"] == [f["path"] for f in info["files"]]
    assert log.path == tmp_path / "run" / "run_0.mcap"
    assert info["message_count"] == 3 * len(m.TYPES) == info["files"][0]["message_count"]
    assert info["starting_time"]["nanoseconds_since_epoch"] == 100_000_000
    assert info["duration"]["nanoseconds"] == 200_000_000
    topic = info["topics_with_message_count"][1]
    assert topic["message_count"] == 3 and topic["topic_metadata"]["type"] == "sensor_msgs/msg/PointCloud2"
    assert topic["topic_metadata"]["type_description_hash"].startswith("RIHS01_")
    assert topic["topic_metadata"]["offered_qos_profiles"][0]["reliability"] == "reliable"


def test_provisional_metadata_flush_and_close(tmp_path):
    log = Rosbag2Log(tmp_path / "bag", chunk_size=1 << 30)

    def info():
        return yaml.safe_load((tmp_path / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]

    assert info()["message_count"] == 0
    log.add_topic("/f", m.TYPES["float64"], qos={"reliability": "best_effort", "depth": 1})
    log.add_topic("/f", m.TYPES["float64"])  # no-op
    with pytest.raises(ValueError):
        log.add_topic("/f", m.TYPES["clock"])
    log.write("/f", 1.0, m.float64(1))
    assert list(read_messages(tmp_path / "bag")) == []  # still in the open chunk
    log.flush()
    assert info()["message_count"] == 1
    assert [x.log_time for x in read_messages(tmp_path / "bag")] == [1_000_000_000]
    with pytest.raises(ValueError):
        log.write("/f", 0.5, m.float64(0))
    log.write("/f", 1.0, m.float64(2))  # equal time is fine
    log.close()
    log.close()
    with pytest.raises(ValueError):
        log.write("/f", 2.0, m.float64(3))
    assert info()["message_count"] == 2
    qos = info()["topics_with_message_count"][0]["topic_metadata"]["offered_qos_profiles"][0]
    assert (qos["reliability"], qos["depth"]) == ("best_effort", 1)
    with pytest.raises(FileExistsError):
        Rosbag2Log(tmp_path / "bag")


def test_truncated_file_read_and_recover(tmp_path):
    folder = tmp_path / "bag"
    ends = []  # file size after each flush
    with Rosbag2Log(folder, chunk_size=1 << 30) as log:
        log.add_topic("/f", m.TYPES["float64"])
        log.add_topic("/unused", m.TYPES["clock"])
        for i in range(30):
            log.write("/f", i * 0.01, m.float64(i))
            if i % 10 == 9:
                log.flush()
                ends.append(log.path.stat().st_size)
    full = log.path.read_bytes()
    assert len(list(read_messages(folder))) == 30
    # cut in chunk 3, in chunk 2, in chunk 1 (holds schemas, channels), in the message index after
    # chunk 1, in the footer magic
    cuts = [(ends[1] + 20, 20), (ends[0] + 20, 10), (ends[0] // 2, 0), (ends[0] - 5, 10), (len(full) - 3, 30)]
    for cut, expected in cuts:
        log.path.write_bytes(full[:cut])
        assert [m.decode(x.type_name, x.data).data for x in read_messages(folder)] == list(range(expected))
    log.path.write_bytes(full[: ends[1] + 20])
    assert recover(folder) == 20
    assert sorted(p.name for p in folder.iterdir()) == ["bag_0.mcap", "metadata.yaml"]
    with AnyReader([folder]) as reader:
        assert {c.topic for c in reader.connections} == {"/f", "/unused"}
        assert [reader.deserialize(r, c.msgtype).data for c, _, r in reader.messages()] == list(range(20))


def test_time_origin_gives_log_times_a_date(tmp_path):
    origin = 1_750_000_000_000_000_000  # 2025-06-15, as the node sets it: the wall-clock time the run started
    folder = tmp_path / "bag"
    with Rosbag2Log(folder, chunk_size=1 << 30, time_origin_ns=origin) as log:
        log.add_topic("/f", m.TYPES["float64"])
        for i in range(20):
            log.write("/f", i * 0.5, m.float64(i))
            if i == 9:
                log.flush()
                flushed = log.path.stat().st_size
    info = yaml.safe_load((folder / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["starting_time"]["nanoseconds_since_epoch"] == origin
    assert info["duration"]["nanoseconds"] == 19 * 500_000_000
    with AnyReader([folder]) as reader:
        assert [t for _, t, _ in reader.messages()] == [origin + i * 500_000_000 for i in range(20)]
    assert [x.log_time for x in read_messages(folder)] == [i * 500_000_000 for i in range(20)]  # simulated time
    log.path.write_bytes(log.path.read_bytes()[: flushed + 20])  # a hard kill: the origin (the first record) survives
    assert recover(folder) == 10
    assert [x.log_time for x in read_messages(folder)] == [i * 500_000_000 for i in range(10)]
    info = yaml.safe_load((folder / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["starting_time"]["nanoseconds_since_epoch"] == origin


CHILD = textwrap.dedent("""
    import sys, time
    from sph_ros.io import messages as m
    from sph_ros.io.mcap_log import Rosbag2Log
    log = Rosbag2Log(sys.argv[1], chunk_size=1 << 30)
    log.add_topic("/count", m.TYPES["float64"])
    for i in range(20000):
        log.write("/count", i * 1e-3, m.float64(i))
        if i % 10 == 9:
            log.flush()
            print(i + 1, flush=True)
    time.sleep(60)
""")


def test_sigkill_keeps_flushed_chunks(tmp_path):
    folder = tmp_path / "bag"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(folder)], stdout=subprocess.PIPE, text=True,
                             env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        flushed = 0
        while flushed < 50:
            flushed = int(child.stdout.readline())
        os.kill(child.pid, signal.SIGKILL)
    finally:
        child.kill()
        child.wait(10)
        child.stdout.close()
    values = [m.decode(x.type_name, x.data).data for x in read_messages(folder)]
    assert len(values) >= flushed and len(values) % 10 == 0
    assert values == list(range(len(values)))
    assert recover(folder) == len(values)
    with AnyReader([folder]) as reader:
        assert reader.message_count == len(values)
        assert [t for _, t, _ in reader.messages()] == [round(i * 1e-3 * 1e9) for i in range(len(values))]
