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
from numba import njit, prange

from ..fastmath import FASTMATH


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


CONSERVATIVE = """
sp = pressure_pair(d_vol * d_vol, s_vol[b] * s_vol[b], d_rho, s_rho[b], d_p, s_p[b], dwr)
pfx += sp * rx
pfy += sp * ry
"""

CORRECTED = """
sg = pressure_difference_pair(s_vol[b], d_p, s_p[b], dwr)
gpx += sg * rx
gpy += sg * ry
"""


def terms(cfg):
    """The pressure force of the rates pass, and the momentum rate written out (effect ``pressure``)."""
    from ..assembly import Term
    if not cfg.moving:
        return []
    force = {"fx": "0.0", "fy": "0.0"}
    out = Term("momentum rate", "rates", "dv_a/dt = (m_a dv_a/dt) / m_a", acc=force,
               finish="t_ax[a] = fx / d_m\nt_ay[a] = fy / d_m", order=2)
    if cfg.kgc:
        from ..gradient_correction import moment_terms
        term = Term("pressure, corrected gradient", "rates", "-(V_a) M_a^-1 sum_b V_b (p_b - p_a) grad W_ab",
                    acc={**force, "gpx": "0.0", "gpy": "0.0"},
                    pair={"fluid": CORRECTED, "walls": CORRECTED},
                    finish="gpx, gpy = corrected(gpx, gpy, mxx, mxy, myy)\nfx -= d_vol * gpx\nfy -= d_vol * gpy",
                    imports={"sph_core.effects.pressure": "pressure_difference_pair",
                             "sph_core.gradient_correction": "corrected"})
        return [term, *moment_terms("rates"), out]
    else:
        term = Term("pressure, conservative", "rates", "-sum_b (V_a^2 + V_b^2) p_ab grad W_ab", acc=force,
                    pair={"fluid": CONSERVATIVE, "walls": CONSERVATIVE},
                    imports={"sph_core.effects.pressure": "pressure_pair"})
    return [term, out]


@njit(parallel=True, cache=True, fastmath=FASTMATH)
def equation_of_state_rest(rho, m, rho_rest, constants, p, vol):
    """p_a = c0^2 (rho_a - rho*_a) + p_b against each particle's own rest density
    (``constants = (c0, p_b)``; :mod:`.variable_density`), and V_a = m_a / rho_a."""
    c0, p_b = constants
    for a in prange(rho.size):
        p[a] = eos(rho[a], rho_rest[a], c0, p_b)
        vol[a] = m[a] / rho[a]


@njit(parallel=True, cache=True, fastmath=FASTMATH)
def equation_of_state(rho, m, constants, p, vol):
    """p_a from rho_a (linear EOS, ``constants = (rho0, c0, p_b)``), and the particle volume V_a = m_a / rho_a."""
    rho0, c0, p_b = constants
    for a in prange(rho.size):
        p[a] = eos(rho[a], rho0, c0, p_b)
        vol[a] = m[a] / rho[a]
