"""The managed (lifecycle) solver node: configure loads the scene, activate steps, deactivate pauses,
cleanup closes the episode; parameters change only while it is unconfigured."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from sph_ros import ros_env

ros_env.apply_defaults()

from sph_ros.io import messages as msg  # noqa: E402

pytestmark = pytest.mark.ros
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "config", "wave_flume_deck_2d.yaml")
DOMAIN = 65
TRANSITIONS = {"configure": 1, "cleanup": 2, "activate": 3, "deactivate": 4}


def test_lifecycle(tmp_path):
    from lifecycle_msgs.srv import ChangeState, GetState
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    from sph_ros.node.listener import Listener

    env = {**os.environ, "ROS_DOMAIN_ID": str(DOMAIN), "PYTHONPATH": ROOT}
    cmd = [sys.executable, "-m", "sph_ros.cli", "solver", "--managed", "--scene", SCENE, "--out", str(tmp_path / "run"),
           "--set", "resolution.dx=0.05", "--t-end", "600", "--ros-args", "-p", "real_time_factor:=1.0"]
    proc = subprocess.Popen(cmd, env=env, stdout=open(tmp_path / "solver.txt", "w"), stderr=subprocess.STDOUT)
    listener = Listener(DOMAIN)
    try:
        listener.subscribe("/clock", msg.TYPES["clock"])
        node = listener.node

        def call(client, request, timeout=120):
            assert client.wait_for_service(timeout_sec=60)
            future = client.call_async(request)
            listener.wait_until(future.done, timeout, "an answer")
            return future.result()

        change = node.create_client(ChangeState, "/sph_solver/change_state")
        state = node.create_client(GetState, "/sph_solver/get_state")
        params = AsyncParameterClient(node, "/sph_solver")
        assert params.wait_for_services(timeout_sec=60)

        def set_param(p):
            future = params.set_parameters([p])
            listener.wait_until(future.done, 30, "a parameter answer")
            return future.result().results[0]

        def transition(name):
            request = ChangeState.Request()
            request.transition.id = TRANSITIONS[name]
            assert call(change, request).success, name

        assert call(state, GetState.Request()).current_state.label == "unconfigured"
        assert not (tmp_path / "run").exists()
        assert set_param(Parameter("t_end", value=600.0)).successful  # unconfigured: anything may change
        transition("configure")
        assert call(state, GetState.Request()).current_state.label == "inactive"
        refused = set_param(Parameter("t_end", value=5.0))
        assert not refused.successful and "clean up" in refused.reason
        assert set_param(Parameter("real_time_factor", value=2.0)).successful  # a run-time parameter
        time.sleep(1.0)
        assert not listener.messages("/clock")  # inactive: nothing stepped, nothing published
        transition("activate")
        listener.wait_until(lambda: len(listener.messages("/clock")) > 10, 60, "the clock while active")
        transition("deactivate")
        time.sleep(0.5)
        n = len(listener.messages("/clock"))
        time.sleep(1.0)
        assert len(listener.messages("/clock")) == n
        transition("cleanup")
        summary = json.loads((tmp_path / "run" / "summary.json").read_text())
        assert summary["verdict"] == "interrupted" and summary["sim_time_s"] > 0
        assert call(state, GetState.Request()).current_state.label == "unconfigured"
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=60) == 0, (tmp_path / "solver.txt").read_text()
    finally:
        listener.close()
        if proc.poll() is None:
            proc.kill()
            proc.wait()
