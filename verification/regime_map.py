r"""The regime map: where the Boussinesq cavity departs from the low-Mach one, measured with FiPy.

For each property law and epsilon = (T_h - T_c)/(T_h + T_c) of a regime study
(``verification.suite_studies``) the deviation of a metric q is

.. math:: d_q(\varepsilon) = \frac{q_{\rm low\,Mach}(\varepsilon)}{q_{\rm Boussinesq}} - 1

with both solutions on the same grid at the same Ra and Pr (for the
thermodynamic pressure ratio, q_Boussinesq = 1, so d = p_th/p0 - 1). The
discretisation error of each solution is largely the same function of the
grid, so it cancels in the difference; the study's ``[[regime.check]]`` grids
measure how much is left (``checks``).

**Threshold.** The threshold epsilon of a level L (1 %, 2 %, 5 %) is the
smallest epsilon at which |d_q| reaches L. Between the two sweep points that
bracket it, |d_q| is taken as a power law C epsilon^p (the deviation of a
centro-symmetric cavity flow grows as epsilon for u_max and v_max and as
epsilon^2 for Nu and p_th, see ``verification.regime_gates``), i.e. linear
interpolation in (ln epsilon, ln |d_q|)::

    ln eps* = ln e1 + (ln L - ln d1) (ln e2 - ln e1) / (ln d2 - ln d1)

A level not reached by the largest epsilon gives ``kind = "above"`` (the
threshold is beyond the sweep), one already passed at the smallest gives
``"below"``; neither is extrapolated.

**Property effect.** The deviation of the Sutherland solution from the
constant-property one at the same epsilon isolates what the viscosity and
conductivity variation does. Its 1 % threshold epsilon_p, converted into the
relative variation of Sutherland's mu (and k = mu c_p/Pr) across [T_c, T_h],

.. math:: \delta_{\rm prop} = \frac{\mu(T_0(1+\varepsilon_p)) - \mu(T_0(1-\varepsilon_p))}{\mu(T_0)},

is the property variation that moves the most sensitive metric by 1 %: the
bound of the CoolProp checks (``verification.coolprop_checks``). It assumes
the flow responds to the relative variation of mu and k across the cavity,
not to T0 itself (first order in the variation).

**SPH side.** With ``[regime.sph]`` the same deviations and thresholds are computed from SPH
non-Boussinesq runs against an SPH Boussinesq run at one resolution (``sph``), and each SPH value is
set against FiPy's on the map's grid (``against_fipy``): whether the particle method finds the
Boussinesq model failing where the finite-volume one does. An SPH value carries the run-to-run scatter
of a particle method (about 0.4 % in nu_hot at 50 per side), so a deviation below that is not resolved.

**Ra sensitivity.** s_q = [q(Ra(1+s)) - q(Ra(1-s))] / (2 s q(Ra)) = d ln q / d ln Ra
from the Boussinesq solutions. A relative error delta_beta of the expansion
coefficient is the same relative error of Ra = g beta dT L^3/(nu kappa), so
delta_beta = L / max_q |s_q| moves the most sensitive metric by L.
"""
from __future__ import annotations

import math

from .gates import _metric, case_runs

RA_METRICS = ("nu_hot", "u_max", "v_max")
"""Metrics whose Ra sensitivity is measured (p_th/p0 is 1 in every Boussinesq solution)."""


def _value(run, metric):
    """The metric of a run that ended "ok", or None (no run, another status, not a finite number)."""
    v = _metric(run, metric) if run is not None and run.ok else None
    return v if v is not None and math.isfinite(v) else None


def _run_at(runs, case_id, grid):
    return next((r for r in case_runs(runs, case_id) if r.level == grid), None)


