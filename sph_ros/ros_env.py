"""The product's ROS 2 environment defaults, applied before rclpy is first imported.

Only unset variables are filled in, so a user's own choice always wins:
- ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST: discovery stays on loopback unless asked otherwise;
- RMW_IMPLEMENTATION=rmw_fastrtps_cpp: the middleware the PyPI Jazzy wheels ship;
- FASTRTPS_DEFAULT_PROFILES_FILE: the shipped Fast DDS profile, whose 32 MB shared-memory segments
  carry large particle clouds without loss (the default 512 KB segments drop them).
"""
import os
import sys
import warnings
from pathlib import Path

PROFILE = Path(__file__).parent / "data" / "fastdds_profile.xml"

DEFAULTS = {
    "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
    "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp",
    "FASTRTPS_DEFAULT_PROFILES_FILE": str(PROFILE),
}


def apply_defaults(environ=os.environ):
    """Set each unset variable of DEFAULTS; returns {name: value} of those it set.

    Warns if rclpy was imported first: the middleware may have read its environment already (the
    variables still reach child processes)."""
    applied = {k: v for k, v in DEFAULTS.items() if not environ.get(k)}
    if applied and environ is os.environ and "rclpy" in sys.modules:
        warnings.warn(f"rclpy was imported before sph_ros.ros_env.apply_defaults(): {sorted(applied)} may not "
                      "apply to this process; import sph_ros.ros_env first", RuntimeWarning, stacklevel=2)
    environ.update(applied)
    return applied
