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

The scalar factor fixes the trace of the operator's second moment only. Off
the lattice the moment is anisotropic: in the vertical slot, where the columns
of particles slide past each other, the operator on x^2 came out 0.8 % weak and
on y^2 0.8 % strong (``python -m verification.operator_check``), and v(x) 0.8 %
too fast across the whole slot; in the cavity the same anisotropy makes the
wall-normal conduction 1 % too strong near the hot and cold walls (README).
That error does not shrink with dx. ``numerics.laplacian = "tensor"`` gives
each particle a symmetric tensor C_a instead, and the pair the weight

    phi_ab = e_ab^T C_ab e_ab,   e_ab = r_ab / |r_ab|,   C_ab = (C_a + C_b) / 2

(C_a alone for a fluid-wall pair), with C_a chosen so that the operator is
exact for every quadratic field on the particle's own neighbourhood:

    -sum_b V_b F_ab phi_ab r_ab,i r_ab,j = delta_ij,

three linear equations for (c11, c12, c22) whose matrix holds the fourth
moments S_pq = -sum_b V_b F_ab r_x^p r_y^q / r^2 (p + q = 4). On a square
lattice C_a = lambda_a I, so it reproduces the scalar factor there. The pair
weight is symmetric, so the pair terms stay antisymmetric and heat and
momentum stay conserved; the price is that C_ab is the pair mean rather than
C_a, and that first moments are not corrected (the operator is not exact for
linear fields off the lattice; Fatehi & Manzari 2011 correct those too, with
a non-conservative operator). The tensor form is in the spirit of the
corrected Laplacians cited above, written here for the pair form of this
code.
"""
from numba import njit


@njit(inline="always", cache=True)
def laplacian_factor(kernel_sum, second_moment):
    """lambda = -2 sigma / sum_b r^2 F' (1 where the moment vanishes)."""
    if second_moment == 0.0:
        return 1.0
    return -2.0 * kernel_sum / second_moment


@njit(inline="always", cache=True)
def tensor_factor(norm, m40, m31, m22, m13, m04):
    """(c11, c12, c22) of C_a (module docstring), the fourth moments S_pq = -m_pq / norm.

    Solves [[S40, 2 S31, S22], [S31, 2 S22, S13], [S22, 2 S13, S04]] (c11, c12, c22) = (1, 0, 1)
    by Cramer's rule; falls back to the isotropic c11 = c22 = 2 / (S40 + 2 S22 + S04), the scalar
    factor, where the system is near singular, and to the identity where no neighbour is near.
    """
    s40 = -m40 / norm
    s31 = -m31 / norm
    s22 = -m22 / norm
    s13 = -m13 / norm
    s04 = -m04 / norm
    trace = s40 + 2.0 * s22 + s04
    if trace <= 0.0:
        return 1.0, 0.0, 1.0
    a11, a12, a13 = s40, 2.0 * s31, s22
    a21, a22, a23 = s31, 2.0 * s22, s13
    a31, a32, a33 = s22, 2.0 * s13, s04
    det = a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31) + a13 * (a21 * a32 - a22 * a31)
    if abs(det) < 1e-6 * trace * trace * trace:
        lam = 2.0 / trace
        return lam, 0.0, lam
    # right-hand side (1, 0, 1)
    c11 = ((a22 * a33 - a23 * a32) - a12 * (0.0 * a33 - a23 * 1.0) + a13 * (0.0 * a32 - a22 * 1.0)) / det
    c12 = (a11 * (0.0 * a33 - a23 * 1.0) - (a21 * a33 - a23 * a31) + a13 * (a21 * 1.0 - 0.0 * a31)) / det
    c22 = (a11 * (a22 * 1.0 - 0.0 * a32) - a12 * (a21 * 1.0 - 0.0 * a31) + (a21 * a32 - a22 * a31)) / det
    return c11, c12, c22


