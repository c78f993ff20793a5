"""``sphv advise SCENE [--set KEY=VALUE ...] [--tolerance 0.01] [--thresholds FILE] [--json]``.

Says which effects and which property law a buoyant scene's parameters call for, with the numbers
behind it -- the report's findings applied to one scene:

1. **Boussinesq or not.** The scene's epsilon = (T_h - T_c)/(T_h + T_c) = dT/(2 T0) (Ga = 2 epsilon;
   ``sphv_common.schema``) against the thresholds of the committed regime map
   (``verification/records/regimes/*.json``, written by ``python -m verification.thresholds --write``;
   the one whose Ra is nearest the scene's): the epsilon at which the FiPy Boussinesq solution departs by
   ``--tolerance`` (1 % by default; 2 % and 5 % are measured too) from the low-Mach one *with constant
   properties*, i.e. the density effect alone, in any of nu_hot, u_max, v_max and p_th/p0. Past the
   smallest of them the scene needs ``buoyancy_nonboussinesq``; below all of them Boussinesq suffices.
2. **Properties.** The CoolProp checks (``verification.coolprop_checks``) of air over the scene's
   [T_c, T_h] at p0, against the bounds the same map measured: mu or k varying by more than the variation
   that moves the flow by the tolerance -> ``variable_properties``, with ``fluid.properties =
   'sutherland'`` when Sutherland's law (k = mu c_p/Pr) stays within that bound of real air, else
   ``'coolprop'``. The FiPy reference's Boussinesq mode takes constant properties only, so variable
   properties come with ``buoyancy_nonboussinesq``.
3. **Real gas.** |Z - 1|, beta T0 - 1 and the variation of c_p (constant in every law of this code) are
   reported with a warning where they exceed their bounds: no effect of this code models them.

How a scene states its temperatures: ``fluid.epsilon`` and ``fluid.T0`` (the mean of the wall
temperatures, T = T0 (1 + 2 epsilon theta) with the walls at theta = -+1/2). A Boussinesq scene need not
state epsilon (its buoyancy is set by Ra alone); then the regime cannot be judged and the advice says
so -- give ``--set fluid.epsilon=dT/(2 T0)`` (e.g. 0.05 for dT = 60 K at T0 = 600 K). A scene without
buoyancy has nothing to advise. Bad input (a scene key, an out-of-range epsilon, a tolerance the map has
no threshold for, a missing or damaged thresholds file) is one line naming the key, exit 2.
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, replace
from pathlib import Path

from sphv_common.errors import SceneError

from . import coolprop_checks, regime_map, thresholds

BUOYANCY = ("buoyancy_boussinesq", "buoyancy_nonboussinesq")
RA_FACTOR = 3.0
"""A scene whose Ra differs from the map's by more than this factor is told the thresholds are extrapolated."""


def _regime(regime: dict, eps: float | None, level: float) -> dict:
    """Each metric's threshold at ``level`` (constant properties) and where the scene's epsilon stands."""
    key = f"{level:g}"
    rows = []
    for m, by in regime["thresholds"]["constant"].items():
        t = by[key]
        row = {"metric": m, "threshold": t["epsilon"], "kind": t["kind"], "threshold_text": thresholds.threshold_text(t)}
        if eps is not None:
            past = t["kind"] == "below" or (t["kind"] == "interpolated" and eps >= t["epsilon"])
            unknown = t["kind"] == "above" and eps > t["epsilon"]
            row["status"] = "unknown (beyond the sweep)" if unknown else ("past" if past else "below")
            row["deviation"], row["deviation_how"] = regime_map.deviation_at(
                regime["epsilons"], regime["deviation"]["constant"][m], eps)
        rows.append(row)
    finite = [r for r in rows if r["kind"] in ("interpolated", "below")]
    first = min(finite, key=lambda r: r["threshold"]) if finite else None
    needed = None if eps is None else any(r.get("status") == "past" for r in rows)
    return {"level": level, "metrics": rows, "most_sensitive": first["metric"] if first else None,
            "threshold": first["threshold"] if first else None, "needs_nonboussinesq": needed}


def _law_for(state, bounds) -> tuple[str, list]:
    """'sutherland' when Sutherland's law stays within the bounds of real air over the range, else 'coolprop'."""
    checks = {c.name: c for c in coolprop_checks.run_checks(replace(state, law="sutherland"), bounds)}
    misses = [c for c in (checks["law_mu"], checks["law_k"]) if not c.within]
    return ("coolprop" if misses else "sutherland"), misses


