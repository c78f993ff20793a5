"""The steady-state criterion of sph_core.monitors on histories whose answer is known."""
from __future__ import annotations

import numpy as np

from sph_core.monitors import steady

RUNC = {"steady_window": 5.0}


def _history(f_ke, f_hot, f_adiabatic, n=41, dt=0.25):
    t = np.arange(n) * dt
    return {"t": list(t), "kinetic_energy": list(f_ke(t)), "heat_left": list(f_hot(t)),
            "heat_right": list(-f_hot(t)), "heat_top": list(f_adiabatic(t))}


def test_a_linear_drift_reads_as_its_relative_slope():
    """KE = 1 + 0.01 t over t = 0..10: the relative slope at the window's middle is 0.01 / 1.075.
    Sampled every 0.25, the half-window means sit 2.625 apart (10 and 11 samples, the middle sample
    in the second half), not 2.5: the criterion reads 5 % high, so within 6 % here."""
    h = _history(lambda t: 1 + 0.01 * t, lambda t: np.full_like(t, 2.0), lambda t: np.zeros_like(t))
    assert abs(steady(h, RUNC, ("left", "right")) / (0.01 / 1.075) - 1) < 0.06


def test_an_adiabatic_side_near_zero_is_not_watched():
    """A steady state with an adiabatic side whose heat is scatter about zero: steady only when the
    criterion watches the fixed-temperature sides (with every side, the scatter reads as change)."""
    rng = np.random.default_rng(1)
    h = _history(lambda t: np.full_like(t, 1.0), lambda t: np.full_like(t, 2.0),
                 lambda t: 1e-5 * rng.standard_normal(t.size))
    assert steady(h, RUNC, ("left", "right")) < 1e-12
    assert steady(h, RUNC) > 0.1


def test_short_history_gives_none():
    h = _history(lambda t: 1 + 0 * t, lambda t: 1 + 0 * t, lambda t: 0 * t, n=5)
    assert steady(h, RUNC) is None
