"""Time-step control: the smallest of the acoustic, viscous, thermal and body-force limits.

    dt = min( cfl h / (c0 + |v|max),                  (Monaghan 1992; Morris et al. 1997)
              visc_safety h^2 / nu,                   (Morris et al. 1997, eq. 23: 0.125)
              therm_safety h^2 / kappa,               (Cleary & Monaghan 1999)
              force_safety sqrt(h / |a|max) ).        (Monaghan 1992)

Limits of effects a scene does not have are skipped. With a smoothing length
per particle the acoustic and force limits take the smallest h, and with
effect ``variable_properties`` (or a rest density that follows temperature) the
viscous and thermal limits are taken per particle, min_a h_a^2 rho_a / eta_a
and min_a h_a^2 rho_a c_p / k_a: a hot gas particle's nu and kappa are several
times their values at T0.
"""
from __future__ import annotations

import math

import numpy as np


def limits(sim) -> dict[str, float]:
    """Every applicable limit, by name."""
    P, num, f = sim.params, sim.scene["numerics"], sim.fluid
    out = {}
    h = P.h if f.h is None else float(f.h.min())
    if f.u is not None:
        vmax = math.sqrt(float(np.max(f.u * f.u + f.v * f.v))) if f.n else 0.0
        out["acoustic"] = num["cfl"] * h / (P.c0 + vmax)
        amax = math.sqrt(float(np.max(f.ax * f.ax + f.ay * f.ay))) if f.n else 0.0
        if amax > 0.0:
            out["force"] = num["force_safety"] * math.sqrt(h / amax)
    if f.rho_rest is not None:
        h2rho = f.h * f.h * f.rho
        if P.nu:
            out["viscous"] = num["visc_safety"] * float(np.min(h2rho / (f.eta if f.eta is not None else P.eta)))
        if P.kappa:
            out["thermal"] = num["therm_safety"] * float(np.min(h2rho / f.k))
        return out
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
