"""verification.convergence: Celik et al. (2008) observed order, Richardson value and GCI."""
import math

import pytest

from verification.convergence import gci, gci_from_grids, observed_order, representative_h


@pytest.mark.parametrize("p", [1.0, 2.0, 2.7])
@pytest.mark.parametrize("ratios", [(2.0, 2.0), (1.5, 4.0 / 3.0), (1.3, 1.7)])
def test_manufactured_sequence_recovers_order_and_limit(p, ratios):
    # f(h) = f0 + C h^p is exactly what the three-grid analysis assumes, so p and f0
    # must come back to round-off (1e-9 relative), for equal and unequal ratios
    f0, C, h1 = 3.25, 0.8, 0.01
    r21, r32 = ratios
    hs = [h1, h1 * r21, h1 * r21 * r32]
    f = [f0 + C * h ** p for h in hs]
    res = gci(*f, r21, r32)
    assert res.p == pytest.approx(p, rel=1e-9)
    assert res.phi_ext == pytest.approx(f0, rel=1e-9)
    assert res.s == 1 and res.note == ""
    # the extrapolated error equals the true relative error of the fine grid
    assert res.e_ext == pytest.approx(abs(f[0] - f0) / f0, rel=1e-6)


def test_negative_coefficient_and_unsorted_grids():
    f0, C, p = -1.0, -2.0, 2.0
    hs = [0.1, 0.05, 0.02]
    f = [f0 + C * h ** p for h in hs]
    res = gci_from_grids(f, hs)
    assert res.p == pytest.approx(p, rel=1e-9)
    assert res.phi_ext == pytest.approx(f0, rel=1e-9)


def test_celik_2008_table_1_first_column():
    # Celik et al. (2008), Table 1, phi = reattachment length: N = 18000, 8000, 4500 cells (2-D),
    # phi = 6.063, 5.972, 5.863; published p = 1.53, phi_ext = 6.1685, e_a = 1.5 %,
    # e_ext = 1.7 %, GCI_fine = 2.2 % (rounded as printed)
    r21 = representative_h(8000) / representative_h(18000)
    r32 = representative_h(4500) / representative_h(8000)
    assert r21 == pytest.approx(1.5) and r32 == pytest.approx(1.333, abs=5e-4)
    res = gci(6.063, 5.972, 5.863, r21, r32)
    assert round(res.p, 2) == 1.53
    assert res.phi_ext == pytest.approx(6.1685, abs=5e-5)
    assert round(100 * res.e_a, 1) == 1.5
    assert round(100 * res.e_ext, 1) == 1.7
    assert round(100 * res.gci_fine, 1) == 2.2


def test_oscillatory_and_degenerate_sequences_are_flagged():
    assert "oscillatory" in gci(1.0, 1.1, 0.95, 2.0, 2.0).note
    # the SPH cavity at Ra 1e5, 200 / 100 / 50 per side: the change grows on refinement
    assert "divergent" in gci(4.52284, 4.49517, 4.48382, 2.0, 2.0).note
    assert "divergent" not in gci(1.0, 1.01, 1.05, 2.0, 2.0).note
    res = gci(1.0, 1.0, 1.2, 2.0, 2.0)
    assert math.isnan(res.p) and "undefined" in res.note
    with pytest.raises(ValueError):
        observed_order(1.0, 1.1, 1.3, 1.0, 2.0)


def test_a_gate_on_a_sequence_outside_the_asymptotic_range_fails_whatever_its_number():
    """The SPH cavity at Ra 1e5, 50 / 100 / 200 per side (the full suite's records): the change grows
    from +0.0052 to +0.031 under refinement, Celik's |.| still returns p = 2.56 and an "extrapolated"
    4.5344, 0.27 % from 4.522, inside the gate's 0.5 %; the gate fails, and so does a gate that takes such
    a study as its reference. A converging sequence with the same reference passes."""
    from types import SimpleNamespace

    from verification.gates import evaluate_gate
    from verification.harness import Run
    from verification.studies import study

    divergent = [4.491859365495757, 4.497103343253891, 4.528106314496311]
    st = study([50, 100, 200], divergent)
    assert not st["asymptotic"] and abs(st["richardson"] - 4.522) / 4.522 < 0.005
    assert study([50, 100, 200], [4.40, 4.50, 4.515])["asymptotic"]
    assert not gci(1.0, 1.0, 1.2, 2.0, 2.0).asymptotic and gci(1.0, 1.1, 0.95, 2.0, 2.0).asymptotic   # oscillatory: reported

    def judged(values, case="c", reference=None, of="richardson"):
        gate = SimpleNamespace(name="c/nu_hot:richardson", metric="nu_hot", of=of, at="finest", reason="test",
                               reference=reference or {"value": 4.522, "source": "test"}, tolerance=0.005,
                               min=None, max=None)
        runs = [Run(cid, "sph", lv, "h", "k", "d", record={"status": "ok", "metrics": {"nu_hot": v}})
                for cid, vals in values.items() for lv, v in zip((50, 100, 200), vals)]
        return evaluate_gate(gate, SimpleNamespace(id=case, solver="sph"), runs)

    out = judged({"c": divergent})
    assert out["status"] == "fail" and "divergent" in out["note"]
    assert judged({"c": [4.40, 4.50, 4.515]})["status"] == "pass"
    # a value gate whose reference is the divergent case's Richardson value has no reference value
    ref = {"case": "r", "of": "richardson"}
    out = judged({"c": [4.53, 4.53, 4.53], "r": divergent}, reference=ref, of="value")
    assert out["status"] == "fail" and out["reference"] is None and "asymptotic" in out["reference_source"]
