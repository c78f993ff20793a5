"""The compressible part of the viscous stress of a non-Boussinesq flow (``numerics.viscous_stress``).

The Newtonian stress of a fluid whose velocity is not solenoidal,

    tau = eta (grad u + grad u^T) - (2/3) eta (div u) I,

is what the FiPy low-Mach reference solves. :mod:`.viscosity` carries the
div(eta grad u) part (the Morris et al. 1997 pair form, exact in the
incompressible limit). This effect adds the rest,

    tau'_ij = eta (d_i u_j - (2/3) delta_ij div u),

in two stages. The density pass (with summation density; with continuity
density a ``velocity_gradient`` pass of its own after the wall condition) takes
G_ij = d_j u_i at each fluid particle from its fluid and dummy neighbours, with
the kernel-gradient correction (Bonet & Lok 1999; exact for a linear field on
any arrangement):

    G_a = [sum_b V_b (u_b - u_a) (x) grad_a W_ab] M_a^-1,

and writes G_a and tau'_a. With a particle shift (:mod:`..shifting`) it
also writes the uncorrected sums, ``fluid.gu`` and ``fluid.gv``, which are the
shift's own gradient (its first-order velocity correction stays the
Boussinesq scenes' operator, so that the epsilon -> 0 limit has the Boussinesq
numerics; :mod:`..shifting` gives the figures), and the rates pass gathers no
second velocity gradient. The density pass reads the dummies' ghost
velocities, which a non-Boussinesq scene takes before it
(:meth:`..simulation.Simulation.evaluate`), and the volumes V_b of the
previous evaluation, as its Laplacian factors do: the correction makes G
exact for a linear field whatever the weights V_b, as long as M_a has the
same ones, so the lag of one step in V_b (a relative change of order
dt div u) costs no order of accuracy. Gathering G there saves a neighbour
loop. A dummy d takes the gradient of the ghost field it
carries, the no-slip image u_d = 2 u_wall - u(x_m) of the fluid at its mirror
point x_m = R_d x_d + c (R_d the reflection, -1 along each axis the dummy was
mirrored across): G_d = -G(x_m) R_d, G(x_m) the linear MLS fit of the fluid's
G (:func:`wall_stress`, the fit of :mod:`..probe` that the wall condition
uses), and from it tau'_d with the dummy's eta. The rates pass adds the
divergence in the difference form

    m_a dv_a/dt += V_a sum_b V_b (tau'_b - tau'_a) . grad_a W_ab,

which is consistent beside a wall whatever the dummies' volumes: the
conservative form sum_b (V_a^2 tau'_a + V_b^2 tau'_b) . grad_a W_ab leaves
tau'_a sum_b V_b^2 grad_a W_ab, which vanishes only where the fluid's and the
dummies' volumes agree; they do not (V_lat = 0.99 dx^2 against dx^2 at h =
1.3 dx), and the remainder grows as 1/dx: on the test field named below, the
first row's wall-normal force was off by 12 % at 40 per side and 23 % at 80. The pair
force is not antisymmetric, so momentum is kept to truncation error only (as
with ``numerics.pressure_gradient = "corrected"``); the term is small beside
the shear stress and the pressure. Two other wall treatments were tried on
u = (sin pi x sin pi y, 0), whose odd image the no-slip ghost reproduces:
continuing the fluid particle's own stress into the wall, tau'_b = tau'_a,
and the corrected gradient at each dummy from its fluid neighbours, one-sided
and thin beyond the first dummy layer. With either, the first fluid row's force
was wrong by more than its own size at 40 per side; with the mirror-point
gradient and the difference form it is within 4 % of the exact one away from
the corners (the interior's lattice error) and within 15 % in them
(``experiments/compressible-stress/wall_check.py``).

With a constant eta the added force is (eta/3) grad(div u). It is compiled for
the scenes with effect ``buoyancy_nonboussinesq``, where div u = D ln T*/Dt (at fixed p_th) is part of
the flow, unless ``numerics.viscous_stress = "shear"``; a Boussinesq flow is
solenoidal, and its scenes do not have it.

On a lattice the velocity gradient is exact for a quadratic field, and the
force of a stress linear in x is M_a . grad tau' / rho_a (M_a the kernel's
first-moment matrix, :mod:`..gradient_correction`): the divergence is
uncorrected, so it carries the kernel's moment deficit, 1 - M_xx (about 4 %
at h = 1.3 dx), as the pressure term does (``tests/test_nonboussinesq.py``).
"""
import numpy as np
from numba import njit

