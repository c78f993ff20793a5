"""Diagnostics: stages outside the hot loop, run when the runner asks (outputs, monitors).

* :func:`wall_heat` -- the heat each wall side passes into the fluid,
  Q_s = sum_a sum_{d in side s} lambda_a q_ad, from the very pair term and
  Laplacian factor of the energy equation (:mod:`.effects.conduction`), in a
  pass of its own over the fluid-wall pairs. Since the fluid-fluid pair flux
  is antisymmetric, d/dt sum_a m_a c_p T_a = sum_s Q_s to round-off: a wall
  Nusselt number built on Q_s closes the energy balance by construction.
* :func:`totals` -- kinetic energy, heat content and mass, summed in a fixed
  order (numpy's pairwise sum over the cell-ordered arrays, which depend on the
  positions only), so the totals do not depend on the thread count.
* :func:`sample` -- fields at given points by the moving-least-squares probe
  (:mod:`.probe`), the same fit the wall condition uses.
"""
from __future__ import annotations

import numpy as np

from sphv_common.schema import SIDES

from .neighbours import NeighbourLists, sort_by_cell
from .probe import mls_fit


def terms(cfg):
    """The per-side wall heat flux as a term of the ``wall_heat`` pass (thermal scenes with walls)."""
    from .assembly import Term
    if not (cfg.thermal and cfg.walls):
        return []
    lam = "d_lam_c * " if cfg.renorm_conduction else ""
    pair = f"qwd = {lam}conduction_pair(d_vol, s_vol[b], d_k, s_k[b], d_T, s_T[b], r2, dwr, hab)\n"
    pair += "".join(f"{'if' if i == 0 else 'elif'} s_heat_side[b] == {i}:\n    q{i} += qwd\n" for i in range(len(SIDES)))
    finish = "".join(f"t_qwall[a, {i}] = q{i}\n" for i in range(len(SIDES)))
    return [Term("wall heat flux per side", "wall_heat", "Q_s = sum_a sum_(d in s) lambda_a q_ad",
                 acc={f"q{i}": "0.0" for i in range(len(SIDES))}, pair={"walls": pair}, finish=finish,
                 imports={"sph_core.effects.conduction": "conduction_pair"})]


def wall_heat(sim) -> dict[str, float]:
    """Heat per unit time passed into the fluid by each wall side, by side name (walls of thermal scenes)."""
    if "wall_heat" not in sim.passes:
        return {}
    sim._call("wall_heat")
    sums = sim.fluid.qwall.sum(axis=0)
    present = set(np.unique(sim.walls.heat_side).tolist())
    return {side: float(sums[i]) for i, side in enumerate(SIDES) if i in present}


def totals(sim) -> dict[str, float]:
    """Kinetic energy sum m |u|^2 / 2, heat sum m c_p T (c_p = 1) and mass sum m."""
    f = sim.fluid
    out = {"mass": float(np.sum(f.m))}
    if f.u is not None:
        out["kinetic_energy"] = float(np.sum(0.5 * f.m * (f.u * f.u + f.v * f.v)))
    if f.T is not None:
        out["heat"] = float(np.sum(f.m * f.T))
    return out


def sample(sim, px, py, names) -> dict[str, np.ndarray]:
    """The fluid fields ``names`` at the points (px, py), by the linear MLS probe (NaN where no fluid is near)."""
    f = sim.fluid
    px, py = np.asarray(px, dtype=float), np.asarray(py, dtype=float)
    order, start = sort_by_cell(px, py, sim.grid)
    lists = NeighbourLists(px.size, sim.fluid_nbrs.nbr.shape[1])
    lists.build(sim.grid, 2.0 * sim.h_max(), (px[order], py[order], start, None), (f.x, f.y, sim.start, f.h), False)
    fields = np.stack([getattr(f, n) for n in names])
    out = np.empty((len(names), px.size))
    mls_fit(px[order], py[order], lists.nbr, lists.cnt, f.x, f.y, f.h, fields,
            np.full((len(names), px.size), np.nan), (sim.grid_params, sim.ipx, sim.ipy, sim.params.h), out)
    values = np.empty_like(out)
    values[:, order] = out
    return dict(zip(names, values))


