"""Filling the report templates (Jinja2): ``index.html`` (self-contained) and ``report.md``."""
from __future__ import annotations

from pathlib import Path

import jinja2

from sphv_common.atomic import write_atomic

from ..thresholds import threshold_text
from .summary import fmt

TEMPLATES = Path(__file__).resolve().parent / "templates"


def _env() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=jinja2.select_autoescape(["html"]),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    env.filters["num"] = fmt
    env.filters["pct"] = lambda v: "-" if v is None else f"{100 * v:.3g} %"
    env.filters["secs"] = lambda v: "not reached" if v is None else f"{v:.1f} s"
    env.filters["thr"] = threshold_text
    return env


def write(out: Path, summary: dict, figures: list[dict]) -> None:
    env = _env()
    html = env.get_template("report.html.j2").render(s=summary, figures=figures)
    md = env.get_template("report.md.j2").render(s=summary, figures=figures)
    write_atomic(out / "index.html", lambda tmp: tmp.write_text(html))
    write_atomic(out / "report.md", lambda tmp: tmp.write_text(md))
