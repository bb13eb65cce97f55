"""ROS 2 Jazzy messages as CDR bytes (no rclpy needed): those sent at every sample or particle frame
packed field by field (_Cdr: byte for byte the rosbags typestore's, tests/test_io_messages.py), the
others built with the rosbags typestore."""

from __future__ import annotations

import struct
from functools import lru_cache
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
from rosbags.typesys import Stores, get_typestore

STORE = get_typestore(Stores.ROS2_JAZZY)
_T = STORE.types

#: Builder name -> ROS 2 type name.
TYPES = {
    "clock": "rosgraph_msgs/msg/Clock",
    "pointcloud2": "sensor_msgs/msg/PointCloud2",
    "point_stamped": "geometry_msgs/msg/PointStamped",
    "vector3_stamped": "geometry_msgs/msg/Vector3Stamped",
    "wrench_stamped": "geometry_msgs/msg/WrenchStamped",
    "joint_state": "sensor_msgs/msg/JointState",
    "float64": "std_msgs/msg/Float64",
    "diagnostic_array": "diagnostic_msgs/msg/DiagnosticArray",
    "fluid_pressure": "sensor_msgs/msg/FluidPressure",
    "marker_array": "visualization_msgs/msg/MarkerArray",
    "tf_message": "tf2_msgs/msg/TFMessage",
}

#: Marker kinds used by marker_array (visualization_msgs/Marker constants).
MARKER = {"CUBE": 1, "SPHERE": 2, "LINE_LIST": 5, "SPHERE_LIST": 7, "TRIANGLE_LIST": 11}

#: Standard particle-cloud fields and their dtypes (other fields keep their own dtype).
CLOUD_DTYPES = {
    **{k: np.dtype(np.float32) for k in ("x", "y", "z", "vx", "vy", "vz", "pressure", "density")},
    "kind": np.dtype(np.uint8),
}

_POINTFIELD_TYPES = {
    np.dtype(np.int8): 1, np.dtype(np.uint8): 2, np.dtype(np.int16): 3, np.dtype(np.uint16): 4,
    np.dtype(np.int32): 5, np.dtype(np.uint32): 6, np.dtype(np.float32): 7, np.dtype(np.float64): 8,
}


@lru_cache(maxsize=None)
def msgdef(type_name: str) -> str:
    """Full ros2msg definition (top level plus ``MSG:`` blocks for nested types)."""
    return STORE.generate_msgdef(type_name, ros_version=2)[0]


@lru_cache(maxsize=None)
def type_hash(type_name: str) -> str:
    """RIHS01 type description hash, as in rosbag2 metadata."""
    return STORE.hash_rihs01(type_name)


_ZERO = {"bool": False, "string": ""}


def _default(desc: tuple) -> Any:
    """The zero value of a field (as rclpy's message constructors give it)."""
    kind, arg = desc
    if kind == 1:  # base type
        return _ZERO.get(arg[0], 0.0 if arg[0].startswith("float") else 0)
    if kind == 2:  # nested message
        return new(arg)
    inner, n = arg  # a fixed-size array (n) or a sequence (n = 0): numbers as numpy arrays
    if inner[0] == 1 and inner[1][0] != "string":
        return np.zeros(n, dtype=np.dtype(inner[1][0].replace("byte", "uint8").replace("char", "uint8")))
    return [_default(inner) for _ in range(n)]


def new(type_name: str, **fields: Any) -> Any:
    """A rosbags message of ``type_name`` with the given fields and every other field zero."""
    for name, desc in STORE.fielddefs[type_name][1]:
        if name not in fields:
            fields[name] = _default(desc)
    return _T[type_name](**fields)


def _ser(msg: Any) -> bytes:
    return bytes(STORE.serialize_cdr(msg, msg.__msgtype__))


def decode(type_name: str, cdr: bytes) -> Any:
    """Deserialize CDR bytes into a rosbags message object."""
    return STORE.deserialize_cdr(cdr, type_name)


def _sec_nsec(t: float) -> tuple[int, int]:
    """Simulated seconds -> (sec, nanosec) of a builtin_interfaces/Time."""
    return divmod(int(round(t * 1e9)), 1_000_000_000)


def stamp(t: float) -> Any:
    """Simulated seconds -> builtin_interfaces/Time."""
    sec, nsec = _sec_nsec(t)
    return _T["builtin_interfaces/msg/Time"](sec=int(sec), nanosec=int(nsec))


_CDR_LE = b"\x00\x01\x00\x00"  # encapsulation header: plain CDR, little endian
_U32 = struct.Struct("<I")
_TIME = struct.Struct("<iI")


def _cdr_string(text: str) -> bytes:
    """A CDR string: uint32 length counting the NUL, the UTF-8 bytes, the NUL."""
    data = text.encode() + b"\0"
    return _U32.pack(len(data)) + data


