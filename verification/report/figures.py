"""The report's figures, each a PNG as base64 text for embedding: ``{"id", "title", "caption", "png"}``.

Drawn from what the suite ran, so a figure whose cases are absent (or pending)
is left out rather than drawn empty:

* ``convergence_sph`` -- error against h = 1/N, log-log, for each SPH case of
  3 or more levels, with the line C h^p of the observed order p (Celik);
* ``convergence_fv`` -- |phi(h) - phi_ext| against h for each FV case's Nu;
* ``nu_vs_ra`` -- FiPy Nu (finest grid and Richardson value) against Ra
  with de Vahl Davis (1983) and the grid-converged values;
* ``profiles`` -- FiPy centreline u(y) at x = 1/2 and v(x) at y = 1/2 on
  each grid, with de Vahl Davis' maxima;
* ``profile_comparison`` -- for each case with ``of = "profile"`` gates: its u(y), v(x),
  theta(x) against the reference case's at the gates' levels, with the deviation
  (``verification.profiles``), and the hot wall's local Nu with the reference's maximum;
* ``regime_map`` -- for each regime study (``verification.regime_map``): |d_q| against Ga = 2 epsilon,
  log-log, per metric and property law, with the 1, 2, 5 % levels and the thresholds marked; and Nu and
  p_th/p0 against Ga for FiPy Boussinesq and FiPy low Mach (constant properties, Sutherland), and the
  SPH Boussinesq and non-Boussinesq values where the study has an SPH side;
* ``cost_accuracy`` -- error against wall time for every study, SPH and FiPy
  on the same axes;
* ``residuals`` -- the FiPy monitors (scaled residuals against sweep) of the
  hardest case (most sweeps);
* ``stability`` -- for the stability studies (``verification.stability``): each monitor's history
  (largest density error and rms Mach number over their limits, time step over the first) and the hot
  wall's Nu(t), one line per case, the stop of a tripped case marked;
* ``gate_margins`` -- for every judged gate, its error (or value) over its tolerance.
"""
from __future__ import annotations

import base64
import io
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import refvalues  # noqa: E402
from ..gates import case_runs, case_study  # noqa: E402


