"""The report of a suite run: ``DIR/index.html``, ``DIR/report.md``, ``DIR/summary.json``, ``DIR/*.csv``.

:mod:`.summary` assembles the numbers (every gate with its run), :mod:`.figures`
draws them (PNG, base64-embedded), :mod:`.tables` writes the CSV tables and
:mod:`.render` fills the Jinja2 templates.
"""
from __future__ import annotations

from pathlib import Path

from sphv_common.atomic import write_json_atomic


def write_report(out: Path, suite, runs, gates, elapsed_s: float) -> dict:
    from . import figures, render, summary as summ, tables

    out = Path(out)
    summary = summ.build(suite, runs, gates, elapsed_s)
    figs = figures.all_figures(suite, runs, summary)
    tables.write_all(out, summary)
    write_json_atomic(out / "summary.json", summary)
    render.write(out, summary, figs)
    return summary
