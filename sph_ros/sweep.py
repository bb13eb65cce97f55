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

from .scene import SceneError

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
            summary = run(scene, out, overrides, progress=False)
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
def peak_loads(out_dir, structure, axis, smooth):
    """Largest streamwise force F_x and largest |moment| about `axis` (x, y or z) of a structure over a
    run, each after a centred moving average over `smooth` seconds (the weakly compressible force rings
    at the acoustic period)."""
    with open(out_dir / "measurements.csv") as f:
        rows = list(csv.DictReader(f))
    if not rows or f"structure.{structure}.Fx" not in rows[0]:
        raise KeyError(f"structure {structure!r} is not in {out_dir / 'measurements.csv'}")
    t = np.array([float(r["t"]) for r in rows])
    fx = np.array([float(r[f"structure.{structure}.Fx"]) for r in rows])
    m = np.array([float(r[f"structure.{structure}.M{axis}"]) for r in rows])
    n = max(1, int(round(smooth / np.median(np.diff(t))))) if len(t) > 1 and smooth > 0 else 1
    k = np.ones(n) / n
    return float(np.max(np.convolve(fx, k, "same"))), float(np.max(np.abs(np.convolve(m, k, "same"))))


def tabulate(doc, runs, results, out):
    """Write OUT/sweep.csv (one row a run, failures with their reason) and return the rows."""
    meas = doc.get("measure") or {}
    structure, axis, smooth = meas.get("structure"), meas.get("moment_axis", "y"), float(meas.get("smooth", 0.05))
    keys = list(dict.fromkeys(k for r in runs for k in r["params"]))
    rows = []
    for r in runs:
        res = results.get(r["id"], {"status": "not run", "reason": ""})
        row = {"run": r["id"], **{k: r["params"].get(k, "") for k in keys}, "status": res["status"],
               "reason": res["reason"], "peak_force_N": "", "peak_moment_Nm": "", "force_ratio": "",
               "moment_ratio": "", "particles": "", "steps": "", "wall_time_s": "", "out": str(out / r["id"])}
        summary = res.get("summary")
        if summary:
            row.update(particles=summary["particles"]["fluid"] + summary["particles"]["boundary"],
                       steps=summary["steps"], wall_time_s=round(summary["wall_time_s"], 2))
        if structure and res["status"] == "stable":
            try:
                row["peak_force_N"], row["peak_moment_Nm"] = peak_loads(out / r["id"], structure, axis, smooth)
            except (OSError, KeyError, ValueError) as e:
                row["status"], row["reason"] = "failed", f"reading its measurements: {e}"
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
    files = []
    for axis in keys:
        numeric = [row for row in rows if isinstance(row[axis], (int, float)) and row["peak_force_N"] != ""]
        if len({row[axis] for row in numeric}) < 2:
            continue
        others = [k for k in keys if k != axis]
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.8))
        groups = {}
        for row in numeric:
            groups.setdefault(tuple(row[k] for k in others), []).append(row)
        for key, grp in groups.items():
            grp.sort(key=lambda r: r[axis])
            label = ", ".join(f"{k}={v}" for k, v in zip(others, key) if v != "") or doc.get("name", "")
            x = [r[axis] for r in grp]
            a1.plot(x, [r["force_ratio" if ratio else "peak_force_N"] for r in grp], "o-", label=label)
            a2.plot(x, [r["moment_ratio" if ratio else "peak_moment_Nm"] for r in grp], "o-", label=label)
        if ratio:
            for a in (a1, a2):
                a.axhline(1.0, color="k", lw=0.8, ls="--", label="unprotected")
        a1.set_ylabel("F / F unprotected" if ratio else "peak F_x [N]")
        a2.set_ylabel("M / M unprotected" if ratio else "peak |M| [N m]")
        for a in (a1, a2):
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
    """A Dask cluster of `workers` processes on this machine, listening on loopback only."""
    from distributed import LocalCluster

    return LocalCluster(host="127.0.0.1", dashboard_address=None, processes=True, n_workers=workers,
                        threads_per_worker=1, env={"NUMBA_NUM_THREADS": str(threads)})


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
