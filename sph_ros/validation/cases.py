"""The validation cases: each names its scene, the resolutions it runs at, what it tracks during the
run, and how its error against the reference is computed (the metric is stated in `metrics`).

A case's `evaluate(scene, records, tracks)` returns {"errors": {metric: value}, "values": {...},
"curves": {...}}: errors are dimensionless (relative) unless the metric's name says otherwise, the
first metric listed is the case's headline error, and curves are what its plot shows (with, under
"more", further plots of the same form, each its own PNG).
"""
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..measure import still_level
from ..paths import config_dir
from ..scene.derived import sound_speed
from . import metrics as mt
from . import references as ref

SCENES = Path(__file__).resolve().parent / "scenes"


@dataclass
class Case:
    name: str
    title: str
    scene: Path
    reference: str
    metrics: dict  # metric name -> how it is computed
    quick: list  # dx of the --quick runs
    full: list  # dx of the full report
    t_end_quick: float
    t_end_full: float
    seed: str = ""  # what the seed reports for this case, if anything
    extra_overrides: object = None  # dx -> list of "key=value" beyond resolution.dx
    track: object = None  # (scene, solver) -> float, recorded with every measurement sample
    evaluate: object = None
    labels: dict = field(default_factory=dict)  # dx -> label of the resolution

    def overrides(self, dx):
        return [f"resolution.dx={dx:.6g}"] + (self.extra_overrides(dx) if self.extra_overrides else [])


# --- hydrostatics ------------------------------------------------------------------------------
def _hydrostatic(scene, records, tracks):
    rho0, g = scene["physics"]["rho0"], scene["physics"]["gravity"]
    H = scene["fluid"][0]["max"][1]
    t_end = records[-1]["t"]
    t0 = 0.5 * t_end
    t, fx = mt.series(records, "structures", "wall", 0, 0)
    _, fz = mt.series(records, "structures", "box", 0, 2)
    box = scene["structures"][1]
    width = box["max"][0] - box["min"][0]
    f_wall = 0.5 * rho0 * g * H * H
    f_box = -rho0 * g * (H - box["max"][1]) * width
    # the weakly compressible model's own answer, which the errors against it take out of the figures
    tait = ref.TaitColumn(rho0, g, H, sound_speed(scene), scene["physics"]["gamma"], scene["physics"]["mass"])
    f_wall_tait, f_box_tait = tait.wall_force(), -float(tait.pressure(box["max"][1])) * width
    p_err, p_err_tait = [], []
    for pp in scene["measurements"]["pressure_probes"]:
        _, p = mt.series(records, "pressure_probes", pp["name"])
        mean = mt.window_mean(t, p, t0, t_end)
        p_err.append(mean / ref.hydrostatic_pressure(rho0, g, H - pp["point"][1]) - 1.0)
        p_err_tait.append(mean / float(tait.pressure(pp["point"][1])) - 1.0)
    eta = [mt.window_mean(t, mt.series(records, "gauges", gg["name"], 2)[1], t0, t_end)
           for gg in scene["measurements"]["gauges"]]
    fx_mean, fz_mean = mt.window_mean(t, fx, t0, t_end), mt.window_mean(t, fz, t0, t_end)
    return {"errors": {"wall_force": abs(fx_mean / f_wall - 1.0), "box_force": abs(fz_mean / f_box - 1.0),
                       "pressure_rms": mt.rms(p_err), "surface_m": float(np.max(np.abs(eta))),
                       "wall_force_vs_tait": abs(fx_mean / f_wall_tait - 1.0),
                       "box_force_vs_tait": abs(fz_mean / f_box_tait - 1.0),
                       "pressure_rms_vs_tait": mt.rms(p_err_tait)},
            "values": {"wall_force_N_per_m": fx_mean, "wall_force_exact": f_wall, "box_force_N_per_m": fz_mean,
                       "box_force_exact": f_box, "wall_force_tait": f_wall_tait, "box_force_tait": f_box_tait,
                       "pressure_rel_errors": p_err, "gauge_eta_m": eta},
            "curves": {"xlabel": "t [s]", "ylabel": "F / F_exact",
                       "lines": [("wall F_x", t.tolist(), (fx / f_wall).tolist()),
                                 ("box F_z", t.tolist(), (fz / f_box).tolist())],
                       "refs": [("exact", [0, t_end], [1, 1]),
                                ("wall, Tait column", [0, t_end], [f_wall_tait / f_wall] * 2)]}}


