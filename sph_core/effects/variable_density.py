"""Beyond Boussinesq: each particle's rest density follows its temperature (effect ``buoyancy_nonboussinesq``).

After Szewc, Pozorski & Taniere (2011), for an ideal gas in a closed cavity,
in the units of :mod:`..parameters` (theta = (T - T0)/(T_h - T_c), so the
absolute temperature over T0 is T*_a = 1 + 2 epsilon theta_a):

* every particle keeps its mass m_a; its rest density is that of the gas at
  the thermodynamic pressure p_th and its own temperature,

      rho*_a = rho0 P / T*_a,      P = p_th / p0;

* the closed cavity's fixed volume V ties the particles together: the rest
  volumes fill it, sum_a m_a / rho*_a = V, and with the total mass M = rho0 V
  (the masses are set for rho0 at t = 0 from a uniform start, and for each
  particle's rest density on the lattice from a stratified or hydrostatic one:
  ``Simulation._rest_masses``) that gives

      P = sum_a m_a T*_a / sum_a m_a,

  the mass-weighted mean temperature over T0, exact at every evaluation: the
  total mass is summed once with ``math.fsum`` (the masses never change), and
  sum m T* with numpy's pairwise sum over the cell-ordered arrays, whose order
  depends on the positions only, so P does not depend on the thread count and
  a resumed run repeats it bit for bit (the two ``math.fsum`` calls of each
  evaluation cost 2.5 ms of a 19 ms step at 4e4 particles, 2 threads, under
  cProfile). It is the FiPy reference's
  ``thermodynamic_pressure`` (``references.solver``) for particles;
* the energy equation carries the pressure work dp_th/dt of the closed gas
  (:func:`pressure_work`; zero at a steady state);
* the equation of state measures each particle's compression against its own
  rest density, p_a = c0^2 (rho_a - rho*_a) + p_b, so p carries only the
  dynamic pressure (:func:`..effects.pressure.equation_of_state_rest`);
* the smoothing length follows the rest volume, h_a = eta (m_a / rho*_a)^(1/2)
  in 2-D, with eta = h / V_lat^(1/2) (h = h_over_dx dx, V_lat the initial
  lattice's volume 1 / sum_b W_ab), so a particle at the reference state keeps
  h exactly and a hot one, whose spacing grows as (T*_a / P)^(1/2), keeps its
  neighbour count. It is taken from the rest volume m_a / rho*_a, not from the
  summation volume m_a / rho_a that the issue's law names: the two differ by
  the compression (about 1 % at c0 = 10 U_b), the rest volume is known before
  the density pass that needs h, and it carries no acoustic noise, so h and
  rho are not solved for together (grad-h terms are left out: h varies on
  the scale of the temperature field, not of the particle spacing). h never
  falls below the lattice's h = h_over_dx dx: a cooling layer beside a wall
  contracts towards the wall, not along it, so its particles keep the
  spacing dx along the wall (as the wall's dummies do) and crowd only across
  it; an h that followed their volume down would resolve that spacing with
  h/dx < 1.3 (0.8 dx at T* = 0.4). Measured (Ra 1e4, 20 per side, constant
  properties, wall ramp 2): without the floor epsilon 0.4 stopped on the
  density monitor at t = 3.2 and 0.6 at 1.8; with it epsilon 0.4 ran to t = 10
  with every monitor green (largest density error 0.56 %), 0.6 to t = 3.7. The
  cost is more neighbours for the cold particles (up to 1 / T*_min times).

The walls: a dummy's rest density continues the fluid's through the wall. It
is rho*_d = rho0 P / T*_d with T*(x_m) the fluid temperature at the dummy's
mirror point (the moving-least-squares fit of the wall condition,
:mod:`.walls`) and

    T*_d = T*_w^2 / T*(x_m)     behind a fixed-temperature wall at T*_w,
    T*_d = T*(x_m)              behind an adiabatic wall,

ln T* continued linearly through a fixed wall (second order where the field
is smooth up to the wall, and positive however thin the boundary layer) and
evenly through an adiabatic one (zero normal gradient). It enters the
summation density of the fluid next to it as rho*_d V_lat W_ad (the dummy
counted with the lattice volume, as the shift counts it; in the Boussinesq
limit exactly today's m_a W_ad), and the dummy pressure's inverse equation
of state. Measured against the alternatives (epsilon = 0.2, Ra 1e4, 20 per
side, from rest): the even continuation T*_d = T*(x_m) on every wall reads
the density gradient of the cold boundary layer as a deficit at the first
fluid row, a negative pressure that pulls it into the wall; the run blew up
there at t = 7.2 (largest speed 5.3 U_b), while the linear one ran stably to
t = 10 (largest speed 0.31). The ghost temperature 2 T_w - T(x_m) that
conduction sees is not usable for the density: it falls below absolute zero
in the outer dummy layers next to a thin cold boundary layer. At the start,
with the fluid still at T0, the linear continuation puts the dummies of a
fixed wall at T*_w^2: a density jump at the wall (a factor 1.44 at the hot
wall of epsilon = 0.2, 6.25 at the cold wall of epsilon = 0.6) that the first
rows feel until they take the wall's temperature.
"""
from __future__ import annotations

