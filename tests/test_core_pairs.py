"""The half neighbour list, its stripes, and the pair loops against a direct O(N^2) evaluation.

The reference is written straight from the equations (seed eqs. 9-14, 16, 18; the Wendland C2 kernel,
the tensile correction of Monaghan 2000, delta-SPH of Molteni & Colagrossi 2009 and Fourtakas et al.
2019, each integrator's update) with numpy over every pair, with no neighbour list, no symmetry and no
stripes: the solver must agree with it to round-off (1e-9 relative), in 2D and 3D, with fluid and
boundary particles of different h, for every option of the pair loops.
"""
import math

import numpy as np
import pytest

from sph_ros.core.particles import FLUID
from sph_ros.core.solver import Solver
from sph_ros.scene import load_scene
from sph_ros.scene.geometry import build_setup

DAM = {
    2: {"name": "pairs2d", "dimensions": 2, "resolution": {"dx": 0.02}, "time": {"t_end": 1.0},
        "tank": {"min": [0, 0], "max": [1.2, 0.5]}, "fluid": [{"min": [0, 0], "max": [0.4, 0.3]}]},
    3: {"name": "pairs3d", "dimensions": 3, "resolution": {"dx": 0.04}, "time": {"t_end": 1.0},
        "tank": {"min": [0, 0, 0], "max": [1.2, 0.3, 0.5]}, "fluid": [{"min": [0, 0, 0], "max": [0.4, 0.3, 0.3]}]},
}


def _flowing(dim, steps=40, overrides=()):
    s = Solver(build_setup(load_scene(DAM[dim], list(overrides))))
    for _ in range(steps):
        s.step()
    return s


def _all_pairs(pos, h, n):
    d = pos[:n, None, :] - pos[None, :n, :]
    r2 = (d * d).sum(axis=-1)
    hij = 0.5 * (h[:n, None] + h[None, :n])
    return d, r2, hij, (r2 < 4.0 * hij * hij) & ~np.eye(n, dtype=bool)


@pytest.mark.parametrize("dim", [2, 3])
def test_half_list_holds_every_pair_once(dim):
    s = _flowing(dim)
    nf, na, nl = s.n_fluid, s.n_active, s.nl
    _, _, _, near = _all_pairs(s.p.pos, s.p.h, na)
    listed = np.zeros((na, na), dtype=np.int64)
    for i in range(na):
        row = nl.nbr[nl.ptr[i]:nl.ptr[i] + nl.cnt[i]] if i < nf else []
        for k, j in enumerate(row):
            listed[i, j] += 1
            assert (j < nf) == (nl.ptr[i] + k < nl.split[i])  # fluid neighbours first, then boundary ones
            assert j > i
    once = listed + listed.T
    near[nf:, nf:] = False  # boundary-boundary pairs do not interact
    assert np.all(once[near] == 1)  # each pair within 2 h_ij once, from its fluid row
    assert np.all(once <= 1)
    assert not listed[nf:].any()  # boundary rows list nothing


@pytest.mark.parametrize("dim", [2, 3])
def test_a_build_whose_runs_outgrow_their_rooms_lists_the_same_pairs(dim):
    """The one-scan build writes each run of rows into room sized by its count at the last build: where a run
    has outgrown it (here every run, told its last count was 0), the build scans again with the rooms laid out
    from the true counts and lists exactly what a build with the right rooms lists, row by row."""
    s = _flowing(dim)
    nl, nf = s.nl, s.n_fluid

    def rows():
        return [(nl.nbr[nl.ptr[i]:nl.split[i]].tolist(), nl.nbr[nl.split[i]:nl.ptr[i] + nl.cnt[i]].tolist())
                for i in range(nf)]

    pairs = nl.build(s.p, nf, s.n_active)
    right = rows()
    nl.used[:] = 0
    assert nl.build(s.p, nf, s.n_active) == pairs
    assert not nl.full.any()
    assert rows() == right


