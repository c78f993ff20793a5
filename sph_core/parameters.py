"""Solver parameters derived from a resolved scene, each defined once.

Scene units: lengths in L (so the domain height is usually 1), velocities in
U_ref, c_p = 1. From the scene's dimensionless groups:

    dx = 1 / resolution,          h = h_over_dx * dx,
    nu = U_ref L / Re,            kappa = nu / Pr  (or U_ref L / Pe),
    eta = rho0 nu,                k = rho0 c_p kappa,
    c0 = c0_factor * max(U_ref, sqrt(|g| Ly)),   p_b = background_pressure * rho0 c0^2.

The sound speed keeps the Mach number near 1/c0_factor for both flow-driven
and gravity-driven cases (Monaghan 1994; Morris et al. 1997 use c0 = 10 U).

A buoyancy scene is in buoyant units instead (:mod:`sphv_common.units`):
U_ref = U_b = sqrt(g beta dT L), nu = sqrt(Pr/Ra), kappa = 1/sqrt(Ra Pr),
``body_force.g`` gives gravity's direction only, and the sound speed follows
the one rule c0 = c0_factor * U_b. The Boussinesq form does not feel the
hydrostatic head |g| L (its mean is absorbed into the pressure), and the flow's
peak speed is about 0.14 U_b at Ra 1e3 and 0.26 U_b at Ra 1e6, so the Mach
number stays below 0.26 / c0_factor.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from sphv_common.errors import SceneError

IMPLEMENTED_EFFECTS = frozenset({
    "pressure", "viscosity", "conduction", "body_force",
    "no_slip_walls", "fixed_temperature_walls", "adiabatic_walls", "buoyancy_boussinesq",
    "buoyancy_nonboussinesq", "variable_properties",
})
"""Effects this SPH core can simulate; the rest of ``sphv_common.schema.EFFECTS`` come later."""


@dataclass(frozen=True)
class Parameters:
    dx: float
    h: float
    c0: float
    rho0: float
    p_b: float
    nu: float | None
    kappa: float | None
    eta: float | None
    k: float | None
    g: tuple[float, float]
    delta: float | None
    gravity: tuple[float, float] | None = None   # unit vector of gravity (buoyancy scenes)
    epsilon: float | None = None                 # (T_h - T_c)/(T_h + T_c) (non-Boussinesq scenes)

    @property
    def delta_hc0(self):
        """delta h c0 of the density diffusion, or None without continuity density."""
        return None if self.delta is None else self.delta * self.h * self.c0


def check_effects(scene: dict) -> None:
    """Raise SceneError naming the first effect this core does not simulate yet."""
    missing = [e for e in scene["effects"] if e not in IMPLEMENTED_EFFECTS]
    if missing:
        raise SceneError("effects", f"effect {missing[0]!r} is not implemented in the SPH core yet "
                                    f"(implemented: {', '.join(sorted(IMPLEMENTED_EFFECTS))})")
    if "pressure" not in scene["effects"] and "viscosity" in scene["effects"]:
        raise SceneError("effects", "effect 'viscosity' needs effect 'pressure' (a fluid that moves)")
    for buoyancy in ("buoyancy_boussinesq", "buoyancy_nonboussinesq"):
        if buoyancy in scene["effects"]:
            for need in ("pressure", "viscosity", "conduction"):
                if need not in scene["effects"]:
                    raise SceneError("effects", f"effect {buoyancy!r} needs effect {need!r}")
    if "buoyancy_nonboussinesq" in scene["effects"] and scene["numerics"]["density"] != "summation":
        raise SceneError("numerics.density", "effect 'buoyancy_nonboussinesq' takes summation density in this "
                                             "core (each particle's own rest density; accepted: 'summation')")
    if "variable_properties" in scene["effects"] and "buoyancy_nonboussinesq" not in scene["effects"]:
        raise SceneError("effects", "effect 'variable_properties' needs effect 'buoyancy_nonboussinesq' (the "
                                    "property laws follow the absolute temperature T = T0 (1 + 2 epsilon theta))")


def derive(scene: dict) -> Parameters:
    """The solver's parameters for a resolved scene."""
    check_effects(scene)
    fluid, num, eff = scene["fluid"], scene["numerics"], set(scene["effects"])
    dx = 1.0 / scene["resolution"]
    h = num["h_over_dx"] * dx
    rho0 = fluid["rho0"]
    if eff & {"buoyancy_boussinesq", "buoyancy_nonboussinesq"}:
        return _buoyant(scene, dx, h)
    g = tuple(scene["body_force"]["g"]) if "body_force" in eff else (0.0, 0.0)
    ly = scene["domain"]["size"][1]
    c0 = num["c0_factor"] * max(fluid["U_ref"], math.sqrt(math.hypot(*g) * ly))
    nu = fluid["U_ref"] / fluid["Re"] if fluid["Re"] else None
    # the scene layer accepts Ra with Pr in place of Re (the buoyant scaling); this core does not derive nu from it yet
    if nu is None and ("viscosity" in eff or ("conduction" in eff and fluid["Pe"] is None)):
        raise SceneError("fluid.Re", "missing; the SPH core takes nu from fluid.Re (and kappa from fluid.Pe, or "
                                     "fluid.Pr with fluid.Re); fluid.Ra alone is not used yet")
    kappa = None
    if "conduction" in eff:
        if fluid["Pe"] is not None:
            kappa = fluid["U_ref"] / fluid["Pe"]
        else:
            kappa = nu / fluid["Pr"]
    return Parameters(
        dx=dx, h=h, c0=c0, rho0=rho0,
        p_b=num["background_pressure"] * rho0 * c0 * c0,
        nu=nu if "viscosity" in eff else None,
        kappa=kappa,
        eta=rho0 * nu if "viscosity" in eff else None,
        k=rho0 * kappa if kappa is not None else None,
        g=g,
        delta=num["delta"] if ("pressure" in eff and num["density"] == "continuity") else None,
    )


def _buoyant(scene: dict, dx: float, h: float) -> Parameters:
    """Parameters of a buoyancy scene in buoyant units (U_b = 1; see the module docstring).

    Non-Boussinesq (an ideal gas, Ga = beta dT = 2 epsilon with beta = 1/T0): U_b^2 = g Ga L, so
    |g| = 1 / (2 epsilon) in these units, and nu, kappa, eta, k are their values at T0
    (Ra and Pr are defined there, as in the FiPy reference and Le Quere et al. 2005).
    """
    from sphv_common.units import buoyant
    fluid, num = scene["fluid"], scene["numerics"]
    scales = buoyant(fluid["Ra"], fluid["Pr"])
    gx, gy = scene["body_force"]["g"]
    gmag = math.hypot(gx, gy)
    rho0, c0 = fluid["rho0"], num["c0_factor"] * 1.0
    return Parameters(
        dx=dx, h=h, c0=c0, rho0=rho0, p_b=num["background_pressure"] * rho0 * c0 * c0,
        nu=scales.nu, kappa=scales.kappa, eta=rho0 * scales.nu, k=rho0 * scales.kappa, g=(0.0, 0.0),
        delta=num["delta"] if num["density"] == "continuity" else None, gravity=(gx / gmag, gy / gmag),
        epsilon=fluid["epsilon"] if "buoyancy_nonboussinesq" in scene["effects"] else None,
    )