def _png(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def _ok_runs(runs, case_id):
    return [r for r in case_runs(runs, case_id) if r.ok]


def convergence_sph(suite, runs, summary):
    fig, ax = plt.subplots(figsize=(6, 4.2))
    drawn = 0
    for case in suite.cases:
        if case.solver != "sph" or len(case.levels) < 2:
            continue
        rs = _ok_runs(runs, case.id)
        metric = next((g.metric for g in case.gates if g.reference and "exact" in g.reference), None)
        if metric is None or len(rs) < 2:
            continue
        h = [1.0 / r.level for r in rs]
        e = [r.record["metrics"][metric] for r in rs]
        line, = ax.loglog(h, e, "o-", label=f"{case.id}: {metric}")
        st = case_study(runs, case.id, metric)
        if st and math.isfinite(st["p"]):
            c = e[-1] / h[-1] ** st["p"]
            hh = [min(h), max(h)]
            ax.loglog(hh, [c * x ** st["p"] for x in hh], "--", color=line.get_color(),
                      label=f"  fitted slope p = {st['p']:.2f} (Celik)")
        drawn += 1
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("h = 1/N (N particles per unit length)")
    ax.set_ylabel("error against the exact solution")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return {"id": "convergence_sph", "title": "SPH analytic cases: convergence under h-refinement",
            "caption": "Error against h, log-log; dashed: C h^p with the observed order p of the three finest levels.",
            "png": _png(fig)}


def convergence_fv(suite, runs, summary):
    fig, ax = plt.subplots(figsize=(6, 4.2))
    drawn = 0
    for case in suite.cases:
        if case.solver != "fv" or case.study:
            continue
        st = case_study(runs, case.id, "nu_hot")
        rs = _ok_runs(runs, case.id)
        if not st or len(rs) < 3:
            continue
        h = [1.0 / r.level for r in rs]
        d = [abs(r.record["metrics"]["nu_hot"] - st["richardson"]) / abs(st["richardson"]) for r in rs]
        if min(d) <= 0:
            continue
        ax.loglog(h, d, "o-", label=f"{case.id} (p = {st['p']:.2f})")
        drawn += 1
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("h = 1/N (N cells per side)")
    ax.set_ylabel("|Nu(h) - Nu_ext| / Nu_ext")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return {"id": "convergence_fv", "title": "FiPy reference: grid convergence of the mean Nusselt number",
            "caption": "Relative distance of each grid's Nu_hot from the case's Richardson value; p is Celik's observed order.",
            "png": _png(fig)}


def nu_vs_ra(suite, runs, summary):
    pts = []
    for case in suite.cases:
        if case.solver != "fv" or case.study:
            continue
        rs = _ok_runs(runs, case.id)
        if not rs or "buoyancy_boussinesq" not in rs[-1].record["scene"]["effects"]:
            continue
        ra = rs[-1].record["scene"]["fluid"]["Ra"]
        st = case_study(runs, case.id, "nu_hot")
        pts.append((ra, rs[-1].record["metrics"]["nu_hot"], rs[-1].level, st["richardson"] if st else None))
    if not pts:
        return None
    fig, ax = plt.subplots(figsize=(6, 4.2))
    dvd = refvalues._table("de_vahl_davis_1983")
    rows = dvd[dvd["quantity"] == "nu_avg"]
    ax.loglog(rows["Ra"].astype(float), rows["value"], "ks", mfc="none", ms=9, label="de Vahl Davis (1983)")
    conv = refvalues._table("converged_boussinesq")
    rows = conv[conv["quantity"] == "nu_avg"]
    ax.loglog(rows["Ra"].astype(float), rows["value"], "k+", ms=11, label="grid-converged (Hortmann et al. 1990, ...)")
    pts.sort()
    ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o", label="FiPy, finest grid")
    ax.loglog([p[0] for p in pts if p[3]], [p[3] for p in pts if p[3]], "x", ms=8, label="FiPy, Richardson value")
    ax.set_xlabel("Ra")
    ax.set_ylabel("mean Nu on the hot wall")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return {"id": "nu_vs_ra", "title": "Boussinesq cavity: Nu against Ra",
            "caption": "FiPy reference (this suite) against the published benchmark values (references/published).",
            "png": _png(fig)}


def profiles(suite, runs, summary):
    cases = [c for c in suite.cases if c.solver == "fv" and not c.study and _ok_runs(runs, c.id)
             and "u_profile" in _ok_runs(runs, c.id)[-1].record["metrics"]
             and "buoyancy_boussinesq" in _ok_runs(runs, c.id)[-1].record["scene"]["effects"]]
    if not cases:
        return None
    fig, axes = plt.subplots(len(cases), 2, figsize=(9, 3.2 * len(cases)), squeeze=False)
    dvd = refvalues._table("de_vahl_davis_1983")
    for row, case in zip(axes, cases):
        rs = _ok_runs(runs, case.id)
        ra = rs[-1].record["scene"]["fluid"]["Ra"]
        for r in rs:
            m = r.record["metrics"]
            row[0].plot(m["u_profile"], m["profile_points"], label=f"grid {r.level}")
            row[1].plot(m["profile_points"], m["v_profile"], label=f"grid {r.level}")
        for ax, q, swap in ((row[0], "u_max", True), (row[1], "v_max", False)):
            sel = dvd[(dvd["quantity"] == q) & (dvd["Ra"].astype(float) == float(ra))]
            if not sel.empty:
                val, loc = float(sel["value"].iloc[0]), float(sel["location"].iloc[0])
                ax.plot(*((val, loc) if swap else (loc, val)), "k*", ms=10, label=f"de Vahl Davis {q}")
        row[0].set_xlabel("u (kappa/L)")
        row[0].set_ylabel("y on x = 1/2")
        row[0].set_title(f"{case.id}", fontsize=9)
        row[1].set_xlabel("x on y = 1/2")
        row[1].set_ylabel("v (kappa/L)")
        for ax in row:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    return {"id": "profiles", "title": "FiPy centreline profiles",
            "caption": "u(x = 1/2, y) and v(x, y = 1/2) on each grid; stars: de Vahl Davis' maxima and their positions.",
            "png": _png(fig)}


def profile_comparison(suite, runs, summary):
    from ..gates import reference_run
    from ..profiles import as_theta, deviation
    pairs = []    # (case, its run at the gate's level, the reference case's run)
    for case in suite.cases:
        g = next((g for g in case.gates if g.of == "profile"), None)
        rs = _ok_runs(runs, case.id)
        if g is None or not rs:
            continue
        r = rs[-1] if g.at == "finest" else next((x for x in rs if x.level == g.at), None)
        other = reference_run(runs, g.reference, r.level) if r else None
        if other is not None and other.ok:
            pairs.append((case, r, other))
    if not pairs:
        return None
    fig, axes = plt.subplots(len(pairs), 4, figsize=(14, 3.4 * len(pairs)), squeeze=False)
    for row, (case, r, other) in zip(axes, pairs):
        for rec, style, peak, who in ((other.record, "k-", "k*", f"{other.case_id} at {other.level}"),
                                      (r.record, "C1--", "C1o", f"{case.id} at {r.level}")):
            m = rec["metrics"]
            s_pts = m["profile_points"]
            row[0].plot(m["u_profile"], s_pts, style, label=who)
            row[1].plot(s_pts, m["v_profile"], style, label=who)
            try:
                row[2].plot(s_pts, as_theta(rec, np.asarray(m["T_profile"])), style, label=who)
            except (KeyError, ValueError):      # no T profile, or no hot and cold wall to scale it by
                pass
            if "nu_local_hot" in m:
                n = len(m["nu_local_hot"])
                row[3].plot([(i + 0.5) / n for i in range(n)], m["nu_local_hot"], style, label=who)
            if "nu_max" in m and "y_nu_max" in m:
                row[3].plot([m["y_nu_max"]], [m["nu_max"]], peak, ms=11 if peak == "k*" else 6, zorder=3)
        for ax, metric in zip(row[:3], ("u_profile", "v_profile", "T_profile")):
            d, _ = deviation(r.record, other.record, metric)
            ax.set_title(f"{metric}: max deviation {d:.2%}" if d is not None else metric, fontsize=9)
        row[0].set_xlabel("u (kappa/L)")
        row[0].set_ylabel("y on x = 1/2")
        row[1].set_xlabel("x on y = 1/2")
        row[1].set_ylabel("v (kappa/L)")
        row[2].set_xlabel("x on y = 1/2")
        row[2].set_ylabel("theta = (T - T_c)/(T_h - T_c)")
        row[3].set_xlabel("position along the hot wall")
        row[3].set_ylabel("local Nu")
        row[3].set_title("hot wall (marker: the maximum)", fontsize=9)
        for ax in row:
            ax.grid(alpha=0.3)
        row[0].legend(fontsize=7)
    fig.tight_layout()
    return {"id": "profile_comparison", "title": "Centreline profiles against the reference",
            "caption": "Each case with profile gates (solid: the reference case at its finest level; dashed: the "
                       "case at the gate's level). The deviation is max |a - b| over the reference's max |b| "
                       "(velocities) or over T_h - T_c (temperature), verification.profiles.",
            "png": _png(fig)}


MARKERS = {"nu_hot": "o", "u_max": "s", "v_max": "^", "p_th_ratio": "D"}
STYLES = {"constant": "-", "sutherland": "--", "coolprop": ":"}


def _regime_figure(res):
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.4))
    ga = [2 * e for e in res["epsilons"]]
    colours = {}
    for law in res["properties"]:
        for m in res["metrics"]:
            d = [abs(x) if x else None for x in res["deviation"][law][m]]
            pts = [(g, v) for g, v in zip(ga, d) if v]
            if not pts:
                continue
            line, = ax.loglog(*zip(*pts), STYLES.get(law, "-"), marker=MARKERS.get(m, "o"), ms=4,
                              color=colours.get(m), label=f"{m}, {law}")
            colours[m] = line.get_color()
            t = res["thresholds"][law][m][f"{res['levels'][0]:g}"]
            if t["kind"] == "interpolated":
                ax.plot([t["Ga"]], [res["levels"][0]], "k|", ms=14)
    sph = res.get("sph")
    if sph:                                     # the SPH map: hollow markers, the FiPy colours, no lines
        for law in sph["properties"]:
            for m in res["metrics"]:
                pts = [(2 * e, abs(d)) for e, d in zip(sph["epsilons"], sph["deviation"][law][m]) if d]
                if pts:
                    ax.loglog(*zip(*pts), ls="none", marker=MARKERS.get(m, "o"), ms=6, mfc="none",
                              color=colours.get(m, "k"), label=f"{m}, {law}, SPH {sph['level']}/side")
    for lv in res["levels"]:
        ax.axhline(lv, color="grey", lw=0.7, ls=":")
        ax.text(ga[0], lv * 1.08, f"{100 * lv:g} %", fontsize=7, color="grey")
    ax.set_xlabel("Ga = 2 epsilon = (T_h - T_c)/T0")
    ax.set_ylabel("|q_low Mach / q_Boussinesq - 1|")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    nu_b = res["boussinesq"].get("nu_hot")
    bx.axhline(nu_b, color="k", lw=1, label="Nu, FiPy Boussinesq")
    bx2 = bx.twinx()
    for law in res["properties"]:
        rows = [p for p in res["points"] if p["properties"] == law]
        bx.plot([p["Ga"] for p in rows], [p["values"].get("nu_hot") for p in rows], STYLES.get(law, "-"),
                marker="o", ms=4, color="tab:red", label=f"Nu, low Mach {law}")
        bx2.plot([p["Ga"] for p in rows], [p["values"].get("p_th_ratio") for p in rows], STYLES.get(law, "-"),
                 marker="D", ms=4, color="tab:blue", label=f"p_th/p0, low Mach {law}")
    if sph:
        if sph["boussinesq"].get("nu_hot") is not None:
            bx.axhline(sph["boussinesq"]["nu_hot"], color="k", lw=1, ls="--", label="Nu, SPH Boussinesq")
        for law in sph["properties"]:
            rows = [p for p in sph["points"] if p["properties"] == law]
            bx.plot([p["Ga"] for p in rows], [p["values"].get("nu_hot") for p in rows], ls="none", marker="o",
                    ms=6, mfc="none", color="tab:red", label=f"Nu, SPH non-Boussinesq {law}")
            bx2.plot([p["Ga"] for p in rows], [p["values"].get("p_th_ratio") for p in rows], ls="none",
                     marker="D", ms=6, mfc="none", color="tab:blue", label=f"p_th/p0, SPH non-Boussinesq {law}")
    bx.set_xlabel("Ga = 2 epsilon")
    bx.set_ylabel("mean Nu on the hot wall", color="tab:red")
    bx2.set_ylabel("p_th / p0", color="tab:blue")
    bx.grid(alpha=0.3)
    h1, l1 = bx.get_legend_handles_labels()
    h2, l2 = bx2.get_legend_handles_labels()
    bx.legend(h1 + h2, l1 + l2, fontsize=6, loc="lower left")
    fig.tight_layout()
    return fig