# --- dam break ----------------------------------------------------------------------------------
DAM_L = 0.146  # column width of config/dam_break_2d.yaml (height 2 L)
DAM_TANK = 2.2  # m: the scene's 0.8 m tank lengthened so the front runs to Z = 14 (Martin & Moyce's range)


def _front(scene, solver):
    """Surge front: largest x of the fluid within 3 dx of the bed (a splash above it is not the front)."""
    pos, _, _ = solver.fluid()
    low = pos[:, -1] < 3.0 * solver.setup.dp
    return float(pos[low, 0].max()) if low.any() else float("nan")


def _dam_break(scene, records, tracks):
    g = scene["physics"]["gravity"]
    t = np.array([tt for tt, _ in tracks])
    x = np.array([v for _, v in tracks])
    T, Z = t * math.sqrt(2 * g / DAM_L), x / DAM_L
    z_wall = 0.95 * scene["tank"]["max"][0] / DAM_L  # before the surge reaches the far wall
    reach = T[np.nonzero(Z >= z_wall)[0][0]] if (Z >= z_wall).any() else T[-1]
    errors, refs = {}, []
    for name, (tr, zr) in ref.dam_break_fronts().items():
        sel = (tr <= reach) & (zr < z_wall)
        errors[f"front_rms_{name}"] = mt.rms(np.interp(tr[sel], T, Z) - zr[sel]) if sel.any() else float("nan")
        refs.append((name, tr.tolist(), zr.tolist()))
    # Ritter: dZ/dT = 2 sqrt(g 2L) / sqrt(2 g L) = 2, fitted once the front runs freely (Z >= 4).
    speed = mt.linear_speed(T[T <= reach], Z[T <= reach], 4.0, z_wall)
    ritter = ref.ritter_front_speed(g, 2 * DAM_L) / math.sqrt(2 * g * DAM_L)
    errors["front_speed_vs_ritter"] = abs(speed / ritter - 1.0)
    order = ["front_rms_koshizuka_oka_1996", "front_rms_martin_moyce_1952_a2.25in",
             "front_rms_martin_moyce_1952_a1.125in", "front_speed_vs_ritter"]
    return {"errors": {k: errors[k] for k in order},
            "values": {"front_speed_dZdT": speed, "ritter_dZdT": ritter,
                       "front_speed_m_per_s": speed * math.sqrt(2 * g * DAM_L),
                       "ritter_m_per_s": ref.ritter_front_speed(g, 2 * DAM_L)},
            "curves": {"xlabel": "T = t sqrt(2g/L)", "ylabel": "Z = x_front / L",
                       "lines": [("SPH", T.tolist(), Z.tolist())],
                       "refs": refs + [("Ritter 2 sqrt(g 2L)", [0.0, reach], [1.0, 1.0 + ritter * reach])]}}


# --- piston wavemaker ---------------------------------------------------------------------------
WAVE_WINDOW = (3.5, 6.0)


def _piston_wave(scene, records, tracks):
    script = scene["wavemakers"][0]["script"]
    depth = scene["fluid"][0]["max"][1]
    target = ref.biesel_height_over_stroke(script["period"], depth, scene["physics"]["gravity"])
    ratios, lines = {}, []
    for gg in scene["measurements"]["gauges"]:
        t, eta = mt.series(records, "gauges", gg["name"], 2)
        ratios[gg["name"]] = mt.harmonic_height(t, eta, script["period"], *WAVE_WINDOW) / script["stroke"]
        lines.append((f"gauge x = {gg['x']} m", t.tolist(), (eta / script["stroke"]).tolist()))
    errs = [abs(r / target - 1.0) for r in ratios.values()]
    return {"errors": {"height_over_stroke": float(np.mean(errs))},
            "values": {"biesel_H_over_S": target, "measured_H_over_S": ratios},
            "curves": {"xlabel": "t [s]", "ylabel": "eta / S",
                       "lines": lines, "refs": [("Biesel +-H/2S", list(WAVE_WINDOW), [0.5 * target] * 2),
                                                ("", list(WAVE_WINDOW), [-0.5 * target] * 2)]}}


# --- large wave over the deck -------------------------------------------------------------------
DECK_FIT = (0.1, 0.5)  # the marks on the deck (share of its length) the front speed is timed between

