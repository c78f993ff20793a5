"""``summary.json``: every gate (name, value, reference and its source, tolerance and its reason,
pass/fail/pending, the runs it came from), every run, every convergence study, the cost table, the
regime maps (``verification.regime_map``), the real-gas checks (``verification.coolprop_checks``) and
the stability studies (``verification.stability``)."""
from __future__ import annotations

import datetime as _dt
import math

from sphv_common.provenance import code_version

from ..gates import case_runs, case_study
from .. import refvalues

COST_TARGETS = (0.05, 0.02, 0.01)


def _scalars(metrics: dict) -> dict:
    return {k: v for k, v in metrics.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}


def case_errors(case, runs, gates) -> tuple[str, list[tuple[int, float, float]]] | None:
    """(what, [(level, error, wall time)]) for the cost-accuracy plot and table.

    The error of a level is the case's first gated metric: the metric itself
    when it is an error against an exact solution, else its relative
    difference from the gate's reference value (a published row or another
    case), else from the case's own Richardson value.
    """
    rs = [r for r in case_runs(runs, case.id) if r.ok]
    if not rs:
        return None
    g = next((g for g in case.gates if g.of in ("value", "richardson")), None)
    if g is None:
        return None
    metric = g.metric
    exact = g.reference is not None and "exact" in g.reference
    ref = None
    if not exact:
        judged = next((x for x in gates if x["name"] == g.name), None)
        ref = judged["reference"] if judged and judged["reference"] is not None and g.of == "richardson" else None
        if ref is None and g.reference and "table" in g.reference:
            ref = refvalues.table_row(g.reference)["value"]
        if ref is None:
            st = case_study(runs, case.id, metric)
            ref = st["richardson"] if st else None
        if ref is None or ref == 0:
            return None
    out = []
    for r in rs:
        v = r.record["metrics"].get(metric)
        if not isinstance(v, (int, float)):
            continue
        err = abs(v) if exact else abs(v - ref) / abs(ref)
        out.append((r.level, float(err), float(r.record.get("wall_time_s") or 0.0)))
    what = f"{metric}" + (" (error vs exact)" if exact else f" rel. error vs {ref:.6g}")
    return (what, out) if out else None


def build(suite, runs, gates, elapsed_s: float, found: dict | None = None) -> dict:
    """The summary; ``found``: the studies' results (``verification.study_gates.results``), computed if not given."""
    from ..study_gates import results

    found = found or results(suite, runs)
    studies = []
    for case in suite.cases:
        if case.study:                 # a regime study's solutions: reported by the study, not as h-studies
            continue
        for m in case.metrics:
            st = case_study(runs, case.id, m)
            if st:
                studies.append({"case": case.id, "metric": m, **st})
    cost = []
    for case in suite.cases:
        ce = case_errors(case, runs, gates)
        if not ce:
            continue
        what, pts = ce
        row = {"case": case.id, "solver": case.solver, "error_of": what,
               "levels": [{"level": lv, "error": e, "wall_time_s": t} for lv, e, t in pts]}
        for target in COST_TARGETS:
            reach = [t for _, e, t in pts if e <= target]
            row[f"cost_{int(round(target * 100))}pct_s"] = min(reach) if reach else None
        cost.append(row)
    run_rows = []
    for r in runs:
        row = r.provenance()
        rec = r.record or {}
        row.update(particles=rec.get("particles"), cells=rec.get("cells"), steps=rec.get("steps"),
                   particle_steps_per_s=rec.get("particle_steps_per_s"), peak_rss_mb=rec.get("peak_rss_mb"),
                   metrics=_scalars(rec.get("metrics", {})))
        run_rows.append(row)
    counts = {s: sum(g["status"] == s for g in gates) for s in ("pass", "fail", "pending")}
    counts["total"] = len(gates)
    return {
        "suite": suite.name, "suite_file": str(suite.path), "description": suite.description,
        "code_version": code_version(), "generated": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "elapsed_s": elapsed_s, "counts": counts, "passed": counts["fail"] == 0,
        "gates": gates, "runs": run_rows, "studies": studies, "cost": cost,
        "stale_runs": [f"{r.case_id}@{r.level}" for r in runs if r.stale],
        "regimes": list(found["regimes"].values()), "real_gas": list(found["real_gas"].values()),
        "stability": list(found["stability"].values()),
    }


def fmt(v, digits=4) -> str:
    """A number for a table cell."""
    if v is None:
        return "-"
    if isinstance(v, float):
        if not math.isfinite(v):
            return str(v)
        return f"{v:.{digits}g}"
    return str(v)
