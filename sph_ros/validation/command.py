"""`sph-ros validate [--quick] [--out DIR]`: every case with a reference, under both scheme profiles
(physics.profile seed and modern) at three or more resolutions each, into DIR/report.md,
DIR/results.json and PNG plots."""
import datetime
import os
import sys
import time
from pathlib import Path

from . import report
from ..scene.profiles import PROFILE_NAMES
from .cases import CASES, by_name
from .runner import run_case


def add_arguments(p):
    p.add_argument("--quick", action="store_true",
                   help="coarse resolutions only (about 5 minutes on 2 cores; what CI checks)")
    p.add_argument("--out", default=None, help="output folder (default: runs/validation or runs/validation_quick)")
    # repeated flags add up (`--set a=1 --set b=2` is `--set a=1 b=2`), as `sph-ros run --set` does
    p.add_argument("--cases", nargs="+", action="extend", default=None, metavar="CASE",
                   help=f"only these cases (default: all of {', '.join(c.name for c in CASES)})")
    p.add_argument("--profiles", nargs="+", action="extend", default=None, choices=PROFILE_NAMES,
                   help="scheme profiles to run every case under (default: all)")
    p.add_argument("--set", nargs="+", action="extend", default=[], metavar="KEY=VALUE", dest="overrides",
                   help="scene overrides for every run, e.g. boundary.method=mdbc")


def validate(out, quick, names=None, log=print, profiles=PROFILE_NAMES, overrides=()):
    """Run the cases under every profile; returns the results document written to out/results.json."""
    cases = by_name(names) if names else CASES
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    t0 = time.perf_counter()
    rows, curves = [], {}
    for case in cases:
        for profile in profiles:
            for dx in case.quick if quick else case.full:
                row, cur = run_case(case, dx, out / "runs" / case.name / profile / f"dx_{dx:.5g}", quick, profile,
                                    overrides)
                rows.append(row)
                if cur:
                    curves.setdefault(case.name, {})[profile] = cur  # the finest run, last, is plotted
                head = next(iter(case.metrics))
                log(f"{case.name} [{profile}] {row['label']}: {row['particles']} particles, "
                    f"{row['wall_time_s']:.1f} s, {row['status']}, {head} = "
                    f"{row['errors'].get(head, float('nan')):.4g}" + (f" ({row['reason']})" if row["reason"] else ""))
    command = ("sph-ros validate" + (" --quick" if quick else "") + (f" --cases {' '.join(names)}" if names else "")
               + ("" if tuple(profiles) == PROFILE_NAMES else f" --profiles {' '.join(profiles)}")
               + (f" --set {' '.join(overrides)}" if overrides else ""))
    meta = {"command": command, "profiles": list(profiles),
            "mode": "quick" if quick else "full", "started": started, "total_wall_s": time.perf_counter() - t0,
            "threads": int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1))}
    orders = report.summarise(cases, rows)
    plots = report.plot(out, cases, rows, curves)
    report.write_json(out / "results.json", cases, rows, orders, meta)
    report.write_markdown(out / "report.md", cases, rows, orders, meta, plots)
    return {"meta": meta, "rows": rows, "orders": orders}


def main(args):
    out = args.out or ("runs/validation_quick" if args.quick else "runs/validation")
    try:
        res = validate(out, args.quick, args.cases, profiles=args.profiles or PROFILE_NAMES,
                       overrides=args.overrides)
    except ValueError as e:
        print(f"sph-ros validate: {e}", file=sys.stderr)
        return 2
    failed = [r for r in res["rows"] if r["status"] != "stable"]
    print(f"wrote {out}/report.md, {out}/results.json and plots; {len(res['rows'])} runs, "
          f"{len(failed)} not stable, {res['meta']['total_wall_s']:.0f} s")
    return 1 if failed else 0