@pytest.mark.parametrize("dim", [2, 3])
def test_bins_of_one_colour_never_write_the_same_particle(dim):
    """What runs at once (the bins of one colour) writes disjoint sets: its rows and their neighbours."""
    s = _flowing(dim)
    nl = s.nl
    rows_seen = np.zeros(s.n_fluid, dtype=np.int64)
    busy = 0
    for colour in range(4):
        owner = np.full(s.n_active, -1)
        for t in range(nl.bins.shape[1] - 1):
            rows = [np.arange(nl.seg_lo[g], nl.seg_hi[g]) for g in range(nl.bins[colour, t], nl.bins[colour, t + 1])]
            rows = np.concatenate(rows) if rows else np.zeros(0, dtype=np.int64)
            rows_seen[rows] += 1
            touched = np.unique(np.concatenate([rows] + [nl.nbr[nl.ptr[i]:nl.ptr[i] + nl.cnt[i]] for i in rows]))
            assert np.all(owner[touched] == -1)
            owner[touched] = t
            busy += len(rows) > 0
    assert np.all(rows_seen == 1)  # every fluid row runs once
    assert busy >= 4  # this tank has several bins at work, so the check above bites


def _shape(kernel, q):
    """f(q) and df/dq of eq. 9 (cubic spline) or of the Wendland C2 kernel, written out from the papers."""
    if kernel == "cubic_spline":
        f = np.where(q < 1.0, 1.0 - 1.5 * q * q + 0.75 * q ** 3, np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0))
        df = np.where(q < 1.0, -3.0 * q + 2.25 * q * q, np.where(q < 2.0, -0.75 * (2.0 - q) ** 2, 0.0))
        return f, df, (10.0 / (7.0 * math.pi), 1.0 / math.pi)
    a = np.clip(1.0 - 0.5 * q, 0.0, None)
    return a ** 4 * (2.0 * q + 1.0), -5.0 * q * a ** 3, (7.0 / (4.0 * math.pi), 21.0 / (16.0 * math.pi))


