"""Cell-list neighbour search with a counting sort (numerics only, no physics).

The box (with its wall layers) is covered by square-ish cells of side >= 2h, so
all neighbours of a particle lie in its own and the eight adjacent cells.
Particles are reordered by cell index with a stable counting sort (Green 2010,
"Particle simulation using CUDA"; Ihmsen et al. 2014, "SPH fluids in computer
graphics", sec. 5), which makes each cell a contiguous slice
``cell_start[c]:cell_start[c+1]`` and keeps neighbours close in memory. On a
periodic axis the cell index wraps and the neighbour's position is shifted by
one box length (minimum image); this needs at least three cells on that axis.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange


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


def sort_by_cell(x, y, grid: CellGrid):
    """Permutation putting points in cell order, and ``cell_start`` (length ncell + 1)."""
    cells = cell_index(x, y, grid.params)
    return counting_sort(cells, grid.nx * grid.ny)


@njit(inline="always", cache=True)
def neighbour_cell(ix, iy, dx, dy, grid):
    """Cell (number) at offset (dx, dy) from (ix, iy), with the periodic shift of its points.

    Returns ``(c, sx, sy)`` with ``c = -1`` outside a bounded axis; a neighbour's
    position is ``x_b + sx, y_b + sy``.
    """
    x0, y0, cx, cy, nx, ny, px, py = grid
    jx = ix + dx
    jy = iy + dy
    sx = 0.0
    sy = 0.0
    if jx < 0:
        if px == 0.0:
            return -1, 0.0, 0.0
        jx += nx
        sx = -px
    elif jx >= nx:
        if px == 0.0:
            return -1, 0.0, 0.0
        jx -= nx
        sx = px
    if jy < 0:
        if py == 0.0:
            return -1, 0.0, 0.0
        jy += ny
        sy = -py
    elif jy >= ny:
        if py == 0.0:
            return -1, 0.0, 0.0
        jy -= ny
        sy = py
    return jy * nx + jx, sx, sy


@njit(inline="always", cache=True)
def home_cell(x, y, grid):
    """(ix, iy) of the cell holding the point (x, y)."""
    x0, y0, cx, cy, nx, ny, px, py = grid
    ix = min(max(int((x - x0) / cx), 0), nx - 1)
    iy = min(max(int((y - y0) / cy), 0), ny - 1)
    return ix, iy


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