@njit(inline="always", cache=True)
def tensor_weight(c11, c12, c22, rx, ry, r2):
    """phi = e^T C e of the pair direction; 0 for a particle's own pair."""
    if r2 == 0.0:
        return 0.0
    return (c11 * rx * rx + 2.0 * c12 * rx * ry + c22 * ry * ry) / r2


def pair_factor(cfg, field: str) -> tuple[str, str]:
    """The factor, as source text, that a fluid pair and a fluid-wall pair multiply the viscous
    (``field = "lam_v"``) or conductive (``"lam_c"``) pair term with: "" without renormalisation."""
    on = cfg.renorm_viscosity if field == "lam_v" else cfg.renorm_conduction
    if not on:
        return "", ""
    if cfg.tensor_laplacian:
        mean = ", ".join(f"0.5 * (d_{field}[{i}] + s_{field}[b, {i}])" for i in range(3))
        own = ", ".join(f"d_{field}[{i}]" for i in range(3))
        return f"tensor_weight({mean}, rx, ry, r2) * ", f"tensor_weight({own}, rx, ry, r2) * "
    return f"0.5 * (d_{field} + s_{field}[b]) * ", f"d_{field} * "


def pair_imports(cfg) -> dict[str, str]:
    """What :func:`pair_factor`'s text needs imported."""
    return {"sph_core.laplacian": "tensor_weight"} if cfg.tensor_laplacian else {}


def _moments(prefix: str, weight: str) -> str:
    """Pair source accumulating the fourth moments m_pq += weight rx^p ry^q (p + q = 4)."""
    return "\n".join([f"lq = {weight}", "lxx = rx * rx", "lyy = ry * ry",
                      f"{prefix}40 += lq * lxx * lxx", f"{prefix}31 += lq * lxx * rx * ry",
                      f"{prefix}22 += lq * lxx * lyy", f"{prefix}13 += lq * rx * ry * lyy",
                      f"{prefix}04 += lq * lyy * lyy"]) + "\n"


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
    # (flag, name, accumulator prefix, factor array, tensor weight and its doc, scalar sum and its doc, imports)
    kinds = [(cfg.renorm_viscosity, "viscosity", "mv", "t_lam_v", f"{vb}dwr / r2 if r2 > 0.0 else 0.0",
              "(dW/dr)/r", f"mv += {vb}r2 * dwr", "r^2 (dW/dr)/r", {}),
             (cfg.renorm_conduction, "conduction", "mc", "t_lam_c", f"{vb}dwr / (r2 + ETA2 * hab * hab)",
              "F_ab", f"mc += {vb}r2 * r2 * dwr / (r2 + ETA2 * hab * hab)", "r^2 F_ab",
              {"sph_core.effects.conduction": "ETA2"})]
    vol = "V_b " if unequal else ""
    out = []
    for on, name, pre, target, weight, weight_doc, pair, pair_doc, extra in kinds:
        if not on:
            continue
        if cfg.tensor_laplacian:
            names = ("40", "31", "22", "13", "04")
            tensor = _moments(pre, weight)
            out.append(Term(f"Laplacian tensor, {name}{label}", stage,
                            f"C_a from S_pq = -sum_b {vol}{weight_doc} r_x^p r_y^q / r^2",
                            acc={f"{pre}{k}": "0.0" for k in names}, pair={"fluid": tensor, "walls": tensor},
                            finish=f"{target}[a, 0], {target}[a, 1], {target}[a, 2] = tensor_factor({sigma}, "
                                   + ", ".join(f"{pre}{k}" for k in names) + ")",
                            imports={"sph_core.laplacian": "tensor_factor", **extra}))
        else:
            out.append(Term(f"Laplacian factor, {name}{label}", stage,
                            f"lambda_a = -2{sigma_doc} / sum_b {vol}{pair_doc}",
                            acc={pre: "0.0"}, pair={"fluid": pair, "walls": pair},
                            finish=f"{target}[a] = laplacian_factor({sigma}, {pre})",
                            imports={"sph_core.laplacian": "laplacian_factor", **extra}))
    return [replace(KERNEL_SUM, stage=stage)] + out if out else []
