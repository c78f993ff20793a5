"""The wall condition's ghost values (issue #7, fixes 1 and 3) and the wall pressure against hydrostatics.

Each dummy takes the linear moving-least-squares fit of the fluid at its mirror
point x_m and mirrors it by the rule of its wall (:func:`sph_core.effects.walls.ghost_rules`).
Where the rule is right, a linear field is continued exactly into the wall
layers, and an operator that is exact for linear fields (the kernel-gradient-
corrected gradient) stays exact next to the wall.
"""
from __future__ import annotations

import numpy as np

from sph_core.kernel import w_and_dw_over_r
from sph_core.simulation import Simulation
from sphv_common.schema import SIDES

from .conftest import scene


def _corrected_gradient(xa, ya, xs, ys, vs, fs, fa, h):
    """M^-1 sum_b V_b (f_b - f_a) grad W_ab over the given sources, by brute force."""
    rx, ry = xa - xs, ya - ys
    dwr = np.array([w_and_dw_over_r(r2, h)[1] for r2 in rx * rx + ry * ry])
    gx, gy = vs * rx * dwr, vs * ry * dwr
    g = np.array([np.sum((fs - fa) * gx), np.sum((fs - fa) * gy)])
    m = -np.array([[np.sum(vs * rx * rx * dwr), np.sum(vs * rx * ry * dwr)],
                   [np.sum(vs * rx * ry * dwr), np.sum(vs * ry * ry * dwr)]])
    return np.linalg.solve(m, g)


def _thermal_box():
    """Conduction in a closed square: left and right held at theta = 0, top and bottom adiabatic."""
    return Simulation(scene("conduction", "resolution=20",
                            "effects=['conduction', 'fixed_temperature_walls', 'adiabatic_walls']",
                            "domain.bottom.thermal='adiabatic'", "domain.top.thermal='adiabatic'"))


def test_adiabatic_dummies_continue_a_field_that_varies_along_the_wall():
    """T = 0.3 + 0.7 x, linear along the adiabatic top and bottom: each adiabatic dummy takes
    T(x_m) = T(x_d) (fix 1; it used to take -T(x_m)), and the corrected temperature gradient
    of the fluid rows next to those walls is exact."""
    sim = _thermal_box()
    f, w, h = sim.fluid, sim.walls, sim.params.h
    f.T[:] = 0.3 + 0.7 * f.x
    sim.wall_condition()
    side = np.array(SIDES)[w.side]
    inner = (w.x > 0) & (w.x < 1)
    adiabatic = np.isin(side, ("bottom", "top")) & inner
    assert adiabatic.sum() > 0
    assert np.max(np.abs(w.T[adiabatic] - (0.3 + 0.7 * w.x[adiabatic]))) < 1e-12
    fixed = np.isin(side, ("left", "right")) & (w.y > 0) & (w.y < 1)
    assert np.max(np.abs(w.T[fixed] - (0.0 - (0.3 + 0.7 * w.mx[fixed])))) < 1e-12   # 2 T_wall - T(x_m)
    xs, ys = np.concatenate([f.x, w.x]), np.concatenate([f.y, w.y])
    vs, ts = np.concatenate([f.vol, w.vol]), np.concatenate([f.T, w.T])
    for a in np.flatnonzero((f.y < 2 * h) & (f.x > 0.3) & (f.x < 0.7)):
        g = _corrected_gradient(f.x[a], f.y[a], xs, ys, vs, ts, f.T[a], h)
        assert np.allclose(g, (0.7, 0.0), rtol=0, atol=1e-10), (a, g)


def test_adiabatic_dummies_continue_a_vertical_stratification():
    """The stably stratified cavity's start: T = y - 1/2 with adiabatic side walls (rotated case)."""
    sim = Simulation(scene("conduction", "resolution=20",
                           "effects=['conduction', 'fixed_temperature_walls', 'adiabatic_walls']",
                           "domain.left.thermal='adiabatic'", "domain.right.thermal='adiabatic'",
                           "domain.bottom.temperature=-0.5", "domain.top.temperature=0.5"))
    f, w = sim.fluid, sim.walls
    f.T[:] = f.y - 0.5
    sim.wall_condition()
    side = np.array(SIDES)[w.side]
    sides = np.isin(side, ("left", "right")) & (w.y > 0) & (w.y < 1)
    assert np.max(np.abs(w.T[sides] - (w.y[sides] - 0.5))) < 1e-12
    ends = np.isin(side, ("bottom", "top")) & (w.x > 0) & (w.x < 1)
    # a fixed wall held at the field's own wall value continues the linear field too: 2 T_w - T(x_m) = T(x_d)
    assert np.max(np.abs(w.T[ends] - (w.y[ends] - 0.5))) < 1e-12


