"""Walls: dummy-particle layers with the generalised wall condition of Adami, Hu & Adams (2012).

Each wall is a few layers of fixed dummy particles, at least as thick as the
kernel support. Before every force evaluation a dummy particle d takes values
extrapolated from the fluid particles f around it (Adami et al. 2012, eqs. 22-28):

    p_d = [ sum_f p_f W_df + sum_f rho_f (b_f - a_d) . r_df W_df ] / sum_f W_df,
    rho_d = rho0 + (p_d - p_b) / c0^2                   (inverse EOS),
    v_d = 2 v_wall - v(x_m),        (no-slip ghost velocity)
    T_d = 2 T_wall - T(x_m),        (fixed-temperature ghost; T(x_m) on an adiabatic wall)

with r_df = x_d - x_f, b_f the fluid particle's own body acceleration (so a
body force that varies from particle to particle, such as buoyancy, enters the
wall pressure correctly; SPHinXsys does the same) and a_d = 0 for walls at rest.
The ghost values are antisymmetric about the wall through the dummy's mirror
point x_m, where the fluid value is interpolated by a linear moving-least-
squares fit (the "fixed ghost particles" of Marrone et al. 2011, CMAME 200,
1526, sec. 4): unlike the Shepard average of Adami et al., which samples the
fluid about a kernel radius inside and so misplaces the wall by O(h), the
linear fit is exact for linear fields. With ``numerics.wall_image =
"quadratic"`` (the natural-convection scenes) the fit is quadratic and the
no-slip image gains its even part, v_d = 2 v_wall - v(x_m) + s^2 d^2v/dn^2
(:func:`image_geometry`). The no-slip ghost velocity enters the viscous term, the dummy pressure
the pressure term, and the continuity equation sees a ghost velocity of its
own (:func:`ghost_rules`). An adiabatic wall is a mirror plane of the
temperature field: its dummies carry the fluid's conductivity and the
symmetric ghost T(x_m) (the image method for a Neumann condition; Marrone et
al. 2011, sec. 4), so the Laplacian next to it is that of the full
neighbourhood and a field that varies along the wall is an exact state of it.
Giving them conductivity 0 instead (zero pair flux, heat conserved to
round-off) leaves a one-sided operator: pure conduction between a hot and a
cold wall then settled at Nu = 0.969 instead of 1 at 20 per side. With the
image the flux through an adiabatic wall is zero to truncation error, and the
diagnostics report it (:mod:`..diagnostics`).
"""
from numba import njit


@njit(inline="always", cache=True)
def wall_pressure(sum_pw, sum_rho_br_w, sum_w, p_b):
    """Adami's extrapolated dummy pressure (p_b where no fluid is near)."""
    if sum_w == 0.0:
        return p_b
    return (sum_pw + sum_rho_br_w) / sum_w


@njit(inline="always", cache=True)
def mls_linear(m0, mx, my, mxx, mxy, myy, f0, fx, fy, fallback):
    """Value at the fit point of the weighted linear least-squares fit a + b . r.

    Solves [[m0, mx, my], [mx, mxx, mxy], [my, mxy, myy]] (a, bx, by) = (f0, fx, fy)
    (moments sum W r^k and sum W f r^k about the point) for a by Cramer's rule;
    falls back to the Shepard average f0/m0 when the moment matrix is near
    singular, and to ``fallback`` when no fluid particle is near.
    """
    if m0 == 0.0:
        return fallback
    det = m0 * (mxx * myy - mxy * mxy) - mx * (mx * myy - mxy * my) + my * (mx * mxy - mxx * my)
    scale = m0 * (mxx * myy)
    if scale <= 0.0 or abs(det) < 1e-8 * scale:
        return f0 / m0
    det_a = f0 * (mxx * myy - mxy * mxy) - mx * (fx * myy - mxy * fy) + my * (fx * mxy - mxx * fy)
    return det_a / det


