"""A gate's reference: its value and where the value comes from.

Four kinds, as written in a suite file's ``reference`` table:

* ``{ exact = "..." }`` -- the metric is itself an error against an exact
  solution (``verification.analytic``); there is no value, only bounds;
* ``{ table = "de_vahl_davis_1983", Ra = 1e4, quantity = "nu_avg" }`` -- one
  row of ``references/published/<table>.csv``, every other key a column
  filter; the source is the row's ``source`` column (and its ``uncertainty``);
* ``{ case = "fv.boussinesq.ra1e4", of = "richardson" }`` -- another case of
  the same suite: its Richardson value, or (``of = "value"``) its value at
  the same level;
* ``{ value = 1.0, source = "..." }`` -- a number stated in the suite.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import pandas as pd

from sphv_common.errors import SceneError

PUBLISHED = Path(__file__).resolve().parent.parent / "references" / "published"


@lru_cache(maxsize=None)
def _table(name: str) -> pd.DataFrame:
    path = PUBLISHED / f"{name}.csv"
    if not path.exists():
        known = ", ".join(sorted(p.stem for p in PUBLISHED.glob("*.csv")))
        raise SceneError("reference.table", f"no published table {name!r}; accepted: {known}")
    return pd.read_csv(path)


def table_row(spec: dict) -> dict:
    """``{"value", "source", "uncertainty"}`` of the one table row matching every filter in ``spec``."""
    df = _table(spec["table"])
    rows = df
    for key, want in spec.items():
        if key == "table":
            continue
        if key not in df.columns:
            raise SceneError(f"reference.{key}", f"table {spec['table']!r} has no column {key!r}")
        col = rows[key]
        if isinstance(want, (int, float)) and not isinstance(want, bool):
            rows = rows[pd.to_numeric(col, errors="coerce") == float(want)]
        else:
            rows = rows[col.astype(str) == str(want)]
    if len(rows) != 1:
        raise SceneError("reference", f"{len(rows)} rows of {spec['table']!r} match {spec}; expected one")
    row = rows.iloc[0]
    return {"value": float(row["value"]), "source": f"{row['source']} [{spec['table']}.csv]",
            "uncertainty": str(row.get("uncertainty", ""))}


def describe(spec: dict | None) -> str:
    """One line naming the reference, for tables."""
    if not spec:
        return "bounds only"
    if "exact" in spec:
        return f"exact: {spec['exact']}"
    if "table" in spec:
        return table_row(spec)["source"]
    if "case" in spec:
        return f"case {spec['case']} ({spec.get('of', 'richardson')}) of this suite"
    return spec.get("source", "")
