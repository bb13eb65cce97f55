"""CDR message builders: layout, round trips, schemas, and an rclpy cross-check."""

import importlib.util
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from mcap_ros2._dynamic import generate_dynamic

from sph_ros.io import messages as m

ROOT = Path(__file__).resolve().parents[1]
FLOATS = ("x", "y", "z", "vx", "vy", "vz", "pressure", "density")


def cloud_fields(n=7):
    rng = np.random.default_rng(1)
    fields = {k: rng.normal(size=n) for k in FLOATS}
    fields["kind"] = rng.integers(0, 3, n)
    return fields


def test_stamp_converts_seconds():
    assert (m.stamp(1.5).sec, m.stamp(1.5).nanosec) == (1, 500_000_000)
    assert (m.stamp(1.9999999999).sec, m.stamp(1.9999999999).nanosec) == (2, 0)
    assert (m.stamp(-0.25).sec, m.stamp(-0.25).nanosec) == (-1, 750_000_000)


def test_msgdef_has_nested_blocks():
    text = m.msgdef("sensor_msgs/msg/PointCloud2")
    assert text.startswith("std_msgs/Header header\n")
    for nested in ("std_msgs/Header", "builtin_interfaces/Time", "sensor_msgs/PointField"):
        assert f"{'=' * 80}\nMSG: {nested}\n" in text


@pytest.mark.parametrize("type_name", sorted(m.TYPES.values()))
def test_msgdef_parses_with_mcap_ros2(type_name):
    assert type_name in generate_dynamic(type_name, m.msgdef(type_name))


def test_pointcloud2_layout_and_values():
    f = cloud_fields()
    msg = m.decode(m.TYPES["pointcloud2"], m.pointcloud2(2.25, "world", f))
    assert (msg.height, msg.width, msg.point_step, msg.row_step) == (1, 7, 33, 33 * 7)
    assert msg.is_dense and not msg.is_bigendian
    assert msg.header.frame_id == "world" and msg.header.stamp.sec == 2
    assert [(p.name, p.offset, p.datatype, p.count) for p in msg.fields] == (
        [(k, 4 * i, 7, 1) for i, k in enumerate(FLOATS)] + [("kind", 32, 2, 1)])
    data = np.frombuffer(bytes(msg.data), dtype=[(k, "<f4") for k in FLOATS] + [("kind", "u1")])
    for k in FLOATS:
        np.testing.assert_array_equal(data[k], f[k].astype(np.float32))
    np.testing.assert_array_equal(data["kind"], f["kind"])


def test_pointcloud2_empty():
    msg = m.decode(m.TYPES["pointcloud2"], m.pointcloud2(0.0, "world", {k: np.zeros(0) for k in FLOATS}))
    assert msg.width == 0 and len(msg.data) == 0 and msg.point_step == 32


def test_small_messages_round_trip():
    d = m.decode
    assert d(m.TYPES["clock"], m.clock(3.25)).clock.nanosec == 250_000_000
    p = d(m.TYPES["point_stamped"], m.point_stamped(1.0, "tank", 1, 2, 3))
    assert (p.header.frame_id, p.point.x, p.point.y, p.point.z) == ("tank", 1, 2, 3)
    v = d(m.TYPES["vector3_stamped"], m.vector3_stamped(1.0, "tank", 4, 5, 6)).vector
    assert (v.x, v.y, v.z) == (4, 5, 6)
    w = d(m.TYPES["wrench_stamped"], m.wrench_stamped(1.0, "box", (1, 2, 3), np.array([4, 5, 6]))).wrench
    assert (w.force.z, w.torque.x) == (3, 4)
    js = d(m.TYPES["joint_state"], m.joint_state(1.0, ["piston"], [0.5], (0.25,), np.array([-9.0])))
    assert js.name == ["piston"] and list(js.position) == [0.5] and list(js.effort) == [-9.0]
    assert d(m.TYPES["float64"], m.float64(2.5)).data == 2.5
    da = d(m.TYPES["diagnostic_array"], m.diagnostic_array(1.0, [("solver", 1, "slow", {"dt": "1e-4"})]))
    s = da.status[0]
    assert (s.name, s.level, s.message, s.values[0].key, s.values[0].value) == ("solver", 1, "slow", "dt", "1e-4")


