"""The corrected pressure gradient and the shifting corrections, on fields with exact answers."""
import numpy as np
import pytest

from sph_core.shifting import apply_shift
from sph_core.simulation import Simulation

from .conftest import moment_matrix, scene


def _linear_pressure_force(form):
    """(a_x, a_y, rho) of particles >= 3h from the seam of a periodic box whose pressure is
    p = 2 + 0.3 x + 0.2 y, on a lattice disordered by 0.25 dx."""
    sim, inside = _disordered_box("effects=['pressure']", "numerics.shifting=none",
                                  f"numerics.pressure_gradient={form}", "numerics.h_over_dx=1.3", seed=7)
    f = sim.fluid
    f.p[:] = 2.0 + 0.3 * f.x + 0.2 * f.y
    sim.rates()
    return f.ax[inside], f.ay[inside], f.rho[inside]


def test_corrected_pressure_gradient_is_exact_for_a_linear_field_on_disordered_particles():
    """-grad p / rho with grad p = (0.3, 0.2): to round-off with the correction; the
    conservative form is off by O(1) there (why the correction exists)."""
    ax, ay, rho = _linear_pressure_force("corrected")
    np.testing.assert_allclose(ax, -0.3 / rho, rtol=1e-9)
    np.testing.assert_allclose(ay, -0.2 / rho, rtol=1e-9)
    ax, ay, rho = _linear_pressure_force("conservative")
    assert np.max(np.abs(ax * rho + 0.3)) > 0.3    # the p = 2 offset is not cancelled on disorder


def test_shift_carries_continuity_density_and_velocity_to_first_order():
    """A shift moves rho, u, v along their (exact) gradients: exact for linear fields."""
    n = 5
    x = np.linspace(0.1, 0.5, n)
    y = np.linspace(0.2, 0.3, n)
    lin = lambda x, y: 1.0 + 0.01 * x - 0.02 * y
    rho, u, v = lin(x, y), 2 * lin(x, y), -lin(x, y)
    grad = np.tile([0.01, -0.02], (n, 1))
    gc = np.tile([1e-3, -2e-3], (n, 1))
    x0, y0 = x.copy(), y.copy()
    from types import SimpleNamespace
    view = SimpleNamespace(x=x, y=y, u=u, v=v, T=None, rho=rho, gc=gc, gu=2 * grad, gv=-grad, grho=grad)
    apply_shift(1.0, 1.0, view)
    assert np.allclose(x - x0, -1e-3) and np.allclose(y - y0, 2e-3)
    np.testing.assert_allclose(rho, lin(x, y), rtol=1e-14)
    np.testing.assert_allclose(u, 2 * lin(x, y), rtol=1e-14)
    np.testing.assert_allclose(v, -lin(x, y), rtol=1e-14)


def _disordered_box(*overrides, seed=11):
    """A periodic Taylor-Green box (as shipped, with ``overrides``) on a lattice disordered by
    0.25 dx, evaluated, and the mask of its particles >= 3h from the seam."""
    sim = Simulation(scene("taylor_green", "resolution=40", *overrides))
    f = sim.fluid
    rng = np.random.default_rng(seed)
    f.x += 0.25 * sim.params.dx * rng.uniform(-1, 1, f.n)
    f.y += 0.25 * sim.params.dx * rng.uniform(-1, 1, f.n)
    sim.wrap_periodic()
    sim.evaluate()
    margin = 3.0 * sim.params.h
    inside = (f.x > margin) & (f.x < 1 - margin) & (f.y > margin) & (f.y < 1 - margin)
    return sim, inside


def test_corrected_divergence_is_exact_for_a_linear_velocity_on_disordered_particles():
    """drho/dt = -rho div u with u = (0.3 x - 0.1 y, 0.2 x + 0.5 y), div u = 0.8, on a uniform
    density (so the delta-SPH diffusion term is zero): to round-off, on any arrangement."""
    sim, inside = _disordered_box()
    f = sim.fluid
    f.u[:] = 0.3 * f.x - 0.1 * f.y
    f.v[:] = 0.2 * f.x + 0.5 * f.y
    f.rho[:] = sim.params.rho0
    f.vol[:] = f.m / f.rho
    sim._call("density_rate")
    np.testing.assert_allclose(f.drho[inside], -sim.params.rho0 * 0.8, rtol=1e-10)


