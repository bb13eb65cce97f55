"""sph_ros: an ament_python ROS 2 package that also installs with pip.

Only `sph-ros` goes on PATH (bin/ for pip; lib/sph_ros under colcon, see setup.cfg). The node's
executables `solver` and `controller` are data files in lib/sph_ros, where `ros2 run sph_ros ...`
finds them, so that pip does not put bare `solver` and `controller` commands on PATH."""
from glob import glob

from setuptools import find_packages, setup

package_name = "sph_ros"

setup(
    name=package_name,
    version="0.1.0",
    description="SPHysics-style SPH co-simulation node for ROS 2 Jazzy",
    license="Apache-2.0",
    python_requires=">=3.11,<3.12",
    packages=find_packages(include=["sph_ros", "sph_ros.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", sorted(glob("config/*.yaml") + glob("config/*.xml"))),
        ("share/" + package_name + "/config/seed", sorted(glob("config/seed/*.yaml"))),
        ("share/" + package_name + "/config/sweeps", sorted(glob("config/sweeps/*.yaml"))),
        ("share/" + package_name + "/config/stability", sorted(glob("config/stability/*.yaml"))),
        ("share/" + package_name + "/launch", sorted(glob("launch/*.launch.py"))),
        ("share/" + package_name + "/urdf", sorted(glob("urdf/*.urdf"))),
        ("lib/" + package_name, ["scripts/solver", "scripts/controller"]),
    ],
    package_data={"sph_ros": ["data/*", "scene/*.json", "validation/scenes/*.yaml", "validation/data/*"]},
    install_requires=[
        "numpy", "numba", "pyyaml", "mcap", "rosbags", "rerun-sdk",
        "ros-jazzy-rclpy", "ros-jazzy-common-interfaces", "ros-jazzy-rmw-fastrtps-cpp", "ros-jazzy-std-srvs",
        "ros-jazzy-rosgraph-msgs", "dask", "distributed", "matplotlib",
    ],
    extras_require={"test": ["pytest", "mcap-ros2-support", "hypothesis", "psutil", "wheel", "jsonschema"]},
    zip_safe=True,
    entry_points={
        "console_scripts": [
            "sph-ros = sph_ros.cli:main",
        ],
    },
)
