"""`sph-ros sweep SWEEP.yaml [--scheduler ADDRESS]`: a grid of scene variants run as independent
headless runs on Dask (dask.distributed), one CSV table and plots of force and moment against the
swept parameters.

A sweep file names `blocks`; each is a scene with fixed `params` and `axes` (lists of values whose
cartesian product is run). `set` lines (sweep-wide and per block) are scene overrides in which
`{expression}` is replaced by its value, the expression using +, -, *, / and the parameters by
name, e.g. "structures[1].max[0]={0.9 - distance}". Sweep-wide `params` (e.g. dx) are constants
that a `--profile` from `profiles` replaces (e.g. the seed's own resolution). Every run writes into
OUT/<run id>/ its own run.log and summary.json next to the usual outputs; a run whose summary says
it ran to the end (stable, or stopped as unstable) under the same scene and overrides is skipped
when the sweep runs again. A run that fails is reported in the table with its reason; the others go on.

`measure` says what the table reads from each run's measurements.csv: `structure` (its peak force
and moment about `moment_axis`, after a `smooth`-second moving average) and, optionally, `jet`:
{structure, gauges}, the highest free surface that the listed gauges (all leeward of the structure)
see over the run, as a height above the structure's top (the seed's Fig. 9 jet behind the deck).
"""
import ast
import csv
import itertools
import json
import operator
import os
import sys
import time
import traceback
from pathlib import Path

import numpy as np
import yaml

from .measure import still_level
from .scene import SceneError, load_scene
from .validation.metrics import running_mean

TABLE = "sweep.csv"
DONE = ("stable", "unstable")  # verdicts of a run that reached its end: not run again


class SweepError(ValueError):
    pass


def add_arguments(p):
    p.add_argument("sweep", help="sweep file (YAML), e.g. config/sweeps/fig20_protection.yaml")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of a running Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: a local "
                        "cluster on 127.0.0.1)")
    p.add_argument("--out", default=None, help="output folder (default: runs/sweeps/<sweep name>)")
    p.add_argument("--profile", default=None, help="replace the sweep's params by one of its profiles, e.g. seed")
    p.add_argument("--workers", type=int, default=2, help="local cluster: worker processes (default 2)")
    p.add_argument("--run-threads", type=int, default=1, help="Numba threads in each run (default 1)")
    p.add_argument("--dry-run", action="store_true", help="list the runs and their overrides, run nothing")


# --- the sweep file ------------------------------------------------------------------------------
_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
        ast.USub: operator.neg, ast.UAdd: operator.pos}


def evaluate(expr, names):
    """Value of an arithmetic expression over numbers and named parameters (nothing else is allowed)."""
    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return node.value
        if isinstance(node, ast.Name):
            if node.id not in names:
                raise SweepError(f"{{{expr}}}: unknown parameter {node.id!r} (known: {', '.join(sorted(names))})")
            return names[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](ev(node.operand))
        raise SweepError(f"{{{expr}}}: only numbers, parameter names and + - * / are allowed")
    try:
        return ev(ast.parse(expr, mode="eval"))
    except SyntaxError:
        raise SweepError(f"{{{expr}}} is not an arithmetic expression") from None


def fill(template, names):
    """Replace each {expression} in an override line by its value."""
    out, rest = "", template
    while "{" in rest:
        head, _, tail = rest.partition("{")
        expr, closed, rest = tail.partition("}")
        if not closed:
            raise SweepError(f"{template!r}: unclosed {{")
        v = evaluate(expr.strip(), names)
        out += head + (f"{v:.10g}" if isinstance(v, float) else str(v))
    return out + rest


def _slug(params):
    return "_".join(f"{k}={v:g}" if isinstance(v, (int, float)) else f"{k}={v}" for k, v in params.items()) or "base"


