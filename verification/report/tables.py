"""CSV tables of a report: gates.csv, runs.csv, studies.csv, cost.csv."""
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
