"""The committed regime thresholds: ``python -m verification.thresholds [--suite quick] [--write]``.

Runs the suite's regime studies (``[[regime]]``, ``verification.suite_studies``) through the run store --
after ``make verify`` every run is a store hit, so this takes seconds --, prints each study's thresholds
(``verification.regime_map``) and, with ``--write``, writes them to the study's ``record`` file
(``verification/records/regimes/ra1e4.json`` for the quick suite). ``sphv advise`` reads that file; the
study's ``record`` gate fails when the file no longer matches what the code computes, so the numbers
``sphv advise`` uses are never typed by hand and never silently out of date.

The file carries its own checksum (``sphv_common.integrity``; an edited file is refused) and its
provenance: the command, the suite, the grid, the code version, the FV solver's digest, the date and the
scene hash of every run it was computed from. Its ``regime`` entry is ``regime_map.evaluate``'s result.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import math
import sys
from dataclasses import replace
from pathlib import Path

from sphv_common.errors import SceneError
from sphv_common.integrity import read_json_checked, write_json_checked
from sphv_common.provenance import code_version

FORMAT = 1
RECORDS = Path(__file__).resolve().parent / "records" / "regimes"
COMMAND = "python -m verification.thresholds --suite {suite} --write"


def load(path: str | Path) -> dict:
    """A thresholds file; ``SceneError`` naming the path when it is missing or damaged."""
    path = Path(path)
    try:
        rec = read_json_checked(path)
    except FileNotFoundError:
        raise SceneError(str(path), "no regime thresholds file; write it with "
                                    + COMMAND.format(suite="quick")) from None
    if rec.get("format") != FORMAT or "regime" not in rec:
        raise SceneError(str(path), f"not a regime thresholds file of format {FORMAT}")
    return rec


def available(folder: Path = RECORDS) -> list[Path]:
    return sorted(Path(folder).glob("*.json"))


def nearest(ra: float | None, folder: Path = RECORDS) -> tuple[dict, Path]:
    """The thresholds file whose Ra is nearest ``ra`` in ln Ra (the first one when ``ra`` is None)."""
    files = available(folder)
    if not files:
        raise SceneError(str(folder), "no regime thresholds file; write one with " + COMMAND.format(suite="quick"))
    recs = [(load(p), p) for p in files]
    if ra is None:
        return recs[0]
    return min(recs, key=lambda rp: abs(math.log(rp[0]["regime"]["Ra"] / ra)))


def compare(stored: dict, computed: dict) -> tuple[float | None, str]:
    """Largest relative difference between two regime results' thresholds and bounds (None: not comparable)."""
    pairs = []
    for law, by in computed["thresholds"].items():
        for m, levels in by.items():
            for lv, t in levels.items():
                s = stored.get("thresholds", {}).get(law, {}).get(m, {}).get(lv)
                if s is None or s["kind"] != t["kind"]:
                    return None, f"{law}/{m}/{lv}: {s and s['kind']} in the file, {t['kind']} now"
                pairs.append((f"{law}/{m}/{lv}", s["epsilon"], t["epsilon"]))
    for lv, b in (computed.get("property_effect") or {}).get("bound", {}).items():
        s = (stored.get("property_effect") or {}).get("bound", {}).get(lv, {})
        pairs.append((f"property bound {lv}", s.get("variation"), b["variation"]))
    for lv, b in (computed.get("ra_sensitivity") or {}).get("beta_bound", {}).items():
        pairs.append((f"beta bound {lv}", (stored.get("ra_sensitivity") or {}).get("beta_bound", {}).get(lv), b))
    worst, what = 0.0, ""
    for name, a, b in pairs:
        if a is None or b is None:
            if a is not b:
                return None, f"{name}: {a} in the file, {b} now"
            continue
        d = abs(a - b) / abs(b) if b else abs(a - b)
        if d >= worst:
            worst, what = d, name
    if worst == 0.0:
        return worst, f"identical ({len(pairs)} thresholds and bounds)"
    return worst, f"largest difference at {what}"


