"""A field probe: the linear moving-least-squares fit of fluid fields at given points (numerics).

At a point x_p with fluid neighbours f (r_f = x_f - x_p, weights W_f = W(|r_f|, h_f)),
the fit phi(x) ~ a + b . (x - x_p) minimises sum_f W_f (phi_f - a - b . r_f)^2; the
probed value is a (Marrone et al. 2011, CMAME 200, 1526, sec. 4; Liu & Liu 2003,
ch. 3). It reproduces linear fields exactly on any arrangement, so it serves
the wall condition (the fluid value at each dummy's mirror point,
:mod:`.effects.walls`) and the sampling of profiles along lines alike. Points
with no fluid neighbour take the given fallback; a near-singular moment matrix
falls back to the Shepard average (:func:`.effects.walls.mls_linear`).

The points need neighbour lists to the fluid (:class:`.neighbours.NeighbourLists`
built with the points as targets); their order, and with it every sum, is the
cell-scan order, fixed and thread-independent.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from .fastmath import FASTMATH
from .effects.walls import mls_linear
from .kernel import w


@njit(inline="always", cache=True, fastmath=FASTMATH)
def _offset(xi, yi, xf, yf, hf, grid, ipx, ipy):
    """r_f = x_f - x_p to the nearest periodic image of the source (``grid[6:8]`` the periods, ``ipx``,
    ``ipy`` their inverses, 0 on a closed axis) and the kernel weight W(|r_f|, h_f).

    The image is taken as x_f + L rint((x_p - x_f) / L) - x_p, not as -``neighbours.minimum_image``
    of x_p - x_f: the same number in exact arithmetic, but not the same operations, so it may round
    differently, and the wall condition's fits (every SPH record) were computed with this form."""
    rx = (xf + grid[6] * np.rint((xi - xf) * ipx)) - xi
    ry = (yf + grid[7] * np.rint((yi - yf) * ipy)) - yi
    return rx, ry, w(rx * rx + ry * ry, hf)


@njit(parallel=True, cache=True, fastmath=FASTMATH)
def mls_fit(px, py, nbr, cnt, x, y, hs, fields, fallback, geom, out):
    """out[k, i] = linear MLS value of ``fields[k]`` at point i (``fallback[k, i]`` with no neighbour).

    ``geom = (grid, ipx, ipy, h)``; ``hs``: the sources' own smoothing lengths
    (weights W(r, h_f)), or None for the uniform h.
    """
    grid, ipx, ipy, h = geom
    nf = fields.shape[0]
    for i in prange(px.size):
        xi = px[i]
        yi = py[i]
        m0 = 0.0
        mx = 0.0
        my = 0.0
        mxx = 0.0
        mxy = 0.0
        myy = 0.0
        f0 = np.zeros(nf)
        fx = np.zeros(nf)
        fy = np.zeros(nf)
        for j in range(cnt[i]):
            f = nbr[i, j]
            rx, ry, wf = _offset(xi, yi, x[f], y[f], h if hs is None else hs[f], grid, ipx, ipy)
            m0 += wf
            mx += wf * rx
            my += wf * ry
            mxx += wf * rx * rx
            mxy += wf * rx * ry
            myy += wf * ry * ry
            for k in range(nf):
                f0[k] += wf * fields[k, f]
                fx[k] += wf * fields[k, f] * rx
                fy[k] += wf * fields[k, f] * ry
        for k in range(nf):
            out[k, i] = mls_linear(m0, mx, my, mxx, mxy, myy, f0[k], fx[k], fy[k], fallback[k, i])


PIVOT_MIN = 1e-4
"""The quadratic fit is taken only where every pivot of its moment matrix is at least this fraction of
the largest diagonal entry. On the lattice at h = 1.3 dx the smallest pivot ratio is 3e-2 in the
interior, 2e-3 at the first fluid row (the mirror points of the first dummy layer) and 3e-4 at dx/4
from a wall, but 2.5e-6 at a point on the wall itself, where the third row of fluid sits at q = 1.92
with a weight 1e-6 of the first's and the curvature across the wall rests on two rows: there the fit
extrapolated the time-averaged u(y) of the Ra 1e5 cavity at 50 per side to 23 kappa/L at the wall
(its neighbour 0.01 inside read -6.1). Below the bound the linear fit is taken."""


