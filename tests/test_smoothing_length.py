"""The per-particle smoothing-length slot (issue #7, must-show 4).

Pairs use h_ab = (h_a + h_b)/2 and reach 2 h_ab = h_a + h_b
(:mod:`sph_core.assembly`). A uniform per-particle h must reproduce the scalar
h; a smoothly varying h must keep the operators that are exact for linear
fields exact, and the neighbour lists must be those of a brute-force search.

"Reproduce" means bit for bit under strict arithmetic (``SPHV_FASTMATH=0``,
where every sum runs in the source's order) and to round-off in the shipped
fast-math build, where the compiler may vectorise the two loops' sums
differently (:mod:`sph_core.fastmath`).
"""
from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from sph_core.integrator import kick_drift_kick
from sph_core.probe import mls_fit
from sph_core.simulation import Simulation
from sph_core.timestep import stable_dt

from .conftest import scene

TG = ("taylor_green", "resolution=24")


def _varying(sim):
    """h = 1.3 dx (1 + 0.5 x), then the lists rebuilt for it."""
    f = sim.fluid
    f.h[:] = 1.3 * sim.params.dx * (1.0 + 0.5 * f.x)
    sim._sort_fluid()
    return f


def test_uniform_per_particle_h_reproduces_the_scalar_h():
    runs = []
    for mode in ("uniform", "per_particle"):
        sim = Simulation(scene(*TG, f"numerics.smoothing_length={mode}"))
        for _ in range(10):
            kick_drift_kick(sim, stable_dt(sim))
        runs.append(sim.in_original_order())
    uniform, particle = runs
    strict = os.environ.get("SPHV_FASTMATH") == "0"
    for name in uniform:
        if strict:
            assert np.array_equal(uniform[name], particle[name]), name
        else:
            scale = max(float(np.max(np.abs(uniform[name]))), 1.0)
            assert np.max(np.abs(uniform[name] - particle[name])) <= 1e-12 * scale, name


@pytest.mark.skipif(not os.environ.get("SPHV_SLOW"), reason="compiles the passes again with strict arithmetic; "
                    "set SPHV_SLOW=1")
def test_uniform_per_particle_h_is_bit_identical_under_strict_arithmetic():
    env = {**os.environ, "SPHV_FASTMATH": "0", "NUMBA_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-m", "pytest", "-q", __file__, "-k", "reproduces_the_scalar"],
                         env=env, capture_output=True, text=True, timeout=900)
    assert out.returncode == 0 and "1 passed" in out.stdout, out.stdout[-2000:]


def test_neighbour_lists_match_a_brute_force_search_with_the_pair_support():
    sim = Simulation(scene(*TG, "numerics.smoothing_length=per_particle"))
    f = _varying(sim)
    lx, ly = sim.layout.size
    rng = np.random.default_rng(3)
    for a in rng.choice(f.n, 40, replace=False):
        rx = (f.x[a] - f.x + 0.5 * lx) % lx - 0.5 * lx
        ry = (f.y[a] - f.y + 0.5 * ly) % ly - 0.5 * ly
        reach = f.h[a] + f.h
        expected = set(np.flatnonzero(rx * rx + ry * ry < reach * reach)) - {a}
        listed = set(sim.fluid_nbrs.nbr[a, :sim.fluid_nbrs.cnt[a]])
        assert listed == expected, a


def test_corrected_gradient_of_a_linear_field_is_exact_with_varying_h():
    sim = Simulation(scene(*TG, "numerics.smoothing_length=per_particle"))
    f = _varying(sim)
    f.u[:] = 0.0
    f.v[:] = 0.0
    f.p[:] = 2.0 + 3.0 * f.x - 5.0 * f.y
    sim.rates()
    reach = 2.0 * f.h.max()
    inside = (f.x > reach) & (f.x < 1 - reach) & (f.y > reach) & (f.y < 1 - reach)
    assert inside.sum() > 100
    assert np.allclose(f.ax[inside] * f.rho[inside], -3.0, rtol=0, atol=1e-10)
    assert np.allclose(f.ay[inside] * f.rho[inside], 5.0, rtol=0, atol=1e-10)


def test_mls_probe_of_a_linear_field_is_exact_with_varying_h():
    sim = Simulation(scene(*TG, "numerics.smoothing_length=per_particle"))
    f = _varying(sim)
    from sph_core.neighbours import NeighbourLists, sort_by_cell
    rng = np.random.default_rng(5)
    px, py = rng.uniform(0.2, 0.8, 50), rng.uniform(0.2, 0.8, 50)
    order, start = sort_by_cell(px, py, sim.grid)
    px, py = px[order], py[order]
    lists = NeighbourLists(px.size, 64)
    lists.build(sim.grid, 2.0 * f.h.max(), (px, py, start, None), (f.x, f.y, sim.start, f.h), False)
    fields = np.stack([1.0 + 2.0 * f.x - 0.5 * f.y, -3.0 * f.x])
    out = np.empty((2, px.size))
    mls_fit(px, py, lists.nbr, lists.cnt, f.x, f.y, f.h, fields, np.zeros((2, px.size)),
            (sim.grid_params, sim.ipx, sim.ipy, sim.params.h), out)
    assert np.allclose(out[0], 1.0 + 2.0 * px - 0.5 * py, rtol=0, atol=1e-12)
    assert np.allclose(out[1], -3.0 * px, rtol=0, atol=1e-12)
