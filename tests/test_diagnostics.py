"""The diagnostics stage: per-side wall heat closes the energy balance; probes; ordered totals."""
import numpy as np

from sph_core import diagnostics
from sph_core.simulation import Simulation

from .conftest import scene


def _box_heat(resolution):
    sim = Simulation(scene("conduction", f"resolution={resolution}",
                           "effects=['conduction', 'fixed_temperature_walls', 'adiabatic_walls']",
                           "domain.left.temperature=0.5", "domain.right.temperature=-0.5",
                           "domain.bottom.thermal='adiabatic'", "domain.top.thermal='adiabatic'"))
    f = sim.fluid
    # conduction's linear profile plus a mode with zero normal gradient on the adiabatic walls
    f.T[:] = 0.5 - f.x + 0.2 * np.sin(3 * f.x) * np.cos(np.pi * f.y)
    sim.evaluate()
    return sim, diagnostics.wall_heat(sim)


def test_wall_heat_per_side_closes_the_energy_balance_to_round_off():
    """d/dt sum m c_p T = sum over sides of Q_s, the wall-fluid pair terms of the energy equation;
    the extra mode carries no net heat through the hot and cold walls, so they pass k dtheta."""
    sim, q = _box_heat(20)
    f = sim.fluid
    assert set(q) == {"left", "right", "bottom", "top"}
    k = sim.params.k
    assert abs(q["left"] / k - 1.0) < 1e-12 and abs(q["right"] / k + 1.0) < 1e-12
    rate = float(np.sum(f.m * f.dT))
    assert abs(rate - sum(q.values())) <= 1e-12 * (abs(q["left"]) + abs(q["right"]))


def test_adiabatic_walls_leak_at_truncation_order():
    """Image dummies make an adiabatic wall's flux zero only to truncation error: each adiabatic
    side passed 1.26 % of the hot wall's heat at 20 per side and 0.65 % at 40 (first order). The
    test asks of each side the issue's 0.5 % energy balance at 100 per side, scaled to 20 at first
    order (2.5 %), and a fall by at least 1.8 on halving dx."""
    leak = []
    for res in (20, 40):
        _, q = _box_heat(res)
        leak.append(max(abs(q["bottom"]), abs(q["top"])) / abs(q["left"]))
    assert leak[0] <= 0.005 * 100 / 20
    assert leak[1] <= leak[0] / 1.8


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


def test_the_heat_per_dummy_adds_up_to_the_heat_per_side():
    """The local Nusselt number bins the heat of each dummy: the dummies of a side pass the fluid
    exactly the heat the per-side sum over the fluid gathers (the same pair terms, summed the other way)."""
    from sph_core.integrator import kick_drift_kick
    from sph_core.timestep import stable_dt
    from sphv_common.schema import SIDES

    sim = Simulation(scene("cavity_boussinesq", "resolution=16", "fluid.Ra=1e4"))
    for _ in range(200):
        kick_drift_kick(sim, stable_dt(sim))
    per_side = diagnostics.wall_heat(sim)
    qd = diagnostics.dummy_heat(sim)
    for side, q in per_side.items():
        mine = sim.walls.heat_side == SIDES.index(side)
        assert abs(qd[mine].sum() - q) <= 1e-12 * max(abs(v) for v in per_side.values()), side


def test_with_the_quadratic_image_an_adiabatic_wall_passes_almost_no_heat():
    """The leak above comes from the linear fit's O(h^2 T'') error at the mirror points, on the
    one-sided neighbourhood next to the wall. With ``numerics.wall_image = "quadratic"`` it was
    7e-5 of the hot wall's heat at 20 per side and 1e-5 at 40 (measured; third order): asked here,
    below 1e-3 at 20 (a twentieth of the linear image's) and a fall by at least 4 on halving dx."""
    leak = []
    for res in (20, 40):
        sim = Simulation(scene("conduction", f"resolution={res}",
                               "effects=['conduction', 'fixed_temperature_walls', 'adiabatic_walls']",
                               "domain.left.temperature=0.5", "domain.right.temperature=-0.5",
                               "domain.bottom.thermal='adiabatic'", "domain.top.thermal='adiabatic'",
                               "numerics.wall_image='quadratic'", "numerics.laplacian='tensor'"))
        f = sim.fluid
        f.T[:] = 0.5 - f.x + 0.2 * np.sin(3 * f.x) * np.cos(np.pi * f.y)
        sim.evaluate()
        q = diagnostics.wall_heat(sim)
        rate = float(np.sum(f.m * f.dT))
        assert abs(rate - sum(q.values())) <= 1e-12 * (abs(q["left"]) + abs(q["right"]))   # tensor: still conservative
        leak.append(max(abs(q["bottom"]), abs(q["top"])) / abs(q["left"]))
    assert leak[0] < 1e-3
    assert leak[1] <= leak[0] / 4
