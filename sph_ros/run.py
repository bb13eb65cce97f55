"""`sph-ros run SCENE`: the headless batch run, with no ROS graph.

Exit codes (sph_ros.exit_codes): 0 stable, 1 failed, 2 bad input (refused before anything ran),
3 unstable, 4 interrupted (SIGINT, SIGTERM, SIGHUP).
"""
import signal
import sys
import threading
import time
import traceback

from . import exit_codes
from .core.solver import BlowUp
from .outdir import OutputError, default_out
from .scene import SceneError, load_scene
from .scene.checks import parse_size
from .simulation import Interrupted, Simulation, describe

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def add_arguments(p):
    p.add_argument("scene", help="scene file (YAML), e.g. config/wave_flume_deck_2d.yaml")
    p.add_argument("--out", default=None, help="output folder (default: runs/<scene name, sanitised>)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace a previous run in the output folder (default: refuse a folder that holds one)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene field, e.g. --set physics.alpha=0.02 (validated like the file)")
    p.add_argument("--t-end", type=float, default=None, help="simulated seconds to run (overrides time.t_end)")
    p.add_argument("--max-memory", type=_size, default=None, metavar="SIZE",
                   help="memory the run may use, e.g. 8G or 512M (default: 70%% of the available memory); "
                        "a scene that would need more is refused before anything is allocated")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _size(text):
    import argparse

    try:
        return parse_size(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


class _Progress:
    def __init__(self, t_end, enabled):
        self.t_end, self.enabled = t_end, enabled and sys.stderr.isatty() or enabled == "always"
        self.last = 0.0

    def update(self, sim, force=False):
        now = time.perf_counter()
        if not self.enabled or sim.solver is None or (now - self.last < 0.5 and not force):
            return
        self.last = now
        st = sim.stats()
        frac = min(sim.t / self.t_end, 1.0)
        eta = (self.t_end - sim.t) / max(st["real_time_factor"], 1e-12)
        bar = "#" * int(30 * frac)
        sys.stderr.write(f"\r[{bar:<30}] t = {sim.t:.3f}/{self.t_end:g} s  {st['steps_per_s']:.0f} steps/s  "
                         f"ETA {eta:.0f} s ")
        sys.stderr.flush()


class _Signals:
    """SIGINT, SIGTERM and SIGHUP stop the run. During set-up (loading, the particles, the first step
    with its JIT compile) the handler raises Interrupted, so a long set-up ends at once, except while
    outputs are being written (they stay whole; the run stops right after); once the run steps, it only
    asks the loop to stop after the current step."""

    def __init__(self):
        self.reason = None
        self.stepping = False
        self.sim = None
        self.old = {}

    def __enter__(self):
        # Signal handlers can only be installed from the main thread (a Dask worker runs this in another).
        if threading.current_thread() is threading.main_thread():
            self.old = {s: signal.signal(s, self._on_signal) for s in STOP_SIGNALS}
        return self

    def _on_signal(self, signum, _frame):
        self.reason = f"interrupted by {signal.Signals(signum).name}"
        if not self.stepping and not (self.sim is not None and (self.sim.closed or self.sim.writing)):
            raise Interrupted(self.reason)

    def __exit__(self, *exc):
        for s, h in self.old.items():
            signal.signal(s, h)


def run(scene_path, out=None, overrides=(), t_end=None, progress=True, overwrite=False, max_memory=None):
    """Run a scene headless; returns the summary dict (also in <out>/summary.json).

    Raises SceneError (bad scene or override) or OutputError (the folder is a file, not writable, in
    use by another run, or holds a run and overwrite is False) before anything is written, and
    Interrupted if a stop signal comes before the output folder is claimed. Once it is claimed, every
    ending, exceptions included, closes the outputs and writes the summary; an exception that is not
    the run's own (a bug) is re-raised after that with the summary saying "failed" and why."""
    overrides = list(overrides) + ([f"time.t_end={t_end}"] if t_end is not None else [])
    with _Signals() as signals:
        scene = load_scene(scene_path, overrides, max_memory=max_memory)
        bar = _Progress(scene.time.t_end, progress)
        sim = None
        status, reason = "ok", ""
        try:
            sim = signals.sim = Simulation(scene, out or default_out(scene.name), overwrite=overwrite, start=False,
                                            tune_threads=True)
            sim.start()
            if signals.reason:  # a signal while the first outputs were written
                raise Interrupted(signals.reason)
            while sim.t < scene.time.t_end - 1e-12 and not signals.reason:
                sim.step()
                signals.stepping = True  # the first step (the JIT compile) is done
                bar.update(sim)
            if signals.reason:
                status, reason = "interrupted", signals.reason
        except (Interrupted, KeyboardInterrupt) as e:
            if sim is None:
                raise
            status, reason = "interrupted", describe(e)
        except BlowUp as e:
            status, reason = "unstable", str(e)
        except OSError as e:
            if sim is None:  # OutputError: the folder cannot be used (nothing was written)
                raise
            status, reason = "failed", f"writing outputs: {e}"
        except Exception as e:  # a bug: the summary says so, then the traceback goes up
            if sim is not None:
                signals.stepping = True
                sim.close("failed", f"internal error: {describe(e)}")
            raise
        finally:
            signals.stepping = True  # from here a signal only notes itself: the summary gets written
            if sim is not None:
                bar.update(sim, force=True)
            if bar.enabled:
                sys.stderr.write("\n")
        return sim.close(status if status != "ok" else None, reason)


def main(args):
    try:
        summary = run(args.scene, args.out, args.set, args.t_end, progress=not args.quiet,
                      overwrite=args.overwrite, max_memory=args.max_memory)
    except (SceneError, OutputError) as e:
        print(f"sph-ros: {e}", file=sys.stderr)
        return exit_codes.BAD_INPUT
    except (Interrupted, KeyboardInterrupt) as e:
        print(f"sph-ros: {describe(e)} before the run started; nothing was written", file=sys.stderr)
        return exit_codes.INTERRUPTED
    except Exception as e:  # noqa: BLE001 (a bug; the summary was written by run())
        traceback.print_exc()
        print(f"sph-ros: failed: {describe(e)}", file=sys.stderr)
        return exit_codes.FAILED
    c = summary["compile_s"] or 0.0
    print(f"{summary['scene']}: {summary['particles']['fluid']} fluid + {summary['particles']['boundary']} boundary "
          f"particles, {summary['steps']} steps to t = {summary['sim_time_s']:.4g} s")
    rate = summary["particle_steps_per_s"] or 0.0
    err = summary["max_density_error"]
    print(f"first step (JIT compile or cache load): {c:.2f} s; run: {summary['wall_time_s']:.2f} s, "
          f"{rate / 1e6:.3g} M particle-steps/s; max |rho/rho0 - 1| = "
          + (f"{err:.4f}" if err is not None else "n/a"))
    for w in summary.get("warnings", ()):
        print(f"warning: {w}", file=sys.stderr)
    print(f"verdict: {summary['verdict']}" + (f" ({summary['reason']})" if summary["reason"] else ""))
    return exit_codes.for_verdict(summary["verdict"])
