"""The half neighbour list, its stripes, and the pair loops against a direct O(N^2) evaluation.

The reference is written straight from the seed's equations (eqs. 9-11, 13, 14, 16) with numpy over
every pair, with no neighbour list, no symmetry and no stripes: the solver's rates must agree with it
to round-off (1e-9 relative), in 2D and 3D, with fluid and boundary particles of different h.
"""
import math

import numpy as np
import pytest

from sph_ros.core.kernel import NORM_2D, NORM_3D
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


def _flowing(dim, steps=40):
    s = Solver(build_setup(load_scene(DAM[dim])))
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
        row = nl.nbr[nl.ptr[i]:nl.ptr[i + 1] - 1] if i < nf else []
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
            touched = np.unique(np.concatenate([rows] + [nl.nbr[nl.ptr[i]:nl.ptr[i + 1] - 1] for i in rows]))
            assert np.all(owner[touched] == -1)
            owner[touched] = t
            busy += len(rows) > 0
    assert np.all(rows_seen == 1)  # every fluid row runs once
    assert busy >= 4  # this tank has several bins at work, so the check above bites


def _reference_rates(s):
    """acc, drho, XSPH velocity of eqs. 10, 13, 16 over every pair, with numpy."""
    st, p, n, nf = s.setup, s.p, s.n_active, s.n_fluid
    dim = s.dim
    norm = NORM_2D if dim == 2 else NORM_3D
    pos, vel, rho, m, h = p.pos[:n], p.vel[:n], p.rho[:n], p.mass[:n], p.h[:n]
    prs = st.b * ((rho / st.rho0) ** st.gamma - 1.0)  # Tait, eq. 14
    c = st.c0 * (rho / st.rho0) ** ((st.gamma - 1.0) / 2.0)
    d, r2, hij, near = _all_pairs(pos, h, n)
    fluid = p.kind[:n] == FLUID
    near &= fluid[:, None]  # rows: fluid; boundary rows only take the density rate (below)
    r = np.sqrt(np.maximum(r2, 1e-24))
    q = r / hij
    dfdq = np.where(q < 1.0, -3.0 * q + 2.25 * q * q, -0.75 * (2.0 - q) ** 2)  # eq. 9
    f = np.where(q < 1.0, 1.0 - 1.5 * q * q + 0.75 * q ** 3, 0.25 * (2.0 - q) ** 3)
    grad = np.where(near, norm / hij ** (dim + 1) * dfdq / r, 0.0)[..., None] * d  # grad_i W_ij
    wij = np.where(near, norm / hij ** dim * f, 0.0)
    v = vel[:, None, :] - vel[None, :, :]
    vdotr = (v * d).sum(axis=-1)
    rho_ij = 0.5 * (rho[:, None] + rho[None, :])
    mu = hij * vdotr / (r2 + 0.01 * hij * hij)
    visc = np.where(vdotr < 0.0, -st.alpha * 0.5 * (c[:, None] + c[None, :]) * mu / rho_ij, 0.0)  # eq. 11
    coef = prs[:, None] / rho[:, None] ** 2 + prs[None, :] / rho[None, :] ** 2 + visc
    acc = -(m[None, :, None] * coef[..., None] * grad).sum(axis=1)  # eq. 10
    acc[:, -1] -= st.g
    drho = (m[None, :] * (v * grad).sum(axis=-1)).sum(axis=1)  # eq. 13
    bnd_rows = (m[:, None] * (v * grad).sum(axis=-1))[:, ~fluid].sum(axis=0)  # boundary: fluid neighbours
    ff = near & fluid[None, :]
    xsph = vel - st.xsph_eps * (m[None, :, None] * np.where(ff, wij / rho_ij, 0.0)[..., None] * v).sum(axis=1)
    return acc[:nf], drho[:nf], xsph[:nf], bnd_rows


@pytest.mark.parametrize("dim", [2, 3])
def test_rates_match_direct_evaluation(dim):
    s = _flowing(dim)
    s._rates()
    acc, drho, xsph, drho_b = _reference_rates(s)
    nf, na = s.n_fluid, s.n_active
    scale_a = np.abs(acc).max()
    assert np.abs(s.acc[:nf] - acc).max() < 1e-9 * scale_a
    assert np.abs(s.drho[:nf] - drho).max() < 1e-9 * np.abs(drho).max()
    assert np.abs(s.xsph[:nf] - xsph).max() < 1e-9 * np.abs(xsph).max()
    assert np.abs(s.drho[nf:na] - drho_b).max() < 1e-9 * np.abs(drho_b).max()
    assert math.isfinite(float(s.dtmin[:nf].min()))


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
