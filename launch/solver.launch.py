"""`ros2 launch sph_ros solver.launch.py [scene:=FILE] [namespace:=tank1] [controller:=true]
[managed:=true] [robot_state_publisher:=true] [params_file:=FILE] [out_dir:=DIR]`

The solver node (plain, or the lifecycle node with managed:=true; configure and activate it with the
lifecycle services), optionally the example controller driving the scene's own paddle signal and
robot_state_publisher with the piston's URDF (urdf/piston.urdf: its joint follows
sph/wavemaker/joint_states). Everything runs in `namespace`; /clock, /diagnostics and /tf_static stay
global."""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition, UnlessCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import LifecycleNode, Node

PACKAGE = "sph_ros"
SHARE = get_package_share_directory(PACKAGE)
ARGUMENTS = {
    "scene": (os.path.join(SHARE, "config", "wave_flume_deck_2d.yaml"), "scene file (YAML)"),
    "out_dir": ("runs/launch", "output folder of the run"),
    "namespace": ("", "namespace of every node, e.g. tank1"),
    "params_file": (os.path.join(SHARE, "config", "solver_params.yaml"), "solver parameters (keyed /**)"),
    "controller": ("false", "start the example controller with the scene's paddle signal"),
    "managed": ("false", "start the solver as a lifecycle node"),
    "robot_state_publisher": ("false", "start robot_state_publisher with urdf/piston.urdf"),
}


def generate_launch_description():
    arg = LaunchConfiguration
    with open(os.path.join(SHARE, "urdf", "piston.urdf")) as f:
        urdf = f.read()
    return LaunchDescription([
        *[DeclareLaunchArgument(name, default_value=default, description=text)
          for name, (default, text) in ARGUMENTS.items()],
        Node(package=PACKAGE, executable="solver", name="sph_solver", namespace=arg("namespace"), output="screen",
             parameters=[arg("params_file"), {"scene": arg("scene"), "out_dir": arg("out_dir")}],
             condition=UnlessCondition(arg("managed"))),
        LifecycleNode(package=PACKAGE, executable="solver", name="sph_solver", namespace=arg("namespace"),
                      output="screen", arguments=["--managed"],
                      parameters=[arg("params_file"), {"scene": arg("scene"), "out_dir": arg("out_dir")}],
                      condition=IfCondition(arg("managed"))),
        Node(package=PACKAGE, executable="controller", name="sph_controller", namespace=arg("namespace"),
             output="screen", parameters=[{"scene": arg("scene")}], condition=IfCondition(arg("controller"))),
        Node(package="robot_state_publisher", executable="robot_state_publisher", namespace=arg("namespace"),
             parameters=[{"robot_description": urdf, "use_sim_time": True}],
             remappings=[("joint_states", "sph/wavemaker/joint_states")],
             condition=IfCondition(arg("robot_state_publisher"))),
    ])
