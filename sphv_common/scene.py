"""Read, validate and resolve a scene file (TOML) against :mod:`sphv_common.schema`.

``load_scene(path, overrides)`` returns a plain nested ``dict`` holding every
key with its default filled in, so the resolved scene alone reproduces a run.
``overrides`` are ``KEY=VALUE`` strings with a dotted path into the scene
(``resolution=80``, ``run.t_end=0.5``, ``fluid.properties=sutherland``); a
value is read as a TOML value, or as a bare string if it is not one.
"""
from __future__ import annotations

import copy
import functools
import math
import tomllib
from pathlib import Path
from typing import Any, Iterable

from .errors import SceneError
from .shipped import resolve_scene_path

SCENE_DIR = Path(__file__).resolve().parent.parent / "verification" / "scenes"
"""The shipped scene files (read by both solvers)."""
from .schema import (
    EFFECTS, REQUIRED, SECTIONS, SIDE_SECTION, SIDES, TOP_LEVEL, Field,
)

_TYPE_WORDS = {
    "float": "a number", "int": "an integer", "str": "a string", "bool": "true or false",
    "vec2": "a list of two numbers", "strlist": "a list of strings",
}


def _describe(field: Field) -> str:
    words = _TYPE_WORDS[field.type]
    if field.choices and field.type == "str":
        return "one of " + ", ".join(repr(c) for c in field.choices)
    if field.choices and field.type == "strlist":
        return "a list drawn from " + ", ".join(repr(c) for c in field.choices)
    bounds = []
    if field.minimum is not None:
        bounds.append((">" if field.exclusive_minimum else ">=") + f" {field.minimum:g}")
    if field.maximum is not None:
        bounds.append(f"<= {field.maximum:g}")
    return words + (" " + " and ".join(bounds) if bounds else "")


def _check_value(key: str, field: Field, value: Any) -> Any:
    """Return ``value`` converted to the field's type, or raise SceneError."""
    bad = SceneError(key, f"expected {_describe(field)}, got {value!r}")
    t = field.type
    if t == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad
        value = float(value)
        if not math.isfinite(value):
            raise bad
    elif t == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise bad
    elif t == "str":
        if not isinstance(value, str):
            raise bad
        if field.choices and value not in field.choices:
            raise bad
    elif t == "bool":
        if not isinstance(value, bool):
            raise bad
    elif t == "vec2":
        if (not isinstance(value, (list, tuple)) or len(value) != 2
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value)):
            raise bad
        value = [float(v) for v in value]
        if not all(math.isfinite(v) for v in value):
            raise bad
    elif t == "strlist":
        if not isinstance(value, (list, tuple)) or any(not isinstance(v, str) for v in value):
            raise bad
        if field.choices:
            for v in value:
                if v not in field.choices:
                    raise SceneError(key, f"unknown entry {v!r}; accepted: {', '.join(field.choices)}")
        if len(set(value)) != len(value):
            raise SceneError(key, "an entry is listed twice")
        value = list(value)
    if t in ("float", "int"):
        if field.minimum is not None:
            if value < field.minimum or (field.exclusive_minimum and value == field.minimum):
                raise bad
        if field.maximum is not None and value > field.maximum:
            raise bad
    return value


def _resolve_table(prefix: str, spec: dict[str, Field], given: Any) -> dict:
    if not isinstance(given, dict):
        raise SceneError(prefix.rstrip("."), "expected a table")
    for key in given:
        if key not in spec:
            raise SceneError(prefix + key, "unknown key; accepted: " + ", ".join(spec))
    out = {}
    for key, field in spec.items():
        if key in given:
            out[key] = _check_value(prefix + key, field, given[key])
        elif field.default is REQUIRED:
            raise SceneError(prefix + key, f"missing; expected {_describe(field)}")
        else:
            out[key] = copy.deepcopy(field.default)
    return out


def _resolve_domain(given: Any) -> dict:
    if not isinstance(given, dict):
        raise SceneError("domain", "expected a table")
    plain = {k: v for k, v in given.items() if k not in SIDES}
    out = _resolve_table("domain.", SECTIONS["domain"], plain)
    for side in SIDES:
        out[side] = _resolve_table(f"domain.{side}.", SIDE_SECTION, given.get(side, {}))
        s = out[side]
        if s["thermal"] == "fixed" and s["temperature"] is None:
            raise SceneError(f"domain.{side}.temperature", "missing; a wall with thermal = 'fixed' needs a number")
        if s["kind"] == "periodic" and s["thermal"] != "none":
            raise SceneError(f"domain.{side}.thermal", "a periodic side takes no thermal condition; accepted: 'none'")
    for a, b in (("left", "right"), ("bottom", "top")):
        if (out[a]["kind"] == "periodic") != (out[b]["kind"] == "periodic"):
            raise SceneError(f"domain.{b}.kind", f"periodic sides come in pairs: set {a} and {b} both to 'periodic'")
    if min(out["size"]) <= 0.0:
        raise SceneError("domain.size", f"expected two numbers > 0, got {out['size']!r}")
    return out