def record_of(suite, study, result: dict, runs) -> dict:
    """The file's content for one study's result."""
    from .solvers import get

    mine = {p.case_id for p in study.points}
    result = {k: v for k, v in result.items() if k != "sph"}    # the file holds FiPy's map, which advise reads
    return {"format": FORMAT, "regime": result,
            "provenance": {"command": COMMAND.format(suite=suite.name), "suite": str(suite.path.name),
                           "study": study.id, "grid": study.grid, "code_version": code_version(),
                           "fv_digest": get("fv").digest(),
                           "generated": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
                           "runs": {f"{r.case_id}@{r.level}": r.scene_hash for r in runs if r.case_id in mine}}}


def main(argv=None) -> int:
    from . import regime_map
    from .executor import LocalExecutor
    from .harness import execute, plan
    from .store import RunStore
    from .suite_file import load_suite

    ap = argparse.ArgumentParser(prog="python -m verification.thresholds", description=__doc__.splitlines()[0])
    ap.add_argument("--suite", default="quick", help="quick, full or a suite file")
    ap.add_argument("--write", action="store_true", help="write each study's record file")
    ap.add_argument("--store", default=None, help="run-store folder")
    args = ap.parse_args(argv)
    try:
        suite = load_suite(args.suite)
        if not suite.regimes:
            raise SceneError("--suite", f"suite {suite.name!r} has no [[regime]] study")
        ids = {p.case_id for s in suite.regimes for p in s.points}
        sub = replace(suite, cases=[c for c in suite.cases if c.id in ids])
        runs = plan(sub)
        execute(sub, runs, LocalExecutor(1), RunStore(args.store) if args.store else RunStore())
        failed = 0
        for study in suite.regimes:
            result = regime_map.evaluate(study, runs)
            print(format_thresholds(result))
            if result["missing"]:
                failed += 1
                print(f"{study.id}: not written, runs missing: {'; '.join(result['missing'])}")
                continue
            if args.write:
                if study.record is None:
                    raise SceneError(f"regime {study.id!r}.record", "missing; the study names no record file")
                write_json_checked(study.record, record_of(suite, study, result, runs))
                print(f"wrote {study.record}")
        return 1 if failed else 0
    except SceneError as err:
        print(f"sphv: error: {err}", file=sys.stderr)
        return 2


def threshold_text(t: dict) -> str:
    """One threshold as text: ``0.0436``, ``< 0.005`` or ``> 0.6``."""
    if t["epsilon"] is None:
        return "?"
    return {"interpolated": f"{t['epsilon']:.3g}", "below": f"< {t['epsilon']:g}",
            "above": f"> {t['epsilon']:g}"}.get(t["kind"], "?")


def format_thresholds(result: dict) -> str:
    """The thresholds table of one regime result, as lines."""
    lines = [f"{result['id']}: Ra {result['Ra']:g}, Pr {result['Pr']:g}, grid {result['grid']}; threshold epsilon "
             f"(Ga = 2 epsilon) at which Boussinesq departs from low Mach by"]
    levels = [f"{lv:g}" for lv in result["levels"]]
    lines.append(f"  {'law':<11}{'metric':<12}" + "".join(f"{100 * float(lv):>10g} %" for lv in levels))
    for law, by in result["thresholds"].items():
        for m, t in by.items():
            lines.append(f"  {law:<11}{m:<12}" + "".join(f"{threshold_text(t[lv]):>12}" for lv in levels))
    pe = result.get("property_effect")
    if pe:
        for lv, b in pe["bound"].items():
            if b["variation"] is not None:
                lines.append(f"  property bound {100 * float(lv):g} %: Sutherland variation {100 * b['variation']:.3g} % "
                             f"(epsilon {b['epsilon']:.3g}, {b['metric']})")
    ra = result.get("ra_sensitivity")
    if ra and ra["metric"]:
        lines.append("  d ln q/d ln Ra: " + ", ".join(f"{m} {s:.4f}" for m, s in ra["slope"].items())
                     + "; beta bound " + ", ".join(f"{100 * float(lv):g} %: {100 * b:.3g} %"
                                                   for lv, b in ra["beta_bound"].items()))
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
