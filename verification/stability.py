r"""The outcome of a stability study (``[[stability]]``, ``verification.suite_studies``): a hard SPH case
run to its end, judged on how it ended and reported with the history of every monitor.

From the run's result record (its ``history``, sampled every ``run.diagnostics_every``):

* **time to steady state** t_s -- the first sample time at which the steady criterion of
  :func:`sph_core.monitors.steady` (the same one a run stops on; half-window means of the kinetic
  energy and of each fixed-temperature wall's heat) reads below the study's ``steady_tolerance`` over
  the history up to that time; None if it never does;
* **monitor peaks** -- the largest density error and rms Mach number over the run, each over its
  limit (``run.max_density_error``, ``run.max_mach``: 1 is the trip), the smallest time step over the
  first (against ``run.min_dt_fraction``) and the most particles beyond a wall; they say how near
  its limits a case that ran came, not only that it did not trip;
* **Nu_hot(t)** -- the hot wall's heat history in the units of the cavity metric
  (``verification.metrics``: Q L / (k phi dtheta H)).

The verdict of each ``expect``:

* ``steady`` -- the run ended "ok" at ``run.t_end`` and t_s <= t_end / 2: steady, then on for as
  long again with every monitor green (issue #11); a warm-started run (``start_from``) counts both from
  its start, the source's end time;
* ``bounded`` -- the run ended "ok" at ``run.t_end`` (a case that is unsteady or nearly so: the
  monitors bound it; the report states whether it became steady);
* ``stops`` -- a monitor stopped it (the one named by ``monitor``, if given): the case is beyond the
  method, and the study's ``why`` says why. A run that does not stop fails this gate too, so that a
  case the method has learnt to run is noticed and moved to ``steady`` or ``bounded``.

A case that sets ``run.checkpoint_every`` keeps its last good checkpoint when a monitor stops it: the
runner never writes the failing state over it (``sph_core.runner``), and the harness moves the run's
scratch folder to ``$SPHV_CACHE/sph-kept/`` instead of removing it
(``verification.solvers.kept_dir``); the record names the folder and the checkpoint's time, and a
``stops`` case that reached a checkpoint time without keeping one fails. (The checkpoint stays on
the machine that ran the case; the committed records carry its time and path, not the file.)
"""
from __future__ import annotations

import math

from .gates import case_runs

SERIES = ("max_density_error", "rms_mach", "dt", "escaped")


def _finite(values) -> list[float]:
    return [v for v in values if isinstance(v, (int, float)) and math.isfinite(v)]


def time_to_steady(history: dict, runc: dict, sides, tolerance: float) -> tuple[float | None, float | None]:
    """(t_s, residual at the end): the first time the steady criterion over the history so far reads
    below ``tolerance`` (None if never), and the criterion over the whole history."""
    from sph_core.monitors import steady

    t = history.get("t", [])
    t_s = None
    for i in range(len(t)):
        residual = steady({k: v[:i + 1] for k, v in history.items()}, runc, sides)
        if residual is not None and residual < tolerance:
            t_s = float(t[i])
            break
    return t_s, steady(history, runc, sides)


def on_for_as_long_again(t_steady: float, t_start: float, t_end: float) -> bool:
    """Whether a run that became steady at ``t_steady`` ran on for at least as long again before
    ``t_end``, both counted from its start ``t_start`` (0 from rest; the source's end for a warm start)."""
    return t_steady - t_start <= 0.5 * (t_end - t_start) * (1 + 1e-9)


def peaks(history: dict, runc: dict) -> dict:
    """Each monitor's extreme over the history: the largest density error and rms Mach number over
    their limits, the smallest time step over the first (with ``run.min_dt_fraction``), the most
    particles beyond a wall."""
    dens, mach, dt, esc = (_finite(history.get(k, [])) for k in SERIES)
    return {
        "density": max(dens) / runc["max_density_error"] if dens else None,
        "mach": max(mach) / runc["max_mach"] if mach else None,
        "dt_min_over_first": min(dt) / dt[0] if dt else None, "min_dt_fraction": runc["min_dt_fraction"],
        "escaped": max(esc) if esc else None,
    }


def nu_history(record: dict) -> list[float] | None:
    """The hot wall's heat history as Nu (``verification.metrics``' scale), or None (not a cavity)."""
    c, h = record.get("cavity"), record.get("history") or {}
    if not c or f"heat_{c['hot']}" not in h:
        return None
    lx, ly = c["size"]
    wall_len, gap = (ly, lx) if c["hot"] in ("left", "right") else (lx, ly)
    scale = c["k"] * c["volume_fraction"] * c["dtheta"] * wall_len / gap
    return [q / scale for q in h[f"heat_{c['hot']}"]]


