"""Convergence studies of one case's metric over its levels (Celik et al. 2008, ``verification.convergence``).

For levels N_1 > N_2 > N_3 (particles per length, or cells per side) the
representative size is h = 1/N and the three finest levels give the observed
order p, the Richardson value phi_ext and GCI_fine^21 through
:func:`verification.convergence.gci_from_grids` -- the project's one
implementation of the observed order. For an error metric e(h) = C h^p
(an error against an exact solution, limit 0) the same formula gives the
order of the error itself: eps32/eps21 = (e3 - e2)/(e2 - e1) = r^p.
"""
from __future__ import annotations

import math

from .convergence import gci_from_grids


def study(levels: list[int], values: list[float]) -> dict | None:
    """Observed order, Richardson value and GCI of ``values`` on ``levels`` (None with fewer than 3)."""
    pairs = [(lv, v) for lv, v in zip(levels, values) if v is not None and math.isfinite(v)]
    if len(pairs) < 3:
        return None
    pairs = sorted(pairs)[-3:]
    g = gci_from_grids([v for _, v in pairs], [1.0 / lv for lv, _ in pairs])
    return {"levels": [lv for lv, _ in pairs], "values": [v for _, v in pairs], "p": g.p,
            "richardson": g.phi_ext, "gci_fine": g.gci_fine, "e_a": g.e_a, "note": g.note,
            "asymptotic": g.asymptotic}
