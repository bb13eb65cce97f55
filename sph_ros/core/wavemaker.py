"""Piston wavemaker: scripted paddle motions and a rate- and acceleration-limited drive that follows
external commands (seed eqs. 19-22 for the tanh-blended multi-frequency signal)."""
import math

import numpy as np


class Script:
    """Paddle displacement X(t) (m) from the scene's `script` entry."""

    def __init__(self, spec, depth, g):
        self.kind = spec["kind"]
        self.spec = spec
        # the numbers as plain floats and tuples, read three times a step (not through the scene's mapping)
        if self.kind == "sine":
            self._sine = (float(spec["ramp"]), 0.5 * float(spec["stroke"]), 2 * math.pi / float(spec["period"]))
        if self.kind == "segments":
            self._blend = float(spec["blend"])
            self._segs = tuple((float(g_["cycles"]) * float(g_["period"]), 0.5 * float(g_["stroke"]),
                                2 * math.pi / float(g_["period"])) for g_ in spec["segments"])
        if self.kind == "solitary":
            self._prepare_solitary(spec, depth, g)

    def displacement(self, t):
        if self.kind == "none":
            return 0.0
        if self.kind == "sine":
            ramp_time, amplitude, omega = self._sine
            ramp = math.tanh(t / ramp_time) if ramp_time > 0 else 1.0
            return ramp * amplitude * math.sin(omega * t)
        if self.kind == "segments":
            return self._segments(t)
        return float(np.interp(t, self._t, self._x))

    def velocity(self, t, eps=1e-5):
        """dX/dt by a central difference of the smooth displacement."""
        return (self.displacement(t + eps) - self.displacement(max(t - eps, 0.0))) / (t + eps - max(t - eps, 0.0))

    def _segments(self, t):
        """X(t) = sum_k w_k(t) S_k/2 sin(2 pi (t - t_k)/T_k), w_k = [tanh((t-t_k)/tau) - tanh((t-t_k+1)/tau)]/2:
        successive sinusoids of stroke S_k and period T_k for n_k cycles, each switched on and off by a
        tanh window of width tau (seed eqs. 19-22)."""
        tau = self._blend
        x = 0.0
        t0 = 0.0
        for duration, amplitude, omega in self._segs:
            t1 = t0 + duration
            wk = 0.5 * (math.tanh((t - t0) / tau) - math.tanh((t - t1) / tau))
            x += wk * amplitude * math.sin(omega * (t - t0))
            t0 = t1
        return x

    def _prepare_solitary(self, s, d, g):
        """Goring (1978): dX/dt = c eta/(d + eta), eta = H sech^2(k (c t - X) - k x0), integrated once."""
        H = s["height"]
        k = math.sqrt(3 * H / (4 * d ** 3))
        c = math.sqrt(g * (d + H))
        x0 = 3.8 / k  # start where eta/H ~ 1e-3
        dur = 2 * x0 / c
        n = 4000
        ts = np.linspace(0.0, dur, n + 1)
        xs = np.zeros(n + 1)
        for i in range(n):
            dt = ts[i + 1] - ts[i]
            eta = H / math.cosh(k * (c * ts[i] - xs[i] - x0)) ** 2
            xm = xs[i] + 0.5 * dt * c * eta / (d + eta)
            eta = H / math.cosh(k * (c * (ts[i] + 0.5 * dt) - xm - x0)) ** 2
            xs[i + 1] = xs[i] + dt * c * eta / (d + eta)
        self._t, self._x = ts + s.get("delay", 0.0), xs


class PistonDrive:
    """Paddle state (X, U) of one wavemaker: follows its script, or the latest external command
    through a filter limited by the scene's stroke, velocity and acceleration."""

    def __init__(self, name, spec, depth, g):
        self.name = name
        self.script = Script(spec["script"], depth, g)
        lim = spec["limits"]
        self.stroke, self.vmax, self.amax = lim["stroke"], lim["velocity"], lim["acceleration"]
        cmd = spec["command"]
        self.timeout, self.fallback = cmd["timeout"], cmd["fallback"]
        self.reset()

    def reset(self):
        self.x = self.script.displacement(0.0)
        self.u = 0.0
        self.target = None
        self.t_cmd = -math.inf
        self.mode = "script"

    def command(self, target, t):
        """Take a target displacement (m). Returns None if accepted, else the reason it was rejected."""
        if not math.isfinite(target):
            return f"command {target!r} is not finite"
        if abs(target) > self.stroke:
            return f"command {target:.4g} m outside the stroke limit [-{self.stroke:g}, {self.stroke:g}] m"
        self.target = float(target)
        self.t_cmd = t
        self.mode = "command"
        return None

    def advance(self, t, dt):
        """Move the paddle from t - dt to t; returns (X, U)."""
        if self.mode == "command" and t - self.t_cmd > self.timeout:
            self.mode = "hold" if self.fallback == "hold" else "return"
            if self.mode == "hold":
                self.target = self.x
        if self.mode == "script":
            self.x, self.u = self.script.displacement(t), self.script.velocity(t)
            return self.x, self.u
        target = self.script.displacement(t) if self.mode == "return" else self.target
        self._track(target, dt)
        return self.x, self.u

    def _track(self, target, dt):
        """Time-optimal approach under |U| <= vmax, |dU/dt| <= amax: U* = sign(e) min(vmax, sqrt(2 amax |e|))."""
        e = target - self.x
        u_des = math.copysign(min(self.vmax, math.sqrt(2.0 * self.amax * abs(e))), e)
        du = max(-self.amax * dt, min(self.amax * dt, u_des - self.u))
        self.u += du
        self.x = max(-self.stroke, min(self.stroke, self.x + self.u * dt))
