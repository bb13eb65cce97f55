"""Test-suite environment: ROS 2 discovery on loopback, logs and tool configs in a temp folder."""
import os
import tempfile
from pathlib import Path

import pytest

_TMP = Path(tempfile.mkdtemp(prefix="sph_ros_tests_"))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"  # never multicast beyond loopback
os.environ.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
os.environ.setdefault("ROS_LOG_DIR", str(_TMP / "ros_log"))
os.environ.setdefault("XDG_CONFIG_HOME", str(_TMP / "config"))
os.environ.setdefault("XDG_DATA_HOME", str(_TMP / "data"))

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "config"


@pytest.fixture
def no_outputs():
    """Overrides that keep a physics test from writing the log and the recording."""
    return ["output.mcap=false", "output.rerun=false"]
