"""Cell-list neighbour search with a counting sort (numerics only, no physics).

The box (with its wall layers) is covered by square-ish cells of side >= 2h, so
all neighbours of a particle lie in its own and the eight adjacent cells.
Particles are reordered by cell index with a stable counting sort (Green 2010,
"Particle simulation using CUDA"; Ihmsen et al. 2014, "SPH fluids in computer
graphics", sec. 5), which makes each cell a contiguous slice
``cell_start[c]:cell_start[c+1]`` and keeps neighbours close in memory. On a
periodic axis the cell index wraps and the neighbour's position is shifted by
one box length (minimum image); this needs at least three cells on that axis.

Each force evaluation first turns the cell lists into per-particle neighbour
lists (:class:`NeighbourLists`, the "linked-cell + Verlet list" combination of
Allen & Tildesley 2017, sec. 5.3, with zero skin): one scan of the 3 x 3 cells
with a branch-free compaction of the points closer than 2h. The pair passes then
visit only true neighbours (about a third of the scanned points), without a
data-dependent branch, and recover a pair's periodic image by the minimum-image
convention (:func:`minimum_image`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .fastmath import FASTMATH_LISTS


@dataclass(frozen=True)
class CellGrid:
    """Cells covering ``[x0, x0 + nx*cx] x [y0, y0 + ny*cy]``.

    ``period_x``/``period_y`` are the box lengths of periodic axes, 0.0 when an
    axis is bounded by walls.
    """

    x0: float
    y0: float
    cx: float
    cy: float
    nx: int
    ny: int
    period_x: float
    period_y: float

    @classmethod
    def covering(cls, lo, hi, radius, periodic):
        """The grid of cells no smaller than ``radius`` over the box ``lo``..``hi``."""
        n, c = [], []
        for axis in range(2):
            length = hi[axis] - lo[axis]
            k = max(int(np.floor(length / radius)), 1)
            if periodic[axis] and k < 3:
                raise ValueError(
                    "periodic axis shorter than three kernel supports: raise resolution or lower numerics.h_over_dx"
                )
            n.append(k)
            c.append(length / k)
        return cls(float(lo[0]), float(lo[1]), c[0], c[1], n[0], n[1],
                   float(hi[0] - lo[0]) if periodic[0] else 0.0,
                   float(hi[1] - lo[1]) if periodic[1] else 0.0)

    @property
    def params(self):
        """The grid as a flat tuple for the compiled loops."""
        return (self.x0, self.y0, self.cx, self.cy, self.nx, self.ny, self.period_x, self.period_y)


@njit(cache=True)
def cell_index(x, y, grid):
    """Cell number of every point (clamped into the grid)."""
    x0, y0, cx, cy, nx, ny, px, py = grid
    n = x.size
    out = np.empty(n, dtype=np.int64)
    for i in range(n):
        ix = int((x[i] - x0) / cx)
        iy = int((y[i] - y0) / cy)
        ix = min(max(ix, 0), nx - 1)
        iy = min(max(iy, 0), ny - 1)
        out[i] = iy * nx + ix
    return out


@njit(cache=True)
def counting_sort(cells, ncell):
    """Stable permutation that sorts ``cells`` and the start offset of every cell."""
    count = np.zeros(ncell + 1, dtype=np.int64)
    for c in cells:
        count[c + 1] += 1
    for c in range(ncell):
        count[c + 1] += count[c]
    start = count.copy()
    order = np.empty(cells.size, dtype=np.int64)
    fill = count[:-1].copy()
    for i in range(cells.size):
        c = cells[i]
        order[fill[c]] = i
        fill[c] += 1
    return order, start


@njit(cache=True)
def order_within_cells(order, start, key):
    """Sort each cell's slice of ``order`` by ``key`` (insertion sort: the slices are
    short and, from one step to the next, nearly sorted already)."""
    for c in range(start.size - 1):
        lo = start[c]
        for i in range(lo + 1, start[c + 1]):
            o = order[i]
            k = key[o]
            j = i - 1
            while j >= lo and key[order[j]] > k:
                order[j + 1] = order[j]
                j -= 1
            order[j + 1] = o


def sort_by_cell(x, y, grid: CellGrid, key=None):
    """Permutation putting points in cell order, and ``cell_start`` (length ncell + 1).

    With ``key`` (the particle ids) the points of a cell are in key order, so
    the order, and with it every pair sum, depends only on the positions and
    not on the order the points came in: a run resumed from a checkpoint (saved
    in id order) continues bit for bit.
    """
    cells = cell_index(x, y, grid.params)
    order, start = counting_sort(cells, grid.nx * grid.ny)
    if key is not None:
        order_within_cells(order, start, key)
    return order, start


@njit(inline="always", cache=True)
def neighbour_cell(ix, iy, dx, dy, grid):
    """Cell (number) at offset (dx, dy) from (ix, iy), with the periodic shift of its points.

    Returns ``(c, sx, sy)`` with ``c = -1`` outside a bounded axis; a neighbour's
    position is ``x_b + sx, y_b + sy``.
    """
    x0, y0, cx, cy, nx, ny, px, py = grid
    jx, sx = _wrap_axis(ix + dx, nx, px)
    jy, sy = _wrap_axis(iy + dy, ny, py)
    if jx < 0 or jy < 0:
        return -1, 0.0, 0.0
    return jy * nx + jx, sx, sy


@njit(inline="always", cache=True)
def _wrap_axis(j, n, period):
    """Cell index j on an axis of n cells wrapped into range, and the shift of its points
    (-1 when j lies outside a bounded axis, ``period == 0``)."""
    if j < 0:
        if period == 0.0:
            return -1, 0.0
        return j + n, -period
    if j >= n:
        if period == 0.0:
            return -1, 0.0
        return j - n, period
    return j, 0.0


@njit(inline="always", cache=True)
def minimum_image(r, period, inv_period):
    """The separation r on an axis of length ``period`` mapped into [-period/2, period/2]
    (``inv_period = 0`` on a bounded axis leaves r unchanged)."""
    return r - period * np.rint(r * inv_period)


@njit(inline="always", cache=True)
def listed_pair(a, k, nbr, xa, ya, x, y, grid, ipx, ipy):
    """(b, r_ab x, r_ab y, r_ab^2) of the k-th listed neighbour b of point a at (xa, ya)."""
    b = nbr[a, k]
    rx = minimum_image(xa - x[b], grid[6], ipx)
    ry = minimum_image(ya - y[b], grid[7], ipy)
    return b, rx, ry, rx * rx + ry * ry


def inverse_periods(grid: "CellGrid") -> tuple[float, float]:
    """(1/period_x, 1/period_y), 0.0 on a bounded axis, for :func:`minimum_image`."""
    return (1.0 / grid.period_x if grid.period_x > 0.0 else 0.0,
            1.0 / grid.period_y if grid.period_y > 0.0 else 0.0)


@njit(parallel=True, cache=True, fastmath=FASTMATH_LISTS)
def _fill_lists(grid, radius2, x, y, start, src_x, src_y, src_start, self_set, h, src_h, out):
    """Indices of the source points closer than sqrt(radius2) to every point of (x, y),
    or, with per-particle smoothing lengths ``h``, ``src_h``, closer than the pair
    support h_a + h_b = 2 h_ab; ``out = (nbr, cnt)``.

    Both sets are sorted by cell (``start``, ``src_start``). Each row of cells is
    one parallel task; for each cell the sources of its 3 x 3 block are copied,
    periodic shift applied, into a contiguous buffer that all the cell's points
    then scan, compacting the neighbours without a branch (the slot advances
    only for a neighbour). Writes rows ``nbr[a]`` and ``cnt[a]`` of the cell's
    own points only. ``self_set``: the sources are the points themselves, and a
    point is not its own neighbour. A count above the row length means that row
    overflowed (the caller grows the rows and rebuilds).
    """
    nbr, cnt = out
    nx = grid[4]
    ny = grid[5]
    width = nbr.shape[1]
    most = 0
    for c in range(nx * ny):
        most = max(most, src_start[c + 1] - src_start[c])
    size = 9 * most
    for iy in prange(ny):
        bx = np.empty(size)
        by = np.empty(size)
        bi = np.empty(size, dtype=np.int32)
        bh = np.empty(size if h is not None else 0)
        found = np.empty(size, dtype=np.int32)
        for ix in range(nx):
            home = iy * nx + ix
            if start[home] == start[home + 1]:
                continue
            m = 0
            for dj in range(-1, 2):
                for di in range(-1, 2):
                    c, sx, sy = neighbour_cell(ix, iy, di, dj, grid)
                    if c < 0:
                        continue
                    for b in range(src_start[c], src_start[c + 1]):
                        bx[m] = src_x[b] + sx
                        by[m] = src_y[b] + sy
                        bi[m] = b
                        if h is not None:
                            bh[m] = src_h[b]
                        m += 1
            for a in range(start[home], start[home + 1]):
                xa = x[a]
                ya = y[a]
                me = a if self_set else -1
                k = 0
                if h is None:
                    for j in range(m):
                        rx = xa - bx[j]
                        ry = ya - by[j]
                        found[k] = bi[j]
                        k += (rx * rx + ry * ry < radius2) & (bi[j] != me)
                else:
                    ha = h[a]
                    for j in range(m):
                        rx = xa - bx[j]
                        ry = ya - by[j]
                        reach = ha + bh[j]
                        found[k] = bi[j]
                        k += (rx * rx + ry * ry < reach * reach) & (bi[j] != me)
                cnt[a] = k
                for j in range(min(k, width)):
                    nbr[a, j] = found[j]


class NeighbourLists:
    """Per-particle lists of the source points within a radius, rebuilt from cell lists.

    ``nbr[a, :cnt[a]]`` are the neighbours of point a, in cell-scan order (so
    pair sums keep a fixed, thread-independent order). Rows start at
    ``capacity`` entries and grow by half as much again whenever one overflows.
    """

    def __init__(self, n: int, capacity: int):
        self.nbr = np.empty((n, max(int(capacity), 1)), dtype=np.int32)
        self.cnt = np.zeros(n, dtype=np.int32)

    def build(self, grid: "CellGrid", radius: float, targets, sources, self_set: bool) -> None:
        """Rebuild the lists of the cell-sorted points against the cell-sorted sources.

        ``targets`` and ``sources`` are ``(x, y, cell_start, h)``, ``h`` the
        per-particle smoothing lengths or None (then every pair reaches ``radius``).
        """
        x, y, start, h = targets
        src_x, src_y, src_start, src_h = sources
        if self.cnt.size != x.size:
            self.__init__(x.size, self.nbr.shape[1])
        while True:
            _fill_lists(grid.params, radius * radius, x, y, start, src_x, src_y, src_start, self_set,
                        h, src_h, (self.nbr, self.cnt))
            most = int(self.cnt.max()) if self.cnt.size else 0
            if most <= self.nbr.shape[1]:
                return
            self.nbr = np.empty((x.size, most + most // 2), dtype=np.int32)


@njit(parallel=True, cache=True)
def wrap_into_box(x, y, period_x, period_y):
    """Map positions on periodic axes (period > 0) back into [0, period)."""
    for i in prange(x.size):
        if period_x > 0.0:
            x[i] -= period_x * np.floor(x[i] / period_x)
            if x[i] >= period_x:
                x[i] -= period_x
        if period_y > 0.0:
            y[i] -= period_y * np.floor(y[i] / period_y)
            if y[i] >= period_y:
                y[i] -= period_y