def test_divergence_near_a_wall_sees_the_mirrored_velocity():
    """Fix 3: the continuity equation's div u takes each dummy's ghost velocity with the wall-normal
    component mirrored antisymmetrically and the tangential one symmetrically (the viscous term keeps
    the no-slip ghost). With u = b sin(k x) along the wall and v = -a y into it, div u = b k cos(k x) - a;
    next to the wall the corrected divergence must be as good as in the interior."""
    sim = Simulation(scene("poiseuille", "resolution=40", "numerics.density=continuity",
                           "numerics.pressure_gradient=corrected", "effects=['pressure', 'viscosity', 'no_slip_walls']"))
    f, h = sim.fluid, sim.params.h
    k, amp_u, amp_v = 2 * np.pi / 0.25, 0.3, 0.2
    f.u[:] = amp_u * np.sin(k * f.x)
    f.v[:] = -amp_v * f.y
    f.rho[:] = sim.params.rho0
    f.vol[:] = f.m / f.rho
    sim.wall_condition()
    sim._call("density_rate")
    div = -f.drho / f.rho
    exact = amp_u * k * np.cos(k * f.x) - amp_v
    scale = amp_u * k
    near = f.y < 2 * h
    interior = (f.y > 0.3) & (f.y < 0.7)
    err_near = np.max(np.abs(div[near] - exact[near])) / scale
    err_interior = np.max(np.abs(div[interior] - exact[interior])) / scale
    assert err_near <= 2.0 * err_interior + 1e-3, (err_near, err_interior)
    w = sim.walls
    bottom = (np.array(SIDES)[w.side] == "bottom")
    # one fit at the mirror point, two rules: tangential symmetric for div u, no-slip for viscosity
    assert np.array_equal(w.ud[bottom], -w.u[bottom]) and np.abs(w.u[bottom]).max() > 0.1
    assert np.array_equal(w.vd[bottom], w.v[bottom])                  # normal: antisymmetric in both


def test_wall_pressure_follows_the_hydrostatic_profile():
    """The dummies of a resting box under gravity carry p(y) = rho0 g (H - y) (compressible form of
    the initial state), extrapolated through the body-force term of Adami et al. (2012)."""
    sim = Simulation(scene("hydrostatic", "resolution=20"))
    w, P = sim.walls, sim.params
    side = np.array(SIDES)[w.side]
    g = abs(P.g[1])
    reached = sim.dummy_nbrs.cnt > 0   # dummies within a kernel support of the fluid (the outer layer is not)
    sides = np.isin(side, ("left", "right")) & (w.y > 0.1) & (w.y < 0.9) & reached
    exact = P.rho0 * P.c0 ** 2 * np.expm1(g * (1.0 - w.y[sides]) / P.c0 ** 2)
    scale = P.rho0 * g * 1.0
    assert np.max(np.abs(w.p[sides] - exact)) / scale < 2e-3
    bottom = (side == "bottom") & (w.x > 0.1) & (w.x < 0.9) & reached
    exact_b = P.rho0 * P.c0 ** 2 * np.expm1(g * (1.0 - w.y[bottom]) / P.c0 ** 2)
    assert np.max(np.abs(w.p[bottom] - exact_b)) / scale < 2e-3


def test_the_initial_lattice_with_its_wall_layers_is_a_fixed_point_of_the_shift():
    """The shift follows the particle concentration, each neighbour (fluid or dummy) counted with the
    lattice volume: on the initial lattice the concentration gradient vanishes next to the walls too.
    Weighting the dummies with their own volume dx^2 (the fluid's is 0.99 dx^2) gave V0 sum grad W
    = -0.41 on the first row of the slot at 80 across, and pushed it off the wall from the start."""
    sim = Simulation(scene("cavity_boussinesq", "resolution=24"))
    gc = np.hypot(sim.fluid.gc[:, 0], sim.fluid.gc[:, 1])
    # an isolated row beside a wall reads |V0 sum grad W| ~ 1/h; round-off is 1e-16 of that
    h = sim.params.h
    assert gc.max() <= 1e-10 / h, f"largest |grad C| {gc.max():.2e} on the initial lattice"


def test_the_quadratic_image_continues_a_curved_no_slip_profile_exactly():
    """``numerics.wall_image = "quadratic"``: v = x + 3 x^2 vanishes on the left wall and curves away
    from it. The odd image -v(x_m) misses the even part 3 x^2 (and takes v(x_m) from a linear fit,
    off by O(h^2 v'')); the quadratic image 2 v_w - v(x_m) + s^2 d2v/dn2 continues it exactly into
    every dummy behind that wall alone."""
    def ghosts(image):
        sim = Simulation(scene("cavity_boussinesq", "resolution=20", f"numerics.wall_image='{image}'"))
        f, w = sim.fluid, sim.walls
        f.u[:] = 0.0
        f.v[:] = f.x + 3.0 * f.x ** 2
        sim.wall_condition()
        left = (np.array(SIDES)[w.side] == "left") & (w.y > 0) & (w.y < 1)
        assert left.sum() > 0
        return np.max(np.abs(w.v[left] - (w.x[left] + 3.0 * w.x[left] ** 2)))
    assert ghosts("quadratic") < 1e-10
    assert ghosts("linear") > 1e-3


def test_the_quadratic_image_keeps_the_temperature_rules():
    """With the quadratic image a fixed wall's dummy still takes 2 T_w - T(x_m) and an adiabatic one
    T(x_m), now with T(x_m) exact for quadratic fields: T = 0.3 + 0.7 x + 0.4 x^2 - 0.2 x y."""
    sim = Simulation(scene("conduction", "resolution=20",
                           "effects=['conduction', 'fixed_temperature_walls', 'adiabatic_walls']",
                           "domain.bottom.thermal='adiabatic'", "domain.top.thermal='adiabatic'",
                           "numerics.wall_image='quadratic'"))
    f, w = sim.fluid, sim.walls

    def field(x, y):
        return 0.3 + 0.7 * x + 0.4 * x * x - 0.2 * x * y
    f.T[:] = field(f.x, f.y)
    sim.wall_condition()
    side = np.array(SIDES)[w.side]
    adiabatic = np.isin(side, ("bottom", "top")) & (w.x > 0) & (w.x < 1)
    fixed = np.isin(side, ("left", "right")) & (w.y > 0) & (w.y < 1)
    assert np.max(np.abs(w.T[adiabatic] - field(w.mx[adiabatic], w.my[adiabatic]))) < 1e-10
    assert np.max(np.abs(w.T[fixed] + field(w.mx[fixed], w.my[fixed]))) < 1e-10       # held at 0