def _check_effects(scene: dict) -> None:
    """An effect that needs a field the scene lacks is an error naming that field."""
    eff = set(scene["effects"])
    fluid, dom = scene["fluid"], scene["domain"]
    walls = [s for s in SIDES if dom[s]["kind"] == "wall"]
    thermal_effects = {"conduction", "fixed_temperature_walls", "adiabatic_walls",
                       "buoyancy_boussinesq", "buoyancy_nonboussinesq"}
    if eff & {"buoyancy_boussinesq", "buoyancy_nonboussinesq"}:
        for key in ("Ra", "Pr"):
            if fluid[key] is None:
                raise SceneError(f"fluid.{key}", "missing; buoyancy needs fluid.Ra and fluid.Pr")
        if scene["body_force"]["g"] == [0.0, 0.0]:
            raise SceneError("body_force.g", "buoyancy needs a non-zero gravity direction")
    if "viscosity" in eff and fluid["Re"] is None and fluid["Ra"] is None:
        raise SceneError("fluid.Re", "missing; effect 'viscosity' needs fluid.Re (or fluid.Ra with fluid.Pr)")
    if "conduction" in eff:
        have = fluid["Pe"] is not None or (fluid["Pr"] is not None and (fluid["Re"] or fluid["Ra"]))
        if not have:
            raise SceneError("fluid.Pr", "missing; effect 'conduction' needs fluid.Pe, or fluid.Pr with fluid.Re or fluid.Ra")
    if "buoyancy_nonboussinesq" in eff:
        eps = fluid["epsilon"]
        if eps is None or not 0.0 < eps < 1.0:
            raise SceneError("fluid.epsilon", ("missing; " if eps is None else f"got {eps!r}; ")
                             + "effect 'buoyancy_nonboussinesq' needs a number in (0, 1) (T_h > T_c > 0 K)")
        temps = [(f"domain.{s}.temperature", dom[s]["temperature"]) for s in walls if dom[s]["thermal"] == "fixed"]
        temps.append(("initial.temperature", scene["initial"]["temperature"]))
        if fluid["properties"] == "coolprop":
            lo, hi = _coolprop_gas_range(fluid["p0"])
            t_lo, t_hi = fluid["T0"] * (1.0 - eps), fluid["T0"] * (1.0 + eps)
            if t_lo <= lo or t_hi >= hi:
                raise SceneError("fluid.T0", f"T0 (1 -+ epsilon) = {t_lo:.6g}-{t_hi:.6g} K leaves CoolProp's range for "
                                             f"air as a gas at p0 = {fluid['p0']:.6g} Pa; accepted: {lo:.6g} K < T < {hi:.6g} K")
        for key, theta in temps:
            if theta is not None and 1.0 + 2.0 * eps * theta <= 0.0:
                raise SceneError(key, f"theta = {theta!r} gives T = T0 (1 + 2 epsilon theta) <= 0 K at epsilon = "
                                      f"{eps!r}; accepted: theta > {-0.5 / eps:.6g}")
    if scene["numerics"]["density_weights"] != "mass" and "buoyancy_nonboussinesq" not in eff:
        raise SceneError("numerics.density_weights", f"{scene['numerics']['density_weights']!r} needs effect "
                         "'buoyancy_nonboussinesq' (at one rest density it is the mass form); accepted here: 'mass'")
    if "buoyancy_boussinesq" in eff and "buoyancy_nonboussinesq" in eff:
        raise SceneError("effects", "choose one of 'buoyancy_boussinesq' and 'buoyancy_nonboussinesq'")
    if fluid["properties"] != "constant" and "variable_properties" not in eff:
        raise SceneError("effects", f"fluid.properties = {fluid['properties']!r} needs effect 'variable_properties'")
    if "body_force" in eff and scene["body_force"]["g"] == [0.0, 0.0]:
        raise SceneError("body_force.g", "effect 'body_force' needs a non-zero vector")
    if eff & {"no_slip_walls"} and not walls:
        raise SceneError("effects", "effect 'no_slip_walls' needs at least one side of kind 'wall'")
    for effect, thermal in (("fixed_temperature_walls", "fixed"), ("adiabatic_walls", "adiabatic")):
        sides = [s for s in walls if dom[s]["thermal"] == thermal]
        if effect in eff and not sides:
            raise SceneError("effects", f"effect {effect!r} needs a wall side with thermal = {thermal!r}")
        if sides and effect not in eff:
            raise SceneError(f"domain.{sides[0]}.thermal", f"thermal = {thermal!r} needs effect {effect!r}")
    uses_T = bool(eff & thermal_effects)
    if not uses_T:
        for s in walls:
            if dom[s]["thermal"] != "none":
                raise SceneError(f"domain.{s}.thermal", "the scene has no thermal effect; accepted: 'none'")
    if walls and eff & {"pressure", "viscosity"} and "no_slip_walls" not in eff:
        raise SceneError("effects", "a moving fluid with wall sides needs effect 'no_slip_walls'")


