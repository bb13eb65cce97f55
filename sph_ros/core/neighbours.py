"""Cell-linked list by counting sort and a Verlet neighbour list with a skin; O(N) per build.

Particles are reordered by (block, cell): fluid first, then boundary, then removed ones, so that
each block is contiguous and neighbours sit close in memory. The neighbour list (CSR, int32) holds
every pair closer than 2 h_ij + skin and is reused until some particle may have moved half the skin.
Fluid particles list fluid and boundary neighbours; boundary particles list fluid neighbours only.
"""
import numpy as np
from numba import njit, prange


class Grid:
    """A regular grid of cubic cells over the domain, padded by one cell on every side."""

    def __init__(self, lo, hi, cell):
        self.cell = float(cell)
        self.origin = np.asarray(lo, dtype=np.float64) - self.cell
        self.shape = (np.ceil((np.asarray(hi) - np.asarray(lo)) / self.cell).astype(np.int64) + 2)
        self.ncells = int(np.prod(self.shape))
        strides = np.ones(len(self.shape), dtype=np.int64)
        for d in range(len(self.shape) - 2, -1, -1):
            strides[d] = strides[d + 1] * self.shape[d + 1]
        self.strides = strides
        dim = len(self.shape)
        offs = np.array(np.meshgrid(*[[-1, 0, 1]] * dim, indexing="ij")).reshape(dim, -1).T
        self.offsets = (offs @ strides).astype(np.int64)


@njit(cache=True)
def cell_keys(pos, kind, origin, inv_cell, shape, strides, ncells, keys):
    """Sort key of every particle: its cell, offset by ncells for boundary, 2*ncells if removed."""
    dim = pos.shape[1]
    for i in range(pos.shape[0]):
        if kind[i] < 0:
            keys[i] = 2 * ncells
            continue
        c = 0
        for d in range(dim):
            ic = int((pos[i, d] - origin[d]) * inv_cell)
            ic = min(max(ic, 1), shape[d] - 2)
            c += ic * strides[d]
        keys[i] = c if kind[i] == 0 else ncells + c


@njit(cache=True)
def counting_sort(keys, start, fill, perm):
    """Stable counting sort: perm lists particles by key; start[k]:start[k+1] is bin k."""
    start[:] = 0
    for i in range(keys.shape[0]):
        start[keys[i] + 1] += 1
    for k in range(start.shape[0] - 1):
        start[k + 1] += start[k]
    fill[:] = start[:-1]
    for i in range(keys.shape[0]):
        k = keys[i]
        perm[fill[k]] = i
        fill[k] += 1


@njit(cache=True, inline="always")
def _scan(i, pos, h, lo, hi, skin, nbr, base, fill):
    dim = pos.shape[1]
    n = 0
    for j in range(lo, hi):
        if j == i:
            continue
        r2 = 0.0
        for d in range(dim):
            e = pos[i, d] - pos[j, d]
            r2 += e * e
        rc = h[i] + h[j] + skin  # 2 h_ij + skin with h_ij the mean smoothing length
        if r2 < rc * rc:
            if fill:
                nbr[base + n] = j
            n += 1
    return n


@njit(parallel=True, cache=True)
def neighbour_pass(n_fluid, n_active, pos, h, keys, start, ncells, offsets, skin, ptr, nbr, counts, fill):
    """Count (fill=False) or write from ptr (fill=True) the neighbours of every active particle."""
    for i in prange(n_active):
        c = keys[i] if i < n_fluid else keys[i] - ncells
        base = ptr[i]
        n = 0
        for o in offsets:
            cc = c + o
            n += _scan(i, pos, h, start[cc], start[cc + 1], skin, nbr, base + n, fill)
            if i < n_fluid:
                b = ncells + cc
                n += _scan(i, pos, h, start[b], start[b + 1], skin, nbr, base + n, fill)
        counts[i] = n


class NeighbourList:
    """Keeps particles sorted by cell and their neighbour list fresh (rebuilt only when needed)."""

    def __init__(self, grid, skin, n):
        self.grid = grid
        self.skin = float(skin)
        self.keys = np.empty(n, dtype=np.int64)
        self.start = np.empty(2 * grid.ncells + 2, dtype=np.int64)
        self.fill = np.empty(2 * grid.ncells + 1, dtype=np.int64)
        self.perm = np.empty(n, dtype=np.int64)
        self.ptr = np.zeros(n + 1, dtype=np.int64)
        self.counts = np.zeros(n, dtype=np.int64)
        self.nbr = np.empty(max(16 * n, 1), dtype=np.int32)
        self.pos_built = None
        self.builds = 0

    def sort(self, parts):
        """Reorder particles by (block, cell); returns (n_fluid, n_boundary)."""
        g = self.grid
        cell_keys(parts.pos, parts.kind, g.origin, 1.0 / g.cell, g.shape, g.strides, g.ncells, self.keys)
        counting_sort(self.keys, self.start, self.fill, self.perm)
        parts.permute(self.perm)
        self.keys[:] = self.keys[self.perm]
        n_fluid = int(self.start[g.ncells])
        n_active = int(self.start[2 * g.ncells])
        return n_fluid, n_active - n_fluid

    def build(self, parts, n_fluid, n_active):
        """Sorted particles in; CSR neighbour list (ptr, nbr) out."""
        g = self.grid
        self.ptr[:] = 0
        neighbour_pass(n_fluid, n_active, parts.pos, parts.h, self.keys, self.start, g.ncells, g.offsets,
                       self.skin, self.ptr, self.nbr, self.counts, False)
        self.ptr[0] = 0
        np.cumsum(self.counts[:n_active], out=self.ptr[1:n_active + 1])
        self.ptr[n_active + 1:] = self.ptr[n_active]
        total = int(self.ptr[n_active])
        if total > self.nbr.shape[0]:
            self.nbr = np.empty(int(total * 1.25) + 16, dtype=np.int32)
        neighbour_pass(n_fluid, n_active, parts.pos, parts.h, self.keys, self.start, g.ncells, g.offsets,
                       self.skin, self.ptr, self.nbr, self.counts, True)
        self.pos_built = parts.pos.copy()
        self.builds += 1
        return total
