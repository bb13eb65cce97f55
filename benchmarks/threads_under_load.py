"""How the solver's speed degrades when the machine is busy, per Numba threading layer and thread count.

    python benchmarks/threads_under_load.py [--scene config/wave_flume_deck_2d.yaml] [--steps 400]

For each load L in 0, 1, 2 (L busy-looping processes started beside it) and each variant (threading
layer omp with GNU OpenMP's default spinning wait, with OMP_WAIT_POLICY=PASSIVE, with GOMP_SPINCOUNT
10^4 and 10^5; workqueue; 1 and 2 threads), one child process builds the scene, warms up, and times `--steps` solver steps. Variants
run in turns within each load level, and each is run twice (best kept), so that their ratios share the
machine's state. Prints one table: steps per second, and the ratio to the same variant at load 0.
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHILD = r"""
import json, sys, time
import numba
numba.set_num_threads(int(sys.argv[2]))
from sph_ros.core.solver import Solver
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup
s = Solver(build_setup(load_scene(sys.argv[1])))
for _ in range(50):
    s.step()
n = int(sys.argv[3])
t0 = time.perf_counter()
for _ in range(n):
    s.step()
wall = time.perf_counter() - t0
print(json.dumps({"steps_per_s": n / wall, "particles": s.n_active, "layer": numba.threading_layer()}))
"""
VARIANTS = {  # label -> (extra environment, threads)
    "omp 2T": ({"NUMBA_THREADING_LAYER": "omp"}, 2),
    "omp passive 2T": ({"NUMBA_THREADING_LAYER": "omp", "OMP_WAIT_POLICY": "PASSIVE"}, 2),
    "omp spin 1e4 2T": ({"NUMBA_THREADING_LAYER": "omp", "GOMP_SPINCOUNT": "10000"}, 2),
    "omp spin 1e5 2T": ({"NUMBA_THREADING_LAYER": "omp", "GOMP_SPINCOUNT": "100000"}, 2),
    "workqueue 2T": ({"NUMBA_THREADING_LAYER": "workqueue"}, 2),
    "omp 1T": ({"NUMBA_THREADING_LAYER": "omp"}, 1),
}


def _child(scene, env, threads, steps):
    r = subprocess.run([sys.executable, "-c", CHILD, scene, str(threads), str(steps)], capture_output=True,
                       text=True, cwd=ROOT, env={**os.environ, **env}, timeout=900)
    if r.returncode:
        raise RuntimeError(r.stderr[-2000:])
    return json.loads(r.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default=str(ROOT / "config" / "wave_flume_deck_2d.yaml"))
    ap.add_argument("--steps", type=int, default=400)
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}")
    res = {}
    for load in (0, 1, 2):
        hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(load)]
        try:
            time.sleep(1.0)
            for _ in range(2):
                for label, (env, threads) in VARIANTS.items():
                    r = _child(args.scene, env, threads, args.steps)
                    key = (label, load)
                    res[key] = max(res.get(key, 0.0), r["steps_per_s"])
        finally:
            for h in hogs:
                h.kill()
    print(f"load average after: {os.getloadavg()}")
    print("| variant | load 0 steps/s | load 1 | load 2 | load 1 / load 0 | load 2 / load 0 |")
    print("| --- | --- | --- | --- | --- | --- |")
    for label in VARIANTS:
        a, b, c = (res[(label, k)] for k in (0, 1, 2))
        print(f"| {label} | {a:.0f} | {b:.0f} | {c:.0f} | {b / a:.2f} | {c / a:.2f} |")


if __name__ == "__main__":
    main()