def _deck_front(scene, solver):
    """Front of the green water: largest x of the fluid above the deck's top over its length."""
    sc = scene["structures"][0]
    pos, _, _ = solver.fluid()
    on = (pos[:, -1] > sc["max"][-1]) & (pos[:, 0] >= sc["min"][0]) & (pos[:, 0] <= sc["max"][0])
    return float(pos[on, 0].max()) if on.any() else float("nan")


def _overtoppings(x):
    """(start, end) indices of each spell of green water on the deck (the front track is NaN between)."""
    wet = np.isfinite(x)
    edges = np.diff(np.concatenate([[0], wet.astype(int), [0]]))
    return list(zip(np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]))


def _median3(x):
    """Running median of three samples (the ends and samples beside a NaN kept): removes a front track's
    one-sample dips, where its leading particle drops below the deck's top for one sample."""
    y = x.copy()
    if len(x) > 2:
        mid = np.median(np.stack([x[:-2], x[1:-1], x[2:]]), axis=0)
        y[1:-1] = np.where(np.isfinite(mid), mid, x[1:-1])
    return y


def _passages(x, x1):
    """(start, end) indices of each advance of the front across x1: end is where it first passes x1,
    start where its rise began (walking back while the front, one-sample dips removed, was lower the
    step before). A slug that lingers on the deck, or spray thrown over it, does not merge with the
    wave that follows."""
    x = _median3(np.asarray(x, float))
    out = []
    for k in range(1, len(x)):
        if np.isfinite(x[k]) and x[k] > x1 and not (np.isfinite(x[k - 1]) and x[k - 1] > x1):
            i = k
            while i > 0 and np.isfinite(x[i - 1]) and x[i - 1] < x[i]:
                i -= 1
            out.append((i, k))
    return out


def _deck(scene, records, tracks):
    """Front speed of the green water against the dam-break value 2 sqrt(g H0), defined on one physical
    event in every run: a passage of the front that rises from before the mark at DECK_FIT[0] of the
    deck's length to the one at DECK_FIT[1] (spray and slugs that do not cross the stretch are not it);
    of those, the one with the largest H0. Speed = the stretch's length over the time between the two
    first crossings (interpolated on the track, not a fit to a choice of points); H0 = the largest water
    height over the deck's front edge, its gauge smoothed over 0.05 s, in the 0.5 s before the front
    crossed the first mark."""
    g = scene["physics"]["gravity"]
    deck = scene["structures"][0]
    gauge = next(gg for gg in scene["measurements"]["gauges"] if gg["name"] == "deck_front")
    t, eta = mt.series(records, "gauges", "deck_front", 2)
    over = mt.running_mean(t, eta + still_level(scene, gauge) - deck["max"][-1], 0.05)  # water over the edge
    tt = np.array([a for a, _ in tracks])
    xf = np.array([b for _, b in tracks])
    length = deck["max"][0] - deck["min"][0]
    x0, x1 = deck["min"][0] + DECK_FIT[0] * length, deck["min"][0] + DECK_FIT[1] * length
    best = (-np.inf, float("nan"), float("nan"), float("nan"))  # (H0, speed, t at x0, t at x1)
    for i, k in _passages(xf, x1):
        if not xf[i] < x0:
            continue  # this rise began beyond the first mark: not a crossing of the stretch
        ta = mt.first_crossing(tt[i:k + 1], xf[i:k + 1], x0)
        tb = mt.first_crossing(tt[i:k + 1], xf[i:k + 1], x1)
        near = (t >= ta - 0.5) & (t <= ta)
        h0 = float(np.nanmax(over[near])) if near.any() else float("nan")
        if np.isfinite(h0) and h0 > best[0] and tb > ta:
            best = (h0, (x1 - x0) / (tb - ta), ta, tb)
    h0, speed, ta, tb = best
    dam = ref.ritter_front_speed(g, h0) if h0 > 0 else float("nan")
    marks = [("crossings of the two marks", [ta, tb], [x0, x1])] if np.isfinite(speed) else []
    return {"errors": {"front_speed_vs_2sqrt_gH0": abs(speed / dam - 1.0)},
            "values": {"front_speed_m_per_s": speed, "H0_m": h0, "dam_break_speed_m_per_s": dam,
                       "t_first_mark_s": ta, "t_second_mark_s": tb,
                       "overtoppings": len(_overtoppings(xf)), "passages": len(_passages(xf, x1)),
                       "seed_front_speed_m_per_s": 2.99, "seed_dam_break_speed_m_per_s": 2.88},
            "curves": {"xlabel": "t [s]", "ylabel": "x of the green-water front [m]",
                       "lines": [("SPH front on the deck", tt.tolist(), xf.tolist())],
                       "refs": [("marks at 10 % and 50 % of the deck", [tt[0], tt[-1]], [x0, x0]),
                                ("", [tt[0], tt[-1]], [x1, x1])] + marks}}


