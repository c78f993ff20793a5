"""Heat conduction after Cleary & Monaghan (1999), in particle-volume form.

    m_a c_p dT_a/dt = sum_b V_a V_b 4 k_a k_b/(k_a + k_b) (T_a - T_b) (r_ab . grad_a W_ab) / (r_ab^2 + eta^2),

eta^2 = 0.01 h^2 (Cleary & Monaghan 1999, eq. 15 with the harmonic-mean
conductivity). The pair flux is antisymmetric in (a, b), so the total heat
sum_a m_a c_p T_a changes only through walls (to round-off). A partner with
k_b = 0 passes no heat: that is how an adiabatic wall enters (zero pair flux).
c_p = 1 in scene units, and k = rho0 c_p kappa.
"""
from numba import njit

ETA2 = 0.01
"""Regularisation eta^2 / h^2 of the 1/r^2 factor."""


@njit(inline="always", cache=True)
def conduction_pair(va, vb, k_a, k_b, t_a, t_b, r2, dwr, h):
    """Contribution to m_a c_p dT_a/dt of the pair (a, b)."""
    ksum = k_a + k_b
    if ksum == 0.0:
        return 0.0
    return va * vb * 4.0 * k_a * k_b / ksum * (t_a - t_b) * r2 * dwr / (r2 + ETA2 * h * h)


def terms(cfg):
    """The conduction heat rate of the rates pass and dT/dt written out (effect ``conduction``)."""
    from ..assembly import Term
    if not cfg.thermal:
        return []
    from ..laplacian import pair_factor, pair_imports
    lam_f, lam_w = pair_factor(cfg, "lam_c")
    pair = "pq += {lam}conduction_pair(d_vol, s_vol[b], d_k, s_k[b], d_T, s_T[b], r2, dwr, hab)"
    return [Term("conduction", "rates", "Cleary & Monaghan (1999) heat flux", acc={"q": "0.0"},
                 pair={"fluid": pair.format(lam=lam_f), "walls": pair.format(lam=lam_w)},
                 imports={"sph_core.effects.conduction": "conduction_pair", **pair_imports(cfg)}),
            Term("energy rate", "rates", "dT_a/dt = (m_a c_p dT_a/dt) / m_a", finish="t_dT[a] = q / d_m", order=2)]