def outcome(study, case, runs) -> dict:
    """The study's row: how the run ended, its time to steady state, its monitor peaks and the verdict."""
    from sph_core.monitors import fixed_sides

    rs = case_runs(runs, case.id)
    run = rs[0] if rs else None
    rec = (run.record if run is not None else None) or {}
    runc = run.scene["run"] if run is not None else {}
    out = {"id": study.id, "title": study.title, "scene": case.scene.stem, "overrides": case.overrides,
           "level": study.level, "expect": study.expect, "monitor": study.monitor, "why": study.why,
           "status": rec.get("status", run.source if run is not None else "missing"),
           "source": run.source if run is not None else "missing", "stale": bool(run and run.stale),
           "t_end": runc.get("t_end"), "t_reached": rec.get("t_end"), "t_steady": None, "residual_end": None,
           "steady_tolerance": study.steady_tolerance, "peaks": {}, "nu_hot": None, "reference": study.reference,
           "reference_nu_hot": None, "wall_time_s": rec.get("wall_time_s"), "particles": rec.get("particles"),
           "checkpoint_every": runc.get("checkpoint_every"), "kept_checkpoint": rec.get("kept_checkpoint"),
           "verdict": "fail", "note": run.note if run is not None else "no run",
           "t_start": (rec.get("started_from") or {}).get("t", 0.0)}
    history = rec.get("history") or {}
    if not history.get("t"):
        out["note"] = out["note"] or "no history recorded (run.diagnostics_every = 0?)"
        return out
    out["t_steady"], out["residual_end"] = time_to_steady(history, runc, fixed_sides(run.scene),
                                                          study.steady_tolerance)
    out["peaks"] = peaks(history, runc)
    metrics = rec.get("metrics") or {}
    out["nu_hot"] = metrics.get("nu_hot")
    if study.reference:
        ref = [r for r in case_runs(runs, study.reference) if r.ok]
        if ref:
            out["reference_nu_hot"] = (ref[-1].record.get("metrics") or {}).get("nu_hot")
    out["verdict"], out["note"] = _verdict(study, out)
    return out


def _verdict(study, row) -> tuple[str, str]:
    status, t_end, reached, t_s = row["status"], row["t_end"], row["t_reached"], row["t_steady"]
    ran = status == "ok" and reached is not None and t_end is not None and reached >= t_end * (1 - 1e-9)
    steady_text = (f"steady at t = {t_s:.4g} (criterion below {study.steady_tolerance:g} per time unit)"
                   if t_s is not None else f"not steady (residual {row['residual_end']:.3g} per time unit at the end)"
                   if row["residual_end"] is not None else "not steady")
    if study.expect == "stops":
        tripped = status.startswith("monitor:")
        named = tripped and (study.monitor is None or status.startswith(f"monitor: {study.monitor}:"))
        if named:
            every, kept = row["checkpoint_every"] or 0.0, row["kept_checkpoint"]
            if kept:
                ckpt = f"its last good checkpoint (t = {kept['t']:.4g}) kept in {kept['path']}"
            elif every > 0 and reached is not None and reached >= every:
                return "fail", (f"stopped as expected at t = {reached:.4g} ({status}), but no checkpoint was kept "
                                f"though run.checkpoint_every = {every:g}")
            else:
                ckpt = ("no checkpoint to keep (run.checkpoint_every = 0)" if every <= 0
                        else f"no checkpoint to keep (it stopped before the first, t = {every:g})")
            return "pass", f"stopped as expected at t = {reached:.4g}: {status}; {ckpt}; beyond the method: {study.why}"
        if tripped:
            return "fail", f"stopped by another monitor than {study.monitor!r}: {status}"
        return "fail", (f"expected a monitor to stop it, but it {'ran to t = ' + format(reached, '.4g') if ran else status}"
                        f" ({steady_text}): the expectation is out of date")
    if not ran:
        return "fail", f"did not run to t_end = {t_end}: {status}"
    if study.expect == "bounded":
        return "pass", f"ran to t = {reached:.4g} with every monitor green; {steady_text}"
    if t_s is None:
        return "fail", f"ran to t = {reached:.4g} with every monitor green but {steady_text}"
    t0 = row.get("t_start") or 0.0
    if not on_for_as_long_again(t_s, t0, t_end):
        half = (f"t_end / 2 = {0.5 * t_end:.4g}" if t0 == 0 else
                f"halfway from its warm start at t = {t0:.4g} to t_end, {t0 + 0.5 * (t_end - t0):.4g}")
        return "fail", f"{steady_text}, later than {half}: not on for as long again"
    return "pass", f"{steady_text}; ran on to t = {reached:.4g} with every monitor green"


def series(record: dict) -> dict:
    """The history of a study's run for the report's figure: t, each monitor's quantity over its limit
    (density, Mach), the time step over the first, and Nu_hot(t)."""
    h, runc = record.get("history") or {}, (record.get("scene") or {}).get("run", {})
    out = {"t": h.get("t", [])}
    if "max_density_error" in h and runc.get("max_density_error"):
        out["density"] = [v / runc["max_density_error"] for v in h["max_density_error"]]
    if "rms_mach" in h and runc.get("max_mach"):
        out["mach"] = [v / runc["max_mach"] for v in h["rms_mach"]]
    if h.get("dt"):
        first = next((v for v in h["dt"] if math.isfinite(v)), None)
        out["dt"] = [v / first for v in h["dt"]] if first else None
    out["nu_hot"] = nu_history(record)
    return out