# --- sloshing tank ------------------------------------------------------------------------------
def _slosh_track(scene, solver):
    """Total energy (kinetic + potential + internal, J/m) and volume sum m/rho of the fluid."""
    kin, pot = solver.energy()
    n = solver.n_fluid
    return {"energy": kin + pot + solver.elastic_energy(),
            "volume": float(np.sum(solver.p.mass[:n] / solver.p.rho[:n]))}


def _mode_omega(t, eta, omega):
    """Angular frequency of the sinusoid (with a mean) that fits eta(t) best by least squares, searched
    within +-30 % of omega and refined by a parabola through the best three."""
    ws = np.linspace(0.7 * omega, 1.3 * omega, 241)
    res = []
    for w in ws:
        a = np.stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)], axis=1)
        coef, *_ = np.linalg.lstsq(a, eta, rcond=None)
        res.append(float(np.sum((eta - a @ coef) ** 2)))
    k = int(np.clip(np.argmin(res), 1, len(ws) - 2))
    y0, y1, y2 = res[k - 1], res[k], res[k + 1]
    den = y0 - 2 * y1 + y2
    return float(ws[k] + (0.5 * (y0 - y2) / den if den > 0 else 0.0) * (ws[1] - ws[0]))


def _sloshing(scene, records, tracks):
    g = scene["physics"]["gravity"]
    lo, hi = np.array(scene["tank"]["min"]), np.array(scene["tank"]["max"])
    length = hi[0] - lo[0]
    gauges = scene["measurements"]["gauges"]
    depth = float(np.mean([still_level(scene, gg) for gg in gauges])) - lo[-1]  # the lattice's mean depth
    k = math.pi / length
    omega_lin = math.sqrt(g * k * math.tanh(k * depth))  # omega^2 = g k tanh(k h), first mode
    period_lin = 2 * math.pi / omega_lin
    omegas, losses, lines = [], [], []
    for gg in gauges:
        t, eta = mt.series(records, "gauges", gg["name"], 2)
        eta = eta + still_level(scene, gg) - lo[-1] - depth  # about the mean level, as linear theory
        ok = np.isfinite(eta)
        omegas.append(_mode_omega(t[ok], eta[ok], omega_lin))
        lines.append((f"gauge x = {gg['x']:.3g} m", t.tolist(), eta.tolist()))
    period = 2 * math.pi / float(np.mean(omegas))
    for _, t, eta in lines:  # amplitude of the first mode over each whole period: its decay is the dissipation
        t, eta = np.array(t), np.array(eta)
        amps = [mt.harmonic_height(t, eta, period, a, a + period) for a in np.arange(0.0, t[-1] - period, period)]
        amps = np.array([a for a in amps if np.isfinite(a) and a > 0])
        if len(amps) >= 2:
            slope = np.polyfit(np.arange(len(amps)), np.log(amps), 1)[0]  # log amplitude per period
            losses.append(1.0 - math.exp(2.0 * slope))  # energy ~ amplitude^2
    te = np.array([a for a, _ in tracks])
    energy = np.array([b["energy"] for _, b in tracks])
    volume = np.array([b["volume"] for _, b in tracks])
    step = max(b["max"][-1] for b in scene["fluid"]) - min(b["max"][-1] for b in scene["fluid"])
    e_slosh = 0.5 * scene["physics"]["rho0"] * g * (0.5 * step) ** 2 * length  # rho g int eta^2 / 2 dx, 2D
    a1 = 4.0 * 0.5 * step / math.pi  # first-mode amplitude of a step of half-height a: 4 a / pi
    tl = np.linspace(0.0, records[-1]["t"], 400)
    refs = [(f"linear mode 1 at x = {gg['x']:.3g} m", tl.tolist(),
             (a1 * math.cos(k * (gg["x"] - lo[0])) * np.cos(omega_lin * tl)).tolist()) for gg in gauges]
    return {"errors": {"period_vs_linear": abs(period / period_lin - 1.0),
                       "energy_loss_per_period": float(np.mean(losses)) if losses else float("nan"),
                       "volume_drift": float(np.max(np.abs(volume / volume[0] - 1.0)))},
            "values": {"period_linear_s": period_lin, "period_s": period, "depth_m": depth,
                       "energy_rise_over_sloshing_energy": float(np.max(energy - energy[0]) / e_slosh),
                       "energy_rise_over_initial_energy": float(np.max(energy - energy[0]) / energy[0]),
                       "energy_lost_over_sloshing_energy": float((energy[0] - energy[-1]) / e_slosh),
                       "t_energy_s": float(te[-1])},
            "curves": {"xlabel": "t [s]", "ylabel": "eta [m]", "lines": lines, "refs": refs}}


