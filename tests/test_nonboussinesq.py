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
import pytest

from sph_core import diagnostics
from sph_core.initial import buoyant_pressure
from sph_core.integrator import kick_drift_kick
from sph_core.simulation import Simulation
from sph_core.timestep import stable_dt
from sphv_common.properties import sutherland_mu

from verification import stratified_rest
from verification.stratified_rest import STRATIFIED

from .conftest import moment_matrix, scene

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
    """A closed gas heats at constant volume: d/dt sum m c_v T = Q, the sum of the wall sides' heats, so
    sum m dtheta/dt = gamma Q to round-off (c_p = 1 in these units; the fluid-fluid pair flux stays
    antisymmetric with per-particle k, h and volumes, and the pressure work dp_th/dt adds (gamma - 1) Q);
    the work is shared as T*_a: each particle's part over its T* is one number."""
    from sph_core.effects.variable_density import GAMMA
    sim = _cavity("fluid.properties='sutherland'")
    f = _warm(sim)
    q = diagnostics.wall_heat(sim)
    Q = sum(q.values())
    rate = float(np.sum(f.m * f.dT))
    assert abs(rate - GAMMA * Q) <= 1e-12 * sum(abs(v) for v in q.values())
    assert abs(sim.dP_dt - 2.0 * EPS * GAMMA * Q / math.fsum(f.m)) <= 1e-12 * abs(sim.dP_dt)
    conduction = f.dT.copy()
    sim.rates()                                      # the conduction pass alone, without the pressure work
    work = (conduction - f.dT) / (1.0 + 2.0 * EPS * f.T)
    assert np.ptp(work) <= 1e-9 * np.max(np.abs(work))
    assert abs(work[0] - (GAMMA - 1.0) / (2.0 * EPS * GAMMA) * sim.dP_dt / sim.p_th_ratio) <= 1e-9 * abs(work[0])


