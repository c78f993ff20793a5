"""The shift's particle-count gradient on the wall rows of a regular lattice slid along the walls.

    PYTHONPATH=<code> python experiments/shift-wall-images/fixed_point.py

Builds the Boussinesq cavity at 20 per side, moves every fluid particle by s dx along x (the
dummies stay), evaluates once and prints the mean y component of the shift's count gradient
gc = V_lat sum_b [1 + R (W_ab/W(dx))^4] grad W_ab on the first three rows over 0.3 < x < 0.7.
The shift moves a particle by -A h U dt gc, so a positive gc_y pulls the row towards the bottom
wall. With the shipped shift the unslid lattice is a fixed point (gc = 0 to round-off), a slid
one is not; with this experiment's patch both are.
"""
import numpy as np

from sph_core.simulation import Simulation
from sphv_common.scene import load_scene

scene = load_scene("verification/scenes/cavity_boussinesq.toml", ["resolution=20", "fluid.Ra=1e5"])
for s in (0.0, 0.25, 0.5):
    sim = Simulation(scene)
    dx = sim.params.dx
    sim.fluid.x[:] += s * dx
    sim.evaluate()
    f = sim.fluid
    means = []
    for row in range(3):
        sel = (np.abs(f.y - (row + 0.5) * dx) < 1e-9) & (f.x > 0.3) & (f.x < 0.7)
        means.append(np.mean(f.gc[sel, 1]))
    print(f"slide s = {s:4.2f} dx: mean gc_y on rows 0, 1, 2: " + "  ".join(f"{m:+.3e}" for m in means))
