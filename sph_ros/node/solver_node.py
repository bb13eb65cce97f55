"""`sph-ros solver` / `ros2 run sph_ros solver`: the SPH co-simulation node.

The solver runs in the main thread; an executor thread serves the command subscriptions and the
/sph/pause, /sph/resume, /sph/reset services (std_srvs/Trigger). Every message is built once as CDR
by sph_ros.simulation.Simulation, published as those bytes and logged, so the node and the headless
`sph-ros run` share one pipeline and leave the same files (log/, recording.rrd, summary.json).

- /clock carries simulated time at every sample and every message is stamped with it.
- Lockstep (-p lockstep:=true): the control period is the sampling period; at each sample the solver
  waits for one command on every wavemaker topic (lockstep_timeout wall seconds, then a warning).
- End of a run (t_end reached, or the run blew up): the episode's outputs are closed (a blow-up is
  first published on /diagnostics as an error); with exit_at_end the node exits (code 0 at t_end,
  1 after a blow-up), otherwise it stays up and /sph/reset starts a new episode.
- /sph/reset closes the current episode and starts the scene again at t = 0 (/clock jumps back, as
  in other robotics simulators); episode n >= 1 writes to <out_dir>/reset_<n>/.
- SIGINT and SIGTERM close the log and the recording cleanly and exit with code 0.
"""
import functools
import queue
import signal
import sys
import threading
import time
from pathlib import Path

from .. import ros_env

ros_env.apply_defaults()

from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.serialization import deserialize_message  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from ..core.solver import BlowUp  # noqa: E402
from ..io import messages as msg  # noqa: E402
from ..io import topics as tp  # noqa: E402
from ..scene import load_scene  # noqa: E402
from .. import paths  # noqa: E402
from ..simulation import Simulation  # noqa: E402
from . import settings  # noqa: E402
from .commands import CommandInbox  # noqa: E402
from .ros_types import RELIABLE, message_class, qos_for  # noqa: E402

SERVICE_WAIT_S = 10.0


class Decimator:
    """Live publishing of each measurement topic at its own rate: every k-th message it is given,
    k = round(generated rate / asked rate), so the live rate divides the sampling rate exactly."""

    def __init__(self, scene, live_rates):
        o = scene["output"]
        generated = {"diagnostics": 1.0 / o["particles_every"]}
        generated.update(dict.fromkeys(("gauges", "probes", "wrenches", "joint_states"), 1.0 / o["sample_every"]))
        self.every = {g: max(1, round(generated[g] / r)) if r else 1 for g, r in live_rates.items()}
        self.count = {}

    @staticmethod
    def group(topic):
        if topic.startswith("/sph/gauges/"):
            return "gauges"
        if topic.startswith("/sph/probes/"):
            return "probes"
        if topic.startswith("/sph/structures/"):
            return "wrenches"
        return {tp.JOINTS: "joint_states", tp.DIAGNOSTICS: "diagnostics"}.get(topic)

    def due(self, topic):
        g = self.group(topic)
        if g is None:
            return True
        n = self.count.get(topic, 0)
        self.count[topic] = n + 1
        return n % self.every[g] == 0


