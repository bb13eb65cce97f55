"""Two solvers side by side in one domain, in /tank1 and /tank2: each has its own topics, services,
frames and log, and nothing crosses. tank1 owns /clock; tank2's is remapped to /tank2/clock, as the
README says for two sim-time solvers in one domain."""
import os
import signal
import subprocess
import sys

import pytest

from sph_ros import ros_env

ros_env.apply_defaults()

from sph_ros.io import messages as msg  # noqa: E402
from sph_ros.io.mcap_log import read_messages  # noqa: E402

pytestmark = pytest.mark.ros
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "config", "wave_flume_deck_2d.yaml")
DOMAIN = 64
TANKS = {"tank1": [], "tank2": ["-r", "/clock:=/tank2/clock", "-p", "frames.prefix:=tank2/"]}


def stamp(t):
    return t.sec + 1e-9 * t.nanosec


@pytest.fixture(scope="module")
def tanks(tmp_path_factory):
    from sph_ros.node.listener import Listener

    tmp = tmp_path_factory.mktemp("namespaces")
    env = {**os.environ, "ROS_DOMAIN_ID": str(DOMAIN), "PYTHONPATH": ROOT}
    procs = {}
    for name, extra in TANKS.items():
        cmd = [sys.executable, "-m", "sph_ros.cli", "solver", "--scene", SCENE, "--out", str(tmp / name),
               "--set", "resolution.dx=0.05", "--t-end", "600", "--ros-args", "-r", f"__ns:=/{name}",
               "-p", "real_time_factor:=1.0", *extra]
        procs[name] = subprocess.Popen(cmd, env=env, stdout=open(tmp / f"{name}.txt", "w"), stderr=subprocess.STDOUT)
    listener = Listener(DOMAIN)
    topics = {"/clock": "clock", "/tank2/clock": "clock", "/diagnostics": "diagnostic_array"}
    for name in TANKS:
        topics.update({f"/{name}/sph/gauges/g1": "point_stamped", f"/{name}/sph/structures/deck/wrench": "wrench_stamped"})
    for topic, kind in topics.items():
        listener.subscribe(topic, msg.TYPES[kind])
    try:
        listener.wait_until(lambda: all(listener.messages(t) for t in topics), 120, "a message on every topic")
        yield {"procs": procs, "listener": listener, "out": tmp}
    finally:
        listener.close()
        for p in procs.values():
            if p.poll() is None:
                p.kill()
                p.wait()


def solver_statuses(listener, tank):
    """{key: value} of every /diagnostics status of one tank's solver."""
    out = []
    for d in listener.messages("/diagnostics"):
        for s in msg.decode(msg.TYPES["diagnostic_array"], d).status:
            if s.name == f"sph_ros: /{tank}/sph_solver":
                out.append({v.key: v.value for v in s.values})
    return out


def test_each_tank_has_its_own_names(tanks):
    listener = tanks["listener"]
    listener.wait_until(lambda: {"/tank1/sph/particles", "/tank2/sph/particles"} <= set(listener.topic_types()), 30,
                        "both clouds in the graph")
    names = set(listener.topic_types())
    assert not [n for n in names if n.startswith("/sph/")]  # nothing left in the root namespace
    for tank in TANKS:
        assert {f"/{tank}/sph/scene", f"/{tank}/sph/pressure/bed_g2", f"/{tank}/sph/wavemaker/piston/command"} <= names
    services = dict(listener.node.get_service_names_and_types())
    for tank in TANKS:
        for kind in ("pause", "resume", "reset"):
            assert services[f"/{tank}/sph/{kind}"] == ["std_srvs/srv/Trigger"]
    assert msg.decode(msg.TYPES["wrench_stamped"],
                      listener.messages("/tank2/sph/structures/deck/wrench")[0]).header.frame_id == "tank2/deck"


def test_clocks_and_commands_do_not_cross(tanks):
    listener = tanks["listener"]
    from std_msgs.msg import Float64

    pub = listener.publisher("/tank1/sph/wavemaker/piston/command", msg.TYPES["float64"])
    listener.wait_until(lambda: pub.get_subscription_count() == 1, 30, "tank1 (only) subscribed to its command")
    pub.publish(Float64(data=float("nan")))
    listener.wait_until(lambda: any(s.get("rejected_commands") == "1" for s in solver_statuses(listener, "tank1")), 60,
                        "tank1 counting the rejected command")
    assert all(s["rejected_commands"] == "0" for s in solver_statuses(listener, "tank2"))
    ok, text = listener.call("/tank1/sph/pause")  # tank1 stops; tank2 goes on with its own clock
    assert ok, text
    n1, n2 = len(listener.messages("/clock")), len(listener.messages("/tank2/clock"))
    listener.wait_until(lambda: len(listener.messages("/tank2/clock")) > n2 + 20, 60, "tank2's clock going on")
    assert len(listener.messages("/clock")) <= n1 + 5  # at most what was on its way when the pause was answered
    for topic in ("/clock", "/tank2/clock"):  # one owner each: never backwards
        times = [stamp(msg.decode(msg.TYPES["clock"], d).clock) for d in listener.messages(topic)]
        assert times == sorted(times), topic
    assert listener.call("/tank1/sph/resume")[0]


def test_a_burst_of_resets_is_answered(tanks):
    """Twenty sph/reset calls at once: every caller gets an answer; calls that wait together share one
    reset (so the burst does not queue twenty episodes one behind the other)."""
    from std_srvs.srv import Trigger

    listener = tanks["listener"]
    clients = [listener.node.create_client(Trigger, "/tank1/sph/reset") for _ in range(20)]
    try:
        assert all(c.wait_for_service(timeout_sec=30.0) for c in clients)
        futures = [c.call_async(Trigger.Request()) for c in clients]
        listener.wait_until(lambda: all(f.done() for f in futures), 60, "an answer to every reset")
        answers = [f.result() for f in futures]
        assert all(a.success for a in answers), [a.message for a in answers if not a.success]
        episodes = {a.message.split("episode ")[1].split(" ")[0] for a in answers}
        assert len(episodes) < 20  # calls made together were served by one reset
    finally:
        for c in clients:
            listener.node.destroy_client(c)


def test_each_log_holds_its_own_tank(tanks):
    # SIGHUP (a closed terminal) ends a node as SIGTERM does: a clean log and exit code 0
    for (name, proc), sig in zip(tanks["procs"].items(), (signal.SIGTERM, signal.SIGHUP)):
        proc.send_signal(sig)
        assert proc.wait(timeout=60) == 0, (tanks["out"] / f"{name}.txt").read_text()
    for name in TANKS:
        topics = {m.topic for m in read_messages(tanks["out"] / name / "log")}
        other = "tank2" if name == "tank1" else "tank1"
        assert f"/{name}/sph/particles" in topics and not [t for t in topics if other in t]
        assert ("/clock" in topics) == (name == "tank1") and ("/tank2/clock" in topics) == (name == "tank2")