@pytest.mark.skipif(importlib.util.find_spec("rclpy") is None, reason="rclpy not installed")
def test_rclpy_deserializes_our_bytes(tmp_path):
    """Serialization only (no rclpy.init); run apart with the loopback-only ROS environment."""
    code = textwrap.dedent("""
        import numpy as np
        from rclpy.serialization import deserialize_message
        from sensor_msgs.msg import PointCloud2, JointState
        from geometry_msgs.msg import WrenchStamped
        from sph_ros.io import messages as m
        f = {k: np.arange(4.0) for k in "x y z vx vy vz pressure density".split()}
        f["kind"] = np.array([0, 1, 2, 1])
        c = deserialize_message(m.pointcloud2(1.5, "world", f), PointCloud2)
        assert (c.width, c.point_step, len(c.data), c.header.stamp.nanosec) == (4, 33, 132, 500000000)
        w = deserialize_message(m.wrench_stamped(1.0, "box", (1, 2, 3), (4, 5, 6)), WrenchStamped)
        assert w.wrench.torque.z == 6.0 and w.header.frame_id == "box"
        j = deserialize_message(m.joint_state(1.0, ["p"], [1.0], [2.0], [3.0]), JointState)
        assert list(j.velocity) == [2.0]
        from sensor_msgs.msg import FluidPressure
        from visualization_msgs.msg import MarkerArray
        assert deserialize_message(m.fluid_pressure(1.0, "w", 101325.0), FluidPressure).fluid_pressure == 101325.0
        a = deserialize_message(m.marker_array(0.0, "w", [
            {"ns": "tank", "id": 3, "kind": "LINE_LIST", "rgba": (1, 0, 0, 1), "size": (0.01, 0, 0),
             "points": [(0, 0, 0), (1, 2, 3)]},
            {"ns": "box", "id": 0, "kind": "CUBE", "rgba": (0, 1, 0, 1), "centre": (1, 1, 1), "size": (1, 2, 3)}]),
            MarkerArray)
        assert [(k.ns, k.id, k.type) for k in a.markers] == [("tank", 3, 5), ("box", 0, 1)]
        assert a.markers[0].points[1].z == 3.0 and a.markers[1].scale.y == 2.0 and a.markers[1].pose.orientation.w == 1.0
        print("ok")
    """)
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_LOCALHOST_ONLY": "1",
           "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp", "ROS_LOG_DIR": str(tmp_path),
           "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and "ok" in out.stdout, out.stderr


def _typestore_cdr(type_name, **fields):
    """The CDR bytes the rosbags typestore gives a message (the reference for the direct packers)."""
    return bytes(m.STORE.serialize_cdr(m.new(type_name, **fields), type_name))


@pytest.mark.parametrize("frame", ["", "a", "ab", "abc", "tank", "sph_world", "deck_12345"])
@pytest.mark.parametrize("t", [0.0, 1.5, 2.0000000004, 1234.56789, -0.25])
def test_packed_messages_are_the_typestore_s_bytes(frame, t):
    # Frame names of every length modulo 8 exercise the padding before the float64 fields.
    h = m._header(t, frame)
    xyz = (1.25, -2.0, 1e-300)
    cases = [
        (m.clock(t), "clock", {"clock": m.stamp(t)}),
        (m.point_stamped(t, frame, *xyz), "point_stamped",
         {"header": h, "point": m._point(xyz)}),
        (m.vector3_stamped(t, frame, *xyz), "vector3_stamped", {"header": h, "vector": m._vec(xyz)}),
        (m.wrench_stamped(t, frame, np.array(xyz), [4.0, 5, -6.5]), "wrench_stamped",
         {"header": h, "wrench": m.new("geometry_msgs/msg/Wrench", force=m._vec(xyz), torque=m._vec((4.0, 5, -6.5)))}),
        (m.fluid_pressure(t, frame, 101325.5), "fluid_pressure",
         {"header": h, "fluid_pressure": 101325.5, "variance": 0.0}),
    ]
    for packed, key, fields in cases:
        assert packed == _typestore_cdr(m.TYPES[key], **fields), key


@pytest.mark.parametrize("names", [[], ["piston"], ["p", "piston_2", "abc"]])
def test_packed_joint_state_is_the_typestore_s_bytes(names):
    n = len(names)
    x, u, f = np.arange(n) + 0.5, -np.arange(n) * 0.25, np.arange(n) * 1e3
    ref = _typestore_cdr(m.TYPES["joint_state"], header=m._header(3.25, ""), name=list(names),
                         position=x.astype(np.float64), velocity=u.astype(np.float64), effort=f.astype(np.float64))
    assert m.joint_state(3.25, names, x, u, f) == ref


@pytest.mark.parametrize("n", [0, 1, 7])
@pytest.mark.parametrize("frame", ["w", "world", "sph_world"])
def test_packed_pointcloud2_is_the_typestore_s_bytes(n, frame):
    f = cloud_fields(n)
    dtype = np.dtype([(k, m.CLOUD_DTYPES[k]) for k in f])
    buf = np.empty(n, dtype=dtype)
    for k, v in f.items():
        buf[k] = v
    pf = [m.new("sensor_msgs/msg/PointField", name=k, offset=dtype.fields[k][1],
                datatype=7 if k != "kind" else 2, count=1) for k in dtype.names]
    ref = _typestore_cdr(m.TYPES["pointcloud2"], header=m._header(0.75, frame), height=1, width=n, fields=pf,
                         is_bigendian=False, point_step=dtype.itemsize, row_step=dtype.itemsize * n,
                         data=buf.view(np.uint8).reshape(-1), is_dense=True)
    assert m.pointcloud2(0.75, frame, f) == ref


@pytest.mark.parametrize("statuses", [[], [("sph_ros: solver", 0, "running", {})],
                                      [("a", 2, "blew up", {"steps": "12", "dt": "1e-05", "x": ""}),
                                       ("solver b", 1, "", {"k": "v" * 5})]])
def test_packed_diagnostic_array_is_the_typestore_s_bytes(statuses):
    kv = m._T["diagnostic_msgs/msg/KeyValue"]
    st = [m.new("diagnostic_msgs/msg/DiagnosticStatus", level=level, name=name, message=message,
                hardware_id="sph_ros", values=[kv(key=k, value=v) for k, v in values.items()])
          for name, level, message, values in statuses]
    ref = _typestore_cdr(m.TYPES["diagnostic_array"], header=m._header(7.5, ""), status=st)
    assert m.diagnostic_array(7.5, statuses) == ref
