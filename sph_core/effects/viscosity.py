"""Laminar viscosity: the inter-particle-averaged shear force.

Morris et al. (1997) type viscous term in the particle-volume form of Hu &
Adams (2006) and Adami et al. (2012, eq. 8):

    dv_a/dt += (1/m_a) sum_b (V_a^2 + V_b^2) eta_ab (v_a - v_b) (dW/dr)_ab / r_ab,
    eta_ab = 2 eta_a eta_b / (eta_a + eta_b),

with the dynamic viscosity eta = rho0 nu (constant properties, so eta_ab =
eta; particle-wise viscosities enter through the harmonic mean). The pair
force is antisymmetric, so linear momentum is conserved.
"""
from numba import njit


@njit(inline="always", cache=True)
def viscous_pair(va2, vb2, eta_ab, dwr):
    """Factor s with m_a dv_a/dt += s * (v_a - v_b), for the pair viscosity eta_ab."""
    return (va2 + vb2) * eta_ab * dwr


def terms(cfg):
    """The viscous force of the rates pass (effect ``viscosity``); walls enter with their no-slip ghost velocity."""
    from ..assembly import Term
    if not cfg.viscous:
        return []
    lam_f, lam_w = ("0.5 * (d_lam_v + s_lam_v[b]) * ", "d_lam_v * ") if cfg.renorm_viscosity else ("", "")
    pair = """
sv = {lam}viscous_pair(d_vol * d_vol, s_vol[b] * s_vol[b], prm_eta, dwr)
pfx += sv * (d_u - s_u[b])
pfy += sv * (d_v - s_v[b])
"""
    return [Term("viscosity", "rates", "sum_b (V_a^2 + V_b^2) eta (v_a - v_b) (dW/dr)/r", acc={"fx": "0.0", "fy": "0.0"},
                 pair={"fluid": pair.format(lam=lam_f), "walls": pair.format(lam=lam_w)},
                 imports={"sph_core.effects.viscosity": "viscous_pair"})]