def crossing(epsilons: list[float], deviations: list[float | None], level: float) -> dict:
    """Threshold epsilon at which |deviation| first reaches ``level`` (the module docstring's interpolation).

    Returns ``{"epsilon", "Ga", "kind", "bracket"}``; ``kind`` is "interpolated", "below" (reached at the
    smallest epsilon: epsilon is that epsilon's upper bound), "above" (not reached: the largest epsilon is a
    lower bound) or "undetermined" (a missing value before the crossing).
    """
    pts = list(zip(epsilons, deviations))
    for i, (e, d) in enumerate(pts):
        if d is None:
            return {"epsilon": None, "Ga": None, "kind": "undetermined", "bracket": [pts[i - 1][0] if i else None, e]}
        if abs(d) >= level:
            if i == 0:
                return {"epsilon": e, "Ga": 2 * e, "kind": "below", "bracket": [None, e]}
            e1, d1 = pts[i - 1][0], abs(pts[i - 1][1])
            d2 = abs(d)
            if d1 > 0.0 and d2 > d1:
                x = math.log(e1) + (math.log(level) - math.log(d1)) * (math.log(e) - math.log(e1)) \
                    / (math.log(d2) - math.log(d1))
                eps = math.exp(x)
            else:                                   # a zero deviation: linear in epsilon
                eps = e1 + (level - d1) * (e - e1) / (d2 - d1)
            return {"epsilon": eps, "Ga": 2 * eps, "kind": "interpolated", "bracket": [e1, e]}
    return {"epsilon": epsilons[-1], "Ga": 2 * epsilons[-1], "kind": "above", "bracket": [epsilons[-1], None]}


def deviation_at(epsilons: list[float], deviations: list[float | None], eps: float) -> tuple[float | None, str]:
    """|deviation| at ``eps``, interpolated as the thresholds are (power law between the bracketing points).

    Returns (value, how): "measured", "interpolated", "below the sweep (scaled as epsilon^p of its first
    two points)" or "beyond the sweep" (value None).
    """
    pts = [(e, abs(d)) for e, d in zip(epsilons, deviations) if d is not None]
    if not pts:
        return None, "no data"
    for e, d in pts:
        if math.isclose(e, eps, rel_tol=1e-12):
            return d, "measured"
    if eps > pts[-1][0]:
        return None, "beyond the sweep"
    if eps < pts[0][0]:
        (e1, d1), (e2, d2) = pts[0], pts[1] if len(pts) > 1 else pts[0]
        p = math.log(d2 / d1) / math.log(e2 / e1) if d1 > 0 and d2 > 0 and e2 != e1 else 1.0
        return d1 * (eps / e1) ** p, f"below the sweep (scaled as epsilon^{p:.2f} of its first two points)"
    for (e1, d1), (e2, d2) in zip(pts, pts[1:]):
        if e1 <= eps <= e2:
            if d1 > 0 and d2 > 0:
                return math.exp(math.log(d1) + (math.log(eps) - math.log(e1)) * math.log(d2 / d1)
                                / math.log(e2 / e1)), "interpolated"
            return d1 + (eps - e1) * (d2 - d1) / (e2 - e1), "interpolated"
    return None, "no data"


def sutherland_variation(T0: float, epsilon: float) -> float:
    """(mu(T_h) - mu(T_c)) / mu(T0) of Sutherland's law (``sphv_common.properties``), T = T0 (1 -+ epsilon)."""
    from sphv_common.properties import sutherland_mu
    return float((sutherland_mu(T0 * (1 + epsilon)) - sutherland_mu(T0 * (1 - epsilon))) / sutherland_mu(T0))


def evaluate(study, runs) -> dict:
    """Every number of the study (module docstring): solutions, deviations, thresholds, bounds, checks."""
    grid = study.grid
    bous_pt = study.point("boussinesq")
    bous = {m: _value(_run_at(runs, bous_pt.case_id, grid), m) for m in study.metrics}
    scene = next((r.scene for r in case_runs(runs, study.point("low_mach", study.properties[0],
                                                                   study.epsilons[0]).case_id)), None)
    fluid = scene["fluid"] if scene else {}
    out = {"id": study.id, "title": study.title, "grid": grid, "Ra": fluid.get("Ra"), "Pr": fluid.get("Pr"),
           "T0": fluid.get("T0"), "p0": fluid.get("p0"), "epsilons": study.epsilons,
           "properties": study.properties, "metrics": study.metrics, "levels": study.levels,
           "boussinesq": bous, "points": [], "deviation": {}, "thresholds": {}, "missing": []}

    values = {}
    for law in study.properties:
        _sweep(out, law, study.epsilons, study.levels, study.metrics, bous, values,
               lambda eps, law=law: (study.point("low_mach", law, eps).case_id, grid), runs)
    out["property_effect"] = _property_effect(study, values, out)
    out["ra_sensitivity"] = _ra_sensitivity(study, runs, bous)
    out["checks"] = _grid_checks(study, runs)
    out["sph"] = _sph(study, runs, values, bous)
    return out


