"""Where the shift and the summation density put the first two rows of fluid sliding over a wall.

    python experiments/shift-wall-images/resting_rows.py [R]

A half-plane model in units of dx, with the solver's kernel at h = 1.3 dx: four rows of dummies at
y = -0.5, -1.5, ... on the lattice, fluid rows at y = j + 0.5 slid by s along the wall. For each s
it solves for the wall-normal displacements (d0, d1) of the first two fluid rows at which (a) the
shift's count gradient sum_b [1 + R (W_ab/W(dx))^n] grad W_ab has no normal component on either
row, and (b) the kernel sum, which the own-mass summation density reads, equals the bulk's.
R defaults to the shipped tensile constant, sph_core.shifting.R.
"""
import sys
import warnings

import numpy as np
from scipy.optimize import fsolve

from sph_core.kernel import SUPPORT, dw_over_r, lattice_volume, w
from sph_core.shifting import N_EXP
from sph_core.shifting import R as R_SHIPPED

H = 1.3                     # numerics.h_over_dx of the cavity scenes
R = float(sys.argv[1]) if len(sys.argv) > 1 else R_SHIPPED
W_DX = w(1.0, H)
COLUMNS = np.arange(-8, 9)


def points(s, d):
    dummies = [(i, -0.5 - j) for j in range(4) for i in COLUMNS]
    fluid = [(i + s, j + 0.5 + (d[j] if j < 2 else 0.0)) for j in range(8) for i in COLUMNS]
    return np.array(dummies + fluid)


def row_values(s, d):
    """(kernel sum, normal count gradient) at the particle of rows 0 and 1 in column 0."""
    p = points(s, d)
    out = []
    for j in range(2):
        a = np.array([s, j + 0.5 + d[j]])
        r = p - a
        r2 = (r * r).sum(1)
        near = (r2 > 1e-20) & (r2 < (SUPPORT * H) ** 2)
        wab = np.array([w(x, H) for x in r2[near]])
        dwr = np.array([dw_over_r(x, H) for x in r2[near]])
        weight = 1.0 + R * (wab / W_DX) ** N_EXP
        out.append((w(0.0, H) + wab.sum(), (weight * (-r[near, 1]) * dwr).sum()))
    return out


# fsolve warns when it cannot improve on a root already at round-off (the residuals are printed)
warnings.filterwarnings("ignore", "The iteration is not making good progress")
bulk = 1.0 / lattice_volume(1.0, H)      # the kernel sum of every particle of the full lattice
print(f"R = {R}: displacement of rows 0 / 1 off their lattice rows (dx; negative: towards the wall)")
print(" s      shift at rest       density at rest    largest residual (count gradient, kernel sum)")
for s in np.linspace(0.0, 0.5, 6):
    shift = fsolve(lambda d: [v[1] for v in row_values(s, d)], [1e-3, 1e-3])
    dens = fsolve(lambda d: [v[0] - bulk for v in row_values(s, d)], [1e-3, 1e-3])
    res = (max(abs(v[1]) for v in row_values(s, shift)), max(abs(v[0] - bulk) for v in row_values(s, dens)))
    print(f"{s:4.2f}  {shift[0]:+.4f} {shift[1]:+.4f}     {dens[0]:+.4f} {dens[1]:+.4f}     {res[0]:.1e} {res[1]:.1e}")
