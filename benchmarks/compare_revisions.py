"""Throughput of this tree against another git revision, measured alternately in one run.

    python benchmarks/compare_revisions.py REV [--cases 2:0.0105:2,3:0.029:2] [--steps 40] [--rounds 2]

REV is exported with `git archive` into a temporary folder. Each round runs every case once in each
tree (a fresh process each, 2 threads, the same cached flowing state as `sph-ros bench`, warm-up steps
first) and prints the particle-steps per second of both and their ratio; the best round per tree is
summarised at the end. Alternating the trees in one run is what makes the ratio meaningful on a noisy
machine: say in your note what else ran.
"""
import argparse
import contextlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHILD = r"""
import json, sys, time
sys.path.insert(0, sys.argv[1])
import numba
from sph_ros import bench
dim, dx_c, k, steps, out = int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), sys.argv[6]
numba.set_num_threads(2)
s = bench._flowing_solver(dim, dx_c, k, out)
for _ in range(5):
    s.step()
t0 = time.perf_counter()
for _ in range(steps):
    s.step()
wall = time.perf_counter() - t0
print(json.dumps({"particles": s.n_active, "rate": s.n_active * steps / wall}))
"""


def run(tree, case, steps, out):
    dim, dx_c, k = case
    r = subprocess.run([sys.executable, "-c", CHILD, str(tree), str(dim), str(dx_c), str(k), str(steps), out],
                       capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(tree)})
    if r.returncode != 0:
        raise RuntimeError(r.stderr[-2000:])
    return json.loads(r.stdout.strip().splitlines()[-1])


@contextlib.contextmanager
def exported(rev):
    """A temporary folder holding `git archive REV` of this repository."""
    with tempfile.TemporaryDirectory() as other:
        arch = subprocess.run(["git", "-C", str(ROOT), "archive", rev], capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", other], input=arch, check=True)
        yield Path(other)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rev")
    ap.add_argument("--cases", default="2:0.0105:2,3:0.029:2", help="dim:coarse_dx:k, comma-separated")
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--out", default="runs/bench", help="folder of the cached flowing states")
    a = ap.parse_args()
    cases = [(int(d), float(x), int(k)) for d, x, k in (c.split(":") for c in a.cases.split(","))]
    Path(a.out).mkdir(parents=True, exist_ok=True)
    with exported(a.rev) as other:
        best = {}
        for rnd in range(a.rounds):
            for case in cases:
                theirs = run(other, case, a.steps, os.path.abspath(a.out))
                ours = run(ROOT, case, a.steps, os.path.abspath(a.out))
                for who, r in (("rev", theirs), ("this", ours)):
                    best[(case, who)] = max(best.get((case, who), 0.0), r["rate"])
                print(f"round {rnd + 1} {case[0]}D {ours['particles']} particles: {a.rev} "
                      f"{theirs['rate'] / 1e6:.2f} M, this tree {ours['rate'] / 1e6:.2f} M particle-steps/s, "
                      f"ratio {ours['rate'] / theirs['rate']:.2f}", flush=True)
        for case in cases:
            print(f"best of {a.rounds}: {case[0]}D dx_c={case[1]} k={case[2]}: this / {a.rev} = "
                  f"{best[(case, 'this')] / best[(case, 'rev')]:.2f}")


if __name__ == "__main__":
    main()