def advise(scene: dict, level: float = 0.01, record_path: str | None = None) -> dict:
    """The advice for a resolved scene, as a dict (the ``--json`` output)."""
    eff = set(scene["effects"])
    fluid = scene["fluid"]
    out = {"scene": scene["name"], "effects": scene["effects"], "properties": fluid["properties"], "level": level,
           "advice": [], "warnings": []}
    buoy = [e for e in BUOYANCY if e in eff]
    if not buoy:
        out["summary"] = "no buoyancy effect: the Boussinesq question and the gas checks do not arise"
        return out
    if record_path:
        rec, path = thresholds.load(record_path), Path(record_path)
    else:
        rec, path = thresholds.nearest(fluid["Ra"])
    regime = rec["regime"]
    if f"{level:g}" not in {f"{v:g}" for v in regime["levels"]}:
        raise SceneError("--tolerance", f"expected one of the measured levels "
                                        f"{', '.join(f'{v:g}' for v in regime['levels'])}, got {level:g}")
    out["record"] = {"path": str(path), **{k: rec["provenance"][k] for k in ("command", "code_version", "grid")},
                     "Ra": regime["Ra"], "Pr": regime["Pr"], "T0": regime["T0"]}
    eps = fluid.get("epsilon")
    out["Ra"], out["epsilon"] = fluid["Ra"], eps
    out["Ga"] = None if eps is None else 2 * eps
    if scene["case"] != "cavity" or scene["domain"]["size"] != [1.0, 1.0]:
        out["warnings"].append(f"the thresholds were measured in the square cavity; this scene is case "
                               f"{scene['case']!r} of size {scene['domain']['size']}: they are indicative only")
    ratio = fluid["Ra"] / regime["Ra"]
    if not (1 / RA_FACTOR <= ratio <= RA_FACTOR):
        out["warnings"].append(f"the thresholds were measured at Ra {regime['Ra']:g}; this scene has Ra "
                               f"{fluid['Ra']:g}: they are indicative only (how they change with Ra is not measured)")
    out["regime"] = _regime(regime, eps, level)
    if eps is None:
        out["summary"] = ("the scene states no temperature difference (fluid.epsilon): the regime cannot be judged; "
                          "give --set fluid.epsilon=dT/(2 T0)")
        out["advice"].append({"effect": buoy[0], "action": "undetermined",
                              "why": f"Boussinesq holds to {100 * level:g} % below epsilon "
                                     f"{out['regime']['threshold']:.3g} ({out['regime']['most_sensitive']}); "
                                     "the scene does not say whether it is below"})
        return out
    state = coolprop_checks.state_of(scene)
    bounds = coolprop_checks.bounds_from(regime, level)
    checks = {c.name: c for c in coolprop_checks.run_checks(state, bounds)}
    out["state"] = {**asdict(state), "dT": state.dT}
    out["real_gas"] = [c.as_dict() for c in checks.values()]
    _buoyancy_advice(out, buoy[0], level)
    _property_advice(out, state, bounds, checks, buoy[0])
    for name, text in (("ideal_gas_Z", "the ideal-gas equation of state is off by more than its bound: no effect "
                                        "of this code models a real gas"),
                       ("beta", "Ra computed with beta = 1/T0 is off by more than the bound: state Ra with real "
                                "air's beta"),
                       ("cp_variation", "c_p varies more than the bound, and every property law of this code holds "
                                        "c_p constant: expect errors of the tolerance's order or more")):
        c = checks[name]
        if not c.within:
            out["warnings"].append(f"{name} {100 * c.value:.3g} % > {100 * c.bound:.3g} %: {text}")
    out["summary"] = _summary(out["advice"], buoy[0], fluid["properties"])
    return out


def _summary(advice: list, current: str, law: str) -> str:
    needs = [a for a in advice if a["action"] in ("switch", "add")]
    if needs:
        return "needs " + "; ".join(a["effect"] + (f" with fluid.properties = '{a['law']}'" if a.get("law") else "")
                                    + (f" instead of {a['instead_of']}" if a.get("instead_of") else "") for a in needs)
    simpler = [a for a in advice if a["action"] == "simplify"]
    if simpler:
        return "over-modelled: " + "; ".join(f"{a['effect']} would do instead of {a['instead_of']}" for a in simpler)
    if current == "buoyancy_boussinesq" and law == "constant":
        return "Boussinesq with constant properties suffices"
    return "the scene has the effects it needs, and none it could drop"


def _buoyancy_advice(out: dict, current: str, level: float) -> None:
    reg, eps = out["regime"], out["epsilon"]
    past = [r for r in reg["metrics"] if r["status"] == "past"]
    if reg["needs_nonboussinesq"]:
        why = (f"epsilon {eps:g} (Ga {2 * eps:g}) is past the {100 * level:g} % threshold of "
               + ", ".join(f"{r['metric']} ({r['threshold_text']})" for r in past)
               + "; the Boussinesq solution is off there by about "
               + ", ".join(f"{100 * r['deviation']:.2g} % in {r['metric']}" for r in past if r["deviation"] is not None))
        action = "switch" if current == "buoyancy_boussinesq" else "keep"
    else:
        why = (f"epsilon {eps:g} (Ga {2 * eps:g}) is below every {100 * level:g} % threshold (the smallest: "
               f"{reg['most_sensitive']} at epsilon {reg['threshold']:.3g}); the density effect is about "
               + ", ".join(f"{100 * r['deviation']:.2g} % in {r['metric']}" for r in reg["metrics"]
                           if r.get("deviation") is not None))
        action = "keep" if current == "buoyancy_boussinesq" else "simplify"
    out["advice"].append({"effect": "buoyancy_nonboussinesq" if reg["needs_nonboussinesq"] else "buoyancy_boussinesq",
                          "action": action, "instead_of": current if action in ("switch", "simplify") else None,
                          "why": why})


