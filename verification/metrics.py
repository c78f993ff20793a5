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


_CASES = {"conduction": _conduction, "taylor_green": _taylor_green,
          "poiseuille": _poiseuille, "hydrostatic": _hydrostatic}
