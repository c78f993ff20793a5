"""Pressure: the linear equation of state and the pressure-gradient pair term.

Equation of state (weakly compressible, with a background pressure p_b;
Morris et al. 1997, Adami et al. 2013):

    p = c0^2 (rho - rho0) + p_b.

Pressure force in the conservative particle-volume form of Hu & Adams (2006)
with the density-weighted inter-particle pressure of Adami et al. (2012, eq. 3):

    dv_a/dt = -(1/m_a) sum_b (V_a^2 + V_b^2) p_ab grad_a W_ab,
    p_ab = (rho_b p_a + rho_a p_b) / (rho_a + rho_b),

which is antisymmetric in (a, b), so linear momentum is conserved.

Option ``numerics.pressure_gradient = "corrected"`` uses instead the
difference form with a kernel-gradient correction (Bonet & Lok 1999,
Comput. Methods Appl. Mech. Eng. 180, 97; in WCSPH Oger et al. 2007,
J. Comput. Phys. 225, 1472):

    dv_a/dt = -(1/rho_a) M_a^{-1} sum_b V_b (p_b - p_a) grad_a W_ab,

with M_a of :mod:`..gradient_correction`. It is exact for a linear pressure
field on any particle arrangement, strained or anisotropic ones included,
where the conservative form carries an O(1) error, but it conserves momentum
only to truncation error.
"""
from numba import njit


@njit(inline="always", cache=True)
def eos(rho, rho0, c0, p_b):
    """p from rho (linear EOS with background pressure)."""
    return c0 * c0 * (rho - rho0) + p_b


@njit(inline="always", cache=True)
def inverse_eos(p, rho0, c0, p_b):
    """rho from p (the inverse of :func:`eos`)."""
    return rho0 + (p - p_b) / (c0 * c0)


@njit(inline="always", cache=True)
def pressure_pair(va2, vb2, rho_a, rho_b, p_a, p_b, dwr):
    """Factor s with m_a dv_a/dt += s * r_ab (r_ab = x_a - x_b; dwr = (dW/dr)/r)."""
    p_ab = (rho_b * p_a + rho_a * p_b) / (rho_a + rho_b)
    return -(va2 + vb2) * p_ab * dwr


@njit(inline="always", cache=True)
def pressure_difference_pair(vb, p_a, p_b, dwr):
    """Factor s with sum_b V_b (p_b - p_a) grad_a W_ab += s * r_ab (the uncorrected gradient of p at a)."""
    return vb * (p_b - p_a) * dwr
