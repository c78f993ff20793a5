"""Time means, row by row, of the fluid next to one wall of the SPH cavity: where the shift and the pressure disagree.

``python -m verification.wall_rows [--scene cavity_boussinesq] [--Ra 1e5] [--resolution 50] [--t-end 45]
[--average 10] [--side left] [--rows 5] [--row-width 1] [--along 0.3 0.7] [--set KEY=VALUE ...] [--threads 1]``

One run of ``--scene`` (a shipped cavity scene's name or a scene file; ``cavity_boussinesq`` unless told)
at ``--Ra`` from rest to ``--t-end``, stepped by the solver's own integrator
(:func:`sph_core.integrator.kick_drift_kick`) without the runner's steady stop, monitors or output. Over the last ``--average``
time units it bins the fluid particles by their distance from the wall ``--side`` into rows
``--row-width`` dx wide (1 unless told), keeps those whose coordinate along the wall lies in ``--along`` (fractions of its length), and
prints each row's time mean of: the distance from the wall in dx; rho/rho0 - 1 (rho/rho* - 1 where the
rest density follows temperature) and p (in rho0 U_b^2);
the wall-normal acceleration a_n of the force evaluation; the wall-normal velocity u_n after the step;
the wall-normal shift velocity du_n = dr_n / dt of the particle shifting; T; and q_n = <T du_n> / kappa,
the heat the shift carries across the row per unit area (particles fill the area with their
volumes, so the per-particle mean is the flux density), in units of the conductive flux kappa dT / L
(dT the spread of the fixed wall temperatures; 1 with fewer than two fixed walls); and the gain of the
shift's first-order velocity correction du = dr . grad u (:mod:`sph_core.shifting`), (du . u) / (dt |u|^2)
per buoyant time unit: the rate at which it accelerates a particle along its own velocity (the
particle's speed would grow as exp(gain t) from it alone).
Normal components point from the wall into the fluid, velocities are in kappa/L, accelerations in
U_b^2 / L. The first dummy layer's mean pressure follows.

The particles move at u_n + du_n, the flow's own transport across the row; a large u_n of one sign
held against a du_n of the other is the shift holding the row where the pressure would not (README,
"Where the shift carries that heat"). A row whose gain is large and positive while it is so held is
a velocity the correction feeds and the row never travels (README, "The cold wall's first row").
"""
from __future__ import annotations

import time

import numpy as np

from sphv_common.schema import SIDES


def _normal_coordinates(side: str, size) -> tuple[int, int, float, float]:
    """(normal axis, tangential axis, wall position, inward sign) of a wall side."""
    lx, ly = size
    return {"left": (0, 1, 0.0, 1.0), "right": (0, 1, lx, -1.0),
            "bottom": (1, 0, 0.0, 1.0), "top": (1, 0, ly, -1.0)}[side]


def row_means(sim, t_end: float, average: float, side: str, rows: int, along: tuple[float, float],
              width: float = 1.0) -> dict:
    """Step ``sim`` to ``t_end`` and return the per-row time means over the last ``average`` units
    (module docstring), rows ``width`` dx wide; velocities in the simulation's units (U_b)."""
    from sph_core.integrator import kick_drift_kick
    from sph_core.timestep import stable_dt

    f, w = sim.fluid, sim.walls
    size = sim.layout.size
    normal, tangent, wall, sign = _normal_coordinates(side, size)
    dx = sim.params.dx
    lo, hi = along[0] * size[tangent], along[1] * size[tangent]
    keys = ("d", "rho", "p", "a_n", "u_n", "du_n", "T", "Tdu_n", "gain")
    sums = {k: np.zeros(rows) for k in keys}
    counts = np.zeros(rows)
    d_wall = sign * ((w.x, w.y)[normal] - wall)
    first = (d_wall < 0) & (d_wall > -dx) & ((w.x, w.y)[tangent] >= lo) & ((w.x, w.y)[tangent] <= hi)
    dummy_p = 0.0
    taken = {}
    evaluate, shift = sim.evaluate, sim.shift

    def evaluate_and_take(dt):
        evaluate(dt)
        if taken.get("on"):
            pos = (f.x, f.y)
            d = sign * (pos[normal] - wall) / dx
            row = np.floor(d / width).astype(np.int64)
            keep = (row >= 0) & (row < rows) & (pos[tangent] >= lo) & (pos[tangent] <= hi)
            acc = (f.ax, f.ay)[normal]
            rest = f.rho_rest[keep] if f.rho_rest is not None else sim.params.rho0
            taken.update(keep=keep, row=row[keep], d=d[keep], rho=f.rho[keep] / rest - 1.0,
                         p=f.p[keep] - sim.params.p_b, a_n=sign * acc[keep],
                         T=f.T[keep] if f.T is not None else np.zeros(int(keep.sum())))

    def shift_and_take(dt):
        if not taken.get("on"):
            shift(dt)
            return
        before = (f.x, f.y)[normal].copy()
        u0, v0 = f.u.copy(), f.v.copy()
        shift(dt)
        keep = taken["keep"]
        taken["du_n"] = sign * ((f.x, f.y)[normal] - before)[keep] / dt
        s2 = (u0 * u0 + v0 * v0)[keep]
        fed = ((f.u - u0) * u0 + (f.v - v0) * v0)[keep]
        taken["gain"] = np.divide(fed, dt * s2, out=np.zeros_like(s2), where=s2 > 0.0)
        taken["u_n"] = sign * (f.u, f.v)[normal][keep]
        taken["Tdu_n"] = taken["T"] * taken["du_n"]

    sim.evaluate, sim.shift = evaluate_and_take, shift_and_take
    try:
        while sim.t < t_end:
            dt = min(stable_dt(sim), t_end - sim.t)
            taken.clear()
            taken["on"] = sim.t + dt > t_end - average
            kick_drift_kick(sim, dt)
            if taken["on"]:                      # (Simulation.shift moves nothing in a scene without shifting)
                for k in keys:
                    sums[k] += dt * np.bincount(taken["row"], weights=taken[k], minlength=rows)
                counts += dt * np.bincount(taken["row"], minlength=rows)
                dummy_p += dt * float(np.mean(w.p[first] - sim.params.p_b)) if first.any() else 0.0
    finally:
        del sim.evaluate, sim.shift             # the class's methods again
    with np.errstate(invalid="ignore", divide="ignore"):
        means = {k: sums[k] / counts for k in keys}
    means["weight"] = counts
    means["dummy_p"] = dummy_p / average
    return means


