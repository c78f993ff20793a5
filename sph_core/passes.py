"""The compiled particle passes: gather loops over particles, all pair terms of a pass fused.

Three passes make one force evaluation:

1. :func:`density_summation`: rho_a = m_a sum_b W_ab over fluid and wall particles;
2. :func:`update_dummies`: the wall condition (:mod:`.effects.walls`) on every dummy;
3. :func:`fluid_rates`: dv/dt and dT/dt of every fluid particle.

With continuity density, :func:`density_rate` (drho/dt) takes the place of the
summation in step 1 (see :mod:`.integrator` for when it is applied).

Every loop is a ``prange`` over the particles being updated that gathers from
neighbours and writes only its own slot (no scatter, no atomics). Arguments
belonging to an effect the scene does not have are ``None``; Numba prunes the
branch that uses them when it compiles the pass for that signature, so a
disabled effect costs neither an array nor a per-pair branch. The neighbour
loops of the density and rates passes visit a particle's neighbour list
(:class:`.neighbours.NeighbourLists`, rebuilt after every sort); the wall
condition scans the 3 x 3 cells around each dummy (cells >= 2h).
"""
from __future__ import annotations

from numba import njit, prange

from .effects.conduction import ETA2, conduction_pair
from .effects.continuity import continuity_pair, density_diffusion_pair
from .effects.pressure import eos, inverse_eos, pressure_difference_pair, pressure_pair
from .effects.viscosity import viscous_pair
from .effects.walls import ghost_value, mls_linear, wall_pressure
from .gradient_correction import corrected, moment_pair
from .kernel import dw_over_r, w, w_and_dw_over_r
from .laplacian import laplacian_factor
from .neighbours import home_cell, listed_pair, neighbour_cell
from .shifting import shift_weight


@njit(inline="always", cache=True)
def _add_kernel_moments(s, mv, mc, r2, h, eta2, lam_v, lam_c):
    """One pair's W, r^2 dW/dr / r (for ``lam_v``) and r^4 (dW/dr)/r/(r^2 + eta^2) (for ``lam_c``)
    added to the sums (s, mv, mc); returns them with the pair's (dW/dr)/r."""
    wab, dwr = w_and_dw_over_r(r2, h)
    s += wab
    if lam_v is not None:
        mv += r2 * dwr
    if lam_c is not None:
        mc += r2 * r2 * dwr / (r2 + eta2)
    return s, mv, mc, dwr


@njit(inline="always", cache=True)
def _kernel_sums(acc, a, nbr, cnt, xa, ya, grid, ipx, ipy, h, eta2, x, y, lam_v, lam_c):
    """Add sum W, sum r^2 dW/dr / r and sum r^4 (dW/dr)/r/(r^2 + eta^2) over the listed neighbours of a."""
    s, mv, mc = acc
    for k in range(cnt[a]):
        b, rx, ry, r2 = listed_pair(a, k, nbr, xa, ya, x, y, grid, ipx, ipy)
        s, mv, mc, _ = _add_kernel_moments(s, mv, mc, r2, h, eta2, lam_v, lam_c)
    return s, mv, mc


@njit(parallel=True, cache=True, fastmath=True)
def density_summation(grid, ipx, ipy, h, x, y, m, nbr, cnt, wx, wy, wnbr, wcnt, rho, lam_v, lam_c):
    """Kernel sums: rho_a = m_a sum_b W_ab (own mass, over fluid and dummies, self
    included), and the Laplacian renormalisation factors of :mod:`.laplacian`
    (``lam_v`` for viscosity, ``lam_c`` for conduction) where those arrays are given.
    """
    eta2 = ETA2 * h * h
    w0 = w(0.0, h)
    for a in prange(x.size):
        acc = _kernel_sums((w0, 0.0, 0.0), a, nbr, cnt, x[a], y[a], grid, ipx, ipy, h, eta2,
                           x, y, lam_v, lam_c)
        if wx is not None:
            acc = _kernel_sums(acc, a, wnbr, wcnt, x[a], y[a], grid, ipx, ipy, h, eta2,
                               wx, wy, lam_v, lam_c)
        s, mv, mc = acc
        if rho is not None:
            rho[a] = m[a] * s
        if lam_v is not None:
            lam_v[a] = laplacian_factor(s, mv)
        if lam_c is not None:
            lam_c[a] = laplacian_factor(s, mc)


