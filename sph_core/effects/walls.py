"""Walls: dummy-particle layers with the generalised wall condition of Adami, Hu & Adams (2012).

Each wall is a few layers of fixed dummy particles, at least as thick as the
kernel support. Before every force evaluation a dummy particle d takes values
extrapolated from the fluid particles f around it (Adami et al. 2012, eqs. 22-28):

    p_d = [ sum_f p_f W_df + sum_f rho_f (b_f - a_d) . r_df W_df ] / sum_f W_df,
    rho_d = rho0 + (p_d - p_b) / c0^2                   (inverse EOS),
    v_d = 2 v_wall - sum_f v_f W_df / sum_f W_df        (no-slip ghost velocity),
    T_d = 2 T_wall - sum_f T_f W_df / sum_f W_df        (fixed-temperature ghost),

with r_df = x_d - x_f, b_f the fluid particle's own body acceleration (so a
body force that varies from particle to particle, such as buoyancy, enters the
wall pressure correctly; SPHinXsys does the same) and a_d = 0 for walls at rest.
The ghost velocity enters only the viscous term, the dummy pressure the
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
def ghost_value(wall_value, sum_fw, sum_w):
    """2 * wall value - Shepard average of the fluid value (no-slip / fixed T)."""
    if sum_w == 0.0:
        return wall_value
    return 2.0 * wall_value - sum_fw / sum_w
