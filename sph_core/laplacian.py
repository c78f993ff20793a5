"""Renormalisation of the SPH Laplacian operators (numerics).

The Brookshaw/Morris second-derivative operators used for viscosity and
conduction,

    L_a[f] = 2 sum_b V_b (f_a - f_b) F_ab,   F_ab = (r_ab . grad_a W_ab) / (r_ab^2 + eta^2) <= 0,

reproduce the Laplacian only as far as the lattice sum of the kernel's second
moment equals its integral. At h = 1.3 dx with the Wendland C2 kernel it is
2.6 % short on a square lattice (3.7 % with the eta^2 = 0.01 h^2 regulariser
of the conduction term), an error that does not shrink with dx at fixed h/dx.
Each particle therefore carries the factor that makes the operator exact for
the quadratic field |r|^2 (whose Laplacian is 4 in 2-D) on its own
neighbourhood,

    lambda_a = -2 sigma_a / sum_b r_ab^2 F'_ab,   sigma_a = sum_b W_ab = 1/V_a

(the scalar form of the corrected Laplacians of Schwaiger 2008, Int. J.
Numer. Meth. Eng. 75, 647, and Fatehi & Manzari 2011, Comput. Math. Appl.
61, 482), where sum_b r_ab^2 F'_ab is taken with F'_ab = (dW/dr)_ab / r_ab
(viscosity) or F_ab above (conduction). A fluid pair uses (lambda_a + lambda_b)/2, so the pair
terms stay antisymmetric and momentum and heat stay conserved; a fluid-wall
pair uses lambda_a. Option ``numerics.laplacian = "standard"`` turns it off.
"""
from numba import njit


@njit(inline="always", cache=True)
def laplacian_factor(kernel_sum, second_moment):
    """lambda = -2 sigma / sum_b r^2 F' (1 where the moment vanishes)."""
    if second_moment == 0.0:
        return 1.0
    return -2.0 * kernel_sum / second_moment


def terms(cfg, stage):
    """The Laplacian factors as terms of the kernel-sum (``density``) or ``density_rate`` pass.

    With effect ``buoyancy_nonboussinesq`` the kernel-sum pass takes them for unequal neighbour
    volumes, lambda_a = -2 / sum_b V_b r_ab^2 F_ab (V_b of the last evaluation): the operator
    2 sum_b V_b (f_a - f_b) F_ab is then exact for |r|^2 with the volumes it is applied with (a hot
    neighbour's volume is up to 4 times a cold one's); with equal volumes V_b = 1 / sigma_a it is the
    factor above.
    """
    from dataclasses import replace

    from .assembly import Term
    from .kernel import KERNEL_SUM
    unequal = cfg.variable_density and stage == "density"
    vb, sigma, sigma_doc, label = (("s_vol[b] * ", "1.0", "", ", unequal volumes") if unequal
                                   else ("", "s", " sigma_a", ""))
    out = []
    if cfg.renorm_viscosity:
        pair = f"mv += {vb}r2 * dwr"
        out.append(Term(f"Laplacian factor, viscosity{label}", stage,
                        f"lambda_a = -2{sigma_doc} / sum_b {'V_b ' if unequal else ''}r^2 (dW/dr)/r",
                        acc={"mv": "0.0"}, pair={"fluid": pair, "walls": pair},
                        finish=f"t_lam_v[a] = laplacian_factor({sigma}, mv)",
                        imports={"sph_core.laplacian": "laplacian_factor"}))
    if cfg.renorm_conduction:
        pair = f"mc += {vb}r2 * r2 * dwr / (r2 + ETA2 * hab * hab)"
        out.append(Term(f"Laplacian factor, conduction{label}", stage,
                        f"lambda_a = -2{sigma_doc} / sum_b {'V_b ' if unequal else ''}r^2 F_ab",
                        acc={"mc": "0.0"}, pair={"fluid": pair, "walls": pair},
                        finish=f"t_lam_c[a] = laplacian_factor({sigma}, mc)",
                        imports={"sph_core.laplacian": "laplacian_factor", "sph_core.effects.conduction": "ETA2"}))
    return [replace(KERNEL_SUM, stage=stage)] + out if out else []
