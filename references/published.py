"""Published benchmark tables (``references/published/*.csv``) as pandas DataFrames.

Every row names its source and says how uncertain it is.

* ``de_vahl_davis()``  -- de Vahl Davis (1983), Boussinesq, Pr = 0.71, Ra 1e3..1e6
* ``converged_boussinesq()`` -- later grid-converged values (Hortmann et al. 1990,
  Le Quéré 1991, Gjesdal et al. 2003)
* ``le_quere()``       -- Le Quéré et al. (2005) / Vierendeels et al., eps = 0.6, Sutherland
* ``le_quere_constants()`` -- the benchmark's physical constants
* ``value(table, Ra, quantity)`` -- one number from a table
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd

HERE = Path(__file__).resolve().parent / "published"


def _read(name: str) -> pd.DataFrame:
    return pd.read_csv(HERE / name, comment=None)


def de_vahl_davis() -> pd.DataFrame:
    return _read("de_vahl_davis_1983.csv")


def converged_boussinesq() -> pd.DataFrame:
    return _read("converged_boussinesq.csv")


def le_quere() -> pd.DataFrame:
    return _read("le_quere_2005.csv")


def le_quere_constants() -> pd.DataFrame:
    return _read("le_quere_2005_constants.csv")


def value(table: pd.DataFrame, Ra: float, quantity: str, column: str = "value") -> float | None:
    """The ``column`` of the row with this Ra and quantity, or None if the table has none."""
    rows = table[(table["Ra"].astype(float) == float(Ra)) & (table["quantity"] == quantity)]
    if rows.empty:
        return None
    v = rows.iloc[0][column]
    return None if pd.isna(v) else float(v)
