"""Turning a run's measurement records into the numbers compared with a reference."""
import numpy as np


def series(records, *path):
    """(t, values) of one measurement over a run, e.g. series(recs, "structures", "column", 0, 0) is F_x."""
    t = np.array([r["t"] for r in records])
    vals = []
    for r in records:
        v = r
        for key in path:
            v = v[key]
        vals.append(float(v))
    return t, np.array(vals)


def rms(a):
    a = np.asarray(a, float)
    return float(np.sqrt(np.mean(a * a))) if a.size else float("nan")


def window_mean(t, y, t0, t1):
    sel = (t >= t0) & (t <= t1) & np.isfinite(y)
    return float(np.mean(y[sel])) if sel.any() else float("nan")


def first_crossing(t, y, level):
    """First time y reaches `level` (linear interpolation between samples), NaN if it never does."""
    above = np.nonzero(np.nan_to_num(y, nan=-np.inf) >= level)[0]
    if not len(above):
        return float("nan")
    k = above[0]
    if k == 0 or not np.isfinite(y[k - 1]):
        return float(t[k])
    return float(t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]))


def running_mean(t, y, width):
    """Centred moving average over `width` seconds (uniform sampling assumed)."""
    if len(t) < 2:
        return y
    n = max(1, int(round(width / np.median(np.diff(t)))))
    if n <= 1:
        return y
    return np.convolve(y, np.ones(n) / n, mode="same")


def harmonic_height(t, eta, period, t0, t1):
    """Wave height H = 2 |a| of the least-squares fit eta = a_c cos(w t) + a_s sin(w t) + c over [t0, t1]:
    the component at the paddle's frequency, insensitive to a mean set-down and to other harmonics."""
    sel = (t >= t0) & (t <= t1) & np.isfinite(eta)
    if sel.sum() < 8:
        return float("nan")
    w = 2 * np.pi / period
    tt = t[sel]
    a = np.stack([np.cos(w * tt), np.sin(w * tt), np.ones_like(tt)], axis=1)
    coef, *_ = np.linalg.lstsq(a, eta[sel], rcond=None)
    return float(2 * np.hypot(coef[0], coef[1]))


def linear_speed(t, x, x0, x1):
    """Slope of a least-squares line through x(t) while x0 <= x <= x1 (a front crossing a stretch)."""
    sel = (x >= x0) & (x <= x1) & np.isfinite(x)
    if sel.sum() < 3:
        return float("nan")
    return float(np.polyfit(t[sel], x[sel], 1)[0])


def convergence_order(dxs, errors):
    """Observed order p of error ~ dx^p: least-squares slope in log-log; NaN with < 2 usable points."""
    d, e = np.asarray(dxs, float), np.asarray(errors, float)
    ok = np.isfinite(e) & (e > 0)
    if ok.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(d[ok]), np.log(e[ok]), 1)[0])
