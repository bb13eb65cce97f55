"""`sph-ros bench`: solver throughput on 2D and 3D dam breaks from a flowing state, on 1 and 2 threads,
with pair interactions, peak memory, JIT compile and warm start, this machine's memory bandwidth
measured in the same run, and PySPH's 2D dam break side by side when a PySPH interpreter is given.

Every measurement runs in its own child process (`python -m sph_ros.bench --child KIND ...`), so that
peak memory and start-up are those of one case. Results: bench.json and bench.md in --out.

Flowing state: the dam break is first run at k times the spacing up to t_flow (cached in --out), then
each fluid particle is split into k^d children on its own k-times finer sub-lattice, jittered by
+-0.1 dx, with the parent's velocity and density, inside the boundary of the fine scene; SETTLE steps
at CFL SETTLE_CFL let the jittered children settle (at the modern profile's CFL 0.3 the 3D 396k state
lost a splash particle to the density guard within 26 steps), then a few warm-up steps at the
scene's own CFL follow before timing. At k = 1 the coarse run itself is timed.
"""
import argparse
import dataclasses
import json
import math
import os
import platform
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from .paths import config_dir

ROOT = Path(__file__).resolve().parent.parent
SCENES = {2: config_dir() / "bench_dam_break_2d.yaml", 3: config_dir() / "dam_break_3d.yaml"}
T_FLOW = {2: 0.25, 3: 0.15}  # s: the front has run about one column width (T = t sqrt(2 g / L) ~ 1.1)
PEER = ROOT / "benchmarks" / "pysph_dam_break_2d.py"
DEFAULT_PEER_PYTHON = "/tmp/pysph-venv/bin/python"

# (dim, coarse dx, k): fine dx = coarse dx / k. 2D sizes ~23k, 82k, 309k, 477k particles; 3D ~54k, 95k, 412k.
FULL = [(2, 0.0105, 1), (2, 0.0105, 2), (2, 0.0105, 4), (2, 0.0105, 5), (3, 0.029, 2), (3, 0.023, 2), (3, 0.0195, 3)]
QUICK = [(2, 0.021, 1), (2, 0.021, 2), (3, 0.04, 2)]
# the scheme-cost rows' states: 2D 82k, 3D 54k particles (quick: 2D 21k, 3D 13k); in 3D the walls are a larger
# share of the particles, and mDBC's ghost pass scales with the wetted ones
COST_FULL = [(2, 0.0105, 2), (3, 0.029, 2)]
COST_QUICK = [(2, 0.021, 2), (3, 0.04, 2)]
PARTICLE_STEPS = {2: 1e7, 3: 5e6}  # work per timed window (full run; quick: a tenth)
PROFILES = ("seed", "modern")  # every case runs under both (physics.profile)
SPEEDUP_ROUNDS = 6  # pairs of short 1- and 2-thread windows for the paired 2T/1T (_interleaved_speedup)


def add_arguments(p):
    p.add_argument("--quick", action="store_true", help="small sizes and short windows (about a minute)")
    p.add_argument("--out", default="runs/bench", help="folder for bench.json, bench.md and cached states")
    p.add_argument("--peer-python", default=DEFAULT_PEER_PYTHON,
                   help="Python with PySPH installed, for the side-by-side 2D run ('' to skip)")
    p.add_argument("--child", default=None, help=argparse.SUPPRESS)  # internal: one measurement per process
    p.add_argument("--case", default=None, help=argparse.SUPPRESS)


# --- child processes --------------------------------------------------------------------------------

def _coarse_state(dim, dx_c, out):
    """Fluid (pos, vel, rho) of the dam break at spacing dx_c at t_flow, run once and cached."""
    from .core.particles import FLUID
    from .core.solver import Solver
    from .scene import load_scene
    from .scene.geometry import build_setup

    path = Path(out) / f"flowing_{dim}d_dx{dx_c:g}_t{T_FLOW[dim]:g}.npz"
    if path.exists():
        z = np.load(path)
        return z["pos"], z["vel"], z["rho"]
    path.parent.mkdir(parents=True, exist_ok=True)
    s = Solver(build_setup(load_scene(SCENES[dim], [f"resolution.dx={dx_c}"])))
    while s.t < T_FLOW[dim]:
        s.step()
    pos, vel, rho = (a.copy() for a in s.fluid())
    keep = s.p.kind[:s.n_fluid] == FLUID
    np.savez(path, pos=pos[keep], vel=vel[keep], rho=rho[keep])
    return pos[keep], vel[keep], rho[keep]


