"""Measurements of the node's costs, printed as figures (not tests):

  python -m sph_ros.node.bench overhead [SCENE] [--t-end T] [--repeat N]
      wall time of the bare solver, the headless run (log + recording) and the solver node (log +
      recording + ROS publishing), the node both with no subscriber and with a subscriber to every
      topic in another process, over the same simulated span, interleaved in one process; prints
      each, the ratios, and the time the node spent inside its publish calls.
  python -m sph_ros.node.bench cloud [--points N ...] [--rate HZ] [--seconds S]
      PointCloud2 throughput: one process publishes clouds of N points as the node does (CDR bytes,
      sensor-data QoS), a subscriber in another process counts what arrives (messages/s, MB/s, lost).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

from .. import ros_env

ros_env.apply_defaults()

import numpy as np  # noqa: E402
import rclpy  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402

from ..io import messages as msg  # noqa: E402
from ..io import topics as tp  # noqa: E402
from .ros_types import message_class, qos_for  # noqa: E402


def _context(domain_id):
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=domain_id, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    return ctx


def subscriber_main(domain_id, topics_json, seconds):
    """Subscribe to [(topic, type)] and print {topic: [count, bytes, first_wall, last_wall]} as JSON."""
    ctx = _context(domain_id)
    node = rclpy.create_node("sph_bench_subscriber", context=ctx)
    counts = {}

    def on(topic):
        def cb(data):
            now = time.perf_counter()
            c = counts.setdefault(topic, [0, 0, now, now])
            c[0] += 1
            c[1] += len(data)
            c[3] = now
        return cb

    for topic, typ in json.loads(topics_json):
        node.create_subscription(message_class(typ), topic, on(topic), qos_for(topic), raw=True)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    print("ready", flush=True)
    end = time.perf_counter() + seconds
    while time.perf_counter() < end and ctx.ok():
        ex.spin_once(timeout_sec=0.1)
    print(json.dumps(counts), flush=True)
    node.destroy_node()
    rclpy.shutdown(context=ctx)


def start_subscriber(domain_id, topics, seconds):
    proc = subprocess.Popen([sys.executable, "-m", "sph_ros.node.bench", "_sub", str(domain_id), json.dumps(topics),
                             str(seconds)], stdout=subprocess.PIPE, text=True)
    for line in proc.stdout:  # the middleware may print before it
        if line.strip() == "ready":
            return proc
    raise RuntimeError(f"the subscriber process ended before it was ready (code {proc.wait()})")


def finish_subscriber(proc):
    out, _ = proc.communicate(timeout=120)
    return json.loads(out.strip().splitlines()[-1])


def cloud(points_list, rate, seconds, domain_id):
    ctx = _context(domain_id)
    node = rclpy.create_node("sph_bench_cloud", context=ctx)
    typ = msg.TYPES["pointcloud2"]
    pub = node.create_publisher(message_class(typ), tp.PARTICLES, qos_for(tp.PARTICLES))
    print(f"FASTRTPS_DEFAULT_PROFILES_FILE={os.environ.get('FASTRTPS_DEFAULT_PROFILES_FILE')}")
    print(f"{'points':>8} {'MB/msg':>7} {'sent/s':>8} {'recv/s':>8} {'MB/s':>8} {'lost %':>7}")
    rng = np.random.default_rng(1)
    for n in points_list:
        fields = {k: rng.random(n) for k in ("x", "y", "z", "vx", "vy", "vz", "pressure", "density")}
        fields["kind"] = np.zeros(n, np.uint8)
        cdr = msg.pointcloud2(0.0, "sph_world", fields)
        sub = start_subscriber(domain_id, [(tp.PARTICLES, typ)], seconds + 6.0)
        t_wait = time.perf_counter() + 10.0
        while pub.get_subscription_count() == 0 and time.perf_counter() < t_wait:
            time.sleep(0.05)
        time.sleep(1.0)  # let the subscriber's matching finish too
        sent, t0 = 0, time.perf_counter()
        period = 1.0 / rate if rate > 0 else 0.0
        while time.perf_counter() - t0 < seconds:
            pub.publish(cdr)
            sent += 1
            if period:
                time.sleep(max(0.0, t0 + sent * period - time.perf_counter()))
        wall = time.perf_counter() - t0
        got = finish_subscriber(sub).get(tp.PARTICLES, [0, 0, 0.0, 0.0])
        mb = len(cdr) / 1e6
        print(f"{n:>8} {mb:>7.3f} {sent / wall:>8.1f} {got[0] / wall:>8.1f} {got[1] / 1e6 / wall:>8.1f} "
              f"{100.0 * (1 - got[0] / sent):>7.1f}", flush=True)
    node.destroy_node()
    rclpy.shutdown(context=ctx)


def _timed_publishers(node):
    """Wrap each of node's publishers so that the seconds spent inside publish() add up in the returned
    [messages, seconds]."""
    spent = [0, 0.0]
    for pub in node._pubs.values():
        def timed(cdr, publish=pub.publish):
            t0 = time.perf_counter()
            publish(cdr)
            spent[0] += 1
            spent[1] += time.perf_counter() - t0
        pub.publish = timed
    return spent


def overhead(scene_path, t_end, repeat, domain_id):
    from ..core.solver import Solver
    from ..scene import load_scene
    from ..scene.geometry import build_setup
    from ..simulation import Simulation
    from .solver_node import SolverNode

    overrides = [f"time.t_end={t_end}"]
    scene = load_scene(scene_path, overrides)
    ctx = _context(domain_id)
    nodes = ("node, no subscriber", "node + subscriber")
    walls = {"bare solver": [], "headless run": [], **{k: [] for k in nodes}}
    inside = {k: [] for k in walls if k != "bare solver"}  # (wall, of which in solver steps) of one run
    publish = {k: [] for k in nodes}  # (messages, seconds inside publish) of one run
    with tempfile.TemporaryDirectory() as tmp:
        warm = Simulation(scene, f"{tmp}/warm-up")  # JIT compile (or cache load) of every kernel, untimed
        while warm.t < 3 * scene["output"]["particles_every"]:
            warm.step()
        warm.close()
        for r in range(repeat):
            solver = Solver(build_setup(scene))
            t0 = time.perf_counter()
            while solver.t < t_end:
                solver.step()
            walls["bare solver"].append(time.perf_counter() - t0)

            sim = Simulation(scene, f"{tmp}/headless{r}")
            t0 = time.perf_counter()
            while sim.t < t_end:
                sim.step()
            summary = sim.close()
            walls["headless run"].append(time.perf_counter() - t0)
            inside["headless run"].append((walls["headless run"][-1], summary["wall_time_s"] + summary["compile_s"]))

            for k in nodes:
                node = SolverNode(context=ctx, parameter_overrides=SolverNode.overrides(
                    scene=scene_path, overrides=overrides, out_dir=f"{tmp}/{k.split(',')[0]}{len(walls[k])}"))
                spent = _timed_publishers(node)
                sub = None
                if k == "node + subscriber":
                    sub = start_subscriber(domain_id, [list(x) for x in node.topic_types()], 3600.0)
                    node.wait_for_subscribers(10.0)
                t0 = time.perf_counter()
                node.run()
                walls[k].append(time.perf_counter() - t0)
                summary = node.last_summary
                inside[k].append((walls[k][-1], summary["wall_time_s"] + summary["compile_s"]))
                publish[k].append(tuple(spent))
                if sub is not None:
                    sub.terminate()
                    sub.wait()
                node.destroy_node()
    rclpy.shutdown(context=ctx)
    bare = statistics.median(walls["bare solver"])
    print(f"scene {scene_path}, t_end = {t_end} s, {repeat} interleaved repeats (median wall s):")
    for k, v in walls.items():
        med = statistics.median(v)
        print(f"  {k:<20} {med:7.3f} s  ({med / bare:.3f} x bare)  runs: {', '.join(f'{x:.3f}' for x in v)}")
    for k in nodes:
        ratio = [n / b for n, b in zip(walls[k], walls["bare solver"])]
        print(f"{k}: wall over the bare solver's {100 * (statistics.median(ratio) - 1):+.1f} % "
              f"(per-repeat: {', '.join(f'{100 * (x - 1):+.1f}' for x in ratio)} %)")
    print("within each run, the time outside solver steps (measurements, messages, publishing, log, recording,")
    print("the node's loop) over the time inside them; less sensitive to other load on the machine:")
    for k, v in inside.items():
        r = [(w - s) / s for w, s in v]
        each = ", ".join(f"{100 * x:.1f}" for x in r)
        print(f"  {k:<20} {100 * statistics.median(r):5.1f} %  (per-repeat: {each} %)")
    print("of it, inside the publish calls (a subscriber on these 2 cores runs its callbacks in them):")
    for k in nodes:
        share = [sec / s for (_, sec), (_, s) in zip(publish[k], inside[k])]
        per = [1e6 * sec / max(n, 1) for n, sec in publish[k]]
        print(f"  {k:<20} {100 * statistics.median(share):5.1f} % of the steps' time, "
              f"{statistics.median(per):.0f} us a message ({publish[k][0][0]} messages a run)")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "_sub":
        return subscriber_main(int(argv[1]), argv[2], float(argv[3]))
    p = argparse.ArgumentParser(prog="python -m sph_ros.node.bench", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="what", required=True)
    o = sub.add_parser("overhead")
    o.add_argument("scene", nargs="?", default="config/wave_flume_deck_2d.yaml")
    o.add_argument("--t-end", type=float, default=2.0)
    o.add_argument("--repeat", type=int, default=3)
    c = sub.add_parser("cloud")
    c.add_argument("--points", type=int, nargs="+", default=[3168, 100_000])
    c.add_argument("--rate", type=float, default=0.0, help="publish rate (Hz); 0 = as fast as possible")
    c.add_argument("--seconds", type=float, default=5.0)
    for q in (o, c):
        q.add_argument("--domain-id", type=int, default=77)
    a = p.parse_args(argv)
    if a.what == "overhead":
        overhead(a.scene, a.t_end, a.repeat, a.domain_id)
    else:
        cloud(a.points, a.rate, a.seconds, a.domain_id)


if __name__ == "__main__":
    main()