def _reference_rates(s, pos=None, vel=None, rho=None):
    """acc, drho, XSPH velocity of eqs. 10, 13, 16 (and the options of the solver's scheme: tensile
    correction, delta-SPH) over every pair, with numpy; rows in the solver's order. Returns (acc, drho,
    xsph) for every active row (acc and xsph meaningful for fluid rows only)."""
    st, p, n = s.setup, s.p, s.n_active
    sch, dim = st.scheme, s.dim
    pos = p.pos[:n] if pos is None else pos
    vel = p.vel[:n] if vel is None else vel
    rho = p.rho[:n] if rho is None else rho
    m, h = p.mass[:n], p.h[:n]
    prs = st.b * ((rho / st.rho0) ** st.gamma - 1.0)  # Tait, eq. 14
    c = st.c0 * (rho / st.rho0) ** ((st.gamma - 1.0) / 2.0)
    d = pos[:, None, :] - pos[None, :, :]
    r2 = (d * d).sum(axis=-1)
    hij = 0.5 * (h[:, None] + h[None, :])
    fluid = p.kind[:n] == FLUID
    near = (r2 < 4.0 * hij * hij) & ~np.eye(n, dtype=bool) & (fluid[:, None] | fluid[None, :])
    r = np.sqrt(np.maximum(r2, 1e-24))
    q = r / hij
    f, dfdq, norms = _shape(sch.kernel, q)
    norm = norms[dim - 2]
    grad = np.where(near, norm / hij ** (dim + 1) * dfdq / r, 0.0)[..., None] * d  # grad_i W_ij
    grad *= st.gradient_scale  # resolution.gradient: lattice, 1 / the start lattice's gradient moment
    wij = np.where(near, norm / hij ** dim * f, 0.0)
    v = vel[:, None, :] - vel[None, :, :]
    vdotr = (v * d).sum(axis=-1)
    rho_ij = 0.5 * (rho[:, None] + rho[None, :])
    mu = hij * vdotr / (r2 + 0.01 * hij * hij)
    visc = np.where(vdotr < 0.0, -st.alpha * 0.5 * (c[:, None] + c[None, :]) * mu / rho_ij, 0.0)  # eq. 11
    pr = prs / rho ** 2
    coef = pr[:, None] + pr[None, :] + visc
    if sch.tensile:  # Monaghan (2000): R_ij (W_ij / W(dp))^4
        R = np.where(pr < 0.0, -0.2 * pr, 0.01 * pr)
        fdp, _, _ = _shape(sch.kernel, st.dp / hij)
        coef = coef + (R[:, None] + R[None, :]) * (f / fdp) ** 4
    acc = -(m[None, :, None] * coef[..., None] * grad).sum(axis=1)  # eq. 10
    acc[:, -1] -= st.g
    drho = (m[None, :] * (v * grad).sum(axis=-1) * near).sum(axis=1)  # eq. 13
    if sch.diffusion != "none":  # delta-SPH, Molteni & Colagrossi (2009) / Fourtakas et al. (2019)
        pairs = near & (fluid[:, None] & fluid[None, :] if sch.diffusion == "molteni" else True)
        dr = rho[None, :] - rho[:, None]
        if sch.diffusion == "fourtakas":
            dr = dr - st.rho0 * st.g * d[..., -1] / st.c0 ** 2  # hydrostatic part, linearised eq. 17
        rdotg = (-d * grad).sum(axis=-1)  # r_ji . grad_i W
        vol = m / st.rho0 * (2.0 - rho / st.rho0)  # V_j = m_j / rho_j to first order in rho_j / rho0 - 1
        drho += (2.0 * st.delta * hij * st.c0 * dr * rdotg / (r2 + 0.01 * hij * hij) * vol[None, :]
                 * pairs).sum(axis=1)
    ff = near & fluid[None, :] & fluid[:, None]
    xsph = vel - st.xsph_eps * (m[None, :, None] * np.where(ff, wij / rho_ij, 0.0)[..., None] * v).sum(axis=1)
    return acc, drho, xsph


# (kernel, delta-SPH variant, tensile, XSPH eps, particle masses, gradient): every option of the pair loops
SCHEMES = [
    ("cubic_spline", None, False, 0.5, "uniform", "kernel"), ("wendland_c2", None, False, 0.5, "uniform", "kernel"),
    ("cubic_spline", "molteni", False, 0.5, "uniform", "kernel"),
    ("cubic_spline", "fourtakas", False, 0.5, "uniform", "kernel"),
    ("wendland_c2", "fourtakas", True, 0.5, "uniform", "kernel"),
    ("cubic_spline", None, True, 0.5, "uniform", "kernel"),
    ("wendland_c2", "fourtakas", False, 0.0, "uniform", "kernel"),
    ("wendland_c2", "fourtakas", False, 0.0, "hydrostatic", "kernel"),
    ("cubic_spline", "molteni", True, 0.5, "hydrostatic", "kernel"),
    ("wendland_c2", "fourtakas", False, 0.0, "hydrostatic", "lattice"),
    ("cubic_spline", "molteni", True, 0.5, "uniform", "lattice")]


