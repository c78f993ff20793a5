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

import re

import numpy as np

from sphv_common.schema import SIDES

from . import monitors
from .neighbours import NeighbourLists, sort_by_cell
from .probe import mls_fit, mls_quadratic


def _neighbour_factor(m) -> str:
    """The dummy-heat pass gathers from the fluid: the fluid particle's factor is the neighbour's."""
    return "s_lam_c[b]" if m.group(1) is None else f"s_lam_c[b, {m.group(1)}]"


def terms(cfg):
    """The per-side wall heat flux as a term of the ``wall_heat`` pass (thermal scenes with walls)."""
    from .assembly import Term
    if not (cfg.thermal and cfg.walls):
        return []
    from .laplacian import pair_factor, pair_imports
    lam = pair_factor(cfg, "lam_c")[1]
    pair = f"qwd = {lam}conduction_pair(d_vol, s_vol[b], d_k, s_k[b], d_T, s_T[b], r2, dwr, hab)\n"
    pair += "".join(f"{'if' if i == 0 else 'elif'} s_heat_side[b] == {i}:\n    q{i} += qwd\n" for i in range(len(SIDES)))
    finish = "".join(f"t_qwall[a, {i}] = q{i}\n" for i in range(len(SIDES)))
    own = re.sub(r"d_lam_c(?:\[(\d)\])?", _neighbour_factor, lam)
    by_dummy = f"qd += {own}conduction_pair(s_vol[b], d_vol, s_k[b], d_k, s_T[b], d_T, r2, dwr, hab)\n"
    return [Term("wall heat flux per side", "wall_heat", "Q_s = sum_a sum_(d in s) lambda_a q_ad",
                 acc={f"q{i}": "0.0" for i in range(len(SIDES))}, pair={"walls": pair}, finish=finish,
                 imports={"sph_core.effects.conduction": "conduction_pair", **pair_imports(cfg)}),
            Term("heat per dummy", "dummy_heat", "q_d = sum_a lambda_a q_ad", acc={"qd": "0.0"},
                 pair={"fluid": by_dummy}, finish="t_qd[a] = qd\n",
                 imports={"sph_core.effects.conduction": "conduction_pair", **pair_imports(cfg)})]


def wall_heat(sim) -> dict[str, float]:
    """Heat per unit time passed into the fluid by each wall side, by side name (walls of thermal scenes).

    Taken at the force evaluation of the step just made when the runner asked for it
    (``sim.measure_heat``; :meth:`.simulation.Simulation.evaluate` keeps it), so that it is the
    heat the step applied: after the evaluation the second half-kick and the shift move T and the
    particles, and the wall-fluid pairs taken then, with the evaluation's neighbour lists and ghost
    values, are not those the energy equation used (in the non-Boussinesq cavity at epsilon 0.6 the
    sampled walls passed 3.3e-4 net while the heat content stayed flat to 1e-5). Otherwise
    (between steps, in tests) from the present arrays."""
    if "wall_heat" not in sim.passes:
        return {}
    if sim.heat_at_evaluation is not None:
        return dict(sim.heat_at_evaluation[0])
    return wall_heat_now(sim)


def wall_heat_now(sim) -> dict[str, float]:
    """:func:`wall_heat` from the arrays as they are now."""
    sim._call("wall_heat")
    sums = sim.fluid.qwall.sum(axis=0)
    present = set(np.unique(sim.walls.heat_side).tolist())
    return {side: float(sums[i]) for i, side in enumerate(SIDES) if i in present}


def dummy_heat(sim) -> np.ndarray:
    """The heat per unit time each dummy passes into the fluid, q_d = sum_a lambda_a q_ad: the
    wall-fluid pair terms of :func:`wall_heat` gathered on the dummy's side of the pair (taken at
    the evaluation as :func:`wall_heat` is)."""
    if sim.heat_at_evaluation is not None:
        return sim.heat_at_evaluation[1]
    return dummy_heat_now(sim)


def dummy_heat_now(sim) -> np.ndarray:
    """:func:`dummy_heat` from the arrays as they are now."""
    sim._call("dummy_heat")
    return sim.walls.qd


def totals(sim) -> dict[str, float]:
    """Kinetic energy sum m |u|^2 / 2, heat sum m c_p T (c_p = 1) and mass sum m."""
    f = sim.fluid
    out = {"mass": float(np.sum(f.m))}
    if f.u is not None:
        out["kinetic_energy"] = float(np.sum(0.5 * f.m * (f.u * f.u + f.v * f.v)))
    if f.T is not None:
        out["heat"] = float(np.sum(f.m * f.T))
    return out


OPPOSITE = {"left": "right", "right": "left", "bottom": "top", "top": "bottom"}


