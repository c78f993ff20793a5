"""``initial.jitter``: a disordered start from rest (issue #11's jittered hard case)."""
from __future__ import annotations

import numpy as np

from sph_core.simulation import Simulation

from .conftest import scene


def _start(*overrides):
    sim = Simulation(scene("cavity_boussinesq", "resolution=16", *overrides))
    return sim.in_original_order()


def test_the_jitter_moves_each_particle_within_its_bound_and_keeps_the_lattice_masses():
    """Each coordinate moves by at most 0.2 dx and every particle stays inside the walls; the masses
    are the lattice start's (set before the displacement); the same seed gives the same start, another
    seed another one; and the summation density is no longer uniform (a disordered start)."""
    dx = 1.0 / 16
    lattice, jittered = _start(), _start("initial.jitter=0.2")
    dxs, dys = jittered["x"] - lattice["x"], jittered["y"] - lattice["y"]
    assert np.abs(dxs).max() <= 0.2 * dx * (1 + 1e-12) and np.abs(dys).max() <= 0.2 * dx * (1 + 1e-12)
    assert np.abs(dxs).max() > 0.15 * dx                     # 256 uniform draws reach near the bound
    assert ((jittered["x"] > 0) & (jittered["x"] < 1) & (jittered["y"] > 0) & (jittered["y"] < 1)).all()
    np.testing.assert_array_equal(jittered["m"], lattice["m"])
    again, other = _start("initial.jitter=0.2"), _start("initial.jitter=0.2", "initial.seed=1")
    np.testing.assert_array_equal(again["x"], jittered["x"])
    assert not np.array_equal(other["x"], jittered["x"])
    inner = (np.abs(lattice["x"] - 0.5) < 0.3) & (np.abs(lattice["y"] - 0.5) < 0.3)
    assert np.ptp(lattice["rho"][inner]) < 1e-12 < 1e-3 < np.ptp(jittered["rho"][inner])