# --- wall pressure after a dam break ------------------------------------------------------------
WALL_WINDOW = (3.3, 5.2)  # T = t sqrt(g/H): the quasi-static phase of Buchner's sensor P1, after the run-up has
# fallen back and before the plunging wave returns (T = 5.3)
WALL_H = 0.6  # m: the column's height in sph_ros/validation/scenes/wall_pressure_2d.yaml
WALL_T_END = 5.4 / np.sqrt(9.81 / WALL_H)  # s: past the window's end
WALL_IMPACT = 0.1  # the surge's arrival: P first reaches 0.1 rho g H (Buchner's at T = 2.49)


def _wall_pressure(scene, records, tracks):
    rho0, g = scene["physics"]["rho0"], scene["physics"]["gravity"]
    H = scene["fluid"][0]["max"][1]
    T_exp, P_exp = ref.buchner_wall_pressure()
    probe = scene["measurements"]["pressure_probes"][0]
    t, p = mt.series(records, "pressure_probes", probe["name"])
    T, P = t * np.sqrt(g / H), p / (rho0 * g * H)
    sel = (T >= WALL_WINDOW[0]) & (T <= WALL_WINDOW[1])
    sel_exp = (T_exp >= WALL_WINDOW[0]) & (T_exp <= WALL_WINDOW[1])
    plateau, plateau_exp = float(np.nanmean(P[sel])), float(np.mean(P_exp[sel_exp]))
    return {"errors": {"plateau_P1": abs(plateau / plateau_exp - 1.0),
                       "noise_P1": float(np.nanstd(P[sel]) / abs(plateau)),  # sd / mean over the plateau
                       "impact_time_P1": abs(mt.first_crossing(T, P, WALL_IMPACT)
                                             - mt.first_crossing(T_exp, P_exp, WALL_IMPACT))},
            "values": {"plateau_P1": plateau, "plateau_P1_experiment": plateau_exp,
                       "noise_P1_experiment": float(np.std(P_exp[sel_exp]) / plateau_exp),
                       "plateau_P1_Pa": plateau * rho0 * g * H},
            "curves": {"xlabel": "T = t sqrt(g/H)", "ylabel": "p / (rho0 g H)", "ylim": (-0.5, 1.5),
                       "lines": [("P1, 0.16 m up the wall", T.tolist(), P.tolist())],
                       "refs": [("Buchner (2002), sensor P1", T_exp.tolist(), P_exp.tolist()),
                                ("plateau window", list(WALL_WINDOW), [plateau_exp, plateau_exp])]}}


# --- Yeh & Petroff ------------------------------------------------------------------------------
FORCE_RISE = 0.1  # the force series are aligned where F_x first reaches 10 % of the reference peak
PLATEAU = (0.15, 0.45)  # the plateau window, seconds after that rise
U_ARRIVAL = 0.5  # the velocity series are aligned where u first reaches 0.5 m/s at the probe
U_WINDOW = 0.62  # the first block of the digitized velocity (data resume only at 0.87 s)
SMOOTH = 0.05  # s: moving average of the simulated force (it rings at the acoustic period) before it is read


def _aligned_force(t, fx, tf, fr):
    """The simulated F_x smoothed over SMOOTH and shifted onto the reference's clock where both first reach
    FORCE_RISE of the reference peak: (shifted t, smoothed F_x, shift, the window of the peak, peak, plateau)."""
    fs = mt.running_mean(t, fx, SMOOTH)
    peak_ref = float(fr.max())
    rise_ref = mt.first_crossing(tf, fr, FORCE_RISE * peak_ref)
    shift = rise_ref - mt.first_crossing(t, fs, FORCE_RISE * peak_ref)
    ta = t + shift
    near = (ta >= rise_ref) & (ta <= rise_ref + 0.3)
    peak = float(np.max(fs[near])) if near.any() else float("nan")
    plateau = mt.window_mean(ta, fs, rise_ref + PLATEAU[0], rise_ref + PLATEAU[1])
    return ta, fs, shift, near, peak, plateau