import math

import numpy as np


GAMMA = 1.4
"""Ratio of specific heats of the ideal gas (air; Le Quere et al. 2005), the FiPy reference's
``references.solver.GAMMA`` (tests/test_nonboussinesq.py checks that they agree)."""


def pressure_work(f, epsilon: float, P: float, mass: float) -> float:
    """Add the dp_th/dt term of the low-Mach energy equation to each particle's dT; return dP/dt.

    rho c_p DT/Dt = div(k grad T) + dp_th/dt, in theta and the units of the conduction pass
    (:mod:`.conduction`, c_p = 1, p_th / (rho0 c_p T0) = P (gamma - 1) / gamma):

        m_a dtheta_a/dt = q_a + (m_a / rho*_a) rho0 G dP/dt,   G = (gamma - 1) / (2 epsilon gamma),

    the FiPy reference's ``references.equations.energy`` for particles, with rho0 / rho*_a = T*_a / P.
    Summing m_a dT*_a/dt = 2 epsilon m_a dtheta_a/dt over the particles, with P = sum m T* / M and
    sum m T* / P = M, closes it: dP/dt = 2 epsilon gamma sum_a q_a / M, where sum_a q_a is the heat through
    the walls (the fluid pairs cancel). The cavity's heat content then changes as d/dt sum m c_v T = Q:
    the closed gas heats at constant volume. Zero at a steady state; as epsilon -> 0 the added term tends
    to (gamma - 1) Q / M, the mean heating of a closed gas, not Boussinesq's c_p one.
    """
    dP_dt = 2.0 * epsilon * GAMMA * float(np.sum(f.m * f.dT)) / mass
    G = (GAMMA - 1.0) / (2.0 * epsilon * GAMMA)
    f.dT += (G * dP_dt / P) * absolute_temperature(f.T, epsilon)
    return dP_dt


def thermodynamic_pressure(m: np.ndarray, theta: np.ndarray, epsilon: float, mass: float | None = None) -> float:
    """P = p_th / p0 = sum_a m_a T*_a / sum_a m_a with T*_a = 1 + 2 epsilon theta_a (``mass``: sum_a m_a,
    if known)."""
    total = math.fsum(m) if mass is None else mass
    return float(np.sum(m * (1.0 + 2.0 * epsilon * theta))) / total


def absolute_temperature(theta, epsilon: float):
    """T* = T / T0 = 1 + 2 epsilon theta."""
    return 1.0 + 2.0 * epsilon * np.asarray(theta)


class RestState:
    """The rest-state update of one evaluation: P, rho*_a and h_a of the fluid, rho*_d of the dummies."""

    def __init__(self, sim):
        self.epsilon = sim.params.epsilon
        self.rho0 = sim.params.rho0
        self.eta = sim.params.h / math.sqrt(sim.lattice_volume)
        self.h0 = sim.params.h
        self.v_lat = sim.lattice_volume
        self.mass = math.fsum(sim.fluid.m)

    @staticmethod
    def wall_temperature(walls, held) -> np.ndarray:
        """theta of each dummy for its properties: the held temperature on a fixed wall (``held``, NaN
        elsewhere), the mirrored fluid temperature (its ghost) on an adiabatic one."""
        return np.where(np.isnan(held), walls.T, held)

    @staticmethod
    def continued_temperature(walls, held, eps: float) -> np.ndarray:
        """T* of each dummy for its rest density: T*_w^2 / T*(x_m) behind a fixed-temperature wall (ln T
        continued linearly through the wall; ``held`` its theta, NaN elsewhere), T*(x_m) behind an
        adiabatic one (continued evenly)."""
        Tm = absolute_temperature(walls.T_mirror, eps)
        fixed = ~np.isnan(held)
        Tw = absolute_temperature(np.where(fixed, held, 0.0), eps)
        return np.where(fixed, Tw * Tw / Tm, Tm)

    def update_fluid(self, sim) -> float:
        """Set ``fluid.rho_rest``, ``fluid.v_rest`` and ``fluid.h`` from the temperatures (before the neighbour search,
        which sizes its cells from h); return P."""
        f, eps = sim.fluid, self.epsilon
        P = thermodynamic_pressure(f.m, f.T, eps, self.mass)
        np.divide(self.rho0 * P, absolute_temperature(f.T, eps), out=f.rho_rest)
        np.divide(f.m, f.rho_rest, out=f.v_rest)
        np.multiply(np.sqrt(f.v_rest), self.eta, out=f.h)
        np.maximum(f.h, self.h0, out=f.h)
        f.v_rest /= self.v_lat                         # in units of V_lat (the shift's weights read it)
        return P

    def update_walls(self, sim, P: float) -> None:
        """Set ``walls.rho_rest`` from this evaluation's mirror-point temperatures (after the ghost fit)."""
        w = sim.walls
        w.rho_rest[:] = self.rho0 * P / self.continued_temperature(w, sim.held_temperature(), self.epsilon)
