"""Per-step wall time of one scene's solver in this tree against a git revision, alternately in one run.

    python benchmarks/compare_scene.py REV [--scene config/wave_flume_deck_2d.yaml] [--steps 2000]
                                           [--rounds 8] [--threads 2] [--set FIELD=VALUE ...]

REV is exported with `git archive` into a temporary folder. Each round runs the scene once in each tree
(a fresh process each, the order swapped every round, warm-up steps first, so the compile is outside
the timing) and prints both per-step times and their ratio; the medians close the run. Alternating in
one run is what makes the ratio meaningful on a noisy machine: say in your note what else ran.
"""
import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

from compare_revisions import exported  # benchmarks/ is on sys.path when run as a script

ROOT = Path(__file__).resolve().parent.parent
CHILD = r"""
import json, sys, time
sys.path.insert(0, sys.argv[1])
import numba
numba.set_num_threads(int(sys.argv[4]))
from sph_ros.core.solver import Solver
from sph_ros.scene.geometry import build_setup
from sph_ros.scene.loader import load_scene
s = Solver(build_setup(load_scene(sys.argv[2], overrides=sys.argv[5:])))
for _ in range(60):
    s.step()
n = int(sys.argv[3])
t0 = time.perf_counter()
for _ in range(n):
    s.step()
print(json.dumps({"us_per_step": (time.perf_counter() - t0) / n * 1e6, "particles": s.n_active}))
"""


def run(tree, args):
    r = subprocess.run([sys.executable, "-c", CHILD, str(tree), str(ROOT / args.scene), str(args.steps),
                        str(args.threads), *args.set], capture_output=True, text=True, cwd=tree)
    if r.returncode:
        sys.exit(f"{tree}: {r.stderr[-2000:]}")
    return json.loads(r.stdout.strip().splitlines()[-1])["us_per_step"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rev")
    ap.add_argument("--scene", default="config/wave_flume_deck_2d.yaml")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], help="a scene override FIELD=VALUE (repeatable)")
    args = ap.parse_args()
    with exported(args.rev) as other:
        times = {"this": [], args.rev: []}
        trees = {"this": ROOT, args.rev: other}
        for r in range(args.rounds):
            for name in (("this", args.rev) if r % 2 == 0 else (args.rev, "this")):
                times[name].append(run(trees[name], args))
            a, b = times[args.rev][-1], times["this"][-1]
            print(f"round {r + 1}: {args.rev} {a:.0f} us, this tree {b:.0f} us a step, ratio {b / a:.3f}", flush=True)
    ratios = [b / a for a, b in zip(times[args.rev], times["this"])]
    print(f"median: {args.rev} {statistics.median(times[args.rev]):.0f} us, this tree "
          f"{statistics.median(times['this']):.0f} us a step; this / {args.rev} = {statistics.median(ratios):.3f} "
          f"(rounds {min(ratios):.3f}-{max(ratios):.3f})")


if __name__ == "__main__":
    main()
