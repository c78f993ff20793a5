"""How much a time mean of nu_hot scatters with its window, from a cavity record's own history.

``python -m verification.window_scatter RECORD [RECORD ...] [--window 5]``

A record of a cavity run holds the hot wall's heat at every diagnostics time (``history``), and its
metrics' nu_hot is the mean over the averaging window (``cavity.average``). This command cuts that span
into successive windows of ``--window`` time units and prints, for each record, the nu_hot of every
window (on the metrics' scale: :func:`verification.stability.nu_history`), their standard deviation
relative to the span's mean (how much one window's mean can be off), and the standard error of the whole
span's mean from those window means (standard deviation / sqrt(count)). With windows longer than the
scatter's memory (the wall heat forgets itself within about 0.1 time units at Ra 1e5; README), the window
means are nearly independent and the standard error is honest; with few windows it is rough.

Measured with it on 2026-12-16 (``verification/records/full/sph.cavity_boussinesq.ra1e5.t80/50.json`` and
``...ra1e5.c0x2/50.json``, t = 40-80, 5-unit windows): standard deviations 0.29 % and 0.24 %, standard
errors 0.10 % and 0.09 %.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np


def window_means(record: dict, window: float) -> tuple[np.ndarray, float]:
    """(nu_hot of each whole window of the record's averaging span, the span's mean nu_hot)."""
    from .stability import nu_history

    nu = nu_history(record)
    average = (record.get("cavity") or {}).get("average")
    if nu is None or not average:
        raise ValueError("not a cavity record with an averaging window")
    t = np.asarray(record["history"]["t"], dtype=float)
    nu = np.asarray(nu, dtype=float)
    inside = (t >= average["from_t"] - 1e-9) & (t <= average["to_t"] + 1e-9)
    t, nu = t[inside], nu[inside]
    step = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    count = int(np.floor((t[-1] - t[0] + 1.5 * step) / window))   # the samples span one cadence less than the window
    index = np.minimum(np.floor((t - t[0]) / window + 1e-9).astype(int), max(count - 1, 0))
    means = np.array([nu[index == k].mean() for k in range(count)])
    return means, float(nu.mean())


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m verification.window_scatter", description=__doc__.split("\n")[0])
    p.add_argument("records", nargs="+", help="result records (verification/records/... .json)")
    p.add_argument("--window", type=float, default=5.0, help="window length in time units (default 5)")
    args = p.parse_args(argv)
    for path in args.records:
        try:
            raw = json.loads(Path(path).read_text())
            record = raw.get("record", raw)
            means, mean = window_means(record, args.window)
        except (OSError, ValueError, KeyError) as err:      # one line, exit 2 (no traceback)
            print(f"window_scatter: error: {path}: not a readable cavity record ({err})", file=sys.stderr)
            return 2
        if means.size == 0:
            print(f"{path}: the averaging span is shorter than one window of {args.window:g}")
            continue
        line = f"{path}: nu_hot {mean:.5f} over {means.size} windows of {args.window:g}: " + " ".join(f"{m:.4f}" for m in means)
        if means.size >= 2:
            sd = means.std(ddof=1) / mean
            line += f"; standard deviation {sd:.2%}, standard error of the mean {sd / np.sqrt(means.size):.2%}"
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
