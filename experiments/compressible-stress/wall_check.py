"""The compressible stress's force beside the walls, against the exact one.

    .venv/bin/python experiments/compressible-stress/wall_check.py [N]     # N per side, default 40

u = (sin pi x sin pi y, 0) is no-slip on every wall of the unit cavity, and the no-slip ghost
(the odd image of the fluid at each dummy's mirror point) continues it, so the exact added
force is (eta/3) grad div u / rho. The cavity is the non-Boussinesq scene at rest temperature
(constant properties, so eta is uniform), evaluated once at its initial positions; the force is
the rates pass with the stress minus the rates pass with every tau' set to zero. Prints the largest error, in units of
eta pi^2 / 3, by distance from the nearest wall in rows, over all particles and with the corners
(fewer than 6 rows from a second wall) left out.
"""
import sys

import numpy as np

from sph_core.simulation import Simulation
from sphv_common.scene import load_scene

N = int(sys.argv[1]) if len(sys.argv) > 1 else 40
sim = Simulation(load_scene("verification/scenes/cavity_nonboussinesq.toml",
                            [f"resolution={N}", "fluid.epsilon=0.6", "fluid.properties='constant'"]))
f, w, P = sim.fluid, sim.walls, sim.params
pi = np.pi
f.u[:], f.v[:] = np.sin(pi * f.x) * np.sin(pi * f.y), 0.0
sim.evaluate()
ax, ay = f.ax.copy(), f.ay.copy()
for tau in (f.sxx, f.sxy, f.syx, f.syy, w.sxx, w.sxy, w.syx, w.syy):
    tau[:] = 0.0
sim._call("rates")
scale = P.eta * pi * pi / 3.0
ex = -scale * np.sin(pi * f.x) * np.sin(pi * f.y) / f.rho
ey = scale * np.cos(pi * f.x) * np.cos(pi * f.y) / f.rho
ex_err, ey_err = np.abs(ax - f.ax - ex) / scale, np.abs(ay - f.ay - ey) / scale
rows = np.sort(np.stack([f.x, 1.0 - f.x, f.y, 1.0 - f.y]) / P.dx, axis=0)
print(f"{N} per side; largest error / (eta pi^2 / 3), x and y components")
print(f"{'rows from the wall':>18} {'all x':>7} {'all y':>7} {'no corners x':>13} {'no corners y':>13}")
for lo, hi in ((0, 1), (1, 2), (2, 3), (3, 6), (6, np.inf)):
    m = (rows[0] >= lo) & (rows[0] < hi)
    mc = m & (rows[1] > 6.0)
    print(f"{f'{lo}-{hi}':>18} {ex_err[m].max():7.3f} {ey_err[m].max():7.3f} {ex_err[mc].max():13.3f} {ey_err[mc].max():13.3f}")