def _flowing_solver(dim, dx_c, k, out, seed=1, overrides=()):
    """A Solver at spacing dx_c / k in the flowing state (see the module docstring), with the scene
    overrides given (e.g. the profile)."""
    from .core.particles import FLUID, ParticleSet
    from .core.solver import Solver
    from .scene import load_scene
    from .scene.geometry import build_setup, particle_masses

    pos_c, vel_c, rho_c = _coarse_state(dim, dx_c, out)
    dx = dx_c / k
    scene = load_scene(SCENES[dim], [f"resolution.dx={dx}", *overrides])
    setup = build_setup(scene)
    parts = setup.particles
    fl = parts.kind == FLUID
    h = parts.h[fl][0]
    walls = ParticleSet(**{f: getattr(parts, f)[~fl] for f in ParticleSet.FIELDS})
    grid = (np.arange(k) + 0.5 - 0.5 * k) * dx
    offs = np.stack(np.meshgrid(*[grid] * dim, indexing="ij"), axis=-1).reshape(-1, dim)
    rng = np.random.default_rng(seed)
    pos = (pos_c[:, None, :] + offs[None, :, :]).reshape(-1, dim)
    if k > 1:
        pos += rng.uniform(-0.1 * dx, 0.1 * dx, pos.shape)
    m = len(offs)
    n = len(pos)
    rho = np.repeat(rho_c, m)
    mass = particle_masses(scene.physics, rho, np.full(n, dx ** dim))  # each child's density is its parent's
    fluid = ParticleSet(pos=pos, vel=np.repeat(vel_c, m, axis=0), rho=rho, mass=mass,
                        h=np.full(n, h), kind=np.zeros(n, np.int8), body=np.full(n, -1, np.int32),
                        normal=np.zeros((n, dim)), area=np.zeros(n), depth=np.zeros(n), relax=np.zeros(n, np.int8),
                        pos0=pos.copy(),
                        pid=np.zeros(n, np.int64))
    allp = ParticleSet.concat([fluid, walls])
    allp.pid = np.arange(allp.n, dtype=np.int64)
    setup = dataclasses.replace(setup, particles=allp)
    del parts, walls, fluid, allp, pos, rho, mass  # only the setup's particles remain, which the solver takes over
    s = Solver(setup)
    if k > 1:
        cfl, setup.cfl = setup.cfl, min(setup.cfl, SETTLE_CFL)
        for _ in range(SETTLE):
            s.step()
        setup.cfl = cfl
    return s


SETTLE, SETTLE_CFL = 20, 0.1  # steps and CFL number that let a refined state settle before it is timed
# The refined 3D states run at CFL 0.2 under both profiles: at the modern profile's 0.3 the 396k state is
# caught by the density guard at step 43, even after settling (a child of the splash expands to 0.41
# rho0). Particle-steps per second do not depend on the CFL number; the 2D rows (PySPH's case) keep
# each profile's own.
CASE_CFL = {2: [], 3: ["time.cfl=0.2"]}


def _pairs_within(s):
    """Listed pairs within the kernel's support (what the pair loops actually interact), each pair once."""
    half = 0.5 * s.kernel.support
    from numba import njit, prange

    @njit(parallel=True, cache=True)
    def count(n, pos, h, ptr, cnt, nbr, half):
        total = 0
        for i in prange(n):
            c = 0
            for k in range(ptr[i], ptr[i] + cnt[i]):
                j = nbr[k]
                r2 = 0.0
                for d in range(pos.shape[1]):
                    e = pos[i, d] - pos[j, d]
                    r2 += e * e
                rc = half * (h[i] + h[j])
                if r2 < rc * rc:
                    c += 1
            total += c
        return total

    return int(count(s.n_active, s.p.pos, s.p.h, s.nl.ptr, s.nl.cnt, s.nl.nbr, half))


