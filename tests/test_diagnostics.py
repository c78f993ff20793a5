"""The diagnostics stage: per-side wall heat closes the energy balance; probes; ordered totals."""
import numpy as np

from sph_core import diagnostics
from sph_core.simulation import Simulation

from .conftest import scene


def test_wall_heat_per_side_closes_the_energy_balance_to_round_off():
    """d/dt sum m c_p T = sum over sides of Q_s, the wall-fluid pair terms of the energy equation."""
    sim = Simulation(scene("conduction", "resolution=20",
                           "effects=['conduction', 'fixed_temperature_walls', 'adiabatic_walls']",
                           "domain.left.temperature=0.5", "domain.right.temperature=-0.5",
                           "domain.bottom.thermal='adiabatic'", "domain.top.thermal='adiabatic'"))
    f = sim.fluid
    f.T[:] = 0.2 * np.sin(3 * f.x) * np.cos(2 * f.y)
    sim.evaluate()
    q = diagnostics.wall_heat(sim)
    assert set(q) == {"left", "right", "bottom", "top"}
    assert q["bottom"] == 0.0 and q["top"] == 0.0          # adiabatic: k = 0 on their dummies
    assert q["left"] > 0 > q["right"]                      # heat in from the hot wall, out at the cold one
    rate = float(np.sum(f.m * f.dT))
    assert abs(rate - sum(q.values())) <= 1e-12 * (abs(q["left"]) + abs(q["right"]))


def test_probe_samples_a_linear_field_exactly_along_a_line():
    sim = Simulation(scene("conduction", "resolution=20"))
    f = sim.fluid
    f.T[:] = 0.25 + 0.5 * f.x - 0.75 * f.y
    xs = np.linspace(0.05, 0.95, 101)
    got = diagnostics.sample(sim, xs, np.full_like(xs, 0.5), ["T"])["T"]
    np.testing.assert_allclose(got, 0.25 + 0.5 * xs - 0.375, rtol=0, atol=1e-12)


def test_totals_are_the_same_on_one_and_two_threads():
    import numba
    import pytest

    from sph_core import run
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs two cores")
    sc = scene("poiseuille", "run.t_end=0.05")
    one, two = run(sc, threads=1).sim, run(sc, threads=2).sim
    assert diagnostics.totals(one) == diagnostics.totals(two)