def _options(kernel, diffusion, tensile, xsph=0.5, mass="uniform", gradient="kernel"):
    ov = [f"resolution.kernel={kernel}", f"physics.tensile_correction={'true' if tensile else 'false'}",
          f"physics.xsph_eps={xsph}", f"physics.mass={mass}", f"resolution.gradient={gradient}"]
    if diffusion:
        ov += ["physics.density_diffusion=0.1", f"physics.diffusion_variant={diffusion}"]
    return ov


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kernel,diffusion,tensile,xsph,mass,gradient", SCHEMES)
def test_rates_match_direct_evaluation(dim, kernel, diffusion, tensile, xsph, mass, gradient):
    s = _flowing(dim, overrides=_options(kernel, diffusion, tensile, xsph, mass, gradient))
    assert (s.setup.gradient_scale != 1.0) == (gradient == "lattice")
    if mass == "hydrostatic":  # the fluid's masses differ with the start depth: the loops read each one
        assert np.ptp(s.p.mass[:s.n_fluid]) > 1e-3 * s.p.mass[:s.n_fluid].mean()
    s._rates()
    acc, drho, xsph = _reference_rates(s)
    nf, na = s.n_fluid, s.n_active
    assert np.abs(s.acc[:nf] - acc[:nf]).max() < 1e-9 * np.abs(acc[:nf]).max()
    assert np.abs(s.drho[:nf] - drho[:nf]).max() < 1e-9 * np.abs(drho[:nf]).max()
    assert np.abs(s.xsph[:nf] - xsph[:nf]).max() < 1e-9 * np.abs(xsph[:nf]).max()
    assert np.abs(s.drho[nf:na] - drho[nf:na]).max() < 1e-9 * np.abs(drho[nf:na]).max()
    assert math.isfinite(float(s.dtmin[:nf].min()))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kernel", ["cubic_spline", "wendland_c2"])
def test_kernel_sums_match_direct_evaluation(dim, kernel):
    """Summation density (eq. 12) and the deck relaxation's Shepard sums (eq. 18): fluid rows over every
    neighbour and themselves, boundary rows over their fluid neighbours."""
    s = _flowing(dim, overrides=["physics.density=summation", f"resolution.kernel={kernel}"])
    s._sums()
    p, n, nf = s.p, s.n_active, s.n_fluid
    d = p.pos[:n, None, :] - p.pos[None, :n, :]
    hij = 0.5 * (p.h[:n, None] + p.h[None, :n])
    fluid = p.kind[:n] == FLUID
    f, _, norms = _shape(kernel, np.sqrt((d * d).sum(axis=-1)) / hij)
    wij = norms[dim - 2] / hij ** dim * f * (fluid[:, None] | fluid[None, :])
    wij[nf:, nf:] = 0.0
    np.fill_diagonal(wij, np.where(fluid, norms[dim - 2] / p.h[:n] ** dim, 0.0))  # f(0) = 1 for both kernels
    num = (wij * p.mass[None, :n]).sum(axis=1)
    den = (wij * (p.mass[:n] / p.rho[:n])[None, :]).sum(axis=1)
    np.testing.assert_allclose(s.num[:n], num, rtol=1e-10)
    np.testing.assert_allclose(s.den[:n], den, rtol=1e-10)


def _by_pid(s, *arrays):
    o = np.argsort(s.p.pid[:s.n_active])
    return [a[:s.n_active][o].copy() for a in arrays]


