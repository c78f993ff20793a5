"""Metrics of a finished SPH run, per verification case, from its final particles.

Every metric compares the particles with an exact solution of
:mod:`verification.analytic` at the run's final time:

* conduction: ``l2_rel_error`` = ||T - T_exact||_2 / ||T_exact - T_wall||_2 over particles;
* taylor_green: ``decay_rel_error`` = |max|u| - U exp(-8 pi^2 t/Re)| / (U exp(-8 pi^2 t/Re)),
  ``l1_velocity_error`` = sum |u - u_exact| / sum |u_exact| (vector magnitudes),
  ``mode_amplitude_rel_error`` = |A - 1| with A = sum u.u_exact / sum |u_exact|^2,
  the least-squares amplitude of the exact mode in the particle velocities (a
  diagnostic: it measures the decay rate free of the particle noise that
  max|u| picks up);
* poiseuille: ``centerline_rel_error`` = |<u> - <u_exact>| / <u_exact> over the two
  particle rows next to the centre line, u_exact the start-up solution at t_end
  (which equals the steady one to within ``transient_fraction``);
* hydrostatic: ``max_speed_over_c0`` and ``particles_escaped`` (fluid particles
  at or beyond a wall line).
* cavity (from the run's ``cavity`` diagnostics, :func:`sph_core.diagnostics.cavity`),
  de Vahl Davis' (1983) definitions, velocities in kappa/L (:mod:`sphv_common.units`):
  ``nu_hot``, ``nu_cold`` = Q L / (k phi dtheta H), Q the heat the hot wall passes in and the
  cold wall takes out, from the energy equation's own wall-fluid pair terms (so that
  d/dt sum m c_p T = sum of the walls' Q holds to round-off), H the wall length, L the
  distance between them, and phi = V/dx^2 the particles' volume fraction at rest: with
  summation density the particle volumes are 1/sigma, and they tile phi of the domain
  (phi = 1/1.0105 at h = 1.3 dx), so the discrete fluid's heat capacity per unit area
  and every pair flux of an exact linear profile carry phi (pure conduction gives
  Q = phi k dtheta H / L exactly); dividing by the fluid's own conductive flux makes
  the conduction limit 1. ``nu_hot_raw`` is Q L / (k dtheta H), without phi; ``energy_imbalance`` = |nu_hot - nu_cold| / nu_hot;
  ``nu_mid``, the heat flux through the mid-plane (convective plus conductive) on the
  same scale; the local hot-wall Nu per particle row with ``nu_max``, ``y_nu_max``,
  ``nu_min``; ``u_max`` (``y_u_max``) on x = Lx/2 and ``v_max`` (``x_v_max``) on
  y = Ly/2, each refined by a parabola through the sampled maximum and its
  neighbours, and the profiles u(y), v(x), T(x) at the reference's 101 points.
* slot (hot wall theta = 1/2 at x = 0, cold -1/2 at x = 1, periodic along gravity):
  ``v_profile_rel_error`` = max_a |v_a - v(x_a)| / max |v|, with the exact steady
  Boussinesq profile v(x) = (x^3/6 - x^2/4 + x/12) / nu in buoyant units (from
  nu v'' = -theta, theta = 1/2 - x, no net flux), and ``u_rms_over_vmax``.
"""
from __future__ import annotations

import math

import numpy as np

from . import analytic


def compute(scene: dict, fields: dict[str, np.ndarray], result: dict) -> dict:
    """The case's metrics as a plain dict."""
    case = scene["case"]
    fn = _CASES.get(case)
    if fn is None:
        return {}
    return fn(scene, fields, result)


def _conduction(scene, f, result):
    dom = scene["domain"]
    t_wall = dom["left"]["temperature"]
    par = result["parameters"]
    exact = analytic.conduction_square(f["x"], f["y"], result["t_end"], par["kappa"], dom["size"],
                                       t_wall, scene["initial"]["temperature"])
    err = np.linalg.norm(f["T"] - exact) / np.linalg.norm(exact - t_wall)
    return {"l2_rel_error": float(err), "t_max": float(f["T"].max()), "t_min": float(f["T"].min())}


def _taylor_green(scene, f, result):
    nu = result["parameters"]["nu"]
    amp, length = scene["initial"]["U"], scene["domain"]["size"][0]
    speed = np.hypot(f["u"], f["v"])
    exact_max = analytic.taylor_green_speed_max(result["t_end"], nu, amp, length)
    ue, ve = analytic.taylor_green_velocity(f["x"], f["y"], result["t_end"], nu, amp, length)
    l1 = np.sum(np.hypot(f["u"] - ue, f["v"] - ve)) / np.sum(np.hypot(ue, ve))
    mode = np.sum(f["u"] * ue + f["v"] * ve) / np.sum(ue * ue + ve * ve)
    return {"decay_rel_error": float(abs(speed.max() - exact_max) / exact_max),
            "speed_max": float(speed.max()), "speed_max_exact": exact_max,
            "l1_velocity_error": float(l1), "mode_amplitude_rel_error": float(abs(mode - 1.0))}