def terms(cfg):
    """The dummy pressure of the wall condition: a pass over the dummies gathering from the fluid."""
    from ..assembly import Term
    if not (cfg.walls and cfg.moving):
        return []
    pair = "sw += wab\nspw += s_p[b] * wab\n"
    if cfg.body:
        pair += "sbr += s_rho[b] * (s_bx[b] * rx + s_by[b] * ry) * wab\n"
    finish = """
pd = wall_pressure(spw, sbr, sw, prm_p_b)
t_p[a] = pd
t_rho[a] = inverse_eos(pd, prm_rho0, prm_c0, prm_p_b)
t_vol[a] = d_m / t_rho[a]
"""
    if cfg.variable_density:
        # each dummy's own rest density; its volume stays the lattice site's (effects.variable_density)
        finish = """
pd = wall_pressure(spw, sbr, sw, prm_p_b)
t_p[a] = pd
t_rho[a] = inverse_eos(pd, d_rho_rest, prm_c0, prm_p_b)
"""
    return [Term("wall pressure", "walls", "Adami et al. (2012) eq. 27", acc={"sw": "0.0", "spw": "0.0", "sbr": "0.0"},
                 pair={"fluid": pair}, finish=finish, wab=True,
                 imports={"sph_core.effects.walls": "wall_pressure", "sph_core.effects.pressure": "inverse_eos"})]


def thermal_condition(x, y, side, scene):
    """(fixed, T_wall, side) per dummy: whether it carries a fixed-temperature wall's condition, that
    wall's temperature, and the side whose condition it carries (its heat is that wall's).

    A dummy behind one wall takes that wall's condition. A corner dummy, behind a
    fixed and an adiabatic wall, is the image across the adiabatic wall of a
    fixed wall's dummy (the adiabatic wall is a mirror plane of the temperature
    field), so it carries the fixed wall's condition and conductivity; without
    this the fluid next to such a corner loses the heat of the corner's dummies
    (the hot-wall Nusselt number of pure conduction came out 1.1 % low at 20
    per side). Behind two fixed walls it keeps its own side's.
    """
    import numpy as np

    from sphv_common.schema import SIDES
    dom = scene["domain"]
    lx, ly = dom["size"]
    kind = {s: dom[s]["thermal"] for s in SIDES}
    temp = {s: dom[s]["temperature"] if dom[s]["temperature"] is not None else 0.0 for s in SIDES}
    own = np.array(SIDES)[side]
    other = np.where(np.isin(own, ("left", "right")),
                     np.where(y < 0, "bottom", np.where(y > ly, "top", "")),
                     np.where(x < 0, "left", np.where(x > lx, "right", "")))
    fixed = np.array([kind[s] == "fixed" for s in own])
    other_fixed = np.array([o != "" and kind[o] == "fixed" for o in other])
    use_other = ~fixed & other_fixed
    held = np.array([temp[o] if u else temp[s] for s, o, u in zip(own, other, use_other)])
    carried = np.array([SIDES.index(o) if u else SIDES.index(s) for s, o, u in zip(own, other, use_other)])
    return fixed | other_fixed, held, carried