def heat_moment(sim) -> float | None:
    """The heat's first moment about the mid-plane between a hot and a cold wall,
    M = sum_a m_a T_a (s_a - 1/2), with s_a the particle's distance from the hot wall over the
    wall-to-wall distance (0 at the hot wall, 1 at the cold one); None unless two opposite walls are
    held at different fixed temperatures. Its rate is the planes' mean heat flux less the mean of
    the two walls' (:func:`.monitors.steady`); taken about the mid-plane, a change of the heat
    content spread evenly between the walls does not move it."""
    f = sim.fluid
    if f.T is None or sim.scene.get("case") != "cavity":
        return None
    dom = sim.scene["domain"]
    fixed = [s for s in SIDES if dom[s]["kind"] == "wall" and dom[s].get("thermal") == "fixed"]
    if len(fixed) < 2:
        return None
    hot, cold = _hot_and_cold(sim.scene)
    if OPPOSITE[hot] != cold or dom[hot]["temperature"] == dom[cold]["temperature"]:
        return None
    lx, ly = sim.layout.size
    s = {"left": f.x / lx, "right": 1.0 - f.x / lx, "bottom": f.y / ly, "top": 1.0 - f.y / ly}[hot]
    return float(np.sum(f.m * f.T * (s - 0.5)))


def sample(sim, px, py, names) -> dict[str, np.ndarray]:
    """The fluid fields ``names`` at the points (px, py), by the MLS probe (NaN where no fluid is near):
    the same fit as the wall condition's, linear, or quadratic with ``numerics.wall_image = "quadratic"``
    (exact for quadratic fields; the linear fit smooths a profile by about f'' times the kernel's second
    moment, and one-sidedly beside a wall, ``python -m verification.probe_bias``)."""
    f = sim.fluid
    px, py = np.asarray(px, dtype=float), np.asarray(py, dtype=float)
    order, start = sort_by_cell(px, py, sim.grid)
    lists = NeighbourLists(px.size, sim.fluid_nbrs.nbr.shape[1])
    lists.build(sim.grid, 2.0 * sim.h_max(), (px[order], py[order], start, None), (f.x, f.y, sim.start, f.h), False)
    fields = np.stack([getattr(f, n) for n in names])
    out = np.empty((len(names), px.size))
    fallback = np.full((len(names), px.size), np.nan)
    geom = (sim.grid_params, sim.ipx, sim.ipy, sim.params.h)
    if sim.scene["numerics"]["wall_image"] == "quadratic":
        both = np.empty((2,) + out.shape)
        mls_quadratic(px[order], py[order], np.zeros((px.size, 2)), (lists.nbr, lists.cnt), f.x, f.y, f.h, fields,
                      fallback, geom, both)
        out = both[0]
    else:
        mls_fit(px[order], py[order], lists.nbr, lists.cnt, f.x, f.y, f.h, fields, fallback, geom, out)
    values = np.empty_like(out)
    values[:, order] = out
    return dict(zip(names, values))


PROFILE_POINTS = 101
"""Samples of a centreline profile, 0..1 of the wall-to-wall coordinate (the FiPy result's points)."""


def cavity_probes(sim) -> dict[str, np.ndarray]:
    """The time-varying data of a differentially heated cavity's metrics, as float arrays.

    ``wall_heat_SIDE`` per wall side; ``hot_rows_heat``, the hot wall's heat per
    row of its dummies (the local Nusselt number); u(y) on x = Lx/2, v(x) and T(x) on
    y = Ly/2 at PROFILE_POINTS points (``u_profile``, ``v_profile``,
    ``T_profile``); and ``midplane_heat``, the heat flux through the mid-plane
    between the hot and the cold wall, integrated along it: sum over the line of
    (u_n theta - kappa dtheta/dn) dl, u_n and dtheta/dn along the hot-to-cold
    direction, the derivative a central difference over one spacing. Where the
    rest density follows temperature the convective part carries the density and
    the conductive part the conductivity, (rho*/rho0) u_n theta - kappa0 (k/k0) dtheta/dn.
    """
    P = sim.params
    lx, ly = sim.layout.size
    hot, _ = _hot_and_cold(sim.scene)
    s = np.linspace(0.0, 1.0, PROFILE_POINTS)
    u_line = sample(sim, np.full_like(s, 0.5 * lx), s * ly, ["u"])["u"]
    mid = sample(sim, s * lx, np.full_like(s, 0.5 * ly), ["v", "T"])
    heat = wall_heat(sim)
    # the local Nusselt number: the heat of the hot wall's dummies, by the row of the dummy (fixed on
    # the lattice; a corner's dummies go to the end row), not of the fluid particle they heat, whose
    # rows hold an uneven count of particles where the flow has disordered them
    w = sim.walls
    mine = w.heat_side == SIDES.index(hot)
    along = (w.y if hot in ("left", "right") else w.x)[mine]
    n_rows = int(round((ly if hot in ("left", "right") else lx) / P.dx))
    rows = np.clip(np.floor(along / P.dx).astype(int), 0, n_rows - 1)
    q_rows = np.bincount(rows, weights=dummy_heat(sim)[mine], minlength=n_rows)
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
    variable = sim.fluid.rho_rest is not None
    at = sample(sim, *pts, [normal, "T"] + (["rho_rest", "k"] if variable else []))
    grad = (sample(sim, *plus, ["T"])["T"] - sample(sim, *minus, ["T"])["T"]) / (2.0 * P.dx)
    if variable:
        flux = sign * (at["rho_rest"] / P.rho0 * at[normal] * at["T"] - P.kappa * at["k"] / P.k * grad)
    else:
        flux = sign * (at[normal] * at["T"] - P.kappa * grad)
    out = {f"wall_heat_{k}": np.array([q]) for k, q in heat.items()}
    out.update({"hot_rows_heat": q_rows.astype(float), "u_profile": u_line, "v_profile": mid["v"],
                "T_profile": mid["T"], "midplane_heat": np.array([_trapezoid(flux, t * length)])})
    return out


