"""One run of a scene: the solver, its measurements and its outputs on a schedule of simulated time.

The headless `sph-ros run` drives it in a loop; the ROS node drives it from a timer and passes a
`publish` callback that puts each message on its topic. Both leave the same files behind:
log/ (rosbag2 + MCAP), recording.rrd, measurements.csv and summary.json.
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
from .io.outputs import Outputs
from .measure import Measurements
from .scene.geometry import build_setup


class Simulation:
    def __init__(self, scene, out_dir, publish=None, sample_every=None, particles_every=None,
                 rerun_connect=None, rerun_serve=False, topics=None):
        """topics: the scene's io.topics.SceneTopics (the node's namespace and frames); default: the
        root namespace of a headless run."""
        self.scene = scene
        self.out_dir = Path(out_dir)
        self.setup = build_setup(scene)
        self.solver = Solver(self.setup)
        self.measure = Measurements(scene, self.solver)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.topics = topics or tp.SceneTopics(scene)
        self.outputs = Outputs(scene, self.out_dir, self.topics, rerun_connect=rerun_connect,
                               rerun_serve=rerun_serve)
        self.publish = publish
        o = scene["output"]
        self.sample_every = sample_every or o["sample_every"]
        self.particles_every = particles_every or o["particles_every"]
        self.include_boundary = o["include_boundary"]
        self.records = []
        self._reset_clock()
        self._send("scene", 0.0, scene)  # the set-up and the static transforms, once
        self.emit()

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
        return self.solver.t

    def step(self):
        """One solver step, then whatever outputs fall due. Raises BlowUp after recording it."""
        t0 = time.perf_counter()
        try:
            self.solver.step()
        except BlowUp as e:
            self.status, self.reason = "unstable", str(e)
            self.diagnostics()
            raise
        dt = time.perf_counter() - t0
        if self.compile_s is None:
            self.compile_s = dt  # the first step includes Numba's JIT compile (or cache load)
        else:
            self.run_wall += dt
            self.run_steps += 1
        self.emit()

    def emit(self):
        t = self.solver.t
        if t >= self.next_sample - 1e-12:
            self.sample()
            self.next_sample += self.sample_every * max(1, math.floor((t - self.next_sample) / self.sample_every) + 1)
        if t >= self.next_particles - 1e-12:
            self.particles()
            self.diagnostics()
            self.next_particles += self.particles_every * max(
                1, math.floor((t - self.next_particles) / self.particles_every) + 1)

    def _send(self, source, t, data):
        """Build the messages of every topic made from `source` (see io.topics), hand each to the node
        (no-op headless), log and mirror it."""
        for name, cdr in self.topics.messages(source, t, data):
            if self.publish:
                self.publish(name, cdr)
            self.outputs.write(name, t, cdr)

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
                "real_time_factor": s.t / (time.perf_counter() - self.wall_start),
                "max_density_error": s.density_error()}

    def diagnostics(self):
        self._send("stats", self.solver.t, self.stats())

    def summary(self):
        s = self.solver
        ek0, ep0 = self.energy0
        ek, ep = s.energy()
        return {
            "scene": self.scene["name"], "source": self.scene["source"], "version": __version__,
            "dimensions": self.scene["dimensions"],
            "particles": {"fluid": s.n_fluid, "boundary": s.n_boundary, "removed": s.removed},
            "boundary_penetrations": {"particles": s.penetrations, "first": s.first_penetration, "by_solid": {
                n: int(k) for n, k in zip(s.setup.solids.names if s.setup.solids else (), s.penetrations_by) if k}},
            "steps": s.steps, "sim_time_s": s.t, "last_dt_s": s.dt,
            "wall_time_s": self.run_wall, "compile_s": self.compile_s,
            "particle_steps_per_s": self.run_steps * s.n_active / self.run_wall if self.run_wall else None,
            "neighbour_builds": s.nl.builds,
            "max_density_error": max(self.max_density_error, s.density_error()),
            "energy": {"kinetic_start": ek0, "potential_start": ep0, "kinetic_end": ek, "potential_end": ep,
                       "drift_of_total": (ek + ep) - (ek0 + ep0)},
            "verdict": "stable" if self.status == "ok" else self.status,
            "reason": self.reason,
            "threads": int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1)),
        }

    def close(self, status=None, reason=None):
        """Close every output and write summary.json (atomically); returns the summary."""
        if status:
            self.status, self.reason = status, reason or self.reason
            if status == "interrupted":
                try:
                    self.diagnostics()  # the log's last message says why it ends here
                except (OSError, ValueError):
                    pass
        try:
            self.outputs.close()
        except OSError as e:
            self.status, self.reason = "failed", f"{self.reason}; closing outputs: {e}".lstrip("; ")
        summary = self.summary()
        tmp = self.out_dir / "summary.json.tmp"
        try:
            tmp.write_text(json.dumps(summary, indent=2))
            os.replace(tmp, self.out_dir / "summary.json")
        except OSError as e:  # e.g. the disk is full: say so where it can still be read
            tmp.unlink(missing_ok=True)
            sys.stderr.write(f"sph-ros: could not write {self.out_dir / 'summary.json'} ({e}); summary:\n"
                             f"{json.dumps(summary, indent=2)}\n")
        return summary
