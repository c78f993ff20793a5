"""A simulation assembled from a scene: the arrays its effects need and the evaluation pipeline.

:class:`Simulation` allocates exactly the fields of the scene's effects (a
field of an absent effect stays ``None``), compiles the passes the registry
(:mod:`.registry`) assembles for them (:mod:`.assembly`), and runs one force
evaluation as an explicit pipeline of stages (:data:`STAGES`):

0. ``rest state`` (effect ``buoyancy_nonboussinesq`` only): the thermodynamic
   pressure, each particle's rest density and smoothing length from its
   temperature, and with ``variable_properties`` its eta and k
   (:mod:`.effects.variable_density`, :mod:`.effects.properties`);
1. ``neighbours``: sort the fluid by cell, rebuild the neighbour lists
   (fluid-fluid, fluid-wall, dummy-fluid, mirror-point-fluid);
2. ``density``: summation density (or, at t = 0 of a continuity scene, the
   Laplacian factors alone) in the kernel-sum pass, and there too the velocity
   gradient of the compressible stress (:mod:`.effects.compressible_stress`);
3. ``equation of state``: p and V = m / rho; with continuity density the
   density-rate pass first advances rho over the step (:mod:`.integrator`);
   ``body acceleration``: buoyancy sets each particle's (bx, by) from its T
   (:mod:`.effects.buoyancy`);
4. ``walls``: dummy pressure (a pass over the dummies) and the ghost values,
   each the moving-least-squares fit of :mod:`.probe` at the dummy's mirror
   point, mirrored by the rule of its wall (:mod:`.effects.walls`);
   ``velocity gradient`` (the compressible stress): a pass of its own with
   continuity density (with summation density the density pass gathers it),
   then each dummy's stress from the fluid's gradient at its mirror point;
5. ``rates``: forces, heat and the shifting gradients in one pass;
6. ``diagnostics``: outside the hot loop (:mod:`.diagnostics`), every N steps.
"""
from __future__ import annotations

import math
from operator import attrgetter
from types import SimpleNamespace

import numpy as np

from sphv_common.errors import SceneError
from sphv_common.schema import SIDES

from .assembly import compile_pass
from .effects import buoyancy, compressible_stress
from .effects.body_force import uniform_body_force
from .effects.pressure import equation_of_state, equation_of_state_rest
from .effects.properties import Properties
from .effects.variable_density import RestState, pressure_work
from .effects.walls import ghost_rules, image_geometry, thermal_condition
from .geometry import build_layout
from .initial import buoyant_pressure, initial_pressure, initial_temperature, initial_velocity, masses_for_density
from .kernel import SUPPORT, lattice_volume, w
from .neighbours import CellGrid, NeighbourLists, inverse_periods, sort_by_cell, wrap_into_box
from .parameters import derive
from .probe import mls_fit, mls_quadratic
from .registry import Config, initial_spec, laplacian_spec, pass_specs
from .shifting import apply_shift
from .state import Fluid, Walls

STAGES = ("rest state", "neighbours", "density", "equation of state", "body acceleration", "walls",
          "velocity gradient", "rates", "diagnostics")


def _path(arg: str) -> str:
    """The attribute path of :class:`Simulation` that a generated pass's argument binds to."""
    fixed = {"grid": "grid_params", "ipx": "ipx", "ipy": "ipy", "h": "params.h"}
    if arg in fixed:
        return fixed[arg]
    role, name = arg.split("_", 1)
    owner = {"prm": "prm", "f": "fluid", "w": "walls", "fl": "fluid_nbrs", "wl": "wall_nbrs",
             "dl": "dummy_nbrs"}[role]
    return f"{owner}.{name}"


