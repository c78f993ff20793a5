"""Buoyancy: the Boussinesq body acceleration -beta (T - T0) g of each particle (effect ``buoyancy_boussinesq``),
and its exact non-Boussinesq form (:func:`update_exact`).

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


def update_exact(fluid, gravity: tuple[float, float], epsilon: float, P: float) -> None:
    """The exact buoyancy of effect ``buoyancy_nonboussinesq`` into ``fluid.bx``, ``fluid.by``:

        b_a = (1 - rho_mean / rho*_a) |g| g_hat = (1 - T*_a / P) / (2 epsilon) g_hat,

    rho*_a = rho0 P / T*_a the particle's rest density (:mod:`.variable_density`), rho_mean = M / V =
    rho0 the cavity's mean density (so the mean hydrostatic part rho_mean g is absorbed into the
    pressure, as the FiPy low-Mach reference does with rho_r = 1), and |g| = 1 / (2 epsilon) in buoyant
    units (U_b^2 = g Ga L, Ga = 2 epsilon; :mod:`..parameters`). As epsilon -> 0 with P -> 1 it
    tends to the Boussinesq -theta_a g_hat above. The rest density, not the summation density,
    enters: it is the low-Mach density, and carries no acoustic noise.
    """
    b = along_gravity(fluid.T, epsilon, P)
    np.multiply(b, gravity[0], out=fluid.bx)
    np.multiply(b, gravity[1], out=fluid.by)


def along_gravity(theta, epsilon: float | None = None, P: float = 1.0):
    """b . g_hat at temperature theta: -theta (Boussinesq, ``epsilon`` None), (1 - T*/P) / (2 epsilon)
    with T* = 1 + 2 epsilon theta (the exact form of :func:`update_exact`)."""
    theta = np.asarray(theta)
    if epsilon is None:
        return -theta
    return (1.0 - (1.0 + 2.0 * epsilon * theta) / P) / (2.0 * epsilon)
