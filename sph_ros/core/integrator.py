"""Per-particle updates: the position updates of the three integrators (core/stepping.py), each with
the imposed motion of the pistons and the largest displacement since the neighbour build in the same
pass, and the guards run after every step. Dimension-generic; O(N), parallel, no allocation."""
import math

from numba import njit, prange

from .particles import PISTON
from .penetration import solid_bit

OK = 0
NON_FINITE = 1
DENSITY_BAND = 2


CHUNKS = 64  # row blocks of the parallel passes that also reduce a maximum (one slot per block)


@njit(cache=True, inline="always")
def _impose(i, kind, body, pos0, disp, speed, pos, vel, pos_built):
    """A piston particle's imposed motion, x = x0 + X(t) and u = U(t) along x; returns its squared
    displacement since the neighbour build (0 for the other boundary particles, which stay put)."""
    if kind[i] != PISTON:
        return 0.0
    k = body[i]
    pos[i, 0] = pos0[i, 0] + disp[k]
    vel[i, 0] = speed[k]
    d2 = 0.0
    for d in range(pos.shape[1]):
        e = pos[i, d] - pos_built[i, d]
        d2 += e * e
    return d2


@njit(cache=True, inline="always")
def _largest(bounds):
    """The largest displacement since the build, from the per-block squared maxima."""
    m = 0.0
    for c in range(bounds.shape[0]):
        m = max(m, bounds[c])
    return math.sqrt(m)


@njit(cache=True, inline="always")
def _block(c, nc, n_fluid, n_active):
    """Rows of block c of nc: an equal share of the fluid rows (f0:f1) and one of the boundary rows (b0:b1).
    Equal runs of all the rows gave one thread the fluid and the other the boundary, whose rows cost a
    fraction of a fluid row's: in a 3D tank, where the walls are most of the rows, 2 threads ran the
    predictor-corrector's update slower than one."""
    fs = (n_fluid + nc - 1) // nc
    bs = (n_active - n_fluid + nc - 1) // nc
    f0 = min(c * fs, n_fluid)
    b0 = min(n_fluid + c * bs, n_active)
    return f0, min(f0 + fs, n_fluid), b0, min(b0 + bs, n_active)


@njit(parallel=True, cache=True)
def advance(n_fluid, n_active, dt, pos_n, vel_n, rho_n, xsph, acc, drho, pos, vel, rho, pos_built, bounds, save,
            kind, body, pos0, disp, speed, rho_floor):
    """x = x^n + dt V, v = v^n + dt a, rho = rho^n + dt D: the predictor with dt/2 and, with the
    mid-step rates and the full dt, the corrector x^{n+1} = 2 x^{n+1/2} - x^n (Monaghan 1989).

    save=True (predictor) first stores the state at t^n into pos_n, vel_n, rho_n. The pistons move to
    the drives' state disp, speed (their mid-step state for the predictor). A boundary particle's density
    never falls below rho_floor (boundary.density_floor: rho0, else 0). bounds[c] gets, per block of rows,
    the largest squared displacement since the neighbour list was built; returns the largest displacement.
    """
    dim = pos.shape[1]
    nc = bounds.shape[0]
    for c in prange(nc):
        f0, f1, b0, b1 = _block(c, nc, n_fluid, n_active)
        d2max = 0.0
        for i in range(f0, f1):
            d2 = 0.0
            for d in range(dim):
                if save:
                    pos_n[i, d] = pos[i, d]
                    vel_n[i, d] = vel[i, d]
                x = pos_n[i, d] + dt * xsph[i, d]
                vel[i, d] = vel_n[i, d] + dt * acc[i, d]
                pos[i, d] = x
                e = x - pos_built[i, d]
                d2 += e * e
            d2max = max(d2max, d2)
            if save:
                rho_n[i] = rho[i]
            rho[i] = rho_n[i] + dt * drho[i]
        for i in range(b0, b1):
            if save:
                rho_n[i] = rho[i]
            rho[i] = max(rho_n[i] + dt * drho[i], rho_floor)
            d2max = max(d2max, _impose(i, kind, body, pos0, disp, speed, pos, vel, pos_built))
        bounds[c] = d2max
    return _largest(bounds)