def _hot_and_cold(scene):
    dom = scene["domain"]
    fixed = {s: dom[s]["temperature"] for s in SIDES if dom[s]["kind"] == "wall" and dom[s]["thermal"] == "fixed"}
    return max(fixed, key=fixed.get), min(fixed, key=fixed.get)


def record_probes(sim, window: float) -> None:
    """Append :func:`cavity_probes` at the present time to ``sim.samples`` and drop the samples
    older than ``window`` time units (the averaging window of ``run.average_window``)."""
    probes = cavity_probes(sim)
    store = sim.samples
    store.setdefault("t", []).append(np.array([sim.t]))
    for k, v in probes.items():
        store.setdefault(k, []).append(v)
    keep = [i for i, t in enumerate(store["t"]) if t[0] >= sim.t - window * (1 + 1e-9)]
    for k in store:
        store[k] = [store[k][i] for i in keep]


def cavity(sim, averaged: bool = False) -> dict:
    """The raw data of a differentially heated cavity's metrics (converted by ``verification.metrics``).

    The probes of :func:`cavity_probes`, at the present state or, with
    ``averaged``, their mean over the samples kept by :func:`record_probes`
    (a steady state's fields are the time mean; the particles' velocities carry
    noise of the acoustic and shifting motions about it, and an extremum read
    from one state is biased by it); and the particles' volume fraction
    V / dx^2 at rest (1 / (sigma dx^2), sigma the lattice's kernel sum: the
    volumes of summation density tile that fraction of the domain, and every
    discrete flux carries it).
    """
    P = sim.params
    hot, cold = _hot_and_cold(sim.scene)
    dom = sim.scene["domain"]
    if averaged and sim.samples.get("t"):
        probes = {k: np.mean(np.stack(v), axis=0) for k, v in sim.samples.items() if k != "t"}
        times = [float(t[0]) for t in sim.samples["t"]]
        average = {"samples": len(times), "from_t": times[0], "to_t": times[-1]}
    else:
        probes, average = cavity_probes(sim), {"samples": 0, "from_t": sim.t, "to_t": sim.t}
    heat = {k[len("wall_heat_"):]: float(v[0]) for k, v in probes.items() if k.startswith("wall_heat_")}
    return {
        "hot": hot, "cold": cold, "dtheta": dom[hot]["temperature"] - dom[cold]["temperature"],
        "k": P.k, "kappa": P.kappa, "wall_heat": heat,
        "hot_rows_heat": probes["hot_rows_heat"].tolist(), "dx": P.dx,
        "profile_points": np.linspace(0.0, 1.0, PROFILE_POINTS).tolist(), "u_profile": probes["u_profile"].tolist(),
        "v_profile": probes["v_profile"].tolist(), "T_profile": probes["T_profile"].tolist(),
        "midplane_heat": float(probes["midplane_heat"][0]), "size": list(sim.layout.size),
        "volume_fraction": sim.lattice_volume / (P.dx * P.dx), "average": average,
    }


def neighbour_counts(sim) -> dict:
    """Fluid and wall neighbours of each fluid particle in the last neighbour search: min, mean, max."""
    n = sim.fluid.n
    counts = sim.fluid_nbrs.cnt[:n] + (sim.wall_nbrs.cnt[:n] if sim.wall_nbrs is not None else 0)
    return {"min": int(counts.min()), "mean": float(counts.mean()), "max": int(counts.max())}


def variable_density(sim) -> dict:
    """The checks of a rest density that follows temperature (:mod:`.effects.variable_density`):
    ``p_th_ratio``, ``max_density_error``
    max |rho_a / rho*_a - 1|, the neighbour counts (fluid and wall neighbours of each fluid
    particle: min, mean, max) and ``mass_drift`` |sum m - M0| / M0 (M0 the masses set at t = 0)."""
    f = sim.fluid
    return {"p_th_ratio": sim.p_th_ratio,
            "max_density_error": float(np.max(monitors.density_error(sim)[0])),
            "neighbours": neighbour_counts(sim),
            "mass_drift": abs(float(np.sum(f.m)) - sim.initial_mass) / sim.initial_mass}


_trapezoid = getattr(np, "trapezoid", None) or np.trapz   # numpy < 2 names it trapz