def test_shifting_gradients_of_linear_fields_are_the_moment_matrix_times_the_gradient():
    """The shifting gradients sum_b V_b (phi_b - phi_a) grad W_ab of linear u, v and rho are
    M_a grad phi exactly (M_a the first-moment matrix), on a disordered lattice."""
    sim, inside = _disordered_box("effects=['pressure', 'viscosity', 'conduction']", "fluid.Pr=1.0")
    f = sim.fluid
    grads = {"u": (0.4, -0.2), "v": (0.1, 0.3), "rho": (1e-3, 2e-3)}
    for name, (gx, gy) in grads.items():
        getattr(f, name)[:] = 1.0 + gx * f.x + gy * f.y
    f.vol[:] = f.m / f.rho
    sim.rates()
    out = {"u": f.gu, "v": f.gv, "rho": f.grho}
    for a in np.flatnonzero(inside)[::97]:
        m = moment_matrix(sim, a)
        for name, g in grads.items():
            np.testing.assert_allclose(out[name][a], m @ np.array(g), rtol=0, atol=1e-12 + 1e-10 * np.abs(g).max())


def test_the_shift_moves_heat_with_its_particles():
    """A shift changes positions and velocities but no particle's temperature, so the heat content
    sum m c_p T is untouched by it (the first-order correction T += dr . grad T pumped heat into the
    hot half of a heated cavity: sph_core.shifting)."""
    from sph_core.integrator import kick_drift_kick
    from sph_core.timestep import stable_dt
    sim = Simulation(scene("cavity_boussinesq", "resolution=16", "fluid.Ra=1e4"))
    for _ in range(300):
        kick_drift_kick(sim, stable_dt(sim))
    f = sim.fluid
    T, x, u = f.T.copy(), f.x.copy(), f.u.copy()
    sim.shift(stable_dt(sim))
    assert not np.array_equal(f.x, x) and not np.array_equal(f.u, u), "the shift did nothing"
    assert np.array_equal(f.T, T)


def test_the_shift_amplitude_scales_with_numerics_shifting_factor():
    """``numerics.shifting_factor`` A is the factor of dr = -A h U dt grad C (sph_core.shifting): from one
    state, A = 2 moves every particle half as far as the shipped A = 4 (below the 0.1 h cap), and A = 0
    leaves positions and velocities as they were."""
    from sph_core.integrator import kick_drift_kick
    from sph_core.timestep import stable_dt
    sim = Simulation(scene("cavity_boussinesq", "resolution=16", "fluid.Ra=1e4"))
    assert sim.scene["numerics"]["shifting_factor"] == 4.0
    for _ in range(100):
        kick_drift_kick(sim, stable_dt(sim))
    f, dt = sim.fluid, stable_dt(sim)
    start, t, steps = sim.checkpoint_arrays(), sim.t, sim.step_count
    moves = {}
    for a in (4.0, 2.0, 0.0):
        sim.restore({k: v.copy() for k, v in start.items()}, t, steps)
        sim.scene["numerics"]["shifting_factor"] = a
        x, y, u = f.x.copy(), f.y.copy(), f.u.copy()
        sim.shift(dt)
        moves[a] = (np.hypot(f.x - x, f.y - y), np.array_equal(f.u, u))
    full, half, none = moves[4.0][0], moves[2.0][0], moves[0.0][0]
    assert full.max() > 0.0 and full.max() < 0.1 * sim.params.h        # below the cap, so the scaling is exact
    np.testing.assert_allclose(half, 0.5 * full, rtol=0, atol=1e-15)   # round-off of x + dx - x, x of order 1
    assert not none.any() and moves[0.0][1]
