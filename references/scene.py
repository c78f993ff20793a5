"""Reading a scene for the FV reference: ``load`` (via sphv_common) and ``case_from_scene``.

The ``[reference]`` keys (declared in ``sphv_common.schema.REFERENCE_SECTION``):

==================  =========  ==============================================================
key                 default    meaning
==================  =========  ==============================================================
grid                64         cells per side (N x N for the unit square)
stretch             0.0        tanh wall clustering of the grid, ``references.grid`` (0: uniform)
convection          central    FiPy convection term: central | powerlaw | exponential | hybrid | upwind
max_sweeps          4000       SIMPLE sweep limit; reaching it -> status "not_converged: ..."
checkpoint_every    100        sweeps between checkpoints of the iterate (``references.result``; 0: none)
tolerance           1e-6       every scaled residual (``references.solver.Residuals``) below it
pseudo_dt           2.0        pseudo-time step in buoyant time units L/U_b, U_b = sqrt(Ra Pr) kappa/L
                               (>= 1e29: no transient term, relaxation only)
algorithm           simplec    pressure-velocity coupling: simple | simplec
relax_velocity      0.9        momentum under-relaxation
relax_pressure      1.0        pressure-correction under-relaxation (SIMPLEC: 1)
relax_temperature   1.0        energy under-relaxation
solver_transport    lu         FiPy linear solver of momentum and energy (``references.linsolvers``)
solver_pressure     lu         FiPy linear solver of the pressure correction
==================  =========  ==============================================================

The mode follows the scene's effects: ``buoyancy_boussinesq`` -> Boussinesq,
``buoyancy_nonboussinesq`` -> low-Mach ideal gas.
"""
from __future__ import annotations

from sphv_common.errors import SceneError
from sphv_common.scene import load_scene

from .solver import CavityCase, Wall

__all__ = ["load", "case_from_scene", "SceneError"]


def load(path, overrides=()) -> dict:
    """The resolved scene dict (``sphv_common.scene.load_scene``); raises ``SceneError``."""
    return load_scene(path, overrides)


def case_from_scene(scene: dict) -> CavityCase:
    """Map a resolved cavity scene onto the solver's ``CavityCase``; ``SceneError`` if it is not one."""
    if scene.get("case") != "cavity":
        raise SceneError("case", f"the FV reference solves case 'cavity' only, got {scene.get('case')!r}")
    eff = set(scene["effects"])
    if "buoyancy_boussinesq" in eff:
        mode = "boussinesq"
    elif "buoyancy_nonboussinesq" in eff:
        mode = "lowmach"
    else:
        raise SceneError("effects", "the FV reference needs 'buoyancy_boussinesq' or 'buoyancy_nonboussinesq'")
    dom, fluid, ref = scene["domain"], scene["fluid"], scene["reference"]
    walls = {}
    for side in ("left", "right", "bottom", "top"):
        s = dom[side]
        if s["kind"] != "wall":
            raise SceneError(f"domain.{side}.kind", "the FV reference solves a closed cavity; accepted: 'wall'")
        thermal = "adiabatic" if s["thermal"] in ("adiabatic", "none") else "fixed"
        walls[side] = Wall(tuple(float(x) for x in s["velocity"]), thermal,
                           float(s["temperature"] or 0.0))
    g = [float(x) for x in scene["body_force"]["g"]]
    norm = (g[0] ** 2 + g[1] ** 2) ** 0.5
    if norm == 0.0:
        raise SceneError("body_force.g", "buoyancy needs a non-zero gravity direction")
    if mode == "boussinesq" and fluid["properties"] != "constant":
        raise SceneError("fluid.properties", "the Boussinesq mode takes constant properties; accepted: 'constant'")
    if mode == "lowmach" and not fluid.get("epsilon"):
        raise SceneError("fluid.epsilon", "missing; the low-Mach mode needs a number in (0, 1)")
    _check_coupling(ref)
    eps = float(fluid["epsilon"] or 0.0)
    if mode == "lowmach" and eps >= 1.0:
        raise SceneError("fluid.epsilon", f"must be < 1 so that T_c > 0, got {eps}")
    if fluid["Pr"] is None:
        raise SceneError("fluid.Pr", "missing; the FV reference needs a number > 0 (e.g. 0.71 for air)")
    return CavityCase(
        mode=mode, Ra=float(fluid["Ra"]), Pr=float(fluid["Pr"]),
        epsilon=eps, T0=float(fluid["T0"]), p0=float(fluid["p0"]), properties=fluid["properties"],
        gravity=(g[0] / norm, g[1] / norm), size=tuple(float(x) for x in dom["size"]), walls=walls,
        grid=int(ref["grid"]), stretch=float(ref["stretch"]), convection=ref["convection"],
        max_sweeps=int(ref["max_sweeps"]), tolerance=float(ref["tolerance"]),
        pseudo_dt=float(ref["pseudo_dt"]), algorithm=ref["algorithm"],
        relax_velocity=float(ref["relax_velocity"]), relax_pressure=float(ref["relax_pressure"]),
        relax_temperature=float(ref["relax_temperature"]),
        solver_transport=ref["solver_transport"], solver_pressure=ref["solver_pressure"],
    )


NO_PSEUDO_TIME = 1e29
"""``reference.pseudo_dt`` at or above this means no transient term (``references.solver``)."""


def _check_coupling(ref: dict) -> None:
    """Refuse SIMPLEC with nothing on the momentum diagonal beyond the neighbours' sum.

    SIMPLEC's pressure correction divides by a_P - sum a_nb. For the steady
    momentum matrix that sum is zero (a_P = sum a_nb); only the relaxation
    term a_P (1/alpha - 1) and the pseudo-time term rho V/dt make it positive,
    so with relax_velocity = 1 and no pseudo-time the correction divides by zero.
    """
    if (ref["algorithm"] == "simplec" and ref["relax_velocity"] >= 1.0
            and ref["pseudo_dt"] >= NO_PSEUDO_TIME):
        raise SceneError("reference.relax_velocity",
                         f"{ref['relax_velocity']:g} with algorithm 'simplec' and no pseudo-time "
                         f"(pseudo_dt = {ref['pseudo_dt']:g}) makes the pressure correction divide by zero; "
                         "accepted: relax_velocity < 1, a pseudo_dt below 1e29, or algorithm 'simple'")
