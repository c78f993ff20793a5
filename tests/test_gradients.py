"""The corrected pressure gradient and the shifting corrections, on fields with exact answers."""
import numpy as np
import pytest

from sph_core.shifting import apply_shift
from sph_core.simulation import Simulation

from .conftest import scene


def _linear_pressure_force(form):
    """(a_x, a_y, rho) of particles >= 3h from the seam of a periodic box whose pressure is
    p = 2 + 0.3 x + 0.2 y, on a lattice disordered by 0.25 dx."""
    sim = Simulation(scene("taylor_green", "resolution=40", "effects=['pressure']", "numerics.shifting=none",
                           f"numerics.pressure_gradient={form}", "numerics.h_over_dx=1.3"))
    f = sim.fluid
    rng = np.random.default_rng(7)
    f.x += 0.25 * sim.params.dx * rng.uniform(-1, 1, f.n)
    f.y += 0.25 * sim.params.dx * rng.uniform(-1, 1, f.n)
    sim.wrap_periodic()
    sim.evaluate()
    f.p[:] = 2.0 + 0.3 * f.x + 0.2 * f.y
    sim.rates()
    margin = 3.0 * sim.params.h
    inside = (f.x > margin) & (f.x < 1 - margin) & (f.y > margin) & (f.y < 1 - margin)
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
    apply_shift(1.0, 1.0, x, y, u, v, None, rho, gc, 2 * grad, -grad, None, grad)
    assert np.allclose(x - x0, -1e-3) and np.allclose(y - y0, 2e-3)
    np.testing.assert_allclose(rho, lin(x, y), rtol=1e-14)
    np.testing.assert_allclose(u, 2 * lin(x, y), rtol=1e-14)
    np.testing.assert_allclose(v, -lin(x, y), rtol=1e-14)
