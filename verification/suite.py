"""``sphv verify`` (``make verify``): the analytic verification suite and its gates.

Until the full harness lands (ROADMAP item 2), the suite is the SPH core's
analytic cases with the goals of issue #2 as gates. Each case runs the shipped
scene through ``sph_core.run``; each gate compares one metric with its goal.
Writes ``reports/analytic.md`` (the table) and ``reports/summary.json``
(every gate, pass or fail), prints the table, and exits 1 if a gate fails.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from sphv_common.atomic import write_atomic, write_json_atomic
from sphv_common.provenance import code_version
from sphv_common.scene import SCENE_DIR as SCENES, load_scene

from . import metrics


# (scene, overrides, metric, goal, where the goal comes from)
GATES = [
    ("conduction", ["resolution=80"], "l2_rel_error", 0.01, "issue #2 must-show 1"),
    ("taylor_green", ["resolution=50"], "decay_rel_error", 0.02, "issue #2 must-show 2"),
    ("taylor_green", ["resolution=100"], "decay_rel_error", 0.01, "issue #2 must-show 2"),
    ("poiseuille", ["resolution=40"], "centerline_rel_error", 0.01, "issue #2 must-show 3"),
    ("hydrostatic", ["resolution=40"], "max_speed_over_c0", 1e-3, "issue #2 must-show 4"),
    ("hydrostatic", ["resolution=40"], "particles_escaped", 0, "issue #2 must-show 4"),
]
ORDER_STUDY = ("conduction", [20, 40, 80], "l2_rel_error", 1.5, "issue #2 must-show 1")


def _run(name, overrides, threads, cache):
    key = (name, tuple(overrides))
    if key not in cache:
        from sph_core import run
        scene = load_scene(SCENES / f"{name}.toml", overrides)
        t0 = time.perf_counter()
        outcome = run(scene, threads=threads)
        res = outcome.result
        res["metrics"] = metrics.compute(scene, outcome.fields, res)
        res["total_s"] = time.perf_counter() - t0
        cache[key] = res
        print(f"  ran {name} {' '.join(overrides)}: status {res['status']}, {res['total_s']:.1f} s", flush=True)
    return cache[key]


def main(args) -> int:
    cache: dict = {}
    gates = []
    print("sphv verify: analytic cases of the SPH core")
    for name, overrides, metric, goal, source in GATES:
        res = _run(name, overrides, args.threads, cache)
        value = res["metrics"][metric]
        ok = res["status"] == "ok" and value <= goal
        gates.append({"case": name, "settings": " ".join(overrides), "metric": metric, "value": value,
                      "goal": f"<= {goal:g}", "source": source, "passed": bool(ok),
                      "wall_time_s": res["wall_time_s"], "particles": res["particles"], "status": res["status"],
                      "metrics": res["metrics"]})
    name, levels, metric, goal, source = ORDER_STUDY
    errs = [_run(name, [f"resolution={r}"], args.threads, cache)["metrics"][metric] for r in levels]
    order = float(np.polyfit(np.log([1.0 / r for r in levels]), np.log(errs), 1)[0])
    gates.append({"case": name, "settings": "resolution=" + "/".join(map(str, levels)),
                  "metric": f"observed order of {metric}", "value": order, "goal": f">= {goal:g}",
                  "source": source, "passed": order >= goal, "errors": errs})

    lines = ["# Analytic verification of the SPH core", "",
             f"code version `{code_version()}`; command `sphv verify`", "",
             "| case | settings | metric | value | goal | result | source |",
             "|---|---|---|---|---|---|---|"]
    for g in gates:
        lines.append(f"| {g['case']} | {g['settings']} | {g['metric']} | {g['value']:.4g} | {g['goal']} | "
                     f"{'pass' if g['passed'] else 'FAIL'} | {g['source']} |")
    table = "\n".join(lines) + "\n"
    print("\n" + table)
    reports = Path(args.reports)
    write_atomic(reports / "analytic.md", lambda tmp: tmp.write_text(table))
    failed = [g for g in gates if not g["passed"]]
    write_json_atomic(reports / "summary.json", {"code_version": code_version(), "gates": gates,
                                                 "passed": not failed})
    print(f"{len(gates) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0
