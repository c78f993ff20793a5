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


def _adiabatic_box_heat_change(resolution):
    """Relative change of sum m T by t = 0.01 in a box with every wall adiabatic."""
    from sph_core.integrator import kick_drift_kick
    from sph_core.timestep import stable_dt
    sides = [f"domain.{s}.thermal=adiabatic" for s in ("left", "right", "bottom", "top")]
    sim = Simulation(scene("conduction", f"resolution={resolution}", "effects=['conduction', 'adiabatic_walls']",
                           *sides))
    f = sim.fluid
    f.T[:] = np.sin(3 * f.x) + np.cos(5 * f.y)
    sim.evaluate()
    heat0, scale = np.sum(f.m * f.T), np.sum(np.abs(f.m * f.T))
    while sim.t < 0.01:
        kick_drift_kick(sim, stable_dt(sim))
    assert np.std(sim.fluid.T) < np.std(np.sin(3 * f.x) + np.cos(5 * f.y))
    return abs(np.sum(sim.fluid.m * sim.fluid.T) - heat0) / scale


def test_adiabatic_box_conserves_heat_to_truncation_error():
    """Adiabatic walls are mirror planes of T (image dummies with the fluid's conductivity,
    sph_core.effects.walls): the flux through them is zero to truncation error, not round-off.
    Measured 3.9e-4 at 16 and 8.5e-5 at 32 per side by t = 0.01 (order 2.2); the test asks for
    at most 1e-3 at 16 and a second-order-like fall (factor >= 3) on halving dx."""
    coarse, fine = _adiabatic_box_heat_change(16), _adiabatic_box_heat_change(32)
    assert coarse <= 1e-3
    assert fine <= coarse / 3.0
