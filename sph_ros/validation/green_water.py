"""Seed case 1 (Cox & Ortega set-up), green water on a fixed deck in 2D: the gauges with and without
the deck, the velocity profile at x = 8 m and the water on the deck, from two finished headless runs.
There are no Cox & Ortega data in the reference set (sph_ros/validation/data), so this reports what
the runs did, with no error against an experiment.

    NUMBA_NUM_THREADS=1 sph-ros run config/seed/green_water_deck_2d.yaml --out runs/gw_deck \\
        --set output.particles_every=0.04
    NUMBA_NUM_THREADS=1 sph-ros run config/seed/green_water_no_deck_2d.yaml --out runs/gw_no_deck
    python -m sph_ros.validation.green_water runs/gw_deck runs/gw_no_deck --out docs/validation

writes green_water_gauges.png, green_water_velocity_x8.png, green_water_on_deck.png and
green_water.json into --out. The water on the deck is read from the deck run's particle clouds
(its log/): the front is the largest x of the water above the deck's top over its length, the depth
at a station the highest particle above the deck within dx/2 of it plus dx/2 (a particle stands for
a cell of dx) less the deck's top.
"""
import argparse
import json
from pathlib import Path

import numpy as np

from ..io import topics as tp
from ..io.mcap_log import read_messages
from ..io.messages import cloud_points, decode
from ..measure import still_level
from ..scene import load_scene
from ..sweep import read_measurements
from . import metrics as mt
from .report import _save

STATIONS = (0.1, 0.3, 0.5)  # m behind the deck's front edge: where its water depth is read


def _run(folder):
    folder = Path(folder)
    summary = json.loads((folder / "summary.json").read_text())
    return summary, load_scene(summary["source"]), read_measurements(folder)


def _clouds(folder):
    """(t, x, z) of the fluid particles in every logged cloud."""
    for m in read_messages(Path(folder) / "log"):
        if m.topic != tp.PARTICLES:
            continue
        pts = cloud_points(decode(m.type_name, m.data))
        fluid = pts["kind"] == 0
        yield m.log_time * 1e-9, pts["x"][fluid].astype(float), pts["z"][fluid].astype(float)


def on_deck(folder, scene):
    """Times, front position and depth at STATIONS of the water on the deck (NaN where dry)."""
    deck = scene["structures"][0]
    x0, x1, top = deck["min"][0], deck["max"][0], deck["max"][-1]
    dx = scene["resolution"]["dx"]
    ts, front, depth = [], [], []
    for t, x, z in _clouds(folder):
        on = (z > top) & (x >= x0) & (x <= x1)
        ts.append(t)
        front.append(x[on].max() if on.any() else np.nan)
        d = []
        for s in STATIONS:
            near = on & (np.abs(x - (x0 + s)) <= 0.5 * dx)
            d.append(z[near].max() + 0.5 * dx - top if near.any() else np.nan)
        depth.append(d)
    return np.array(ts), np.array(front), np.array(depth)


