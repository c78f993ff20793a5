"""The steady-state criterion of sph_core.monitors on histories whose answer is known."""
from __future__ import annotations

import numpy as np
import pytest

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


def test_the_history_records_every_monitored_quantity_at_every_diagnostics_time():
    """Issue #11: each monitor's quantity (density error, rms Mach, escaped count, time step) is in the
    history beside t, so the report can show how near its limit a run came. A short coarse cavity run:
    every list as long as t, the density error and Mach number under their limits (the run ended ok),
    the time step positive and the count of escaped particles zero."""
    from .conftest import run_case

    result, outcome = run_case("cavity_boussinesq", "resolution=12", "run.t_end=2", "run.diagnostics_every=0.25",
                               "run.steady_tolerance=0", threads=1)
    assert result["status"] == "ok"
    h, runc = result["history"], outcome.sim.scene["run"]
    assert len(h["t"]) == 8
    for key in ("max_density_error", "rms_mach", "escaped", "dt"):
        assert len(h[key]) == len(h["t"]), key
        assert np.isfinite(h[key]).all(), key
    assert 0 < max(h["max_density_error"]) <= runc["max_density_error"]
    assert 0 < max(h["rms_mach"]) <= runc["max_mach"]
    assert min(h["dt"]) > 0 and max(h["escaped"]) == 0


def test_a_quantity_first_recorded_after_a_resume_is_padded_with_nan():
    """A checkpoint written before a quantity was recorded restores a shorter history; the new key's
    list is padded with NaN at the earlier times, so every list stays aligned with t."""
    from .conftest import scene
    from sph_core.simulation import Simulation

    sim = Simulation(scene("cavity_boussinesq", "resolution=8"))
    sim.history = {"t": [0.1, 0.2], "kinetic_energy": [1.0, 2.0]}
    sim.record_history(dt=1e-3)
    assert len(sim.history["t"]) == 3 and len(sim.history["kinetic_energy"]) == 3
    assert np.isnan(sim.history["rms_mach"][:2]).all() and np.isfinite(sim.history["rms_mach"][2])
    assert sim.history["dt"] == [pytest.approx(np.nan, nan_ok=True)] * 2 + [1e-3]
