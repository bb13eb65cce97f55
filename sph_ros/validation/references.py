"""The references the validation compares with: the experimental series shipped as package data
(`sph_ros/validation/data/`) and the analytical answers (hydrostatics, Ritter's dam break, linear
wavemaker theory)."""
import math
import os
from importlib import resources
from pathlib import Path

import numpy as np

# Every experimental series the validation and the tests read; each ships in sph_ros/validation/data.
FILES = ("koshizuka_oka_1996_front.csv", "martin_moyce_1952_front.csv",
         "yeh_petroff_force.csv", "yeh_petroff_velocity.csv", "buchner_2002_wall_pressure.csv")


def reference_dir():
    """The folder of the reference CSVs: the package's own data, or SPH_ROS_REFERENCE_DIR if set."""
    override = os.environ.get("SPH_ROS_REFERENCE_DIR")
    if override:
        d = Path(override)
        if not d.is_dir():
            raise FileNotFoundError(f"SPH_ROS_REFERENCE_DIR={override} is not a folder")
        return d
    return resources.files("sph_ros.validation") / "data"


def read_csv(name):
    """Columns of a reference CSV (commented header lines skipped) as {column: array}; text columns
    stay strings."""
    lines = [ln for ln in (reference_dir() / name).read_text(encoding="utf-8").splitlines()
             if ln and not ln.startswith("#")]
    head = lines[0].split(",")
    rows = [ln.split(",") for ln in lines[1:]]
    out = {}
    for k, col in enumerate(head):
        vals = [r[k] for r in rows]
        try:
            out[col] = np.array([float(v) for v in vals])
        except ValueError:
            out[col] = np.array(vals)
    return out


def dam_break_fronts():
    """{series name: (T, Z)}: surge front Z = x/L against T = t sqrt(2 g / L), column L x 2L."""
    ko = read_csv("koshizuka_oka_1996_front.csv")
    mm = read_csv("martin_moyce_1952_front.csv")
    out = {"koshizuka_oka_1996": (ko["T"], ko["Z"])}
    for s in np.unique(mm["series"]):
        sel = mm["series"] == s
        out[f"martin_moyce_1952_{s}"] = (mm["T"][sel], mm["Z"][sel])
    return out


def yeh_petroff():
    """(t, F_x) of the net force on the column and (t, u) at the velocity probe, time origins as
    digitized (not the gate opening)."""
    f = read_csv("yeh_petroff_force.csv")
    u = read_csv("yeh_petroff_velocity.csv")
    return (f["t_s"], f["Fx_N"]), (u["t_s"], u["u_m_per_s"])


def buchner_wall_pressure():
    """(T, P): pressure at sensor P1 on the far wall of Buchner's dam break, P = p / (rho g H) against
    T = t sqrt(g / H), H = 0.6 m the column's height, time from the gate opening."""
    d = read_csv("buchner_2002_wall_pressure.csv")
    return d["T"], d["P"]


def hydrostatic_pressure(rho0, g, depth):
    """P = rho0 g (H - z)."""
    return rho0 * g * np.asarray(depth)


class TaitColumn:
    """A column of water at rest under the Tait equation (seed eq. 14), P = B [(rho/rho0)^gamma - 1], in
    exact equilibrium, dP/dz = -rho g: what a weakly compressible solver at speed of sound c0 converges to
    as dx -> 0. It holds the mass a start at depth H puts in it: rho0 H (`uniform` masses) or the integral of
    the hydrostatic start density of eq. 17 (`hydrostatic`, which weighs 1 + g H / (2 c0^2) times more).
    With m the mass above a point per unit area, P = g m; its depth below the surface is
    d(x) = B / (g rho0) ((1 + x)^a - 1) / a with x = P / B, a = 1 - 1/gamma, by integrating dz = dm / rho.
    Powers of 1 + x are taken as expm1(e log1p(x)), so that a nearly incompressible column keeps its digits."""

    def __init__(self, rho0, g, H, c0, gamma, masses):
        self.rho0, self.g, self.gamma = rho0, g, gamma
        self.B = c0 * c0 * rho0 / gamma  # eq. 14
        if masses == "hydrostatic":  # the integral over depth of rho0 (1 + rho0 g s / B)^(1/gamma) (eq. 17)
            e = 1.0 + 1.0 / gamma
            self.M = self.B / g * _pow1m(rho0 * g * H / self.B, e) / e
        else:
            self.M = rho0 * H
        a = 1.0 - 1.0 / gamma
        self.height = self.B / (g * rho0) * _pow1m(g * self.M / self.B, a) / a

    def pressure(self, z):
        """P at height z above the bed (0 above the surface)."""
        a = 1.0 - 1.0 / self.gamma
        d = np.maximum(self.height - np.asarray(z, float), 0.0)
        return self.B * _pow1m(d * self.g * self.rho0 * a / self.B, 1.0 / a)

    def wall_force(self):
        """The integral of P over the column's height, per unit width: with x = g m / B,
        B^2 / (g rho0) [(1 + x)^b / b - (1 + x)^a / a] from 0 to g M / B, b = 2 - 1/gamma, a = 1 - 1/gamma."""
        b, a = 2.0 - 1.0 / self.gamma, 1.0 - 1.0 / self.gamma
        x = self.g * self.M / self.B
        return self.B ** 2 / (self.g * self.rho0) * (_pow1m(x, b) / b - _pow1m(x, a) / a)


def _pow1m(x, e):
    """(1 + x)^e - 1 without cancellation for small x."""
    return np.expm1(e * np.log1p(x))


def ritter_front_speed(g, h0):
    """Front speed of the dry-bed dam break, 2 sqrt(g H0) (Ritter 1892)."""
    return 2.0 * math.sqrt(g * h0)


def wavenumber(period, depth, g):
    """k from the linear dispersion relation omega^2 = g k tanh(k h), by Newton's method."""
    omega2 = (2 * math.pi / period) ** 2
    k = omega2 / g / math.sqrt(math.tanh(omega2 * depth / g))  # Eckart's approximation to start
    for _ in range(50):
        t = math.tanh(k * depth)
        f = g * k * t - omega2
        k -= f / (g * t + g * k * depth * (1 - t * t))
        if abs(f) < 1e-12 * omega2:
            break
    return k


def biesel_height_over_stroke(period, depth, g):
    """Piston wavemaker, linear theory (Biesel & Suquet 1951; Madsen 1971):
    H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)."""
    kh2 = 2 * wavenumber(period, depth, g) * depth
    return 2 * (math.cosh(kh2) - 1) / (math.sinh(kh2) + kh2)