def test_the_ratio_of_specific_heats_is_the_references():
    """One gamma for both solvers' energy equations."""
    from references.solver import GAMMA as FV_GAMMA
    from sph_core.effects.variable_density import GAMMA
    assert GAMMA == FV_GAMMA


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
    is sum m dT of that evaluation (the energy equation's rate, which with the pressure work is gamma times
    the wall heat) to round-off. Taken after the step, with the particles kicked and shifted, the same pairs
    give another number (diagnostics.wall_heat)."""
    from sph_core.effects.variable_density import GAMMA
    sim = _cavity("fluid.properties='sutherland'")
    _warm(sim)
    for _ in range(5):
        kick_drift_kick(sim, stable_dt(sim))
    sim.measure_heat = True
    kick_drift_kick(sim, stable_dt(sim))
    f = sim.fluid
    rate = float(np.sum(f.m * f.dT)) / GAMMA
    kept = sum(diagnostics.wall_heat(sim).values())
    assert abs(kept - rate) <= 1e-12 * sum(abs(v) for v in diagnostics.wall_heat(sim).values())
    assert abs(sum(diagnostics.wall_heat_now(sim).values()) - rate) > 1e-9


def test_a_stratified_start_is_at_rest_density_plus_its_hydrostatic_pressure():
    """From the conduction state theta = y - 1/2 at epsilon = 0.6 (T* from 0.4 to 1.6) each particle starts at
    its rest density plus the pressure that balances its buoyancy: dp/ds = rho* b . g_hat with depth s = 1 - y,
    rho* = rho0 P / T*, b . g_hat = (1 - T*/P) / (2 epsilon), whose integral for T* linear in y is
    p(y) = rho0 / (2 epsilon) [P ln(T*(1) / T*(y)) / (2 epsilon) - (1 - y)] (up to a constant). P is the
    mass-weighted mean T* (the masses follow rho*: heavier where it is cold), the walls start at their
    temperatures (no ramp from a conduction start). The mass form of the summation density
    (``numerics.density_weights = "mass"``), whose start is solved exactly."""
    sim = _cavity(*STRATIFIED, "fluid.properties='constant'", "run.wall_ramp=5", "numerics.density_weights='mass'",
                  resolution=16)
    f, P = sim.fluid, sim.params
    assert np.max(np.abs(f.T - (f.y - 0.5))) < 1e-12                    # the linear conduction profile
    Ts = 1.0 + 2.0 * EPS * f.T
    P_th = sim.p_th_ratio
    assert abs(P_th - math.fsum(f.m * Ts) / math.fsum(f.m)) < 1e-13
    assert np.max(np.abs(f.rho_rest - P.rho0 * P_th / Ts)) < 1e-13
    p_exact = P.rho0 / (2 * EPS) * (P_th * np.log(1.6 / Ts) / (2 * EPS) - (1.0 - f.y))
    gauge = P.c0 ** 2 * (f.rho - f.rho_rest) - p_exact
    assert np.ptp(gauge) < 1e-7 * np.ptp(p_exact)                       # rho = rho* + p / c0^2, converged masses
    assert np.max(np.abs(f.p - P.c0 ** 2 * (f.rho - f.rho_rest))) < 1e-12
    # beyond a kernel support of every wall, and where every neighbour's h is the lattice's (its floor; where
    # p > 0 the rest volume m / rho* and with it h exceed it slightly), the kernel sum is the lattice's
    # 1 / V_lat, so each mass is its site's volume at that density: m_a = V_lat (rho*_a + p_a / c0^2)
    support = 2.0 * np.max(f.h)
    near = np.hypot(f.x[:, None] - f.x[None, :], f.y[:, None] - f.y[None, :]) < support
    at_floor = ~np.any(near & (f.h[None, :] != P.h), axis=1)
    inner = (np.minimum(f.x, 1.0 - f.x) > support) & (np.minimum(f.y, 1.0 - f.y) > support) & at_floor
    assert inner.sum() >= 8
    m_site = sim.lattice_volume * (f.rho_rest + f.p / P.c0 ** 2)
    assert np.max(np.abs(f.m[inner] / m_site[inner] - 1.0)) < 1e-9
    assert np.max(f.m) > 2.5 * np.min(f.m)
    assert sim.wall_ramp() == 1.0
    held = sim.held_temperature()
    assert np.nanmax(np.abs(np.abs(held) - 0.5)) == 0.0


def test_a_stratified_start_with_rest_volumes_gives_each_particle_its_sites_volume():
    """The scene's rest-volume summation (sph_core.effects.continuity): each particle gets its lattice site's
    volume at its target density, m_a = V_lat (rho*_a + p_a / c0^2), exactly (the masses are not solved for:
    the kernel matrix that maps them to densities is ill-conditioned). The density then misses its target
    rho*_a + p_a / c0^2 (p_a the buoyant hydrostatic pressure of the test above) by the kernel average of
    the compression about its own value and by the h that grows with a compressed rest volume (up to
    1.0005 h here), so the start is not solved exactly and this test asserts only what is exact. Measured at
    16 per side, the spread of c0^2 (rho - rho*) - p against the hydrostatic pressure's range: 4.5 % one row
    and more from every wall, 10 % in the rows beside the adiabatic walls, 37 % in the first rows of the
    fixed-temperature walls, whose dummies continue T* log-linearly: the start transient that the resting
    test below sees (its goal is the motion that leaves, not this start)."""
    sim = _cavity(*STRATIFIED, "fluid.properties='constant'", "run.wall_ramp=5", resolution=16)
    f, P = sim.fluid, sim.params
    assert sim.cfg.rest_volume_density
    Ts = 1.0 + 2.0 * EPS * f.T
    P_th = sim.p_th_ratio
    assert abs(P_th - math.fsum(f.m * Ts) / math.fsum(f.m)) < 1e-13
    p_exact = P.rho0 / (2 * EPS) * (P_th * np.log(1.6 / Ts) / (2 * EPS) - (1.0 - f.y))
    p_target = buoyant_pressure(sim.scene, f.x, f.y, P.gravity, sim._buoyant_rho_b(P_th))
    assert np.ptp(p_target - p_exact) < 1e-9 * np.ptp(p_exact)              # the same pressure, up to a constant
    assert np.max(np.abs(f.m / (sim.lattice_volume * (f.rho_rest + p_target / P.c0 ** 2)) - 1.0)) < 1e-9
    assert np.max(np.abs(f.p - P.p_b - P.c0 ** 2 * (f.rho - f.rho_rest))) < 1e-12


def test_the_rest_volume_sum_is_the_mass_sum_at_a_uniform_rest_density():
    """With every rest density equal (T0 everywhere, adiabatic walls) and the lattice's equal masses the two
    forms of the summation density are the same sum (sph_core.effects.continuity)."""
    sets = ("domain.left.temperature=0", "domain.right.temperature=0")
    rv, mass = _cavity(*sets), _cavity(*sets, "numerics.density_weights='mass'")
    assert rv.cfg.rest_volume_density and not mass.cfg.rest_volume_density
    assert np.ptp(rv.fluid.rho_rest) == 0.0
    assert np.max(np.abs(rv.fluid.rho / mass.fluid.rho - 1.0)) < 1e-13


def test_a_boussinesq_stratified_start_has_its_hydrostatic_pressure():
    """The same start in the Boussinesq cavity: rho0 + p / c0^2 with dp/dy = rho0 theta, p = rho0 (y^2 - y) / 2."""
    sim = Simulation(scene("cavity_boussinesq", "resolution=16", *STRATIFIED))
    f, P = sim.fluid, sim.params
    assert np.max(np.abs(f.T - (f.y - 0.5))) < 1e-12
    p_exact = P.rho0 * (f.y ** 2 - f.y) / 2.0
    gauge = P.c0 ** 2 * (f.rho - P.rho0) - p_exact
    assert np.ptp(gauge) < 1e-9 * np.ptp(p_exact)


def test_the_conduction_profile_carries_a_uniform_flux_with_sutherland_conductivity():
    """With k(T) from Sutherland's law the conduction profile is not linear: k(theta) dtheta/dzeta is the same
    across the gap (checked by finite differences), and theta meets the
    wall temperatures."""
    from sph_core.initial import conduction_profile
    from sphv_common.properties import PropertyLaw
    sc = scene("cavity_nonboussinesq", "fluid.epsilon=0.6", "fluid.properties='sutherland'",
               "initial.temperature_profile='conduction'")
    axis, profile = conduction_profile(sc, samples=200001)   # a table fine enough that its slope is the profile's
    assert axis == 0
    z = np.linspace(0.0, 1.0, 2001)
    theta = profile(z)
    assert abs(theta[0] - 0.5) < 1e-12 and abs(theta[-1] + 0.5) < 1e-12
    k = PropertyLaw("sutherland", T0=sc["fluid"]["T0"]).k(1.0 + 1.2 * theta)
    flux = -0.5 * (k[1:] + k[:-1]) * np.diff(theta) / np.diff(z)
    assert np.ptp(flux) < 1e-4 * np.mean(flux)
    assert np.ptp(np.diff(theta)) > 0.2 * abs(np.mean(np.diff(theta)))   # and visibly not linear


def test_the_compressible_stress_is_exact_on_the_lattice_interior_and_as_good_beside_the_walls():
    """sph_core.effects.compressible_stress on u = (x^2/2, x y), div u = 2x, with constant eta, away from the
    walls (more than two supports, so every particle and every neighbour sees a whole lattice).

    The corrected velocity gradient is exact for a quadratic field on a point-symmetric lattice (the
    quadratic part of u_b - u_a is even in r_ab, the kernel gradient odd): G = [[x, 0], [y, x]], so
    tau' = eta (G^T - 2/3 tr G I) = eta [[-x/3, y], [0, -x/3]]. tau' is linear, so the divergence
    (the difference form) gives M_xx div tau' / rho_a exactly, with M_xx = -sum_b V_b x_ab^2 (dW/dr)/r the lattice's
    first moment (summed here from the kernel): div tau' = (eta/3) grad div u = (2 eta/3, 0)."""
    from sph_core.kernel import dw_over_r
    sim = Simulation(scene("cavity_nonboussinesq", "resolution=40", "fluid.epsilon=0.6", "fluid.properties='constant'"))
    f, P = sim.fluid, sim.params
    f.u[:], f.v[:] = 0.5 * f.x * f.x, f.x * f.y
    sim.evaluate()                           # the gradient is gathered in the density pass
    ax, ay = f.ax.copy(), f.ay.copy()
    f.sxx[:] = f.sxy[:] = f.syx[:] = f.syy[:] = 0.0
    sim.walls.sxx[:] = sim.walls.sxy[:] = sim.walls.syx[:] = sim.walls.syy[:] = 0.0
    sim._call("rates")                       # the same rates without the compressible stress
    dax, day = ax - f.ax, ay - f.ay
    sim.evaluate()                           # the stress again, to check it
    margin = 4.0 * P.h + 0.5 * P.dx
    inner = (f.x > margin) & (f.x < 1.0 - margin) & (f.y > margin) & (f.y < 1.0 - margin)
    assert inner.sum() >= 100
    eta = P.eta
    for got, want in ((f.sxx, -eta * f.x / 3.0), (f.sxy, eta * f.y), (f.syx, 0.0 * f.x), (f.syy, -eta * f.x / 3.0)):
        assert np.max(np.abs(got[inner] - want[inner])) <= 1e-9 * eta
    k = np.arange(-4, 5) * P.dx
    ox, oy = np.meshgrid(k, k)
    r2 = ox * ox + oy * oy
    m_xx = -float(np.sum([f.vol[inner].mean() * x * x * dw_over_r(q, P.h) for x, q in zip(ox.ravel(), r2.ravel())]))
    want = m_xx * 2.0 * eta / 3.0 / f.rho[inner]
    assert np.max(np.abs(dax[inner] / want - 1.0)) <= 1e-6
    assert np.max(np.abs(day[inner])) <= 1e-6 * np.max(want)
    assert 0.9 < m_xx < 1.1     # the lattice moment of the Wendland C2 kernel at h = 1.3 dx, near 1

    # beside the walls: u = (sin pi x sin pi y, 0) is no-slip on every wall, and the odd image the ghosts
    # carry continues it, so the dummies' stress (from the fluid's gradient at their mirror points) adds no
    # error of its own: the first row's force, corners left out, is as close to (eta/3) grad div u / rho
    # as the interior's, within half as much again (either wall treatment that was tried and dropped gave
    # errors larger than the force itself there)
    pi = math.pi
    f.u[:], f.v[:] = np.sin(pi * f.x) * np.sin(pi * f.y), 0.0
    sim.evaluate()
    ax, ay = f.ax.copy(), f.ay.copy()
    sim.walls.sxx[:] = sim.walls.sxy[:] = sim.walls.syx[:] = sim.walls.syy[:] = 0.0
    f.sxx[:] = f.sxy[:] = f.syx[:] = f.syy[:] = 0.0
    sim._call("rates")
    ex = eta / 3.0 * -pi * pi * np.sin(pi * f.x) * np.sin(pi * f.y) / f.rho
    ey = eta / 3.0 * pi * pi * np.cos(pi * f.x) * np.cos(pi * f.y) / f.rho
    err = np.hypot(ax - f.ax - ex, ay - f.ay - ey) / (eta * pi * pi / 3.0)
    rows = np.sort(np.stack([f.x, 1.0 - f.x, f.y, 1.0 - f.y]) / P.dx, axis=0)
    first = (rows[0] < 1.0) & (rows[1] > 6.0)
    assert first.sum() >= 40
    assert np.max(err[first]) <= 1.5 * np.max(err[inner]), (np.max(err[first]), np.max(err[inner]))


