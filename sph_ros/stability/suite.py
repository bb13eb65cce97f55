"""`sph-ros stability [--quick] [--out DIR]`: run the stiff and extreme suite and write its table
(stability.md and stability.json in DIR). Rows run in parallel worker processes, one Numba thread
each: the rows are small, and two single-threaded rows use two cores better than one row on two."""
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

from . import report
from .cases import EITHER, REFUSED, STABLE, cases
from .runner import run_case


def add_arguments(p):
    p.add_argument("--quick", action="store_true", help="coarse resolutions, shorter runs (CI; < 10 min on 2 cores)")
    p.add_argument("--out", default="runs/stability", help="folder for stability.md and stability.json")
    p.add_argument("--only", action="append", default=[], metavar="TEXT", help="run only rows whose name has TEXT")
    p.add_argument("--workers", type=int, default=None, help="parallel rows (default: the number of cores)")
    p.add_argument("--doc", default=None, metavar="MD",
                   help="also put the table into MD between its table markers, e.g. docs/stability.md")


def outcome_as_expected(row):
    e = row["expect"]
    if e == EITHER:
        return True
    if e == STABLE:
        return row["outcome"] == "stable"
    if e == REFUSED:
        return row["outcome"] == "refused"
    return row["outcome"] == "caught" and row["criterion"] in e


def as_expected(row):
    """The outcome is the expected one and every check of the row holds."""
    return outcome_as_expected(row) and all(c["ok"] for c in row["checks"])


def _one_thread():
    import numba

    numba.set_num_threads(1)


def _run(args):
    name, quick = args
    case = next(c for c in cases() if c.name == name)
    return run_case(case, quick)


def run_suite(quick, only=(), workers=None):
    """Run the rows (in the order of cases()); each row gets 'as_expected'."""
    names = [c.name for c in cases() if (not only or any(o in c.name for o in only)) and not (quick and c.full_only)]
    workers = max(1, min(workers or os.cpu_count() or 1, len(names)))
    with ProcessPoolExecutor(workers, mp_context=get_context("spawn"), initializer=_one_thread) as pool:
        rows = list(pool.map(_run, [(n, quick) for n in names]))
    for r in rows:
        r["as_expected"] = as_expected(r)
    return rows


def main(args):
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0, load0 = time.perf_counter(), os.getloadavg()[0]
    rows = run_suite(args.quick, args.only, args.workers)
    wall = time.perf_counter() - t0
    command = "sph-ros stability" + (" --quick" if args.quick else "") + (f" --doc {args.doc}" if args.doc else "")
    md = report.write(rows, out, args.quick, wall, command, (load0, os.getloadavg()[0]))
    if args.doc:
        report.insert(Path(args.doc), md.read_text())
    print(md.read_text())
    bad = [r["name"] for r in rows if not r["as_expected"] and not r["known"]]
    if bad:
        print(f"not as expected: {', '.join(bad)}", file=sys.stderr)
    return 1 if bad else 0