from ..gradient_correction import gradient_weights, velocity_sums
from ..probe import mls_fit


@njit(inline="always", cache=True)
def stress(eta, gxx, gxy, gyx, gyy):
    """tau' = eta (G^T - (2/3) tr G I) from G_ij = d_j u_i: (xx, xy, yx, yy)."""
    third = 2.0 / 3.0 * (gxx + gyy)
    return eta * (gxx - third), eta * gyx, eta * gxy, eta * (gyy - third)


GRADIENT = "\n" + gradient_weights() + velocity_sums(("gxx", "gxy", "gyx", "gyy"))

FINISH = """
cxx, cxy = corrected(gxx, gxy, mxx, mxy, myy)
cyx, cyy = corrected(gyx, gyy, mxx, mxy, myy)
t_gxx[a], t_gxy[a], t_gyx[a], t_gyy[a] = cxx, cxy, cyx, cyy
t_sxx[a], t_sxy[a], t_syx[a], t_syy[a] = stress({eta}, cxx, cxy, cyx, cyy)
"""

SHIFT_SUMS = """
t_gu[a, 0], t_gu[a, 1], t_gv[a, 0], t_gv[a, 1] = gxx, gxy, gyx, gyy
"""

FORCE = """
vab = d_vol * s_vol[b]
pfx += vab * ((s_sxx[b] - d_sxx) * rx + (s_sxy[b] - d_sxy) * ry) * dwr
pfy += vab * ((s_syx[b] - d_syx) * rx + (s_syy[b] - d_syy) * ry) * dwr
"""


def wall_stress(sim) -> None:
    """tau'_d of every dummy from the gradient of its ghost velocity, G_d = -G(x_m) R_d (module docstring)."""
    f, w = sim.fluid, sim.walls
    fields = np.stack([f.gxx, f.gxy, f.gyx, f.gyy])
    fit = np.empty((4, w.n))
    mx, my, _, _ = sim.mirror_points
    geom = (sim.grid_params, sim.ipx, sim.ipy, sim.params.h)
    mls_fit(mx, my, sim.mirror_nbrs.nbr, sim.mirror_nbrs.cnt, f.x, f.y, f.h, fields, np.zeros((4, w.n)), geom, fit)
    g = fit[:, w.rank]
    flip_x = np.where(w.mx != w.x, 1.0, -1.0)     # -R_d: +1 along an axis the dummy was mirrored across
    flip_y = np.where(w.my != w.y, 1.0, -1.0)
    eta = w.eta if w.eta is not None else sim.params.eta
    w.sxx[:], w.sxy[:], w.syx[:], w.syy[:] = stress(eta, g[0] * flip_x, g[1] * flip_y, g[2] * flip_x, g[3] * flip_y)


def terms(cfg):
    """The velocity gradient (in the density pass with summation density, else a pass of its own) and the
    stress divergence of the rates pass (``cfg.full_stress``); the dummies' stress is :func:`wall_stress`'s."""
    from ..assembly import Term
    from ..gradient_correction import moment_terms
    if not cfg.full_stress or cfg.initial:       # the masses' kernel sum at t = 0 needs no gradient
        return []
    stage = "density" if cfg.summation else "velocity_gradient"
    eta = "d_eta" if cfg.variable_properties else "prm_eta"
    acc = {k: "0.0" for k in ("gxx", "gxy", "gyx", "gyy")}
    imports = {"sph_core.effects.compressible_stress": "stress", "sph_core.gradient_correction": "corrected"}
    finish = FINISH.format(eta=eta) + (SHIFT_SUMS if cfg.shifting else "")
    gradient = Term("velocity gradient", stage, "G_a M_a^-1, tau'_a = eta (G^T - 2/3 tr G I)"
                    + ("; the shift's grad u, v: the sums before M_a^-1" if cfg.shifting else ""),
                    acc=acc, pair={"fluid": GRADIENT, "walls": GRADIENT}, finish=finish, imports=imports)
    force = Term("compressible stress", "rates", "V_a sum_b V_b (tau'_b - tau'_a) . grad_a W_ab",
                 acc={"fx": "0.0", "fy": "0.0"}, pair={"fluid": FORCE, "walls": FORCE})
    return moment_terms(stage) + [gradient, force]
