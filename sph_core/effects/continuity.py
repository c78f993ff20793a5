"""Density by summation or by the continuity equation with delta-SPH diffusion.

Summation over the particle's own kernel sum (Szewc et al. 2011; Español &
Revenga 2003): rho_a = m_a sum_b W_ab, the sum running over fluid and wall
particles; a particle keeps its mass, and its density follows the number
density of its neighbourhood.

Continuity (option ``numerics.density = "continuity"``):

    drho_a/dt = rho_a sum_b V_b (v_a - v_b) . grad_a W_ab
                + delta h c0 sum_b V_b 2 (rho_a - rho_b) (r_ab . grad_a W_ab) / r_ab^2

the second term the density diffusion of Molteni & Colagrossi (2009) with
coefficient delta (typically 0.1). Note that this simple diffusion term does
not vanish in a hydrostatic density gradient (Antuono et al. 2012); summation
is the default.
"""
from numba import njit


@njit(inline="always", cache=True)
def continuity_pair(rho_a, rho_b, vb, du, dv, rx, ry, dwr, delta_hc0):
    """Contribution of the pair (a, b) to drho_a/dt."""
    div = rho_a * vb * (du * rx + dv * ry) * dwr
    return div + delta_hc0 * vb * 2.0 * (rho_a - rho_b) * dwr
