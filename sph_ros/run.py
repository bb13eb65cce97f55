"""`sph-ros run SCENE`: the headless batch run, with no ROS graph."""
import signal
import sys
import threading
import time

from .core.solver import BlowUp
from .scene import SceneError, load_scene
from .simulation import Simulation


def add_arguments(p):
    p.add_argument("scene", help="scene file (YAML), e.g. config/wave_flume_deck_2d.yaml")
    p.add_argument("--out", default=None, help="output folder (default: runs/<scene name>)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene field, e.g. --set physics.alpha=0.02 (validated like the file)")
    p.add_argument("--t-end", type=float, default=None, help="simulated seconds to run (overrides time.t_end)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


class _Progress:
    def __init__(self, t_end, enabled):
        self.t_end, self.enabled = t_end, enabled and sys.stderr.isatty() or enabled == "always"
        self.last = 0.0

    def update(self, sim, force=False):
        now = time.perf_counter()
        if not self.enabled or (now - self.last < 0.5 and not force):
            return
        self.last = now
        st = sim.stats()
        frac = min(sim.t / self.t_end, 1.0)
        eta = (self.t_end - sim.t) / max(st["real_time_factor"], 1e-12)
        bar = "#" * int(30 * frac)
        sys.stderr.write(f"\r[{bar:<30}] t = {sim.t:.3f}/{self.t_end:g} s  {st['steps_per_s']:.0f} steps/s  "
                         f"ETA {eta:.0f} s ")
        sys.stderr.flush()


def run(scene_path, out=None, overrides=(), t_end=None, progress=True):
    """Run a scene headless; returns the summary dict. Raises SceneError before writing anything."""
    overrides = list(overrides) + ([f"time.t_end={t_end}"] if t_end is not None else [])
    scene = load_scene(scene_path, overrides)
    sim = Simulation(scene, out or f"runs/{scene['name']}")
    stop = {}

    def on_signal(signum, _frame):
        stop["reason"] = f"interrupted by {signal.Signals(signum).name}"

    # Signal handlers can only be installed from the main thread (a Dask worker runs this in another).
    main_thread = threading.current_thread() is threading.main_thread()
    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)} if main_thread else {}
    bar = _Progress(scene["time"]["t_end"], progress)
    status, reason = "ok", ""
    try:
        while sim.t < scene["time"]["t_end"] - 1e-12 and not stop:
            sim.step()
            bar.update(sim)
        if stop:
            status, reason = "interrupted", stop["reason"]
    except BlowUp as e:
        status, reason = "unstable", str(e)
    except OSError as e:
        status, reason = "failed", f"writing outputs: {e}"
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        bar.update(sim, force=True)
        if bar.enabled:
            sys.stderr.write("\n")
    return sim.close(status if status != "ok" else None, reason)


def main(args):
    try:
        summary = run(args.scene, args.out, args.set, args.t_end, progress=not args.quiet)
    except SceneError as e:
        print(f"sph-ros: {e}", file=sys.stderr)
        return 2
    c = summary["compile_s"] or 0.0
    print(f"{summary['scene']}: {summary['particles']['fluid']} fluid + {summary['particles']['boundary']} boundary "
          f"particles, {summary['steps']} steps to t = {summary['sim_time_s']:.4g} s")
    rate = summary["particle_steps_per_s"] or 0.0
    print(f"first step (JIT compile or cache load): {c:.2f} s; run: {summary['wall_time_s']:.2f} s, "
          f"{rate / 1e6:.3g} M particle-steps/s; max |rho/rho0 - 1| = {summary['max_density_error']:.4f}")
    print(f"verdict: {summary['verdict']}" + (f" ({summary['reason']})" if summary["reason"] else ""))
    return 0 if summary["verdict"] == "stable" else 1