def regime_map(suite, runs, summary):
    res = [r for r in summary.get("regimes", []) if not r["missing"]]
    if not res:
        return None
    r = res[0]
    cap = (f"Left: relative deviation of the FiPy low-Mach solution from the FiPy Boussinesq one at Ra {r['Ra']:g}, "
           f"Pr {r['Pr']:g}, both on the same {r['grid']} grid (solid: constant properties, dashed: Sutherland); "
           f"dotted lines at " + ", ".join(f"{100 * lv:g} %" for lv in r["levels"])
           + f"; ticks: the interpolated {100 * r['levels'][0]:g} % thresholds (power law between the bracketing "
           f"points, verification.regime_map). Right: Nu and p_th/p0 against Ga."
           + (f" Hollow markers: the same from the SPH core at {r['sph']['level']} per side (SPH non-Boussinesq "
              f"against SPH Boussinesq)." if r.get("sph") else ""))
    return {"id": "regime_map", "title": f"Boussinesq or not: {r['id']} ({r['title']})", "caption": cap,
            "png": _png(_regime_figure(r))}


def cost_accuracy(suite, runs, summary):
    if not summary["cost"]:
        return None
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for c in summary["cost"]:
        pts = [(lv["wall_time_s"], lv["error"]) for lv in c["levels"] if lv["error"] > 0 and lv["wall_time_s"] > 0]
        if pts:
            ax.loglog(*zip(*pts), "o-" if c["solver"] == "sph" else "s--", label=f"{c['case']} [{c['solver']}]")
    for target in (0.05, 0.02, 0.01):
        ax.axhline(target, color="grey", lw=0.6, ls=":")
    ax.set_xlabel("wall time of the run (s)")
    ax.set_ylabel("relative error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6)
    return {"id": "cost_accuracy", "title": "Cost of accuracy: error against wall time",
            "caption": "Each point a level of a study (SPH: circles, FiPy: squares); dotted lines at 5, 2 and 1 % error. "
                       "Wall time is the solve itself (SPH: stepping loop; FiPy: SIMPLE sweeps), as recorded in result.json.",
            "png": _png(fig)}


def residuals(suite, runs, summary):
    cand = [r for r in runs if r.ok and r.solver == "fv" and r.record["metrics"].get("residual_history")]
    if not cand:
        return None
    r = max(cand, key=lambda x: x.record.get("sweeps", 0))
    hist = r.record["metrics"]["residual_history"]
    fig, ax = plt.subplots(figsize=(6, 4))
    sweeps = [h["sweep"] for h in hist]
    for q in ("u", "v", "mass", "energy"):
        ax.semilogy(sweeps, [max(h[q], 1e-300) for h in hist], label=q)
    ax.axhline(r.record["scene"]["reference"]["tolerance"], color="k", ls=":", label="tolerance")
    ax.set_xlabel("SIMPLE sweep")
    ax.set_ylabel("scaled residual")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return {"id": "residuals", "title": f"Monitors of the hardest FiPy run: {r.case_id} at grid {r.level}",
            "caption": f"Scaled residuals per sweep ({r.record.get('sweeps')} sweeps, status {r.record.get('status')}).",
            "png": _png(fig)}


def stability(suite, runs, summary):
    from ..stability import series

    drawn = []
    for row in summary.get("stability", []):
        rs = case_runs(runs, row["id"])
        if rs and rs[0].record and (rs[0].record.get("history") or {}).get("t"):
            drawn.append((row, series(rs[0].record)))
    if not drawn:
        return None
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=False)
    panels = (("density", "max |rho/rho* - 1| / run.max_density_error", axes[0][0], "linear"),
              ("mach", "rms Mach / run.max_mach", axes[0][1], "log"),
              ("dt", "stable dt / first dt", axes[1][0], "linear"),
              ("nu_hot", "Nu at the hot wall", axes[1][1], "linear"))
    colours = plt.get_cmap("tab10" if len(drawn) <= 10 else "tab20")
    for i, (row, ser) in enumerate(drawn):
        label, colour = row["id"].removeprefix("stability."), colours(i % colours.N)
        for key, _, ax, _ in panels:
            y = ser.get(key)
            if not y:
                continue
            ax.plot(ser["t"], y, lw=1, label=label, color=colour)
            if row["status"].startswith("monitor:"):
                ax.plot(ser["t"][-1], y[-1], "x", color=colour, ms=8)
    for key, title, ax, scale in panels:
        ax.set_yscale(scale)
        ax.set_xlabel("t (buoyant time units)")
        ax.set_ylabel(title, fontsize=8)
        ax.grid(alpha=0.3)
        if key in ("density", "mach"):
            ax.axhline(1.0, color="k", lw=1, ls=":")
    axes[0][0].legend(fontsize=6)
    return {"id": "stability", "title": "Stability studies: every monitor's history",
            "caption": "Sampled every run.diagnostics_every; 1 on the top panels is the monitor's trip; x marks the "
                       "last sample of a run a monitor stopped. Nu from the hot wall's heat (verification.metrics' scale).",
            "png": _png(fig)}


