"""Once per time unit, the fluid particles' closest distances to the four walls and the largest density error.

    PYTHONPATH=<code> python experiments/shift-wall-images/closest.py [RESOLUTION [T_END]]

The Boussinesq cavity at Ra 1e5 (default 50 per side to t = 19), stepped with the solver's own
integrator and time step; distances in dx, in the order left, right, bottom, top.
"""
import sys

import numpy as np

from sph_core.integrator import kick_drift_kick
from sph_core.simulation import Simulation
from sph_core.timestep import stable_dt
from sphv_common.scene import load_scene

resolution = int(sys.argv[1]) if len(sys.argv) > 1 else 50
t_end = float(sys.argv[2]) if len(sys.argv) > 2 else 19.0
scene = load_scene("verification/scenes/cavity_boussinesq.toml", [f"resolution={resolution}", "fluid.Ra=1e5"])
sim = Simulation(scene)
f, dx, (lx, ly) = sim.fluid, sim.params.dx, scene["domain"]["size"]
next_print = 0.0
while sim.t < t_end:
    kick_drift_kick(sim, min(stable_dt(sim), t_end - sim.t))
    if sim.t >= next_print:
        next_print += 1.0
        error = np.abs(f.rho / sim.params.rho0 - 1.0)
        gaps = (f.x.min(), lx - f.x.max(), f.y.min(), ly - f.y.max())
        print(f"t = {sim.t:6.2f}  closest to the walls (dx): " + " ".join(f"{g / dx:.3f}" for g in gaps)
              + f"  largest |rho/rho0 - 1|: {error.max():.4f}", flush=True)
