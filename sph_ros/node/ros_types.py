"""ROS type names -> rclpy message classes, and the QoS each sph_ros topic is offered with."""
import importlib

from rclpy.qos import QoSProfile, qos_profile_sensor_data

from ..io import topics as tp

#: Reliable, keep the last 10: what plain `ros2 topic echo` and rosbag2 expect.
RELIABLE = QoSProfile(depth=10)


def message_class(type_name):
    """'sensor_msgs/msg/PointCloud2' -> sensor_msgs.msg.PointCloud2."""
    pkg, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def qos_for(topic):
    """Sensor-data QoS (best effort, last 5) for the particle cloud, reliable for everything else."""
    return qos_profile_sensor_data if topic == tp.PARTICLES else RELIABLE
