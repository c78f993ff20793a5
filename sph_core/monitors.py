"""Monitors: cheap checks of a running simulation, and the steady-state criterion.

Each monitor returns ``None`` or a line naming itself, the time and the worst
particle (by id); the runner stops on the first that trips, keeps the last
good checkpoint and ends with status ``monitor: ...`` (exit 1 at the command).

* ``nan``: every fluid array finite;
* ``density``: max |rho_a / rho0 - 1| <= ``run.max_density_error`` (the weakly
  compressible model is meant to keep density within about 1 %: Monaghan 1994);
* ``mach``: the rms Mach number sqrt(2 KE / (M c0^2)) <= ``run.max_mach``
  (kinetic energy bounded by the sound speed the scene chose);
* ``escaped``: no fluid particle beyond a wall;
* ``dt``: the time step above ``run.min_dt_fraction`` of the first one.

Steady state (:func:`steady`): over the last ``run.steady_window`` time units
the relative change of every monitored total (kinetic energy and the heat of
each wall side), divided by the window, is below ``run.steady_tolerance``
(per time unit). One criterion for every scene.
"""
from __future__ import annotations

import numpy as np


def _at(sim, a) -> str:
    return f"at t = {sim.t:.6g}, particle {int(sim.fluid.pid[a])}"


def check(sim, runc: dict, dt: float, dt0: float) -> str | None:
    """The first tripped monitor's line, or None."""
    f, P = sim.fluid, sim.params
    for name, arr in f.arrays().items():
        if arr.dtype.kind == "f" and not np.isfinite(arr).all():
            bad = np.flatnonzero(~np.isfinite(arr.reshape(arr.shape[0], -1)).all(axis=1))[0]
            return f"monitor: nan: {name} is not finite {_at(sim, bad)}"
    if f.u is not None:
        err = np.abs(f.rho / P.rho0 - 1.0)
        a = int(np.argmax(err))
        if err[a] > runc["max_density_error"]:
            return (f"monitor: density: |rho/rho0 - 1| = {err[a]:.3g} > {runc['max_density_error']:g} "
                    f"(run.max_density_error) {_at(sim, a)}")
        speed2 = f.u * f.u + f.v * f.v
        mach = float(np.sqrt(np.sum(f.m * speed2) / np.sum(f.m))) / P.c0
        if mach > runc["max_mach"]:
            return (f"monitor: mach: rms Mach number {mach:.3g} > {runc['max_mach']:g} (run.max_mach) "
                    f"{_at(sim, int(np.argmax(speed2)))}")
        lx, ly = sim.layout.size
        px, py = sim.layout.periodic
        out = np.zeros(f.n, dtype=bool)
        if not px:
            out |= (f.x < 0.0) | (f.x > lx)
        if not py:
            out |= (f.y < 0.0) | (f.y > ly)
        if out.any():
            return f"monitor: escaped: a particle is beyond a wall {_at(sim, int(np.flatnonzero(out)[0]))}"
    if dt < runc["min_dt_fraction"] * dt0:
        return f"monitor: dt: time step {dt:.3g} fell below {runc['min_dt_fraction']:g} of the first ({dt0:.3g}) at t = {sim.t:.6g}"
    return None


def steady(history: dict[str, list[float]], runc: dict) -> float | None:
    """The steady residual (largest relative change per time unit over the window), or None
    while the history is shorter than the window."""
    t = np.asarray(history.get("t", []))
    window = runc["steady_window"]
    if t.size < 2 or t[-1] - t[0] < window:
        return None
    j = int(np.searchsorted(t, t[-1] - window, side="right")) - 1
    span = t[-1] - t[j]
    worst = 0.0
    for key, values in history.items():
        if key != "kinetic_energy" and not key.startswith("heat_"):
            continue   # the heat content of a symmetric cavity is near zero: its relative change says nothing
        v = np.asarray(values)
        scale = max(abs(v[-1]), abs(v[j]), 1e-300)
        worst = max(worst, abs(v[-1] - v[j]) / scale / span)
    return worst