@functools.lru_cache(maxsize=8)
def _coolprop_gas_range(p0: float) -> tuple[float, float]:
    """The temperatures [K] over which CoolProp's air is a gas at p0: from its dew point at p0 (below it the
    low-Mach ideal-gas model does not apply, and CoolProp returns the liquid's properties) to its ``Tmax``."""
    from CoolProp.CoolProp import PropsSI

    return float(PropsSI("T", "P", p0, "Q", 1, "Air")), float(PropsSI("Tmax", "Air"))


def parse_override(text: str) -> tuple[list[str], Any]:
    """Split ``KEY=VALUE`` into a dotted path and a TOML-parsed value."""
    if "=" not in text:
        raise SceneError(text, "a --set value must read KEY=VALUE, e.g. run.t_end=0.5")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key or any(not part for part in key.split(".")):
        raise SceneError(key or text, "a --set key is a dotted path such as fluid.Ra")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return key.split("."), value


def apply_overrides(raw: dict, overrides: Iterable[str]) -> dict:
    """Return a copy of the raw scene table with each ``KEY=VALUE`` applied."""
    out = copy.deepcopy(raw)
    for text in overrides or ():
        path, value = parse_override(text)
        node = out
        for i, part in enumerate(path[:-1]):
            nxt = node.setdefault(part, {})
            if not isinstance(nxt, dict):
                raise SceneError(".".join(path[: i + 1]), "is a value, not a table")
            node = nxt
        node[path[-1]] = value
    return out


def resolve_scene(raw: dict) -> dict:
    """Validate a raw scene table and fill in every default."""
    if not isinstance(raw, dict):
        raise SceneError("", "a scene is a TOML table")
    known = set(TOP_LEVEL) | set(SECTIONS)
    for key in raw:
        if key not in known:
            raise SceneError(key, "unknown key; accepted: " + ", ".join(sorted(known)))
    top = {k: v for k, v in raw.items() if k in TOP_LEVEL}
    scene = _resolve_table("", TOP_LEVEL, top)
    for name, spec in SECTIONS.items():
        if name == "domain":
            scene[name] = _resolve_domain(raw.get(name, {}))
        else:
            scene[name] = _resolve_table(name + ".", spec, raw.get(name, {}))
    _check_effects(scene)
    run = scene["run"]
    if run["average_window"] > 0 and run["diagnostics_every"] <= 0:
        raise SceneError("run.average_window", "averaging samples every run.diagnostics_every: set that > 0, "
                         "or run.average_window = 0")
    return scene


def load_scene(path: str | Path, overrides: Iterable[str] = ()) -> dict:
    """Read a scene file, apply ``--set`` overrides, validate and resolve it."""
    path = resolve_scene_path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise SceneError(str(path), "no such scene file") from None
    except OSError as err:
        raise SceneError(str(path), f"cannot read the scene file ({err.strerror})") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise SceneError(str(path), f"not valid TOML ({err})") from None
    return resolve_scene(apply_overrides(raw, overrides))


def check_cavity_walls(scene: dict) -> None:
    """SceneError unless a ``case = "cavity"`` scene that is to be run for its metrics has two fixed walls
    at different temperatures: its Nusselt numbers are wall heats over the walls' temperature difference,
    and without one they would divide by zero after the run. Called by the commands that run a scene for
    its metrics (``sphv run``, ``sphv reference``, the suites), not by :func:`load_scene`: an isothermal
    cavity is a sound scene to build a simulation of (a rest state, a test). A side with thermal = 'none'
    is refused by the solver, naming that side."""
    if scene.get("case") != "cavity":
        return
    dom = scene["domain"]
    walls = [s for s in SIDES if dom[s]["kind"] == "wall"]
    fixed = {dom[s]["temperature"] for s in walls if dom[s]["thermal"] == "fixed"}
    conditioned = all(dom[s]["thermal"] in ("fixed", "adiabatic") for s in walls)
    if fixed and len(fixed) < 2 and conditioned:
        side = next(s for s in walls if dom[s]["thermal"] == "fixed")
        raise SceneError(f"domain.{side}.temperature",
                         f"every fixed-temperature wall is at theta = {fixed.pop()!r}, and a cavity's Nusselt numbers "
                         "are wall heats over the walls' temperature difference; accepted: two fixed walls at "
                         "different temperatures")


__all__ = ["load_scene", "check_cavity_walls", "resolve_scene", "apply_overrides", "parse_override", "SceneError", "EFFECTS"]