@njit(parallel=True, cache=True, fastmath=True)
def equation_of_state(rho, m, rho0, c0, p_b, p, vol):
    """p_a from rho_a (linear EOS), and the particle volume V_a = m_a / rho_a."""
    for a in prange(rho.size):
        p[a] = eos(rho[a], rho0, c0, p_b)
        vol[a] = m[a] / rho[a]


@njit(parallel=True, cache=True, fastmath=True)
def update_dummies(grid, h, rho0, c0, p_b,
                   x, y, rho, p, u, v, T, bx, by, start,
                   wx, wy, wm, wmx, wmy, wu_wall, wv_wall, wT_wall,
                   wp, wrho, wvol, wu, wv, wT):
    """The wall condition (:mod:`.effects.walls`) on every dummy particle.

    Pressure (and so density) only when the fluid has pressure (``p``), from
    the fluid around the dummy (Adami et al. 2012); ghost velocity (``wu``,
    no-slip walls) and ghost temperature (``wT_wall``, fixed-temperature
    walls) from the fluid around the dummy's mirror point (``wmx``, ``wmy``).
    """
    support2 = 4.0 * h * h
    for d in prange(wx.size):
        if p is not None:
            ix, iy = home_cell(wx[d], wy[d], grid)
            sw = 0.0
            spw = 0.0
            sbr = 0.0
            for dj in range(-1, 2):
                for di in range(-1, 2):
                    c, sx, sy = neighbour_cell(ix, iy, di, dj, grid)
                    if c < 0:
                        continue
                    for f in range(start[c], start[c + 1]):
                        rx = wx[d] - x[f] - sx
                        ry = wy[d] - y[f] - sy
                        r2 = rx * rx + ry * ry
                        if r2 >= support2:
                            continue
                        wdf = w(r2, h)
                        sw += wdf
                        spw += p[f] * wdf
                        if bx is not None:
                            sbr += rho[f] * (bx[f] * rx + by[f] * ry) * wdf
            pd = wall_pressure(spw, sbr, sw, p_b)
            wp[d] = pd
            wrho[d] = inverse_eos(pd, rho0, c0, p_b)
            wvol[d] = wm[d] / wrho[d]
        if wu is not None or wT_wall is not None:
            ix, iy = home_cell(wmx[d], wmy[d], grid)
            m0 = 0.0
            mx = 0.0
            my = 0.0
            mxx = 0.0
            mxy = 0.0
            myy = 0.0
            fu0 = 0.0
            fux = 0.0
            fuy = 0.0
            fv0 = 0.0
            fvx = 0.0
            fvy = 0.0
            ft0 = 0.0
            ftx = 0.0
            fty = 0.0
            for dj in range(-1, 2):
                for di in range(-1, 2):
                    c, sx, sy = neighbour_cell(ix, iy, di, dj, grid)
                    if c < 0:
                        continue
                    for f in range(start[c], start[c + 1]):
                        rx = x[f] + sx - wmx[d]
                        ry = y[f] + sy - wmy[d]
                        r2 = rx * rx + ry * ry
                        if r2 >= support2:
                            continue
                        wdf = w(r2, h)
                        m0 += wdf
                        mx += wdf * rx
                        my += wdf * ry
                        mxx += wdf * rx * rx
                        mxy += wdf * rx * ry
                        myy += wdf * ry * ry
                        if wu is not None:
                            fu0 += wdf * u[f]
                            fux += wdf * u[f] * rx
                            fuy += wdf * u[f] * ry
                            fv0 += wdf * v[f]
                            fvx += wdf * v[f] * rx
                            fvy += wdf * v[f] * ry
                        if wT_wall is not None:
                            ft0 += wdf * T[f]
                            ftx += wdf * T[f] * rx
                            fty += wdf * T[f] * ry
            if wu is not None:
                wu[d] = ghost_value(wu_wall[d], mls_linear(m0, mx, my, mxx, mxy, myy, fu0, fux, fuy, wu_wall[d]))
                wv[d] = ghost_value(wv_wall[d], mls_linear(m0, mx, my, mxx, mxy, myy, fv0, fvx, fvy, wv_wall[d]))
            if wT_wall is not None:
                wT[d] = ghost_value(wT_wall[d], mls_linear(m0, mx, my, mxx, mxy, myy, ft0, ftx, fty, wT_wall[d]))


