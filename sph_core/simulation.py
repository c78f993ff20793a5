"""A simulation assembled from a scene: the arrays its effects need and one force evaluation.

:class:`Simulation` holds the state and the neighbour grid; :meth:`evaluate`
runs the compiled passes of :mod:`.passes` with ``None`` for every field of an
effect the scene does not list, so Numba compiles (and caches) a pass
specialised to exactly the scene's effects.
"""
from __future__ import annotations

import math

import numpy as np

from sphv_common.errors import SceneError
from sphv_common.schema import SIDES

from . import passes
from .effects.body_force import uniform_body_force
from .geometry import build_layout
from .initial import initial_pressure, initial_temperature, initial_velocity, masses_for_density
from .kernel import SUPPORT, w
from .neighbours import CellGrid, NeighbourLists, inverse_periods, sort_by_cell, wrap_into_box
from .parameters import derive
from .shifting import apply_shift
from .state import Fluid, Walls


class Simulation:
    """State, parameters and one force evaluation of a scene."""

    def __init__(self, scene: dict):
        self.scene = scene
        self.params = P = derive(scene)
        eff = set(scene["effects"])
        self.moving = "pressure" in eff
        self.thermal = "conduction" in eff
        self.summation = scene["numerics"]["density"] == "summation"
        # a flag the rates pass is compiled on: None prunes the corrected-gradient branch
        self.kgc = 1.0 if scene["numerics"]["pressure_gradient"] == "corrected" and self.moving else None
        self.t = 0.0
        self.step_count = 0

        lay = build_layout(scene, P.h)
        self.layout = lay
        try:
            self.grid = CellGrid.covering(lay.lo, lay.hi, SUPPORT * P.h, lay.periodic)
        except ValueError as err:
            raise SceneError("resolution", str(err)) from None
        self.inv_periods = inverse_periods(self.grid)
        n = lay.x.size
        fluid = Fluid(x=lay.x, y=lay.y, m=np.ones(n), rho=np.full(n, P.rho0), pid=np.arange(n))
        if self.moving:
            fluid.u, fluid.v = initial_velocity(scene, fluid.x, fluid.y)
            fluid.p = np.zeros(n)
            fluid.ax, fluid.ay = np.zeros(n), np.zeros(n)
            if "body_force" in eff:
                fluid.bx, fluid.by = uniform_body_force(n, P.g)
            if not self.summation:
                fluid.drho = np.zeros(n)
            if scene["numerics"]["shifting"] == "fickian":
                fluid.gc, fluid.gu, fluid.gv = np.zeros((n, 2)), np.zeros((n, 2)), np.zeros((n, 2))
                if not self.summation:
                    fluid.grho = np.zeros((n, 2))
        if self.thermal:
            fluid.T = initial_temperature(scene, n)
            fluid.k = np.full(n, P.k)
            fluid.dT = np.zeros(n)
            if fluid.gc is not None:
                fluid.gT = np.zeros((n, 2))
        self.inv_w_dx = 1.0 / w(P.dx * P.dx, P.h)
        if scene["numerics"]["laplacian"] == "renormalised":
            if P.eta is not None:
                fluid.lam_v = np.ones(n)
            if self.thermal:
                fluid.lam_c = np.ones(n)
        self.fluid = fluid
        self.walls = self._build_walls(lay, eff) if lay.wall_x.size else None
        # room for twice the neighbours of a square lattice (rows grow if ever short)
        capacity = int(2.0 * math.pi * (SUPPORT * P.h / P.dx) ** 2) + 8
        self.fluid_nbrs = NeighbourLists(n, capacity)
        self.wall_nbrs = NeighbourLists(n, capacity) if self.walls is not None else None
        self._sort_walls()
        self._sort_fluid()
        self._initial_density(scene)
        self.evaluate()

    # -- set-up -----------------------------------------------------------
    def _build_walls(self, lay, eff) -> Walls:
        P, dom = self.params, self.scene["domain"]
        nw = lay.wall_x.size
        side = lay.wall_side
        walls = Walls(x=lay.wall_x, y=lay.wall_y, m=np.full(nw, P.rho0 * P.dx * P.dx),
                      rho=np.full(nw, P.rho0), side=side, vol=np.full(nw, P.dx * P.dx))
        walls.mx, walls.my = lay.mirror_x, lay.mirror_y
        per_side = lambda key, fill=0.0: np.array(
            [dom[s][key] if dom[s][key] is not None else fill for s in SIDES])[side]
        if self.moving:
            walls.p = np.full(nw, P.p_b)
            walls.u_wall = np.array([dom[s]["velocity"][0] for s in SIDES])[side]
            walls.v_wall = np.array([dom[s]["velocity"][1] for s in SIDES])[side]
            walls.u, walls.v = walls.u_wall.copy(), walls.v_wall.copy()
        if self.thermal:
            for s in SIDES:
                if dom[s]["kind"] == "wall" and dom[s]["thermal"] == "none":
                    raise SceneError(f"domain.{s}.thermal", "a scene with conduction needs 'fixed' or 'adiabatic' walls")
            fixed = np.array([dom[s]["thermal"] == "fixed" for s in SIDES])[side]
            walls.k = np.where(fixed, P.k, 0.0)
            walls.T = per_side("temperature")
            if "fixed_temperature_walls" in eff:
                walls.T_wall = walls.T.copy()
        return walls

    def _sort_walls(self):
        if self.walls is None:
            self.wall_start = None
            return
        order, self.wall_start = sort_by_cell(self.walls.x, self.walls.y, self.grid)
        self.walls.permute(order)

    def _sort_fluid(self, derived: bool = True):
        """Reorder the fluid by cell and rebuild the neighbour lists; ``derived=False``
        skips the fields the next evaluation recomputes."""
        f, radius = self.fluid, SUPPORT * self.params.h
        order, self.start = sort_by_cell(f.x, f.y, self.grid, f.pid)
        f.permute(order, derived)
        self.fluid_nbrs.build(self.grid, radius, f.x, f.y, self.start, f.x, f.y, self.start, True)
        if self.walls is not None:
            self.wall_nbrs.build(self.grid, radius, f.x, f.y, self.start, self.walls.x, self.walls.y,
                                self.wall_start, False)

    def _initial_density(self, scene):
        """Masses from the target initial density (see :func:`.initial.masses_for_density`)."""
        f, P = self.fluid, self.params
        kernel_sum = np.empty(f.n)
        passes.density_summation(self.grid.params, *self.inv_periods, P.h, f.x, f.y, np.ones(f.n),
                                 *self._neighbours(), kernel_sum, f.lam_v, f.lam_c)
        p0 = initial_pressure(scene, f.x, f.y, P.c0, P.g) if self.moving else np.zeros(f.n)
        rho_target = P.rho0 + p0 / (P.c0 * P.c0)
        f.m = masses_for_density(rho_target, kernel_sum)
        f.rho = rho_target.copy()
        f.vol = f.m / f.rho

    def _neighbours(self):
        """(fluid list, its counts, wall x, wall y, wall list, its counts) for the density pass."""
        fl, w = self.fluid_nbrs, self.walls
        walls = (None,) * 4 if w is None else (w.x, w.y, self.wall_nbrs.nbr, self.wall_nbrs.cnt)
        return (fl.nbr, fl.cnt, *walls)

    # -- one force evaluation ------------------------------------------------
    def evaluate(self, dt: float = 0.0) -> None:
        """Neighbours, density, pressure, wall condition and rates at the current positions.

        With continuity density, ``dt`` > 0 first advances rho over the step just
        drifted, rho += dt drho/dt, drho/dt taken at the new positions with the
        half-step velocities (see :mod:`.integrator`).
        """
        f, w, P, grid = self.fluid, self.walls, self.params, self.grid.params
        if self.moving:
            self._sort_fluid(derived=False)
            continuity_step = f.drho is not None and dt > 0.0
            if self.summation or ((f.lam_v is not None or f.lam_c is not None) and not continuity_step):
                passes.density_summation(grid, *self.inv_periods, P.h, f.x, f.y, f.m, *self._neighbours(),
                                         f.rho if self.summation else None, f.lam_v, f.lam_c)
            passes.equation_of_state(f.rho, f.m, P.rho0, P.c0, P.p_b, f.p, f.vol)
            if continuity_step:
                self._advance_continuity_density(dt)
        if w is not None:
            passes.update_dummies(grid, P.h, P.rho0, P.c0, P.p_b,
                                  f.x, f.y, f.rho, f.p, f.u, f.v, f.T, f.bx, f.by, self.start,
                                  w.x, w.y, w.m, w.mx, w.my, w.u_wall, w.v_wall, w.T_wall,
                                  w.p, w.rho, w.vol, w.u, w.v, w.T)
        self.rates()

    def _advance_continuity_density(self, dt: float) -> None:
        """rho += dt drho/dt (continuity, with the Laplacian factors of these positions), then p and V."""
        f, w, P = self.fluid, self.walls, self.params
        wargs = (None,) * 8 if w is None else (w.x, w.y, w.vol, w.rho, w.u, w.v,
                                               self.wall_nbrs.nbr, self.wall_nbrs.cnt)
        passes.density_rate(self.grid.params, *self.inv_periods, P.h, P.delta_hc0, f.x, f.y, f.vol, f.rho,
                            f.u, f.v, self.fluid_nbrs.nbr, self.fluid_nbrs.cnt, *wargs, f.drho, self.kgc,
                            f.lam_v, f.lam_c)
        f.rho += dt * f.drho
        passes.equation_of_state(f.rho, f.m, P.rho0, P.c0, P.p_b, f.p, f.vol)

    def rates(self) -> None:
        """The rates pass alone, from the current density, pressure and wall values."""
        f, w, P, grid = self.fluid, self.walls, self.params, self.grid.params
        if w is not None:
            wargs = (w.x, w.y, w.vol, w.rho, w.p, w.u, w.v, w.T, w.k, self.wall_nbrs.nbr, self.wall_nbrs.cnt)
        else:
            wargs = (None,) * 11
        passes.fluid_rates(grid, *self.inv_periods, P.h, P.eta,
                           f.x, f.y, f.m, f.vol, f.rho, f.p, f.u, f.v, f.T, f.k, f.bx, f.by,
                           self.fluid_nbrs.nbr, self.fluid_nbrs.cnt,
                           *wargs, f.ax, f.ay, f.dT,
                           self.inv_w_dx, f.gc, f.gu, f.gv, f.gT, f.grho, f.lam_v, f.lam_c, self.kgc)

    def shift(self, dt: float) -> None:
        """Particle shifting after a step (:mod:`.shifting`), when the scene asks for it."""
        f, P = self.fluid, self.params
        if f.gc is None:
            return
        apply_shift(4.0 * P.h * self.scene["fluid"]["U_ref"] * dt, P.h,
                    f.x, f.y, f.u, f.v, f.T, f.rho if f.grho is not None else None,
                    f.gc, f.gu, f.gv, f.gT, f.grho)
        self.wrap_periodic()

    def wrap_periodic(self) -> None:
        """Map positions on periodic axes back into the box."""
        lx, ly = self.layout.size
        px, py = self.layout.periodic
        if px or py:
            wrap_into_box(self.fluid.x, self.fluid.y, lx if px else 0.0, ly if py else 0.0)

    def in_original_order(self) -> dict[str, np.ndarray]:
        """Every existing fluid field, reordered by particle id."""
        order = np.argsort(self.fluid.pid, kind="stable")
        return {k: v[order] for k, v in self.fluid.arrays().items()}
