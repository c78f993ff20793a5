"""The compressible part of the viscous stress of a non-Boussinesq flow (``numerics.viscous_stress``).

The Newtonian stress of a fluid whose velocity is not solenoidal,

    tau = eta (grad u + grad u^T) - (2/3) eta (div u) I,

is what the FiPy low-Mach reference solves. :mod:`.viscosity` carries the
div(eta grad u) part (the Morris et al. 1997 pair form, exact in the
incompressible limit). This effect adds the rest,

    tau'_ij = eta (d_i u_j - (2/3) delta_ij div u),

in two passes. The ``velocity_gradient`` pass, after the wall condition,
takes G_ij = d_j u_i at each fluid particle from its fluid and dummy
neighbours with the kernel-gradient correction (Bonet & Lok 1999; exact for a
linear field on any arrangement):

    G_a = [sum_b V_b (u_b - u_a) (x) grad_a W_ab] M_a^-1,

and writes tau'_a. The rates pass adds its divergence in the conservative
form of the pressure term (:mod:`.pressure`, with -p I replaced by tau'):

    m_a dv_a/dt += sum_b (V_a^2 tau'_a + V_b^2 tau'_b) . grad_a W_ab,

antisymmetric in (a, b), so linear momentum is kept. A dummy carries no
stress of its own: a wall pair takes tau'_b = tau'_a (the stress continued
evenly into the wall). With a constant eta the added force is
(eta/3) grad(div u). It is compiled for the scenes with effect
``buoyancy_nonboussinesq``, where div u = D ln T*/Dt (at fixed p_th) is part of
the flow, unless ``numerics.viscous_stress = "shear"``; a Boussinesq flow is
solenoidal, and its scenes do not have it.

On a lattice the velocity gradient is exact for a quadratic field, and the
force of a stress linear in x is M_a . grad tau' / rho_a (M_a the kernel's
first-moment matrix, :mod:`..gradient_correction`): the divergence is
uncorrected, so it carries the kernel's moment deficit, 1 - M_xx (a few per
cent at h = 1.3 dx), as the pressure term does (``tests/test_nonboussinesq.py``).
Measured (``experiments/compressible-stress``): at Ra 1e4, epsilon 0.6,
Sutherland's law, 50 per side, the term lowers p_th_ratio by 0.13 % at t = 32
and nu_hot by 0.19 % at steady state.
"""
from numba import njit


@njit(inline="always", cache=True)
def stress(eta, gxx, gxy, gyx, gyy):
    """tau' = eta (G^T - (2/3) tr G I) from G_ij = d_j u_i: (xx, xy, yx, yy)."""
    third = 2.0 / 3.0 * (gxx + gyy)
    return eta * (gxx - third), eta * gyx, eta * gxy, eta * (gyy - third)


GRADIENT = """
gsx = s_vol[b] * rx * dwr
gsy = s_vol[b] * ry * dwr
du = s_u[b] - d_u
dv = s_v[b] - d_v
gxx += du * gsx
gxy += du * gsy
gyx += dv * gsx
gyy += dv * gsy
"""

FINISH = """
cxx, cxy = corrected(gxx, gxy, mxx, mxy, myy)
cyx, cyy = corrected(gyx, gyy, mxx, mxy, myy)
t_sxx[a], t_sxy[a], t_syx[a], t_syy[a] = stress({eta}, cxx, cxy, cyx, cyy)
"""

FORCE_FLUID = """
va2 = d_vol * d_vol
vb2 = s_vol[b] * s_vol[b]
pfx += ((va2 * d_sxx + vb2 * s_sxx[b]) * rx + (va2 * d_sxy + vb2 * s_sxy[b]) * ry) * dwr
pfy += ((va2 * d_syx + vb2 * s_syx[b]) * rx + (va2 * d_syy + vb2 * s_syy[b]) * ry) * dwr
"""

FORCE_WALLS = """
vv = d_vol * d_vol + s_vol[b] * s_vol[b]
pfx += vv * (d_sxx * rx + d_sxy * ry) * dwr
pfy += vv * (d_syx * rx + d_syy * ry) * dwr
"""


def terms(cfg):
    """The velocity gradient pass and the stress divergence of the rates pass (``cfg.full_stress``)."""
    from ..assembly import Term
    from ..gradient_correction import moment_terms
    if not cfg.full_stress:
        return []
    eta = "d_eta" if cfg.variable_properties else "prm_eta"
    acc = {k: "0.0" for k in ("gxx", "gxy", "gyx", "gyy")}
    imports = {"sph_core.effects.compressible_stress": "stress", "sph_core.gradient_correction": "corrected"}
    gradient = Term("velocity gradient", "velocity_gradient", "G_a M_a^-1, tau'_a = eta (G^T - 2/3 tr G I)",
                    acc=acc, pair={"fluid": GRADIENT, "walls": GRADIENT}, finish=FINISH.format(eta=eta),
                    imports=imports)
    return moment_terms("velocity_gradient") + [
            gradient,
            Term("compressible stress", "rates", "sum_b (V_a^2 tau'_a + V_b^2 tau'_b) . grad_a W_ab",
                 acc={"fx": "0.0", "fy": "0.0"}, pair={"fluid": FORCE_FLUID, "walls": FORCE_WALLS})]
