"""Boussinesq buoyancy: the body acceleration -beta (T - T0) g of each particle (effect ``buoyancy_boussinesq``).

In buoyant units (:mod:`sphv_common.units`: U_b^2 / L = g beta dT) and with
theta = (T - T0) / dT, T0 the mean of the wall temperatures, the acceleration is

    b_a = -theta_a g_hat,

g_hat the unit vector of gravity (``body_force.g``). The uniform part of the
full gravity, and with it the mean hydrostatic pressure, is absorbed into the
pressure and left out (Boussinesq 1903; Szewc et al. 2011, sec. 2). The term
sets the per-particle body acceleration (bx, by) before the wall condition,
so it enters the dummies' pressure (Adami et al. 2012, eq. 27, through
:mod:`.walls`) and the momentum equation (:mod:`.body_force`) alike.
"""
from __future__ import annotations

import numpy as np


def update(fluid, gravity: tuple[float, float]) -> None:
    """b_a = -theta_a g_hat into ``fluid.bx``, ``fluid.by``."""
    np.multiply(fluid.T, -gravity[0], out=fluid.bx)
    np.multiply(fluid.T, -gravity[1], out=fluid.by)