def _property_advice(out: dict, state, bounds, checks: dict, current: str) -> None:
    varying = [c for c in (checks["mu_variation"], checks["k_variation"]) if not c.within]
    law = out["properties"]
    span = ", ".join(f"{c.name.split('_')[0]} {100 * c.value:.3g} %" for c in (checks["mu_variation"],
                                                                               checks["k_variation"]))
    bound = f"{100 * bounds.properties:.3g} %, the variation that moves the flow by {100 * bounds.level:g} %"
    if varying:
        best, misses = _law_for(state, bounds)
        why = (f"over {state.T_cold:.4g}-{state.T_hot:.4g} K air's {span} vary by more than {bound}; "
               + ("Sutherland's law stays within it of real air" if best == "sutherland" else
                  "Sutherland's law misses real air by " + ", ".join(f"{100 * c.value:.3g} % in {c.name[4:]}"
                                                                      for c in misses)))
        if law == "constant":
            action = "add"
        elif law == "sutherland" and best == "coolprop":
            action = "switch"
        else:
            action, best = "keep", law
        out["advice"].append({"effect": "variable_properties", "action": action, "law": best if action != "keep"
                              else None, "why": why})
        if current == "buoyancy_boussinesq" and not out["regime"]["needs_nonboussinesq"]:
            out["advice"].append({"effect": "buoyancy_nonboussinesq", "action": "switch", "instead_of": current,
                                  "why": "variable properties come with the non-Boussinesq effect (the FiPy "
                                         "reference's Boussinesq mode takes constant properties only)"})
    else:
        why = f"over {state.T_cold:.4g}-{state.T_hot:.4g} K air's {span} vary by less than {bound}"
        simpler = law != "constant"
        out["advice"].append({"effect": "constant properties" if simpler else "variable_properties",
                              "action": "simplify" if simpler else "not needed", "law": None,
                              "instead_of": f"variable_properties (fluid.properties = '{law}')" if simpler else None,
                              "why": why + "; constant properties suffice"})


def _lines(a: dict) -> list[str]:
    lines = [f"scene {a['scene']}: effects {', '.join(a['effects'])}; fluid.properties = '{a['properties']}'"]
    if "record" not in a:
        return lines + [a["summary"]]
    r = a["record"]
    eps = a["epsilon"]
    state = a.get("state")
    lines.append(f"  Ra {a['Ra']:g}, epsilon {eps if eps is None else f'{eps:g}'}"
                 + (f" (Ga {a['Ga']:g}): T0 {state['T0']:g} K, p0 {state['p0']:g} Pa, T_c {state['T_cold']:.4g} K, "
                    f"T_h {state['T_hot']:.4g} K, dT {state['dT']:.4g} K" if state else ""))
    lines.append(f"regime map: FiPy low Mach against Boussinesq at Ra {r['Ra']:g}, Pr {r['Pr']:g}, grid {r['grid']} "
                 f"({r['path']}, {r['code_version']})")
    lines.append(f"  epsilon at which Boussinesq departs by {100 * a['level']:g} % (constant properties):")
    for m in a["regime"]["metrics"]:
        tail = ""
        if "status" in m:
            dev = "" if m["deviation"] is None else f", about {100 * m['deviation']:.2g} % at this epsilon ({m['deviation_how']})"
            tail = f"  -> {m['status']}{dev}"
        lines.append(f"    {m['metric']:<11} {m['threshold_text']:>8}{tail}")
    if a.get("real_gas"):
        lines.append(f"real gas (CoolProp air), bounds at {100 * a['level']:g} %:")
        for c in a["real_gas"]:
            lines.append(f"    {c['name']:<13} {100 * c['value']:8.3g} %  bound {100 * c['bound']:6.3g} %  "
                         f"{'within' if c['within'] else 'EXCEEDS'}")
    lines.append("advice:")
    for adv in a["advice"]:
        what = adv["effect"] + (f" (fluid.properties = '{adv['law']}')" if adv.get("law") else "")
        if adv.get("instead_of"):
            what += f" instead of {adv['instead_of']}"
        lines.append(f"  {adv['action'].upper():<10} {what}: {adv['why']}")
    for w in a["warnings"]:
        lines.append(f"  WARNING    {w}")
    lines.append(f"verdict: {a['summary']}")
    return lines


def main(args) -> int:
    from sphv_common.scene import load_scene

    if not (isinstance(args.tolerance, float) and math.isfinite(args.tolerance) and 0 < args.tolerance < 1):
        raise SceneError("--tolerance", f"expected a number in (0, 1), got {args.tolerance!r}")
    scene = load_scene(args.scene, args.overrides)
    result = advise(scene, level=args.tolerance, record_path=args.thresholds)
    print(json.dumps(result, indent=1) if args.json else "\n".join(_lines(result)))
    return 0
