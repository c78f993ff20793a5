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
    pair += "".join(f"{'if' if i == 0 else 'elif'} s_side[b] == {i}:\n    q{i} += qwd\n" for i in range(len(SIDES)))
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
    present = set(np.unique(sim.walls.side).tolist())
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