def report(deck_dir, bare_dir, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (s_d, scene, c_d), (s_b, _, c_b) = _run(deck_dir), _run(bare_dir)
    gauges = scene["measurements"]["gauges"]
    deck = scene["structures"][0]
    res = {"runs": {}, "gauges": {}, "seed_numbers": "none: the seed describes this case's results in figures only "
                                                    "(no Cox & Ortega data in the reference set)"}
    for key, s in (("deck", s_d), ("no_deck", s_b)):
        res["runs"][key] = {k: s[k] for k in ("verdict", "reason", "steps", "sim_time_s", "wall_time_s", "compile_s",
                                              "particle_steps_per_s", "max_density_error", "threads")}
        res["runs"][key]["particles"] = s["particles"]

    fig, axes = plt.subplots(5, 3, figsize=(11, 11), sharex=True, sharey=True)
    for ax, g in zip(axes.flat, gauges):
        k = f"gauge.{g['name']}.eta"
        ax.plot(c_b["t"], c_b[k], lw=0.9, label="no deck")
        ax.plot(c_d["t"], c_d[k], lw=0.9, label="deck")
        ax.axhline(deck["min"][-1] - still_level(scene, g), color="k", lw=0.6, ls=":")
        ax.set_title(f"x = {g['x']} m" + (" (over the deck)" if deck["min"][0] <= g["x"] <= deck["max"][0] else ""),
                     fontsize=8)
        ax.grid(True, alpha=0.3)
        res["gauges"][g["name"]] = {"x": g["x"], "max_eta_deck_m": float(c_d[k].max()),
                                    "max_eta_no_deck_m": float(c_b[k].max()), "min_eta_deck_m": float(c_d[k].min()),
                                    "min_eta_no_deck_m": float(c_b[k].min())}
    axes[0, 0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    for ax in axes[:, 0]:
        ax.set_ylabel("eta [m]")
    fig.suptitle("Green water (seed case 1): gauge elevation with and without the deck (dotted: deck underside)",
                 fontsize=9)
    _save(plt, fig, out, "green_water_gauges.png")

    # velocity profile at x = 7.98 m under the highest crest of the undisturbed (no-deck) run
    probes = scene["measurements"]["probes"]
    g8 = next(g for g in gauges if g["x"] == 8.0)
    k8 = int(np.argmax(c_b[f"gauge.{g8['name']}.eta"]))
    t8 = float(c_b["t"][k8])
    still = still_level(scene, g8)
    zrel = np.array([p["point"][-1] - still for p in probes])
    fig, ax = plt.subplots(figsize=(5, 4.5))
    prof = {}
    for key, c, colour in (("no_deck", c_b, "C0"), ("deck", c_d, "C1")):
        k = int(np.argmin(np.abs(c["t"] - t8)))
        u = np.array([c[f"probe.{p['name']}.vx"][k] for p in probes])
        umax = np.array([np.nanmax(c[f"probe.{p['name']}.vx"]) for p in probes])
        ax.plot(u, zrel, "o-", color=colour, label=f"{key.replace('_', ' ')}, t = {c['t'][k]:.2f} s")
        ax.plot(umax, zrel, ".--", color=colour, lw=0.8, label=f"{key.replace('_', ' ')}, largest over the run")
        prof[key] = {"u_x_m_per_s": [None if not np.isfinite(v) else float(v) for v in u],
                     "u_x_max_m_per_s": [float(v) for v in umax]}
    ax.axhline(deck["min"][-1] - still, color="k", lw=0.6, ls=":", label="deck underside")
    ax.set_xlabel("u_x [m/s]")
    ax.set_ylabel("z - still water [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(f"x = {probes[0]['point'][0]} m, under the highest crest at x = 8 m", fontsize=9)
    _save(plt, fig, out, "green_water_velocity_x8.png")
    res["velocity_profile"] = {"x_m": probes[0]["point"][0], "t_s": t8, "z_rel_m": zrel.tolist(), **prof}

    # the water on the deck
    ts, front, depth = on_deck(deck_dir, scene)
    wet = np.isfinite(front)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    a1.plot(ts, front - deck["min"][0], ".-", ms=3)
    a1.axhline(deck["max"][0] - deck["min"][0], color="k", lw=0.6, ls=":", label="leeward edge")
    a1.set_ylabel("front - deck's front edge [m]")
    a1.legend(fontsize=7)
    for j, s in enumerate(STATIONS):
        a2.plot(ts, depth[:, j], ".-", ms=3, label=f"{s} m onto the deck")
    a2.set_ylabel("water depth on the deck [m]")
    a2.set_xlabel("t [s]")
    a2.legend(fontsize=7)
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
    if wet.any():
        a1.set_xlim(ts[wet][0] - 0.5, ts[wet][-1] + 0.5)
    _save(plt, fig, out, "green_water_on_deck.png")
    crossed = np.nonzero(front >= deck["max"][0] - 0.5 * scene["resolution"]["dx"])[0]
    length = deck["max"][0] - deck["min"][0]
    res["on_deck"] = {
        "cloud_interval_s": float(np.median(np.diff(ts))) if len(ts) > 1 else None,
        "first_wet_s": float(ts[wet][0]) if wet.any() else None,
        "wet_frames": int(wet.sum()),
        "front_reaches_leeward_edge_s": float(ts[crossed[0]]) if len(crossed) else None,
        "front_speed_m_per_s": mt.linear_speed(ts[wet], front[wet], deck["min"][0] + 0.1 * length,
                                               deck["min"][0] + 0.9 * length) if wet.any() else None,
        "max_depth_m": {str(s): float(np.nanmax(depth[:, j])) if np.isfinite(depth[:, j]).any() else 0.0
                        for j, s in enumerate(STATIONS)},
        "deck_peak_force_N_per_m": {"Fx": float(c_d["structure.deck.Fx"].max()),
                                    "Fz_up": float(c_d["structure.deck.Fz"].max()),
                                    "Fz_down": float(c_d["structure.deck.Fz"].min())}}
    (out / "green_water.json").write_text(json.dumps(res, indent=2, default=float, allow_nan=True))
    return res


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("deck_run", help="folder of the finished green_water_deck_2d run")
    p.add_argument("no_deck_run", help="folder of the finished green_water_no_deck_2d run")
    p.add_argument("--out", default="runs/green_water", help="folder for the PNGs and green_water.json")
    a = p.parse_args(argv)
    res = report(a.deck_run, a.no_deck_run, a.out)
    print(json.dumps({k: res[k] for k in ("runs", "on_deck")}, indent=2, default=float))


if __name__ == "__main__":
    main()
