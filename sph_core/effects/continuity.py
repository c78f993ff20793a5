"""Density by summation or by the continuity equation with delta-SPH diffusion.

Summation over the particle's own kernel sum (Szewc et al. 2011; Español &
Revenga 2003): rho_a = m_a sum_b W_ab, the sum running over fluid and wall
particles; a particle keeps its mass, and its density follows the number
density of its neighbourhood.

Continuity (option ``numerics.density = "continuity"``):

    drho_a/dt = rho_a sum_b V_b (v_a - v_b) . grad_a W_ab
                + delta h c0 sum_b V_b 2 (rho_a - rho_b) (r_ab . grad_a W_ab) / r_ab^2

the second term the density diffusion of Molteni & Colagrossi (2009) with
coefficient delta (0.1, the value of Molteni & Colagrossi and of Antuono
et al. 2010). This simple diffusion term does not vanish exactly in a
hydrostatic density gradient (Antuono et al. 2012); in the hydrostatic box
the spurious speed it leaves stays below 1e-4 c0 (tests/test_flows.py).
Summation is the default, as in Szewc et al. 2011. The density is advanced in
the drift of the step (:mod:`..integrator`).

With ``numerics.pressure_gradient = "corrected"`` the divergence is taken with
the kernel-gradient correction of :mod:`..gradient_correction`,
div v_a = tr(M_a^{-1} sum_b V_b (v_b - v_a) (x) grad_a W_ab), which is exact for
a linear velocity field on a strained particle arrangement, where the plain
sum reads a uniform strain as a compression (the rates pass assembles it;
:func:`density_diffusion_pair` is then the pair term left here).
"""
from numba import njit


@njit(inline="always", cache=True)
def continuity_pair(rho_a, rho_b, vb, du, dv, rx, ry, dwr, delta_hc0):
    """Contribution of the pair (a, b) to drho_a/dt."""
    div = rho_a * vb * (du * rx + dv * ry) * dwr
    return div + density_diffusion_pair(rho_a, rho_b, vb, dwr, delta_hc0)


@njit(inline="always", cache=True)
def density_diffusion_pair(rho_a, rho_b, vb, dwr, delta_hc0):
    """The delta-SPH diffusion part of the pair's drho_a/dt."""
    return delta_hc0 * vb * 2.0 * (rho_a - rho_b) * dwr
