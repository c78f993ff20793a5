"""Body force: a uniform acceleration g on every fluid particle.

The per-particle body acceleration arrays (bx, by) are also what the wall
condition extrapolates pressure with (Adami et al. 2012, eq. 27), so a later
per-particle body force (buoyancy) enters the wall pressure correctly.
"""
import numpy as np


def uniform_body_force(n, g):
    """Body acceleration arrays (bx, by) of n particles under a uniform g."""
    return np.full(n, float(g[0])), np.full(n, float(g[1]))


def terms(cfg):
    """The per-particle body acceleration (bx, by) added to the force of the rates pass."""
    from ..assembly import Term
    if not cfg.body:
        return []
    return [Term("body force", "rates", "m_a b_a", finish="fx += d_m * d_bx\nfy += d_m * d_by", order=1)]
