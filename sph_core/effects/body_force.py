"""Body force: a uniform acceleration g on every fluid particle.

The per-particle body acceleration arrays (bx, by) are also what the wall
condition extrapolates pressure with (Adami et al. 2012, eq. 27), so a later
per-particle body force (buoyancy) enters the wall pressure correctly.
"""
import numpy as np


def uniform_body_force(n, g):
    """Body acceleration arrays (bx, by) of n particles under a uniform g."""
    return np.full(n, float(g[0])), np.full(n, float(g[1]))