@pytest.mark.xfail(strict=True, reason="issue #9 must-show 4 not met: with the scene's rest-volume density the "
                   "first rows on the side walls at y = 0.32-0.37 move at 2.3e-2 to 2.8e-2 U_b from t = 4 to 20 (20 per "
                   "side; python -m verification.stratified_rest), where the start's pressure is lowest (-0.046 rho0 "
                   "U_b^2): a tensile instability of the conservative pressure gradient under negative pressure. A "
                   "background pressure of 0.001 rho0 c0^2 removes it (9.9e-5 U_b at t = 20, 1.8e-4 at 40 per side, "
                   "after a start transient of 1.9e-3 near t = 0.2), but moves nu_hot at epsilon 0.005 (40 per side) "
                   "by -0.69 % from the Boussinesq scene's, against must-show 1's 0.3 %, so the scenes carry none. "
                   "With the mass form the run diverged near t = 15 (with the background pressure near t = 14)")
def test_a_resting_stratified_gas_at_epsilon_06_stays_at_rest():
    """Must-show 4: max |u| <= 1e-3 U_b after 20 buoyant time units from the stratified start (the scene
    ``python -m verification.stratified_rest`` steps and watches), and for the last 5 of them."""
    sim = stratified_rest.simulation(20)
    f = sim.fluid
    late = 0.0
    while sim.t < 20.0:
        kick_drift_kick(sim, stable_dt(sim))
        speed = float(np.sqrt(np.max(f.u * f.u + f.v * f.v)))
        if not speed <= 1.0:
            break
        if sim.t >= 15.0:
            late = max(late, speed)
    assert sim.t >= 20.0, f"largest speed {speed:.3g} U_b at t = {sim.t:.3g}"
    assert late <= 1e-3, f"largest speed {late:.3g} U_b over t = 15-20"
    assert speed <= 1e-3


