"""Initial fields of a scene: velocity, (gauge) pressure and temperature.

* ``rest``: u = 0, p = 0.
* ``taylor_green`` (periodic square of side L, amplitude U; Taylor & Green 1937):
  u = -U cos(kx) sin(ky), v = U sin(kx) cos(ky), p = -rho0 U^2/4 (cos 2kx + cos 2ky), k = 2 pi / L.
* ``hydrostatic``: u = 0 and the compressible hydrostatic pressure of the linear EOS,
  p = rho0 c0^2 (exp(|g| d / c0^2) - 1), d the depth below the box's upper side along g.

With summation density the initial pressure enters through the masses
(:func:`masses_for_density`): m_a = rho_a / sum_b W_ab gives rho_a exactly the
target value at t = 0, so the first step starts in the intended state and not
with an acoustic transient.
"""
from __future__ import annotations

import math

import numpy as np

from sphv_common.errors import SceneError


def initial_velocity(scene: dict, x: np.ndarray, y: np.ndarray):
    """(u, v) at the particle positions."""
    kind, amp = scene["initial"]["kind"], scene["initial"]["U"]
    if kind == "taylor_green":
        k = _tg_wavenumber(scene)
        return -amp * np.cos(k * x) * np.sin(k * y), amp * np.sin(k * x) * np.cos(k * y)
    return np.zeros_like(x), np.zeros_like(y)


def initial_pressure(scene: dict, x: np.ndarray, y: np.ndarray, c0: float, g) -> np.ndarray:
    """Gauge pressure at the particle positions."""
    kind, rho0 = scene["initial"]["kind"], scene["fluid"]["rho0"]
    if kind == "taylor_green":
        k = _tg_wavenumber(scene)
        amp = scene["initial"]["U"]
        return -0.25 * rho0 * amp * amp * (np.cos(2 * k * x) + np.cos(2 * k * y))
    if kind == "hydrostatic":
        gmag = math.hypot(*g)
        if gmag == 0.0:
            raise SceneError("initial.kind", "'hydrostatic' needs effect 'body_force' with a non-zero body_force.g")
        lx, ly = scene["domain"]["size"]
        ghat = (g[0] / gmag, g[1] / gmag)
        corners = [ghat[0] * cx + ghat[1] * cy for cx in (0.0, lx) for cy in (0.0, ly)]
        depth = ghat[0] * x + ghat[1] * y - min(corners)
        return rho0 * c0 * c0 * np.expm1(gmag * depth / (c0 * c0))
    return np.zeros_like(x)


def initial_temperature(scene: dict, n: int) -> np.ndarray:
    """Uniform initial temperature theta."""
    return np.full(n, float(scene["initial"]["temperature"]))


def masses_for_density(rho_target: np.ndarray, kernel_sum: np.ndarray) -> np.ndarray:
    """Masses that make the own-mass summation rho_a = m_a sum_b W_ab equal rho_target."""
    return rho_target / kernel_sum


def _tg_wavenumber(scene: dict) -> float:
    lx, ly = scene["domain"]["size"]
    if abs(lx - ly) > 1e-12:
        raise SceneError("domain.size", "'taylor_green' needs a square domain")
    if any(scene["domain"][s]["kind"] != "periodic" for s in ("left", "bottom")):
        raise SceneError("domain.left.kind", "'taylor_green' needs a periodic domain on both axes")
    return 2.0 * math.pi / lx