class SolverNode(Node):
    def __init__(self, **node_kwargs):
        super().__init__("sph_solver", **node_kwargs)
        settings.declare(self)
        self.cfg = settings.read(self, paths.default_scene())
        self.scene = load_scene(self.cfg.scene, self.cfg.scene_overrides())
        if (self.cfg.out_dir / "log").exists():
            raise settings.SettingsError(f"parameter out_dir = {str(self.cfg.out_dir)!r} already holds a log; "
                                         "choose another folder or remove it")
        self.t_end = self.scene["time"]["t_end"]
        self.topics = tp.published_topics(self.scene)
        self._pubs = {t: self.create_publisher(message_class(typ), t, qos_for(t)) for t, typ in self.topics}
        self._gate = Decimator(self.scene, self.cfg.live_rates)
        names = [w["name"] for w in self.scene["wavemakers"]]
        self.inbox = CommandInbox(names)
        for name in names:
            self.create_subscription(Float64, tp.command_topic(name), functools.partial(self._on_command, name),
                                     RELIABLE, raw=True)
        self._requests = queue.Queue()
        self._wake = threading.Event()
        for kind in ("pause", "resume", "reset"):
            self.create_service(Trigger, f"/sph/{kind}", functools.partial(self._on_service, kind))
        self.rejected = 0
        self.episode = 0
        self.paused = False
        self.stop_reason = None
        self.exit_code = 0
        self._pace_ref = None
        self.sim = None
        self._start_episode()

    # --- ROS callbacks (executor thread) ------------------------------------------------------------
    def _on_command(self, name, cdr):
        self.inbox.put(name, deserialize_message(cdr, Float64).data, cdr)

    def _on_service(self, kind, _request, response):
        done, result = threading.Event(), {}
        self._requests.put((kind, done, result))
        self._wake.set()
        self.inbox.notify()
        if done.wait(SERVICE_WAIT_S):
            response.success, response.message = result["ok"], result["message"]
        else:
            response.success, response.message = False, f"the solver did not answer within {SERVICE_WAIT_S:g} s"
        return response

    # --- episodes -------------------------------------------------------------------------------------
    def _episode_dir(self):
        return self.cfg.out_dir if self.episode == 0 else self.cfg.out_dir / f"reset_{self.episode}"

    def _start_episode(self):
        self._counts = self.inbox.counts()
        self.sim = Simulation(self.scene, self._episode_dir(), publish=self._publish,
                              rerun_connect=self.cfg.rerun_connect or None, rerun_serve=self.cfg.rerun_serve,
                              extra_topics=tp.command_topics(self.scene))
        self.drives = {d.name: d for d in self.sim.setup.drives}
        self._pace_ref = None
        self._handshake = self.cfg.lockstep and bool(self.drives)
        self.get_logger().info(
            f"scene {self.scene['name']}: {self.sim.solver.n_fluid} fluid + {self.sim.solver.n_boundary} boundary "
            f"particles, t_end = {self.t_end:g} s, writing {self._episode_dir()}"
            + (", lockstep" if self.cfg.lockstep else ""))

    def _end_episode(self, status, reason):
        summary = self.last_summary = self.sim.close(status if status != "ok" else None, reason)
        self.sim = None
        self.get_logger().info(f"episode {self.episode} closed at t = {summary['sim_time_s']:.4g} s after "
                               f"{summary['steps']} steps: {summary['verdict']}" + (f" ({reason})" if reason else ""))
        return summary

    def _finish(self, status, reason):
        """t_end reached or the run blew up."""
        self._end_episode(status, reason)
        self.exit_code = 0 if status == "ok" else 1
        if self.cfg.exit_at_end:
            self.stop_reason = "end of run"
        else:
            self.get_logger().info("run ended; the node stays up: /sph/reset starts a new episode")

    # --- publishing (called by Simulation, solver thread) -------------------------------------------
    def _publish(self, topic, cdr):
        failing = self.sim is not None and self.sim.status != "ok"
        if self._gate.due(topic) or (failing and topic == tp.DIAGNOSTICS):
            self._pubs[topic].publish(cdr)

    def wait_for_subscribers(self, timeout):
        """Until every published topic has a subscriber (True) or the timeout (False)."""
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            if all(p.get_subscription_count() > 0 for p in self._pubs.values()):
                return True
            time.sleep(0.05)
        return False

    # --- the solver loop (main thread) ----------------------------------------------------------------
    def run(self):
        """Step until the end of the run or a stop signal; returns the exit code."""
        executor = SingleThreadedExecutor(context=self.context)
        executor.add_node(self)
        spinner = threading.Thread(target=self._spin, args=(executor,), daemon=True)
        spinner.start()
        handlers = {}
        if threading.current_thread() is threading.main_thread():
            handlers = {s: signal.signal(s, self._on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            while self.stop_reason is None:
                self._serve_requests()
                if self.sim is None or self.paused:
                    self._wake.wait(0.1)
                    self._wake.clear()
                    continue
                if self._handshake and not self._controller_ready():
                    continue
                self._advance()
            if self.sim is not None:
                self._end_episode("interrupted", self.stop_reason)
        except BaseException as e:  # a bug or a KeyboardInterrupt: still close the log, then re-raise
            if self.sim is not None:
                self._end_episode("failed", f"{type(e).__name__}: {e}")
            raise
        finally:
            for s, h in handlers.items():
                signal.signal(s, h)
            executor.shutdown(timeout_sec=2.0)
            spinner.join(timeout=10.0)  # out of rclpy before the node and the context go: a daemon thread
            # still inside spin() at interpreter exit aborts the process ("terminate called ...")
            self._answer_pending("the node is shutting down")
        return self.exit_code

    @staticmethod
    def _spin(executor):
        try:
            executor.spin()
        except ExternalShutdownException:
            pass

    def _on_signal(self, signum, _frame):
        self.stop_reason = f"interrupted by {signal.Signals(signum).name}"
        self._wake.set()

    def _advance(self):
        sim = self.sim
        self._apply_commands()
        counts = self.inbox.counts() if self.cfg.lockstep else None
        samples = len(sim.records)
        try:
            sim.step()
        except BlowUp as e:
            self.get_logger().error(f"the run blew up: {e}")
            self._finish("unstable", str(e))
            return
        except OSError as e:
            self.get_logger().error(f"writing outputs failed: {e}")
            self._finish("failed", f"writing outputs: {e}")
            return
        if counts is not None and self.drives and len(sim.records) > samples:
            self._await_commands(counts)
        self._pace()
        if sim.t >= self.t_end - 1e-12:
            self._finish("ok", "")

    def _apply_commands(self):
        sim = self.sim
        for name, value, cdr in self.inbox.take():
            sim.outputs.write(tp.command_topic(name), sim.t, cdr)
            reason = self.drives[name].command(value, sim.t)
            if reason:
                self.rejected += 1
                self.get_logger().warning(
                    f"{tp.command_topic(name)} rejected at t = {sim.t:.4g} s: {reason}; the paddle keeps its "
                    f"previous target ({self.rejected} rejected so far)", throttle_duration_sec=2.0)

    def _controller_ready(self):
        """Lockstep start: wait for a controller on every command topic and a /clock subscriber, then
        send it the current time again (the first /clock may have gone out before it was matched)."""
        ready = (self._pubs[tp.CLOCK].get_subscription_count() > 0
                 and all(self.count_publishers(tp.command_topic(n)) > 0 for n in self.drives))
        if not ready:
            self.get_logger().info("lockstep: waiting for a controller on "
                                   + ", ".join(tp.command_topic(n) for n in self.drives), throttle_duration_sec=5.0)
            self._wake.wait(0.05)
            self._wake.clear()
            return False
        self._handshake = False
        counts = self._counts
        self._pubs[tp.CLOCK].publish(msg.clock(self.sim.t))
        self._await_commands(counts)
        return True

    def _await_commands(self, counts):
        late = self.inbox.wait_after(counts, self.cfg.lockstep_timeout,
                                     wake=lambda: self.stop_reason is not None or not self._requests.empty())
        if late and self.stop_reason is None and self._requests.empty():
            self.get_logger().warning(
                f"lockstep: no command on {', '.join(tp.command_topic(n) for n in late)} within "
                f"{self.cfg.lockstep_timeout:g} s for the control period at t = {self.sim.t:.4g} s; stepping on "
                "with the last target", throttle_duration_sec=5.0)

    def _pace(self):
        rtf = self.cfg.real_time_factor
        if not rtf:
            return
        now = time.perf_counter()
        if self._pace_ref is None:
            self._pace_ref = (now, self.sim.t)
            return
        due = self._pace_ref[0] + (self.sim.t - self._pace_ref[1]) / rtf
        if due > now:
            time.sleep(due - now)
        elif now - due > 1.0:  # running behind by more than a second: no burst to catch up
            self._pace_ref = (now, self.sim.t)

    # --- services (served in the solver thread) -----------------------------------------------------
    def _serve_requests(self):
        while not self._requests.empty():
            kind, done, result = self._requests.get()
            result["ok"], result["message"] = getattr(self, f"_do_{kind}")()
            done.set()

    def _answer_pending(self, message):
        while not self._requests.empty():
            _, done, result = self._requests.get()
            result["ok"], result["message"] = False, message
            done.set()

    def _do_pause(self):
        if self.sim is None:
            return False, "the run has ended; /sph/reset starts a new episode"
        self.paused = True
        return True, f"paused at t = {self.sim.t:.6g} s"

    def _do_resume(self):
        if self.sim is None:
            return False, "the run has ended; /sph/reset starts a new episode"
        self.paused, self._pace_ref = False, None
        return True, f"resumed at t = {self.sim.t:.6g} s"

    def _do_reset(self):
        if self.sim is not None:
            self._end_episode("interrupted", "reset by /sph/reset")
        self.episode += 1
        self._start_episode()
        return True, f"reset to t = 0; episode {self.episode} writes {self._episode_dir()}" + \
            (" (paused)" if self.paused else "")

    @staticmethod
    def overrides(**values):
        """parameter_overrides for SolverNode(...) from keyword values (rates__sample for rates.sample)."""
        return settings.parameter_list(**values)
