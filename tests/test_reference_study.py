"""Grid convergence of the FV reference against the published benchmarks (the must-show list).

These solve every case of ``verification.reference_study`` on three grids: minutes for the
quick suite, hours cold for the full one (results are cached under
``.cache/reference/``, so a second run only re-analyses).  They are marked
``slow`` and run only with ``SPHV_SLOW=1`` so that ``make test`` stays short:

    SPHV_SLOW=1 python -m pytest -m slow tests/test_reference_study.py

The tolerances are the goals of the issue, not tuned to the results.
"""
import os

import pytest

from verification import reference_study as study

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(os.environ.get("SPHV_SLOW") != "1", reason="slow: set SPHV_SLOW=1")]


def _analysed(case):
    results = study.run_case(case, log=lambda *a: None)
    assert all(r["status"] == "ok" for r in results), [r["status"] for r in results]
    return results, study.analyse(case, results, log=lambda *a: None)


@pytest.mark.parametrize("Ra", [1e3, 1e4])
def test_quick_boussinesq_richardson_values(Ra):
    case = next(c for c in study.suite("quick") if c.label == f"Boussinesq Ra={Ra:g}")
    results, checks = _analysed(case)
    for q in ("nu_hot", "u_max", "v_max"):
        assert checks[q]["holds"], (q, checks[q])
    assert max(checks["nu_balance"]) < 0.005


def test_quick_lowmach_small_epsilon_matches_boussinesq():
    cases = {c.label: c for c in study.suite("quick")}
    b, cb = _analysed(cases["Boussinesq Ra=10000"])
    lm, cl = _analysed(next(c for k, c in cases.items() if k.startswith("low-Mach Ra=10000 eps=0.005")))
    for rb, rl in zip(b, lm):
        assert rl["metrics"]["nu_hot"] == pytest.approx(rb["metrics"]["nu_hot"], rel=0.002)
    assert cl["nu_hot"]["richardson"] == pytest.approx(cb["nu_hot"]["richardson"], rel=0.002)


@pytest.mark.parametrize("label", ["Boussinesq Ra=100000", "Boussinesq Ra=1e+06",
                                   "Le Quéré 2005 Ra=1e6 eps=0.6 Sutherland stretched s=1.5"])
def test_full_suite_case(label):
    case = next(c for c in study.suite("full") if c.label == label)
    results, checks = _analysed(case)
    for q, ref in case.targets.items():
        assert checks[q]["holds"], (q, checks[q])
    assert max(checks["nu_balance"]) < 0.005
