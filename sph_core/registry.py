"""The registry: which modules contribute terms, in evaluation order, and the passes they make.

Adding an effect is its own module with a ``terms(cfg)`` function and one line
in :data:`TERM_SOURCES`. The order of the list is the order of the pair terms
within a pass (it fixes the order of the floating-point sums); finishes run by
each term's ``order`` (:class:`.assembly.Term`).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from . import diagnostics, laplacian, shifting
from .assembly import PassSpec, Term
from .effects import body_force, compressible_stress, conduction, continuity, pressure, viscosity, walls

TERM_SOURCES = (
    continuity.terms,                                  # summation density or drho/dt
    lambda cfg: laplacian.terms(cfg, "density" if cfg.summation or cfg.initial else "density_rate"),
    walls.terms,                                       # dummy pressure (Adami et al. 2012)
    pressure.terms,
    viscosity.terms,
    compressible_stress.terms,                         # div u != 0: the rest of the viscous stress
    conduction.terms,
    shifting.terms,
    body_force.terms,
    diagnostics.terms,                                 # wall heat flux per side (outside the hot loop)
)

PASSES = {
    # pass name: (target set, source sets with their neighbour lists)
    "density": ("fluid", (("fluid", "fl"), ("walls", "wl"))),
    "density_rate": ("fluid", (("fluid", "fl"), ("walls", "wl"))),
    "walls": ("walls", (("fluid", "dl"),)),
    "velocity_gradient": ("fluid", (("fluid", "fl"), ("walls", "wl"))),
    "rates": ("fluid", (("fluid", "fl"), ("walls", "wl"))),
    "wall_heat": ("fluid", (("walls", "wl"),)),
    "dummy_heat": ("walls", (("fluid", "dl"),)),
}


@dataclass(frozen=True)
class Config:
    """The switches a scene sets, as the terms read them."""

    moving: bool
    thermal: bool
    viscous: bool
    walls: bool
    body: bool
    summation: bool
    kgc: bool
    shifting: bool
    renorm_viscosity: bool
    renorm_conduction: bool
    per_particle_h: bool
    tensor_laplacian: bool = False
    buoyant: bool = False
    initial: bool = False
    variable_density: bool = False
    variable_properties: bool = False
    full_stress: bool = False
    rest_volume_density: bool = False

    @classmethod
    def of(cls, scene: dict, has_walls: bool) -> "Config":
        eff, num = set(scene["effects"]), scene["numerics"]
        moving = "pressure" in eff
        renorm = num["laplacian"] in ("renormalised", "tensor")
        return cls(
            moving=moving, thermal="conduction" in eff, viscous="viscosity" in eff, walls=has_walls,
            body=bool(eff & {"body_force", "buoyancy_boussinesq", "buoyancy_nonboussinesq"}),
            summation=num["density"] == "summation",
            kgc=moving and num["pressure_gradient"] == "corrected",
            shifting=moving and num["shifting"] == "fickian",
            renorm_viscosity=renorm and "viscosity" in eff, renorm_conduction=renorm and "conduction" in eff,
            per_particle_h=(num.get("smoothing_length", "uniform") == "per_particle"
                            or "buoyancy_nonboussinesq" in eff),   # h follows the rest volume
            buoyant=bool(eff & {"buoyancy_boussinesq", "buoyancy_nonboussinesq"}),
            variable_density="buoyancy_nonboussinesq" in eff,
            variable_properties="variable_properties" in eff,
            tensor_laplacian=renorm and num["laplacian"] == "tensor",
            full_stress=(moving and "viscosity" in eff and "buoyancy_nonboussinesq" in eff
                         and num["viscous_stress"] == "full"),
            rest_volume_density=("buoyancy_nonboussinesq" in eff and num["density_weights"] == "rest_volume"),
        )


def pass_specs(cfg: Config) -> dict[str, PassSpec]:
    """Every pass the configuration needs, with its terms (passes without terms are left out)."""
    by_stage: dict[str, list[Term]] = {}
    for source in TERM_SOURCES:
        for term in source(cfg):
            terms = by_stage.setdefault(term.stage, [])
            if term not in terms:
                terms.append(term)
    out = {}
    for name in (n for n in PASSES if n in by_stage):    # the passes in the order of one evaluation
        terms = by_stage[name]
        target, sources = PASSES[name]
        if not cfg.walls:
            sources = tuple(s for s in sources if s[0] != "walls")
            if target == "walls":
                continue
        out[name] = PassSpec(name, target, sources, tuple(terms), cfg.per_particle_h)
    return out


def initial_spec(cfg: Config) -> PassSpec:
    """The kernel-sum pass that sets the masses at t = 0 (summation density, whatever the scene's formulation)."""
    return pass_specs(replace(cfg, initial=True, summation=True))["density"]


def laplacian_spec(cfg: Config) -> PassSpec | None:
    """The kernel-sum pass for the Laplacian factors alone (a continuity scene's evaluation at t = 0)."""
    terms = laplacian.terms(cfg, "density")
    if not terms:
        return None
    target, sources = PASSES["density"]
    if not cfg.walls:
        sources = tuple(s for s in sources if s[0] != "walls")
    return PassSpec("laplacian_factors", target, sources, tuple(terms), cfg.per_particle_h)
