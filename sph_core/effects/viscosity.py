"""Laminar viscosity: the inter-particle-averaged shear force.

Morris et al. (1997) type viscous term in the particle-volume form of Hu &
Adams (2006) and Adami et al. (2012, eq. 8):

    dv_a/dt += (1/m_a) sum_b (V_a^2 + V_b^2) eta_ab (v_a - v_b) (dW/dr)_ab / r_ab,
    eta_ab = 2 eta_a eta_b / (eta_a + eta_b),

with the dynamic viscosity eta = rho0 nu (constant properties, so eta_ab =
eta); with effect ``variable_properties`` each particle carries its own eta_a
(:mod:`.properties`) and a pair the harmonic mean. The compressible part of the
stress, div[eta (grad u^T - 2/3 div u I)], which is not zero where the rest
volume changes (div u = D ln T / Dt of an ideal gas at fixed p_th), is
:mod:`.compressible_stress`, compiled for non-Boussinesq scenes. The pair
force is antisymmetric, so linear momentum is conserved.
"""
from numba import njit


@njit(inline="always", cache=True)
def viscous_pair(va2, vb2, eta_ab, dwr):
    """Factor s with m_a dv_a/dt += s * (v_a - v_b), for the pair viscosity eta_ab."""
    return (va2 + vb2) * eta_ab * dwr


@njit(inline="always", cache=True)
def harmonic_mean(eta_a, eta_b):
    """eta_ab = 2 eta_a eta_b / (eta_a + eta_b) (per-particle viscosities, effect ``variable_properties``)."""
    return 2.0 * eta_a * eta_b / (eta_a + eta_b)


def terms(cfg):
    """The viscous force of the rates pass (effect ``viscosity``); walls enter with their no-slip ghost velocity."""
    from ..assembly import Term
    if not cfg.viscous:
        return []
    from ..laplacian import pair_factor, pair_imports
    lam_f, lam_w = pair_factor(cfg, "lam_v")
    eta = "harmonic_mean(d_eta, s_eta[b])" if cfg.variable_properties else "prm_eta"
    pair = """
sv = {lam}viscous_pair(d_vol * d_vol, s_vol[b] * s_vol[b], {eta}, dwr)
pfx += sv * (d_u - s_u[b])
pfy += sv * (d_v - s_v[b])
"""
    return [Term("viscosity", "rates", "sum_b (V_a^2 + V_b^2) eta (v_a - v_b) (dW/dr)/r", acc={"fx": "0.0", "fy": "0.0"},
                 pair={"fluid": pair.format(lam=lam_f, eta=eta), "walls": pair.format(lam=lam_w, eta=eta)},
                 imports={"sph_core.effects.viscosity": "viscous_pair, harmonic_mean", **pair_imports(cfg)})]