def main(argv=None) -> int:
    import numba

    from sph_core.simulation import Simulation
    from sphv_common.errors import SceneError
    from sphv_common.scene import load_scene
    from sphv_common.shipped import resolve_scene_path
    from sphv_common.units import buoyant

    from .cli import _Parser
    ap = _Parser(prog="python -m verification.wall_rows", description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="cavity_boussinesq", help="a cavity scene: a shipped name or a file")
    ap.add_argument("--Ra", type=float, default=1e5)
    ap.add_argument("--resolution", type=int, default=50)
    ap.add_argument("--t-end", type=float, default=45.0)
    ap.add_argument("--average", type=float, default=10.0)
    ap.add_argument("--side", choices=SIDES, default="left")
    ap.add_argument("--rows", type=int, default=5)
    ap.add_argument("--row-width", type=float, default=1.0, help="in dx")
    ap.add_argument("--along", type=float, nargs=2, default=(0.3, 0.7))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args(argv)
    if not 0.0 < args.average <= args.t_end:
        ap.error(f"--average: expected a time in (0, --t-end], got {args.average}")
    if not args.row_width > 0.0:
        ap.error(f"--row-width: expected a width above 0 (in dx), got {args.row_width}")
    numba.set_num_threads(min(args.threads, numba.config.NUMBA_NUM_THREADS))
    try:
        scene = load_scene(resolve_scene_path(args.scene),
                           [f"resolution={args.resolution}", f"fluid.Ra={args.Ra:g}", *args.set])
    except (SceneError, OSError) as err:
        ap.error(f"--scene: {err}")
    if scene["case"] != "cavity":
        ap.error(f"--scene: expected a cavity scene (case = 'cavity'), got case = {scene['case']!r}")
    sim = Simulation(scene)
    t0 = time.perf_counter()
    m = row_means(sim, args.t_end, args.average, args.side, args.rows, tuple(args.along), args.row_width)
    scales = buoyant(scene["fluid"]["Ra"], scene["fluid"]["Pr"])
    held = [scene["domain"][s]["temperature"] for s in SIDES if scene["domain"][s]["thermal"] == "fixed"]
    u_b, dtheta = scales.u_b_over_kappa, (max(held) - min(held) if len(held) > 1 else 1.0)
    print(f"{scene['name']} Ra {args.Ra:g}, {args.resolution} per side, {' '.join(args.set) or 'as shipped'}: "
          f"rows next to the {args.side} wall, along {args.along[0]:g}-{args.along[1]:g}, "
          f"mean over t = {args.t_end - args.average:g}-{args.t_end:g} ({time.perf_counter() - t0:.0f} s)")
    print("row  d/dx     rho-1       p          a_n       u_n       du_n      u_n+du_n  T        q_n      gain")
    for i in range(args.rows):
        print(f"{i:3d}  {m['d'][i]:.4f}  {m['rho'][i]:+.2e}  {m['p'][i]:+.5f}  {m['a_n'][i]:+.5f}  "
              f"{m['u_n'][i] * u_b:+.4f}  {m['du_n'][i] * u_b:+.4f}  {(m['u_n'][i] + m['du_n'][i]) * u_b:+.4f}  "
              f"{m['T'][i]:+.4f}  {m['Tdu_n'][i] / (scales.kappa * dtheta):+.4f}  {m['gain'][i]:+.3f}")
    print(f"first dummy layer: p {m['dummy_p']:+.5f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