@pytest.fixture(scope="module")
def conduction_limit():
    """The epsilon = 0.6 cavity at Ra = 10 with constant properties, 20 per side, to t = 10: the walls ramp
    to their temperatures over 5 units, and p_th is within 0.06 % of its value at t = 12 from t = 6 on (measured
    at 16-40 per side), so the 5-unit window of the metrics is the steady conduction state."""
    from .conftest import run_case
    result, _ = run_case("cavity_nonboussinesq", "resolution=20", "fluid.Ra=10", "fluid.properties='constant'",
                         "run.t_end=10", threads=1)
    assert result["status"] == "ok"
    return result["metrics"]


def test_the_conduction_limit_at_epsilon_06_has_the_exact_thermodynamic_pressure(conduction_limit):
    """With constant k the steady conduction profile is linear, T* = 1 + 2 eps (1/2 - x), and the cavity's
    fixed mass M = int p_th / (R T) dV = rho0 V gives p_th / p0 = 1 / <1/T*> = 2 eps / ln((1 + eps)/(1 - eps))
    (0.865617 at eps = 0.6; the FiPy reference's test_reference.py checks the same limit). Within 0.3 %,
    issue #9 must-show 2's p_th goal: a case with no boundary layer to resolve must meet it. Measured -0.07 %
    at 20 per side with the scene's rest-volume density; with the mass form +0.17 % (+0.30 % at 16, -0.01 %
    at 25, -0.07 % at 32, -0.14 % at 40)."""
    exact = 2.0 * EPS / math.log((1.0 + EPS) / (1.0 - EPS))
    assert abs(conduction_limit["p_th_ratio"] / exact - 1.0) <= 0.003