def image_geometry(walls):
    """(nx, ny, s^2) per dummy for the quadratic image (``numerics.wall_image = "quadratic"``).

    A dummy behind one wall, at distance s from it, has its mirror point at distance s on the fluid
    side along the wall normal n; a field f with the wall value f_w is continued by Taylor's theorem
    about the wall point,

        f(x_d) = 2 f_w - f(x_m) + s^2 d^2f/dn^2 + O(s^4 d^4f/dn^4),

    the odd image 2 f_w - f(x_m) of Marrone et al. (2011) being the first two terms only. The odd
    image forces d^2f/dn^2 = 0 on the wall; for the velocity at a no-slip wall that is wrong
    wherever the wall's momentum balance nu d^2u_t/dn^2 = dp/dt / rho - b_t is not zero (a heated
    wall's buoyancy), so the viscous term of the first rows sees a kink and the near-wall flow
    carries an O(h) error (the vertical slot at 40 across: v 5 % too fast on the first row). The
    fluid values f(x_m) and d^2f/dn^2 come from one quadratic MLS fit at the mirror point
    (:func:`..probe.mls_quadratic`), whose value is exact for quadratic fields: the linear fit's
    is off by O(h^2 f'') on the one-sided neighbourhood next to a wall, which is what let an
    adiabatic wall pass heat at first order (``tests/test_diagnostics.py``). The temperature
    keeps the odd image on a fixed-temperature wall and the even one on an adiabatic wall: on a
    wall held at T_w, at rest, with a constant conductivity, k d^2T/dn^2 = rho c_p u . grad T -
    k d^2T/dt^2 = 0, so the odd image is already exact to O(s^4), and adding the fitted curvature
    (which is that of the mirror point, not the wall's) would only add error. A corner dummy
    (behind two walls) gets n = 0 and keeps the odd image, with the quadratic fit's value.
    """
    import numpy as np
    dx, dy = walls.mx - walls.x, walls.my - walls.y
    single = (dx == 0.0) ^ (dy == 0.0)
    d = np.hypot(dx, dy)
    safe = np.where(single, d, 1.0)
    nx = np.where(single, dx / safe, 0.0)
    ny = np.where(single, dy / safe, 0.0)
    return nx, ny, np.where(single, 0.25 * d * d, 0.0)


def ghost_rules(walls, cfg, scene):
    """How each dummy's ghost values follow from the fluid fit at its mirror point x_m.

    Returns ``(fields, rules)``: the fluid fields to fit, each with the value a
    dummy takes when no fluid is near (the wall's own), and the rules
    ``(wall field, fluid field, offset, sign)`` meaning
    ``wall field = offset + sign * fit(fluid field)(x_m)``, all per dummy:

    * ``u, v``, the no-slip ghost that the viscous term sees: 2 v_wall - v(x_m);
    * ``ud, vd``, the ghost that the continuity equation's div u sees (continuity
      density only): the wall-normal component mirrored antisymmetrically,
      2 v_wall,n - v_n(x_m), the tangential one symmetrically, v_t(x_m). A
      velocity field that is linear near the wall and respects impermeability
      is so continued exactly into the wall layers, and div u there is what it
      is in the fluid; the no-slip ghost would flip the sign of the tangential
      derivatives (d u_t / d t) inside the support and add a spurious
      compression wherever the flow accelerates along a wall (the "free-slip"
      ghosts that Marrone et al. 2011, sec. 4, use for the continuity equation);
    * ``T``: 2 T_wall - T(x_m) on a fixed-temperature wall, T(x_m) on an
      adiabatic one (the symmetric ghost: zero normal gradient at the wall).

    A dummy behind two walls (a corner) was mirrored across both, and takes
    the velocity rules of both (each normal component antisymmetric) and the
    thermal condition of :func:`thermal_condition`.
    """
    import numpy as np
    n = walls.n
    minus, plus, zero = -np.ones(n), np.ones(n), np.zeros(n)
    fields, rules = {}, []
    if cfg.moving:
        fields["u"], fields["v"] = walls.u_wall, walls.v_wall
        rules += [("u", "u", 2.0 * walls.u_wall, minus), ("v", "v", 2.0 * walls.v_wall, minus)]
        if not cfg.summation:
            behind_x, behind_y = walls.mx != walls.x, walls.my != walls.y
            rules += [("ud", "u", np.where(behind_x, 2.0 * walls.u_wall, zero), np.where(behind_x, minus, plus)),
                      ("vd", "v", np.where(behind_y, 2.0 * walls.v_wall, zero), np.where(behind_y, minus, plus))]
    if cfg.thermal:
        fixed, held, _ = thermal_condition(walls.x, walls.y, walls.side, scene)
        fields["T"] = np.where(fixed, held, 0.0)
        rules.append(("T", "T", np.where(fixed, 2.0 * held, zero), np.where(fixed, minus, plus)))
    return fields, rules
