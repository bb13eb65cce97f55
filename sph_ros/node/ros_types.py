"""ROS type names -> rclpy message classes, and the registry's QoS as rclpy profiles."""
import importlib

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ..io import topics as tp

_RELIABILITY = {"reliable": ReliabilityPolicy.RELIABLE, "best_effort": ReliabilityPolicy.BEST_EFFORT}
_DURABILITY = {"volatile": DurabilityPolicy.VOLATILE, "transient_local": DurabilityPolicy.TRANSIENT_LOCAL}


def message_class(type_name):
    """'sensor_msgs/msg/PointCloud2' -> sensor_msgs.msg.PointCloud2; ImportError if its package is
    not installed (tf2_msgs on a pip-only install)."""
    pkg, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def qos_profile(name):
    """The rclpy QoS of a registry profile name (io.topics.QOS)."""
    spec = tp.QOS[name]
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=spec["depth"],
                      reliability=_RELIABILITY[spec["reliability"]], durability=_DURABILITY[spec["durability"]])


#: Reliable, keep the last 10: what plain `ros2 topic echo` and rosbag2 expect.
RELIABLE = qos_profile("reliable")


def qos_for(topic):
    """The QoS the solver offers on a resolved topic name (under any namespace); reliable for a name
    that is no sph_ros topic."""
    found = tp.match(topic)
    return qos_profile(found[0].qos) if found else RELIABLE
