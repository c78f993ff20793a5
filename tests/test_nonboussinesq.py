"""The non-Boussinesq formulation, operator by operator (issue #9; sph_core.effects.variable_density).

Each test checks one relation of the formulation on a small cavity, against a
value derived here, not read back from the code under test: the rest volumes
fill the cavity, the exact buoyancy is the Boussinesq one shifted by the
cavity's mean temperature and scaled by 1/P, h follows the rest volume, the
property laws are Sutherland's, the energy balance closes through the walls,
and the start is at rest density.
"""
from __future__ import annotations

import math

import numpy as np

from sph_core import diagnostics
from sph_core.integrator import kick_drift_kick
from sph_core.simulation import Simulation
from sph_core.timestep import stable_dt
from sphv_common.properties import sutherland_mu

from .conftest import scene

EPS = 0.6


def _cavity(*extra, resolution=16, eps=EPS):
    """The scene's cavity with its walls at their temperatures from the start (no ramp) unless ``extra`` says."""
    return Simulation(scene("cavity_nonboussinesq", f"resolution={resolution}", f"fluid.epsilon={eps}",
                            "run.wall_ramp=0", *extra))


def _warm(sim, amplitude=0.4):
    """A smooth temperature field (hot left, cold right, and a vertical mode) and one evaluation."""
    f = sim.fluid
    f.T[:] = amplitude * (1.0 - 2.0 * f.x) + 0.1 * np.cos(np.pi * f.y)
    sim.evaluate()
    return f


def test_the_start_is_at_rest_density_with_the_lattice_h():
    """At T0 everywhere each particle is at its rest density with the lattice's h, except within a kernel
    support of a fixed-temperature wall, whose dummies start at the wall's T*_w^2 (variable_density)."""
    sim = _cavity()
    f = sim.fluid
    assert abs(sim.p_th_ratio - 1.0) < 1e-14              # round-off of the pairwise sum
    far = (f.x > 2.0 * sim.params.h) & (f.x < 1.0 - 2.0 * sim.params.h)
    assert np.max(np.abs(f.rho[far] / f.rho_rest[far] - 1.0)) < 1e-12
    assert np.max(np.abs(f.h / sim.params.h - 1.0)) < 1e-12
    adiabatic_only = _cavity("domain.left.temperature=0", "domain.right.temperature=0")
    g = adiabatic_only.fluid
    assert np.max(np.abs(g.rho / g.rho_rest - 1.0)) < 1e-12


def test_the_rest_volumes_fill_the_cavity_and_the_masses_stay_while_it_runs():
    """sum_a m_a / rho*_a = M / rho0 (the fluid's volume at t = 0) at every step, to round-off, while the
    temperature field and with it P change; no mass is created or lost."""
    sim = _cavity(resolution=12)
    f = sim.fluid
    m0 = dict(zip(f.pid.tolist(), f.m.tolist()))
    volume = math.fsum(f.m) / sim.params.rho0
    _warm(sim)
    seen = set()
    for _ in range(30):
        kick_drift_kick(sim, stable_dt(sim))
        seen.add(round(sim.p_th_ratio, 12))
        assert abs(math.fsum(f.m / f.rho_rest) / volume - 1.0) < 1e-13
    assert len(seen) > 1                                       # P did change
    assert all(m0[p] == m for p, m in zip(f.pid.tolist(), f.m.tolist()))


def test_exact_buoyancy_is_the_mean_free_boussinesq_one_over_p():
    """(1 - T*_a / P) / (2 epsilon) = -(theta_a - theta_m) / P, theta_m the mass-weighted mean theta:
    the Boussinesq -theta g_hat less its uniform (hydrostatic) part, scaled by 1/P."""
    sim = _cavity()
    f = _warm(sim)
    theta_m = math.fsum(f.m * f.T) / math.fsum(f.m)
    expected = -(f.T - theta_m) / sim.p_th_ratio
    assert np.max(np.abs(f.by - (-expected))) < 1e-12       # gravity along -y: b_y = -b
    assert np.all(f.bx == 0.0)
    assert abs(sim.p_th_ratio - (1.0 + 2.0 * EPS * theta_m)) < 1e-14


def test_h_follows_the_rest_volume_and_never_falls_below_the_lattice_h():
    """h_a = max(eta (m_a/rho*_a)^(1/2), h) with eta = h / V_lat^(1/2): h_a^2 rho*_a / m_a is the lattice's
    h^2 / V_lat wherever the rest volume has grown, and h_a = h wherever it has shrunk."""
    sim = _cavity()
    f = _warm(sim)
    h = sim.params.h
    grown = f.m / f.rho_rest > sim.lattice_volume
    ratio = f.h * f.h * f.rho_rest / f.m
    assert np.max(np.abs(ratio[grown] * sim.lattice_volume / h ** 2 - 1.0)) < 1e-12
    assert np.all(f.h[~grown] == h) and grown.sum() > 20 and (~grown).sum() > 20
    assert f.h.max() / h > 1.2                            # a real spread: T* up to 1.6