def _window(s, steps, threads):
    import numba

    numba.set_num_threads(threads)
    b0, t0 = s.nl.builds, s.t
    pairs0, within0 = s.pairs_listed, _pairs_within(s)
    w0, c0 = time.perf_counter(), time.process_time()
    for _ in range(steps):
        s.step()
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    pairs1, within1 = s.pairs_listed, _pairs_within(s)
    n = s.n_active
    listed = 0.5 * (pairs0 + pairs1)
    within = 0.5 * (within0 + within1)
    return {"threads": threads, "steps": steps, "wall_s": wall, "cpu_s": cpu, "particle_steps_per_s": steps * n / wall,
            "particle_steps_per_cpu_s": steps * n / cpu,  # on 1 thread: the rate had it had a core to itself
            "pairs_listed_per_particle": listed / n, "pairs_within_support_per_particle": within / n,
            "pair_interactions_per_s": s.integrator.evaluations * within * steps / wall,  # each pair once
            "neighbour_builds": s.nl.builds - b0, "sim_time_s": s.t - t0, "sim_s_per_wall_s": (s.t - t0) / wall}


def _interleaved_speedup(s, steps, rounds):
    """2 threads over 1 as the median over rounds of one 1-thread and one 2-thread window of `steps` steps
    each, back to back (which goes first alternates; one untimed step after each switch, as the threads
    wake): a ratio of two windows a second apart, where the machine's speed drifts by tens of percent
    between the case's long windows. Returns (median, [min, max])."""
    import statistics

    import numba

    ratios = []
    for r in range(rounds):
        per_step = {}
        for threads in ((1, 2) if r % 2 == 0 else (2, 1)):
            numba.set_num_threads(threads)
            s.step()
            t0 = time.perf_counter()
            for _ in range(steps):
                s.step()
            per_step[threads] = (time.perf_counter() - t0) / steps
        ratios.append(per_step[1] / per_step[2])
    return statistics.median(ratios), [min(ratios), max(ratios)]


def _solver_bytes(s):
    """Bytes of the particle arrays and of the arrays the solver, its neighbour list and its integrator
    hold (each array once), and of the initial state kept for reset."""
    objs = (s, s.nl, s.integrator)
    arrays = [getattr(s.p, f) for f in s.p.FIELDS] + [v for o in objs for v in vars(o).values()]
    arrays += list(s.initial.values())
    arrays = {id(a): a for a in arrays if isinstance(a, np.ndarray)}
    return sum(a.nbytes for a in arrays.values())


