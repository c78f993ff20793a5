"""SIMPLE pseudo-time solver for the closed differentially heated cavity (FiPy).

Collocated primitive variables (u, v, p, theta) on a FiPy ``Grid2D``.  One
sweep is one pseudo-time step of the SIMPLE algorithm (Patankar 1980):

1. momentum, both components, with the pressure gradient, buoyancy and the
   explicit part of the viscous stress as sources (``equations.momentum``);
2. Rhie--Chow face velocities with the buoyancy force folded in (Rhie & Chow
   1983; Mencinger & Zun 2007)::

       u_f* = <u> - D_f [ (dp/dn)_f - b_f.n - <grad p - b>.n ]

   with <.> the linear cell-to-face interpolation and D = V/a_P from the
   *unrelaxed* steady momentum matrix, so the converged answer does not
   depend on the relaxation or the pseudo-time step;
3. pressure correction ``equations.continuity_correction`` and the SIMPLE
   corrections  p += a_p p',  u_c -= D grad p',  u_f -= D_f (dp'/dn)_f;
4. energy (``equations.energy``) with the corrected mass fluxes;
5. low Mach only: T = 1 + 2 eps theta, p_th from total mass (``thermodynamic_pressure``),
   rho = p_th/T in cells and at faces, mu(T_f), k(T_f) at faces.

The steady state is declared when the scaled residuals (``Residuals``) all
fall below ``tolerance``; if ``max_sweeps`` comes first the status says so and
the numbers are not converged ones. A linear solve that breaks down (a
singular factor) ends the run with status ``breakdown: <equation> ... at sweep
N``, and a stop request (SIGINT/SIGTERM, ``sphv_common.interrupt``) with
``interrupted: ...`` after the sweep in progress; ``state``/``restore`` give the
sweep-level checkpoint that ``references.result`` writes and resumes from.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from fipy import CellVariable, FaceVariable

BREAKDOWNS = (RuntimeError, ArithmeticError, np.linalg.LinAlgError)
"""What a linear solve raises when it breaks down (SuperLU: RuntimeError "Factor is exactly singular")."""

from . import equations, linsolvers
from .grid import CavityGrid
from .properties import PropertyLaw

GAMMA = 1.4   # ratio of specific heats of the ideal gas (air; Le Quéré et al. 2005)


@dataclass
class Wall:
    velocity: tuple[float, float]
    thermal: str          # "fixed" | "adiabatic"
    temperature: float = 0.0


@dataclass
class CavityCase:
    """Everything the FV solver needs, read from a scene by ``references.scene.case_from_scene``."""
    mode: str                                   # "boussinesq" | "lowmach"
    Ra: float
    Pr: float = 0.71
    epsilon: float = 0.0
    T0: float = 600.0
    p0: float = 101325.0
    properties: str = "constant"
    gravity: tuple[float, float] = (0.0, -1.0)  # unit vector
    size: tuple[float, float] = (1.0, 1.0)
    walls: dict = field(default_factory=dict)   # side -> Wall
    grid: int = 64
    stretch: float = 0.0
    convection: str = "central"
    max_sweeps: int = 3000
    tolerance: float = 1e-6
    relax_velocity: float = 0.9
    relax_pressure: float = 1.0
    relax_temperature: float = 1.0
    pseudo_dt: float = 2.0                      # in units of L/U_b, U_b = sqrt(Ra Pr) kappa/L
    solver_transport: str = "lu"
    solver_pressure: str = "lu"
    algorithm: str = "simplec"                  # "simple" | "simplec"
    history_every: int = 10


def thermodynamic_pressure(Tstar, volumes) -> float:
    r"""Thermodynamic pressure of the closed cavity from total-mass conservation.

    .. math:: \frac{p_{th}}{p_0} = \frac{\int_V dV/T_0}{\int_V dV/T}

    (initial state uniform at T0 and p0; Le Quéré et al. 2005, eq. 8).  Using
    the integral, not an integrated dp_th/dt, keeps the mass exact.
    """
    return float(np.sum(volumes) / np.sum(volumes / Tstar))


@dataclass
class Residuals:
    r"""Scaled residuals of one sweep, evaluated before that sweep's solves.

    * momentum: :math:`\sum|R_u| / (\sum V\,\mathrm{Ra\,Pr})` -- the residual
      of the steady discrete momentum equation against the buoyancy scale;
    * mass: :math:`\sum|\nabla\cdot(\rho u^*)|V / (\sum V\,U)`, U = max(1, max|u|);
    * energy: :math:`\sum|R_\theta| / (\sum V\,\max(1, U))`.
    """
    u: float
    v: float
    mass: float
    energy: float

    def worst(self) -> float:
        return max(self.u, self.v, self.mass, self.energy)


class CavitySolver:
    """Builds the FiPy variables and equations for a ``CavityCase`` and sweeps them."""

    def __init__(self, case: CavityCase):
        self.case = c = case
        self.lowmach = c.mode == "lowmach"
        lx, ly = 1.0, c.size[1] / c.size[0]
        self.grid = g = CavityGrid(c.grid, max(2, int(round(c.grid * ly))), lx, ly, c.stretch)
        mesh = g.mesh
        self.law = PropertyLaw(c.properties, c.T0, c.p0,
                               t_range=(c.T0 * (1 - 2 * c.epsilon * 0.5), c.T0 * (1 + 2 * c.epsilon * 0.5)))
        self.g_hat = np.asarray(c.gravity, dtype=float)
        # buoyancy magnitude: Boussinesq  b = -Ra Pr theta g_hat ; low Mach  b = (rho - rho_r) Ra Pr/(2 eps) g_hat
        self.G = c.Ra * c.Pr / (2.0 * c.epsilon) if self.lowmach else c.Ra * c.Pr
        # pseudo-time step: pseudo_dt buoyant time units L/U_b, U_b = sqrt(Ra Pr) (>= 1e29: none)
        self.dt = c.pseudo_dt / np.sqrt(c.Ra * c.Pr) if c.pseudo_dt < 1e29 else 1e30

        self.u = CellVariable(mesh=mesh, name="u", value=0.0, hasOld=True)
        self.v = CellVariable(mesh=mesh, name="v", value=0.0, hasOld=True)
        self.theta = CellVariable(mesh=mesh, name="theta", value=0.0, hasOld=True)
        self.p = np.zeros(g.cells)
        self.pc = CellVariable(mesh=mesh, name="p_corr", value=0.0)
        self._apply_walls()
        self.theta.setValue(self._conduction_guess())

        self.rho = CellVariable(mesh=mesh, value=1.0)
        self.mflux = FaceVariable(mesh=mesh, rank=1, value=0.0)
        self.mdiv = CellVariable(mesh=mesh, value=0.0)
        self.visc = FaceVariable(mesh=mesh, value=c.Pr)
        self.cond = FaceVariable(mesh=mesh, value=1.0)
        self.rhoD = FaceVariable(mesh=mesh, value=1.0)
        self.src_u = CellVariable(mesh=mesh, value=0.0)
        self.src_v = CellVariable(mesh=mesh, value=0.0)
        self.src_T = CellVariable(mesh=mesh, value=0.0)
        self.imbalance = CellVariable(mesh=mesh, value=0.0)
        self.eq_u = equations.momentum(self.u, self.rho, self.mflux, self.mdiv, self.visc, self.src_u, c.convection)
        self.eq_v = equations.momentum(self.v, self.rho, self.mflux, self.mdiv, self.visc, self.src_v, c.convection)
        self.eq_T = equations.energy(self.theta, self.rho, self.mflux, self.mdiv, self.cond, self.src_T, c.convection)
        self.eq_p = equations.continuity_correction(self.pc, self.rhoD, self.imbalance)
        self.solver_T = lambda: linsolvers.make(c.solver_transport, tolerance=1e-6)
        self.solver_P = lambda: linsolvers.make(c.solver_pressure, tolerance=1e-6)

        self.un = np.zeros(len(g.P))               # face-normal velocity (Rhie-Chow)
        self.p_th = 1.0
        self.p_th_old = 1.0
        self._update_properties()
        self.sweeps = 0
        self.history: list[dict] = []
        self.stage = "set-up"

    # ---- checkpoint -----------------------------------------------------------------------
    def state(self) -> tuple[dict[str, np.ndarray], dict]:
        """The iterate after the last completed sweep: arrays and scalars that, restored, continue it exactly.

        Everything else a sweep reads (density, properties, mass fluxes,
        sources) is recomputed from these before it is used.
        """
        arrays = {"u": np.array(self.u.value), "v": np.array(self.v.value), "theta": np.array(self.theta.value),
                  "p": self.p.copy(), "un": self.un.copy()}
        meta = {"sweeps": self.sweeps, "p_th": self.p_th, "p_th_old": self.p_th_old, "history": self.history}
        return arrays, meta

    def restore(self, arrays: dict[str, np.ndarray], meta: dict) -> None:
        """Continue from ``state()``'s output."""
        self.u.setValue(arrays["u"])
        self.v.setValue(arrays["v"])
        self.theta.setValue(arrays["theta"])
        self.p = np.array(arrays["p"])
        self.un = np.array(arrays["un"])
        self._update_properties()           # rho, mu, k and p_th from theta, as at the end of the sweep saved
        self.p_th, self.p_th_old = meta["p_th"], meta["p_th_old"]
        self.sweeps = int(meta["sweeps"])
        self.history = list(meta["history"])

    # ---- set-up ---------------------------------------------------------------------------
    def _apply_walls(self):
        g, c = self.grid, self.case
        self.wall_u = np.zeros(len(g.P))
        self.wall_v = np.zeros(len(g.P))
        self.fixed_faces = np.zeros(len(g.P), dtype=bool)
        self.theta_wall = np.zeros(len(g.P))
        for side, mask in g.side.items():
            w = c.walls[side]
            self.u.constrain(w.velocity[0], where=self.grid.mesh.exteriorFaces & _fv(g, mask))
            self.v.constrain(w.velocity[1], where=self.grid.mesh.exteriorFaces & _fv(g, mask))
            self.wall_u[mask], self.wall_v[mask] = w.velocity
            if w.thermal == "fixed":
                self.theta.constrain(w.temperature, where=_fv(g, mask))
                self.fixed_faces |= mask
                self.theta_wall[mask] = w.temperature
        # pin the pressure correction at one boundary face (the closed cavity's p is defined up to a constant)
        pin = np.zeros(len(g.P), dtype=bool)
        pin[np.flatnonzero(g.side["bottom"])[0]] = True
        self.pc.constrain(0.0, where=_fv(g, pin))

    def _conduction_guess(self):
        """Initial temperature: the linear conduction profile between the fixed walls."""
        c, g = self.case, self.grid
        X = np.tile(g.xc, g.ny)
        tl = c.walls["left"].temperature if c.walls["left"].thermal == "fixed" else 0.0
        tr = c.walls["right"].temperature if c.walls["right"].thermal == "fixed" else 0.0
        return tl + (tr - tl) * X / g.xe[-1]

    def _walls_of(self, face_values):
        g = self.grid
        out = {}
        for side, mask in g.side.items():
            f = np.flatnonzero(mask)
            order = np.argsort(g.face_centers[1, f] if side in ("left", "right") else g.face_centers[0, f])
            out[side] = face_values[f[order]]
        return out

    # ---- state-dependent coefficients ----------------------------------------------------
    def face_theta(self):
        th = np.asarray(self.theta)
        tf = self.grid.face_average(th)
        tf[self.fixed_faces] = self.theta_wall[self.fixed_faces]
        return tf

    def _update_properties(self):
        """Low Mach: T, p_th, rho (cells and faces), mu and k at faces from the face temperature."""
        c, g = self.case, self.grid
        if not self.lowmach:
            self.rho_c = np.ones(g.cells)
            self.rho_f = np.ones(len(g.P))
            return
        Tc = 1.0 + 2.0 * c.epsilon * np.asarray(self.theta)
        Tf = 1.0 + 2.0 * c.epsilon * self.face_theta()
        self.p_th = thermodynamic_pressure(Tc, g.volumes)
        self.rho_c = self.p_th / Tc
        self.rho_f = self.p_th / Tf
        self.rho.setValue(self.rho_c)
        self.visc.setValue(c.Pr * self.law.mu(Tf))
        self.cond.setValue(self.law.k(Tf))
        self.mu_c = self.law.mu(Tc)

    def buoyancy_cells(self):
        """Body force per unit volume at cell centres, (b_x, b_y)."""
        if self.lowmach:
            mag = (self.rho_c - 1.0) * self.G        # rho_r = mean density = 1 (total mass is fixed)
        else:
            mag = -self.G * np.asarray(self.theta)
        return mag * self.g_hat[0], mag * self.g_hat[1]

    def buoyancy_faces(self):
        """Body force at faces from the face temperature (face density in the low-Mach mode)."""
        if self.lowmach:
            mag = (self.rho_f - 1.0) * self.G
        else:
            mag = -self.G * self.face_theta()
        return mag * self.g_hat[0], mag * self.g_hat[1]

    def viscous_extra(self):
        r"""Explicit part of the viscous stress, :math:`\nabla\cdot[\mu(\nabla u^T - \tfrac23(\nabla\cdot u) I)]`.

        Written as :math:`\mu\,\partial_i(\nabla\cdot u) + \partial_j\mu\,\partial_i u_j
        - \tfrac23\partial_i(\mu\nabla\cdot u)`, with the dilatation
        :math:`\nabla\cdot u` taken from the Rhie--Chow face velocities (the
        discrete divergence that continuity controls), so the term is O(eps)
        as eps -> 0 rather than the O(h^2) noise of cell-velocity differences.
        """
        g = self.grid
        wu, wv = self._walls_of(self.wall_u), self._walls_of(self.wall_v)
        ux, uy = g.cell_gradient(np.asarray(self.u), wu)
        vx, vy = g.cell_gradient(np.asarray(self.v), wv)
        mu = self.mu_c
        div = self._divergence(self.un)
        gdx, gdy = g.cell_gradient(div)
        mux, muy = g.cell_gradient(mu)
        mdx, mdy = g.cell_gradient(mu * div)
        pr = self.case.Pr
        return (pr * (mu * gdx + mux * ux + muy * vx - 2.0 / 3.0 * mdx),
                pr * (mu * gdy + mux * uy + muy * vy - 2.0 / 3.0 * mdy))

    def _divergence(self, face_flux):
        """Cell divergence sum_f F_f A_f / V of a face-normal flux (normals P -> N)."""
        g = self.grid
        fa = face_flux * g.face_areas
        out = np.bincount(g.P, weights=fa, minlength=g.cells)
        out -= np.bincount(g.Ni, weights=fa[g.interior], minlength=g.cells)
        return out / g.volumes

    def _set_mass_flux(self):
        m = self.rho_f * self.un
        self.mflux.setValue(m * self.grid.normals)
        self.mdiv.setValue(self._divergence(m))

    # ---- one SIMPLE sweep ----------------------------------------------------------------
    def sweep(self) -> Residuals:
        c, g = self.case, self.grid
        dt = self.dt
        for var in (self.u, self.v, self.theta):
            var.updateOld()
        self._set_mass_flux()

        # momentum sources: -grad p + b (+ explicit viscous stress, low Mach)
        px, py = g.cell_gradient(self.p)
        bx, by = self.buoyancy_cells()
        ex, ey = self.viscous_extra() if self.lowmach else (0.0, 0.0)
        self.src_u.setValue(-px + bx + ex)
        self.src_v.setValue(-py + by + ey)

        self.eq_u.cacheMatrix()
        self.stage = "momentum (u)"
        self.eq_u.cacheRHSvector()
        ru = self.eq_u.sweep(var=self.u, dt=dt, underRelaxation=c.relax_velocity,
                             solver=self.solver_T(), cacheResidual=True)
        Ru = np.asarray(self.eq_u.residualVector)
        diag = np.asarray(self.eq_u.matrix.takeDiagonal())
        self.stage = "momentum (v)"
        self.eq_v.sweep(var=self.v, dt=dt, underRelaxation=c.relax_velocity,
                        solver=self.solver_T(), cacheResidual=True)
        Rv = np.asarray(self.eq_v.residualVector)

        a_relaxed = diag                                   # includes rho V/dt and a_P/alpha
        if c.algorithm == "simplec":                       # a_P - sum a_nb (Van Doormaal & Raithby 1984)
            a_relaxed = np.asarray(self.eq_u.matrix.matrix @ np.ones(g.cells))
        a_steady = diag * c.relax_velocity - self.rho_c * g.volumes / dt
        D_relaxed = g.volumes / a_relaxed
        D_steady = g.volumes / a_steady

        # Rhie-Chow face velocity with buoyancy folded in
        uc, vc = np.asarray(self.u), np.asarray(self.v)
        bfx, bfy = self.buoyancy_faces()
        I = g.interior
        nx, ny = g.normals[0, I], g.normals[1, I]
        avg = lambda q: g.face_average(q)[I]
        un_avg = avg(uc) * nx + avg(vc) * ny
        force_avg = avg(px - bx) * nx + avg(py - by) * ny
        force_face = g.face_normal_difference(self.p) - (bfx[I] * nx + bfy[I] * ny)
        Df_rc = avg(D_steady)
        un = self.un
        un[I] = un_avg - Df_rc * (force_face - force_avg)
        un[g.exterior] = (self.wall_u * g.normals[0] + self.wall_v * g.normals[1])[g.exterior]

        # pressure correction
        self.stage = "pressure correction"
        m_star = self.rho_f * un
        imbalance = self._divergence(m_star)
        Df = g.face_average(D_relaxed)
        self.rhoD.setValue(self.rho_f * Df)
        self.imbalance.setValue(imbalance)
        self.pc.setValue(0.0)
        self.eq_p.sweep(var=self.pc, solver=self.solver_P())
        pc = np.asarray(self.pc)
        self.p = self.p + c.relax_pressure * pc
        self.p -= self.p.mean()
        pcx, pcy = g.cell_gradient(pc)
        self.u.setValue(uc - D_relaxed * pcx)
        self.v.setValue(vc - D_relaxed * pcy)
        un[I] -= Df[I] * g.face_normal_difference(pc)

        # energy with the corrected mass fluxes
        self.stage = "energy"
        self._set_mass_flux()
        if self.lowmach:
            self.src_T.setValue((GAMMA - 1.0) / (2.0 * c.epsilon * GAMMA) * (self.p_th - self.p_th_old) / dt)
        self.eq_T.sweep(var=self.theta, dt=dt, underRelaxation=c.relax_temperature,
                        solver=self.solver_T(), cacheResidual=True)
        Rt = np.asarray(self.eq_T.residualVector)
        self.p_th_old = self.p_th
        self._update_properties()

        self.sweeps += 1
        vol = g.volumes.sum()
        U = max(1.0, float(np.max(np.abs(uc))), float(np.max(np.abs(vc))))
        res = Residuals(u=float(np.abs(Ru).sum() / (vol * self.G * (2 * c.epsilon if self.lowmach else 1.0))),
                        v=float(np.abs(Rv).sum() / (vol * self.G * (2 * c.epsilon if self.lowmach else 1.0))),
                        mass=float(np.abs(imbalance * g.volumes).sum() / (vol * U)),
                        energy=float(np.abs(Rt).sum() / (vol * U)))
        return res

    def run(self, progress=None, checkpoint=None, checkpoint_every: int = 0, stop=None) -> dict:
        """Sweep until every scaled residual < tolerance or max_sweeps; returns status and timing.

        ``checkpoint(solver)`` is called after every ``checkpoint_every``-th
        sweep; ``stop`` (a ``StopRequest``) is looked at after each sweep.
        A resumed solver (``restore``) counts on from its sweep number.
        """
        c = self.case
        t0 = time.perf_counter()
        status = f"not_converged: sweep limit {c.max_sweeps} reached"
        res = None
        while self.sweeps < c.max_sweeps:
            try:
                res = self.sweep()
            except BREAKDOWNS as err:
                status = f"breakdown: {self.stage} solve failed at sweep {self.sweeps + 1} ({err})"
                break
            if not np.isfinite(res.worst()):
                status = f"diverged: non-finite residual at sweep {self.sweeps}"
                break
            if self.sweeps % c.history_every == 0 or self.sweeps == 1:
                self.history.append({"sweep": self.sweeps, "u": res.u, "v": res.v,
                                     "mass": res.mass, "energy": res.energy})
                if progress:
                    progress(self.sweeps, res)
            if self.sweeps > 1 and res.worst() < c.tolerance:
                status = "ok"
                break
            if stop is not None and stop.signum is not None:
                status = f"interrupted: {stop.name} after sweep {self.sweeps}"
                break
            if checkpoint is not None and checkpoint_every and self.sweeps % checkpoint_every == 0:
                checkpoint(self)
        # the last sweep's residuals close the history, except after an interrupt: the resumed run
        # continues the cadence, so its history is the uninterrupted one's
        if (res is not None and not status.startswith("interrupted")
                and (not self.history or self.history[-1]["sweep"] != self.sweeps)):
            self.history.append({"sweep": self.sweeps, "u": res.u, "v": res.v,
                                 "mass": res.mass, "energy": res.energy})
        return {"status": status, "sweeps": self.sweeps, "wall_time_s": time.perf_counter() - t0}


def _fv(g: CavityGrid, mask):
    """A boolean FaceVariable-compatible mask for FiPy ``constrain(where=...)``."""
    from fipy import FaceVariable as _F
    return _F(mesh=g.mesh, value=mask)
