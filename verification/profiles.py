"""A run's centreline profiles against another solver's: the gate kind ``of = "profile"``.

Both solvers sample the same lines at the same ``PROFILE_POINTS`` = 101 points
0..1 of the wall-to-wall coordinate (``references.metrics``,
``sph_core.diagnostics``): ``u_profile`` u(x = Lx/2, y), ``v_profile``
v(x, y = Ly/2), ``T_profile`` T(x, y = Ly/2). The deviation of a profile a from
the reference profile b is its largest pointwise difference over the
reference's scale (issue #8 must-show 4, "within 2 % of the reference maximum
at every sample point"):

    d = max_i |a_i - b_i| / S,   S = max_i |b_i|            (velocities)
    d = max_i |theta_a,i - theta_b,i|,  theta = (T - T_c) / (T_h - T_c)   (temperature)

A temperature's zero is a convention (the scenes put it at the mean wall
temperature), so T is compared as theta of each run's own wall temperatures,
whose scale, the hot-to-cold difference, is 1.

The two end points lie on the walls, where the FiPy profile takes the wall's
value and the SPH probe fits its fluid neighbours linearly (``sph_core.probe``,
``sph_core.diagnostics.sample``); they count, as the issue asks, and the note
also gives the largest deviation over the 99 interior points.
"""
from __future__ import annotations

import numpy as np

PROFILES = ("u_profile", "v_profile", "T_profile")


def _wall_theta(record: dict):
    """(T_hot, T_cold) of a record's scene: its hottest and coldest fixed-temperature walls."""
    dom = record["scene"]["domain"]
    fixed = [float(dom[s]["temperature"]) for s in ("left", "right", "bottom", "top")
             if dom[s].get("kind") == "wall" and dom[s].get("thermal") == "fixed"]
    if len(fixed) < 2 or max(fixed) == min(fixed):
        raise ValueError("the scene has no hot and cold fixed-temperature walls")
    return max(fixed), min(fixed)


def as_theta(record: dict, values: np.ndarray) -> np.ndarray:
    """theta = (T - T_c) / (T_h - T_c) from the record's own wall temperatures."""
    t_hot, t_cold = _wall_theta(record)
    return (values - t_cold) / (t_hot - t_cold)


def deviation(record: dict, reference: dict, metric: str) -> tuple[float | None, str]:
    """(d of the module docstring, a note: where the largest difference sits, or why there is no d)."""
    if metric not in PROFILES:
        return None, f"{metric!r} is not a profile ({', '.join(PROFILES)})"
    a, b = record["metrics"].get(metric), reference["metrics"].get(metric)
    if a is None or b is None:
        return None, f"{metric} missing from the {'run' if a is None else 'reference'}'s record"
    pa = np.asarray(record["metrics"]["profile_points"], dtype=float)
    pb = np.asarray(reference["metrics"]["profile_points"], dtype=float)
    if pa.shape != pb.shape or not np.allclose(pa, pb):
        return None, "the two profiles are sampled at different points"
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if metric == "T_profile":
        try:
            diff = np.abs(as_theta(record, a) - as_theta(reference, b))
        except ValueError as err:
            return None, str(err)
    else:
        scale = float(np.max(np.abs(b)))
        if scale == 0.0:
            return None, "the reference profile is zero everywhere"
        diff = np.abs(a - b) / scale
    if not np.all(np.isfinite(diff)):
        return None, "non-finite values in a profile"
    i = int(np.argmax(diff))
    return float(diff[i]), (f"largest at {pa[i]:.2f} of the line; {np.max(diff[1:-1]):.2%} without the two "
                            f"wall points")