def child_case(spec, out, quick, profile):
    import numba  # noqa: F401 (the baseline below includes the interpreter, numpy, Numba and the project)

    from .core import solver  # noqa: F401
    from .scene import geometry  # noqa: F401

    dim, dx_c, k = spec
    base_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    s = _flowing_solver(dim, dx_c, k, out, overrides=[f"physics.profile={profile}", *CASE_CFL[dim]])
    for _ in range(10):  # warm-up: JIT cache load, first rebuilds after the split
        s.step()
    work = PARTICLE_STEPS[dim] * (0.1 if quick else 1.0)
    steps = int(min(max(work / s.n_active, 10), 400))
    runs = [_window(s, steps, 2), _window(s, steps, 1), _window(s, steps, 2)]
    two = [r for r in runs if r["threads"] == 2]
    best2 = max(two, key=lambda r: r["particle_steps_per_s"])
    paired, paired_range = _interleaved_speedup(s, max(steps // 4, 5), 3 if quick else SPEEDUP_ROUNDS)
    return {"dim": dim, "dx": dx_c / k, "k": k, "profile": profile, "integrator": s.setup.integrator,
            "scheme": s.setup.scheme._asdict(), "fluid": s.n_fluid, "boundary": s.n_boundary,
            "particles": s.n_active, "t": s.t, "threads_2": best2, "threads_1": runs[1],
            "speedup_2_over_1": best2["particle_steps_per_s"] / runs[1]["particle_steps_per_s"],
            "speedup_2_over_1_paired": paired, "speedup_2_over_1_paired_range": paired_range,
            "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
            "rss_before_particles_bytes": base_rss, "solver_array_bytes": _solver_bytes(s),
            "skin_over_support": s.setup.skin_factor, "max_density_error": s.density_error()}


# What the kernel, delta-SPH, XSPH and mDBC cost: (label, overrides), all on the modern profile's
# integrator; each label is the one before its last " + " plus one option.
SCHEME_COST = [
    ("cubic spline", ["resolution.kernel=cubic_spline", "physics.density_diffusion=0"]),
    ("cubic spline + delta-SPH Fourtakas 0.1", ["resolution.kernel=cubic_spline", "physics.density_diffusion=0.1",
                                                "physics.diffusion_variant=fourtakas"]),
    ("Wendland C2", ["resolution.kernel=wendland_c2", "physics.density_diffusion=0"]),
    ("Wendland C2 + delta-SPH Fourtakas 0.1", ["resolution.kernel=wendland_c2", "physics.density_diffusion=0.1",
                                               "physics.diffusion_variant=fourtakas"]),
    ("Wendland C2 + delta-SPH Fourtakas 0.1 + XSPH 0.5", ["resolution.kernel=wendland_c2",
                                                          "physics.density_diffusion=0.1",
                                                          "physics.diffusion_variant=fourtakas",
                                                          "physics.xsph_eps=0.5"]),
    ("Wendland C2 + delta-SPH Fourtakas 0.1 + mDBC", ["resolution.kernel=wendland_c2", "physics.density_diffusion=0.1",
                                                      "physics.diffusion_variant=fourtakas", "boundary.method=mdbc"]),
]


def _base_label(label):
    """The SCHEME_COST variant without the last option of label (label itself for a first variant)."""
    return " + ".join(label.split(" + ")[:-1]) or label


def child_scheme_cost(spec, out, quick):
    """Time per rate evaluation and per step of each SCHEME_COST variant on one flowing state, 2 threads.
    The variants run in turns, a short window each, the order rotated every round, and each variant's cost
    is the median over the rounds of its window against its base's in the same round: on this machine the
    speed of one configuration drifts by tens of percent within a minute, and a ratio taken a few
    milliseconds apart cancels that drift where a best-of-N of each does not."""
    import statistics

    import numba

    numba.set_num_threads(2)
    dim, dx_c, k = spec
    solvers = []
    for label, ov in SCHEME_COST:
        s = _flowing_solver(dim, dx_c, k, out, overrides=["physics.profile=modern", *CASE_CFL[dim], *ov])
        for _ in range(10):
            s.step()
        solvers.append((label, s))
    # a window of steps holds several neighbour rebuilds (one every 4-5 steps on these states): with 10 steps
    # a window held two or three, and the rounds' ratios spread over 1.03-1.38 against 1.12-1.21 with 40
    n_rates, n_steps, rounds = (5, 5, 8) if quick else (10, 40, 12)
    times = {label: ([], []) for label, _ in SCHEME_COST}
    for r in range(rounds):
        for label, s in solvers[r % len(solvers):] + solvers[:r % len(solvers)]:
            t0 = time.perf_counter()
            for _ in range(n_rates):
                s._rates()
            t1 = time.perf_counter()
            for _ in range(n_steps):
                s.step()
            t2 = time.perf_counter()
            times[label][0].append((t1 - t0) / n_rates)
            times[label][1].append((t2 - t1) / n_steps)
    variants = []
    for label, _ in SCHEME_COST:
        rates, steps = times[label]
        base = times[_base_label(label)][1]
        ratios = [a / b for a, b in zip(steps, base)]
        variants.append({"label": label, "rates_s": statistics.median(rates), "step_s": statistics.median(steps),
                         "step_over_base": statistics.median(ratios),
                         "step_over_base_range": [min(ratios), max(ratios)]})
    return {"dim": dim, "dx": dx_c / k, "particles": solvers[0][1].n_active, "rounds": rounds,
            "rates_per_window": n_rates, "steps_per_window": n_steps, "variants": variants}


def child_prepare(spec, out):
    dim, dx_c, _ = spec
    _coarse_state(dim, dx_c, out)
    return {"prepared": [dim, dx_c]}


def child_startup(dim):
    """Build the default scene of dim and take one step; prints 'stepping' as soon as it has."""
    t0 = time.perf_counter()
    from .core.solver import Solver
    from .scene import load_scene
    from .scene.geometry import build_setup

    scene = config_dir() / ("dam_break_2d.yaml" if dim == 2 else "dam_break_3d.yaml")
    s = Solver(build_setup(load_scene(scene)))
    t1 = time.perf_counter()
    s.step()
    print("stepping", flush=True)
    return {"imports_and_setup_s": t1 - t0, "first_step_s": time.perf_counter() - t1}


def child_bandwidth():
    """Fused triad a = b + s c (Numba, parallel) over 3 x 128 MiB: GB/s counting 24 bytes per element."""
    import numba
    from numba import njit, prange

    @njit(parallel=True)
    def triad(a, b, c, s):
        for i in prange(a.shape[0]):
            a[i] = b[i] + s * c[i]

    n = 1 << 24
    a, b, c = np.zeros(n), np.ones(n), np.full(n, 2.0)
    res = {}
    for threads in (1, 2):
        numba.set_num_threads(threads)
        triad(a, b, c, 3.0)
        best = min(_timed(triad, a, b, c, 3.0) for _ in range(7))
        res[f"triad_gb_s_{threads}_threads"] = 24 * n / best / 1e9
    return res


def _timed(f, *args):
    t0 = time.perf_counter()
    f(*args)
    return time.perf_counter() - t0


# --- bytes per particle-step (model) ------------------------------------------------------------------

def streamed_bytes_per_particle_step(case):
    """Bytes the passes of one step stream from memory per particle, counting each array a pass reads
    or writes once (neighbour data gathered by the pair loops assumed cache-resident after the reorder,
    as the particles are sorted by cell), plus the int32 neighbour indices of both rate evaluations."""
    dim, nf, nb = case["dim"], case["fluid"], case["boundary"]
    n = nf + nb
    v = 8 * dim
    eos = 40 * n  # rho in; P, P/rho^2, c, R out
    fluid = nf * (24 + 2 * v + 5 * 8 + 3 * v + 2 * 8 + 2 * v + 7 * 8)  # ptr/split, own data, out, gathered
    bnd = nb * (8 + 8)  # drho zeroed, then written by the fluid rows' pairs
    pairs = 4 * case["threads_2"]["pairs_listed_per_particle"] * n
    evaluations = 2 if case["integrator"] == "predictor_corrector" else 1
    rates = evaluations * (eos + fluid + bnd + pairs)
    advance = nf * (9 * v + 5 * v) + n * (32 + 24)  # two position updates (PC, symplectic; Verlet: one, as much)
    guard = n * (2 * v + 9)
    return (rates + advance + guard) / n


# --- orchestration ------------------------------------------------------------------------------------

def _run_child(args, env=None, timeout=1800):
    cmd = [sys.executable, "-m", "sph_ros.bench", "--child"] + args
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=ROOT,
                       env={**os.environ, "PYTHONPATH": str(ROOT), **(env or {})})
    if r.returncode != 0:
        raise RuntimeError(f"bench child {' '.join(args)} failed:\n{r.stderr[-3000:]}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def _startup(dim):
    """JIT compile with an empty cache, then a second process with the cache warm (spawn to stepping)."""
    res = {}
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "PYTHONPATH": str(ROOT), "NUMBA_CACHE_DIR": cache}
        for label in ("cold", "warm"):
            with tempfile.TemporaryFile("w+") as err:
                t0 = time.perf_counter()
                p = subprocess.Popen([sys.executable, "-m", "sph_ros.bench", "--child", "startup", "--case",
                                      str(dim)], stdout=subprocess.PIPE, stderr=err, text=True, cwd=ROOT, env=env)
                line = p.stdout.readline()
                t_step = time.perf_counter() - t0
                rest = p.stdout.read()
                p.wait(timeout=600)
                if p.returncode != 0 or line.strip() != "stepping":
                    err.seek(0)
                    raise RuntimeError(f"startup child failed:\n{err.read()[-3000:]}")
            res[label] = {"spawn_to_stepping_s": t_step, **json.loads(rest.strip().splitlines()[-1])}
    return res


def _scene_c0():
    """The 2D bench scene's speed of sound, given to the peer so that both run the same case."""
    from .scene import load_scene
    from .scene.derived import sound_speed

    return sound_speed(load_scene(SCENES[2]))


def _peer(python, dx, steps, threads, c0):
    """PySPH's 2D dam break at dx and c0: particles, steps, solver-loop wall and simulated time."""
    with tempfile.TemporaryDirectory() as d:
        r = subprocess.run([python, str(PEER), "--c0", f"{c0:.6g}", "--dx", str(dx), "--max-steps", str(steps),
                            "--openmp",
                            "--disable-output", "-d", d], capture_output=True, text=True, timeout=1800,
                           env={**os.environ, "OMP_NUM_THREADS": str(threads)})
    m = re.search(r"Run took: ([0-9.eE+-]+) secs", r.stdout)
    if r.returncode != 0 or not m:
        raise RuntimeError(f"PySPH run failed:\n{(r.stdout + r.stderr)[-2000:]}")
    info = json.loads(r.stderr.strip().splitlines()[-1])
    n = info["fluid"] + info["boundary"]
    wall = float(m.group(1))
    return {"dx": dx, "threads": threads, "fluid": info["fluid"], "boundary": info["boundary"], "particles": n,
            "steps": info["steps"], "wall_s": wall, "particle_steps_per_s": info["steps"] * n / wall,
            "sim_time_s": info["t"], "dt_last_s": info["dt"], "c0": info.get("c0"),
            # at its own steady time step: PySPH ramps dt up over its first 50 steps (n_damp)
            "sim_s_per_wall_s": info["dt"] * info["steps"] / wall}


def _peer_available(python):
    if not python or not Path(python).exists():
        return f"no PySPH interpreter at {python!r}" if python else "skipped (--peer-python '')"
    r = subprocess.run([python, "-c", "import pysph"], capture_output=True, text=True)
    return None if r.returncode == 0 else f"{python} cannot import pysph"


def _load():
    try:
        return [float(x) for x in Path("/proc/loadavg").read_text().split()[:3]]
    except OSError:
        return None


def run_bench(out, quick, peer_python):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    specs = QUICK if quick else FULL
    result = {"command": "sph-ros bench" + (" --quick" if quick else "") + f" --out {out}",
              "machine": {"cpus": os.cpu_count(), "processor": platform.processor() or platform.machine(),
                          "python": platform.python_version()},
              "load_before": _load(), "cases": [], "peer": None}
    import numba

    result["machine"]["numba"] = numba.__version__
    print("memory bandwidth ...", flush=True)
    result["bandwidth"] = _run_child(["bandwidth"])
    print("JIT compile and warm start ...", flush=True)
    result["startup"] = {f"{d}d": _startup(d) for d in (2, 3)}
    for spec in {(d, dx, 1) for d, dx, _ in specs}:
        print(f"flowing state {spec[0]}D at dx = {spec[1]} ...", flush=True)
        _run_child(["prepare", "--case", json.dumps([*spec, str(out)])])
    for spec in specs:
        for profile in PROFILES:
            print(f"case {spec[0]}D dx = {spec[1] / spec[2]:.5g}, profile {profile} ...", flush=True)
            c = _run_child(["case", "--case", json.dumps([*spec, str(out), quick, profile])])
            c["bytes_per_particle_step"] = streamed_bytes_per_particle_step(c)
            result["cases"].append(c)
            _print_case(c)
    result["scheme_cost"] = []
    for cost_spec in (COST_QUICK if quick else COST_FULL):
        print(f"scheme cost at {cost_spec[0]}D dx = {cost_spec[1] / cost_spec[2]:.5g} ...", flush=True)
        result["scheme_cost"].append(_run_child(["scheme_cost", "--case", json.dumps([*cost_spec, str(out), quick])]))
    why_not = _peer_available(peer_python)
    if why_not:
        result["peer"] = {"skipped": why_not}
        print(f"PySPH peer: {why_not}", flush=True)
    else:
        runs = []
        c0 = _scene_c0()
        for dx in sorted({c["dx"] for c in result["cases"] if c["dim"] == 2 and c["k"] in ((2,) if quick else (2, 4))}):
            ours = [c for c in result["cases"] if c["dim"] == 2 and c["dx"] == dx]
            steps = max(60 if quick else 200, int(PARTICLE_STEPS[2] * (0.05 if quick else 0.5) / ours[0]["particles"]))
            for threads in (2, 1):
                print(f"PySPH dx = {dx:.5g}, {threads} thread(s) ...", flush=True)
                pr = _peer(peer_python, dx, steps, threads, c0)
                pr["ours"] = {}
                for c in ours:
                    t = c[f"threads_{threads}"]
                    pr["ours"][c["profile"]] = {
                        "particles": c["particles"], "particle_steps_per_s": t["particle_steps_per_s"],
                        "sim_s_per_wall_s": t["sim_s_per_wall_s"],
                        "ratio_particle_steps": t["particle_steps_per_s"] / pr["particle_steps_per_s"],
                        "ratio_sim_time": t["sim_s_per_wall_s"] / pr["sim_s_per_wall_s"]}
                runs.append(pr)
        result["peer"] = {"code": "PySPH " + _peer_version(peer_python), "c0": c0, "runs": runs}
    result["load_after"] = _load()
    (out / "bench.json").write_text(json.dumps(result, indent=2))
    (out / "bench.md").write_text(markdown(result))
    print(f"wrote {out / 'bench.json'} and {out / 'bench.md'}")
    return result


def _peer_version(python):
    r = subprocess.run([python, "-c", "import pysph; print(pysph.__version__)"], capture_output=True, text=True)
    return r.stdout.strip()


def _print_case(c):
    t2, t1 = c["threads_2"], c["threads_1"]
    print(f"  {c['profile']}: {c['particles']} particles ({c['fluid']} fluid): "
          f"{t2['particle_steps_per_s'] / 1e6:.2f} M "
          f"particle-steps/s on 2 threads, {t1['particle_steps_per_s'] / 1e6:.2f} M on 1 "
          f"({c['speedup_2_over_1']:.2f}x; paired windows {c['speedup_2_over_1_paired']:.2f}x); "
          f"{c['peak_rss_bytes'] / c['particles']:.0f} B/particle peak RSS",
          flush=True)


def markdown(r):
    bw2 = r["bandwidth"]["triad_gb_s_2_threads"]
    lines = [f"Command: `{r['command']}`; load average before {r['load_before']}, after {r['load_after']} "
             f"({r['machine']['cpus']} CPUs, Numba {r['machine']['numba']}).", "",
             f"Memory bandwidth (fused Numba triad, 24 B/element): {r['bandwidth']['triad_gb_s_1_threads']:.1f} GB/s "
             f"on 1 thread, {bw2:.1f} GB/s on 2.", "",
             "| case | profile | particles (fluid) | steps | wall 2T (s) | M particle-steps/s 2T | 1T | 2T/1T | "
             "2T/1T, paired windows (median, range) | "
             "simulated s per wall s 2T | pairs/particle (listed, within the support; each pair once) | "
             "M pair interactions/s 2T | rebuilds | "
             "ns/particle-step 2T | B/particle-step (model) | share of bandwidth | "
             "peak RSS B/particle (above imports) | 1T CPU/wall | M particle-steps per CPU-s 1T |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
             " --- | --- |"]
    for c in r["cases"]:
        t2, t1 = c["threads_2"], c["threads_1"]
        bps = c["bytes_per_particle_step"]
        lines.append(
            f"| {c['dim']}D dx={c['dx']:.4g} | {c['profile']} | {c['particles']} ({c['fluid']}) | {t2['steps']} | "
            f"{t2['wall_s']:.2f} | {t2['particle_steps_per_s'] / 1e6:.2f} | {t1['particle_steps_per_s'] / 1e6:.2f} | "
            f"{c['speedup_2_over_1']:.2f} | {c['speedup_2_over_1_paired']:.2f} "
            f"({c['speedup_2_over_1_paired_range'][0]:.2f}-{c['speedup_2_over_1_paired_range'][1]:.2f}) | "
            f"{t2['sim_s_per_wall_s']:.4f} | {t2['pairs_listed_per_particle']:.1f}, "
            f"{t2['pairs_within_support_per_particle']:.1f} | {t2['pair_interactions_per_s'] / 1e6:.0f} | "
            f"{t2['neighbour_builds']} | {1e9 / t2['particle_steps_per_s']:.0f} | {bps:.0f} | "
            f"{bps * t2['particle_steps_per_s'] / (bw2 * 1e9):.0%} | {c['peak_rss_bytes'] / c['particles']:.0f} "
            f"({(c['peak_rss_bytes'] - c['rss_before_particles_bytes']) / c['particles']:.0f}) | "
            f"{t1['cpu_s'] / t1['wall_s']:.2f} | {t1['particle_steps_per_cpu_s'] / 1e6:.2f} |")
    lines += ["", "Start-up (spawn to first step done; cold = empty Numba cache, so it includes the JIT compile):", ""]
    for d, s in r["startup"].items():
        cold, warm = s["cold"]["spawn_to_stepping_s"], s["warm"]["spawn_to_stepping_s"]
        lines.append(f"- {d}: cold {cold:.1f} s, warm {warm:.1f} s")
    for sc in r["scheme_cost"]:
        lines += ["", f"What the kernel, delta-SPH, XSPH and mDBC cost ({sc['dim']}D dx = {sc['dx']:.4g}, "
                      f"{sc['particles']} particles, the modern profile otherwise (symplectic, h = 1.5 dx), 2 threads; "
                      f"the variants in turns, {sc['steps_per_window']} steps each, {sc['rounds']} rounds; medians, "
                      "and the median over the rounds of each variant's step against its base's in the same round):",
                  "",
                  "| variant | ms per rate evaluation | ms per step | per step against the variant without its last "
                  "option (rounds' range) |",
                  "| --- | --- | --- | --- |"]
        for v in sc["variants"]:
            lo, hi = v["step_over_base_range"]
            lines.append(f"| {v['label']} | {1e3 * v['rates_s']:.2f} | {1e3 * v['step_s']:.2f} | "
                         f"{v['step_over_base'] - 1:+.1%} ({lo - 1:+.0%} to {hi - 1:+.0%}) |")
    lines.append("")
    p = r["peer"]
    if p is None or "skipped" in p:
        lines.append(f"PySPH peer: not run ({p['skipped'] if p else 'not requested'}).")
    else:
        lines += [f"Side by side, same run: {p['code']}, its dam_break_2d example (WCSPH, Wendland quintic, PEC "
                  f"integrator: one rate evaluation per step, adaptive dt from 0.125 h/c0), h and m from dx, c0 = "
                  f"{p['c0']:.4g} m/s as ours, started from its lattice; ours from the flowing state. Simulated "
                  f"time per wall time: PySPH's at its last (steady) time step, as it ramps dt up over its first "
                  f"50 steps; ours over the timed window.", "",
                  "| dx | threads | PySPH particles | PySPH M particle-steps/s | PySPH simulated s per wall s | "
                  "ours: profile | particles | M particle-steps/s | simulated s per wall s | "
                  "ours / PySPH, particle-steps | ours / PySPH, simulated time |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for q in p["runs"]:
            for prof, o in q["ours"].items():
                lines.append(f"| {q['dx']:.4g} | {q['threads']} | {q['particles']} | "
                             f"{q['particle_steps_per_s'] / 1e6:.2f} | {q['sim_s_per_wall_s']:.4f} | {prof} | "
                             f"{o['particles']} | {o['particle_steps_per_s'] / 1e6:.2f} | "
                             f"{o['sim_s_per_wall_s']:.4f} | "
                             f"{o['ratio_particle_steps']:.2f} | {o['ratio_sim_time']:.2f} |")
    return "\n".join(lines) + "\n"


def child_main(kind, case):
    if kind == "bandwidth":
        return child_bandwidth()
    if kind == "startup":
        return child_startup(int(case))
    spec = json.loads(case)
    if kind == "prepare":
        return child_prepare(tuple(spec[:3]), spec[3])
    if kind == "scheme_cost":
        return child_scheme_cost(tuple(spec[:3]), spec[3], spec[4])
    return child_case(tuple(spec[:3]), spec[3], spec[4], spec[5])


def main(args):
    if args.child:
        print(json.dumps(child_main(args.child, args.case)))
        return 0
    run_bench(args.out, args.quick, args.peer_python)
    return 0


if __name__ == "__main__":
    ap = argparse.ArgumentParser(prog="sph-ros bench")
    add_arguments(ap)
    sys.exit(main(ap.parse_args()))
