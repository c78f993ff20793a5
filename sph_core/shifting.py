"""Particle shifting: keeps the particle distribution regular in straining flows (numerics).

Lagrangian particles in a straining flow (the hyperbolic points of the
Taylor-Green vortex) line up and the kernel sums lose accuracy. A Fickian
shift moves each particle down the gradient of particle concentration
(Lind et al. 2012, J. Comput. Phys. 231, 1499; in the form of Sun et al. 2017,
delta+-SPH, Comput. Phys. Commun. 215, 110, eq. 15):

    dr_a = -4 h U dt sum_b [1 + R (W_ab / W(dx))^n] V_b grad_a W_ab,    R = 0.2, n = 4,

with U = fluid.U_ref, capped at |dr_a| <= 0.1 h, and every transported field
phi (u, v, T) corrected to the new position to first order,
phi_a += dr_a . grad phi_a, grad phi_a = sum_b V_b (phi_b - phi_a) grad_a W_ab;
with continuity density rho is such a field too (Sun et al. 2017, sec. 2.3),
while summation density is recomputed from the new positions.
R and n are Monaghan's (2000) tensile-correction constants that Sun et al. use;
the factor 4 h U dt is Sun et al.'s CFL Ma (2h)^2 written out.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

R = 0.2
N_EXP = 4
CAP = 0.1


@njit(inline="always", cache=True)
def shift_weight(w_ab, inv_w_dx):
    """1 + R (W_ab / W(dx))^n."""
    q = w_ab * inv_w_dx
    q2 = q * q
    return 1.0 + R * q2 * q2


@njit(parallel=True, cache=True)
def apply_shift(scale, h, x, y, u, v, T, rho, gc, gu, gv, gT, grho):
    """Move particles by dr = -scale * gc and correct u, v (and T, and a continuity rho) to first order."""
    cap = CAP * h
    for a in prange(x.size):
        dx = -scale * gc[a, 0]
        dy = -scale * gc[a, 1]
        d = np.sqrt(dx * dx + dy * dy)
        if d > cap:
            dx *= cap / d
            dy *= cap / d
        x[a] += dx
        y[a] += dy
        u[a] += dx * gu[a, 0] + dy * gu[a, 1]
        v[a] += dx * gv[a, 0] + dy * gv[a, 1]
        if T is not None:
            T[a] += dx * gT[a, 0] + dy * gT[a, 1]
        if rho is not None:
            rho[a] += dx * grho[a, 0] + dy * grho[a, 1]
