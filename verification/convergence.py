"""Observed order, Richardson extrapolation and the Grid Convergence Index.

The procedure of Celik, Ghia, Roache, Freitas, Coleman & Raad (2008),
"Procedure for estimation and reporting of uncertainty due to
discretization in CFD applications", J. Fluids Eng. 130, 078001, for three
solutions phi1 (finest), phi2, phi3 (coarsest) on grids of representative
size h1 < h2 < h3, refinement ratios r21 = h2/h1 and r32 = h3/h2 (any values
> 1, not necessarily equal; Celik et al. ask for r > 1.3):

    eps32 = phi3 - phi2,   eps21 = phi2 - phi1,   s = sign(eps32/eps21)      (eq. 3)

    p = | ln|eps32/eps21| + q(p) | / ln r21,
    q(p) = ln( (r21^p - s) / (r32^p - s) )                                   (eqs. 3a-3c)

solved by fixed-point iteration (q = 0 and p closed-form when r21 = r32);

    phi_ext^21 = (r21^p phi1 - phi2) / (r21^p - 1)                           (eq. 4)

    e_a^21   = |(phi1 - phi2)/phi1|                                          (eq. 5a)
    e_ext^21 = |(phi_ext^21 - phi1)/phi_ext^21|                              (eq. 5b)
    GCI_fine^21 = 1.25 e_a^21 / (r21^p - 1)                                  (eq. 5c)

s < 0 marks oscillatory convergence (Celik et al. report p from |.| then,
but the extrapolation is doubtful); ``note`` says so, and it says so too when
the change grows under refinement (|eps21| > |eps32| with equal ratios), where
the |.| of eq. 3a hides a negative order.  For N cells in d
dimensions on a domain of volume V, h = (V/N)^(1/d) (eq. 1).
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass
class GCIResult:
    """Outcome of the three-grid study (fractions, not per cent, for e_a, e_ext, gci)."""
    p: float
    phi_ext: float
    e_a: float
    e_ext: float
    gci_fine: float
    r21: float
    r32: float
    s: int
    iterations: int
    note: str = ""
    asymptotic: bool = True
    """False when the three values cannot give an order (two equal, the change growing under
    refinement, the order iteration unsettled): p and phi_ext are then no result, only numbers."""


def representative_h(cells: float, volume: float = 1.0, dim: int = 2) -> float:
    """h = (V/N)^(1/d) (Celik et al. 2008, eq. 1)."""
    return (volume / cells) ** (1.0 / dim)


def observed_order(phi1: float, phi2: float, phi3: float, r21: float, r32: float,
                   tol: float = 1e-12, max_iter: int = 500) -> tuple[float, int, int]:
    """Apparent order p by fixed-point iteration of eqs. 3a-3c; returns (p, s, iterations)."""
    if not (r21 > 1.0 and r32 > 1.0):
        raise ValueError(f"refinement ratios must exceed 1, got r21={r21}, r32={r32}")
    e21, e32 = phi2 - phi1, phi3 - phi2
    if e21 == 0.0 or e32 == 0.0:
        return math.nan, 0, 0
    ratio = e32 / e21
    s = 1 if ratio > 0 else -1
    lr = math.log(abs(ratio))
    p = abs(lr) / math.log(r21)            # the equal-ratio answer
    if abs(r21 - r32) < 1e-14:
        return p, s, 0
    p = max(p, 0.5)                        # start away from p = 0, where q(p) is singular for s = 1
    for it in range(1, max_iter + 1):
        q = math.log((r21 ** p - s) / (r32 ** p - s))
        p_new = abs(lr + q) / math.log(r21)
        if abs(p_new - p) < tol * max(1.0, p):
            return p_new, s, it
        p = p_new
    return p, s, max_iter


def gci(phi1: float, phi2: float, phi3: float, r21: float, r32: float, fs: float = 1.25) -> GCIResult:
    """Celik et al. (2008) three-grid analysis: p, Richardson value, errors and GCI_fine^21."""
    p, s, it = observed_order(phi1, phi2, phi3, r21, r32)
    note = []
    asymptotic = True
    if math.isnan(p):
        note.append("two solutions equal: order undefined")
        return GCIResult(math.nan, phi1, abs((phi1 - phi2) / phi1) if phi1 else math.nan,
                         math.nan, math.nan, r21, r32, s, it, "; ".join(note), asymptotic=False)
    if s < 0:
        note.append("oscillatory convergence (s < 0)")
    if abs(phi2 - phi1) > abs(phi3 - phi2) and abs(r21 - r32) < 1e-9:
        # with equal ratios a converging sequence has |eps21| = |eps32| / r^p < |eps32|; Celik's |.| in
        # eq. 3a would still return a positive p and an "extrapolated" value on the wrong side
        note.append("divergent: the change grew under refinement (|eps21| > |eps32|); not in the asymptotic "
                    "range, so p and the extrapolation say nothing")
        asymptotic = False
    if it >= 500:
        note.append("order iteration did not settle")
        asymptotic = False
    rp = r21 ** p
    phi_ext = (rp * phi1 - phi2) / (rp - 1.0)
    e_a = abs((phi1 - phi2) / phi1)
    e_ext = abs((phi_ext - phi1) / phi_ext)
    return GCIResult(p, phi_ext, e_a, e_ext, fs * e_a / (rp - 1.0), r21, r32, s, it, "; ".join(note), asymptotic)


def gci_from_grids(values: list[float], sizes: list[float]) -> GCIResult:
    """Three values on grids of sizes h (any order); sorts finest first and forms the ratios."""
    if len(values) != 3 or len(sizes) != 3:
        raise ValueError("the GCI needs exactly three solutions")
    pairs = sorted(zip(sizes, values))
    (h1, f1), (h2, f2), (h3, f3) = pairs
    return gci(f1, f2, f3, h2 / h1, h3 / h2)