def _poiseuille(scene, f, result):
    par = result["parameters"]
    width = scene["domain"]["size"][1]
    force = scene["body_force"]["g"][0]
    dx = par["dx"]
    near = np.abs(f["y"] - 0.5 * width) < dx
    exact = analytic.poiseuille_velocity(f["y"][near], result["t_end"], force, par["nu"], width)
    steady = analytic.poiseuille_velocity(f["y"][near], math.inf, force, par["nu"], width)
    centre = float(np.mean(f["u"][near]))
    return {"centerline_rel_error": float(abs(centre - exact.mean()) / exact.mean()),
            "centerline_velocity": centre, "centerline_exact": float(exact.mean()),
            "transient_fraction": float(abs(steady.mean() - exact.mean()) / steady.mean()),
            "max_cross_velocity": float(np.abs(f["v"]).max())}


def _hydrostatic(scene, f, result):
    par = result["parameters"]
    lx, ly = scene["domain"]["size"]
    dom = scene["domain"]
    escaped = np.zeros(f["x"].size, dtype=bool)
    if dom["left"]["kind"] == "wall":
        escaped |= (f["x"] <= 0.0) | (f["x"] >= lx)
    if dom["bottom"]["kind"] == "wall":
        escaped |= (f["y"] <= 0.0) | (f["y"] >= ly)
    speed = np.hypot(f["u"], f["v"])
    return {"max_speed_over_c0": float(speed.max() / par["c0"]), "particles_escaped": int(escaped.sum())}


def _cavity(scene, f, result):
    from references.metrics import PROFILE_POINTS, _parabola_peak   # the FiPy result's points and peak rule
    from sphv_common.units import buoyant

    c = result.get("cavity")
    if not c:
        return {}
    fluid = scene["fluid"]
    to_kappa = buoyant(fluid["Ra"], fluid["Pr"]).u_b_over_kappa
    lx, ly = c["size"]
    vertical = c["hot"] in ("left", "right")
    wall_len, gap = (ly, lx) if vertical else (lx, ly)
    scale = c["k"] * c["volume_fraction"] * c["dtheta"] * wall_len / gap
    nu_hot = c["wall_heat"][c["hot"]] / scale
    nu_cold = -c["wall_heat"][c["cold"]] / scale
    rows = np.asarray(c["hot_rows_heat"]) / (c["k"] * c["volume_fraction"] * c["dtheta"] * c["dx"] / gap)
    s_rows = (np.arange(rows.size) + 0.5) * c["dx"]
    y_nmax, nu_max = _parabola_peak(s_rows, rows, int(np.argmax(rows)))
    pts = np.asarray(c["profile_points"])
    assert pts.size == PROFILE_POINTS
    u = np.asarray(c["u_profile"]) * to_kappa
    v = np.asarray(c["v_profile"]) * to_kappa
    y_u, u_max = _parabola_peak(pts * ly, u, int(np.argmax(u)))
    x_v, v_max = _parabola_peak(pts * lx, v, int(np.argmax(v)))
    hist = result.get("history") or {}
    return {
        "nu_hot": nu_hot, "nu_cold": nu_cold, "energy_imbalance": abs(nu_hot - nu_cold) / abs(nu_hot),
        "nu_hot_raw": nu_hot * c["volume_fraction"],
        "nu_mid": c["midplane_heat"] / (c["kappa"] * c["dtheta"] * wall_len / gap),
        "nu_max": nu_max, "y_nu_max": y_nmax, "nu_min": float(rows.min()),
        "u_max": u_max, "y_u_max": y_u, "v_max": v_max, "x_v_max": x_v,
        "profile_points": pts.tolist(), "u_profile": u.tolist(), "v_profile": v.tolist(),
        "T_profile": c["T_profile"], "nu_local_hot": rows.tolist(),
        "steady_residual": _steady_residual(hist, scene["run"], scene),
        "average_samples": (c.get("average") or {}).get("samples", 0),
        "time_to_steady": result["t_end"] if result.get("stopped_by") == "steady_state" else None,
        **_variable_density(result),
    }


def _variable_density(result):
    """p_th_ratio, max_density_error, neighbour counts and mass_drift of a non-Boussinesq run."""
    vd = result.get("variable_density")
    if not vd:
        return {}
    return {"p_th_ratio": vd["p_th_ratio"], "max_density_error": vd["max_density_error"],
            "neighbours_min": vd["neighbours"]["min"], "neighbours_mean": vd["neighbours"]["mean"],
            "neighbours_max": vd["neighbours"]["max"], "mass_drift": vd["mass_drift"]}


def _slot(scene, f, result):
    nu = result["parameters"]["nu"]
    x = f["x"]
    exact = (x ** 3 / 6 - x ** 2 / 4 + x / 12) / nu
    s = np.linspace(0.0, 1.0, 2001)
    peak = float(np.max(np.abs((s ** 3 / 6 - s ** 2 / 4 + s / 12) / nu)))
    return {"v_profile_rel_error": float(np.max(np.abs(f["v"] - exact)) / peak),
            "u_rms_over_vmax": float(np.sqrt(np.mean(f["u"] ** 2)) / peak)}


def _steady_residual(history, runc, scene=None):
    from sph_core.monitors import fixed_sides, steady
    return steady(history, runc, fixed_sides(scene) if scene else None) if history else None


_CASES = {"conduction": _conduction, "taylor_green": _taylor_green,
          "poiseuille": _poiseuille, "hydrostatic": _hydrostatic, "cavity": _cavity,
          "slot": _slot}
