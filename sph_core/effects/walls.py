"""Walls: dummy-particle layers with the generalised wall condition of Adami, Hu & Adams (2012).

Each wall is a few layers of fixed dummy particles, at least as thick as the
kernel support. Before every force evaluation a dummy particle d takes values
extrapolated from the fluid particles f around it (Adami et al. 2012, eqs. 22-28):

    p_d = [ sum_f p_f W_df + sum_f rho_f (b_f - a_d) . r_df W_df ] / sum_f W_df,
    rho_d = rho0 + (p_d - p_b) / c0^2                   (inverse EOS),
    v_d = 2 v_wall - v(x_m),        (no-slip ghost velocity)
    T_d = 2 T_wall - T(x_m),        (fixed-temperature ghost)

with r_df = x_d - x_f, b_f the fluid particle's own body acceleration (so a
body force that varies from particle to particle, such as buoyancy, enters the
wall pressure correctly; SPHinXsys does the same) and a_d = 0 for walls at rest.
The ghost values are antisymmetric about the wall through the dummy's mirror
point x_m, where the fluid value is interpolated by a linear moving-least-
squares fit (the "fixed ghost particles" of Marrone et al. 2011, CMAME 200,
1526, sec. 4): unlike the Shepard average of Adami et al., which samples the
fluid about a kernel radius inside and so misplaces the wall by O(h), the
linear fit is exact for linear fields and keeps the wall condition second
order. The ghost velocity enters only the viscous term, the dummy pressure the
pressure term. An adiabatic wall is one whose dummies have conductivity 0, so
the harmonic-mean pair flux of :mod:`.conduction` vanishes.
"""
from numba import njit


@njit(inline="always", cache=True)
def wall_pressure(sum_pw, sum_rho_br_w, sum_w, p_b):
    """Adami's extrapolated dummy pressure (p_b where no fluid is near)."""
    if sum_w == 0.0:
        return p_b
    return (sum_pw + sum_rho_br_w) / sum_w


@njit(inline="always", cache=True)
def mls_linear(m0, mx, my, mxx, mxy, myy, f0, fx, fy, fallback):
    """Value at the fit point of the weighted linear least-squares fit a + b . r.

    Solves [[m0, mx, my], [mx, mxx, mxy], [my, mxy, myy]] (a, bx, by) = (f0, fx, fy)
    (moments sum W r^k and sum W f r^k about the point) for a by Cramer's rule;
    falls back to the Shepard average f0/m0 when the moment matrix is near
    singular, and to ``fallback`` when no fluid particle is near.
    """
    if m0 == 0.0:
        return fallback
    det = m0 * (mxx * myy - mxy * mxy) - mx * (mx * myy - mxy * my) + my * (mx * mxy - mxx * my)
    scale = m0 * (mxx * myy)
    if scale <= 0.0 or abs(det) < 1e-8 * scale:
        return f0 / m0
    det_a = f0 * (mxx * myy - mxy * mxy) - mx * (fx * myy - mxy * fy) + my * (fx * mxy - mxx * fy)
    return det_a / det


@njit(inline="always", cache=True)
def ghost_value(wall_value, mirror_value):
    """2 * wall value - fluid value at the mirror point (no-slip / fixed T)."""
    return 2.0 * wall_value - mirror_value
