"""One run of a scene: the solver, its measurements and its outputs on a schedule of simulated time.

The headless `sph-ros run` drives it in a loop; the ROS node drives it from a timer and passes a
`publish` callback that puts each message on its topic. Both leave the same files behind:
log/ (rosbag2 + MCAP), recording.rrd, measurements.csv and summary.json. What is published, logged
and mirrored, and when, comes from the topic registry (sph_ros.io.topics).

One exit path: whatever ends a run (its end time, a blow-up, a signal, a failing write, a bug), and
whenever (during set-up too), `close()` closes every output up to the last sample and writes
summary.json with the verdict (`stable`, `unstable`, `interrupted`, `failed`) and its reason. The
output folder is claimed under a lock for the whole run (sph_ros.outdir).
"""
import json
import math
import os
import sys
import time
from pathlib import Path

from . import __version__
from .core.solver import BlowUp, Solver
from .io import topics as tp
from .io.outputs import RERUN_PORT, Outputs, check_port_free
from .measure import Measurements
from .outdir import OutputFolder
from .scene.geometry import build_setup
from .threads import ThreadTuner

SUMMARY_RESERVE = 64 * 1024  # bytes set aside at the start for summary.json, so a full disk cannot lose it


class Interrupted(BaseException):
    """A stop signal during set-up (raised from the signal handler, so a long set-up ends at once)."""

    def __init__(self, reason):
        super().__init__(reason)
        self.reason = reason


class FluidLost(BlowUp):
    """Every fluid particle has left the domain: the run cannot go on (reported as unstable)."""

    def __init__(self, t, step, removed):
        RuntimeError.__init__(self, f"stopped at t = {t:.6g} s, step {step}: no fluid left in the domain "
                                    f"(all {removed} fluid particles have left it)")
        self.t, self.step, self.particle, self.criterion = t, step, -1, "no fluid left"


def describe(exc):
    """One line for a summary's reason: what ended the run."""
    if isinstance(exc, Interrupted):
        return exc.reason
    if isinstance(exc, KeyboardInterrupt):
        return "interrupted by SIGINT"
    text = str(exc).strip().replace("\n", " ")
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


class Records:
    """The measurement records of a run. Kept in memory only when asked (`keep`: a validation case
    evaluates them); otherwise they go to the CSV and the log as they are taken and only the last one
    stays. len() counts every record taken, [-1] is the last one either way."""

    def __init__(self, keep=False):
        self.keep = keep
        self._kept = []
        self._count = 0
        self.last = None

    def append(self, rec):
        self._count += 1
        self.last = rec
        if self.keep:
            self._kept.append(rec)

    def __len__(self):
        return self._count

    def _need(self):
        if not self.keep:
            raise RuntimeError("this run streams its records to measurements.csv and the log; pass "
                               "Simulation(keep_records=True) to keep them in memory")

    def __iter__(self):
        self._need()
        return iter(self._kept)

    def __getitem__(self, i):
        if not self.keep and i == -1 and self.last is not None:
            return self.last
        self._need()
        return self._kept[i]


