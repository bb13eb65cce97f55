"""The product's ROS 2 environment defaults, applied before rclpy is first imported.

Only unset variables are filled in, so a user's own choice always wins:
- ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST: discovery stays on loopback unless asked otherwise;
- RMW_IMPLEMENTATION=rmw_fastrtps_cpp: the middleware the PyPI Jazzy wheels ship;
- FASTRTPS_DEFAULT_PROFILES_FILE: the shipped Fast DDS profile, whose 32 MB shared-memory segments
  carry large particle clouds without loss (the default 512 KB segments drop them).
"""
import os
import sys
from pathlib import Path

PROFILE = Path(__file__).parent / "data" / "fastdds_profile.xml"

DEFAULTS = {
    "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
    "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp",
    "FASTRTPS_DEFAULT_PROFILES_FILE": str(PROFILE),
}


def apply_defaults(environ=os.environ):
    """Set each unset variable of DEFAULTS; returns {name: value} of those it set.

    Raises RuntimeError if rclpy is already imported, since the middleware reads them only at start."""
    if environ is os.environ and "rclpy" in sys.modules:
        unset = [k for k in DEFAULTS if k not in environ]
        if unset:
            raise RuntimeError(f"rclpy was imported before sph_ros.ros_env.apply_defaults(); {unset} not applied")
    applied = {k: v for k, v in DEFAULTS.items() if not environ.get(k)}
    environ.update(applied)
    return applied