def test_properties_follow_sutherland_and_the_walls_take_their_own():
    sim = _cavity("fluid.properties='sutherland'")
    f = _warm(sim)
    T0 = sim.scene["fluid"]["T0"]
    law = sutherland_mu(T0 * (1.0 + 2.0 * EPS * f.T)) / sutherland_mu(T0)
    assert np.max(np.abs(f.eta / (sim.params.eta * law) - 1.0)) < 1e-12
    assert np.max(np.abs(f.k / (sim.params.k * law) - 1.0)) < 1e-12
    w = sim.walls
    fixed = ~np.isnan(w.T_held)
    wall_law = sutherland_mu(T0 * (1.0 + 2.0 * EPS * w.T_held[fixed])) / sutherland_mu(T0)
    assert np.max(np.abs(w.k[fixed] / (sim.params.k * wall_law) - 1.0)) < 1e-12


def test_the_wall_heat_closes_the_energy_balance_with_variable_properties():
    """d/dt sum m c_p T = sum of the wall sides' Q_s to round-off: the fluid-fluid pair flux stays
    antisymmetric with per-particle k, h and volumes."""
    sim = _cavity("fluid.properties='sutherland'")
    f = _warm(sim)
    q = diagnostics.wall_heat(sim)
    rate = float(np.sum(f.m * f.dT))
    assert abs(rate - sum(q.values())) <= 1e-12 * sum(abs(v) for v in q.values())


def test_the_dummies_continue_the_rest_density_through_the_walls():
    """Behind a fixed-temperature wall ln T* is continued linearly (T*_d = T*_w^2 / T*(x_m)), behind an
    adiabatic wall evenly (T*_d = T*(x_m)); for the conduction profile theta = 1/2 - x, exact on the
    mirror points, a hot-wall dummy at x_d < 0 has T*_d = T*_w^2 / T*(-x_d)."""
    sim = _cavity()
    f = sim.fluid
    f.T[:] = 0.5 - f.x
    sim.evaluate()
    w = sim.walls
    left = (w.x < 0) & (w.y > 0.3) & (w.y < 0.7)
    Tw, Tm = 1.0 + EPS, 1.0 + 2.0 * EPS * (0.5 + w.x[left])
    expected = sim.params.rho0 * sim.p_th_ratio / (Tw * Tw / Tm)
    assert np.max(np.abs(w.rho_rest[left] / expected - 1.0)) < 1e-10
    top = (w.y > 1) & (w.x > 0.3) & (w.x < 0.7)
    even = sim.params.rho0 * sim.p_th_ratio / (1.0 + 2.0 * EPS * (0.5 - w.x[top]))
    assert np.max(np.abs(w.rho_rest[top] / even - 1.0)) < 1e-10


def test_the_wall_ramp_starts_at_rest_density_and_reaches_the_wall_temperatures():
    """run.wall_ramp: the fixed walls rise linearly from initial.temperature, so the start has no density
    jump at the walls, half-way up a hot-wall ghost is 2 (theta_w / 2) - theta(x_m), and after the ramp
    the walls hold their own temperatures."""
    sim = _cavity("run.wall_ramp=2")
    f, w = sim.fluid, sim.walls
    assert np.max(np.abs(f.rho / f.rho_rest - 1.0)) < 1e-12
    hot = ~np.isnan(w.T_held) & (w.T_held > 0)
    for t, expected in ((1.0, 0.5), (3.0, 1.0)):       # fluid still at theta = 0: ghost = 2 theta_w(t)
        sim.t = t
        sim.evaluate()
        assert np.max(np.abs(w.T[hot] - expected)) < 1e-12


def test_the_sampled_wall_heat_is_the_heat_the_step_applied():
    """A step that ends at a diagnostics time keeps the wall heats of its own force evaluation: their sum
    is sum m dT of that evaluation (the energy equation's rate) to round-off. Taken after the step, with
    the particles kicked and shifted, the same pairs give another number (diagnostics.wall_heat)."""
    sim = _cavity("fluid.properties='sutherland'")
    _warm(sim)
    for _ in range(5):
        kick_drift_kick(sim, stable_dt(sim))
    sim.measure_heat = True
    kick_drift_kick(sim, stable_dt(sim))
    f = sim.fluid
    rate = float(np.sum(f.m * f.dT))
    kept = sum(diagnostics.wall_heat(sim).values())
    assert abs(kept - rate) <= 1e-12 * sum(abs(v) for v in diagnostics.wall_heat(sim).values())
    assert abs(sum(diagnostics.wall_heat_now(sim).values()) - rate) > 1e-9