@njit(parallel=True, cache=True)
def verlet_advance(n_fluid, n_active, dt, euler, pos, vel, rho, vel_m1, rho_m1, xsph, acc, drho, pos_built, bounds,
                   kind, body, pos0, disp, speed, rho_floor):
    """Verlet step of Monaghan (1994), as in DualSPHysics, from the rates at t^n:
    x^{n+1} = x^n + dt V^n + dt^2/2 a^n, v^{n+1} = v^{n-1} + 2 dt a^n, rho^{n+1} = rho^{n-1} + 2 dt D^n;
    with euler=True (every N-th step, which decouples the odd and even steps) v^{n+1} = v^n + dt a^n and
    rho^{n+1} = rho^n + dt D^n. vel_m1, rho_m1 hold the state at t^{n-1} and are given the one at t^n.
    Pistons, the boundary's density floor, bounds and the return value as in advance."""
    dim = pos.shape[1]
    nc = bounds.shape[0]
    two = 1.0 if euler else 2.0
    for c in prange(nc):
        f0, f1, b0, b1 = _block(c, nc, n_fluid, n_active)
        d2max = 0.0
        for i in range(f0, f1):
            d2 = 0.0
            for d in range(dim):
                v = vel[i, d]
                sv = xsph[i, d]  # read before vel is written: with XSPH off the solver passes vel as xsph
                base = v if euler else vel_m1[i, d]
                vel_m1[i, d] = v
                vel[i, d] = base + two * dt * acc[i, d]
                x = pos[i, d] + dt * sv + 0.5 * dt * dt * acc[i, d]
                pos[i, d] = x
                e = x - pos_built[i, d]
                d2 += e * e
            d2max = max(d2max, d2)
            r = rho[i]
            base = r if euler else rho_m1[i]
            rho_m1[i] = r
            rho[i] = base + two * dt * drho[i]
        for i in range(b0, b1):
            r = rho[i]
            base = r if euler else rho_m1[i]
            rho_m1[i] = r
            rho[i] = max(base + two * dt * drho[i], rho_floor)
            d2max = max(d2max, _impose(i, kind, body, pos0, disp, speed, pos, vel, pos_built))
        bounds[c] = d2max
    return _largest(bounds)


@njit(parallel=True, cache=True)
def symplectic_drift(n_fluid, n_active, dt, pos, vel, rho, vel_n, rho_n, xs, corr, acc, drho, pos_built, bounds, kind,
                     body, pos0, disp, speed, rho_floor):
    """First half of the position-Verlet step (drift): saves v^n, rho^n into vel_n, rho_n; then
    x^{n+1/2} = x^n + dt/2 (v^n + XSPH correction), and the state the mid-step rates are evaluated
    with: v* = v^n + dt/2 a, rho^{n+1/2} = rho^n + dt/2 D from the last rates (an O(dt^2) estimate,
    which keeps the step second order). The pistons move to their mid-step state; the boundary's density
    floor, bounds and the return value as in advance. With XSPH off (xs False) the correction is zero and
    corr is not read."""
    dim = pos.shape[1]
    nc = bounds.shape[0]
    half = 0.5 * dt
    for c in prange(nc):
        f0, f1, b0, b1 = _block(c, nc, n_fluid, n_active)
        d2max = 0.0
        for i in range(f0, f1):
            d2 = 0.0
            for d in range(dim):
                v = vel[i, d]
                vel_n[i, d] = v
                x = pos[i, d] + half * ((v + corr[i, d]) if xs else v)
                pos[i, d] = x
                vel[i, d] = v + half * acc[i, d]
                e = x - pos_built[i, d]
                d2 += e * e
            d2max = max(d2max, d2)
            rho_n[i] = rho[i]
            rho[i] = rho[i] + half * drho[i]
        for i in range(b0, b1):
            rho_n[i] = rho[i]
            rho[i] = max(rho[i] + half * drho[i], rho_floor)
            d2max = max(d2max, _impose(i, kind, body, pos0, disp, speed, pos, vel, pos_built))
        bounds[c] = d2max
    return _largest(bounds)


@njit(parallel=True, cache=True)
def symplectic_kick_drift(n_fluid, n_active, dt, pos, vel, rho, vel_n, rho_n, xs, corr, xsph, acc, drho, pos_built,
                          bounds, kind, body, pos0, disp, speed, rho_floor):
    """Second half of the position-Verlet step, from the rates at t^{n+1/2}: v^{n+1} = v^n + dt a,
    rho^{n+1} = rho^n + dt D, x^{n+1} = x^{n+1/2} + dt/2 v^{n+1} + dt/2 (2 k - k_old), with k the XSPH
    correction now (XSPH velocity minus the velocity it was evaluated with) and k_old the one the first
    drift used: x^{n+1} - x^n then holds dt k, the correction at the half step (midpoint rule; with
    k_old alone the step would be first order). corr keeps k for the next drift. Pistons, the boundary's
    density floor, bounds and the return value as in advance. With XSPH off (xs False) k = 0, and neither
    corr nor xsph is read."""
    dim = pos.shape[1]
    nc = bounds.shape[0]
    half = 0.5 * dt
    for c in prange(nc):
        f0, f1, b0, b1 = _block(c, nc, n_fluid, n_active)
        d2max = 0.0
        for i in range(f0, f1):
            d2 = 0.0
            for d in range(dim):
                v = vel_n[i, d] + dt * acc[i, d]
                if xs:
                    k = xsph[i, d] - vel[i, d]
                    x = pos[i, d] + half * (v + 2.0 * k - corr[i, d])
                    corr[i, d] = k
                else:
                    x = pos[i, d] + half * v
                vel[i, d] = v
                pos[i, d] = x
                e = x - pos_built[i, d]
                d2 += e * e
            d2max = max(d2max, d2)
            rho[i] = rho_n[i] + dt * drho[i]
        for i in range(b0, b1):
            rho[i] = max(rho_n[i] + dt * drho[i], rho_floor)
            d2max = max(d2max, _impose(i, kind, body, pos0, disp, speed, pos, vel, pos_built))
        bounds[c] = d2max
    return _largest(bounds)