def gate_margins(suite, runs, summary):
    rows = []
    for g in summary["gates"]:
        if g["status"] == "pending" or g["value"] is None:
            continue
        shares = []
        if g["rel_tolerance"] is not None and g["error"] is not None:
            shares.append(g["error"] / g["rel_tolerance"] if g["rel_tolerance"] else math.inf)
        if g["max"] is not None:
            shares.append(g["value"] / g["max"] if g["max"] else (0.0 if g["value"] == 0 else math.inf))
        if g["min"] is not None:
            shares.append(g["min"] / g["value"] if g["value"] > 0 else math.inf)
        if shares:
            rows.append((g["name"], max(shares), g["status"]))
    if not rows:
        return None
    fig, ax = plt.subplots(figsize=(7, 0.28 * len(rows) + 1.2))
    names = [r[0] for r in rows]
    vals = [min(r[1], 3.0) for r in rows]
    ax.barh(range(len(rows)), vals, color=["tab:green" if r[2] == "pass" else "tab:red" for r in rows])
    ax.axvline(1.0, color="k", lw=1)
    ax.set_yticks(range(len(rows)), names, fontsize=6)
    ax.invert_yaxis()
    ax.set_xlabel("share of the tolerance used (1 = at the limit; bars clipped at 3)")
    return {"id": "gate_margins", "title": "How close each gate is to its tolerance",
            "caption": "Error over tolerance (or bound over value for a minimum); a bar past 1 is a failed gate.",
            "png": _png(fig)}


FIGURES = (convergence_sph, convergence_fv, nu_vs_ra, profiles, profile_comparison, regime_map, cost_accuracy, residuals, stability,
           gate_margins)


def all_figures(suite, runs, summary) -> list[dict]:
    return [f for f in (fn(suite, runs, summary) for fn in FIGURES) if f is not None]
