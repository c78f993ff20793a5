r"""Real-gas checks of a cavity scene with CoolProp (air): does the ideal gas hold, do constant properties hold.

A scene's temperatures: ``T = T0 (1 + 2 epsilon theta)`` (``sphv_common.schema``), so with its fixed walls
at theta_h and theta_c (+-1/2 in the shipped cavities) the fluid spans
[T_c, T_h] = [T0 (1 + 2 eps theta_c), T0 (1 + 2 eps theta_h)], i.e. T0 -+ dT/2 with dT = 2 eps T0, at the
pressure p0. Each check is a number, a bound, and whether the number is within it
(CoolProp ``PropsSI``, fluid "Air", evaluated on ``SAMPLES`` temperatures across the range):

* ``ideal_gas_Z`` -- max |Z - 1| over the range, Z = p/(rho R T). Bound 1 % (issue #10's bound). A uniform
  Z != 1 cancels in the dimensionless problem (it sees rho/rho0 only); its variation enters as the next check.
* ``beta`` -- |beta(T0) T0 - 1|, beta = -(1/rho)(d rho/d T)_p real air's expansion coefficient against the
  ideal gas's 1/T0. Ra = g beta dT L^3/(nu kappa) is proportional to beta, so this is the relative error of
  the Ra a scene computes with 1/T0. Bound: delta_beta = L / max_q |d ln q/d ln Ra|, the beta error that
  moves the most Ra-sensitive metric by L (``verification.regime_map``, measured with FiPy).
* ``mu_variation``, ``k_variation``, ``cp_variation``, ``Pr_variation`` -- (max - min)/value(T0) of real
  air's viscosity, conductivity, isobaric heat capacity and Prandtl number over the range: whether constant
  properties hold. Bound: delta_prop, the variation of Sutherland's mu and k across the cavity that moves the
  most sensitive metric by L (``verification.regime_map``, low-Mach Sutherland against low-Mach constant
  properties). c_p enters the diffusivity k/(rho c_p) as k does, and Pr = mu c_p/k combines them, so the
  same bound is taken for both (no study isolates them).
* ``law_mu``, ``law_k`` -- max |mu*_law(T)/mu*_air(T) - 1| (and k*) over the range, mu* = mu(T)/mu(T0): the
  scene's property law (``sphv_common.properties``: constant mu* = 1; Sutherland, with k* = mu*; CoolProp)
  against real air. Same bound delta_prop. Sutherland's law is quoted accurate to about 2 % for air over
  a wide range (White, Viscous Fluid Flow, 3rd ed. 2006, Table 1-2: within 2 % over 170-1900 K).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from sphv_common.errors import SceneError

CHECKS = ("ideal_gas_Z", "beta", "mu_variation", "k_variation", "cp_variation", "Pr_variation", "law_mu", "law_k")
SAMPLES = 201
Z_BOUND = 0.01
Z_SOURCE = ("issue #10's bound on |Z - 1|; a uniform Z != 1 cancels in rho/rho0, so it bounds the absolute "
            "density and p_th in Pa rather than the flow")

WHAT = {
    "ideal_gas_Z": "max |Z - 1| of air over [T_c, T_h] at p0 (ideal-gas equation of state)",
    "beta": "|beta T0 - 1|: real air's expansion coefficient at T0 against the ideal gas's 1/T0",
    "mu_variation": "(max - min)/mu(T0) of air's viscosity over [T_c, T_h]",
    "k_variation": "(max - min)/k(T0) of air's conductivity over [T_c, T_h]",
    "cp_variation": "(max - min)/c_p(T0) of air's isobaric heat capacity over [T_c, T_h]",
    "Pr_variation": "(max - min)/Pr(T0) of air's Prandtl number over [T_c, T_h]",
    "law_mu": "max |mu*_law / mu*_air - 1| over [T_c, T_h], mu* = mu(T)/mu(T0): the scene's law against air",
    "law_k": "max |k*_law / k*_air - 1| over [T_c, T_h], k* = k(T)/k(T0): the scene's law against air",
}


@dataclass
class Bounds:
    """The bounds of the checks at one level L, with where each comes from."""
    level: float
    beta: float
    beta_source: str
    properties: float
    properties_source: str


@dataclass
class Check:
    name: str
    value: float
    bound: float
    bound_source: str
    within: bool
    what: str

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass
class State:
    """The scene's gas state: T0, p0, epsilon and the temperature range it spans."""
    T0: float
    p0: float
    epsilon: float
    T_cold: float
    T_hot: float
    law: str

    @property
    def dT(self) -> float:
        return self.T_hot - self.T_cold


def bounds_from(regime: dict, level: float) -> Bounds:
    """The bounds at ``level`` from a regime result (``verification.regime_map.evaluate``) or thresholds record."""
    key = f"{level:g}"
    ra, prop = regime.get("ra_sensitivity") or {}, (regime.get("property_effect") or {}).get("bound", {})
    beta, pb = (ra.get("beta_bound") or {}).get(key), prop.get(key) or {}
    if beta is None or pb.get("variation") is None:
        raise SceneError("level", f"the regime study {regime.get('id')!r} measured no bound at level {key}")
    where = f"{regime.get('id')}, FiPy at Ra {regime.get('Ra'):g} on a {regime.get('grid')} grid"
    return Bounds(
        level=level, beta=beta,
        beta_source=f"a beta (hence Ra) error of this size moves {ra['metric']} by {100 * level:g} % "
                    f"(d ln {ra['metric']}/d ln Ra = {ra['slope'][ra['metric']]:.3f}; {where})",
        properties=pb["variation"],
        properties_source=f"Sutherland's mu and k varying this much across the cavity (epsilon "
                          f"{pb['epsilon']:.4g}) move {pb['metric']} by {100 * level:g} % against constant "
                          f"properties ({where})")