def _dev(value, ref):
    return None if value is None or ref in (None, 0.0) else value / ref - 1.0


def _sph(study, runs, fv_values: dict, fv_bous: dict) -> dict | None:
    """The SPH side (``[regime.sph]``): SPH non-Boussinesq against SPH Boussinesq at one resolution, the
    same deviations and thresholds as FiPy's, and each SPH value against FiPy's on the map's grid."""
    side = study.sph
    if side is None:
        return None
    bous_run = _run_at(runs, study.point("boussinesq", sph=True).case_id, side.level)
    bous = {m: _value(bous_run, m) for m in study.metrics}
    if "p_th_ratio" in bous and bous["p_th_ratio"] is None and bous_run is not None and bous_run.ok:
        bous["p_th_ratio"] = 1.0       # a Boussinesq run has no thermodynamic pressure: p_th / p0 = 1
    out = {"level": side.level, "epsilons": side.epsilons, "properties": side.properties, "boussinesq": bous,
           "boussinesq_against_fipy": {m: _dev(bous[m], fv_bous.get(m)) for m in study.metrics},
           "points": [], "deviation": {}, "thresholds": {}, "missing": []}
    if bous_run is None or not bous_run.ok:
        out["missing"].append(f"{study.point('boussinesq', sph=True).case_id}@{side.level}: {_status(bous_run)}")
    for law in side.properties:
        _sweep(out, law, side.epsilons, study.levels, study.metrics, bous, {},
               lambda eps, law=law: (study.point("low_mach", law, eps, sph=True).case_id, side.level), runs,
               against=fv_values)
    return out


def _status(run) -> str:
    """Why a run gives no values: its status, its note, or that there is none."""
    return "no run" if run is None else (run.record or {}).get("status") or run.note or run.source


def _sweep(out: dict, law: str, epsilons: list, levels: list, metrics: list, bous: dict, values: dict,
           case_at, runs, against: dict | None = None) -> None:
    """One property law's sweep into ``out``: a point per epsilon (its values, deviation from ``bous``
    and, with ``against``, ratio to those values at the same (law, epsilon)), the deviation lists,
    the thresholds and the missing runs; ``values[(law, eps)]`` gets each point's values.
    ``case_at(eps)`` gives the (case id, level) of the point's run."""
    out["deviation"][law] = {m: [] for m in metrics}
    for eps in epsilons:
        case_id, level = case_at(eps)
        run = _run_at(runs, case_id, level)
        vals = {m: _value(run, m) for m in metrics}
        values[(law, eps)] = vals
        if run is None or not run.ok:
            out["missing"].append(f"{case_id}@{level}: {_status(run)}")
        row = {"properties": law, "epsilon": eps, "Ga": 2 * eps, "values": vals,
               "deviation": {m: _dev(vals[m], bous[m]) for m in metrics},
               "scene_hash": run.scene_hash if run else None}
        if against is not None:
            ref = against.get((law, eps), {})
            row.update(fipy=ref, against_fipy={m: _dev(vals[m], ref.get(m)) for m in metrics})
        out["points"].append(row)
        for m in metrics:
            out["deviation"][law][m].append(row["deviation"][m])
    out["thresholds"][law] = {m: {f"{lv:g}": crossing(epsilons, out["deviation"][law][m], lv) for lv in levels}
                              for m in metrics}


