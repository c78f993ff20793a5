"""Cell-list neighbour sums against brute force, periodic and walled, after motion."""
import numpy as np

from sph_core.kernel import w
from sph_core.simulation import Simulation

from .conftest import scene


def _brute_density(sim):
    f, h = sim.fluid, sim.params.h
    lx, ly = sim.layout.size
    px, py = sim.layout.periodic
    xs = np.concatenate([f.x] + ([sim.walls.x] if sim.walls is not None else []))
    ys = np.concatenate([f.y] + ([sim.walls.y] if sim.walls is not None else []))
    out = np.empty(f.n)
    for a in range(f.n):
        dx = f.x[a] - xs
        dy = f.y[a] - ys
        if px:
            dx -= lx * np.round(dx / lx)
        if py:
            dy -= ly * np.round(dy / ly)
        out[a] = f.m[a] * sum(w(r2, h) for r2 in dx * dx + dy * dy)
    return out


def test_periodic_density_matches_brute_force_after_a_shift():
    sim = Simulation(scene("taylor_green", "resolution=20"))
    rng = np.random.default_rng(1)
    sim.fluid.x += 0.013 + 0.2 * sim.params.dx * rng.standard_normal(sim.fluid.n)
    sim.fluid.y -= 0.031
    sim.wrap_periodic()
    sim.evaluate()
    assert np.allclose(sim.fluid.rho, _brute_density(sim), rtol=1e-13)


def test_walled_density_matches_brute_force():
    sim = Simulation(scene("hydrostatic", "resolution=16"))
    sim.fluid.x += 0.1 * sim.params.dx * np.sin(7 * sim.fluid.y)
    sim.evaluate()
    assert np.allclose(sim.fluid.rho, _brute_density(sim), rtol=1e-13)
