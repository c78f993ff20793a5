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
            rx = (x[f] + grid[6] * np.rint((xi - x[f]) * ipx)) - xi
            ry = (y[f] + grid[7] * np.rint((yi - y[f]) * ipy)) - yi
            hf = h if hs is None else hs[f]
            wf = w(rx * rx + ry * ry, hf)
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