def state_of(scene: dict) -> State:
    """The gas state of a resolved cavity scene; ``SceneError`` naming the key when it has none or CoolProp can't."""
    from CoolProp.CoolProp import PropsSI

    fluid = scene["fluid"]
    eps = fluid.get("epsilon")
    if eps is None:
        raise SceneError("fluid.epsilon", "missing; the real-gas checks need the temperature difference, "
                                          "epsilon = dT/(2 T0) = (T_h - T_c)/(T_h + T_c)")
    walls = [scene["domain"][s]["temperature"] for s in ("left", "right", "bottom", "top")
             if scene["domain"][s]["kind"] == "wall" and scene["domain"][s]["thermal"] == "fixed"]
    if len(walls) < 2:
        raise SceneError("domain", "the real-gas checks need two walls with thermal = 'fixed'")
    T0, p0 = float(fluid["T0"]), float(fluid["p0"])
    t_cold, t_hot = T0 * (1 + 2 * eps * min(walls)), T0 * (1 + 2 * eps * max(walls))
    t_min, t_max = PropsSI("Tmin", "Air"), PropsSI("Tmax", "Air")
    if t_cold <= t_min:
        raise SceneError("fluid.epsilon", f"{eps:g} puts the cold wall at {t_cold:.4g} K, below CoolProp's air "
                                          f"({t_min:.4g} K); accepted: epsilon < {(1 - t_min / T0):.4g} at T0 "
                                          f"{T0:g} K")
    if t_hot >= t_max:
        raise SceneError("fluid.T0", f"{T0:g} K with epsilon {eps:g} puts the hot wall at {t_hot:.4g} K, above "
                                     f"CoolProp's air ({t_max:.4g} K)")
    return State(T0=T0, p0=p0, epsilon=float(eps), T_cold=t_cold, T_hot=t_hot, law=fluid["properties"])


def _air(state: State):
    from CoolProp.CoolProp import PropsSI

    T = np.linspace(state.T_cold, state.T_hot, SAMPLES)
    p = np.full_like(T, state.p0)
    try:
        props = {q: np.asarray(PropsSI(q, "T", T, "P", p, "Air")) for q in ("Z", "V", "L", "C", "Prandtl")}
        at0 = {q: float(PropsSI(q, "T", state.T0, "P", state.p0, "Air")) for q in ("V", "L", "C", "Prandtl")}
        beta = float(PropsSI("isobaric_expansion_coefficient", "T", state.T0, "P", state.p0, "Air"))
    except ValueError as err:
        raise SceneError("fluid.p0", f"CoolProp cannot evaluate air at {state.p0:g} Pa over "
                                     f"{state.T_cold:.4g}-{state.T_hot:.4g} K ({str(err).splitlines()[0]})") from None
    if not all(np.all(np.isfinite(v)) for v in props.values()):
        raise SceneError("fluid.p0", f"CoolProp gives no single-phase air at {state.p0:g} Pa over "
                                     f"{state.T_cold:.4g}-{state.T_hot:.4g} K")
    return T, props, at0, beta


def run_checks(state: State, bounds: Bounds) -> list[Check]:
    """Every check of the module docstring for one gas state, against ``bounds``."""
    from sphv_common.properties import PropertyLaw

    T, air, at0, beta = _air(state)
    span = {q: float((air[q].max() - air[q].min()) / at0[q]) for q in ("V", "L", "C", "Prandtl")}
    law = PropertyLaw(state.law, state.T0, state.p0, t_range=(state.T_cold, state.T_hot))
    mu_law, k_law = law.mu(T / state.T0), law.k(T / state.T0)
    values = {
        "ideal_gas_Z": (float(np.max(np.abs(air["Z"] - 1.0))), Z_BOUND, Z_SOURCE),
        "beta": (abs(beta * state.T0 - 1.0), bounds.beta, bounds.beta_source),
        "mu_variation": (span["V"], bounds.properties, bounds.properties_source),
        "k_variation": (span["L"], bounds.properties, bounds.properties_source),
        "cp_variation": (span["C"], bounds.properties, bounds.properties_source),
        "Pr_variation": (span["Prandtl"], bounds.properties, bounds.properties_source),
        "law_mu": (float(np.max(np.abs(mu_law / (air["V"] / at0["V"]) - 1.0))), bounds.properties,
                   bounds.properties_source),
        "law_k": (float(np.max(np.abs(k_law / (air["L"] / at0["L"]) - 1.0))), bounds.properties,
                  bounds.properties_source),
    }
    return [Check(name, v, b, src, v <= b, WHAT[name]) for name, (v, b, src) in values.items()]


def study_rows(study, regime: dict) -> dict:
    """The checks of a ``[[real_gas]]`` study (``verification.suite_studies``) with the bounds of ``regime``."""
    from sphv_common.scene import load_scene

    scene = load_scene(study.scene, study.overrides)
    state = state_of(scene)
    checks = run_checks(state, bounds_from(regime, study.level))
    return {"id": study.id, "title": study.title, "scene": scene["name"], "overrides": study.overrides,
            "state": asdict(state), "level": study.level, "checks": [c.as_dict() for c in checks]}