def _most_sensitive(thresholds: dict, level: str) -> tuple[str | None, dict | None]:
    """The metric whose threshold at ``level`` is the smallest epsilon (an "above" counts as beyond)."""
    best = None
    for m, by in thresholds.items():
        t = by[level]
        if t["epsilon"] is None:
            continue
        key = (t["kind"] == "above", t["epsilon"])
        if best is None or key < best[0]:
            best = (key, m, t)
    return (best[1], best[2]) if best else (None, None)


def _property_effect(study, values, out) -> dict | None:
    """Sutherland against constant properties at the same epsilon, and the property-variation bound."""
    if not {"constant", "sutherland"} <= set(study.properties):
        return None
    dev = {m: [] for m in study.metrics}
    for eps in study.epsilons:
        c, s = values[("constant", eps)], values[("sutherland", eps)]
        for m in study.metrics:
            dev[m].append(_dev(s[m], c[m]))
    thresholds = {m: {f"{lv:g}": crossing(study.epsilons, dev[m], lv) for lv in study.levels} for m in study.metrics}
    bound = {}
    for lv in study.levels:
        metric, t = _most_sensitive(thresholds, f"{lv:g}")
        if t is None or t["kind"] != "interpolated" or out["T0"] is None:
            bound[f"{lv:g}"] = {"metric": metric, "epsilon": None, "variation": None,
                                "kind": t["kind"] if t else "undetermined"}
            continue
        bound[f"{lv:g}"] = {"metric": metric, "epsilon": t["epsilon"], "kind": "interpolated",
                            "variation": sutherland_variation(out["T0"], t["epsilon"])}
    return {"deviation": dev, "thresholds": thresholds, "bound": bound}


def _ra_sensitivity(study, runs, bous) -> dict | None:
    if study.ra_step is None:
        return None
    lo = {m: _value(_run_at(runs, study.point("ra_minus").case_id, study.grid), m) for m in RA_METRICS}
    hi = {m: _value(_run_at(runs, study.point("ra_plus").case_id, study.grid), m) for m in RA_METRICS}
    slope = {}
    for m in RA_METRICS:
        if m in bous and None not in (lo[m], hi[m], bous[m]) and bous[m] != 0:
            slope[m] = (hi[m] - lo[m]) / (2 * study.ra_step * bous[m])
    if not slope:
        return {"step": study.ra_step, "slope": {}, "beta_bound": {}, "metric": None}
    metric = max(slope, key=lambda m: abs(slope[m]))
    return {"step": study.ra_step, "slope": slope, "metric": metric,
            "beta_bound": {f"{lv:g}": lv / abs(slope[metric]) for lv in study.levels}}


PROPERTY_EFFECT = "property_effect"
"""The ``properties`` name of the grid-check rows of the property effect (Sutherland against constant)."""


def _grid_checks(study, runs) -> list[dict]:
    """The deviation on each check grid against the map's grid, at the check's epsilons.

    One row per law, epsilon and metric (low Mach against Boussinesq) and, where the check has both
    constant and Sutherland properties, one of the property effect (Sutherland against constant).
    """
    rows = []
    bous_pt = study.point("boussinesq")
    for g, epsilons, laws in study.checks:
        for eps in epsilons:
            against = [(law, study.point("low_mach", law, eps).case_id, bous_pt.case_id) for law in laws]
            if {"constant", "sutherland"} <= set(laws):
                against.append((PROPERTY_EFFECT, study.point("low_mach", "sutherland", eps).case_id,
                                study.point("low_mach", "constant", eps).case_id))
            for name, case_id, ref_id in against:
                for m in study.metrics:
                    d = {}
                    for grid in (g, study.grid):
                        b = _value(_run_at(runs, ref_id, grid), m)
                        v = _value(_run_at(runs, case_id, grid), m)
                        d[grid] = _dev(v, b)
                    rel = None
                    if None not in d.values() and d[study.grid] != 0:
                        rel = d[g] / d[study.grid] - 1.0
                    rows.append({"grid": g, "map_grid": study.grid, "properties": name, "epsilon": eps, "metric": m,
                                 "deviation": d[g], "map_deviation": d[study.grid], "rel_diff": rel})
    return rows