class Simulation:
    def __init__(self, scene, out_dir, publish=None, sample_every=None, particles_every=None,
                 rerun_connect=None, rerun_serve=False, topics=None, overwrite=True, keep_records=False,
                 start=True, tune_threads=False):
        """Claims out_dir at once (sph_ros.outdir.OutputError if it cannot be used: nothing else is done
        then); with start=True (default) also sets the run up (start()).

        topics: the scene's io.topics.SceneTopics (the node's namespace and frames); default: the root
        namespace of a headless run. overwrite: replace a previous run in out_dir (else OutputError).
        keep_records: keep every measurement record in memory (self.records), for a caller that
        evaluates them afterwards. tune_threads: choose the Numba thread count while running
        (sph_ros/threads.py) unless one was given; for live runs, whose speed is the point."""
        self.scene = scene
        self.out_dir = Path(out_dir)
        self.publish = publish
        self.topics = topics
        self.status, self.reason = "ok", ""
        self.warnings = []
        self.solver = self.setup = self.measure = self.outputs = None
        self.records = Records(keep_records)
        self.tuner = ThreadTuner() if tune_threads and ThreadTuner.wanted() else None
        self.compile_s, self.run_wall, self.run_steps, self.max_density_error = None, 0.0, 0, 0.0
        self.energy0 = (None, None)
        self.wall_start = time.perf_counter()
        self.closed = False
        self.writing = False  # True while outputs are being written (emit)
        self.summary_written = None
        o = scene.output
        self.sample_every = sample_every or o.sample_every
        self.particles_every = particles_every or o.particles_every
        self.include_boundary = o.include_boundary
        self._outputs_args = dict(rerun_connect=rerun_connect, rerun_serve=rerun_serve)
        if rerun_serve:
            check_port_free(RERUN_PORT)  # refused before the folder is touched, not at the end of the run
        self._reserve = None
        self.folder = OutputFolder(self.out_dir, overwrite).claim()
        try:
            self._reserve = self._reserve_summary()
        except BaseException:
            self.folder.release()
            raise
        if start:
            self.start()

    def start(self):
        """Set the run up: particles, solver, measurements, topics, outputs, the scene's messages (once)
        and the outputs at t = 0. On any failure or interruption the run is closed (summary.json says
        why) and the exception re-raised."""
        try:
            self.setup = build_setup(self.scene)
            self.solver = Solver(self.setup)
            self.measure = Measurements(self.scene, self.solver, profiles=self.records.keep)
            if self.topics is None:
                self.topics = tp.SceneTopics(self.scene)
            self.outputs = Outputs(self.scene, self.out_dir, self.topics, **self._outputs_args)
            self._reset_clock()
            self._send("scene", 0.0, self.scene)  # the set-up and the static transforms, once
            self.emit()
        except BaseException as e:
            interrupted = isinstance(e, (Interrupted, KeyboardInterrupt))
            self.close("interrupted" if interrupted else "failed", f"during set-up: {describe(e)}")
            raise
        return self

    def _reset_clock(self):
        self.next_sample = 0.0
        self.next_particles = 0.0
        self.max_density_error = 0.0
        self.wall_start = time.perf_counter()
        self.compile_s = None
        self.run_wall = 0.0
        self.run_steps = 0
        self.energy0 = self.solver.energy()
        self.status = "ok"
        self.reason = ""

    def reset(self):
        """Back to the scene's initial state (the log carries on; sim time restarts at 0 in the records)."""
        self.solver.reset()
        self._reset_clock()

    @property
    def t(self):
        return self.solver.t if self.solver is not None else 0.0

    def step(self):
        """One solver step, then whatever outputs fall due. Raises BlowUp (FluidLost when no fluid is
        left) after recording it; any other exception marks the run failed and goes on up."""
        s = self.solver
        if s.n_fluid == 0:
            self._stop_unstable(FluidLost(s.t, s.steps, s.removed))
        t0 = time.perf_counter()
        try:
            s.step()
        except BlowUp as e:
            self._stop_unstable(e)
        except BaseException as e:
            if not isinstance(e, (Interrupted, KeyboardInterrupt)):
                self.status, self.reason = "failed", describe(e)
            raise
        dt = time.perf_counter() - t0
        if self.compile_s is None:
            self.compile_s = dt  # the first step includes Numba's JIT compile (or cache load)
        else:
            self.run_wall += dt
            self.run_steps += 1
            if self.tuner is not None:
                self.tuner.after_step(dt)
        self.emit()
        if s.n_fluid == 0:
            self._stop_unstable(FluidLost(s.t, s.steps, s.removed))

    def _stop_unstable(self, e):
        self.status, self.reason = "unstable", str(e)
        self.diagnostics()
        raise e

    def emit(self):
        self.writing = True  # a stop signal waits until the outputs of this time are whole
        try:
            t = self.solver.t
            if t >= self.next_sample - 1e-12:
                self.sample()
                self.next_sample = _next_tick(t, self.sample_every)
            if t >= self.next_particles - 1e-12:
                self.particles()
                self.diagnostics()
                self.next_particles = _next_tick(t, self.particles_every)
        finally:
            self.writing = False

    def _send(self, source, t, data):
        """Build the messages of every topic made from `source` (see io.topics), hand each to the node
        (no-op headless), log it and mirror what it carries."""
        for name, content, cdr in self.topics.messages(source, t, data):
            if self.publish:
                self.publish(name, cdr)
            self.outputs.write(name, t, cdr, content)

    def sample(self):
        rec = self.measure.sample()
        self.max_density_error = max(self.max_density_error, self.solver.density_error())
        self.records.append(rec)
        self._send("record", rec["t"], rec)
        self.outputs.sample(rec)

    def particles(self):
        self._send("cloud", self.solver.t, tp.cloud_fields(self.solver, self.include_boundary))

    def stats(self):
        s = self.solver
        rate = self.run_steps * s.n_active / self.run_wall if self.run_wall > 0 else 0.0
        level = {"ok": "ok", "unstable": "error", "failed": "error", "interrupted": "warn"}[self.status]
        return {"status": level, "message": self.reason or "running", "sim_time": s.t, "steps": s.steps,
                "dt": s.dt, "particles_fluid": s.n_fluid, "particles_boundary": s.n_boundary,
                "particles_removed": s.removed, "boundary_penetrations": s.penetrations, "particle_steps_per_s": rate,
                "steps_per_s": self.run_steps / self.run_wall if self.run_wall > 0 else 0.0,
                "real_time_factor": s.t / max(time.perf_counter() - self.wall_start, 1e-9),
                "threads": self.tuner.current if self.tuner is not None else numba_threads(),
                "max_density_error": s.density_error()}

    def diagnostics(self):
        self._send("stats", self.solver.t, self.stats())

    def summary(self):
        """The run's summary; every field has a value even when the run ended during set-up."""
        s = self.solver
        sc = self.scene
        out = {"scene": sc.name, "source": sc.source, "version": __version__, "dimensions": sc.dimensions,
               "out": str(self.out_dir)}
        verdict = "stable" if self.status == "ok" else self.status
        if s is None:
            out.update({"particles": {"fluid": 0, "boundary": 0, "removed": 0},
                        "boundary_penetrations": {"particles": 0, "first": None, "by_solid": {}},
                        "steps": 0, "sim_time_s": 0.0, "last_dt_s": None, "wall_time_s": 0.0, "compile_s": None,
                        "particle_steps_per_s": None, "neighbour_builds": 0, "max_density_error": None,
                        "energy": None})
        else:
            ek0, ep0 = self.energy0
            ek, ep = s.energy()
            out.update({
                "particles": {"fluid": s.n_fluid, "boundary": s.n_boundary, "removed": s.removed},
                "boundary_penetrations": {"particles": s.penetrations, "first": s.first_penetration, "by_solid": {
                    n: int(k) for n, k in zip(s.setup.solids.names if s.setup.solids else (), s.penetrations_by)
                    if k}},
                "steps": s.steps, "sim_time_s": s.t, "last_dt_s": s.dt,
                "wall_time_s": self.run_wall, "compile_s": self.compile_s,
                "particle_steps_per_s": self.run_steps * s.n_active / self.run_wall if self.run_wall else None,
                "neighbour_builds": s.nl.builds,
                "max_density_error": max(self.max_density_error, s.density_error()),
                "energy": None if ek0 is None else {
                    "kinetic_start": ek0, "potential_start": ep0, "kinetic_end": ek, "potential_end": ep,
                    "drift_of_total": (ek + ep) - (ek0 + ep0)}})
        out.update({"samples": len(self.records), "verdict": verdict, "reason": self.reason,
                    "warnings": list(self.warnings),
                    "threads": int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1)),
                    "thread_tuning": self.tuner.summary() if self.tuner is not None else None})
        return out

    def close(self, status=None, reason=None):
        """Close every output and write summary.json (atomically); returns the summary. The one exit
        path of a run: it never raises for a failing output (the failure becomes the verdict and its
        reason), and a second call returns the same summary."""
        if self.closed:
            return self.summary_written
        self.closed = True
        if status and status != "ok":
            self.status, self.reason = status, reason or self.reason
        if self.status == "failed" and not self.reason:
            self.reason = "failed (no reason given)"
        if self.outputs is not None:
            if self.status in ("interrupted", "failed") and self.solver is not None:
                try:
                    self.diagnostics()  # the log's last message says why it ends here
                except Exception:  # noqa: BLE001 (the log may be what failed)
                    pass
            for what, err in self.outputs.close():
                if what in self.outputs.required:
                    self._fail(f"closing {what}: {err}")
                else:
                    self.warnings.append(f"{what}: {err}")
            for what, err in self.outputs.errors:
                if what in self.outputs.required:
                    self._fail(f"writing {what}: {err}")
                else:
                    self.warnings.append(f"{what}: {err}")
        summary = self.summary()
        self._write_summary(summary)
        self.folder.release()
        self.summary_written = summary
        return summary

    def _fail(self, why):
        """A required output failed: the verdict is failed (an earlier failure or instability keeps its
        verdict, the reason gains this one)."""
        if why in self.reason:
            return
        if self.status in ("ok", "interrupted"):
            self.status = "failed"
        self.reason = f"{self.reason}; {why}" if self.reason else why

    def _reserve_summary(self):
        """Allocate the summary's bytes now (a hidden file), so that a disk that fills up during the run
        still has room for it: close() writes the summary into these blocks."""
        path = self.out_dir / ".summary.reserve"
        try:
            with open(path, "wb") as f:
                f.write(b" " * SUMMARY_RESERVE)
            return path
        except OSError:
            path.unlink(missing_ok=True)
            return None

    def _write_summary(self, summary):
        text = json.dumps(summary, indent=2, default=str)
        final = self.out_dir / "summary.json"
        try:
            if self._reserve is not None and len(text) <= SUMMARY_RESERVE:
                with open(self._reserve, "r+b") as f:  # the reserved blocks: no new space needed
                    f.write(text.encode())
                    f.truncate()
                    f.flush()
                    os.fsync(f.fileno())
                os.replace(self._reserve, final)
            else:
                tmp = self.out_dir / "summary.json.tmp"
                tmp.write_text(text)
                os.replace(tmp, final)
        except OSError as e:  # the summary must still be readable: on stderr
            for p in (self.out_dir / "summary.json.tmp", self._reserve):
                if p is not None:
                    try:
                        p.unlink(missing_ok=True)
                    except OSError:
                        pass
            sys.stderr.write(f"sph-ros: could not write {final} ({e}); summary:\n{text}\n")
        self._reserve = None


def numba_threads():
    import numba

    return numba.get_num_threads()


def _next_tick(t, every):
    """The first multiple of `every` after t (a grid from 0, so no error accumulates)."""
    return (math.floor(t / every + 1e-9) + 1) * every


__all__ = ["Simulation", "Records", "Interrupted", "FluidLost", "describe"]