@njit(inline="always", cache=True)
def _gather_divergence(acc, a, nbr, cnt, xa, ya, grid, ipx, ipy, h, eta2, rho_a, u_a, v_a,
                       x, y, vol, rho, u, v, delta_hc0, kgc, lam_v, lam_c):
    """Add the continuity terms of particle a with its listed neighbours in one source
    set to the 11 sums in ``acc``: drho/dt (all of it, or with ``kgc`` the
    diffusion part only), with ``kgc`` the uncorrected grad u, grad v and the
    moment matrix of :mod:`.gradient_correction`, and the kernel sums of the
    Laplacian factors (as :func:`_kernel_sums`) where ``lam_v``/``lam_c`` are given."""
    dr, g00, g01, g10, g11, mxx, mxy, myy, sw, mv, mc = acc
    for j in range(cnt[a]):
        b, rx, ry, r2 = listed_pair(a, j, nbr, xa, ya, x, y, grid, ipx, ipy)
        if lam_v is not None or lam_c is not None:
            sw, mv, mc, dwr = _add_kernel_moments(sw, mv, mc, r2, h, eta2, lam_v, lam_c)
        else:
            dwr = dw_over_r(r2, h)
        vb = vol[b]
        if kgc is None:
            dr += continuity_pair(rho_a, rho[b], vb, u_a - u[b], v_a - v[b], rx, ry, dwr, delta_hc0)
        else:
            dr += density_diffusion_pair(rho_a, rho[b], vb, dwr, delta_hc0)
            gx = vb * rx * dwr
            gy = vb * ry * dwr
            du = u[b] - u_a
            dv = v[b] - v_a
            g00 += du * gx
            g01 += du * gy
            g10 += dv * gx
            g11 += dv * gy
            m0, m1, m2 = moment_pair(vb, rx, ry, dwr)
            mxx += m0
            mxy += m1
            myy += m2
    return dr, g00, g01, g10, g11, mxx, mxy, myy, sw, mv, mc


@njit(parallel=True, cache=True, fastmath=True)
def density_rate(grid, ipx, ipy, h, delta_hc0, x, y, vol, rho, u, v, nbr, cnt,
                 wx, wy, wvol, wrho, wu, wv, wnbr, wcnt, drho, kgc, lam_v, lam_c):
    """drho/dt of every fluid particle by the continuity equation (:mod:`.effects.continuity`),
    over fluid and dummy neighbours; with ``kgc`` the divergence is kernel-gradient corrected.
    Where ``lam_v``/``lam_c`` are given it also sets the Laplacian factors, as
    :func:`density_summation` does, so that a continuity step needs no summation pass."""
    eta2 = ETA2 * h * h
    w0 = w(0.0, h)
    for a in prange(x.size):
        acc = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, w0, 0.0, 0.0)
        acc = _gather_divergence(acc, a, nbr, cnt, x[a], y[a], grid, ipx, ipy, h, eta2, rho[a], u[a], v[a],
                                 x, y, vol, rho, u, v, delta_hc0, kgc, lam_v, lam_c)
        if wx is not None:
            acc = _gather_divergence(acc, a, wnbr, wcnt, x[a], y[a], grid, ipx, ipy, h, eta2, rho[a], u[a], v[a],
                                     wx, wy, wvol, wrho, wu, wv, delta_hc0, kgc, lam_v, lam_c)
        dr, g00, g01, g10, g11, mxx, mxy, myy, sw, mv, mc = acc
        if lam_v is not None:
            lam_v[a] = laplacian_factor(sw, mv)
        if lam_c is not None:
            lam_c[a] = laplacian_factor(sw, mc)
        if kgc is not None:
            dudx, _ = corrected(g00, g01, mxx, mxy, myy)
            _, dvdy = corrected(g10, g11, mxx, mxy, myy)
            dr -= rho[a] * (dudx + dvdy)
        drho[a] = dr


