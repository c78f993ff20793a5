"""A run restored from its checkpoint arrays continues bit for bit (issue #7, fix 2).

The checkpoint holds every field the next step reads: the fluid's state and
rates and the walls' dummy values (pressure, density, volume, ghost velocity
and temperature). Before, the walls were rebuilt from t = 0, and a continuity
scene with walls read their density and velocity from the start on its first
step after a resume. Every density formulation, with and without walls.
"""
from __future__ import annotations

import numpy as np
import pytest

from sph_core.integrator import kick_drift_kick
from sph_core.simulation import Simulation
from sph_core.timestep import stable_dt

from .conftest import scene

CASES = {
    "summation, periodic": ("taylor_green", "resolution=20", "numerics.density=summation",
                            "numerics.pressure_gradient=conservative"),
    "continuity, corrected, periodic": ("taylor_green", "resolution=20"),
    "summation, walls": ("poiseuille", "resolution=40"),
    "continuity, walls": ("poiseuille", "resolution=40", "numerics.density=continuity"),
    "continuity, corrected, walls": ("poiseuille", "resolution=40", "numerics.density=continuity",
                                     "numerics.pressure_gradient=corrected", "numerics.shifting=fickian"),
    "conduction only": ("conduction", "resolution=16"),
}


def _steps(sim: Simulation, n: int) -> None:
    for _ in range(n):
        kick_drift_kick(sim, stable_dt(sim))


@pytest.mark.parametrize("case", sorted(CASES))
def test_restored_run_continues_bit_for_bit(case):
    sc = scene(*CASES[case])
    whole = Simulation(sc)
    _steps(whole, 12)
    first = Simulation(sc)
    _steps(first, 5)
    saved = {k: v.copy() for k, v in first.checkpoint_arrays().items()}
    assert any(k.startswith("walls.") for k in saved) == (first.walls is not None)
    resumed = Simulation(sc)
    resumed.restore(saved, first.t, first.step_count)
    _steps(resumed, 7)
    assert resumed.t == whole.t
    a, b = whole.in_original_order(), resumed.in_original_order()
    for name in a:
        assert np.array_equal(a[name], b[name]), name
