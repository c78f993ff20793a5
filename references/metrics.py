"""Benchmark quantities of a converged cavity solution (de Vahl Davis 1983 definitions).

All velocities are in kappa0/L units, lengths in L, temperatures as theta
with Delta theta = theta_hot - theta_cold.

* ``nu_hot``, ``nu_cold`` -- mean Nusselt numbers from the *discrete* wall
  fluxes of the energy equation, ``Nu = (1/H) sum_f k_f (theta_w - theta_P)/d_f A_f / Delta theta``
  (sign so that both are positive); conservation makes them equal at the
  steady state, so their difference measures the iteration error.
* ``nu_max``, ``nu_min`` (with ``y_nu_max``, ``y_nu_min``) -- extrema of the local
  hot-wall Nusselt number ``-k_w dtheta/dn / Delta theta``, the wall gradient
  taken second-order from the wall value and the first two cells; the
  maximum is refined by a parabola through the three largest neighbours and
  the values at the two corners are extrapolated quadratically.
* ``u_max`` (``y_u_max``) -- largest horizontal velocity on the vertical
  centreline x = Lx/2; ``v_max`` (``x_v_max``) -- largest vertical velocity on
  the horizontal mid-line y = Ly/2; both refined by a parabola through the
  discrete maximum and its neighbours.
* ``u_profile``, ``v_profile`` -- u(x=Lx/2, y) and v(x, y=Ly/2) at the same
  ``PROFILE_POINTS`` = 101 equally spaced points 0..1 of the respective wall-to-wall
  coordinate (bilinear interpolation of the cell values and wall values).
* ``T_profile`` -- theta(x, y=Ly/2) at the same points as ``v_profile``; the
  ends take the wall's temperature (fixed wall) or the next cell's (adiabatic
  wall), as the SPH probe's ``T_profile`` does.
* ``p_th_ratio`` -- p_th/p0 (1 in the Boussinesq mode).
"""
from __future__ import annotations

import numpy as np

PROFILE_POINTS = 101


def _parabola_peak(x, y, i):
    """Vertex of the parabola through (x[i-1..i+1], y[i-1..i+1]); falls back to the sample."""
    if i <= 0 or i >= len(x) - 1:
        return float(x[i]), float(y[i])
    c = np.polyfit(x[i - 1:i + 2], y[i - 1:i + 2], 2)
    if c[0] == 0.0:
        return float(x[i]), float(y[i])
    xv = -c[1] / (2 * c[0])
    if not (x[i - 1] <= xv <= x[i + 1]):
        return float(x[i]), float(y[i])
    return float(xv), float(np.polyval(c, xv))


def _wall_derivative(q_w, q1, q2, d1, d2):
    """d q/dn at the wall from the quadratic through (0, q_w), (d1, q1), (d2, q2)."""
    return (q1 - q_w) * d2 / (d1 * (d2 - d1)) - (q2 - q_w) * d1 / (d2 * (d2 - d1))


def _wall_strips(g, th2, side):
    """Wall-normal distances and the first two cell rows/columns next to ``side``, ordered along the wall."""
    if side == "left":
        return g.xc[0] - g.xe[0], g.xc[1] - g.xe[0], th2[:, 0], th2[:, 1], g.yc
    if side == "right":
        return g.xe[-1] - g.xc[-1], g.xe[-1] - g.xc[-2], th2[:, -1], th2[:, -2], g.yc
    if side == "bottom":
        return g.yc[0] - g.ye[0], g.yc[1] - g.ye[0], th2[0, :], th2[1, :], g.xc
    return g.ye[-1] - g.yc[-1], g.ye[-1] - g.yc[-2], th2[-1, :], th2[-2, :], g.xc


def wall_nusselt(solver, side: str, dtheta: float) -> float:
    """Mean Nusselt number from the discrete flux through wall ``side`` (into the fluid, / Delta theta)."""
    g = solver.grid
    mask = g.side[side]
    th = np.asarray(solver.theta)
    k = np.asarray(solver.cond)[mask]
    q = k * (solver.theta_wall[mask] - th[g.P[mask]]) / g.d[mask] * g.face_areas[mask]
    length = g.face_areas[mask].sum()
    return float(q.sum() / length / dtheta)


def local_nusselt(solver, side: str, dtheta: float):
    """Positions along the wall and the local Nusselt number -k_w dtheta/dn_in / Delta theta."""
    g = solver.grid
    th2 = g.to2d(np.asarray(solver.theta))
    d1, d2, q1, q2, s = _wall_strips(g, th2, side)
    w = solver.case.walls[side].temperature
    tw = 1.0 + 2.0 * solver.case.epsilon * w
    kw = float(solver.law.k(tw)) if solver.lowmach else 1.0
    return s, -kw * _wall_derivative(w, q1, q2, d1, d2) / dtheta


