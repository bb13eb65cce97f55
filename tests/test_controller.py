"""The example controller (one process) drives the solver's piston (another process) in lockstep:
the paddle follows the commanded sinusoid within the scene's limits and a gauge downstream sees the
wave it makes, as linear wavemaker theory says it should."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from sph_ros.io import messages as msg
from sph_ros.io import topics as tp
from sph_ros.io.mcap_log import read_messages
from sph_ros.measure.sampler import still_level
from sph_ros.scene import load_scene

pytestmark = pytest.mark.ros
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "config", "wave_flume_deck_2d.yaml")
T_END = 2.4
# the piston does nothing by itself: every motion comes from the controller's commands
OVERRIDES = ["resolution.dx=0.04", "wavemakers[0].script={kind: none}"]
STROKE, PERIOD, RAMP = 0.1, 1.2, 0.3
DOMAIN = 63


def commanded(t):
    """The controller's sine signal: X = tanh(t/ramp) S/2 sin(2 pi t/T)."""
    return np.tanh(t / RAMP) * 0.5 * STROKE * np.sin(2 * np.pi * t / PERIOD)


def piston_wave_height(stroke, period, depth, g=9.81):
    """Linear piston wavemaker theory: H/S = 2 (cosh 2kh - 1)/(sinh 2kh + 2kh), omega^2 = g k tanh kh
    (Dean & Dalrymple 1991, eq. 6.24)."""
    w = 2 * math.pi / period
    k = w * w / g
    for _ in range(100):
        k = w * w / (g * math.tanh(k * depth))
    kh2 = 2 * k * depth
    return stroke * 2 * (math.cosh(kh2) - 1) / (math.sinh(kh2) + kh2)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("controller")
    env = {**os.environ, "ROS_DOMAIN_ID": str(DOMAIN), "PYTHONPATH": ROOT, "RCUTILS_LOGGING_BUFFERED_STREAM": "0"}
    ctl_cmd = [sys.executable, "-m", "sph_ros.cli", "controller", "--ros-args", "-p", f"stroke:={STROKE}",
               "-p", f"period:={PERIOD}", "-p", f"ramp:={RAMP}", "-p", f"t_end:={T_END}"]
    node_cmd = [sys.executable, "-m", "sph_ros.cli", "solver", "--scene", SCENE, "--out", str(tmp / "run"),
                "--t-end", str(T_END)] + [a for o in OVERRIDES for a in ("--set", o)]
    node_cmd += ["--ros-args", "-p", "lockstep:=true", "-p", "lockstep_timeout:=30.0"]
    with open(tmp / "controller.txt", "w") as ctl_out, open(tmp / "solver.txt", "w") as node_out:
        ctl = subprocess.Popen(ctl_cmd, env=env, stdout=ctl_out, stderr=subprocess.STDOUT)
        node = subprocess.Popen(node_cmd, env=env, stdout=node_out, stderr=subprocess.STDOUT)
        try:
            code = node.wait(timeout=600)
            ctl.wait(timeout=60)
        finally:
            for p in (node, ctl):
                if p.poll() is None:
                    p.kill()
                    p.wait()
    log = (tmp / "solver.txt").read_text()
    assert code == 0, log
    messages = list(read_messages(tmp / "run" / "log"))
    return {"log": log, "messages": messages, "scene": load_scene(SCENE, OVERRIDES)}


def series(messages, topic):
    return [(m.log_time * 1e-9, msg.decode(m.type_name, m.data)) for m in messages if m.topic == topic]


def test_lockstep_answers_every_control_period(run):
    clocks = series(run["messages"], tp.CLOCK)
    commands = series(run["messages"], "/sph/wavemaker/piston/command")
    assert len(commands) >= len(clocks) - 1
    assert "lockstep: no command" not in run["log"]


def test_joint_state_follows_the_command_within_the_limits(run):
    lim = run["scene"]["wavemakers"][0]["limits"]
    js = series(run["messages"], "/sph/wavemaker/joint_states")
    t = np.array([s for s, _ in js])
    x = np.array([d.position[0] for _, d in js])
    u = np.array([d.velocity[0] for _, d in js])
    assert np.all(np.abs(x) <= lim["stroke"]) and np.all(np.abs(u) <= lim["velocity"] + 1e-9)
    # One control period (the sampling period) of latency: the paddle may lag the command by the
    # distance it travels in that time at its peak speed, A omega T_c.
    tc = run["scene"]["output"]["sample_every"]
    lag = 0.5 * STROKE * 2 * math.pi / PERIOD * tc
    assert np.max(np.abs(x - commanded(t))) <= lag
    assert np.max(np.abs(x)) >= 0.9 * 0.5 * STROKE  # the full stroke is reached (tanh ramp over 0.3 s)


def test_downstream_gauge_responds(run):
    scene = run["scene"]
    depth = scene["fluid"][0]["max"][1]
    x_gauge = next(g["x"] for g in scene["measurements"]["gauges"] if g["name"] == "g1")
    g1 = series(run["messages"], "/sph/gauges/g1")
    t = np.array([s for s, _ in g1])
    still = still_level(scene, next(g for g in scene["measurements"]["gauges"] if g["name"] == "g1"))
    eta = np.array([d.point.z for _, d in g1]) - still  # the gauge's point is on the surface
    height = piston_wave_height(STROKE, PERIOD, depth)
    # No disturbance outruns the shallow-water speed sqrt(g h): still water there before it arrives
    # (10 % of the linear amplitude allows for the coarse lattice's surface noise).
    arrival = (x_gauge - scene["wavemakers"][0]["x"]) / math.sqrt(9.81 * depth)
    assert np.max(np.abs(eta[t < arrival])) < 0.1 * 0.5 * height
    # After the group (c_g ~ 1.1 m/s here) has passed the gauge: at least a quarter of the linear
    # amplitude (the first waves are still building up), and no more than the linear height.
    late = np.max(np.abs(eta[t > T_END - PERIOD / 2]))
    assert 0.25 * 0.5 * height < late < height