@njit(inline="always", cache=True)
def _eliminate(a, b):
    """Solve a z = b in place (a: 6x6, b: 6 x nf, one column per field) by Gaussian elimination with
    partial pivoting; False when a pivot falls below ``PIVOT_MIN`` of the largest diagonal entry."""
    n, nf = 6, b.shape[1]
    big = 0.0
    for i in range(n):
        big = max(big, abs(a[i, i]))
    if big == 0.0:
        return False
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(a[r, c]) > abs(a[p, c]):
                p = r
        if abs(a[p, c]) < PIVOT_MIN * big:
            return False
        if p != c:
            for k in range(n):
                a[c, k], a[p, k] = a[p, k], a[c, k]
            for k in range(nf):
                b[c, k], b[p, k] = b[p, k], b[c, k]
        for r in range(c + 1, n):
            f = a[r, c] / a[c, c]
            for k in range(c, n):
                a[r, k] -= f * a[c, k]
            for k in range(nf):
                b[r, k] -= f * b[c, k]
    for c in range(n - 1, -1, -1):
        for k in range(nf):
            s = b[c, k]
            for j in range(c + 1, n):
                s -= a[c, j] * b[j, k]
            b[c, k] = s / a[c, c]
    return True


CHUNK = 64
"""Points per work chunk of :func:`mls_quadratic` (its scratch arrays are allocated once per chunk)."""


@njit(parallel=True, cache=True, fastmath=FASTMATH)
def mls_quadratic(px, py, normal, lists, x, y, hs, fields, fallback, geom, out):
    """The weighted quadratic least-squares fit a + b . r + r^T C r / 2 of fluid fields about each
    point (basis 1, X, Y, X^2/2, XY, Y^2/2 in r/h): ``out[0, k, i]`` = a, exact for quadratic fields
    where the linear fit of :func:`mls_fit` is off by O(h^2 f''), and ``out[1, k, i]`` = n . C . n,
    the second derivative along the unit vector ``normal[i]`` (0 where that is 0).

    Where the 6x6 moment matrix is near singular (few neighbours, or all on one line) the point
    takes the linear fit (:func:`.effects.walls.mls_linear`) and curvature 0. ``lists = (nbr, cnt)``,
    the points' neighbour lists to the fluid; ``geom = (grid, ipx, ipy, h)`` and ``hs`` as for
    :func:`mls_fit`. The wall condition reads it at the dummies' mirror points and the probe at its
    sampling points (``numerics.wall_image = "quadratic"``, :mod:`.effects.walls`).
    """
    grid, ipx, ipy, h = geom
    nbr, cnt = lists
    nf = fields.shape[0]
    inv_h = 1.0 / h
    n = px.size
    for chunk in prange((n + CHUNK - 1) // CHUNK):
        m = np.empty((6, 6))
        rhs = np.empty((6, nf))
        first = np.empty((3, nf))
        q = np.empty(6)
        for i in range(chunk * CHUNK, min(n, (chunk + 1) * CHUNK)):
            xi = px[i]
            yi = py[i]
            m[:, :] = 0.0
            rhs[:, :] = 0.0
            for j in range(cnt[i]):
                f = nbr[i, j]
                rx, ry, wf = _offset(xi, yi, x[f], y[f], h if hs is None else hs[f], grid, ipx, ipy)
                X = rx * inv_h
                Y = ry * inv_h
                q[0] = 1.0
                q[1] = X
                q[2] = Y
                q[3] = 0.5 * X * X
                q[4] = X * Y
                q[5] = 0.5 * Y * Y
                for r in range(6):
                    for c in range(r, 6):
                        m[r, c] += wf * q[r] * q[c]
                    for k in range(nf):
                        rhs[r, k] += wf * q[r] * fields[k, f]
            for r in range(6):
                for c in range(r):
                    m[r, c] = m[c, r]
            m00, m01, m02, m11, m12, m22 = m[0, 0], m[0, 1], m[0, 2], m[1, 1], m[1, 2], m[2, 2]
            first[:, :] = rhs[:3, :]
            nx, ny = normal[i, 0], normal[i, 1]
            if _eliminate(m, rhs):
                for k in range(nf):
                    out[0, k, i] = rhs[0, k]
                    out[1, k, i] = (rhs[3, k] * nx * nx + 2.0 * rhs[4, k] * nx * ny + rhs[5, k] * ny * ny) * inv_h * inv_h
            else:
                for k in range(nf):
                    out[0, k, i] = mls_linear(m00, m01, m02, m11, m12, m22, first[0, k], first[1, k], first[2, k],
                                              fallback[k, i])
                    out[1, k, i] = 0.0
