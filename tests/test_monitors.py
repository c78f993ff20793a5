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


def test_a_core_still_filling_with_heat_is_not_steady():
    """Kinetic energy and wall heats flat (heat 2 in, 2 out), the heat's first moment still moving at
    0.02 per time unit: the residual is that rate over the wall heat, 0.01 (the planes' mean flux
    imbalance; the 5 % of the half-window spacing, as above), and with the moment flat it is zero."""
    h = _history(lambda t: np.full_like(t, 1.0), lambda t: np.full_like(t, 2.0), lambda t: np.zeros_like(t))
    t = np.asarray(h["t"])
    h["heat_moment"] = list(0.3 + 0.02 * t)
    assert steady(h, RUNC, ("left", "right")) == pytest.approx(0.01, rel=0.06)
    h["heat_moment"] = list(np.full_like(t, 0.3))
    assert steady(h, RUNC, ("left", "right")) < 1e-12


def test_a_gas_still_cooling_is_not_steady_however_small_its_heat_content():
    """Where the rest density follows temperature (p_th in the history) the heat content H = sum m T,
    which fixes P = 1 + 2 epsilon H / M, is watched against the wall heat, not its own size: falling
    by 0.006 per time unit against walls passing 2, the residual is 0.003 (the 5 % of the half-window
    spacing, as above), whether H sits near 0 or near 100. Without p_th (a Boussinesq scene) the heat
    content is not watched: its wandering with the walls' net heat is not a drift of the flow."""
    h = _history(lambda t: np.full_like(t, 1.0), lambda t: np.full_like(t, 2.0), lambda t: np.zeros_like(t))
    t = np.asarray(h["t"])
    for offset in (0.0, 100.0):
        h["heat"] = list(offset + 0.01 - 0.006 * t)
        h.pop("p_th_ratio", None)
        assert steady(h, RUNC, ("left", "right")) < 1e-12
        h["p_th_ratio"] = list(1.0 + 1.2 * np.asarray(h["heat"]))
        assert steady(h, RUNC, ("left", "right")) == pytest.approx(0.003, rel=0.06)


def test_a_watched_quantity_with_nan_in_the_window_gives_none():
    """A key first recorded after a resume is NaN-padded: the criterion waits for a full window of it
    rather than reading the NaN as no change (max(0, nan) is 0 in Python)."""
    h = _history(lambda t: np.full_like(t, 1.0), lambda t: np.full_like(t, 2.0), lambda t: np.zeros_like(t))
    h["heat_moment"] = [np.nan] * 35 + [0.3] * 6
    assert steady(h, RUNC, ("left", "right")) is None
    h["heat_moment"] = [np.nan] * 5 + [0.3] * 36
    assert steady(h, RUNC, ("left", "right")) < 1e-12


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


def test_a_conducting_cavity_stops_steady_with_its_heat_moment_settled():
    """The heat's first moment in a real run: the Ra = 10 cavity (close to pure conduction) at 12 per
    side, the stop at steady state on. The moment is recorded at every diagnostics time; the run stops
    steady before t_end; and the moment then is that of the conduction profile theta = 1/2 - x on the
    particles, sum m (1/2 - x) (x - 1/2), within 0.3 % (measured 0.05 %: the particles' T departs from
    the linear profile by at most 0.0027, and Ra = 10 convects 0.1 % of the heat, nu_hot 0.9988). That
    sum is -1/12 less 2.0 % (measured): the masses tile 1/1.0105 of the square at h = 1.3 dx, and the
    lattice's midpoint sum of the quadratic is off by dx^2 / 12."""
    from .conftest import run_case

    result, outcome = run_case("cavity_boussinesq", "resolution=12", "fluid.Ra=10", "run.t_end=40",
                               "run.diagnostics_every=0.1", "run.steady_tolerance=1e-3", threads=1)
    h, f = result["history"], outcome.sim.fluid
    assert result["stopped_by"] == "steady_state" and result["t_end"] < 40, result["status"]
    assert len(h["heat_moment"]) == len(h["t"]) and np.isfinite(h["heat_moment"]).all()
    assert h["heat_moment"][-1] == pytest.approx(float(np.sum(f.m * (0.5 - f.x) * (f.x - 0.5))), rel=0.003)


@pytest.mark.parametrize("hot, cold", [("left", "right"), ("right", "left"), ("bottom", "top"), ("top", "bottom")])
def test_the_heat_moment_is_measured_from_the_hot_wall_whichever_side_it_is(hot, cold):
    """s runs from the hot wall (0) to the cold one (1) in every orientation: with T = 1/2 - s laid on
    the particles the moment is sum m (1/2 - s) (s - 1/2); a uniform T does not move it (the lattice is
    symmetric about the mid-plane); walls at one temperature give None."""
    from sph_core import diagnostics
    from sph_core.simulation import Simulation
    from .conftest import scene

    sides = {"left", "right", "bottom", "top"}
    sets = [f"domain.{hot}.thermal='fixed'", f"domain.{hot}.temperature=0.5",
            f"domain.{cold}.thermal='fixed'", f"domain.{cold}.temperature=-0.5"]
    sets += [f"domain.{s}.thermal='adiabatic'" for s in sides - {hot, cold}]
    sim = Simulation(scene("cavity_boussinesq", "resolution=8", *sets))
    f = sim.fluid
    s = {"left": f.x, "right": 1 - f.x, "bottom": f.y, "top": 1 - f.y}[hot]
    f.T[:] = 0.5 - s
    assert diagnostics.heat_moment(sim) == pytest.approx(float(np.sum(f.m * (0.5 - s) * (s - 0.5))), rel=1e-12)
    f.T[:] = 0.3
    assert abs(diagnostics.heat_moment(sim)) < 1e-12
    sim.scene["domain"][cold]["temperature"] = 0.5
    assert diagnostics.heat_moment(sim) is None


def test_no_heat_moment_between_walls_that_are_not_opposite():
    from sph_core import diagnostics
    from sph_core.simulation import Simulation
    from .conftest import scene

    sim = Simulation(scene("cavity_boussinesq", "resolution=8", "domain.right.thermal='adiabatic'",
                           "domain.top.thermal='fixed'", "domain.top.temperature=-0.5"))
    assert diagnostics.heat_moment(sim) is None
