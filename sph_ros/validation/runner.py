"""One validation run: a case's scene at one resolution, its measurements, its cost, its errors."""
import math
import time
import traceback
from pathlib import Path

from ..core.solver import BlowUp
from ..scene import load_scene
from ..simulation import Simulation

QUIET = ["output.mcap=false", "output.rerun=false"]  # the report needs the records, not the log files


def run_case(case, dx, out_dir, quick, profile, extra=()):
    """Run `case` at spacing dx under a scheme profile into out_dir; returns (result row, curves). A run
    that cannot be set up or that raises comes back as a row with status "failed", its reason and NaN
    errors. extra: overrides for this run after the case's own."""
    t_end = case.t_end_quick if quick else case.t_end_full
    overrides = [f"physics.profile={profile}"] + case.overrides(dx) + list(extra) + QUIET + [f"time.t_end={t_end}"]
    try:
        row, curves = _run(case, dx, out_dir, t_end, overrides)
        return {"profile": profile, **row}, curves
    except Exception as e:  # reported in the table; the other runs go on
        reason = "".join(traceback.format_exception_only(e)).strip()
        return ({"case": case.name, "profile": profile, "dx": dx, "label": case.labels.get(dx, f"dx = {dx:.4g} m"),
                 "overrides": overrides, "status": "failed", "reason": reason, "particles": 0, "fluid_particles": 0,
                 "steps": 0, "sim_time_s": 0.0, "wall_time_s": math.nan, "solver_wall_s": math.nan,
                 "compile_s": None, "particle_steps_per_s": None, "threads": None, "out": str(out_dir),
                 "penetrations": None, "lost": None, "errors": {k: math.nan for k in case.metrics}, "values": {}}, None)


def _run(case, dx, out_dir, t_end, overrides):
    scene = load_scene(case.scene, overrides)
    wall0 = time.perf_counter()
    sim = Simulation(scene, out_dir, keep_records=True)  # the case evaluates the records
    tracks = []
    status, reason = "ok", ""

    def track():
        if case.track:
            tracks.append((sim.t, case.track(scene, sim.solver)))

    track()
    try:
        while sim.t < t_end - 1e-12:
            n = len(sim.records)
            sim.step()
            if len(sim.records) > n:
                track()
    except BlowUp as e:
        status, reason = "unstable", str(e)
    wall = time.perf_counter() - wall0
    summary = sim.close("unstable" if status != "ok" else None, reason)
    if case.track:
        _write_track(Path(out_dir) / "track.csv", tracks)
    if scene["structures"]:
        _write_profiles(Path(out_dir) / "force_profiles.csv", sim.records)
    row = {"case": case.name, "dx": dx, "label": case.labels.get(dx, f"dx = {dx:.4g} m"), "overrides": overrides,
           "status": summary["verdict"], "reason": summary["reason"],
           "particles": summary["particles"]["fluid"] + summary["particles"]["boundary"],
           "fluid_particles": summary["particles"]["fluid"], "steps": summary["steps"],
           "sim_time_s": summary["sim_time_s"], "wall_time_s": wall - (summary["compile_s"] or 0.0),
           "solver_wall_s": summary["wall_time_s"],
           "compile_s": summary["compile_s"], "particle_steps_per_s": summary["particle_steps_per_s"],
           "threads": summary["threads"], "out": str(out_dir),
           "penetrations": summary["boundary_penetrations"]["particles"],  # fluid particles found past a face
           "lost": summary["particles"]["removed"]}  # fluid particles that left the domain
    try:
        ev = case.evaluate(scene, sim.records, tracks)
    except Exception as e:  # a failed run may leave too few records to evaluate
        ev = {"errors": {k: math.nan for k in case.metrics}, "values": {}, "curves": None,
              "evaluation_error": "".join(traceback.format_exception_only(e)).strip()}
    row["errors"] = ev["errors"]
    row["values"] = ev["values"]
    if "evaluation_error" in ev:
        row["evaluation_error"] = ev["evaluation_error"]
    return row, ev.get("curves")


def _write_track(path, tracks):
    """A case's tracked values, one row per sample: t and one column per value ("value" when a case
    tracks a single number)."""
    keys = list(tracks[0][1]) if tracks and isinstance(tracks[0][1], dict) else ["value"]
    rows = (f"{t!r}," + ",".join(repr(v[k] if isinstance(v, dict) else v) for k in keys) + "\n" for t, v in tracks)
    path.write_text("t," + ",".join(keys) + "\n" + "".join(rows))


def _write_profiles(path, records):
    """Every structure's force per unit height at every sample (measurements.csv holds the resultants):
    one row per sample, structure and height bin."""
    with open(path, "w") as f:
        f.write("t,structure,z_m,fx_per_m,fy_per_m,fz_per_m\n")
        for r in records:
            for name, (z, prof) in r["structure_profiles"].items():
                f.writelines(f"{r['t']:.9g},{name},{zz:.9g},{a:.9g},{b:.9g},{c:.9g}\n"
                             for zz, (a, b, c) in zip(z, prof))
