"""Boussinesq natural convection in the SPH core (issue #8): the checks that fit in make test.

Runs use the shipped scenes' numerics unchanged (one set for every Ra:
verification/scenes/cavity_boussinesq.toml). Where a goal of the issue is not
met yet, the test asserts the goal and is marked ``xfail(strict=True)`` with
the figure measured: it fails loudly (XPASS) the day the goal is met, so the
mark cannot outlive the shortfall.
"""
from __future__ import annotations

import json
import subprocess
import sys
from functools import lru_cache

import numpy as np
import pytest

from sph_core import diagnostics

from .conftest import SCENES, run_case


@lru_cache(maxsize=None)
def _cavity(*overrides):
    return run_case("cavity_boussinesq", "resolution=20", "fluid.Ra=1e3", "run.t_end=15", *overrides, threads=1)


@pytest.mark.xfail(strict=True, reason="measured max|u| = 1.4e-2 U_b with the scenes' numerics of 2026-12-21 (peak-speed "
                                       "Fickian shifting, tensor Laplacian, quadratic wall image), beside the adiabatic "
                                       "side walls at mid-height; 4.4e-3 with the linear image, 3.2e-4 without shifting, "
                                       "2.3e-3 with the scalar Laplacian and linear image before: the shift feeds on the "
                                       "noise it moves, and the quadratic image's curvature amplifies it; goal not met")
def test_stably_stratified_cavity_stays_at_rest():
    """T rising with height between a cold bottom and a hot top, adiabatic sides: buoyancy is balanced
    by the pressure, and after 20 buoyant time units max|u| <= 1e-3 U_b (issue #8 must-show 5)."""
    result, outcome = run_case(
        "cavity_boussinesq", "resolution=20", "run.t_end=20",
        "domain.left.thermal='adiabatic'", "domain.right.thermal='adiabatic'",
        "domain.bottom.thermal='fixed'", "domain.top.thermal='fixed'", "domain.bottom.temperature=-0.5",
        "domain.top.temperature=0.5", "domain.left.temperature=0.0", "domain.right.temperature=0.0", threads=1)
    f = outcome.fields
    assert result["status"] == "ok"
    assert float(np.sqrt(f["u"] ** 2 + f["v"] ** 2).max()) <= 1e-3


@pytest.mark.xfail(strict=True, reason="measured: at Ra 1e6 the peak-speed shift makes the resting stratification "
                                       "unstable: the density monitor stops it at t = 16.37 (2 %) with the scenes' "
                                       "numerics of 2026-12-21, at t = 9.32 before them (rms speed 7.7e-4 U_b at t = 1, "
                                       "1.0e-2 at t = 5); without shifting it decayed to 3.2e-4 U_b by t = 20")
def test_a_stably_stratified_cavity_at_ra_1e6_stays_at_rest():
    """The stratified cavity of the test above at Ra 1e6 (viscosity and diffusivity ten times smaller),
    50 per side, a case no issue names: the core of the convecting cavity at Ra 1e6 is such a
    stratification, so a shift that cannot hold it at rest stirs that core. Goal as above: every monitor
    green to t = 20 and max|u| <= 1e-3 U_b there."""
    result, outcome = run_case(
        "cavity_boussinesq", "resolution=50", "fluid.Ra=1e6", "run.t_end=20",
        "domain.left.thermal='adiabatic'", "domain.right.thermal='adiabatic'",
        "domain.bottom.thermal='fixed'", "domain.top.thermal='fixed'", "domain.bottom.temperature=-0.5",
        "domain.top.temperature=0.5", "domain.left.temperature=0.0", "domain.right.temperature=0.0", threads=1)
    assert result["status"] == "ok", result["status"]
    f = outcome.fields
    assert float(np.sqrt(f["u"] ** 2 + f["v"] ** 2).max()) <= 1e-3


def test_swapping_the_hot_and_cold_walls_mirrors_the_flow():
    """The cavity mirrored about x = 1/2: the same Nusselt number to 0.1 % and the same u_max."""
    a, _ = _cavity()
    b, _ = _cavity("domain.left.temperature=-0.5", "domain.right.temperature=0.5")
    assert a["status"] == b["status"] == "ok"
    ma, mb = a["metrics"], b["metrics"]
    assert abs(ma["nu_hot"] - mb["nu_hot"]) <= 1e-3 * ma["nu_hot"]
    assert abs(ma["u_max"] - mb["u_max"]) <= 1e-3 * ma["u_max"]


def test_the_field_is_centro_symmetric():
    """u(x, y) = -u(1 - x, 1 - y) within 1 % of max|u| (the cavity's point symmetry)."""
    _, outcome = _cavity()
    xs = np.linspace(0.1, 0.9, 9)
    X, Y = (g.ravel() for g in np.meshgrid(xs, xs))
    here = diagnostics.sample(outcome.sim, X, Y, ["u", "v"])
    there = diagnostics.sample(outcome.sim, 1 - X, 1 - Y, ["u", "v"])
    f = outcome.fields
    peak = float(np.sqrt(f["u"] ** 2 + f["v"] ** 2).max())
    for k in ("u", "v"):
        assert np.max(np.abs(here[k] + there[k])) <= 0.01 * peak, k


def test_a_monitor_trips_on_purpose_and_keeps_the_last_good_checkpoint(tmp_path):
    """A sound speed far too low (c0 = U_b) compresses the fluid past the 1 % density bound:
    the run stops with the monitor named, exit 1, and the checkpoint before the trip stays."""
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "verification", "run", str(SCENES / "cavity_boussinesq.toml"),
           "--set", "resolution=16", "--set", "numerics.c0_factor=1", "--set", "run.t_end=20",
           "--set", "run.checkpoint_every=0.05", "--out", str(out), "--threads", "1"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 1, done.stdout + done.stderr
    result = json.loads((out / "result.json").read_text())
    assert result["status"].startswith("monitor: density:") and "particle" in result["status"]
    from sph_core.output import read_checkpoint
    _, meta = read_checkpoint(out)
    assert 0 < meta["t"] <= result["t_end"]


def test_vertical_slot_matches_the_exact_cubic_within_one_percent():
    """Issue #8 must-show 5: v(x) = (x^3/6 - x^2/4 + x/12)/nu within 1 % of its peak at 40 across, every
    particle. Measured 0.46 % with the tensor Laplacian and the quadratic wall image (the scene's numerics);
    1.25 % before them (the scalar factor's anisotropy, 0.8 % across the slot, and the odd no-slip image, 5 %
    too fast on the first row), 0.71 % with the tensor alone."""
    result, _ = run_case("slot_boussinesq", threads=1)
    assert result["status"] == "ok"
    assert result["metrics"]["v_profile_rel_error"] <= 0.01


def test_conduction_limit_at_ra_10():
    """Issue #8 must-show 5: at Ra = 10 nu_hot within 0.5 % of pure conduction (1 in a unit square);
    measured 0.9988 at 20 per side (0.964 before the adiabatic walls became image walls)."""
    result, _ = run_case("cavity_boussinesq", "resolution=20", "fluid.Ra=10", "run.t_end=10", threads=1)
    assert abs(result["metrics"]["nu_hot"] - 1.0) <= 0.005
