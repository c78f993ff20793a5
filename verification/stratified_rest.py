"""The resting stratified cavity, stepped and watched: where and how fast a state that should stay at rest moves.

``python -m verification.stratified_rest [--resolution 20] [--t-end 20] [--every 0.5] [--threads 1]
[--boussinesq] [--set KEY=VALUE ...]``

The cavity heated from above (:data:`STRATIFIED`: a cold bottom at theta = -1/2, a hot top at +1/2,
adiabatic sides, started from its conduction profile with the buoyant hydrostatic pressure) is at rest
exactly, so every speed it develops is the numerics' (issue #9 must-show 4 at epsilon 0.6 with constant
properties, ``tests/test_nonboussinesq.py``; issue #8 must-show 5 with ``--boussinesq``,
``tests/test_boussinesq.py``). The start's dynamic pressure is printed first, its extremes and where
they sit, since the conservative pressure gradient is unstable where p < 0 (tensile instability); then,
every ``--every`` time units, the largest particle speed in U_b with its position and theta, and the rms
speed. ``--set`` overrides any scene key (e.g. ``numerics.shifting=none``,
``numerics.background_pressure=0.0006``). It stops early once the largest speed passes 1 U_b.

Measured with it on 2026-12-25 (20 per side, 1 thread, beside a 2-thread run; a few minutes at most each):
the start's p has its minimum, -0.047 rho0 U_b^2, at y = 0.375-0.425. With ``--set numerics.shifting=none``
the largest speed is 8.7e-4 at t = 0.5 (on the side walls' first row, y = 0.375) and 1.5e-2 at t = 1
(y = 0.425), where that minimum is; adding ``--set numerics.background_pressure=0.0006`` (p + p_b > 0
everywhere) it is 1.0e-3 at t = 1.2 (on the bottom wall), and with ``numerics.pressure_gradient=corrected``
instead 2.8e-3. As shipped (with the shift) the largest speed is 2.8e-2 at t = 2 and the run blows up
near t = 15; with the background pressure as well, near t = 14. Those runs used the mass form of the summation
density. With the scene's rest-volume density (``numerics.density_weights = "rest_volume"``;
sph_core.effects.continuity) the largest speed is 2.7e-2 U_b at t = 20 (20 per side), on the side walls'
first rows at y = 0.32-0.37; adding ``--set numerics.background_pressure=0.001`` it is 9.9e-5 at t = 20 (1.8e-4
at 40 per side), after a start transient that peaks at 1.9e-3 (1.6e-3) near t = 0.2. The scenes carry no
background pressure: it moves nu_hot at epsilon 0.005 by -0.69 % from the Boussinesq scene's (40 per side).
"""
from __future__ import annotations

import argparse

import numpy as np

STRATIFIED = ("domain.left.thermal='adiabatic'", "domain.right.thermal='adiabatic'",
              "domain.bottom.thermal='fixed'", "domain.bottom.temperature=-0.5",
              "domain.top.thermal='fixed'", "domain.top.temperature=0.5",
              "initial.temperature_profile='conduction'", "initial.kind='hydrostatic'")
"""The cavity heated from above (hot top, cold bottom, adiabatic sides) from its conduction state: a
stable stratification along gravity, whose exact solution is rest."""

NONBOUSSINESQ = ("fluid.epsilon=0.6", "fluid.properties='constant'", "run.wall_ramp=0")
"""The non-Boussinesq case of issue #9 must-show 4: epsilon 0.6, constant properties, walls at their
temperatures from the start."""


def simulation(resolution: int, boussinesq: bool = False, sets=()):
    """The stratified cavity (non-Boussinesq at epsilon 0.6 unless ``boussinesq``) at ``resolution``."""
    from sph_core.simulation import Simulation
    from sphv_common.scene import SCENE_DIR, load_scene
    name, extra = ("cavity_boussinesq", ()) if boussinesq else ("cavity_nonboussinesq", NONBOUSSINESQ)
    return Simulation(load_scene(SCENE_DIR / f"{name}.toml", [f"resolution={resolution}", *extra, *STRATIFIED,
                                                               *sets]))


def largest_speed(sim) -> tuple[float, int]:
    """(max_a |u_a| in U_b, a) over the fluid."""
    f = sim.fluid
    speed = np.sqrt(f.u * f.u + f.v * f.v)
    a = int(np.argmax(speed))
    return float(speed[a]), a


def main(argv=None) -> int:
    import numba

    from sph_core.integrator import kick_drift_kick
    from sph_core.timestep import stable_dt
    p = argparse.ArgumentParser(prog="python -m verification.stratified_rest", description=__doc__.split("\n")[0])
    p.add_argument("--resolution", type=int, default=20)
    p.add_argument("--t-end", type=float, default=20.0)
    p.add_argument("--every", type=float, default=0.5)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--boussinesq", action="store_true", help="the Boussinesq cavity instead of epsilon 0.6")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    args = p.parse_args(argv)
    numba.set_num_threads(args.threads)
    sim = simulation(args.resolution, args.boussinesq, args.sets)
    sim.evaluate()
    f = sim.fluid
    lo, hi = int(np.argmin(f.p)), int(np.argmax(f.p))
    print(f"start: p from {f.p[lo]:+.4f} (x {f.x[lo]:.3f}, y {f.y[lo]:.3f}) to {f.p[hi]:+.4f} "
          f"(x {f.x[hi]:.3f}, y {f.y[hi]:.3f}) in rho0 U_b^2 (buoyant units, U_b = 1; "
          f"rho0 c0^2 = {sim.params.rho0 * sim.params.c0 ** 2:g})")
    report = 0.0
    while sim.t < args.t_end:
        kick_drift_kick(sim, stable_dt(sim))
        if sim.t >= report:
            top, a = largest_speed(sim)
            rms = float(np.sqrt(np.mean(f.u * f.u + f.v * f.v)))
            print(f"t {sim.t:7.3f}  largest speed {top:.3e} U_b at (x {f.x[a]:.3f}, y {f.y[a]:.3f}), "
                  f"theta {f.T[a]:+.3f}; rms {rms:.2e}", flush=True)
            report += args.every
            if not top <= 1.0:
                print("stopped: the largest speed passed 1 U_b")
                break
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