_cdr_name = lru_cache(maxsize=1024)(_cdr_string)  # frames, joints, fields: the same few every message


class _Cdr:
    """The CDR bytes (little endian) of a message written field by field, each aligned to its size from
    the start of the body (after the encapsulation header), as the rosbags typestore writes them
    without building message objects first."""

    def __init__(self) -> None:
        self.parts = [_CDR_LE]
        self.size = 0

    def put(self, data: bytes, align: int) -> None:
        pad = -self.size % align
        if pad:
            self.parts.append(bytes(pad))
        self.parts.append(data)
        self.size += pad + len(data)

    def header(self, t: float, frame_id: str) -> None:
        """std_msgs/Header: the stamp of t and frame_id."""
        self.put(_TIME.pack(*_sec_nsec(t)), 4)
        self.put(_cdr_name(frame_id), 4)

    def u32(self, *values: int) -> None:
        self.put(struct.pack(f"<{len(values)}I", *values), 4)

    def u8(self, value: int) -> None:
        self.put(bytes((value,)), 1)

    def f64(self, *values: float) -> None:
        self.put(struct.pack(f"<{len(values)}d", *values), 8)

    def f64_seq(self, values: Sequence[float]) -> None:
        """A float64[] sequence: its uint32 length, then the values."""
        self.put(_U32.pack(len(values)), 4)
        if len(values):
            self.f64(*values)

    def cdr(self) -> bytes:
        return b"".join(self.parts)


def _header(t: float, frame_id: str) -> Any:
    return _T["std_msgs/msg/Header"](stamp=stamp(t), frame_id=frame_id)


def _vec(xyz: Sequence[float]) -> Any:
    return _T["geometry_msgs/msg/Vector3"](x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))


def clock(t: float) -> bytes:
    """rosgraph_msgs/Clock."""
    return _CDR_LE + _TIME.pack(*_sec_nsec(t))


def cloud_array(fields: Mapping[str, np.ndarray]) -> np.ndarray:
    """The points of a PointCloud2 as a structured array, one field per array of ``fields`` (1-D, equal
    length) in CLOUD_DTYPES' type: what the message carries, made once for the message and the mirror."""
    dtype = np.dtype([(k, CLOUD_DTYPES.get(k, np.asarray(v).dtype)) for k, v in fields.items()])
    n = len(next(iter(fields.values()))) if fields else 0
    points = np.empty(n, dtype=dtype)
    for k, v in fields.items():
        points[k] = v
    return points


def pointcloud2(t: float, frame_id: str, fields: Mapping[str, np.ndarray]) -> bytes:
    """sensor_msgs/PointCloud2 (height 1, dense, little endian) from 1-D arrays of equal length."""
    return pointcloud2_points(t, frame_id, cloud_array(fields))


def pointcloud2_points(t: float, frame_id: str, points: np.ndarray) -> bytes:
    """sensor_msgs/PointCloud2 (height 1, dense, little endian) of a structured array (cloud_array)."""
    dtype = points.dtype
    c = _Cdr()
    c.header(t, frame_id)
    c.u32(1, len(points), len(dtype.names or ()))  # height, width, the PointFields
    for k in dtype.names or ():
        c.put(_cdr_name(k), 4)
        c.u32(dtype.fields[k][1])
        c.u8(_POINTFIELD_TYPES[dtype[k]])
        c.u32(1)
    c.u8(0)  # little endian
    c.u32(dtype.itemsize, points.nbytes, points.nbytes)  # point_step, row_step, the data's length
    c.put(points.view(np.uint8), 1)  # its bytes, joined into the message without a copy of their own
    c.u8(1)  # dense
    return c.cdr()


def cloud_points(msg: Any) -> np.ndarray:
    """The points of a decoded sensor_msgs/PointCloud2 as a structured array, one field per PointField
    (the inverse of pointcloud2)."""
    formats = {v: k for k, v in _POINTFIELD_TYPES.items()}
    dtype = np.dtype({"names": [f.name for f in msg.fields], "offsets": [f.offset for f in msg.fields],
                      "formats": [formats[f.datatype] for f in msg.fields], "itemsize": msg.point_step})
    return np.frombuffer(bytes(msg.data), dtype=dtype, count=msg.width * msg.height)


def _stamped_f64(t: float, frame: str, values: Iterable[float]) -> bytes:
    """A Header followed by float64 fields: PointStamped, Vector3Stamped, WrenchStamped, FluidPressure."""
    c = _Cdr()
    c.header(t, frame)
    c.f64(*(float(v) for v in values))
    return c.cdr()


def point_stamped(t: float, frame: str, x: float, y: float, z: float) -> bytes:
    """geometry_msgs/PointStamped."""
    return _stamped_f64(t, frame, (x, y, z))