def _yeh_petroff(scene, records, tracks):
    (tf, fr), (tu, ur) = ref.yeh_petroff()
    t, fx = mt.series(records, "structures", "column", 0, 0)
    _, u = mt.series(records, "probes", "ldv", 0)
    peak_ref = float(fr.max())
    rise_ref = mt.first_crossing(tf, fr, FORCE_RISE * peak_ref)
    plateau_ref = mt.window_mean(tf, fr, rise_ref + PLATEAU[0], rise_ref + PLATEAU[1])
    ta, fs, shift, near, peak, plateau = _aligned_force(t, fx, tf, fr)
    z, profile, at_peak = _peak_profile(records, t, fs, near)
    # the second estimate: the one-sided fluid average at the column's face particles
    _, fxm = mt.series(records, "structures_fluid_side", "column", 0, 0)
    tm, fm, _, _, peak_m, plateau_m = _aligned_force(t, fxm, tf, fr)
    arrive = mt.first_crossing(t, u, U_ARRIVAL)
    ushift = float(tu[0]) - arrive
    sel = tu <= U_WINDOW
    uu = np.interp(tu[sel], t + ushift, np.nan_to_num(u))
    errors = {"peak_force": abs(peak / peak_ref - 1.0), "plateau_force": abs(plateau / plateau_ref - 1.0),
              "velocity_rms": mt.rms(uu - ur[sel]) / float(np.mean(ur[sel])),
              "peak_force_fluid_side": abs(peak_m / peak_ref - 1.0),
              "plateau_force_fluid_side": abs(plateau_m / plateau_ref - 1.0)}
    lines = [("SPH F_x, the wrench topic's (0.05 s mean)", ta.tolist(), fs.tolist()),
             ("SPH F_x, one-sided fluid average (0.05 s mean)", tm.tolist(), fm.tolist()),
             ("SPH 10 u", (t + ushift).tolist(), (10 * np.nan_to_num(u)).tolist())]
    return {"errors": errors,
            "values": {"peak_force_N": peak, "peak_force_ref_N": peak_ref, "plateau_force_N": plateau,
                       "plateau_force_ref_N": plateau_ref, "force_shift_s": shift, "velocity_shift_s": ushift,
                       "peak_force_fluid_side_N": peak_m, "plateau_force_fluid_side_N": plateau_m,
                       "force_rise_sim_s": rise_ref - shift, **at_peak},
            "curves": {"xlabel": "t [s], reference time origin (aligned)", "ylabel": "F_x [N]  |  10 u [m/s]",
                       "lines": lines,
                       "refs": [("Yeh & Petroff F_x", tf.tolist(), fr.tolist()),
                                ("Yeh & Petroff 10 u", tu.tolist(), (10 * ur).tolist())],
                       "more": {"force_profile": {
                           "xlabel": "F_x per unit height [N/m] (0.05 s mean)", "ylabel": "z [m]",
                           "lines": [(f"SPH at the peak, t = {at_peak['peak_time_s']:.3f} s", profile, z)],
                           "refs": []}}}}


def _peak_profile(records, t, fs, near):
    """F_x per unit height on the column at the peak of the smoothed force fs: every bin smoothed like fs
    (the moving average is linear, so the bins still sum to fs), read at the sample of the peak.
    Returns (z, f, values): the peak's time (simulation clock, gate opening at 0), the height of the
    force's centroid, that of the largest load per unit height, and the top of the highest bin carrying
    more than 1 % of that largest load."""
    z = records[0]["structure_profiles"]["column"][0]
    if not near.any():
        nan = float("nan")
        return z.tolist(), [nan] * len(z), {"peak_time_s": nan, "peak_centroid_z_m": nan, "peak_max_load_z_m": nan,
                                            "peak_loaded_to_z_m": nan}
    k = np.flatnonzero(near)[np.argmax(fs[near])]
    bins = np.array([r["structure_profiles"]["column"][1][:, 0] for r in records])
    f = np.array([mt.running_mean(t, bins[:, j], SMOOTH)[k] for j in range(bins.shape[1])])
    dz = float(z[1] - z[0])
    loaded = np.flatnonzero(f > 0.01 * f.max())
    return z.tolist(), f.tolist(), {"peak_time_s": float(t[k]), "peak_centroid_z_m": float(np.sum(z * f) / np.sum(f)),
                                    "peak_max_load_z_m": float(z[np.argmax(f)]),
                                    "peak_loaded_to_z_m": float(z[loaded[-1]] + 0.5 * dz)}


