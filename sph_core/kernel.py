"""Smoothing kernel: the 2-D Wendland C2 function (the "quintic" of Szewc et al. 2011).

    W(r, h) = 7 / (4 pi h^2) (1 - q/2)^4 (2 q + 1),   q = r / h <= 2,

support 2h (Wendland 1995; Dehnen & Aly 2012, table 1 with the support radius
H = 2h). Its radial derivative is

    dW/dr = -35 / (4 pi h^3) q (1 - q/2)^3,

so ``dW/dr / r = -35 / (4 pi h^4) (1 - q/2)^3`` needs no division by r, which
the pair terms use (``grad_a W_ab = r_ab (dW/dr)/r``). The smoothing length is
``h = h_over_dx * dx`` (default 1.3, Szewc et al. 2011).
"""
from __future__ import annotations

import math

import numpy as np

from numba import njit

SUPPORT = 2.0
"""Kernel support radius in units of h."""


@njit(inline="always", cache=True)
def w_and_dw_over_r(r2, h):
    """(W, (dW/dr)/r) from one square root (zero outside r = 2h)."""
    q = math.sqrt(r2) / h
    if q >= 2.0:
        return 0.0, 0.0
    s = 1.0 - 0.5 * q
    s3 = s * s * s
    h2 = h * h
    return 7.0 / (4.0 * math.pi * h2) * s3 * s * (2.0 * q + 1.0), -35.0 / (4.0 * math.pi * h2 * h2) * s3


@njit(inline="always", cache=True)
def w(r2, h):
    """W(r, h) from the squared distance r2 (zero outside r = 2h)."""
    return w_and_dw_over_r(r2, h)[0]


@njit(inline="always", cache=True)
def dw_over_r(r2, h):
    """(dW/dr) / r from the squared distance r2 (<= 0; zero outside r = 2h); inlined, the unused W is not computed."""
    return w_and_dw_over_r(r2, h)[1]


def lattice_volume(dx: float, h: float) -> float:
    """V_lat = 1 / sum_b W(r_ab, h) over a square lattice of spacing dx (every lattice particle's kernel sum)."""
    m = math.ceil(SUPPORT * h / dx)
    i, j = np.meshgrid(np.arange(-m, m + 1), np.arange(-m, m + 1))
    r2 = ((i * i + j * j) * (dx * dx)).ravel()
    return 1.0 / math.fsum(w(float(r), h) for r in r2)


def _kernel_sum_term():
    from .assembly import Term
    return Term("kernel sum", "density", "sigma_a = sum_b W_ab (self included)", acc={"s": "w(0.0, ha)"},
                pair={"fluid": "s += wab", "walls": "s += wab"}, wab=True)


KERNEL_SUM = _kernel_sum_term()
"""sigma_a = sum_b W_ab over fluid and walls, self included: the number density that
summation density and the Laplacian factors share (declared once, so a pass holds it once)."""
