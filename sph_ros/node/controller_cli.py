"""`sph-ros controller [--ros-args ...]`: starts the example controller (sph_ros.node.controller).

Kept apart from the node so that `sph-ros` lists its commands without importing rclpy."""
import signal
import sys


def add_arguments(p):
    p.epilog = ("Parameters follow --ros-args, e.g. --ros-args -p signal:=solitary -p height:=0.08, "
                "or -p scene:=config/wave_flume_deck_2d.yaml for the scene's own paddle signal.")


def main(args):
    from .. import ros_env

    ros_env.apply_defaults()
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from ..scene import SceneError
    from .controller import ControllerNode, ParameterError

    # SIGINT and SIGTERM end the loop below, so the last log line goes out before rclpy shuts down
    # (with rclpy's own handler the context is gone first and /rosout reports an error)
    rclpy.init(args=["sph_ros_controller", *args.ros_args], signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = ControllerNode()
    except (SceneError, ParameterError) as e:
        print(f"sph-ros controller: {e}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    stop = []
    old = {s: signal.signal(s, lambda signum, _frame: stop.append(signum)) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        while rclpy.ok() and not node.done and not stop:
            rclpy.spin_once(node, timeout_sec=0.1)
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        node.get_logger().info(f"sent {node.sent} commands on {node.topic}")
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def console_main():
    """`ros2 run sph_ros controller [--ros-args ...]` (scripts/controller, installed to lib/sph_ros)."""
    from ..cli import main as cli_main

    sys.exit(cli_main(["controller", *sys.argv[1:]]))