def load_sweep(path, profile=None):
    """Expand a sweep file into its runs: [{id, scene, overrides, params}]; SweepError on bad input."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise SweepError(f"sweep file {path} does not exist") from None
    except yaml.YAMLError as e:
        raise SweepError(f"{path} is not valid YAML: {e}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("blocks"), list) or not doc["blocks"]:
        raise SweepError(f"{path}: a sweep is a mapping with a non-empty list `blocks` (and name, params, set, ...)")
    allowed = {"name", "description", "params", "profiles", "set", "t_end", "measure", "normalise_by", "blocks"}
    bad = set(doc) - allowed
    if bad:
        raise SweepError(f"{path}: unknown field(s) {', '.join(sorted(bad))} (allowed: {', '.join(sorted(allowed))})")
    _check_measure(path, doc.get("measure"))
    consts = dict(doc.get("params") or {})
    if profile:
        profiles = doc.get("profiles") or {}
        if profile not in profiles:
            raise SweepError(f"--profile {profile}: not in the sweep's profiles ({', '.join(profiles) or 'none'})")
        consts.update(profiles[profile])
    common = list(doc.get("set") or [])
    if doc.get("t_end") is not None:
        common.append(f"time.t_end={float(doc['t_end'])}")
    runs, seen = [], set()
    for i, block in enumerate(doc["blocks"]):
        where = f"blocks[{i}]"
        if not isinstance(block, dict) or "scene" not in block:
            raise SweepError(f"{where}: needs `scene` (a scene file, relative to the sweep file)")
        extra = set(block) - {"scene", "params", "axes", "set"}
        if extra:
            raise SweepError(f"{where}: unknown field(s) {', '.join(sorted(extra))} "
                             "(allowed: scene, params, axes, set)")
        scene = (path.parent / block["scene"]).resolve()
        if not scene.is_file():
            raise SweepError(f"{where}.scene: {scene} does not exist")
        axes = block.get("axes") or {}
        for k, v in axes.items():
            if not isinstance(v, list) or not v:
                raise SweepError(f"{where}.axes.{k}: expected a non-empty list of values, got {v!r}")
        fixed = dict(block.get("params") or {})
        for combo in itertools.product(*axes.values()):
            params = {**fixed, **dict(zip(axes, combo))}
            names = {**consts, **params}
            overrides = [fill(s, names) for s in common + list(block.get("set") or [])]
            rid = _slug(params)
            if rid in seen:
                raise SweepError(f"{where}: run {rid!r} appears twice; give blocks distinct params")
            seen.add(rid)
            runs.append({"id": rid, "scene": str(scene), "overrides": overrides, "params": params})
    return doc, runs


def _check_measure(path, meas):
    if meas is None:
        return
    if not isinstance(meas, dict):
        raise SweepError(f"{path}: measure: expected a mapping (structure, moment_axis, smooth, jet), got {meas!r}")
    bad = set(meas) - {"structure", "moment_axis", "smooth", "jet"}
    if bad:
        raise SweepError(f"{path}: measure: unknown field(s) {', '.join(sorted(bad))} "
                         "(allowed: structure, moment_axis, smooth, jet)")
    jet = meas.get("jet")
    if jet is None:
        return
    if not isinstance(jet, dict) or not isinstance(jet.get("structure"), str):
        raise SweepError(f"{path}: measure.jet: expected {{structure: NAME, gauges: [NAME, ...]}}, got {jet!r}")
    g = jet.get("gauges")
    if not isinstance(g, list) or not g or not all(isinstance(n, str) for n in g):
        raise SweepError(f"{path}: measure.jet.gauges: expected a non-empty list of gauge names, got {g!r}")


# --- one run (executed on a Dask worker) ---------------------------------------------------------
def run_one(scene, out_dir, overrides, threads=1):
    """One headless run into out_dir with its own run.log; never raises (the reason goes in the result)."""
    import numba

    from .run import run

    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with open(out / "run.log", "w") as log:
        log.write(f"scene: {scene}\noverrides: {json.dumps(overrides)}\nhost pid: {os.getpid()}\n"
                  f"numba threads: {numba.get_num_threads()}\nstarted: {time.strftime('%Y-%m-%dT%H:%M:%S')}\n")
        try:
            summary = run(scene, out, overrides, progress=False, overwrite=True)  # a rerun replaces it
            status, reason = summary["verdict"], summary["reason"]
        except SceneError as e:
            summary, status, reason = None, "failed", str(e).replace("\n", " ")
        except Exception as e:  # the run's own failure, kept for the table: the other runs go on
            summary, status, reason = None, "failed", f"{type(e).__name__}: {e}"
            log.write(traceback.format_exc())
        log.write(f"finished: {time.strftime('%Y-%m-%dT%H:%M:%S')} after {time.perf_counter() - t0:.1f} s\n"
                  f"verdict: {status}{' (' + reason + ')' if reason else ''}\n")
    (out / "sweep_run.json").write_text(json.dumps({"scene": scene, "overrides": overrides, "status": status,
                                                    "reason": reason}, indent=2))
    return {"status": status, "reason": reason, "summary": summary}


def is_complete(run, out_dir):
    """True when out_dir holds a finished run of the same scene and overrides."""
    try:
        meta = json.loads((out_dir / "sweep_run.json").read_text())
        summary = json.loads((out_dir / "summary.json").read_text())
    except (OSError, ValueError):
        return False
    return meta["scene"] == run["scene"] and meta["overrides"] == run["overrides"] and summary["verdict"] in DONE


# --- the results ---------------------------------------------------------------------------------
def read_measurements(out_dir):
    """A run's measurements.csv as {column: array over the samples}; an empty table has no columns."""
    with open(Path(out_dir) / "measurements.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in (rows[0] if rows else ())}


def peak_loads(out_dir, structure, axis, smooth):
    """Largest streamwise force F_x and largest |moment| about `axis` (x, y or z) of a structure over a
    run, each after a centred moving average over `smooth` seconds (the weakly compressible force rings
    at the acoustic period)."""
    cols = read_measurements(out_dir)
    if f"structure.{structure}.Fx" not in cols:
        raise KeyError(f"structure {structure!r} is not in {out_dir / 'measurements.csv'}")
    t, fx, m = cols["t"], cols[f"structure.{structure}.Fx"], cols[f"structure.{structure}.M{axis}"]
    return float(np.max(running_mean(t, fx, smooth))), float(np.max(np.abs(running_mean(t, m, smooth))))


def jet_height(out_dir, scene, structure, gauges):
    """(height, t, x) of the highest free surface any of `gauges` reads over a run, the height measured
    from the top of `structure` (z = eta + the gauge's still level); every gauge must lie leeward of the
    structure (x beyond its max x). KeyError for a name the scene does not have."""
    st = {s["name"]: s for s in scene["structures"]}
    if structure not in st:
        raise KeyError(f"measure.jet.structure: {structure!r} is not a structure of the scene ({', '.join(st)})")
    known = {g["name"]: g for g in scene["measurements"]["gauges"]}
    lee = st[structure]["max"][0]
    for name in gauges:
        if name not in known:
            raise KeyError(f"measure.jet.gauges: {name!r} is not a gauge of the scene ({', '.join(known)})")
        if known[name]["x"] <= lee:
            raise KeyError(f"measure.jet.gauges: {name!r} at x = {known[name]['x']} is not behind {structure!r} "
                           f"(expected x > {lee})")
    cols = read_measurements(out_dir)
    z = np.stack([cols[f"gauge.{n}.eta"] + still_level(scene, known[n]) for n in gauges], axis=1)
    k, j = np.unravel_index(np.argmax(z), z.shape)
    return float(z[k, j] - st[structure]["max"][-1]), float(cols["t"][k]), float(known[gauges[j]]["x"])


def tabulate(doc, runs, results, out):
    """Write OUT/sweep.csv (one row a run, failures with their reason) and return the rows."""
    meas = doc.get("measure") or {}
    structure, axis, smooth = meas.get("structure"), meas.get("moment_axis", "y"), float(meas.get("smooth", 0.05))
    jet = meas.get("jet")
    keys = list(dict.fromkeys(k for r in runs for k in r["params"]))
    rows = []
    for r in runs:
        res = results.get(r["id"], {"status": "not run", "reason": ""})
        row = {"run": r["id"], **{k: r["params"].get(k, "") for k in keys}, "status": res["status"],
               "reason": res["reason"], "peak_force_N": "", "peak_moment_Nm": "", "force_ratio": "",
               "moment_ratio": "", **({"jet_height_m": "", "jet_t_s": "", "jet_x_m": ""} if jet else {}),
               "particles": "", "steps": "", "wall_time_s": "", "out": str(out / r["id"])}
        summary = res.get("summary")
        if summary:
            row.update(particles=summary["particles"]["fluid"] + summary["particles"]["boundary"],
                       steps=summary["steps"], wall_time_s=round(summary["wall_time_s"], 2))
        if structure and res["status"] == "stable":
            try:
                row["peak_force_N"], row["peak_moment_Nm"] = peak_loads(out / r["id"], structure, axis, smooth)
            except (OSError, KeyError, ValueError) as e:
                row["status"], row["reason"] = "failed", f"reading its measurements: {e}"
        if jet and res["status"] == "stable":
            try:
                row["jet_height_m"], row["jet_t_s"], row["jet_x_m"] = jet_height(
                    out / r["id"], load_scene(r["scene"], r["overrides"]), jet["structure"], jet["gauges"])
            except (OSError, KeyError, ValueError) as e:
                row["status"], row["reason"] = "failed", f"reading its jet: {e}"
        rows.append(row)
    base = doc.get("normalise_by")
    if base:
        ref = [row for row in rows if all(str(row.get(k)) == str(v) for k, v in base.items())]
        if ref and ref[0]["peak_force_N"] != "" and ref[0]["peak_force_N"] > 0 and ref[0]["peak_moment_Nm"] > 0:
            for row in rows:
                if row["peak_force_N"] != "":
                    row["force_ratio"] = row["peak_force_N"] / ref[0]["peak_force_N"]
                    row["moment_ratio"] = row["peak_moment_Nm"] / ref[0]["peak_moment_Nm"]
    with open(out / TABLE, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return rows


def plot(doc, runs, rows, out):
    """One PNG per numeric swept parameter: force and moment (normalised when the sweep says by what)
    against it, a line for each value of the other parameters. Returns the file names."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = list(dict.fromkeys(k for r in runs for k in r["params"]))
    ratio = bool(doc.get("normalise_by"))
    panels = [("force_ratio" if ratio else "peak_force_N", "F / F unprotected" if ratio else "peak F_x [N]"),
              ("moment_ratio" if ratio else "peak_moment_Nm", "M / M unprotected" if ratio else "peak |M| [N m]")]
    jet = (doc.get("measure") or {}).get("jet")
    if jet:
        panels.append(("jet_height_m", f"jet behind {jet['structure']}, above its top [m]"))
    files = []
    for axis in keys:
        numeric = [row for row in rows if isinstance(row[axis], (int, float)) and row["peak_force_N"] != ""]
        if len({row[axis] for row in numeric}) < 2:
            continue
        others = [k for k in keys if k != axis]
        fig, axes = plt.subplots(1, len(panels), figsize=(4.5 * len(panels), 3.8))
        groups = {}
        for row in numeric:
            groups.setdefault(tuple(row[k] for k in others), []).append(row)
        for key, grp in groups.items():
            grp.sort(key=lambda r: r[axis])
            label = ", ".join(f"{k}={v}" for k, v in zip(others, key) if v != "") or doc.get("name", "")
            for a, (col, _) in zip(axes, panels):
                pts = [(r[axis], r[col]) for r in grp if r[col] != ""]
                if pts:
                    a.plot(*zip(*pts), "o-", label=label)
        for a, (col, ylabel) in zip(axes, panels):
            if ratio and col != "jet_height_m":
                a.axhline(1.0, color="k", lw=0.8, ls="--", label="unprotected")
            a.set_ylabel(ylabel)
            a.set_xlabel(axis)
            a.grid(True, alpha=0.3)
            a.legend(fontsize=7)
        fig.suptitle(doc.get("name", ""), fontsize=10)
        fig.tight_layout()
        name = f"sweep_{axis}.png"
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        files.append(name)
    return files


# --- the driver ----------------------------------------------------------------------------------
def local_cluster(workers, threads):
    """A Dask cluster of `workers` processes on this machine, listening on loopback only; returned once
    every worker has registered with the scheduler (on a loaded machine the second one can come late)."""
    from distributed import LocalCluster

    cluster = LocalCluster(host="127.0.0.1", dashboard_address=None, processes=True, n_workers=workers,
                           threads_per_worker=1, env={"NUMBA_NUM_THREADS": str(threads)})
    cluster.wait_for_workers(workers, timeout=120)
    return cluster


def run_sweep(path, out=None, scheduler=None, profile=None, workers=2, threads=1, log=print):
    """Run every incomplete run of the sweep; returns (table rows, plot files)."""
    from distributed import Client, as_completed

    doc, runs = load_sweep(path, profile)
    out = Path(out or Path("runs") / "sweeps" / doc.get("name", Path(path).stem))
    out.mkdir(parents=True, exist_ok=True)
    results, todo = {}, []
    for r in runs:
        d = out / r["id"]
        if is_complete(r, d):
            summary = json.loads((d / "summary.json").read_text())
            results[r["id"]] = {"status": summary["verdict"], "reason": summary["reason"], "summary": summary}
            log(f"{r['id']}: complete, skipped")
        else:
            todo.append(r)
    if todo:
        cluster = None if scheduler else local_cluster(workers, threads)
        with Client(scheduler or cluster) as client:
            futures = {client.submit(run_one, r["scene"], str(out / r["id"]), r["overrides"], threads,
                                     key=f"sph-ros-{doc.get('name', 'sweep')}-{r['id']}", pure=False): r for r in todo}
            for fut in as_completed(futures):
                r = futures[fut]
                try:
                    results[r["id"]] = fut.result()
                except Exception as e:  # the worker itself died (memory, signal): the run failed
                    results[r["id"]] = {"status": "failed", "reason": f"worker lost: {type(e).__name__}: {e}"}
                res = results[r["id"]]
                log(f"{r['id']}: {res['status']}{' (' + res['reason'] + ')' if res['reason'] else ''}")
        if cluster is not None:
            cluster.close()
    rows = tabulate(doc, runs, results, out)
    return rows, plot(doc, runs, rows, out)


def main(args):
    try:
        if args.dry_run:
            _, runs = load_sweep(args.sweep, args.profile)
            for r in runs:
                print(f"{r['id']}: {r['scene']} " + " ".join(f"--set {o}" for o in r["overrides"]))
            return 0
        rows, files = run_sweep(args.sweep, args.out, args.scheduler, args.profile, args.workers, args.run_threads)
    except SweepError as e:
        print(f"sph-ros sweep: {e}", file=sys.stderr)
        return 2
    bad = [r for r in rows if r["status"] not in DONE]
    out = Path(rows[0]["out"]).parent
    print(f"wrote {out / TABLE}" + (f" and {', '.join(files)}" if files else "") +
          f"; {len(rows)} runs, {len(bad)} failed")
    return 1 if bad else 0
