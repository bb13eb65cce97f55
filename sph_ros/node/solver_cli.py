"""`sph-ros solver [options] [--ros-args ...]`: starts the solver node (sph_ros.node.solver_node).

Kept apart from the node so that `sph-ros` lists its commands without importing rclpy."""
import sys


def add_arguments(p):
    p.add_argument("--scene", help="scene file (parameter scene)")
    p.add_argument("--out", help="output folder (parameter out_dir)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="scene override, e.g. --set resolution.dx=0.04 (parameter overrides)")
    p.add_argument("--t-end", type=float, help="simulated seconds to run (parameter t_end)")
    p.add_argument("--rerun-serve", action="store_true",
                   help="host a Rerun server on 127.0.0.1:9876 (parameter rerun_serve)")
    p.add_argument("--managed", action="store_true",
                   help="a lifecycle node: configure loads the scene, activate steps, deactivate pauses, "
                        "cleanup closes the episode")
    p.epilog = ("ROS arguments follow --ros-args, e.g. --ros-args -p real_time_factor:=1.0 "
                "--params-file config/solver_params.yaml (every parameter, with its meaning and default); "
                "the options above take precedence over them.")


def main(args):
    from .. import ros_env

    ros_env.apply_defaults()
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from ..scene import SceneError
    from . import settings
    from .solver_node import ManagedSolverNode, SolverNode

    values = {"scene": args.scene, "out_dir": args.out, "t_end": args.t_end,
              "rerun_serve": args.rerun_serve or None, "overrides": args.set or None}
    rclpy.init(args=["sph_ros_solver", *args.ros_args], signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = (ManagedSolverNode if args.managed else SolverNode)(parameter_overrides=settings.parameter_list(
            **{k: v for k, v in values.items() if v is not None}))
    except (SceneError, settings.SettingsError, OSError) as e:
        print(f"sph-ros solver: {e}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    try:
        return node.run()
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def console_main():
    """`ros2 run sph_ros solver [--ros-args ...]` (scripts/solver, installed to lib/sph_ros)."""
    from ..cli import main as cli_main

    sys.exit(cli_main(["solver", *sys.argv[1:]]))