PROFILE_POINTS = 101
"""Samples of a centreline profile, 0..1 of the wall-to-wall coordinate (the FiPy result's points)."""


def cavity(sim) -> dict:
    """The raw data of a differentially heated cavity's metrics (converted by ``verification.metrics``).

    Wall heat per side; the hot wall's heat per particle row (local Nusselt
    number); the particles' volume fraction V / dx^2 at rest (1 / (sigma dx^2),
    sigma the lattice's kernel sum: the volumes of summation density tile that
    fraction of the domain, and every discrete flux carries it); u(y) on x = Lx/2, v(x) and T(x) on y = Ly/2 at PROFILE_POINTS
    points; and the heat flux through the mid-plane between the hot and the
    cold wall, integrated along it: sum over the line of (u_n theta - kappa
    dtheta/dn) dl, u_n and dtheta/dn along the hot-to-cold direction, the
    derivative a central difference over one spacing.
    """
    f, P = sim.fluid, sim.params
    lx, ly = sim.layout.size
    dom = sim.scene["domain"]
    fixed = {s: dom[s]["temperature"] for s in SIDES if dom[s]["kind"] == "wall" and dom[s]["thermal"] == "fixed"}
    hot, cold = max(fixed, key=fixed.get), min(fixed, key=fixed.get)
    s = np.linspace(0.0, 1.0, PROFILE_POINTS)
    u_line = sample(sim, np.full_like(s, 0.5 * lx), s * ly, ["u"])["u"]
    mid = sample(sim, s * lx, np.full_like(s, 0.5 * ly), ["v", "T"])
    heat = wall_heat(sim)   # fills the per-particle wall heat used for the local Nusselt number
    side = SIDES.index(hot)
    along = f.y if hot in ("left", "right") else f.x
    rows = np.rint(along / P.dx - 0.5).astype(int)
    q_rows = np.bincount(rows, weights=f.qwall[:, side], minlength=int(round((ly if hot in ("left", "right") else lx) / P.dx)))
    # mid-plane flux
    n = 2 * PROFILE_POINTS - 1
    t = np.linspace(0.0, 1.0, n)
    if hot in ("left", "right"):
        sign = 1.0 if hot == "left" else -1.0
        length, xm = ly, 0.5 * lx
        pts = (np.full(n, xm), t * ly)
        plus, minus = (pts[0] + P.dx, pts[1]), (pts[0] - P.dx, pts[1])
        normal = "u"
    else:
        sign = 1.0 if hot == "bottom" else -1.0
        length, ym = lx, 0.5 * ly
        pts = (t * lx, np.full(n, ym))
        plus, minus = (pts[0], pts[1] + P.dx), (pts[0], pts[1] - P.dx)
        normal = "v"
    at = sample(sim, *pts, [normal, "T"])
    grad = (sample(sim, *plus, ["T"])["T"] - sample(sim, *minus, ["T"])["T"]) / (2.0 * P.dx)
    flux = sign * (at[normal] * at["T"] - P.kappa * grad)
    return {
        "hot": hot, "cold": cold, "dtheta": fixed[hot] - fixed[cold], "k": P.k, "kappa": P.kappa,
        "wall_heat": heat,
        "hot_rows_heat": q_rows.tolist(), "dx": P.dx,
        "profile_points": s.tolist(), "u_profile": u_line.tolist(),
        "v_profile": mid["v"].tolist(), "T_profile": mid["T"].tolist(),
        "midplane_heat": float(_trapezoid(flux, t * length)), "size": [lx, ly],
        "volume_fraction": sim.lattice_volume / (P.dx * P.dx),
    }


_trapezoid = getattr(np, "trapezoid", None) or np.trapz   # numpy < 2 names it trapz
