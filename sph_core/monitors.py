"""Monitors: cheap checks of a running simulation, and the steady-state criterion.

Each monitor returns ``None`` or a line naming itself, the time and the worst
particle (by id); the runner stops on the first that trips, keeps the last
good checkpoint and ends with status ``monitor: ...`` (exit 1 at the command).

* ``nan``: every fluid array finite;
* ``density``: max |rho_a / rho0 - 1| <= ``run.max_density_error`` (against each
  particle's own rest density rho*_a where it follows temperature; the weakly
  compressible model is meant to keep density within about 1 %: Monaghan 1994);
* ``mach``: the rms Mach number sqrt(2 KE / (M c0^2)) <= ``run.max_mach``
  (kinetic energy bounded by the sound speed the scene chose);
* ``escaped``: no fluid particle beyond a wall;
* ``dt``: the time step above ``run.min_dt_fraction`` of the first one.

The quantity each monitor watches (:func:`measures`) is recorded in the run's
history at every diagnostics time, so a report shows how near its limit a run
came, not only whether it tripped.

Steady state (:func:`steady`): over the last ``run.steady_window`` time units
the relative change of every monitored total (kinetic energy, the heat of
each fixed-temperature wall side, and, relative to that heat, the heat's
first moment about the mid-plane between a hot and a cold wall and, where
the rest density follows temperature, the heat content), from the mean
of the window's first half to that of its second, per time unit, is below
``run.steady_tolerance``. One criterion for every scene.
"""
from __future__ import annotations

import numpy as np


def _at(sim, a) -> str:
    return f"at t = {sim.t:.6g}, particle {int(sim.fluid.pid[a])}"


def density_error(sim) -> tuple[np.ndarray, str]:
    """|rho_a / rest_a - 1| of every fluid particle and the name of the rest density (rho0, or rho*)."""
    f, P = sim.fluid, sim.params
    rest, name = (P.rho0, "rho0") if f.rho_rest is None else (f.rho_rest, "rho*")
    return np.abs(f.rho / rest - 1.0), name


def rms_mach(sim) -> float:
    """sqrt(sum m |u|^2 / sum m) / c0 (= sqrt(2 KE / (M c0^2)))."""
    f = sim.fluid
    return float(np.sqrt(np.sum(f.m * (f.u * f.u + f.v * f.v)) / np.sum(f.m))) / sim.params.c0


def escaped(sim) -> np.ndarray:
    """Mask of the fluid particles beyond a (non-periodic) wall."""
    f = sim.fluid
    lx, ly = sim.layout.size
    px, py = sim.layout.periodic
    out = np.zeros(f.n, dtype=bool)
    if not px:
        out |= (f.x < 0.0) | (f.x > lx)
    if not py:
        out |= (f.y < 0.0) | (f.y > ly)
    return out


def measures(sim, dt: float) -> dict[str, float]:
    """The monitored quantities of a moving fluid at this time, as the history records them: the largest
    density error, the rms Mach number, the count of escaped particles and the stable time step ``dt``
    (the ``dt`` monitor compares it with the first). Empty for a scene without velocities."""
    if sim.fluid.u is None:
        return {}
    return {"max_density_error": float(np.max(density_error(sim)[0])), "rms_mach": rms_mach(sim),
            "escaped": float(np.count_nonzero(escaped(sim))), "dt": float(dt)}


def check(sim, runc: dict, dt: float, dt0: float) -> str | None:
    """The first tripped monitor's line, or None."""
    f = sim.fluid
    for name, arr in f.arrays().items():
        if arr.dtype.kind == "f" and not np.isfinite(arr).all():
            bad = np.flatnonzero(~np.isfinite(arr.reshape(arr.shape[0], -1)).all(axis=1))[0]
            return f"monitor: nan: {name} is not finite {_at(sim, bad)}"
    if f.u is not None:
        err, name = density_error(sim)
        a = int(np.argmax(err))
        if err[a] > runc["max_density_error"]:
            return (f"monitor: density: |rho/{name} - 1| = {err[a]:.3g} > {runc['max_density_error']:g} "
                    f"(run.max_density_error) {_at(sim, a)}")
        mach = rms_mach(sim)
        if mach > runc["max_mach"]:
            return (f"monitor: mach: rms Mach number {mach:.3g} > {runc['max_mach']:g} (run.max_mach) "
                    f"{_at(sim, int(np.argmax(f.u * f.u + f.v * f.v)))}")
        out = escaped(sim)
        if out.any():
            return f"monitor: escaped: a particle is beyond a wall {_at(sim, int(np.flatnonzero(out)[0]))}"
    if dt < runc["min_dt_fraction"] * dt0:
        return f"monitor: dt: time step {dt:.3g} fell below {runc['min_dt_fraction']:g} of the first ({dt0:.3g}) at t = {sim.t:.6g}"
    return None


