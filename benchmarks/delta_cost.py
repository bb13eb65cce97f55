"""delta-SPH's extra time per step and per rate evaluation, as a ratio measured in one process.

    python benchmarks/delta_cost.py [SCENE] [KEY=VALUE ...] [--rounds 16]

Two solvers of this tree on the same scene under the modern profile, one with physics.density_diffusion
0.1 and one with 0, both first run to t = 0.3 s; then, in alternating order, windows of 100 steps and of
30 rate evaluations of each. Prints the medians and the median of the windows' ratios (issue 14's target:
at most 1.10 per step). Default scene: config/wave_flume_deck_2d.yaml; e.g. the bench's 2D dam break at
90k particles: config/bench_dam_break_2d.yaml resolution.dx=0.005. Time it under the timing lock with
nothing else running, and write the load average beside the figure.
"""
import argparse
import statistics
import time

from sph_ros.core.solver import Solver
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", nargs="?", default="config/wave_flume_deck_2d.yaml")
    ap.add_argument("overrides", nargs="*", metavar="KEY=VALUE")
    ap.add_argument("--rounds", type=int, default=16)
    a = ap.parse_args()
    solvers = {}
    for delta in (0.0, 0.1):
        s = Solver(build_setup(load_scene(a.scene, ["physics.profile=modern", f"physics.density_diffusion={delta}"]
                                          + a.overrides)))
        while s.t < 0.3:
            s.step()
        solvers[delta] = s
    print(f"{solvers[0.1].n_active} particles")
    steps, rates = {d: [] for d in solvers}, {d: [] for d in solvers}
    for r in range(a.rounds):
        for delta in ((0.0, 0.1) if r % 2 else (0.1, 0.0)):
            s = solvers[delta]
            t0 = time.perf_counter()
            for _ in range(100):
                s.step()
            steps[delta].append((time.perf_counter() - t0) / 100)
            t0 = time.perf_counter()
            for _ in range(30):
                s._rates()
            rates[delta].append((time.perf_counter() - t0) / 30)
    for name, t in (("per step", steps), ("per rate evaluation", rates)):
        off, on = t[0.0], t[0.1]
        ratio = statistics.median([y / x for x, y in zip(off, on)])
        print(f"{name}: {1e6 * statistics.median(off):.0f} us without delta-SPH, {1e6 * statistics.median(on):.0f} us "
              f"with it; median ratio {ratio:.3f}")


if __name__ == "__main__":
    main()