CASES = [
    Case("hydrostatic_2d", "Hydrostatics: wall and submerged-box forces, pressure, surface",
         SCENES / "hydrostatic_2d.yaml",
         "rho0 g (H - z); F = rho0 g H^2/2 on the wall; rho0 g (H - 0.1) 0.2 on the box",
         {"wall_force": "|mean F_x / (rho0 g H^2/2) - 1| over the second half of the run",
          "box_force": "|mean F_z / (-rho0 g (H - 0.1) 0.2) - 1| over the second half",
          "pressure_rms": "RMS over the 3 probes of mean P / rho0 g (H - z) - 1, second half",
          "surface_m": "largest |mean eta| of the 2 gauges, second half [m]",
          "wall_force_vs_tait": "as wall_force, against the exact equilibrium of the Tait column of the run's c0 "
                                "and masses (references.TaitColumn): the discretisation's share of the error",
          "box_force_vs_tait": "as box_force, against the Tait column",
          "pressure_rms_vs_tait": "as pressure_rms, against the Tait column"},
         quick=[0.05, 0.025, 0.0125], full=[0.05, 0.025, 0.0125], t_end_quick=0.5, t_end_full=1.0,
         evaluate=_hydrostatic),
    Case("dam_break_2d", "2D dam break on a dry bed, column L x 2L, L = 0.146 m, tank 2.2 m",
         config_dir() / "dam_break_2d.yaml",
         "Koshizuka & Oka (1996) and Martin & Moyce (1952) fronts; Ritter's front speed 2 sqrt(g H0)",
         {"front_rms_koshizuka_oka_1996": "RMS of Z_SPH(T) - Z_exp(T) over the experiment's points before the surge "
                                          "reaches 95 % of the tank (Z = x/L, T = t sqrt(2g/L); in units of L)",
          "front_rms_martin_moyce_1952_a2.25in": "same, Martin & Moyce a = 2.25 in",
          "front_rms_martin_moyce_1952_a1.125in": "same, Martin & Moyce a = 1.125 in",
          "front_speed_vs_ritter": "|dZ/dT / 2 - 1|, dZ/dT fitted while 4 <= Z <= 95 % of the tank "
                                   "(Martin & Moyce run at 1.74, 13 % below Ritter)"},
         quick=[DAM_L / 10, DAM_L / 15, DAM_L / 20], full=[DAM_L / 20, DAM_L / 30, DAM_L / 40],
         t_end_quick=0.8, t_end_full=0.8, track=_front, evaluate=_dam_break,
         extra_overrides=lambda dx: [f"tank.max[0]={DAM_TANK}"],
         labels={DAM_L / n: f"L/{n}" for n in (10, 15, 20, 30, 40)}),
    Case("wall_pressure_2d", "Dam break onto a wall: the quasi-static wall pressure and its noise",
         SCENES / "wall_pressure_2d.yaml",
         "Buchner (2002), sensor P1 on the far wall, 0.16 m above the bed (digitized)",
         {"plateau_P1": f"|mean P / mean P_exp - 1| over T = t sqrt(g/H) = {WALL_WINDOW[0]}-{WALL_WINDOW[1]}, "
                        "P = p / (rho0 g H), probe on the wall 0.16 m above the bed",
          "noise_P1": "standard deviation of P over its mean, same window (the acoustic noise; the digitized "
                      "experiment's is 0.03)",
          "impact_time_P1": f"|T_SPH - T_exp| where P first reaches {WALL_IMPACT} (the surge's arrival, "
                            "in units of sqrt(H/g))"},
         quick=[WALL_H / 20, WALL_H / 30, WALL_H / 40], full=[WALL_H / 40, WALL_H / 60, WALL_H / 80],
         t_end_quick=WALL_T_END, t_end_full=WALL_T_END, evaluate=_wall_pressure,
         labels={WALL_H / n: f"H/{n}" for n in (20, 30, 40, 60, 80)}),
    Case("sloshing_2d", "Sloshing tank: first-mode period, dissipation, energy and mass balance",
         SCENES / "sloshing_2d.yaml", "linear sloshing, omega^2 = g k tanh(k h), k = pi / L (1.18 s)",
         {"period_vs_linear": "|T / T_linear - 1|, T from the least-squares sinusoid of the gauges at L/6 and 5L/6",
          "energy_loss_per_period": "share of the first mode's energy lost per period (its amplitude's decay "
                                    "over whole periods); water's own viscosity would lose ~1e-3",
          "volume_drift": "largest |sum m/rho / its initial value - 1| (mass is exact; volume moves with Mach^2)"},
         quick=[0.04, 0.03, 0.025], full=[0.02, 0.014, 0.01], t_end_quick=2.5, t_end_full=4.0,
         track=_slosh_track, evaluate=_sloshing),
    Case("piston_wave_2d", "Small-amplitude piston waves against Biesel's transfer function",
         SCENES / "piston_wave_2d.yaml", "H/S = 2 (cosh 2kh - 1)/(sinh 2kh + 2kh) = 1.299 (kh = 1.373)",
         {"height_over_stroke": "mean over 3 gauges of |H/S / Biesel - 1|, H = 2 x the amplitude of the "
                                "least-squares harmonic at the paddle period over 3.5 s <= t <= 6 s"},
         quick=[0.05, 0.04, 0.03], full=[0.03, 0.02, 0.015], t_end_quick=6.0, t_end_full=6.0,
         evaluate=_piston_wave),
    Case("large_wave_deck_2d", "Large wave over a deck: green-water front speed",
         config_dir() / "seed" / "large_wave_deck_2d.yaml",
         "dam-break front speed 2 sqrt(g H0), H0 the largest water height over the deck's front edge",
         {"front_speed_vs_2sqrt_gH0": "|U / 2 sqrt(g H0) - 1|, U = 0.4 deck lengths over the time the front "
                                      "takes from the mark at 10 % of the deck to the one at 50 % (first "
                                      "crossings), on the passage across both marks with the largest H0 "
                                      "(gauge smoothed over 0.05 s); the seed's own: 2.99/2.88 - 1 = 0.038"},
         quick=[0.06, 0.05, 0.04], full=[0.04, 0.03, 0.02], t_end_quick=3.5, t_end_full=3.5,
         seed="front speed 2.99 +/- 0.06 m/s against the dam-break value 2.88 +/- 0.07 m/s",
         track=_deck_front, evaluate=_deck),
    Case("yeh_petroff_dry_3d", "3D dam break onto a tall column (Yeh & Petroff), dry bed",
         config_dir() / "seed" / "yeh_petroff_dry_3d.yaml",
         "Yeh & Petroff force on the column and velocity at the probe (digitized, Raad & Bidoae 2005)",
         {"peak_force": "|F_peak / 33.1 N - 1|, F_x (the wrench topic's: under DBC the momentum the water "
                        "exchanges with the column's particles, under mDBC the corrected boundary pressures) "
                        "smoothed over 0.05 s, series aligned where F_x first reaches 3.3 N (10 % of the "
                        "reference peak)",
          "plateau_force": "|mean F_x / mean F_ref - 1| over 0.15-0.45 s after that rise",
          "velocity_rms": "RMS of u_SPH - u_exp over the first 0.62 s of data / their mean, aligned where u "
                          "first reaches 0.5 m/s",
          "peak_force_fluid_side": "as peak_force, with F_x the second estimate: the one-sided fluid average "
                                   "of the water's pressure in front of each face particle (next to a dynamic "
                                   "boundary it misses the share of the load the boundary particles' own "
                                   "pressure carries)",
          "plateau_force_fluid_side": "as plateau_force, with the one-sided fluid average's F_x"},
         quick=[0.05, 0.04, 0.03], full=[0.04, 0.03, 0.0225], t_end_quick=0.9, t_end_full=1.0,
         seed="force and velocity curves in close agreement with the experiment (figures only)",
         extra_overrides=lambda dx: [f"structures[0].dx={dx / 2:.6g}"], evaluate=_yeh_petroff),
]


def by_name(names):
    known = {c.name: c for c in CASES}
    bad = [n for n in names if n not in known]
    if bad:
        raise ValueError(f"unknown case(s) {', '.join(bad)}; one of {', '.join(known)}")
    return [known[n] for n in names]
