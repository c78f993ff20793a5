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
    sim = Simulation(scene("taylor_green", "resolution=20", "numerics.density=summation"))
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


def _brute_pairs(xa, ya, xs, ys, radius, periods, self_set):
    """Sets of source indices within ``radius`` of every point, by minimum image."""
    out = []
    for a in range(xa.size):
        dx = xa[a] - xs
        dy = ya[a] - ys
        if periods[0]:
            dx -= periods[0] * np.round(dx / periods[0])
        if periods[1]:
            dy -= periods[1] * np.round(dy / periods[1])
        near = set(np.flatnonzero(dx * dx + dy * dy < radius * radius).tolist())
        if self_set:
            near.discard(a)
        out.append(near)
    return out


def test_neighbour_lists_match_brute_force_and_grow_when_short():
    """Fluid-fluid (periodic in x) and fluid-wall lists hold exactly the pairs closer than 2h,
    also when the rows start one entry long and must grow."""
    from sph_core.neighbours import NeighbourLists
    from sph_core.kernel import SUPPORT

    sim = Simulation(scene("poiseuille", "resolution=32", "domain.size=[0.5, 0.5]"))
    rng = np.random.default_rng(3)
    f = sim.fluid
    f.x += 0.3 * sim.params.dx * rng.standard_normal(f.n)
    sim.wrap_periodic()
    sim._sort_fluid()
    radius = SUPPORT * sim.params.h
    periods = (sim.grid.period_x, sim.grid.period_y)
    assert periods[0] > 0 and periods[1] == 0
    for nl, (sx, sy, sstart, self_set) in [
            (sim.fluid_nbrs, (f.x, f.y, sim.start, True)),
            (sim.wall_nbrs, (sim.walls.x, sim.walls.y, sim.wall_start, False)),
            (NeighbourLists(f.n, 1), (f.x, f.y, sim.start, True))]:
        if nl.nbr.shape[1] == 1:
            nl.build(sim.grid, radius, (f.x, f.y, sim.start, None), (sx, sy, sstart, None), self_set)
            assert nl.nbr.shape[1] >= nl.cnt.max() > 1
        want = _brute_pairs(f.x, f.y, sx, sy, radius, periods, self_set)
        got = [set(nl.nbr[a, :nl.cnt[a]].tolist()) for a in range(f.n)]
        assert all(len(nl.nbr[a, :nl.cnt[a]]) == len(got[a]) for a in range(f.n))   # no duplicates
        assert got == want
