"""Density by summation or by the continuity equation with delta-SPH diffusion.

Summation over the particle's own kernel sum (Szewc et al. 2011; Español &
Revenga 2003): rho_a = m_a sum_b W_ab, the sum running over fluid and wall
particles; a particle keeps its mass, and its density follows the number
density of its neighbourhood.

Beyond Boussinesq (effect ``buoyancy_nonboussinesq``) each particle has its own
rest density rho*_a (:mod:`.variable_density`), and with
``numerics.density_weights = "rest_volume"`` a neighbour is counted with its
rest volume V*_b = m_b / rho*_b instead of its mass:

    rho_a = rho*_a J_a,   J_a = sum_f V*_f W_af + V_lat sum_d (1 + (p_d - p_b) / (c0^2 rho*_d)) W_ad,

J_a the kernel average of the compression V*/V: a dummy fills its lattice
site, V_lat, compressed as its wall pressure p_d (:mod:`.walls`, the last
evaluation's) says, so that a wall beside fluid compressed by a hydrostatic
or dynamic pressure reads as equally compressed (counted at rest, it leaves
the first rows a deficit of about the wall's share of the kernel, 0.4, times
(p - p_b) / (c0^2 rho*); the background pressure p_b itself compresses
nothing, J_a = 1 at p_a = p_b). The mass form rho_a = sum_b m_b W_ab is the kernel average of
the density field, rho(x_a) + (h^2 / 2) m2 lap rho + ..., so at rest it
differs from rho*_a by the curvature of the rest-density profile, and the
equation of state turns that into a pressure c0^2 (h^2 / 2) m2 lap rho* that
grows with c0 and not with the flow: in a cold boundary layer at epsilon =
0.6 (rho* 2.5 times the mean at the wall) it is the pressure noise of the
first rows. In the continuum J_a is 1 wherever the particles fill their rest
volumes, whatever the profile of rho*, so p_a = c0^2 rho*_a (J_a - 1) carries
compression only; on particles the kernel's lattice sum, which depends on the
spacing against h, still misses (columns spaced to fill rest volumes with T*
from 1 to 0.7, 40 per side: 3.1e-3 inside, against 4.3e-3 for the mass form;
an ad-hoc script, not shipped).
With a uniform rho* (the Boussinesq limit) and equal masses the two are the
same sum (tests). The default is ``"mass"``; the two non-Boussinesq scenes
choose ``"rest_volume"``, with the measurements that compare the two in the
README ("Rest-volume density").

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

from ..gradient_correction import gradient_weights, velocity_sums


@njit(inline="always", cache=True)
def continuity_pair(rho_a, rho_b, vb, du, dv, rx, ry, dwr, delta_hc0):
    """Contribution of the pair (a, b) to drho_a/dt."""
    div = rho_a * vb * (du * rx + dv * ry) * dwr
    return div + density_diffusion_pair(rho_a, rho_b, vb, dwr, delta_hc0)


@njit(inline="always", cache=True)
def density_diffusion_pair(rho_a, rho_b, vb, dwr, delta_hc0):
    """The delta-SPH diffusion part of the pair's drho_a/dt."""
    return delta_hc0 * vb * 2.0 * (rho_a - rho_b) * dwr


PLAIN = ("dr += continuity_pair(d_rho, s_rho[b], s_vol[b], d_u - s_{u}[b], d_v - s_{v}[b], rx, ry, dwr, "
         "prm_delta_hc0)")

CORRECTED = ("\ndr += density_diffusion_pair(d_rho, s_rho[b], s_vol[b], dwr, prm_delta_hc0)\n"
             + gradient_weights("gx", "gy") + velocity_sums(("g00", "g01", "g10", "g11"), "gx", "gy", "{u}", "{v}"))

CORRECTED_FINISH = """
dudx, _ = corrected(g00, g01, mxx, mxy, myy)
_, dvdy = corrected(g10, g11, mxx, mxy, myy)
dr -= d_rho * (dudx + dvdy)
"""


def terms(cfg):
    """Summation density in the kernel-sum pass, or drho/dt in the density-rate pass (effect ``pressure``).

    A wall neighbour enters the divergence with its own ghost velocity
    (``ud``, ``vd``: the normal component mirrored antisymmetrically, the
    tangential one symmetrically; :mod:`.walls`).
    """
    from ..assembly import Term
    from ..kernel import KERNEL_SUM
    if not cfg.moving and not cfg.initial:
        return []
    if cfg.variable_density and not cfg.initial and cfg.rest_volume_density:
        return [KERNEL_SUM, Term("summation density of rest volumes", "density",
                                 "rho_a = rho*_a V_lat (sum_f v*_f W_af + sum_d (1 + (p_d - p_b) / (c0^2 rho*_d)) W_ad), "
                                 "v* = V* / V_lat (self included)",
                                 acc={"sv": "d_v_rest * w(0.0, ha)", "sw": "0.0"},
                                 pair={"fluid": "sv += s_v_rest[b] * wab",
                                       "walls": "sw += (1.0 + (s_p[b] - prm_p_b) / (prm_c0 * prm_c0 * s_rho_rest[b])) * wab"},
                                 finish="t_rho[a] = d_rho_rest * prm_v_lat * (sv + sw)")]
    if cfg.variable_density and not cfg.initial:
        return [KERNEL_SUM, Term("summation density, walls at their rest density", "density",
                                 "rho_a = m_a sum_f W_af + V_lat sum_d rho*_d W_ad (effects.variable_density)",
                                 acc={"sw": "0.0", "sd": "0.0"}, pair={"walls": "sw += wab\nsd += s_rho_rest[b] * wab"},
                                 finish="t_rho[a] = d_m * (s - sw) + prm_v_lat * sd")]
    if cfg.summation or cfg.initial:
        return [KERNEL_SUM, Term("summation density", "density", "rho_a = m_a sum_b W_ab",
                                 finish="t_rho[a] = d_m * s")]
    fluid, walls = dict(u="u", v="v"), dict(u="ud", v="vd")
    out = Term("density rate", "density_rate", "drho_a/dt", finish="t_drho[a] = dr", order=2)
    if cfg.kgc:
        from ..gradient_correction import moment_terms
        acc = {k: "0.0" for k in ("dr", "g00", "g01", "g10", "g11")}
        return [Term("continuity, corrected divergence", "density_rate",
                     "-rho_a tr(M_a^-1 sum_b V_b (v_b - v_a) (x) grad W_ab) + delta-SPH diffusion", acc=acc,
                     pair={"fluid": CORRECTED.format(**fluid), "walls": CORRECTED.format(**walls)},
                     finish=CORRECTED_FINISH,
                     imports={"sph_core.effects.continuity": "density_diffusion_pair",
                              "sph_core.gradient_correction": "corrected"}), *moment_terms("density_rate"), out]
    return [Term("continuity", "density_rate", "rho_a sum_b V_b (v_a - v_b) . grad W_ab + delta-SPH diffusion",
                 acc={"dr": "0.0"}, pair={"fluid": PLAIN.format(**fluid), "walls": PLAIN.format(**walls)},
                 imports={"sph_core.effects.continuity": "continuity_pair"}), out]
