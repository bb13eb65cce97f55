"""Cell-linked list by counting sort and a half Verlet neighbour list with a skin; O(N) per build.

Particles are reordered by (block, cell): fluid first, then boundary, then removed ones, so that each
block is contiguous and neighbours sit close in memory; with zbins > 1 (mDBC's ghost scans) each cell's
particles are ordered by their slice of it along the last axis too. The neighbour list (int32 indices)
holds every pair closer than the kernel's support radius (support x h_ij) + skin once: fluid row i lists
its fluid neighbours j > i (its own cell after i, then the forward half of the cell stencil), up to
split[i], then all its boundary neighbours, cnt[i] in all from ptr[i] on; boundary rows list nothing
(every pair involving water is held by its fluid row). The pair loops add each pair's contribution to
both particles. The list stays valid while no particle has moved half the skin since the build (the
solver checks after every position update).

One scan per build (a count and then a fill scan took 1.4-1.8x as long): the fluid rows are cut into
FILL_BLOCKS runs of whole cells, each written by one thread into its own stretch of nbr, row after row,
with room for the run's count at the last build, a sixteenth more and one row's candidates. A run keeps
its cells from build to build, so its count moves only by the particles that enter or leave them (runs of
equal length moved by 8-20 % on a flowing 3D dam break: a single row's half list changes as its particle
changes places in its cell). A row is written only where all its candidates fit in what is left of the
room (every candidate goes to the next slot and stays there only if near: branch-free); a run that does
not fit counts on, and the build re-cuts the runs, lays the rooms out from the counts and scans again
(the first build, after a count-only scan, too).

Tiles make the pair loops' writes to j race-free without atomics or per-thread buffers: the cells
are grouped into tiles of 2 x 2 cells in the two slowest axes of the cell index (x and z in 2D, x and
y in 3D), coloured like a checkerboard (4 colours). A pair never reaches beyond the next cell, so a
tile writes only to its own cells and the ring of cells around it, and two tiles of one colour, at
least one tile apart in some axis, never write to the same particle. The loops run the tiles of one
colour in parallel, then the next colour. Each tile's rows are contiguous runs (one per x slab).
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


# Unsigned index arithmetic for the pair loops: with j unsigned (np.uint64(nbr[k])), row j of a flattened
# (n, d) array starts at d * j, and its loads need no negative-index fix-up (Numba wraps signed indices).
ONE, TWO, THREE = np.uint64(1), np.uint64(2), np.uint64(3)


@njit(cache=True, inline="always")
def rows_flat(a):
    """A C-contiguous (n, d) array as a flat view of n * d entries: row j at d * j ... d * j + d - 1."""
    return a.reshape(a.size)


@njit(cache=True, inline="always")
def cell_of(x, origin, inv_cell, shape, strides):
    """(the index of the grid cell holding point x, whether that cell is inside the padded grid's
    interior, i.e. has a whole stencil of neighbour cells)."""
    c = 0
    inside = True
    for d in range(origin.shape[0]):
        ic = int((x[d] - origin[d]) * inv_cell)
        if ic < 1 or ic > shape[d] - 2:
            inside = False
        c += ic * strides[d]
    return c, inside


@njit(parallel=True, cache=True)
def cell_keys(pos, kind, origin, inv_cell, shape, strides, ncells, zbins, keys, fine):
    """Sort key of every particle: its cell, offset by ncells for boundary, 2*ncells if removed. With zbins > 1
    also fine[i] = keys[i] * zbins + the slice of its cell along the last axis it lies in: along the whole axis
    a particle's slice is int((z - origin) * inv_cell * zbins), monotone in z, clipped into its cell (0 for a
    removed particle); with zbins 1 fine is not written."""
    dim = pos.shape[1]
    inv_fine = inv_cell * zbins
    for i in prange(pos.shape[0]):
        if kind[i] < 0:
            keys[i] = 2 * ncells
            if zbins > 1:
                fine[i] = 2 * ncells * zbins
            continue
        c = 0
        u = 0.0
        ic = 0
        for d in range(dim):
            u = pos[i, d] - origin[d]
            ic = int(u * inv_cell)
            ic = min(max(ic, 1), shape[d] - 2)
            c += ic * strides[d]
        keys[i] = c if kind[i] == 0 else ncells + c
        if zbins > 1:  # u and ic are the last axis's
            fine[i] = keys[i] * zbins + min(max(int(u * inv_fine) - ic * zbins, 0), zbins - 1)


@njit(cache=True)
def counting_sort(keys, start, perm):
    """Stable counting sort: perm lists particles by key; start[k]:start[k+1] is bin k. The bins fill
    through start itself (start[k] advances to the end of bin k), which then shifts back by one bin."""
    start[:] = 0
    for i in range(keys.shape[0]):
        start[keys[i] + 1] += 1
    for k in range(start.shape[0] - 1):
        start[k + 1] += start[k]
    for i in range(keys.shape[0]):
        k = keys[i]
        perm[start[k]] = i
        start[k] += 1
    for k in range(start.shape[0] - 1, 0, -1):  # start[k] is now the end of bin k: the start of bin k + 1
        start[k] = start[k - 1]
    start[0] = 0


BINS = 16  # per colour: runs of tiles of about equal work, split between the threads


FILL_BLOCKS = 128  # runs of fluid rows with a stretch of nbr each (the scan's parallel work items)
SLACK = 16  # a run's room: its count at the last build, 1/SLACK of it more, and one row's candidates


@njit(cache=True, inline="always")
def _scan(x, h, xi, yi, zi, reach_i, lo, hi, half_support, nbr, base, fill, dim):
    """Count (and with fill, write from base) the particles j of lo..hi within reach of row i: closer than
    reach_i + half_support h_j (the support at h_ij plus the skin). Every candidate is written to the next
    slot and kept there only if near (branch-free), so the writes reach one slot past the count. x is the
    positions flattened (rows_flat); j is unsigned there, as in the pair loops."""
    n = 0
    for jj in range(lo, hi):
        j = np.uint64(jj)
        b = np.uint64(dim) * j
        ex = xi - x[b]
        ey = yi - x[b + ONE]
        r2 = ex * ex + ey * ey
        if dim == 3:
            ez = zi - x[b + TWO]
            r2 += ez * ez
        rc = reach_i + half_support * h[j]
        if fill:
            nbr[base + n] = jj
        n += r2 < rc * rc
    return n


def _neighbour_pass(dim):
    """neighbour_pass compiled for one dimension (a constant of its code, as in the pair loops)."""

    @njit(parallel=True, cache=True)
    def neighbour_pass(n_fluid, pos, h, keys, start, ncells, offsets, forward, half_support, skin, rows, room, ptr,
                       split, cnt, nbr, used, full, fill):
        """The neighbours of every fluid row, run by run (rows[b]:rows[b + 1], written into nbr[room[b]:room[b
        + 1]]): fluid ones j > i (own cell after i, then the forward cells), split[i], then the boundary ones;
        ptr[i] the row's first slot, cnt[i] its count, used[b] the run's. A row is written only if all its
        candidates fit in what is left of the run's room; where one does not (full[b] = 1), the run counts on
        without writing. With fill False nothing is written."""
        x = rows_flat(pos)
        for blk in prange(rows.shape[0] - 1):
            at = room[blk]
            write = fill
            full[blk] = 0
            cell = -1
            cand = 0
            for i in range(rows[blk], rows[blk + 1]):
                c = keys[i]
                if write:
                    if c != cell:  # the candidates of a row of cell c: at most its stencil's particles
                        cell = c
                        cand = start[c + 1] - start[c]
                        for o in forward:
                            cand += start[c + o + 1] - start[c + o]
                        for o in offsets:
                            cand += start[ncells + c + o + 1] - start[ncells + c + o]
                    if at + cand > room[blk + 1]:
                        write = False
                        full[blk] = 1
                a = dim * i
                xi, yi, zi = x[a], x[a + 1], x[a + dim - 1]
                reach = half_support * h[i] + skin
                n = _scan(x, h, xi, yi, zi, reach, i + 1, start[c + 1], half_support, nbr, at, write, dim)
                for o in forward:
                    cc = c + o
                    n += _scan(x, h, xi, yi, zi, reach, start[cc], start[cc + 1], half_support, nbr, at + n, write,
                               dim)
                split[i] = at + n
                for o in offsets:
                    b = ncells + c + o
                    n += _scan(x, h, xi, yi, zi, reach, start[b], start[b + 1], half_support, nbr, at + n, write, dim)
                ptr[i] = at
                cnt[i] = n
                at += n
            used[blk] = at - room[blk]

    return neighbour_pass


NEIGHBOUR_PASS = {2: _neighbour_pass(2), 3: _neighbour_pass(3)}  # each compiled on its first call


@njit(cache=True, inline="always")
def _pairs_before(i, ptr, rows, off):
    """The pairs listed in the fluid rows before row i: its first slot, less the room the runs before its
    own left unused (off[b]: run b's first slot less the pairs of the runs before it)."""
    b = min(np.searchsorted(rows, i, side="right") - 1, off.shape[0] - 1)
    return ptr[i] - off[b]


@njit(cache=True)
def tiles(start, ptr, rows, off, s0, s1, n0, n1, seg_lo, seg_hi, bins):
    """Fill seg_lo/seg_hi with the fluid row runs of every non-empty 2 x 2 tile, colour by colour, and
    bins[colour, t]:bins[colour, t + 1] with the runs of BINS consecutive groups of whole tiles of that
    colour holding about equal work (each row's listed pairs and one for the row itself). Row order within
    a tile, and so every sum, does not depend on how the bins are shared between threads."""
    nseg = 0
    nb = bins.shape[1] - 1
    for colour in range(4):
        c0, c1 = colour // 2, colour % 2
        total = 0
        for pass_ in range(2):  # weigh the colour, then cut it into bins
            bins[colour, 0] = nseg
            t = 0
            done = 0
            for b0 in range(c0, (n0 + 1) // 2, 2):
                for b1 in range(c1, (n1 + 1) // 2, 2):
                    w = 0
                    for ix in range(2 * b0, min(2 * b0 + 2, n0)):
                        lo = start[ix * s0 + 2 * b1 * s1]
                        hi = start[ix * s0 + min(2 * b1 + 2, n1) * s1]
                        if hi > lo:
                            w += _pairs_before(hi, ptr, rows, off) - _pairs_before(lo, ptr, rows, off) + hi - lo
                            if pass_ == 1:
                                seg_lo[nseg] = lo
                                seg_hi[nseg] = hi
                                nseg += 1
                    if pass_ == 0:
                        total += w
                    elif w > 0:
                        done += w
                        while t < nb - 1 and done * nb >= (t + 1) * total:
                            t += 1
                            bins[colour, t] = nseg
            if pass_ == 1:
                for k in range(t + 1, nb + 1):
                    bins[colour, k] = nseg
    return nseg


class NeighbourList:
    """Keeps particles sorted by cell and their neighbour list fresh (rebuilt only when needed).

    The sort's keys and perm, and start unless wide_start, are int32 where the cell and particle indices
    fit; what the pair loops read (ptr, split, seg_lo, seg_hi), and start where mDBC reads it (wide_start),
    stays int64: those loops are compiled with fastmath, whose code, and so the rounding of the sums, may
    depend on the index types."""

    def __init__(self, grid, support, skin, n, wide_start=True, zbins=1):
        self.grid = grid
        self.zbins = zbins
        self.support = float(support)  # the kernel's support radius in units of h
        self.skin = float(skin)
        idx = np.int32 if max(n, 2 * grid.ncells + 2) < 2 ** 31 - 1 else np.int64
        self.keys = np.empty(n, dtype=idx)
        self.start = np.empty(2 * grid.ncells + 2, dtype=np.int64 if wide_start else idx)
        self.perm = np.empty(n, dtype=idx)
        # with zbins > 1 each cell's particles are sorted by their slice of it along the last axis too, and
        # zstart[(cell) * zbins + k] is the first of slice k: lets a scan skip the slices out of its reach
        bins = (2 * grid.ncells + 1) * zbins + 1
        self.zkeys = np.empty(n, dtype=np.int32 if bins < 2 ** 31 - 1 else np.int64) if zbins > 1 else None
        self.zstart = np.empty(bins, dtype=np.int64) if zbins > 1 else None
        self.ptr = np.zeros(n + 1, dtype=np.int64)  # row i: slots ptr[i] ... ptr[i] + cnt[i] - 1 of nbr
        self.split = np.zeros(n, dtype=np.int64)
        self.cnt = np.zeros(n, dtype=np.int32)
        self.cuts = None  # run b holds the rows of cells cuts[b] ... cuts[b + 1] - 1
        self.room = np.zeros(FILL_BLOCKS + 1, dtype=np.int64)  # run b writes nbr[room[b]:room[b + 1]]
        self.used = np.zeros(FILL_BLOCKS, dtype=np.int64)  # each run's count at the last build
        self.full = np.zeros(FILL_BLOCKS, dtype=np.uint8)  # 1 where a run's room was too small
        self.forward = grid.offsets[grid.offsets > 0]
        size = int(grid.shape[0]) * ((int(grid.shape[1]) + 1) // 2)  # runs: one per x slab and tile row at most
        self.seg_lo = np.zeros(size, dtype=np.int64)
        self.seg_hi = np.zeros(size, dtype=np.int64)
        self.bins = np.zeros((4, BINS + 1), dtype=np.int64)
        self.nbr = np.empty(0, dtype=np.int32)
        self.pos_built = None
        self.builds = 0

    def _permute(self, arrays, scratch):
        """Reorder each array's rows by perm in place, through the scratch buffer (as many bytes as the
        largest array)."""
        flat = scratch.reshape(-1).view(np.uint8)
        for a in arrays:
            buf = flat[:a.nbytes].view(a.dtype).reshape(a.shape)
            np.take(a, self.perm, axis=0, out=buf, mode="clip")  # mode="clip": unbuffered
            a[...] = buf

    def sort(self, parts, extra=()):
        """Reorder particles (and the per-row arrays in extra) by (block, cell); returns (n_fluid, n_boundary).
        The positions at the last build (pos_built) serve as the reorder's scratch: build refreshes them."""
        g = self.grid
        fine = self.keys if self.zkeys is None else self.zkeys
        cell_keys(parts.pos, parts.kind, g.origin, 1.0 / g.cell, g.shape, g.strides, g.ncells, self.zbins, self.keys,
                  fine)
        if self.zbins > 1:
            counting_sort(self.zkeys, self.zstart, self.perm)
            self.start[:] = self.zstart[::self.zbins]
        else:
            counting_sort(self.keys, self.start, self.perm)
        if self.pos_built is None:
            self.pos_built = np.empty_like(parts.pos)
        arrays = [getattr(parts, f) for f in parts.FIELDS] + list(extra) + [self.keys]
        if max(a.nbytes for a in arrays) > self.pos_built.nbytes:
            raise ValueError("a per-row array is larger than the positions")
        self._permute(arrays, self.pos_built)
        n_fluid = int(self.start[g.ncells])
        n_active = int(self.start[2 * g.ncells])
        return n_fluid, n_active - n_fluid

    def build(self, parts, n_fluid, n_active):
        """Sorted particles in; half neighbour list (ptr, split, cnt, nbr) out. Returns the number of pairs
        listed. A list that outgrows nbr gets a new one 5 % larger, the old one released first."""
        g = self.grid
        neighbour_pass = NEIGHBOUR_PASS[parts.pos.shape[1]]
        fresh = self.cuts is None
        if fresh:
            self._cut(n_fluid)
        args = (n_fluid, parts.pos, parts.h, self.keys, self.start, g.ncells, g.offsets, self.forward,
                0.5 * self.support, self.skin)
        if fresh:  # the first build: count each row, then lay the runs out
            neighbour_pass(*args, self.start[self.cuts], self.room, self.ptr, self.split, self.cnt, self.nbr,
                           self.used, self.full, False)
            self._tally(n_fluid)
        # a row's candidates: at most its cells' particles, 1 + forward cells of fluid, 3^dim cells of boundary
        spare = (1 + len(self.forward) + len(g.offsets)) * int(np.diff(self.start[:2 * g.ncells + 1]).max())
        for _ in range(2):
            self._lay_out(spare)
            neighbour_pass(*args, self.start[self.cuts], self.room, self.ptr, self.split, self.cnt, self.nbr,
                           self.used, self.full, True)
            if not self.full.any():
                break
            self._cut(n_fluid)  # re-cut into runs of equal length; their counts from this pass's rows
            self._tally(n_fluid)
        else:  # rooms laid out from this very scan's counts always hold them
            raise RuntimeError("neighbour list: a run outgrew room laid out from its own count")
        self.ptr[n_fluid:] = self.room[-1]
        self.cnt[n_fluid:] = 0
        off = self.room - np.concatenate(([0], np.cumsum(self.used)))  # run b's first slot less the pairs before it
        tiles(self.start, self.ptr, self.start[self.cuts], off, g.strides[0], g.strides[1], g.shape[0], g.shape[1],
              self.seg_lo, self.seg_hi, self.bins)
        np.copyto(self.pos_built, parts.pos)
        self.builds += 1
        return int(self.used.sum())

    def _cut(self, n_fluid):
        """Cut the fluid rows into FILL_BLOCKS runs of about equal length, each of whole cells: a run keeps its
        cells from build to build (until it outgrows its room), so its count moves only by the particles that
        enter or leave them."""
        share = np.minimum((n_fluid * np.arange(1, FILL_BLOCKS)) // FILL_BLOCKS, max(n_fluid - 1, 0))
        self.cuts = np.concatenate(([0], self.keys[share] if n_fluid else np.zeros(FILL_BLOCKS - 1, np.int64),
                                    [self.grid.ncells])).astype(np.int64)

    def _tally(self, n_fluid):
        """Each run's count from the rows' counts (no array of a particle's size on the way: the peak
        memory counts it)."""
        rows = self.start[self.cuts]
        some = rows[1:] > rows[:-1]  # an empty run's count is 0; reduceat would give it its next row's
        self.used[:] = 0
        if some.any():
            self.used[some] = np.add.reduceat(self.cnt[:n_fluid], rows[:-1][some], dtype=np.int64)

    def _lay_out(self, spare):
        """Each run's room in nbr: its last count, 1/SLACK of it more, and `spare` slots (one row's candidates)."""
        self.room[0] = 0
        np.cumsum(self.used + self.used // SLACK + spare, out=self.room[1:])
        size = int(self.room[-1])
        if size > self.nbr.shape[0]:
            self.nbr = None  # not held alongside the new one
            self.nbr = np.empty(int(size * 1.05) + 16, dtype=np.int32)  # 5% for the list to grow into