@njit(inline="always", cache=True)
def _pair(h, rx, ry, r2, dwr, va, rho_a, p_a, u_a, v_a, t_a, k_a, lv, lc,
          b, vol, rho, p, u, v, T, k, eta, kgc):
    """All pair terms of (a, b), b indexing the neighbour arrays given.

    Returns (m_a dv_a/dt x, y; m_a c_p dT_a/dt). ``p``, ``eta`` and ``T`` are
    ``None`` for a disabled effect (pruned at compile time); ``kgc`` not
    ``None``: the corrected pressure gradient, summed apart by the caller.
    ``lv``, ``lc``: the pair's Laplacian factors (:mod:`.laplacian`) for
    viscosity and conduction.
    """
    vb = vol[b]
    fx = 0.0
    fy = 0.0
    q = 0.0
    if p is not None:
        if kgc is None:
            s = pressure_pair(va * va, vb * vb, rho_a, rho[b], p_a, p[b], dwr)
            fx += s * rx
            fy += s * ry
    if eta is not None:
        s = lv * viscous_pair(va * va, vb * vb, eta, dwr)
        fx += s * (u_a - u[b])
        fy += s * (v_a - v[b])
    if T is not None:
        q += lc * conduction_pair(va, vb, k_a, k[b], t_a, T[b], r2, dwr, h)
    return fx, fy, q


@njit(inline="always", cache=True)
def _shift_pair(h, rx, ry, r2, dwr, u_a, v_a, t_a, rho_a, b, vol, u, v, T, rho, grho, inv_w_dx):
    """Shifting terms of (a, b): concentration gradient and grad u, grad v, grad T and
    (continuity density, ``grho`` given) grad rho pieces."""
    vb = vol[b]
    gx = vb * rx * dwr
    gy = vb * ry * dwr
    s = shift_weight(w(r2, h), inv_w_dx)
    du = u[b] - u_a
    dv = v[b] - v_a
    dt_ = 0.0
    if T is not None:
        dt_ = T[b] - t_a
    dp = 0.0
    if grho is not None:
        dp = rho[b] - rho_a
    return s * gx, s * gy, du * gx, du * gy, dv * gx, dv * gy, dt_ * gx, dt_ * gy, dp * gx, dp * gy


@njit(inline="always", cache=True)
def _gather_rates(acc, a, nbr, cnt, xa, ya, grid, ipx, ipy, h, own,
                  x, y, vol, rho, p, u, v, T, k, lam_v, lam_c, eta, gc, grho, inv_w_dx, kgc):
    """Add the pair terms of particle a with its listed neighbours in one source set
    (fluid, or walls with ``lam_v = lam_c = None``) to the 18 sums in ``acc``: force,
    heat, the shifting gradients and, with ``kgc``, the uncorrected pressure
    gradient and the moment matrix of :mod:`.gradient_correction`.

    ``own`` holds particle a's values (V, rho, p, u, v, T, k, lambda_v, lambda_c);
    (at most 30 arguments: a longer call compiles to CALL_FUNCTION_EX, which Numba
    cannot inline).
    """
    va, rho_a, p_a, u_a, v_a, t_a, k_a, lv_a, lc_a = own
    fx, fy, q, c0x, c0y, g00, g01, g10, g11, g20, g21, g30, g31, gpx, gpy, mxx, mxy, myy = acc
    for j in range(cnt[a]):
        b, rx, ry, r2 = listed_pair(a, j, nbr, xa, ya, x, y, grid, ipx, ipy)
        lv = lv_a
        lc = lc_a
        if lam_v is not None:
            lv = 0.5 * (lv_a + lam_v[b])
        if lam_c is not None:
            lc = 0.5 * (lc_a + lam_c[b])
        dwr = dw_over_r(r2, h)
        gx, gy, gq = _pair(h, rx, ry, r2, dwr, va, rho_a, p_a, u_a, v_a, t_a, k_a, lv, lc,
                           b, vol, rho, p, u, v, T, k, eta, kgc)
        if kgc is not None:
            s = pressure_difference_pair(vol[b], p_a, p[b], dwr)
            gpx += s * rx
            gpy += s * ry
            m0, m1, m2 = moment_pair(vol[b], rx, ry, dwr)
            mxx += m0
            mxy += m1
            myy += m2
        fx += gx
        fy += gy
        q += gq
        if gc is not None:
            s0, s1, s2, s3, s4, s5, s6, s7, s8, s9 = _shift_pair(h, rx, ry, r2, dwr, u_a, v_a, t_a, rho_a, b,
                                                                 vol, u, v, T, rho, grho, inv_w_dx)
            c0x += s0
            c0y += s1
            g00 += s2
            g01 += s3
            g10 += s4
            g11 += s5
            g20 += s6
            g21 += s7
            g30 += s8
            g31 += s9
    return fx, fy, q, c0x, c0y, g00, g01, g10, g11, g20, g21, g30, g31, gpx, gpy, mxx, mxy, myy