def vector3_stamped(t: float, frame: str, x: float, y: float, z: float) -> bytes:
    """geometry_msgs/Vector3Stamped."""
    return _stamped_f64(t, frame, (x, y, z))


def wrench_stamped(t: float, frame: str, force3: Sequence[float], torque3: Sequence[float]) -> bytes:
    """geometry_msgs/WrenchStamped."""
    return _stamped_f64(t, frame, (*force3[:3], *torque3[:3]))


def joint_state(t: float, names: Sequence[str], positions: Iterable[float],
                velocities: Iterable[float], efforts: Iterable[float]) -> bytes:
    """sensor_msgs/JointState (empty frame_id)."""
    c = _Cdr()
    c.header(t, "")
    names = list(names)
    c.put(_U32.pack(len(names)), 4)
    for name in names:
        c.put(_cdr_name(name), 4)
    for values in (positions, velocities, efforts):
        c.f64_seq([float(v) for v in values])
    return c.cdr()


def float64(v: float) -> bytes:
    """std_msgs/Float64."""
    return _ser(_T[TYPES["float64"]](data=float(v)))


def diagnostic_array(t: float, statuses: Iterable[tuple[str, int, str, Mapping[str, str]]]) -> bytes:
    """diagnostic_msgs/DiagnosticArray from (name, level, message, {key: value}) tuples."""
    statuses = list(statuses)
    c = _Cdr()
    c.header(t, "")
    c.u32(len(statuses))
    for name, level, message, values in statuses:
        c.u8(int(level))
        c.put(_cdr_name(name), 4)
        c.put(_cdr_string(message), 4)
        c.put(_cdr_name("sph_ros"), 4)  # hardware_id
        c.u32(len(values))
        for k, v in values.items():
            c.put(_cdr_name(str(k)), 4)
            c.put(_cdr_string(str(v)), 4)
    return c.cdr()


def fluid_pressure(t: float, frame: str, pascal: float) -> bytes:
    """sensor_msgs/FluidPressure (variance 0: unknown)."""
    return _stamped_f64(t, frame, (pascal, 0.0))


def _point(xyz: Sequence[float]) -> Any:
    return _T["geometry_msgs/msg/Point"](x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))


def marker_array(t: float, frame: str, markers: Iterable[Mapping[str, Any]]) -> bytes:
    """visualization_msgs/MarkerArray of markers added for good (lifetime 0). Each marker is a dict:
    ns, id, kind (a key of MARKER), rgba (0-1), and either centre + size (CUBE, SPHERE) or points
    (LINE_LIST pairs, SPHERE_LIST centres with size their diameter, TRIANGLE_LIST triples)."""
    out = []
    for mk in markers:
        centre = mk.get("centre", (0.0, 0.0, 0.0))
        pose = new("geometry_msgs/msg/Pose", position=_point(centre),
                   orientation=_T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0))
        r, g, b, a = (float(c) for c in mk["rgba"])
        out.append(new("visualization_msgs/msg/Marker", header=_header(t, frame), ns=mk["ns"], id=int(mk["id"]),
                       type=MARKER[mk["kind"]], pose=pose, scale=_vec(mk["size"]),
                       color=_T["std_msgs/msg/ColorRGBA"](r=r, g=g, b=b, a=a),
                       points=[_point(p) for p in mk.get("points", ())]))
    return _ser(_T[TYPES["marker_array"]](markers=out))


def marker_dicts(msg: Any) -> list[dict[str, Any]]:
    """The markers of a decoded visualization_msgs/MarkerArray as marker_array's dicts (the inverse of
    marker_array, for a log that has only the message)."""
    kinds = {v: k for k, v in MARKER.items()}
    return [{"ns": mk.ns, "id": mk.id, "kind": kinds.get(mk.type, mk.type),
             "rgba": (mk.color.r, mk.color.g, mk.color.b, mk.color.a),
             "centre": (mk.pose.position.x, mk.pose.position.y, mk.pose.position.z),
             "size": (mk.scale.x, mk.scale.y, mk.scale.z), "points": [(q.x, q.y, q.z) for q in mk.points]}
            for mk in msg.markers]


def tf_message(t: float, transforms: Iterable[tuple[str, str, Sequence[float]]]) -> bytes:
    """tf2_msgs/TFMessage of (parent frame, child frame, translation) with no rotation."""
    q = _T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0)
    return _ser(_T[TYPES["tf_message"]](transforms=[
        _T["geometry_msgs/msg/TransformStamped"](
            header=_header(t, parent), child_frame_id=child,
            transform=_T["geometry_msgs/msg/Transform"](translation=_vec(xyz), rotation=q))
        for parent, child, xyz in transforms]))
