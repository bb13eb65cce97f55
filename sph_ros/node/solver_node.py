"""`sph-ros solver` / `ros2 run sph_ros solver`: the SPH co-simulation node, plain or managed.

The solver runs in the main thread; a multi-threaded executor serves the command subscriptions, the
parameter services and the sph/pause, sph/resume, sph/reset services (std_srvs/Trigger, in a
reentrant group, so calls made together wait side by side), and hands every request that touches
the run to the solver thread. Every message is built once as CDR by
sph_ros.simulation.Simulation from the topic registry (sph_ros.io.topics), published as those bytes
and logged, so the node and the headless `sph-ros run` share one pipeline and leave the same files.

- Names are relative (sph/particles, sph/pause, ...): `-r __ns:=/tank1` moves them all. /clock,
  /diagnostics and /tf_static stay global, as ROS expects.
- /clock carries simulated time at every sample and every message is stamped with it.
- Lockstep (-p lockstep:=true): the control period is the sampling period; at each sample the solver
  waits for one command on every wavemaker topic (lockstep_timeout wall seconds, then a warning).
- End of a run (t_end reached, or the run blew up): the episode's outputs are closed (a blow-up is
  first published on /diagnostics as an error); with exit_at_end the node exits (code 0 at t_end,
  1 after a blow-up), otherwise it stays up and sph/reset starts a new episode.
- sph/reset closes the current episode and starts the scene again at t = 0 (/clock jumps back, as
  in other robotics simulators); episode n >= 1 writes to <out_dir>/reset_<n>/.
- SIGINT, SIGTERM and SIGHUP close the log and the recording cleanly and exit with code 0.
- The managed node (`--managed`, a lifecycle node): configure loads the scene and opens an episode,
  activate steps it, deactivate pauses it, cleanup closes it; its parameters can change while it is
  unconfigured.
"""
import collections
import functools
import math
import queue
import signal
import threading
import time

from .. import ros_env

ros_env.apply_defaults()

from rcl_interfaces.msg import SetParametersResult  # noqa: E402
from rclpy.callback_groups import ReentrantCallbackGroup  # noqa: E402
from rclpy.qos import QoSProfile  # noqa: E402
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor  # noqa: E402
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.serialization import deserialize_message  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from ..core.solver import BlowUp  # noqa: E402
from ..io import messages as msg  # noqa: E402
from ..io import topics as tp  # noqa: E402
from ..scene import load_scene  # noqa: E402
from ..simulation import Simulation  # noqa: E402
from . import settings  # noqa: E402
from .commands import CommandInbox  # noqa: E402
from .ros_types import message_class, qos_profile  # noqa: E402

SERVICE_WAIT_S = 10.0
EXECUTOR_THREADS = 4  # service calls wait for the solver thread side by side
SERVICE_QOS = QoSProfile(depth=100)  # service requests kept while the callbacks are busy (rclpy default: 10)
CONFIGURE_WAIT_S = 300.0  # loading a scene may compile the Numba kernels
RTF_WARN = 0.9  # /diagnostics warns below this fraction of the real-time factor asked for


class Decimator:
    """Live publishing of each topic with a live rate (the registry's `rate`) at that rate: every
    k-th message, k = round(generated rate / asked rate), so the live rate divides the generated one."""

    def __init__(self, topics, sample_every, particles_every, live_rates):
        self.topics = topics
        self.count = {}
        self.update(sample_every, particles_every, live_rates)

    def update(self, sample_every, particles_every, live_rates):
        generated = {"sample": 1.0 / sample_every, "particles": 1.0 / particles_every}
        schedule = {t.rate: tp.SCHEDULE[t.source] for t in tp.REGISTRY if t.rate}
        self.every = {r: max(1, round(generated[schedule[r]] / asked)) if asked else 1
                      for r, asked in live_rates.items()}

    def due(self, name):
        rate = self.topics.by_name[name][0].rate
        if rate is None:
            return True
        n = self.count.get(name, 0)
        self.count[name] = n + 1
        return n % self.every[rate] == 0