def steady(history: dict[str, list[float]], runc: dict, sides=None) -> float | None:
    """The steady residual, or None while the history is shorter than the window.

    For each monitored total (kinetic energy, and the heat of each wall side in
    ``sides``, all sides if None): the change of its mean from the first to the
    second half of the last ``run.steady_window`` time units, relative to its
    mean over the window, per time unit (divided by half the window); the
    residual is the largest. Half-window means, not the end points: the wall
    heats of a particle method scatter from sample to sample (4.5 % in the
    Boussinesq cavity at Ra 1e5, 50 per side), and an end-point difference
    reads that scatter as change. Pass only the fixed-temperature sides: an
    adiabatic side's heat is noise about zero, and its relative change says
    nothing.

    Two totals change relative to the wall heat Q (the largest mean |heat_SIDE|
    of the watched sides), not to their own size, which may be near zero.
    The heat's first moment about the mid-plane between the walls,
    M = sum_a m_a T_a (s_a - 1/2) (``heat_moment``, s the distance from the hot
    wall over the wall-to-wall distance L; :func:`.diagnostics.heat_moment`),
    whose rate is (1/L) integral q.n dV - (Q_hot + Q_cold) / 2, the mean over
    the planes between the walls of the heat each carries less the mean of the
    walls' (Q_cold the heat the cold wall takes out), so |dM/dt| / Q is the
    planes' mean relative flux imbalance, zero at a steady state whatever the
    discretisation: it catches a core that still gains heat on the hot side
    while the walls and the kinetic energy have settled (issue #8: at Ra 1e6,
    200 per side, a chain run read steady with the mid-plane heat 2.8 % below
    the hot wall's). About the mid-plane, so that the heat content's own
    wandering does not enter it: the walls' net heat over a 5-unit window
    scatters by 0.1-0.8 % of Q at Ra 1e6, 100 per side (the full suite's record
    of 2026-12-16), and the heat content with it. And, where the rest density
    follows temperature, the heat content H = sum_a m_a T_a (``heat``), which
    fixes the thermodynamic pressure, P = 1 + 2 epsilon H / M_total exactly,
    and whose rate is the walls' net heat: so a gas still cooling reads as
    unsteady (issue #9's runs at epsilon 0.6, Ra 1e5, 100 per side stopped with
    P still falling by 4e-4 of itself per time unit, and P moved by a further
    0.3 % when run on). Where P is a result, that scatter is part of it.

    A watched total with NaN in the window (a quantity first recorded after
    a resume from an older checkpoint, padded so) gives None: not yet known.
    """
    t = np.asarray(history.get("t", []))
    window = runc["steady_window"]
    if t.size < 4 or t[-1] - t[0] < window:
        return None
    t_mid, t_start = t[-1] - 0.5 * window, t[-1] - window * (1 + 1e-9)
    first = (t >= t_start) & (t < t_mid)
    second = t >= t_mid
    if not first.any() or not second.any():
        return None
    window_mask = first | second
    walls = [k for k in history if k.startswith("heat_") and k != "heat_moment" and (sides is None or k[5:] in sides)]
    keys = ["kinetic_energy"] + walls + ["heat_moment"] + (["heat"] if "p_th_ratio" in history else [])
    means = {}
    for key in keys:
        if key not in history:
            continue
        v = np.asarray(history[key], dtype=float)
        if not np.isfinite(v[window_mask]).all():
            return None
        means[key] = (float(np.mean(v[first])), float(np.mean(v[second])), float(np.mean(v[window_mask])))
    q = max((abs(means[k][2]) for k in walls if k in means), default=0.0)
    worst = 0.0
    for key, (m1, m2, mean) in means.items():
        if key in ("heat", "heat_moment"):
            if q == 0.0:
                continue   # no wall heat to measure the heat content's change against
            scale = q
        else:
            scale = abs(mean)
        worst = max(worst, abs(m2 - m1) / max(scale, 1e-300) / (0.5 * window))
    return worst


def fixed_sides(scene: dict) -> tuple[str, ...]:
    """The wall sides held at a fixed temperature (whose heats the steady criterion watches)."""
    from sphv_common.schema import SIDES
    dom = scene["domain"]
    return tuple(s for s in SIDES if dom[s]["kind"] == "wall" and dom[s].get("thermal") == "fixed")