@njit(parallel=True, cache=True, fastmath=True)
def fluid_rates(grid, ipx, ipy, h, eta,
                x, y, m, vol, rho, p, u, v, T, k, bx, by, nbr, cnt,
                wx, wy, wvol, wrho, wp, wu, wv, wT, wk, wnbr, wcnt,
                ax, ay, dT, inv_w_dx, gc, gu, gv, gT, grho, lam_v, lam_c, kgc):
    """Rates of every fluid particle from the effects whose arrays are present.

    ``p`` present: pressure force (:mod:`.effects.pressure`); ``eta``: viscosity;
    ``T``: conduction; ``bx``: body force;
    ``wx``: walls (dummy particles as neighbours, with the values the wall
    condition gave them); ``gc`` present: the particle-shifting gradients
    (:mod:`.shifting`) of concentration, u, v, T and (``grho``) rho; ``kgc`` not ``None``: the
    corrected pressure gradient (:mod:`.gradient_correction`) in place of the
    conservative pressure force.
    """
    for a in prange(x.size):
        m_a = m[a]
        va = vol[a]
        rho_a = rho[a]
        p_a = 0.0
        u_a = 0.0
        v_a = 0.0
        t_a = 0.0
        k_a = 0.0
        if p is not None:
            p_a = p[a]
            u_a = u[a]
            v_a = v[a]
        if T is not None:
            t_a = T[a]
            k_a = k[a]
        lv_a = 1.0
        lc_a = 1.0
        if lam_v is not None:
            lv_a = lam_v[a]
        if lam_c is not None:
            lc_a = lam_c[a]
        own = (va, rho_a, p_a, u_a, v_a, t_a, k_a, lv_a, lc_a)
        acc = (0.0,) * 18
        acc = _gather_rates(acc, a, nbr, cnt, x[a], y[a], grid, ipx, ipy, h, own,
                            x, y, vol, rho, p, u, v, T, k, lam_v, lam_c, eta, gc, grho, inv_w_dx, kgc)
        if wx is not None:
            acc = _gather_rates(acc, a, wnbr, wcnt, x[a], y[a], grid, ipx, ipy, h, own,
                                wx, wy, wvol, wrho, wp, wu, wv, wT, wk, None, None, eta, gc, grho,
                                inv_w_dx, kgc)
        fx, fy, q, c0x, c0y, g00, g01, g10, g11, g20, g21, g30, g31, gpx, gpy, mxx, mxy, myy = acc
        if kgc is not None:
            gpx, gpy = corrected(gpx, gpy, mxx, mxy, myy)
            fx -= va * gpx
            fy -= va * gpy
        if p is not None:
            if bx is not None:
                fx += m_a * bx[a]
                fy += m_a * by[a]
            ax[a] = fx / m_a
            ay[a] = fy / m_a
        if T is not None:
            dT[a] = q / m_a
        if gc is not None:
            gc[a, 0] = c0x
            gc[a, 1] = c0y
            gu[a, 0] = g00
            gu[a, 1] = g01
            gv[a, 0] = g10
            gv[a, 1] = g11
            if gT is not None:
                gT[a, 0] = g20
                gT[a, 1] = g21
            if grho is not None:
                grho[a, 0] = g30
                grho[a, 1] = g31
