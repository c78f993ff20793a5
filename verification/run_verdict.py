"""The stability verdict ``expect = "steady"`` for one run folder: steady, then on for as long again.

``python -m verification.run_verdict RUN_FOLDER [--tolerance 1e-3]``

For a finished ``sphv run`` (its ``result.json``), with the functions of :mod:`verification.stability`:
the time t_s at which the steady criterion (:func:`sph_core.monitors.steady`, the one a run stops on) over
the history so far first reads below ``--tolerance``, the run's start t0 (0, or the source's end for a
warm start, ``started_from``), and the monitors' peaks. The verdict (exit 0) needs status "ok", t_s found
and t_s - t0 <= (t_end - t0) / 2: the run became steady and ran on for at least as long again with every
monitor green (issue #8 must-show 2, issue #11). Exit 1 otherwise, with the reason.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sphv_common.errors import DamagedFile


def verdict(result: dict, tolerance: float) -> tuple[bool, str]:
    from sph_core.monitors import fixed_sides

    from .stability import on_for_as_long_again, peaks, time_to_steady

    runc = result["scene"]["run"]
    history = result.get("history") or {}
    t0 = float((result.get("started_from") or {}).get("t", 0.0))
    t_end = float(result["t_end"])
    t_s, residual = time_to_steady(history, runc, fixed_sides(result["scene"]), tolerance)
    p = peaks(history, runc)
    monitors = (f"density error peak {p['density']:.2f} of its limit, rms Mach {p['mach']:.2f} of its limit, "
                f"smallest dt {p['dt_min_over_first']:.2f} of the first, escaped {p['escaped']:g}")
    if result.get("status") != "ok":
        return False, f"status {result.get('status')}; {monitors}"
    if t_s is None:
        return False, f"not steady at tolerance {tolerance:g} (residual {residual:.3g} at t = {t_end:.6g}); {monitors}"
    text = (f"from t0 = {t0:.6g}: steady at t = {t_s:.6g} ({t_s - t0:.4g} after the start; criterion below "
            f"{tolerance:g} per time unit), ran to t = {t_end:.6g} ({t_end - t0:.4g} after the start); {monitors}")
    if not on_for_as_long_again(t_s, t0, t_end):
        return False, text + ": not on for as long again"
    return True, text + ": steady, then on for as long again"


def main(argv=None) -> int:
    from sphv_common.integrity import read_json_checked

    p = argparse.ArgumentParser(prog="python -m verification.run_verdict", description=__doc__.split("\n")[0])
    p.add_argument("run", help="a run folder (its result.json)")
    p.add_argument("--tolerance", type=float, default=1e-3, help="steady criterion, per time unit (default 1e-3)")
    args = p.parse_args(argv)
    try:
        result = read_json_checked(Path(args.run) / "result.json")
    except (OSError, ValueError, DamagedFile) as err:     # one line, exit 2 (no traceback)
        print(f"run_verdict: error: {args.run}: no readable result.json ({err})", file=sys.stderr)
        return 2
    ok, text = verdict(result, args.tolerance)
    print(("pass: " if ok else "fail: ") + text)
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