class Simulation:
    """State, parameters and one force evaluation of a scene."""

    def __init__(self, scene: dict):
        self.scene = scene
        self.params = P = derive(scene)
        eff = set(scene["effects"])
        self.t = 0.0
        self.step_count = 0
        self.history: dict[str, list[float]] = {}
        self.samples: dict[str, list] = {}   # time-averaging samples of the case's probes (runner)
        lay = build_layout(scene, P.h)
        self.layout = lay
        self.cfg = cfg = Config.of(scene, lay.wall_x.size > 0)
        self.moving, self.thermal, self.summation = cfg.moving, cfg.thermal, cfg.summation
        try:
            self.grid = CellGrid.covering(lay.lo, lay.hi, SUPPORT * P.h, lay.periodic)
        except ValueError as err:
            raise SceneError("resolution", str(err)) from None
        self.grid_params = self.grid.params
        self.ipx, self.ipy = inverse_periods(self.grid)
        self.fluid = self._build_fluid(lay, eff)
        self.walls = self._build_walls(lay, eff) if cfg.walls else None
        self.prm = SimpleNamespace(eta=P.eta, delta_hc0=P.delta_hc0, inv_w_dx=1.0 / w(P.dx * P.dx, P.h),
                                   p_b=P.p_b, rho0=P.rho0, c0=P.c0, v_lat=P.dx * P.dx, dx2=P.dx * P.dx)
        # room for twice the neighbours of a square lattice (rows grow if ever short)
        n, capacity = self.fluid.n, int(2.0 * math.pi * (SUPPORT * P.h / P.dx) ** 2) + 8
        self.fluid_nbrs = NeighbourLists(n, capacity)
        self.wall_nbrs = self.dummy_nbrs = self.mirror_nbrs = None
        if self.walls is not None:
            nw = self.walls.n
            self.wall_nbrs = NeighbourLists(n, capacity)
            self.dummy_nbrs = NeighbourLists(nw, capacity)
            self.mirror_nbrs = NeighbourLists(nw, capacity)
        self.specs = pass_specs(cfg)
        if not self.moving:
            self.specs.pop("density", None)
        lap = laplacian_spec(cfg) if not cfg.summation and cfg.moving else None
        if lap is not None:
            self.specs["laplacian_factors"] = lap
        self.specs["initial"] = initial_spec(cfg)
        self.passes = {}
        for name, spec in self.specs.items():
            fn, args, source = compile_pass(spec)
            self.passes[name] = (fn, args, attrgetter(*map(_path, args)), source)
        self._sort_walls()
        self._sort_fluid()
        self._check_bindings()
        self._initial_density(scene)
        if scene["initial"]["jitter"] > 0.0:
            self._jitter(scene["initial"]["jitter"], scene["initial"]["seed"])
        self.p_th_ratio = None
        self.measure_heat = False          # the runner sets it for a step that ends at a diagnostics time
        self.heat_at_evaluation = None     # (heat per side, heat per dummy) of the last evaluation, if measured
        self.rest_state = RestState(self) if cfg.variable_density else None
        self.properties = Properties(self) if cfg.variable_properties else None
        self.evaluate()
        if cfg.variable_density and (scene["initial"]["temperature_profile"] != "uniform"
                                     or scene["initial"]["kind"] == "hydrostatic"):
            self._rest_masses()

    # -- set-up -----------------------------------------------------------
    def _build_fluid(self, lay, eff) -> Fluid:
        P, cfg, num = self.params, self.cfg, self.scene["numerics"]
        n = lay.x.size
        f = Fluid(x=lay.x, y=lay.y, m=np.ones(n), rho=np.full(n, P.rho0), pid=np.arange(n))
        f.vol = f.m / f.rho
        if cfg.per_particle_h:
            f.h = np.full(n, P.h)
        if cfg.moving:
            f.u, f.v = initial_velocity(self.scene, f.x, f.y)
            f.p = np.zeros(n)
            f.ax, f.ay = np.zeros(n), np.zeros(n)
            if cfg.body:
                f.bx, f.by = uniform_body_force(n, P.g)   # zero for buoyancy: set from T each evaluation
            if not cfg.summation:
                f.drho = np.zeros(n)
            if cfg.shifting:
                f.gc, f.gu, f.gv = np.zeros((n, 2)), np.zeros((n, 2)), np.zeros((n, 2))
                if not cfg.summation:
                    f.grho = np.zeros((n, 2))
        if cfg.variable_density:
            f.rho_rest, f.v_rest = np.full(n, P.rho0), np.ones(n)
        if cfg.variable_properties:
            f.eta = np.full(n, P.eta)
        if cfg.full_stress:
            f.gxx, f.gxy, f.gyx, f.gyy = (np.zeros(n) for _ in range(4))
            f.sxx, f.sxy, f.syx, f.syy = (np.zeros(n) for _ in range(4))
        if cfg.thermal:
            f.T = initial_temperature(self.scene, f.x, f.y)
            f.k = np.full(n, P.k)
            f.dT = np.zeros(n)
            if lay.wall_x.size:
                f.qwall = np.zeros((n, len(SIDES)))
        if cfg.renorm_viscosity or cfg.renorm_conduction:
            # a scalar factor per particle, or the tensor (c11, c12, c22) of numerics.laplacian = "tensor"
            start = (lambda: np.tile([1.0, 0.0, 1.0], (n, 1))) if cfg.tensor_laplacian else (lambda: np.ones(n))
            if cfg.renorm_viscosity:
                f.lam_v = start()
            if cfg.renorm_conduction:
                f.lam_c = start()
        return f

    def _build_walls(self, lay, eff) -> Walls:
        P, dom, cfg = self.params, self.scene["domain"], self.cfg
        nw = lay.wall_x.size
        side = lay.wall_side
        walls = Walls(x=lay.wall_x, y=lay.wall_y, m=np.full(nw, P.rho0 * P.dx * P.dx),
                      rho=np.full(nw, P.rho0), side=side, vol=np.full(nw, P.dx * P.dx))
        walls.mx, walls.my = lay.mirror_x, lay.mirror_y
        if cfg.per_particle_h:
            walls.h = np.full(nw, P.h)
        if cfg.moving:
            walls.p = np.full(nw, P.p_b)
            walls.u_wall = np.array([dom[s]["velocity"][0] for s in SIDES])[side]
            walls.v_wall = np.array([dom[s]["velocity"][1] for s in SIDES])[side]
            walls.u, walls.v = walls.u_wall.copy(), walls.v_wall.copy()
            if not cfg.summation:
                walls.ud, walls.vd = walls.u_wall.copy(), walls.v_wall.copy()
        if cfg.thermal:
            for s in SIDES:
                if dom[s]["kind"] == "wall" and dom[s]["thermal"] == "none":
                    raise SceneError(f"domain.{s}.thermal", "a scene with conduction needs 'fixed' or 'adiabatic' walls")
            fixed, held, walls.heat_side = thermal_condition(walls.x, walls.y, side, self.scene)
            walls.qd = np.zeros(nw)
            walls.k = np.full(nw, P.k)   # adiabatic walls too: image dummies (sph_core.effects.walls)
            walls.T = np.where(fixed, held, 0.0)
            if cfg.variable_density:
                walls.rho_rest = np.full(nw, P.rho0)
                walls.T_held = np.where(fixed, held, np.nan)
                walls.T_mirror = np.zeros(nw)
            if cfg.variable_properties:
                walls.eta = np.full(nw, P.eta)
            if "fixed_temperature_walls" in eff:
                walls.T_wall = walls.T.copy()
        if cfg.full_stress:
            walls.sxx, walls.sxy, walls.syx, walls.syy = (np.zeros(nw) for _ in range(4))
        return walls

    def _sort_walls(self):
        """Walls are fixed: sorted by cell once, their mirror points too (each dummy keeps its mirror's rank)."""
        self.wall_start = None
        if self.walls is None:
            return
        w = self.walls
        order, self.wall_start = sort_by_cell(w.x, w.y, self.grid)
        w.permute(order)
        morder, mstart = sort_by_cell(w.mx, w.my, self.grid)
        w.rank = np.empty(w.n, dtype=np.int64)
        w.rank[morder] = np.arange(w.n)
        self.mirror_points = (w.mx[morder], w.my[morder], mstart, None)
        self.image_normal = None
        if self.scene["numerics"]["wall_image"] == "quadratic":
            nx, ny, w.image_s2 = image_geometry(w)
            self.image_normal = np.ascontiguousarray(np.c_[nx[morder], ny[morder]])
        fit_fields, self.ghosts = ghost_rules(w, self.cfg, self.scene)
        self.fit_fields = list(fit_fields)
        self.ghost_fallback = np.array([fit_fields[k][morder] for k in self.fit_fields]).reshape(len(fit_fields), w.n)

    def _sort_fluid(self, derived: bool = True):
        """Reorder the fluid by cell and rebuild the neighbour lists; ``derived=False``
        skips the fields the next evaluation recomputes."""
        f, radius = self.fluid, SUPPORT * self.h_max()
        if radius > min(self.grid.cx, self.grid.cy):
            self._regrid(radius)
        order, self.start = sort_by_cell(f.x, f.y, self.grid, f.pid)
        f.permute(order, derived)
        fluid_set = (f.x, f.y, self.start, f.h)
        self.fluid_nbrs.build(self.grid, radius, fluid_set, fluid_set, True)
        if self.walls is not None:
            w = self.walls
            wall_set = (w.x, w.y, self.wall_start, w.h)
            self.wall_nbrs.build(self.grid, radius, fluid_set, wall_set, False)
            if "walls" in self.passes or "dummy_heat" in self.passes:
                self.dummy_nbrs.build(self.grid, radius, wall_set, fluid_set, False)
            if self.ghosts:
                self.mirror_nbrs.build(self.grid, radius, self.mirror_points, fluid_set, False)

    def _regrid(self, radius: float) -> None:
        """Cells no smaller than ``radius`` (a per-particle h grew past the cells), walls sorted again."""
        lay = self.layout
        try:
            self.grid = CellGrid.covering(lay.lo, lay.hi, radius, lay.periodic)
        except ValueError as err:
            raise SceneError("numerics.h_over_dx", f"the largest smoothing length: {err}") from None
        self.grid_params = self.grid.params
        self.ipx, self.ipy = inverse_periods(self.grid)
        self._sort_walls()

    def h_max(self) -> float:
        """The largest smoothing length (cells and wall layers are sized from it)."""
        return self.params.h if self.fluid.h is None else float(self.fluid.h.max())

    def _check_bindings(self) -> None:
        """Every argument of every compiled pass exists in this simulation (a missing one is a bug in a term)."""
        for name, (_, args, getter, _) in self.passes.items():
            for arg, value in zip(args, getter(self)):
                if value is None and name != "initial":
                    raise RuntimeError(f"pass {name!r} needs {arg!r}, which this scene does not allocate")

    def _call(self, name: str, **override) -> None:
        fn, args, getter, _ = self.passes[name]
        values = getter(self)
        if override:
            values = [override.get(a, v) for a, v in zip(args, values)]
        fn(*values)

    def _buoyant_rho_b(self, P_th: float):
        """rho b . g_hat as a function of theta (:func:`.effects.buoyancy.along_gravity`), with rho = rho0
        (Boussinesq) or the rest density rho0 P / T* (non-Boussinesq)."""
        rho0, eps = self.params.rho0, self.params.epsilon
        if eps is None:
            return lambda theta: rho0 * buoyancy.along_gravity(theta)
        return lambda theta: rho0 * P_th / (1.0 + 2.0 * eps * theta) * buoyancy.along_gravity(theta, eps, P_th)

    def _initial_density(self, scene):
        """Masses from the target initial density (see :func:`.initial.masses_for_density`)."""
        f, P = self.fluid, self.params
        kernel_sum = np.empty(f.n)
        self._call("initial", f_m=np.ones(f.n), f_rho=kernel_sum)
        if not self.moving:
            p0 = np.zeros(f.n)
        elif scene["initial"]["kind"] == "hydrostatic" and P.gravity is not None:
            p0 = buoyant_pressure(scene, f.x, f.y, P.gravity, self._buoyant_rho_b(1.0))
        else:
            p0 = initial_pressure(scene, f.x, f.y, P.c0, P.g)
        rho_target = P.rho0 + p0 / (P.c0 * P.c0)
        f.m = masses_for_density(rho_target, kernel_sum)
        f.rho = rho_target.copy()
        f.vol = f.m / f.rho
        self.lattice_volume = lattice_volume(P.dx, P.h)
        self.initial_mass = float(np.sum(f.m))
        self.prm.v_lat = self.lattice_volume

    def _jitter(self, fraction: float, seed: int) -> None:
        """Displace each fluid particle by a uniform random amount in [-fraction dx, fraction dx] along each
        axis (``initial.jitter``), after the masses are set on the lattice, so the start is disordered and
        its summation density uneven; the draws follow the particle ids (numpy's ``default_rng(seed)``), so
        the same scene gives the same start. fraction < 0.5 keeps every particle inside the walls (the
        first row sits dx/2 from them); periodic axes wrap."""
        f, dx = self.fluid, self.params.dx
        d = np.random.default_rng(seed).uniform(-fraction * dx, fraction * dx, size=(f.n, 2))
        f.x += d[f.pid, 0]
        f.y += d[f.pid, 1]
        self.wrap_periodic()
        self._sort_fluid()

    def _rest_masses(self, tolerance: float = 1e-10, max_iterations: int = 100) -> None:
        """Masses that put a non-Boussinesq start at its rest density (a stratified or hydrostatic start).

        rho_a = m_a S_a + D_a in the summation density (S_a = sum_f W_af, D_a = V_lat sum_d rho*_d W_ad:
        :mod:`.effects.continuity`), so m_a = (rho*_a + p_a / c0^2 - D_a) / S_a puts each particle at its
        rest density plus the buoyant hydrostatic pressure (``initial.kind = "hydrostatic"``). P, and with
        it rho* and the dummies' rest density, follows the masses, so the update is repeated until the
        masses change by less than ``tolerance`` (relative; each pass removes about 70 % of the
        remaining change: 20 passes from the lattice's masses at epsilon = 0.6).

        With ``numerics.density_weights = "rest_volume"`` rho_a = rho*_a (sum_f V*_f W_af + sum_d V_d W_ad)
        with V*_f = m_f / rho*_f and V_d the dummies' compressed lattice volume (:mod:`.effects.continuity`):
        the masses enter through the neighbours' rest volumes, a kernel matrix that smooths, so solving
        rho_a = rho*_a + p_a / c0^2 for them exactly is ill-conditioned (a scaling fixed point
        m_a <- m_a (rho*_a + p_a / c0^2) / rho_a brought the miss down to 3.4 % of the hydrostatic range after
        20 passes and then drifted away again, at epsilon = 0.6, 16 per side). Each particle is given its lattice site's
        volume at its target density instead, m_a = V_lat (rho*_a + p_a / c0^2), and the passes converge P.
        On the lattice, whose kernel sums with the dummies' are 1 / V_lat, rho_a then misses its target by
        the kernel average of the compression about its own value, by the h that grows with a compressed
        rest volume, and, in the first rows of a fixed-temperature wall, by the dummies' continued rest
        density: measured, 4.5 %, 10 % and 37 % of the hydrostatic pressure's range inside, beside the
        adiabatic walls and in those first rows (``tests/test_nonboussinesq.py``)."""
        f, P = self.fluid, self.params
        hydrostatic = self.scene["initial"]["kind"] == "hydrostatic"
        dummies = np.empty(f.n)
        for _ in range(max_iterations):
            p = (buoyant_pressure(self.scene, f.x, f.y, P.gravity, self._buoyant_rho_b(self.p_th_ratio))
                 if hydrostatic else 0.0)
            if self.cfg.rest_volume_density:
                m = self.lattice_volume * (f.rho_rest + p / (P.c0 * P.c0))
            else:
                self._call("density", f_m=np.zeros(f.n), f_rho=dummies)
                fluid_sum = (f.rho - dummies) / f.m
                m = (f.rho_rest + p / (P.c0 * P.c0) - dummies) / fluid_sum
            change = float(np.max(np.abs(m / f.m - 1.0)))
            f.m = m
            self.rest_state.mass = math.fsum(f.m)
            self.evaluate()
            if change < tolerance:
                break
        self.initial_mass = float(np.sum(f.m))

    # -- one force evaluation ------------------------------------------------
    def evaluate(self, dt: float = 0.0) -> None:
        """Neighbours, density, pressure, wall condition and rates at the current positions.

        With continuity density, ``dt`` > 0 first advances rho over the step just
        drifted, rho += dt drho/dt, drho/dt taken at the new positions with the
        half-step velocities (see :mod:`.integrator`).
        """
        f, P = self.fluid, self.params
        self.heat_at_evaluation = None
        early_ghosts = self.rest_state is not None and self.walls is not None
        if self.rest_state is not None:
            self.p_th_ratio = self.rest_state.update_fluid(self)   # P, rho*, h from T (before the neighbours)
        if self.moving:
            self._sort_fluid(derived=False)
        if early_ghosts:
            self.ghost_values()                        # T(x_m) at this step, for the dummies' rest density
            self.rest_state.update_walls(self, self.p_th_ratio)
        if self.properties is not None:
            self.properties.update(self)
        if self.moving:
            continuity_step = f.drho is not None and dt > 0.0
            if self.summation:
                self._call("density")
            elif "laplacian_factors" in self.passes and not continuity_step:
                self._call("laplacian_factors")
            if self.rest_state is not None:
                equation_of_state_rest(f.rho, f.m, f.rho_rest, (P.c0, P.p_b), f.p, f.vol)
            else:
                equation_of_state(f.rho, f.m, (P.rho0, P.c0, P.p_b), f.p, f.vol)
            if continuity_step:
                self._call("density_rate")
                f.rho += dt * f.drho
                equation_of_state(f.rho, f.m, (P.rho0, P.c0, P.p_b), f.p, f.vol)
        if self.cfg.variable_density:
            buoyancy.update_exact(f, P.gravity, P.epsilon, self.p_th_ratio)
        elif self.cfg.buoyant:
            buoyancy.update(f, P.gravity)
        if self.walls is not None:
            self.wall_condition(ghosts=not early_ghosts)
        self.rates()
        if self.rest_state is not None and self.thermal:
            self.dP_dt = pressure_work(f, P.epsilon, self.p_th_ratio, self.rest_state.mass)
        if self.measure_heat and "wall_heat" in self.passes:
            from . import diagnostics
            self.heat_at_evaluation = (diagnostics.wall_heat_now(self), diagnostics.dummy_heat_now(self).copy())

    def wall_condition(self, ghosts: bool = True) -> None:
        """Dummy pressure, density and volume, then (unless already taken this evaluation) every ghost
        value (:mod:`.effects.walls`)."""
        if "walls" in self.passes:
            self._call("walls")
        if ghosts:
            self.ghost_values()

    def ghost_values(self) -> None:
        """Each dummy's ghost values from the MLS fit of the fluid at its mirror point (the fit reads
        positions, velocities and temperatures only, so it may run before the density pass)."""
        if not self.ghosts:
            return
        f, w = self.fluid, self.walls
        fields = np.stack([getattr(f, name) for name in self.fit_fields])
        fit = np.empty((len(self.fit_fields), w.n))
        mx, my, _, _ = self.mirror_points
        geom = (self.grid_params, self.ipx, self.ipy, self.params.h)
        nbrs = (self.mirror_nbrs.nbr, self.mirror_nbrs.cnt)
        curv = None
        if self.image_normal is None:
            mls_fit(mx, my, *nbrs, f.x, f.y, f.h, fields, self.ghost_fallback, geom, fit)
        else:
            both = np.empty((2,) + fit.shape)
            mls_quadratic(mx, my, self.image_normal, nbrs, f.x, f.y, f.h, fields, self.ghost_fallback, geom, both)
            fit, curv = both
        ramp = self.wall_ramp()
        for name, src, offset, sign in self.ghosts:
            if name == "T" and ramp < 1.0:          # a fixed wall's held value part way up its ramp
                theta_i = 2.0 * self.scene["initial"]["temperature"]
                offset = np.where(sign < 0.0, theta_i + ramp * (offset - theta_i), offset)
            k = self.fit_fields.index(src)
            value = offset + sign * fit[k, w.rank]
            if curv is not None and src in ("u", "v"):    # the even part of the no-slip image
                value += np.where(sign < 0.0, w.image_s2 * curv[k, w.rank], 0.0)
            getattr(w, name)[:] = value
        if w.T_mirror is not None:
            w.T_mirror[:] = fit[self.fit_fields.index("T"), w.rank]

    def wall_ramp(self) -> float:
        """The fraction of the way the fixed walls' temperatures have come from ``initial.temperature``
        (``run.wall_ramp``: a linear rise over that time; 1 once it is over, or without one)."""
        ramp = self.scene["run"]["wall_ramp"]
        if self.scene["initial"]["temperature_profile"] != "uniform":
            return 1.0                                 # the walls start at their temperatures
        return 1.0 if ramp <= 0.0 or self.t >= ramp else self.t / ramp

    def held_temperature(self) -> np.ndarray:
        """theta of each fixed-temperature dummy now (on its ramp), NaN elsewhere (``walls.T_held``)."""
        ramp, held = self.wall_ramp(), self.walls.T_held
        if ramp >= 1.0:
            return held
        theta_i = self.scene["initial"]["temperature"]
        return theta_i + ramp * (held - theta_i)

    def rates(self) -> None:
        """The rates pass, from the current density, pressure and wall values (with the compressible
        stress: after the velocity gradient pass, where the scene has one, and the dummies' stress)."""
        if "velocity_gradient" in self.passes:
            self._call("velocity_gradient")
        if self.cfg.full_stress and self.walls is not None:
            compressible_stress.wall_stress(self)
        self._call("rates")

    def shift(self, dt: float) -> None:
        """Particle shifting after a step (:mod:`.shifting`), when the scene asks for it."""
        f, P = self.fluid, self.params
        if f.gc is None:
            return
        if self.scene["numerics"]["shifting_speed"] == "peak":
            speed = float(np.sqrt(np.max(f.u * f.u + f.v * f.v)))
        else:
            speed = self.scene["fluid"]["U_ref"]
        apply_shift(self.scene["numerics"]["shifting_factor"] * P.h * speed * dt, P.h, f)
        self.wrap_periodic()

    def wrap_periodic(self) -> None:
        """Map positions on periodic axes back into the box."""
        lx, ly = self.layout.size
        px, py = self.layout.periodic
        if px or py:
            wrap_into_box(self.fluid.x, self.fluid.y, lx if px else 0.0, ly if py else 0.0)

    # -- state in and out ------------------------------------------------------
    def in_original_order(self) -> dict[str, np.ndarray]:
        """Every existing fluid field, reordered by particle id."""
        order = np.argsort(self.fluid.pid, kind="stable")
        return {k: v[order] for k, v in self.fluid.arrays().items()}

    def record_history(self, dt: float) -> None:
        """Append the diagnostics' totals, the wall heats and the monitored quantities
        (:func:`.monitors.measures`, with ``dt`` the stable time step now) at this time to :attr:`history`.
        A key that first appears after the start (a checkpoint written before it was recorded) is
        padded with NaN at the earlier times, so every list stays as long as ``t``."""
        from . import diagnostics, monitors
        sample = {"t": self.t, **diagnostics.totals(self)}
        sample.pop("mass")
        if self.rest_state is not None:
            sample["p_th_ratio"] = self.p_th_ratio
        sample.update(monitors.measures(self, dt))
        sample.update({f"heat_{side}": q for side, q in diagnostics.wall_heat(self).items() if q != 0.0})
        moment = diagnostics.heat_moment(self)
        if moment is not None:
            sample["heat_moment"] = moment
        earlier = len(self.history.get("t", []))
        for key, value in sample.items():
            self.history.setdefault(key, [math.nan] * (earlier if key != "t" else 0)).append(float(value))

    def checkpoint_arrays(self) -> dict[str, np.ndarray]:
        """Every array the next step reads: the fluid's (in id order) and, as ``walls.NAME``, the
        dummies' (in their fixed cell order), so a restored run continues bit for bit; and the
        diagnostics' history as ``history.NAME`` and the averaging samples as ``samples.NAME``."""
        out = self.in_original_order()
        if self.walls is not None:
            out.update({f"walls.{k}": v for k, v in self.walls.arrays().items()})
        out.update({f"history.{k}": np.array(v) for k, v in self.history.items()})
        out.update({f"samples.{k}": np.array(v) for k, v in self.samples.items()})
        return out

    def restore(self, arrays: dict[str, np.ndarray], t: float, steps: int) -> None:
        """Take the state of :meth:`checkpoint_arrays`; the rates were saved with it, so no re-evaluation."""
        for name, arr in arrays.items():
            owner, _, field = name.rpartition(".")
            if owner == "history":
                self.history[field] = [float(v) for v in arr]
            elif owner == "samples":
                self.samples[field] = list(np.array(arr))
            else:
                target = self.walls if owner == "walls" else self.fluid
                mine = getattr(target, field, None)
                if isinstance(mine, np.ndarray) and mine.ndim != np.ndim(arr):
                    continue        # a derived field of another form (a scalar Laplacian factor against a tensor)
                setattr(target, field, np.array(arr))
        self.t, self.step_count = t, steps
        self._sort_fluid()

    def explain(self) -> str:
        """The stages of one evaluation and the terms compiled into each pass."""
        lines = [f"scene {self.scene['name']}: effects {', '.join(self.scene['effects'])}",
                 "stages: " + " -> ".join(s for s in STAGES if (s != "rest state" or self.rest_state)
                                          and (s != "velocity gradient" or "velocity_gradient" in self.specs))]
        for name, spec in self.specs.items():
            srcs = ", ".join(f"{kind} ({lists} lists)" for kind, lists in spec.sources)
            lines.append(f"pass {name}: over the {spec.target}, gathering from {srcs}")
            lines += [f"  - {t.name}: {t.doc}" for t in spec.terms]
        if self.walls is not None and self.ghosts:
            lines.append("ghost values (MLS at mirror points): " + ", ".join(
                f"{name} from fluid {src}" for name, src, _, _ in self.ghosts)
                + (", tau' from fluid G (effects.compressible_stress)" if self.cfg.full_stress else ""))
        return "\n".join(lines)
