"""Initial fields of a scene: velocity, (gauge) pressure and temperature.

* ``rest``: u = 0, p = 0.
* ``taylor_green`` (periodic square of side L, amplitude U; Taylor & Green 1937):
  u = -U cos(kx) sin(ky), v = U sin(kx) cos(ky), p = -rho0 U^2/4 (cos 2kx + cos 2ky), k = 2 pi / L.
* ``hydrostatic``: u = 0 and the compressible hydrostatic pressure of the linear EOS,
  p = rho0 c0^2 (exp(|g| d / c0^2) - 1), d the depth below the box's upper side along g.

In a buoyant scene ``hydrostatic`` is the pressure that balances the buoyancy
of the initial temperature field along gravity, dp/ds = rho b . g_hat with s
the depth (:func:`buoyant_pressure`): a rest state where the temperature is
stratified along g, and the mean removed (the pressure of these scenes is the
dynamic part alone).

The temperature (``initial.temperature_profile``): ``uniform`` is
``initial.temperature`` everywhere; ``conduction`` is the steady conduction
profile between the scene's one pair of opposite fixed-temperature walls
(:func:`conduction_profile`): the Kirchhoff potential int k(theta) dtheta is
linear across the gap, so theta is linear for a constant conductivity and
follows k(T) from the property law where it varies.

With summation density the initial pressure enters through the masses
(:func:`masses_for_density`): m_a = rho_a / sum_b W_ab gives rho_a exactly the
target value at t = 0, so the first step starts in the intended state and not
with an acoustic transient.
"""
from __future__ import annotations

import math

import numpy as np

from sphv_common.errors import SceneError
from sphv_common.schema import SIDES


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


def initial_temperature(scene: dict, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """theta at the particle positions (``initial.temperature_profile``)."""
    if scene["initial"]["temperature_profile"] == "conduction":
        axis, profile = conduction_profile(scene)
        return profile((x, y)[axis])
    return np.full(np.shape(x), float(scene["initial"]["temperature"]))


def conduction_walls(scene: dict) -> tuple[int, float, float]:
    """(axis, theta at coordinate 0, theta at the far side) of the one pair of opposite fixed-temperature walls."""
    dom = scene["domain"]
    fixed = [s for s in SIDES if dom[s]["kind"] == "wall" and dom[s].get("thermal") == "fixed"]
    pairs = [(axis, lo, hi) for axis, (lo, hi) in enumerate((("left", "right"), ("bottom", "top")))
             if lo in fixed and hi in fixed]
    if len(pairs) != 1 or len(fixed) != 2:
        raise SceneError("initial.temperature_profile",
                         "'conduction' needs exactly one pair of opposite fixed-temperature walls (left and right, "
                         f"or bottom and top); this scene's fixed walls: {', '.join(fixed) or 'none'}")
    axis, lo, hi = pairs[0]
    return axis, float(dom[lo]["temperature"]), float(dom[hi]["temperature"])


def conduction_profile(scene: dict, samples: int = 2001):
    """(axis, theta(zeta)) of steady one-dimensional conduction between the fixed walls.

    The heat flux -k dtheta/dzeta is uniform across the gap, so the Kirchhoff potential
    K(theta) = int_theta_lo^theta k(theta') dtheta' is linear in zeta: theta(zeta) = K^-1(K(theta_hi) zeta / L),
    with k = k*(T*), T* = 1 + 2 epsilon theta, from the property law of a scene with effect
    ``variable_properties`` and constant otherwise (K tabulated on ``samples`` points and inverted by
    interpolation; exact for a constant k).
    """
    axis, lo, hi = conduction_walls(scene)
    length = scene["domain"]["size"][axis]
    theta = np.linspace(lo, hi, samples)
    if "variable_properties" in scene["effects"]:
        from .effects.properties import scene_law
        eps = scene["fluid"]["epsilon"]
        k = scene_law(scene["fluid"], eps).k(1.0 + 2.0 * eps * theta)
    else:
        k = np.ones_like(theta)
    K = np.concatenate(([0.0], np.cumsum(0.5 * (k[1:] + k[:-1]) * np.diff(theta))))
    fraction = K / K[-1] if K[-1] != 0.0 else np.linspace(0.0, 1.0, samples)
    return axis, lambda zeta: np.interp(np.asarray(zeta) / length, fraction, theta)


def buoyant_pressure(scene: dict, x: np.ndarray, y: np.ndarray, gravity, rho_b, nodes: int = 16) -> np.ndarray:
    """The pressure that balances buoyancy along gravity, dp/ds = rho b . g_hat (``rho_b(theta)`` that
    product), integrated from the plane through the box's highest corner down to each particle by
    ``nodes``-point Gauss-Legendre quadrature on the initial temperature field, its mean then removed."""
    lx, ly = scene["domain"]["size"]
    gx, gy = gravity
    corners = [gx * cx + gy * cy for cx in (0.0, lx) for cy in (0.0, ly)]
    depth = gx * x + gy * y - min(corners)
    s, w = np.polynomial.legendre.leggauss(nodes)
    back = 0.5 * (1.0 - s)[:, None] * depth[None, :]          # distance back up the line, per node
    theta = initial_temperature(scene, x[None, :] - back * gx, y[None, :] - back * gy)
    p = 0.5 * depth * np.sum(w[:, None] * rho_b(theta), axis=0)
    return p - np.mean(p)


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