@pytest.mark.parametrize("floor", [False, True])
@pytest.mark.parametrize("integrator", ["predictor_corrector", "verlet", "symplectic"])
def test_integrator_step_matches_its_equations(integrator, floor):
    """One step of each integrator against its update written out with the direct-sum rates (2D, the
    modern scheme's options): Monaghan (1989) predictor-corrector, Monaghan (1994) Verlet (a leapfrog
    step, then a first-order one), position Verlet; with boundary.density_floor, every boundary density
    of each update at least rho0."""
    ov = _options("wendland_c2", "fourtakas", False) + [f"time.integrator={integrator}", "time.verlet_steps=2",
                                                        f"boundary.density_floor={'true' if floor else 'false'}"]
    s = _flowing(2, steps=41, overrides=ov)  # odd: Verlet's next step is a leapfrog one
    for _ in range(2):
        itg = s.integrator
        nf = s.n_fluid
        fluid_pid = np.sort(s.p.pid[:nf])
        x0, v0, r0 = _by_pid(s, s.p.pos, s.p.vel, s.p.rho)
        extra = {"verlet": lambda: _by_pid(s, itg.vel_m1, itg.rho_m1),
                 "symplectic": lambda: _by_pid(s, itg.corr, s.acc, s.drho)}.get(integrator, lambda: [])()
        order = np.argsort(s.p.pid[:s.n_active])
        kind = s.p.kind[:s.n_active][order]

        def rates(x, v, rho):
            """Reference rates at a state given in pid order, returned in pid order."""
            inv = np.empty_like(order)
            inv[order] = np.arange(len(order))
            a, dr, xs = _reference_rates(s, x[inv], v[inv], rho[inv])
            return a[order], dr[order], xs[order]

        s.step()
        dt = s.dt
        fl = kind == FLUID
        rho0 = s.setup.rho0

        def floored(r):
            return np.where(fl, r, np.maximum(r, rho0)) if floor else r

        x, v, rho = x0.copy(), v0.copy(), r0.copy()
        if integrator == "predictor_corrector":
            a, dr, xs = rates(x0, v0, r0)
            xh, vh, rh = x0.copy(), v0.copy(), floored(r0 + 0.5 * dt * dr)
            xh[fl] += 0.5 * dt * xs[fl]
            vh[fl] += 0.5 * dt * a[fl]
            a, dr, xs = rates(xh, vh, rh)
            x[fl], v[fl], rho = x0[fl] + dt * xs[fl], v0[fl] + dt * a[fl], floored(r0 + dt * dr)
        elif integrator == "verlet":
            vm1, rm1 = extra
            a, dr, xs = rates(x0, v0, r0)
            euler = s.steps % 2 == 1  # the step just taken was number steps - 1
            x[fl] += dt * xs[fl] + 0.5 * dt * dt * a[fl]
            v[fl] = (v0[fl] + dt * a[fl]) if euler else (vm1[fl] + 2.0 * dt * a[fl])
            rho = floored((r0 + dt * dr) if euler else (rm1 + 2.0 * dt * dr))
        else:
            corr, a_last, dr_last = extra
            xh, vh, rh = x0.copy(), v0.copy(), floored(r0 + 0.5 * dt * dr_last)
            xh[fl] += 0.5 * dt * (v0[fl] + corr[fl])
            vh[fl] += 0.5 * dt * a_last[fl]
            a, dr, xs = rates(xh, vh, rh)
            v[fl] = v0[fl] + dt * a[fl]
            x[fl] = xh[fl] + 0.5 * dt * (v[fl] + 2.0 * (xs[fl] - vh[fl]) - corr[fl])
            rho = floored(r0 + dt * dr)
        got_x, got_v, got_r = _by_pid(s, s.p.pos, s.p.vel, s.p.rho)
        assert np.array_equal(np.sort(s.p.pid[:s.n_fluid]), fluid_pid)
        scale_v = np.abs(v0).max() + dt * np.abs(a).max()
        assert np.abs(got_x - x).max() < 1e-9 * dt * scale_v
        assert np.abs(got_v - v).max() < 1e-9 * scale_v
        assert np.abs(got_r - rho).max() < 1e-9 * dt * np.abs(dr).max() + 1e-12 * s.setup.rho0


def test_reset_replays_the_run_exactly():
    """reset() restores the initial particles (the solver keeps only what a run changes): the same steps
    again give the same state, bit for bit."""
    s = Solver(build_setup(load_scene(DAM[2])))
    runs = []
    for _ in range(2):
        for _ in range(30):
            s.step()
        o = np.argsort(s.p.pid[:s.n_fluid])
        runs.append((s.t, s.p.pos[:s.n_fluid][o].copy(), s.p.vel[:s.n_fluid][o].copy()))
        s.reset()
    assert runs[0][0] == runs[1][0]
    assert np.array_equal(runs[0][1], runs[1][1]) and np.array_equal(runs[0][2], runs[1][2])
