"""Property laws for the low-Mach cavity: dimensionless viscosity and conductivity.

All laws return ratios to the reference state T0, so that the dimensionless
momentum and energy equations carry ``mu* = mu(T)/mu(T0)`` and
``k* = k(T)/k(T0)`` (the Prandtl and Rayleigh numbers are defined at T0).

* ``constant``   -- mu* = k* = 1.
* ``sutherland`` -- the law of the Le Quéré et al. (2005) benchmark,
  ``mu = 1.68e-5 (T/273)^1.5 (273 + 110.5)/(T + 110.5)`` Pa s, and
  ``k = mu c_p / Pr`` with constant c_p and Pr, so k* = mu*.
* ``coolprop``   -- real air from CoolProp (``PropsSI('V'|'L', 'T', T, 'P', p0, 'Air')``),
  tabulated once on a temperature grid and interpolated linearly, as the
  ratios mu(T)/mu(T0) and k(T)/k(T0); the density still follows the ideal-gas
  law of the low-Mach model, c_p is constant, and the scene's Pr is the
  Prandtl number at T0 (``coolprop_prandtl`` gives real air's, 0.70 at 600 K),
  so the local Prandtl number Pr mu*/k* varies as that of real air.
"""
from __future__ import annotations

import functools

import numpy as np

SUTHERLAND_MU_REF = 1.68e-5   # Pa s at T = 273 K (Le Quéré et al. 2005)
SUTHERLAND_T_REF = 273.0      # K
SUTHERLAND_S = 110.5          # K

LAWS = ("constant", "sutherland", "coolprop")


def sutherland_mu(T):
    """Dimensional Sutherland viscosity mu(T) [Pa s] of the benchmark."""
    T = np.asarray(T, dtype=float)
    return (SUTHERLAND_MU_REF * (T / SUTHERLAND_T_REF) ** 1.5
            * (SUTHERLAND_T_REF + SUTHERLAND_S) / (T + SUTHERLAND_S))


@functools.lru_cache(maxsize=8)
def _coolprop_table(p0: float, t_lo: float, t_hi: float, n: int = 400):
    from CoolProp.CoolProp import PropsSI

    T = np.linspace(t_lo, t_hi, n)
    mu = np.array([PropsSI("V", "T", t, "P", p0, "Air") for t in T])
    k = np.array([PropsSI("L", "T", t, "P", p0, "Air") for t in T])
    return T, mu, k


def coolprop_prandtl(T0: float, p0: float) -> float:
    """Prandtl number of real air at (T0, p0) from CoolProp."""
    from CoolProp.CoolProp import PropsSI

    return float(PropsSI("Prandtl", "T", T0, "P", p0, "Air"))


class PropertyLaw:
    """mu*(T*) and k*(T*) for a law name, with T* = T/T0 the dimensionless temperature."""

    def __init__(self, name: str, T0: float = 600.0, p0: float = 101325.0,
                 t_range: tuple[float, float] | None = None):
        if name not in LAWS:
            raise ValueError(f"unknown property law {name!r}; accepted: {', '.join(LAWS)}")
        self.name, self.T0, self.p0 = name, float(T0), float(p0)
        if name == "coolprop":
            lo, hi = t_range if t_range else (0.5 * T0, 1.5 * T0)
            self._T, mu, k = _coolprop_table(self.p0, max(lo * 0.95, 60.0), hi * 1.05)
            i0 = np.interp(self.T0, self._T, mu), np.interp(self.T0, self._T, k)
            self._mu, self._k = mu / i0[0], k / i0[1]

    def mu(self, Tstar):
        """mu(T)/mu(T0) at dimensionless temperature T* = T/T0."""
        Tstar = np.asarray(Tstar, dtype=float)
        if self.name == "constant":
            return np.ones_like(Tstar)
        if self.name == "sutherland":
            return sutherland_mu(Tstar * self.T0) / sutherland_mu(self.T0)
        return np.interp(Tstar * self.T0, self._T, self._mu)

    def k(self, Tstar):
        """k(T)/k(T0) at dimensionless temperature T* = T/T0."""
        Tstar = np.asarray(Tstar, dtype=float)
        if self.name == "coolprop":
            return np.interp(Tstar * self.T0, self._T, self._k)
        return self.mu(Tstar)   # constant, or Sutherland with k = mu c_p / Pr