GUARD_SLOTS = 6  # per row block of guard's scratch: code, index, removed, crossings, last crossing and its solid


@njit(parallel=True, cache=True)
def guard(n_fluid, n_active, pos, vel, rho, kind, pid, lo, hi, rho_lo, rho_hi, s_normal, s_offset, s_body, s_ptr,
          disp, keys, near, crossed, by_solid, scratch):
    """Check every active particle. Fluid particles outside [lo, hi] are marked removed (kind -1); a fluid
    particle inside a solid region (core/penetration.py) is marked in crossed[pid] and counted in by_solid,
    once per particle; a particle is tested only against the solids near its cell (keys, from the last
    sort; near, the cells' masks of core/penetration.py). Runs in parallel over row blocks; scratch is
    (CHUNKS, GUARD_SLOTS + solids) int64. A block stops its fluid checks at its first bad particle.

    Returns (code, particle index, number removed, particles newly found past a boundary face, index and
    solid of the last of them): code NON_FINITE for a non-finite position, velocity or density,
    DENSITY_BAND for a density outside [rho_lo, rho_hi], reported for the lowest such index.
    """
    dim = pos.shape[1]
    n_solids = s_ptr.shape[0] - 1
    nc = scratch.shape[0]
    size = (n_active + nc - 1) // nc
    for c in prange(nc):
        out = scratch[c]
        out[:] = 0
        out[1] = -1
        out[4] = -1
        out[5] = -1
        a = c * size
        b = min(a + size, n_active)
        first = b  # the block's first particle with a non-finite or out-of-band state
        for i in range(a, b):  # branch-free: NaN fails every comparison, and inf fails x - x == 0
            r = rho[i]
            ok = (r >= rho_lo) & (r <= rho_hi)
            for d in range(dim):
                ok &= (pos[i, d] - pos[i, d] == 0.0) & (vel[i, d] - vel[i, d] == 0.0)
            first = min(first, b if ok else i)
        if first < b:
            finite = math.isfinite(rho[first])
            for d in range(dim):
                finite &= math.isfinite(pos[first, d]) & math.isfinite(vel[first, d])
            out[0], out[1] = (DENSITY_BAND if finite else NON_FINITE), first
        for i in range(a, min(first, n_fluid)):
            outside = False
            for d in range(dim):
                outside |= (pos[i, d] < lo[d]) | (pos[i, d] > hi[d])
            if outside:
                kind[i] = -1
                out[2] += 1
                continue
            mask = near[keys[i]]
            if mask == 0 or crossed[pid[i]]:
                continue
            for s in range(n_solids):
                if mask & solid_bit(s) == 0:
                    continue
                inside = True
                for k in range(s_ptr[s], s_ptr[s + 1]):
                    e = s_offset[k]
                    if s_body[k] >= 0:
                        e += s_normal[k, 0] * disp[s_body[k]]
                    for d in range(dim):
                        e -= s_normal[k, d] * pos[i, d]
                    if e <= 0.0:
                        inside = False
                        break
                if inside:
                    crossed[pid[i]] = True
                    out[GUARD_SLOTS + s] += 1
                    out[3] += 1
                    out[4], out[5] = i, s
                    break
    removed = 0
    crossings = 0
    ci = -1
    cs = -1
    for c in range(nc):
        out = scratch[c]
        removed += out[2]
        crossings += out[3]
        if out[4] >= 0:
            ci, cs = out[4], out[5]
        for s in range(n_solids):
            by_solid[s] += out[GUARD_SLOTS + s]
        if out[0] != OK:
            return out[0], out[1], removed, crossings, ci, cs
    return OK, -1, removed, crossings, ci, cs
