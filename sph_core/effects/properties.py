"""Temperature-dependent viscosity and conductivity (effect ``variable_properties``).

Each particle carries its dynamic viscosity and conductivity at its own
temperature, T*_a = T_a / T0 = 1 + 2 epsilon theta_a,

    eta_a = eta0 mu*(T*_a),      k_a = k0 k*(T*_a),

eta0 = rho0 nu0 and k0 = rho0 c_p kappa0 their values at T0 (where Ra and Pr
are defined), mu* and k* the laws of ``fluid.properties`` in
:mod:`sphv_common.properties`, the one module both solvers read: ``constant``,
``sutherland`` (the Le Quere et al. 2005 benchmark, k* = mu*) and
``coolprop`` (real air, tabulated once over the scene's temperature range and
interpolated). A pair takes the harmonic mean of its two coefficients
(:mod:`.viscosity`, :mod:`.conduction`): the series resistance of two
half-spacings, which keeps the flux continuous where the coefficient jumps
(Cleary & Monaghan 1999). A dummy takes the coefficients at
:meth:`.variable_density.RestState.wall_temperature`: its wall's own
temperature (on its ramp) behind a fixed-temperature wall, the mirrored
fluid's behind an adiabatic one.
"""
from __future__ import annotations

import numpy as np

from sphv_common.properties import PropertyLaw

from .variable_density import RestState, absolute_temperature


def scene_law(fluid: dict, epsilon: float) -> PropertyLaw:
    """The scene's property law over its temperature range T0 (1 -+ epsilon) (``fluid`` its section)."""
    T0 = fluid["T0"]
    return PropertyLaw(fluid["properties"], T0=T0, p0=fluid["p0"],
                       t_range=(T0 * (1.0 - epsilon), T0 * (1.0 + epsilon)))


class Properties:
    """The property update of one evaluation: ``eta`` and ``k`` of the fluid and of the dummies."""

    def __init__(self, sim):
        P = sim.params
        self.epsilon, self.eta0, self.k0 = P.epsilon, P.eta, P.k
        self.law = scene_law(sim.scene["fluid"], P.epsilon)

    def _set(self, view, theta) -> None:
        Ts = absolute_temperature(theta, self.epsilon)
        view.eta[:] = self.eta0 * self.law.mu(Ts)
        view.k[:] = self.k0 * self.law.k(Ts)

    def update(self, sim) -> None:
        """eta and k of the fluid and (after this evaluation's ghost fit) of the dummies."""
        self._set(sim.fluid, sim.fluid.T)
        if sim.walls is not None:
            self._set(sim.walls, RestState.wall_temperature(sim.walls, sim.held_temperature()))
