"""CSV tables of a report: gates.csv, runs.csv, studies.csv, cost.csv, regimes.csv, regime_points.csv, regime_sph_points.csv, real_gas.csv,
stability.csv."""
from __future__ import annotations

import csv
import io
from pathlib import Path

from sphv_common.atomic import write_atomic


def _write(path: Path, header: list[str], rows: list[list]) -> None:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(header)
    w.writerows(rows)
    write_atomic(path, lambda tmp: tmp.write_text(buf.getvalue()))


def write_all(out: Path, s: dict) -> None:
    _write(out / "gates.csv", ["name", "status", "value", "reference", "reference_source", "error", "tolerance",
                               "reason", "note", "scene_hashes", "levels", "code_versions"],
           [[g["name"], g["status"], g["value"], g["reference"], g["reference_source"], g["error"], g["tolerance"],
             g["reason"], g["note"], " ".join(r["scene_hash"][:12] for r in g["runs"]),
             " ".join(str(r["level"]) for r in g["runs"]), " ".join(sorted({str(r["code_version"]) for r in g["runs"]}))]
            for g in s["gates"]])
    _write(out / "runs.csv", ["case", "solver", "level", "status", "source", "stale", "wall_time_s", "steps",
                              "particles", "cells", "particle_steps_per_s", "scene_hash", "code_version", "digest"],
           [[r["case"], r["solver"], r["level"], r["status"], r["source"], r["stale"], r["wall_time_s"], r["steps"],
             r["particles"], r["cells"], r["particle_steps_per_s"], r["scene_hash"], r["code_version"], r["digest"]]
            for r in s["runs"]])
    _write(out / "studies.csv", ["case", "metric", "levels", "values", "p", "richardson", "gci_fine", "note"],
           [[x["case"], x["metric"], " ".join(map(str, x["levels"])), " ".join(f"{v:.8g}" for v in x["values"]),
             x["p"], x["richardson"], x["gci_fine"], x["note"]] for x in s["studies"]])
    _write(out / "cost.csv", ["case", "solver", "error_of", "level", "error", "wall_time_s"],
           [[c["case"], c["solver"], c["error_of"], lv["level"], lv["error"], lv["wall_time_s"]]
            for c in s["cost"] for lv in c["levels"]])
    _write(out / "regimes.csv", ["study", "properties", "metric", "level", "epsilon", "Ga", "kind", "bracket"],
           [[r["id"], law, m, lv, t["epsilon"], t["Ga"], t["kind"], " ".join(str(b) for b in t["bracket"])]
            for r in s["regimes"] for law, by in r["thresholds"].items() for m, lvs in by.items()
            for lv, t in lvs.items()])
    metrics = sorted({m for r in s["regimes"] for m in r["metrics"]})
    _write(out / "regime_points.csv", ["study", "grid", "properties", "epsilon", "Ga", "scene_hash"]
           + [f"{m}" for m in metrics] + [f"deviation_{m}" for m in metrics],
           [[r["id"], r["grid"], p["properties"], p["epsilon"], p["Ga"], p["scene_hash"]]
            + [p["values"].get(m) for m in metrics] + [p["deviation"].get(m) for m in metrics]
            for r in s["regimes"] for p in r["points"]])
    _write(out / "regime_sph_points.csv", ["study", "level", "properties", "epsilon", "Ga", "scene_hash"]
           + [f"{m}" for m in metrics] + [f"deviation_{m}" for m in metrics] + [f"against_fipy_{m}" for m in metrics],
           [[r["id"], r["sph"]["level"], p["properties"], p["epsilon"], p["Ga"], p["scene_hash"]]
            + [p["values"].get(m) for m in metrics] + [p["deviation"].get(m) for m in metrics]
            + [p["against_fipy"].get(m) for m in metrics]
            for r in s["regimes"] if r.get("sph") for p in r["sph"]["points"]])
    _write(out / "real_gas.csv", ["study", "scene", "T_cold", "T_hot", "p0", "law", "check", "value", "bound", "within",
                                  "bound_source"],
           [[g["id"], g["scene"], g["state"]["T_cold"], g["state"]["T_hot"], g["state"]["p0"], g["state"]["law"],
             c["name"], c["value"], c["bound"], c["within"], c["bound_source"]]
            for g in s["real_gas"] if not g.get("error") for c in g["checks"]])
    _write(out / "stability.csv", ["study", "level", "expect", "verdict", "status", "t_end", "t_reached", "t_steady",
                                   "density_peak", "mach_peak", "dt_min_over_first", "nu_hot", "reference_nu_hot",
                                   "wall_time_s", "kept_checkpoint_t", "why"],
           [[r["id"], r["level"], r["expect"], r["verdict"], r["status"], r["t_end"], r["t_reached"], r["t_steady"],
             r["peaks"].get("density"), r["peaks"].get("mach"), r["peaks"].get("dt_min_over_first"), r["nu_hot"],
             r["reference_nu_hot"], r["wall_time_s"], (r.get("kept_checkpoint") or {}).get("t"), r["why"]]
            for r in s.get("stability", [])])
