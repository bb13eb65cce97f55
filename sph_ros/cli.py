"""`sph-ros`: one command line for every job (run, solver, controller, replay, validate, ...)."""
import argparse
import importlib
import os
import sys

# name -> (module, help). Each module has add_arguments(parser) and main(args) -> exit code.
COMMANDS = {
    "run": ("sph_ros.run", "run a scene headless (no ROS graph): log, recording, summary"),
    "bench": ("sph_ros.bench", "solver throughput, memory and start-up on 1 and 2 threads, PySPH side by side"),
    "stability": ("sph_ros.stability.suite", "the stiff and extreme suite: a table of what stays stable and why not"),
    "solver": ("sph_ros.node.solver_cli", "the ROS 2 co-simulation node (parameters after --ros-args)"),
    "controller": ("sph_ros.node.controller_cli", "an example controller driving a wavemaker over its command topic"),
    "replay": ("sph_ros.node.replay", "republish a log with its timing and /clock, or convert it to Rerun"),
    "recover": ("sph_ros.node.recover", "rewrite a log cut off by a hard kill as a valid rosbag2 folder"),
    "validate": ("sph_ros.validation.command", "run the validation cases at several resolutions: report.md, results.json, plots"),
    "sweep": ("sph_ros.sweep", "run a grid of scene variants on Dask: one table and force/moment plots"),
    "schema": ("sph_ros.scene.jsonschema", "print the JSON Schema of scene files (--write: regenerate it)"),
}

ROS_ARGS = ("solver", "controller", "replay")  # the commands that take --ros-args ...


def _threads(argv):
    """--threads, read before any command module imports Numba (its pool size is fixed on import)."""
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--threads", type=int, default=None)
    n = pre.parse_known_args(argv)[0].threads
    if n and "numba" not in sys.modules:
        os.environ["NUMBA_NUM_THREADS"] = str(n)
    return n


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    threads = _threads(argv)
    parser = argparse.ArgumentParser(prog="sph-ros", description=__doc__)
    parser.add_argument("--threads", type=int, default=None, help="Numba threads (default: all cores)")
    sub = parser.add_subparsers(dest="command", required=True)
    modules = {}
    for name, (mod, help_) in COMMANDS.items():
        p = sub.add_parser(name, help=help_)
        modules[name] = importlib.import_module(mod)
        modules[name].add_arguments(p)
    args, rest = parser.parse_known_args(argv)
    if rest and args.command not in ROS_ARGS:
        parser.error(f"unrecognized arguments: {' '.join(rest)}")
    args.ros_args = rest
    if threads:
        import numba

        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    return modules[args.command].main(args)


if __name__ == "__main__":
    sys.exit(main())
