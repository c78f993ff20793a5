"""Must show 1: conduction in a walled square against its double Fourier series.

Goal (issue): observed order >= 1.5 over 20/40/80 particles per side and
relative L2 error <= 1 % at 80. The order is Celik et al.'s (2008) observed
order of the error over the three resolutions (``verification.studies``, the
project's one implementation).
"""
import numpy as np

from sph_core.simulation import Simulation
from verification.studies import study

from .conftest import RATCHET, recorded, run_case, scene


def test_observed_order_and_error_at_80():
    res = np.array([20, 40, 80])
    err = np.array([run_case("conduction", f"resolution={r}")[0]["metrics"]["l2_rel_error"] for r in res])
    order = study(res.tolist(), err.tolist())["p"]
    print(f"conduction L2 errors {dict(zip(res.tolist(), err.tolist()))}, observed order {order:.3f}")
    assert order >= 1.5
    assert err[-1] <= 0.01
    assert err[-1] <= RATCHET * recorded("conduction_l2_rel_error_80")


def test_adiabatic_box_conserves_heat_to_round_off():
    """With every wall adiabatic the antisymmetric pair flux keeps sum m T fixed."""
    sides = [f"domain.{s}.thermal=adiabatic" for s in ("left", "right", "bottom", "top")]
    sc = scene("conduction", "resolution=16", "effects=['conduction', 'adiabatic_walls']", *sides)
    sim = Simulation(sc)
    f = sim.fluid
    f.T[:] = np.sin(3 * f.x) + np.cos(5 * f.y)
    from sph_core.integrator import kick_drift_kick
    from sph_core.timestep import stable_dt
    sim.evaluate()
    heat0 = np.sum(f.m * f.T)
    for _ in range(200):
        kick_drift_kick(sim, stable_dt(sim))
    heat = np.sum(sim.fluid.m * sim.fluid.T)
    assert abs(heat - heat0) <= 1e-12 * np.sum(np.abs(f.m * f.T))
    assert np.std(sim.fluid.T) < np.std(np.sin(3 * f.x) + np.cos(5 * f.y))