@pytest.mark.xfail(strict=True, reason="nu_hot reads 1.0123 and nu_cold 1.0179 at 20 per side with the scene's "
                   "rest-volume density (energy imbalance 0.55 %). With the mass form, nu_hot read 1.0118 at 20 per "
                   "side, 1.007-1.012 from 16 to 40 per side, "
                   "not converging (the Boussinesq cavity's 0.9988). The metric divides by the lattice's volume "
                   "fraction 1/1.0105 (h = 1.3 dx); the cold particles, packed closer under an h floored at the "
                   "lattice h (h/s up to 1.91), tile 1/1.0015 of their space; the harmonic mean of the lattice sums "
                   "across the conduction profile accounts for 0.21 % of the excess, the rest is not explained. "
                   "The adiabatic walls also pass 0.45 % of the heat at 20 per side (0.26 % at 40), both outwards "
                   "(the Boussinesq image walls' leaks cancel), so nu_cold was lower (energy imbalance 0.40 %)")
def test_the_conduction_limit_at_epsilon_06_has_nu_1(conduction_limit):
    """Issue #8 must-show 5's conduction limit, beyond Boussinesq: nu_hot within 0.5 % of 1."""
    assert abs(conduction_limit["nu_hot"] - 1.0) <= 0.005


def test_the_shift_reads_the_uncorrected_velocity_sums_of_the_stress_gather():
    """With the compressible stress, the density pass gathers grad u once: the stress takes the corrected
    G = S_a M_a^-1, exact for a linear field, and the shift's velocity correction the sums S_a =
    sum_b V_b (u_b - u_a) (x) grad_a W_ab themselves, the operator the Boussinesq scenes' rates pass
    gathers (sph_core.shifting), which for a linear field is M_a grad u, about 4 % short on the lattice
    at h = 1.3 dx. The volumes are the previous evaluation's, so the field is evaluated twice in place."""
    sim = Simulation(scene("cavity_nonboussinesq", "resolution=24", "fluid.epsilon=0.6"))
    f, P = sim.fluid, sim.params
    assert sim.cfg.full_stress and sim.cfg.shifting and "velocity_gradient" not in sim.passes
    g = np.array([[0.4, -0.2], [0.1, 0.3]])          # G_ij = d_j u_i
    f.u[:], f.v[:] = g[0, 0] * f.x + g[0, 1] * f.y, g[1, 0] * f.x + g[1, 1] * f.y
    sim.evaluate()
    sim.evaluate()
    margin = 2.0 * P.h + 0.5 * P.dx                  # no dummy in the support
    inner = np.flatnonzero((f.x > margin) & (f.x < 1 - margin) & (f.y > margin) & (f.y < 1 - margin))
    assert inner.size >= 50
    for a in inner[::7]:
        m = moment_matrix(sim, a)      # the walls are farther than 2h, so the minimum image changes nothing
        np.testing.assert_allclose([f.gxx[a], f.gxy[a], f.gyx[a], f.gyy[a]], g.ravel(), rtol=0, atol=1e-10)
        np.testing.assert_allclose(np.r_[f.gu[a], f.gv[a]], (g @ m).ravel(), rtol=0, atol=1e-10)
        assert abs(m[0, 0] - 1.0) > 0.01               # so the two are told apart