class RateMonitor:
    """The real-time factor achieved over windows of at least `window` wall seconds: each reading
    gives the last complete window's (None before the first)."""

    def __init__(self, window=2.0):
        self.window = window
        self.restart()

    def restart(self):
        self.ref, self.value = None, None

    def read(self, sim_t):
        now = time.perf_counter()
        if self.ref is None or sim_t < self.ref[1]:
            self.ref = (now, sim_t)
        elif now - self.ref[0] >= self.window:
            self.value = (sim_t - self.ref[1]) / (now - self.ref[0])
            self.ref = (now, sim_t)
        return self.value


def rejection_key(value):
    """The counter a rejected command goes to (PistonDrive.command rejects non-finite values and
    targets beyond the stroke)."""
    return "not_finite" if not math.isfinite(value) else "outside_stroke"


class NodeSimulation(Simulation):
    """A Simulation whose /diagnostics and summary.json also carry what the node knows: the real-time
    factor asked and achieved, and the rejected commands by reason."""

    def __init__(self, node, *args, **kwargs):
        self.node = node
        super().__init__(*args, **kwargs)

    def stats(self):
        return self.node.amend_stats(self, super().stats())

    def summary(self):
        return {**super().summary(), "rejected_commands": dict(self.node.rejected)}


class SolverBase:
    """What the plain and the managed node share; mixed into rclpy's Node or LifecycleNode."""

    def _setup(self, read_only):
        settings.declare(self, read_only=read_only)
        self.add_pre_set_parameters_callback(settings.integers_as_doubles)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._requests = queue.Queue()
        self._wake = threading.Event()
        services = ReentrantCallbackGroup()  # a burst of calls waits side by side, not one behind the other
        for kind in ("pause", "resume", "reset"):  # keep every request of a burst: the default keeps 10
            self.create_service(Trigger, f"sph/{kind}", functools.partial(self._on_service, kind),
                                qos_profile=SERVICE_QOS, callback_group=services)
        self.cfg = None
        self.scene = None
        self.sim = None
        self.inbox = CommandInbox([])
        self.rejected = collections.Counter()
        self._rtf = RateMonitor()
        self._pubs, self._subs, self._latched = {}, [], {}
        self._live = False
        self._told_missing = set()
        self.episode = -1
        self.paused = False
        self.stop_reason = None
        self.exit_code = 0
        self._pace_ref = None
        self.last_summary = None

    # --- ROS callbacks (executor thread) ------------------------------------------------------------
    def _on_command(self, name, cdr):
        self.inbox.put(name, deserialize_message(cdr, Float64).data, cdr)

    def _on_service(self, kind, _request, response):
        response.success, response.message = self._request(kind, SERVICE_WAIT_S)
        return response

    def _request(self, kind, wait):
        """Have the solver thread run _do_<kind>; (ok, message)."""
        done, result = threading.Event(), {}
        self._requests.put((kind, done, result))
        self._wake.set()
        self.inbox.notify()
        if done.wait(wait):
            return result["ok"], result["message"]
        return False, f"the solver did not answer within {wait:g} s"

    def _on_set_parameters(self, parameters):
        """Run-time changes: real_time_factor and the rates apply at once; the rest only while no
        scene is loaded (the managed node, unconfigured; the plain node holds them read-only)."""
        for p in parameters:
            if p.name in settings.PARAMETERS and p.name not in settings.DYNAMIC and self.cfg is not None:
                return SetParametersResult(successful=False, reason=(
                    f"{p.name} is read when the scene is loaded; clean up the node (lifecycle) to change it"))
        for p in parameters:
            if p.name in settings.DYNAMIC and self.cfg is not None:
                self._apply(p.name, p.value)
        return SetParametersResult(successful=True)

    def _apply(self, name, value):
        self.cfg.apply(name, value)
        self._pace_ref = None
        self._rtf.restart()
        if self.sim is not None:
            self.sim.sample_every, self.sim.particles_every = self._periods()
            self._gate.update(*self._periods(), self.cfg.live_rates)

    def _periods(self):
        """(sample period, particle-frame period) of simulated time: the rates asked, else the scene's."""
        o = self.scene["output"]
        return (1.0 / self.cfg.sample_rate if self.cfg.sample_rate else o["sample_every"],
                1.0 / self.cfg.particles_rate if self.cfg.particles_rate else o["particles_every"])

    # --- the scene: topics, publishers, subscriptions -----------------------------------------------
    def _load(self):
        """Read the parameters, load the scene and create its publishers and subscriptions."""
        cfg = settings.read(self)
        scene = load_scene(cfg.scene, cfg.scene_overrides())
        if self.episode < 0 and (cfg.out_dir / "log").exists():
            raise settings.SettingsError(f"parameter out_dir = {str(cfg.out_dir)!r} already holds a log; "
                                         "choose another folder or remove it")
        self.cfg, self.scene = cfg, scene
        self.t_end = scene["time"]["t_end"]
        self.topics = tp.SceneTopics(scene, resolve=self.resolve_topic_name, frames=cfg.frames,
                                     diagnostic_name=f"sph_ros: {self.get_fully_qualified_name()}")
        for name, topic, instance in self.topics.published():
            try:
                cls = message_class(topic.type)
            except ImportError:
                package = topic.type.split("/")[0]
                if package not in self._told_missing:
                    self._told_missing.add(package)
                    self.get_logger().info(f"{package} is not installed (a pip-only ROS): {name} is written to "
                                           "the log but not published live")
                continue
            self._pubs[name] = self.create_publisher(cls, topic.name(instance), qos_profile(topic.qos))
            if topic.qos == "latched":
                self._latched[name] = None
        self.inbox = CommandInbox([i for _, _, i in self.topics.subscribed()])
        for name, topic, instance in self.topics.subscribed():
            self._subs.append(self.create_subscription(
                Float64, topic.name(instance), functools.partial(self._on_command, instance),
                qos_profile(topic.qos), raw=True))
        self.drive_topics = {i: n for n, _, i in self.topics.subscribed()}
        self.episode += 1  # a managed node configured again goes on counting episodes

    def _unload(self):
        for pub in self._pubs.values():
            self.destroy_publisher(pub)
        for sub in self._subs:
            self.destroy_subscription(sub)
        self._pubs, self._subs, self._latched = {}, [], {}
        self.cfg = self.scene = None

    def topic_types(self):
        """[(resolved name, ROS type)] of what the node publishes live (not the topics whose message
        package is missing here: those go to the log only)."""
        return [(n, t.type) for n, t, _ in self.topics.published() if n in self._pubs]

    # --- episodes -------------------------------------------------------------------------------------
    def _episode_dir(self):
        return self.cfg.out_dir if self.episode == 0 else self.cfg.out_dir / f"reset_{self.episode}"

    def _start_episode(self):
        self._counts = self.inbox.counts()
        sample_every, particles_every = self._periods()
        self._gate = Decimator(self.topics, sample_every, particles_every, self.cfg.live_rates)
        self._rtf.restart()
        self.sim = NodeSimulation(self, self.scene, self._episode_dir(), publish=self._publish,
                                  sample_every=sample_every, particles_every=particles_every,
                                  rerun_connect=self.cfg.rerun_connect or None, rerun_serve=self.cfg.rerun_serve,
                                  topics=self.topics, tune_threads=True)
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
            self.get_logger().info("run ended; the node stays up: sph/reset starts a new episode")

    # --- publishing (called by Simulation, solver thread) -------------------------------------------
    def _publish(self, name, cdr):
        if name in self._latched:
            self._latched[name] = cdr
        pub = self._pubs.get(name)
        if pub is None or not self._live:
            return
        failing = self.sim is not None and self.sim.status != "ok"
        if self._gate.due(name) or (failing and name == self.topics.name("diagnostics")):
            pub.publish(cdr)

    def _go_live(self):
        """Start publishing; latched topics get their message of this episode again."""
        self._live = True
        for name, cdr in self._latched.items():
            if cdr is not None:
                self._pubs[name].publish(cdr)

    def amend_stats(self, sim, stats):
        """The node's part of /diagnostics: real-time factor asked and achieved (over the last window of
        RateMonitor; a WARN below RTF_WARN of the asked one), rejected commands by reason."""
        asked = self.cfg.real_time_factor
        achieved = self._rtf.read(sim.t) if sim.compile_s is not None else None  # the first step compiles
        stats["real_time_factor_asked"] = asked
        stats["real_time_factor_recent"] = "n/a" if achieved is None else achieved
        stats["rejected_commands"] = sum(self.rejected.values())
        stats.update({f"rejected_commands.{k}": n for k, n in sorted(self.rejected.items())})
        if stats["status"] == "ok" and asked and achieved is not None and achieved < RTF_WARN * asked:
            stats["status"] = "warn"
            stats["message"] = (f"real-time factor {achieved:.3g}, below {100 * RTF_WARN:g} % of the "
                                f"{asked:g} asked for")
        return stats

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
        executor = MultiThreadedExecutor(num_threads=EXECUTOR_THREADS, context=self.context)
        executor.add_node(self)
        spinner = threading.Thread(target=self._spin, args=(executor,), daemon=True)
        spinner.start()
        handlers = {}
        if threading.current_thread() is threading.main_thread():
            handlers = {s: signal.signal(s, self._on_signal) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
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
        ended = sim.t >= self.t_end - 1e-12
        # lockstep: the commands for the next control period; none is awaited past t_end, where no step
        # follows (a controller that exits at t_end may never send it, and the run would wait out the timeout)
        if counts is not None and self.drives and len(sim.records) > samples and not ended:
            self._await_commands(counts)
        self._pace()
        if ended:
            self._finish("ok", "")

    def _apply_commands(self):
        sim = self.sim
        for name, value, cdr in self.inbox.take():
            topic = self.drive_topics[name]
            sim.outputs.write(topic, sim.t, cdr, value)
            reason = self.drives[name].command(value, sim.t)
            if reason:
                self.rejected[rejection_key(value)] += 1
                counts = ", ".join(f"{n} {k.replace('_', ' ')}" for k, n in sorted(self.rejected.items()))
                self.get_logger().warning(
                    f"{topic} rejected at t = {sim.t:.4g} s: {reason}; the paddle keeps its previous target "
                    f"({sum(self.rejected.values())} rejected so far: {counts})", throttle_duration_sec=1.0)

    def _controller_ready(self):
        """Lockstep start: wait for a controller on every command topic and a /clock subscriber, then
        send it the current time again (the first /clock may have gone out before it was matched)."""
        clock = self._pubs[self.topics.name("clock")]
        ready = clock.get_subscription_count() > 0 and all(
            self.count_publishers(self.drive_topics[n]) > 0 for n in self.drives)
        if not ready:
            self.get_logger().info("lockstep: waiting for a controller on "
                                   + ", ".join(self.drive_topics[n] for n in self.drives), throttle_duration_sec=5.0)
            self._wake.wait(0.05)
            self._wake.clear()
            return False
        self._handshake = False
        clock.publish(msg.clock(self.sim.t))
        self._await_commands(self._counts)
        return True

    def _await_commands(self, counts):
        late = self.inbox.wait_after(counts, self.cfg.lockstep_timeout,
                                     wake=lambda: self.stop_reason is not None or not self._requests.empty())
        if late and self.stop_reason is None and self._requests.empty():
            self.get_logger().warning(
                f"lockstep: no command on {', '.join(self.drive_topics[n] for n in late)} within "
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

    # --- requests (served in the solver thread) -------------------------------------------------------
    def _serve_requests(self):
        """Run the queued requests in order; reset requests that queued up while one waited are served by
        that one reset (a burst of sph/reset calls starts one new episode, and every caller is answered)."""
        while not self._requests.empty():
            kind, done, result = self._requests.get()
            joined = []
            if kind == "reset":
                pending = []
                while not self._requests.empty():
                    pending.append(self._requests.get())
                joined = [r for r in pending if r[0] == "reset"]
                for r in pending:
                    if r[0] != "reset":
                        self._requests.put(r)  # served after the reset, in their order
            try:
                result["ok"], result["message"] = getattr(self, f"_do_{kind}")()
            except Exception as e:  # a bad scene or parameter at configure: the caller says why
                result["ok"], result["message"] = False, f"{type(e).__name__}: {e}"
            done.set()
            for _, other_done, other in joined:
                other["ok"], other["message"] = result["ok"], result["message"] + " (one reset for calls made together)"
                other_done.set()

    def _answer_pending(self, message):
        while not self._requests.empty():
            _, done, result = self._requests.get()
            result["ok"], result["message"] = False, message
            done.set()

    def _do_pause(self):
        if self.sim is None:
            return False, "no episode is running; sph/reset starts a new one"
        self.paused = True
        return True, f"paused at t = {self.sim.t:.6g} s"

    def _do_resume(self):
        if self.sim is None:
            return False, "no episode is running; sph/reset starts a new one"
        if not self._live:
            return False, "the node is inactive; activate it"
        self.paused, self._pace_ref = False, None
        self._rtf.restart()
        return True, f"resumed at t = {self.sim.t:.6g} s"

    def _do_reset(self):
        if self.cfg is None:
            return False, "no scene is loaded; configure the node first"
        if self.sim is not None:
            self._end_episode("interrupted", "reset by sph/reset")
        self.episode += 1
        self._start_episode()
        if self._live:
            self._go_live()
        return True, f"reset to t = 0; episode {self.episode} writes {self._episode_dir()}" + \
            (" (paused)" if self.paused else "")

    @staticmethod
    def overrides(**values):
        """parameter_overrides for SolverNode(...) from keyword values (rates__sample for rates.sample)."""
        return settings.parameter_list(**values)


class SolverNode(SolverBase, Node):
    """The plain node: loads its scene and starts stepping when it is built; parameters other than
    real_time_factor and the rates are read-only."""

    def __init__(self, **node_kwargs):
        Node.__init__(self, "sph_solver", **node_kwargs)
        self._setup(read_only=True)
        self._load()
        self._start_episode()
        self._go_live()


class ManagedSolverNode(SolverBase, LifecycleNode):
    """The lifecycle node: configure loads the scene and opens an episode (paused), activate steps it,
    deactivate pauses it, cleanup closes the episode, shutdown ends the process."""

    def __init__(self, **node_kwargs):
        LifecycleNode.__init__(self, "sph_solver", **node_kwargs)
        self._setup(read_only=False)
        self.paused = True

    def _transition(self, kind, wait=SERVICE_WAIT_S):
        ok, message = self._request(kind, wait)
        (self.get_logger().info if ok else self.get_logger().error)(f"{kind}: {message}")
        return TransitionCallbackReturn.SUCCESS if ok else TransitionCallbackReturn.FAILURE

    def on_configure(self, state):
        return self._transition("configure", CONFIGURE_WAIT_S)

    def on_activate(self, state):
        return self._transition("activate")

    def on_deactivate(self, state):
        return self._transition("deactivate")

    def on_cleanup(self, state):
        return self._transition("cleanup")

    def on_shutdown(self, state):
        self.stop_reason = "shut down (lifecycle)"
        self._wake.set()
        return TransitionCallbackReturn.SUCCESS

    def _do_configure(self):
        self._load()
        self._start_episode()
        return True, f"scene {self.scene['name']} loaded; episode {self.episode} paused at t = 0"

    def _do_activate(self):
        self._go_live()
        self.paused, self._pace_ref = False, None
        self._rtf.restart()
        return True, "stepping"

    def _do_deactivate(self):
        self._live = False
        self.paused = True
        return True, "paused" + (f" at t = {self.sim.t:.6g} s" if self.sim is not None else "")

    def _do_cleanup(self):
        if self.sim is not None:
            self._end_episode("interrupted", "cleaned up (lifecycle)")
        self._unload()
        return True, "episode closed"