def _extended(g, q2, walls_value=0.0):
    """Cell field with the wall values added around it, and the coordinates of that array."""
    xs = np.concatenate(([g.xe[0]], g.xc, [g.xe[-1]]))
    ys = np.concatenate(([g.ye[0]], g.yc, [g.ye[-1]]))
    ext = np.full((g.ny + 2, g.nx + 2), float(walls_value))
    ext[1:-1, 1:-1] = q2
    return xs, ys, ext


def _theta_extended(solver):
    """theta with its wall values around it: the wall temperature of a fixed wall, the next cell's at an adiabatic one."""
    g, walls = solver.grid, solver.case.walls
    th2 = g.to2d(np.asarray(solver.theta))
    xs, ys, ext = _extended(g, th2)
    edges = {"left": (np.s_[1:-1, 0], th2[:, 0]), "right": (np.s_[1:-1, -1], th2[:, -1]),
             "bottom": (np.s_[0, 1:-1], th2[0, :]), "top": (np.s_[-1, 1:-1], th2[-1, :])}
    for side, (where, next_cells) in edges.items():
        w = walls[side]
        ext[where] = w.temperature if w.thermal == "fixed" else next_cells
    for i, j in ((0, 0), (0, -1), (-1, 0), (-1, -1)):     # a corner: the mean of its two edge neighbours
        ext[i, j] = 0.5 * (ext[i, j - 1 if j else 1] + ext[i - 1 if i else 1, j])
    return xs, ys, ext


def _line(xs, ys, ext, x=None, y=None):
    """Values on the line x = const (over ys) or y = const (over xs), linear in the crossing direction."""
    if x is not None:
        j = np.clip(np.searchsorted(xs, x) - 1, 0, len(xs) - 2)
        t = (x - xs[j]) / (xs[j + 1] - xs[j])
        return ys, (1 - t) * ext[:, j] + t * ext[:, j + 1]
    i = np.clip(np.searchsorted(ys, y) - 1, 0, len(ys) - 2)
    t = (y - ys[i]) / (ys[i + 1] - ys[i])
    return xs, (1 - t) * ext[i, :] + t * ext[i + 1, :]


def compute(solver) -> dict:
    """All metrics of the module docstring for a (converged) ``CavitySolver``."""
    g, c = solver.grid, solver.case
    fixed = {s: w.temperature for s, w in c.walls.items() if w.thermal == "fixed"}
    hot, cold = max(fixed, key=fixed.get), min(fixed, key=fixed.get)
    dtheta = fixed[hot] - fixed[cold]
    lx, ly = g.xe[-1], g.ye[-1]

    xs, ys, U = _extended(g, g.to2d(np.asarray(solver.u)))
    _, _, V = _extended(g, g.to2d(np.asarray(solver.v)))
    yline, u_c = _line(xs, ys, U, x=0.5 * lx)
    xline, v_c = _line(xs, ys, V, y=0.5 * ly)
    y_u, u_max = _parabola_peak(yline, u_c, int(np.argmax(u_c)))
    x_v, v_max = _parabola_peak(xline, v_c, int(np.argmax(v_c)))
    pts = np.linspace(0.0, 1.0, PROFILE_POINTS)
    u_prof = np.interp(pts * ly, yline, u_c)
    v_prof = np.interp(pts * lx, xline, v_c)
    xline_t, t_c = _line(*_theta_extended(solver), y=0.5 * ly)
    t_prof = np.interp(pts * lx, xline_t, t_c)

    s, nu_loc = local_nusselt(solver, hot, dtheta)
    y_nmax, nu_max = _parabola_peak(s, nu_loc, int(np.argmax(nu_loc)))
    end = ly if hot in ("left", "right") else lx
    ends = [(0.0, float(np.polyval(np.polyfit(s[:3], nu_loc[:3], 2), 0.0))),
            (end, float(np.polyval(np.polyfit(s[-3:], nu_loc[-3:], 2), end)))]
    candidates = list(zip(s.tolist(), nu_loc.tolist())) + ends
    y_nmin, nu_min = min(candidates, key=lambda t: t[1])

    return {
        "nu_hot": wall_nusselt(solver, hot, dtheta),
        "nu_cold": -wall_nusselt(solver, cold, dtheta),
        "u_max": u_max, "y_u_max": y_u,
        "v_max": v_max, "x_v_max": x_v,
        "nu_max": nu_max, "y_nu_max": y_nmax,
        "nu_min": nu_min, "y_nu_min": y_nmin,
        "p_th_ratio": float(solver.p_th),
        "profile_points": pts.tolist(),
        "u_profile": u_prof.tolist(),
        "v_profile": v_prof.tolist(),
        "T_profile": t_prof.tolist(),
        "profiles_note": f"u on x = {0.5 * lx:g} at y = profile_points*{ly:g}; "
                         f"v and theta on y = {0.5 * ly:g} at x = profile_points*{lx:g}; {PROFILE_POINTS} points 0..1",
    }
