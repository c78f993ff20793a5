"""Particle shifting: keeps the particle distribution regular in straining flows (numerics).

Lagrangian particles in a straining flow (the hyperbolic points of the
Taylor-Green vortex) line up and the kernel sums lose accuracy. A Fickian
shift moves each particle down the gradient of particle concentration
(Lind et al. 2012, J. Comput. Phys. 231, 1499; in the form of the delta+-SPH
model, Sun, Colagrossi, Marrone & Zhang 2017, Comput. Methods Appl. Mech. Engrg.
315, 25-49):

    dr_a = -4 h U dt V0 sum_b [1 + R (W_ab / W(dx))^n] grad_a W_ab,    R = 0.2, n = 4,

the sum running over fluid and wall particles alike, each counted with the
volume V0 = 1 / sum_b W_ab of the initial lattice (``Simulation.lattice_volume``):
the shift follows the gradient of the particle concentration, a count of
neighbours, so that the initial lattice, wall layers included, is its fixed
point. Weighting a neighbour with its own volume V_b = m_b / rho_b instead
reads the fluid-wall seam as a concentration jump: the fluid's lattice volume
is 1/sum W = 0.99 dx^2 at h = 1.3 dx, the dummies' dx^2, and the first fluid
row was pushed off the wall from t = 0 on (in the vertical slot at 80 across,
sum V_b grad W, so weighted, was -0.41 on the first row and -0.03 on the second, now zero to
round-off); in the Boussinesq cavity at Ra 1e4, 40 per side, the energy
imbalance |nu_hot - nu_cold| / nu_hot fell from 3.2 % to 0.40 %.
With U = fluid.U_ref or, with ``numerics.shifting_speed = "peak"``, the flow's
present peak speed max|u| (the U_max of Sun et al.), capped at |dr_a| <= 0.1 h, and the
velocity corrected to the new position to first order,
u_a += dr_a . grad u_a, grad u_a = sum_b V_b (u_b - u_a) grad_a W_ab (v alike);
with continuity density rho is such a field too (Sun et al. 2017),
while summation density is recomputed from the new positions. Where the
scene has the compressible stress (:mod:`.effects.compressible_stress`, the
non-Boussinesq scenes), grad u and grad v are the same sums gathered once with
the stress's velocity gradient in the density pass (the previous evaluation's
volumes V_b as weights, a relative change of order dt div u), not again in
the rates pass. Its kernel-gradient-corrected G, exact for a linear velocity,
was tried in their place and dropped, because the shift's operator would then
not be the Boussinesq scenes' in the epsilon -> 0 limit. The full suite's case
``sph.cavity_nonboussinesq.eps0005.ra1e4`` (Ra 1e4, epsilon 0.005, 50 per
side) against the Boussinesq run's nu_hot 2.2330: 2.2404 (+0.33 %) with the
corrected G (commit bdc26d5), 2.2384 (+0.24 %) with the sums gathered in the
rates pass (151b1ab) and 2.2356 (+0.12 %) with them taken from the density
pass. The last two differ only in the lag of the weights and in the rounding
of the shift weights' rest volumes (``fluid.v_rest``), so differences of 0.1 %
between such runs are the scatter of a single run, not the operator's.

The temperature is not corrected: a shifted particle keeps its T, so the
shift moves heat with the particle and sum_a m_a c_p T_a changes only through
the walls (:mod:`.effects.conduction`). The first-order correction
T_a += dr_a . grad T_a does not conserve it, and in a heated cavity it acts
as a heat pump (the shifts run up the temperature gradient on average in the
hot half and down it in the cold half), and at Ra 1e5, 100 per side, the correction added heat at 0.17 (in
units of the conductive flux k dT) to the hot half and took 0.15 from the
cold half, so the walls passed 4.3 while the flow carried 4.5 (the mid-plane
flux). Without it (Ra 1e5, 50 per side, t = 30): nu_hot 4.484 instead of
4.203 (4.522, de Vahl Davis), the energy imbalance |nu_hot - nu_cold| /
nu_hot 9e-5 instead of 1.9 %, nu_mid 4.536; Ra 1e4, 40 per side: nu_hot
2.238 (2.245), imbalance 2e-4.
Where the rest volume follows temperature (:mod:`.effects.variable_density`) the
reference W(dx) of the tensile term is taken at the pair's rest spacing,
W(dx (V*_ab / V_lat)^(1/2), h_ab) with V*_ab the mean of the two rest volumes
(a dummy's is V_lat), so that a regular arrangement at the local spacing gets
the lattice's weight 1 + R. With the lattice's W(dx) the cold particles of an
epsilon = 0.6 cavity (T* = 0.4, P = 1: rest spacing 0.63 dx, h at its floor)
weighed 1 + 2.0 against each other and the first row 1 + 0.71 against the
nearest dummies, half its spacing plus dx/2 away (1 + 0.20 and 1 + 0.23 with
the reference at the rest spacing; from :func:`.kernel.w`), and the first row
on the cold wall was pushed along it: at Ra 1e5, 50 per side, its speed grew
from t = 3.5 to 1 U_b (the flow's peak is 0.3) and the density monitor
tripped at t = 5.2; with the reference at the rest spacing the same run goes
on to t = 15.3 before the monitor stops it (the cold wall's first row is
still the weak point), and at Ra 1e4 p_th_ratio at epsilon 0.6 moved from
+0.31 % to +0.21 % of the FiPy reference's (README).
R and n are Monaghan's (2000) tensile-correction constants that Sun et al. use;
the factor 4 h U dt is Sun et al.'s CFL Ma (2h)^2 written out. The 4 is
``numerics.shifting_factor`` (A), so that its sensitivity can be measured; it is
not a constant to fit. Measured in the Boussinesq cavity at Ra 1e3, 50 per side
(the shipped numerics otherwise; the full suite's cases
``sph.cavity_boussinesq.ra1e3.shift0`` (no shift), ``.shift2`` and ``.shift8``,
against ``sph.cavity_boussinesq.ra1e3`` at A = 4):
u_max 3.098 / 3.605 / 3.691 / 3.651 and v_max 3.108 / 3.672 / 3.744 / 3.768 at
A = 0 / 2 / 4 / 8, against de Vahl Davis' 3.649 and 3.697: without the shift the
disordered particles leave the flow 15 % slow, and from A = 2 to 8 the
velocities span 2.4 % (u_max) and 2.6 % (v_max) of de Vahl Davis' values, more
than the excess the cavity shows at 100 per side (README).
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from .gradient_correction import gradient_weights, velocity_sums

R = 0.2
N_EXP = 4
CAP = 0.1


@njit(inline="always", cache=True)
def shift_weight(w_ab, inv_w_dx):
    """1 + R (W_ab / W(dx))^n."""
    q = w_ab * inv_w_dx
    q2 = q * q
    return 1.0 + R * q2 * q2


@njit(parallel=True, cache=True)
def _shift(step, x, y, u, v, rho, gc, gu, gv, grho):
    """Move particles by dr = -scale * gc (``step = (scale, h)``; |dr| capped at CAP h) and correct
    u, v (and a continuity rho) to first order, in one loop."""
    scale, h = step
    cap = CAP * h
    for a in prange(x.size):
        dx = -scale * gc[a, 0]
        dy = -scale * gc[a, 1]
        d = np.sqrt(dx * dx + dy * dy)
        if d > cap:
            dx *= cap / d
            dy *= cap / d
        x[a] += dx
        y[a] += dy
        u[a] += dx * gu[a, 0] + dy * gu[a, 1]
        v[a] += dx * gv[a, 0] + dy * gv[a, 1]
        if rho is not None:
            rho[a] += dx * grho[a, 0] + dy * grho[a, 1]


def apply_shift(scale: float, h: float, f) -> None:
    """Shift the particles of the fluid view ``f`` and carry u, v and, with continuity density
    (``f.grho`` present), rho with them; T stays with its particle (module docstring)."""
    _shift((scale, h), f.x, f.y, f.u, f.v, f.rho if f.grho is not None else None,
           f.gc, f.gu, f.gv, f.grho)


def terms(cfg):
    """The shifting gradients gathered in the rates pass (``numerics.shifting = "fickian"``)."""
    from .assembly import Term
    if not cfg.shifting:
        return []
    grad = gradient_weights()
    weight = "sw = shift_weight(wab, prm_inv_w_dx)\nc0x += sw * rx * dwr\nc0y += sw * ry * dwr\n"
    acc = ["c0x", "c0y"]
    finish = "t_gc[a, 0] = prm_v_lat * c0x\nt_gc[a, 1] = prm_v_lat * c0y\n"
    if cfg.full_stress:         # grad u, grad v: the sums the compressible stress gathers (docstring)
        pair = weight + (grad if not cfg.summation else "")
    else:
        pair = grad + weight + velocity_sums(("g00", "g01", "g10", "g11"))
        acc += ["g00", "g01", "g10", "g11"]
        finish += "t_gu[a, 0] = g00\nt_gu[a, 1] = g01\nt_gv[a, 0] = g10\nt_gv[a, 1] = g11\n"
    if not cfg.summation:
        pair += "drr = s_rho[b] - d_rho\ng30 += drr * gsx\ng31 += drr * gsy\n"
        acc += ["g30", "g31"]
        finish += "t_grho[a, 0] = g30\nt_grho[a, 1] = g31\n"
    pairs = {"fluid": pair, "walls": pair}
    if cfg.variable_density:
        # the rest-volume fraction sum_b V*_b W_ab is what is uniform: a fluid neighbour counts with its
        # rest volume m_b / rho*_b (in units of V_lat), a dummy with V_lat; the tensile term's reference
        # W(dx) is taken at the pair's rest spacing dx (V*_ab / V_lat)^(1/2) (module docstring)
        ref = {"fluid": "vr = 0.5 * (d_v_rest + s_v_rest[b])\n", "walls": "vr = 0.5 * (d_v_rest + 1.0)\n"}
        for kind in pairs:
            pairs[kind] = pair.replace("sw = shift_weight(wab, prm_inv_w_dx)",
                                       ref[kind] + "sw = shift_weight(wab, 1.0 / w(prm_dx2 * vr, hab))")
        pairs["fluid"] = pairs["fluid"].replace("c0x += sw", "sw *= s_v_rest[b]\nc0x += sw")
    grads = ", ".join((["u", "v"] if not cfg.full_stress else []) + (["rho"] if not cfg.summation else []))
    doc = "sum_b [1 + R (W/W(dx))^n] V_b grad W_ab" + (f"; grad {grads}" if grads else "") \
        + ("; grad u, v from the velocity gradient" if cfg.full_stress else "")
    return [Term("shifting gradients", "rates", doc,
                 acc={k: "0.0" for k in acc}, pair=pairs, finish=finish,
                 imports={"sph_core.shifting": "shift_weight", **({"sph_core.kernel": "w"} if cfg.variable_density else {})},
                 wab=True)]
