"""A whole headless run under load: the thread tuner (default) against fixed thread counts.

    python benchmarks/run_under_load.py [SCENE] [--loads 0 1 2] [--t-end 10]

For each load L, L busy-looping processes run beside `sph-ros run SCENE` three times: tuned (no
thread count given), `--threads 2` and `--threads 1`. Prints the solver steps' wall time from each
run's summary.json and, for the tuned run, the steps taken with each thread count. Take it under the
timing lock with nothing else running, and write the load average before and after beside it.
"""
import argparse
import json
import multiprocessing
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VARIANTS = {"tuned": [], "2 threads": ["--threads", "2"], "1 thread": ["--threads", "1"]}


def _spin():
    while True:
        pass


def _run(scene, t_end, pre, out):
    cmd = [sys.executable, "-m", "sph_ros.cli", *pre, "run", str(scene), "--quiet", "--overwrite", "--out", str(out),
           "--t-end", str(t_end)]
    subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    return json.loads((out / "summary.json").read_text())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", nargs="?", default=str(ROOT / "config" / "wave_flume_deck_2d.yaml"))
    ap.add_argument("--loads", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--t-end", type=float, default=10.0)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for load in a.loads:
            hogs = [multiprocessing.Process(target=_spin, daemon=True) for _ in range(load)]
            for h in hogs:
                h.start()
            try:
                for name, pre in VARIANTS.items():
                    s = _run(a.scene, a.t_end, pre, Path(tmp) / f"{load}_{len(pre)}")
                    tuning = s.get("thread_tuning") or {}
                    print(f"load {load}, {name:9s}: {s['verdict']}, {s['steps']} steps, solver {s['wall_time_s']:.2f} s"
                          + (f", steps by threads {tuning['steps_by_threads']}" if tuning else ""), flush=True)
            finally:
                for h in hogs:
                    h.terminate()


if __name__ == "__main__":
    main()
