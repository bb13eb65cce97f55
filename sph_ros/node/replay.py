"""`sph-ros replay LOG [--rate R] [--loop] [--ros-args ...]`: republish a log onto its topics with its
original timing (scaled by R) and /clock; `sph-ros replay LOG --to-rerun OUT.rrd`: convert a log to a
Rerun recording.

LOG is a rosbag2 folder (metadata.yaml + .mcap) or a run folder holding one as log/. A log cut off by
a hard kill replays up to its last complete chunk (`sph-ros recover` rewrites it as a valid bag). The
CDR bytes are republished as they are (no decoding), each topic with the QoS the solver offers it
(io.topics: sensor-data for the particle cloud, latched for the scene and /tf_static). The command
topics the solver subscribes to are left out unless --include-commands, so that a replay beside a
running solver does not drive its paddle. The log's names are absolute: remap them with
`--ros-args -r /sph/particles:=/replay/particles`. If the log has no /clock, one is published at each
message's log time. Before it exits, each reliable subscriber has up to ACK_WAIT_S per topic to acknowledge
the last messages: a replay that closed its publishers at once lost the tail of a reliable topic now and
then (one run in three of tests/test_replay.py)."""
import signal
import sys
import time
from pathlib import Path

from ..io import topics as tp
from ..io.mcap_log import read_messages


ACK_WAIT_S = 5.0  # per publisher, at the end: what a reliable subscriber is given to acknowledge the tail


def add_arguments(p):
    p.add_argument("log", help="log folder (metadata.yaml + .mcap) or a run folder containing log/")
    p.add_argument("--rate", type=float, default=1.0, help="playback speed; 1 = the original timing (default)")
    p.add_argument("--loop", action="store_true", help="start again at the end, until interrupted")
    p.add_argument("--wait", type=float, default=1.0, metavar="S",
                   help="wait up to S wall seconds for a subscriber on every topic before playing (default 1)")
    p.add_argument("--include-commands", action="store_true",
                   help="republish the logged wavemaker commands too (they drive a solver listening on them)")
    p.add_argument("--to-rerun", metavar="OUT.rrd", help="write a Rerun recording instead of publishing")
    p.epilog = "ROS arguments follow --ros-args, e.g. --ros-args -r /sph/particles:=/replay/particles"


def log_folder(path):
    path = Path(path)
    if not (path / "metadata.yaml").is_file() and (path / "log" / "metadata.yaml").is_file():
        path = path / "log"
    if not list(path.glob("*.mcap")):
        raise FileNotFoundError(f"{path} holds no .mcap log")
    return path


def logged_topics(folder):
    """{topic: type} of every message in the log, in order of first appearance."""
    topics = {}
    for m in read_messages(folder):
        topics.setdefault(m.topic, m.type_name)
    return topics


def is_command(name):
    """Whether a logged topic is one the solver subscribes to (a wavemaker command)."""
    found = tp.match(name)
    return bool(found) and found[0].subscribed


def republish(folder, rate=1.0, loop=False, wait=1.0, domain_id=None, include_commands=False, ros_args=()):
    """Publish the log's messages at log time / rate; returns the number published."""
    from .. import ros_env

    ros_env.apply_defaults()
    import rclpy
    from rclpy.duration import Duration
    from rclpy.signals import SignalHandlerOptions

    from ..io import messages as msg
    from .ros_types import message_class, qos_for

    topics = {t: typ for t, typ in logged_topics(folder).items() if include_commands or not is_command(t)}
    clock_from_log = tp.CLOCK in topics
    ctx = rclpy.Context()
    rclpy.init(args=["sph_ros_replay", *ros_args], context=ctx, domain_id=domain_id,
               signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("sph_replay", context=ctx)
    pubs = {}
    for t, typ in {**topics, tp.CLOCK: msg.TYPES["clock"]}.items():
        try:
            pubs[t] = node.create_publisher(message_class(typ), t, qos_for(t))
        except ImportError:
            node.get_logger().info(f"{typ.split('/')[0]} is not installed: {t} is not replayed")
    stop = []
    old = {s: signal.signal(s, lambda signum, _f: stop.append(signum)) for s in (signal.SIGINT, signal.SIGTERM)}
    end = time.perf_counter() + wait
    while time.perf_counter() < end and not stop and not all(p.get_subscription_count() for p in pubs.values()):
        time.sleep(0.05)
    sent = 0
    try:
        while not stop:
            wall0, t0 = time.perf_counter(), None
            for m in read_messages(folder):
                if stop:
                    break
                if m.topic not in pubs:
                    continue
                t0 = m.log_time if t0 is None else t0
                delay = wall0 + (m.log_time - t0) * 1e-9 / rate - time.perf_counter()
                if delay > 0:
                    time.sleep(delay)
                if not clock_from_log:
                    pubs[tp.CLOCK].publish(msg.clock(m.log_time * 1e-9))
                pubs[m.topic].publish(m.data)
                sent += 1
            if not loop:
                break
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        if not stop:  # let the subscribers acknowledge the last reliable messages before the publishers go
            for p in pubs.values():
                p.wait_for_all_acked(Duration(seconds=ACK_WAIT_S))
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    return sent


def to_rerun(folder, out):
    """Write the log's messages that the registry mirrors (particles, scene, time series) to a Rerun
    recording with the shipped layout, on the sim_time timeline (the log time); returns
    {topic type: messages converted}."""
    from ..io import messages as msg
    from ..io.rerun_log import RerunLog

    counts = {}
    with RerunLog(path=out, app_id="sph_ros_replay") as rr:
        for m in read_messages(folder):
            found = tp.match(m.topic)
            if not found or found[0].mirror is None:
                continue
            topic, instance = found
            topic.mirror(rr, m.log_time * 1e-9, topic.unpack(msg.decode(m.type_name, m.data)), instance)
            counts[m.type_name] = counts.get(m.type_name, 0) + 1
    return counts


def main(args):
    try:
        folder = log_folder(args.log)
    except FileNotFoundError as e:
        print(f"sph-ros replay: {e}", file=sys.stderr)
        return 2
    if args.to_rerun:
        counts = to_rerun(folder, args.to_rerun)
        print(f"{args.to_rerun}: " + ", ".join(f"{n} {k}" for k, n in counts.items()))
        return 0
    if not args.rate > 0:
        print(f"sph-ros replay: --rate {args.rate!r}: expected a speed > 0", file=sys.stderr)
        return 2
    sent = republish(folder, args.rate, args.loop, args.wait, include_commands=args.include_commands,
                     ros_args=args.ros_args)
    print(f"replayed {sent} messages from {folder}")
    return 0
