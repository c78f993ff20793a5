"""The scene format: every key a scene may hold, its type, default and range.

A scene is a TOML file that describes one physical set-up, read the same way by
the SPH core (``sph_core``) and the finite-volume reference (``references``).
Each section is a mapping ``key -> Field``; :mod:`sphv_common.scene` validates a
file against it and fills in defaults, so a resolved scene names every value a
run used.

Dimensionless conventions (defined once, here):

* lengths in units of the reference length ``L`` (the domain height);
* temperatures as ``theta = (T - T0) / (T_h - T_c)``; for an ideal gas with
  Gay-Lussac number ``Ga = 2*epsilon`` the absolute temperature is
  ``T = T0 * (1 + 2*epsilon*theta)``;
* ``Re = U_ref L / nu``, ``Pr = nu / kappa``, ``Pe = U_ref L / kappa``,
  ``Ra = g beta dT L^3 / (nu kappa)``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

REQUIRED = object()
"""Sentinel default: the key must be given."""


@dataclass(frozen=True)
class Field:
    """One scene key.

    ``type`` is one of ``"float"``, ``"int"``, ``"str"``, ``"bool"``,
    ``"vec2"`` (two floats) or ``"strlist"``. ``default`` may be
    :data:`REQUIRED` or ``None`` (optional, absent unless given).
    """

    type: str
    default: Any
    doc: str
    choices: tuple | None = None
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False


# --- effects -------------------------------------------------------------
EFFECTS: dict[str, str] = {
    "pressure": "pressure gradient and density (summation or continuity) with a linear EOS",
    "viscosity": "laminar viscous stress (needs fluid.Re)",
    "conduction": "heat conduction (needs fluid.Pr with Re, or fluid.Pe, or Ra with Pr)",
    "body_force": "uniform body force body_force.g",
    "no_slip_walls": "no-slip velocity condition on every wall side",
    "fixed_temperature_walls": "walls with thermal = 'fixed' hold their temperature",
    "adiabatic_walls": "walls with thermal = 'adiabatic' pass no heat",
    "buoyancy_boussinesq": "Boussinesq buoyancy -beta (T - T0) g",
    "buoyancy_nonboussinesq": "non-Boussinesq buoyancy (1 - rho_mean/rho) g, rest volume following T",
    "variable_properties": "viscosity and conductivity following the property law of fluid.properties",
}

# --- sections ------------------------------------------------------------
TOP_LEVEL = {
    "name": Field("str", REQUIRED, "short identifier of the scene"),
    "description": Field("str", "", "one line on what the scene is"),
    "case": Field(
        "str", REQUIRED, "which verification case the metrics follow",
        choices=("conduction", "taylor_green", "poiseuille", "hydrostatic", "cavity", "slot"),
    ),
    "effects": Field("strlist", REQUIRED, "physical effects the run simulates", choices=tuple(EFFECTS)),
    "resolution": Field("int", 40, "SPH particles per unit length (dx = 1/resolution)", minimum=4),
}

SIDES = ("left", "right", "bottom", "top")

SIDE_SECTION = {
    "kind": Field("str", "wall", "boundary type", choices=("wall", "periodic")),
    "velocity": Field("vec2", [0.0, 0.0], "wall velocity (u, v)"),
    "thermal": Field("str", "none", "wall thermal condition", choices=("fixed", "adiabatic", "none")),
    "temperature": Field("float", None, "wall temperature theta (thermal = 'fixed')"),
}

DOMAIN_SECTION = {
    "size": Field("vec2", [1.0, 1.0], "box size (Lx, Ly) in units of L"),
}

FLUID_SECTION = {
    "Re": Field("float", None, "Reynolds number U_ref L / nu", minimum=0.0, exclusive_minimum=True),
    "Pr": Field("float", None, "Prandtl number nu / kappa", minimum=0.0, exclusive_minimum=True),
    "Pe": Field("float", None, "Peclet number U_ref L / kappa", minimum=0.0, exclusive_minimum=True),
    "Ra": Field("float", None, "Rayleigh number g beta dT L^3 / (nu kappa)", minimum=0.0, exclusive_minimum=True),
    "epsilon": Field(
        "float", None, "(T_h - T_c)/(T_h + T_c); Gay-Lussac number Ga = 2 epsilon",
        minimum=0.0, maximum=1.0, exclusive_minimum=True,
    ),
    "U_ref": Field("float", 1.0, "reference velocity", minimum=0.0, exclusive_minimum=True),
    "rho0": Field("float", 1.0, "reference density", minimum=0.0, exclusive_minimum=True),
    "properties": Field("str", "constant", "property law of mu(T), k(T)", choices=("constant", "sutherland", "coolprop")),
    "T0": Field("float", 600.0, "reference temperature in K (property laws)", minimum=0.0, exclusive_minimum=True),
    "p0": Field("float", 101325.0, "reference pressure in Pa (property laws)", minimum=0.0, exclusive_minimum=True),
}

BODY_FORCE_SECTION = {
    "g": Field("vec2", [0.0, 0.0], "body force per unit mass (gx, gy); for Ra scenes its direction"),
}

INITIAL_SECTION = {
    "kind": Field(
        "str", "rest", "initial flow field",
        choices=("rest", "taylor_green", "hydrostatic"),
    ),
    "temperature": Field("float", 0.0, "initial uniform temperature theta"),
    "temperature_profile": Field(
        "str", "uniform", "initial temperature field: initial.temperature everywhere, or the steady conduction "
        "profile between the scene's one pair of opposite fixed-temperature walls (sph_core.initial)",
        choices=("uniform", "conduction"),
    ),
    "U": Field("float", 1.0, "velocity amplitude of the initial field", minimum=0.0),
    "jitter": Field("float", 0.0, "displace each fluid particle of the start lattice by a uniform random amount "
                    "in [-jitter dx, jitter dx] along each axis, masses kept (a disordered start; below 0.5, "
                    "so that no particle leaves the walls)", minimum=0.0, maximum=0.49),
    "seed": Field("int", 0, "seed of initial.jitter's random numbers (numpy.random.default_rng)", minimum=0),
}

RUN_SECTION = {
    "t_end": Field("float", REQUIRED, "end time", minimum=0.0, exclusive_minimum=True),
    "output_every": Field("float", 0.0, "snapshot cadence in time units (0: final snapshot only)", minimum=0.0),
    "checkpoint_every": Field("float", 0.0, "checkpoint cadence in time units (0: none)", minimum=0.0),
    "max_steps": Field("int", 10_000_000, "step limit; reaching it ends the run with status 'max_steps'", minimum=1),
    "diagnostics_every": Field("float", 0.0, "time between samples of the totals and wall heats kept in "
                               "result.json's history (0: none)", minimum=0.0),
    "steady_tolerance": Field("float", 0.0, "stop at steady state: relative change per time unit of every "
                              "sampled total below this over run.steady_window (0: run to t_end)", minimum=0.0),
    "steady_window": Field("float", 5.0, "window of the steady-state criterion, in time units",
                           minimum=0.0, exclusive_minimum=True),
    "average_window": Field("float", 0.0, "cavity metrics from the time average of the probed profiles and "
                            "wall heats over the last this many time units, sampled every run.diagnostics_every "
                            "(0: from the final state alone)", minimum=0.0),
    "max_density_error": Field("float", 0.01, "monitor: largest |rho/rho0 - 1| allowed", minimum=0.0,
                               exclusive_minimum=True),
    "max_mach": Field("float", 0.3, "monitor: largest rms Mach number allowed", minimum=0.0, exclusive_minimum=True),
    "wall_ramp": Field("float", 0.0, "time over which the fixed wall temperatures rise linearly from "
                       "initial.temperature to their values, a gentle start that leaves the steady state as it is "
                       "(0: at once; none from a conduction profile, whose walls start at their values)", minimum=0.0),
    "min_dt_fraction": Field("float", 1e-3, "monitor: smallest time step allowed, as a fraction of the first",
                             minimum=0.0, maximum=1.0),
}

NUMERICS_SECTION = {
    "kernel": Field("str", "wendland_c2", "smoothing kernel", choices=("wendland_c2",)),
    "h_over_dx": Field("float", 1.3, "smoothing length over particle spacing", minimum=0.5, maximum=3.0),
    "smoothing_length": Field("str", "uniform", "one h for all particles, or an h per particle "
                              "(sph_core.assembly; the law that sets it comes with the non-Boussinesq effect)",
                              choices=("uniform", "per_particle")),
    "c0_factor": Field("float", 10.0, "c0 = c0_factor * max(U_ref, sqrt(|g| Ly))", minimum=1.0),
    "cfl": Field("float", 0.25, "acoustic time-step factor: dt <= cfl h / (c0 + |u|max)", minimum=0.0, maximum=1.0, exclusive_minimum=True),
    # The explicit Laplacian (sph_core.laplacian, the same operator for heat and momentum) is unstable above
    # about 0.3 h^2/kappa: the conduction scene at 16 per side, h = 1.3 dx, ends with relative L2 error
    # 9e-3 at therm_safety = 0.3 but 5.6 at 0.35 and 2e4 at 0.5; the bound 0.25 keeps a margin.
    "visc_safety": Field("float", 0.125, "viscous limit: dt <= visc_safety h^2 / nu (stable below about 0.3)",
                         minimum=0.0, maximum=0.25, exclusive_minimum=True),
    "therm_safety": Field("float", 0.1, "thermal limit: dt <= therm_safety h^2 / kappa (stable below about 0.3)",
                          minimum=0.0, maximum=0.25, exclusive_minimum=True),
    "force_safety": Field("float", 0.25, "body-force limit: dt <= force_safety sqrt(h / |a|max)", minimum=0.0, maximum=1.0, exclusive_minimum=True),
    "density": Field("str", "summation", "density scheme", choices=("summation", "continuity")),
    "density_weights": Field("str", "mass", "what a non-Boussinesq scene's summation density counts each fluid "
                             "neighbour with: its mass, rho_a = sum_b m_b W_ab, or its rest volume, "
                             "rho_a = rho*_a sum_b V*_b W_ab (sph_core.effects.continuity)",
                             choices=("mass", "rest_volume")),
    "delta": Field("float", 0.1, "delta-SPH density diffusion coefficient (continuity only)", minimum=0.0),
    "background_pressure": Field("float", 0.0, "background pressure over rho0 c0^2", minimum=0.0, maximum=1.0),
    "laplacian": Field("str", "renormalised", "viscous and conductive operators (sph_core.laplacian): a "
                       "scalar factor exact for |r|^2, a tensor exact for every quadratic, or none",
                       choices=("renormalised", "tensor", "standard")),
    "shifting": Field("str", "none", "particle shifting (sph_core.shifting)", choices=("none", "fickian")),
    "shifting_speed": Field("str", "reference", "velocity U of the shift amplitude A h U dt: fluid.U_ref, or the "
                            "flow's present peak speed max|u| (Sun et al. 2017's U_max)", choices=("reference", "peak")),
    "shifting_factor": Field("float", 4.0, "the factor A of the shift amplitude A h U dt (sph_core.shifting; "
                             "Sun et al. 2017 take 4); for sensitivity studies, not for tuning", minimum=0.0),
    "viscous_stress": Field("str", "full", "the viscous stress of a non-Boussinesq scene: 'full', with the "
                            "compressible part div[eta (grad u^T - 2/3 div u I)] (sph_core.effects.compressible_stress), "
                            "or 'shear', div(eta grad u) alone; a Boussinesq flow is solenoidal, so it has "
                            "the shear part only", choices=("full", "shear")),
    "wall_image": Field("str", "linear", "the fluid fit at each dummy's mirror point (sph_core.effects.walls): "
                        "'linear' MLS and the odd no-slip image, or 'quadratic' MLS and the no-slip image's "
                        "even part s^2 d2u/dn2 from the same fit", choices=("linear", "quadratic")),
    "pressure_gradient": Field("str", "conservative", "pressure-gradient form (sph_core.effects.pressure, "
                               "sph_core.gradient_correction)", choices=("conservative", "corrected")),
}

REFERENCE_SECTION = {
    # keys of the FiPy finite-volume reference (references/); documented in references/scene.py
    "grid": Field("int", 64, "finite-volume cells per side", minimum=4),
    "stretch": Field("float", 0.0, "tanh wall-stretching factor of the FV grid (0: uniform)", minimum=0.0, maximum=4.0),
    "convection": Field("str", "central", "FV convection scheme",
                        choices=("central", "powerlaw", "exponential", "hybrid", "upwind")),
    "max_sweeps": Field("int", 4000, "SIMPLE sweep limit; reaching it gives status 'not_converged'", minimum=1),
    "checkpoint_every": Field("int", 100, "sweeps between checkpoints of the iterate in the output folder (0: none)",
                              minimum=0),
    "tolerance": Field("float", 1e-6, "scaled-residual tolerance of the steady state", minimum=0.0, exclusive_minimum=True),
    "pseudo_dt": Field("float", 2.0, "pseudo-time step in units of L/U_b, U_b = sqrt(Ra Pr) kappa/L (>= 1e29: none)",
                       minimum=0.0, exclusive_minimum=True),
    "algorithm": Field("str", "simplec", "pressure-velocity coupling", choices=("simple", "simplec")),
    "relax_velocity": Field("float", 0.9, "momentum under-relaxation", minimum=0.0, maximum=1.0, exclusive_minimum=True),
    "relax_pressure": Field("float", 1.0, "pressure-correction under-relaxation", minimum=0.0, maximum=1.0, exclusive_minimum=True),
    "relax_temperature": Field("float", 1.0, "energy under-relaxation", minimum=0.0, maximum=1.0, exclusive_minimum=True),
    "solver_transport": Field("str", "lu", "FiPy linear solver for momentum and energy",
                              choices=("lu", "gmres", "bicgstab", "cgs")),
    "solver_pressure": Field("str", "lu", "FiPy linear solver for the pressure correction",
                             choices=("lu", "gmres", "bicgstab", "cgs", "pcg")),
}

SECTIONS: dict[str, dict[str, Field]] = {
    "domain": DOMAIN_SECTION,
    "fluid": FLUID_SECTION,
    "body_force": BODY_FORCE_SECTION,
    "initial": INITIAL_SECTION,
    "run": RUN_SECTION,
    "numerics": NUMERICS_SECTION,
    "reference": REFERENCE_SECTION,
}
