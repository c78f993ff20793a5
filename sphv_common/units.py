"""Units of the natural-convection scenes, defined once for both solvers.

Buoyant scaling (de Vahl Davis 1983 reports in diffusive units; both are here):
lengths in L, velocities in the buoyant velocity U_b = sqrt(g beta dT L),
times in L / U_b. Then gravity's buoyant acceleration g beta dT is 1, and

    nu = sqrt(Pr / Ra),   kappa = 1 / sqrt(Ra Pr)            (in U_b L),

so U_b = sqrt(Ra Pr) kappa / L: a velocity u in U_b is u sqrt(Ra Pr) in the
diffusive unit kappa / L in which de Vahl Davis's u_max, v_max are quoted.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class BuoyantScales:
    """nu and kappa in buoyant units, and U_b in units of kappa / L."""

    nu: float
    kappa: float
    u_b_over_kappa: float


def buoyant(Ra: float, Pr: float) -> BuoyantScales:
    """The buoyant scales of a scene with Rayleigh number Ra and Prandtl number Pr."""
    return BuoyantScales(nu=math.sqrt(Pr / Ra), kappa=1.0 / math.sqrt(Ra * Pr), u_b_over_kappa=math.sqrt(Ra * Pr))
