"""Time-step control: the smallest of the acoustic, viscous, thermal and body-force limits.

    dt = min( cfl h / (c0 + |v|max),                  (Monaghan 1992; Morris et al. 1997)
              visc_safety h^2 / nu,                   (Morris et al. 1997, eq. 23: 0.125)
              therm_safety h^2 / kappa,               (Cleary & Monaghan 1999)
              force_safety sqrt(h / |a|max) ).        (Monaghan 1992)

Limits of effects a scene does not have are skipped.
"""
from __future__ import annotations

import math

import numpy as np


def limits(sim) -> dict[str, float]:
    """Every applicable limit, by name."""
    P, num, f = sim.params, sim.scene["numerics"], sim.fluid
    out = {}
    if f.u is not None:
        vmax = math.sqrt(float(np.max(f.u * f.u + f.v * f.v))) if f.n else 0.0
        out["acoustic"] = num["cfl"] * P.h / (P.c0 + vmax)
        amax = math.sqrt(float(np.max(f.ax * f.ax + f.ay * f.ay))) if f.n else 0.0
        if amax > 0.0:
            out["force"] = num["force_safety"] * math.sqrt(P.h / amax)
    if P.nu:
        out["viscous"] = num["visc_safety"] * P.h * P.h / P.nu
    if P.kappa:
        out["thermal"] = num["therm_safety"] * P.h * P.h / P.kappa
    return out


def stable_dt(sim) -> float:
    """The time step the scene allows now."""
    lim = limits(sim)
    if not lim:
        raise RuntimeError("no time-step limit applies: the scene has no dynamic effect")
    return min(lim.values())
