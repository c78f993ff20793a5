"""The regime study and the real-gas checks without a FiPy solve: threshold interpolation, gates judged on
synthetic solutions with known deviations, a run shared by two cases computed once, the report's regime
figure and tables, and the CoolProp checks of two air states."""
from __future__ import annotations

import json
import math
from dataclasses import replace

import pytest

from sphv_common.errors import SceneError
from sphv_common.integrity import write_json_checked
from verification import coolprop_checks, regime_map, study_gates, thresholds
from verification.harness import execute, plan
from verification.store import RunStore
from verification.suite_file import load_suite

SUITE = '''
name = "regimes"
[[regime]]
id = "rg"
title = "synthetic"
boussinesq = "cavity_boussinesq"
low_mach = "cavity_nonboussinesq"
set = ["fluid.Ra=1e4"]
grid = 20
epsilons = [0.01, 0.02, 0.05, 0.1, 0.2, 0.4]
properties = ["constant", "sutherland"]
metrics = ["nu_hot", "u_max", "p_th_ratio"]
levels = [0.01, 0.05]
ra_step = 0.05
record = "rg.json"
  [[regime.check]]
  grid = 10
  epsilons = [0.1]
  [[regime.gate]]
  check = "limit"
  epsilon = 0.01
  max = 0.003
  reason = "test"
  [[regime.gate]]
  check = "monotonic"
  max = 0
  reason = "test"
  [[regime.gate]]
  check = "order"
  metrics = ["nu_hot", "p_th_ratio"]
  between = [0.02, 0.05]
  min = 1.9
  max = 2.1
  reason = "test"
  [[regime.gate]]
  check = "grid"
  max = 0.1
  reason = "test"
  [[regime.gate]]
  check = "record"
  max = 0.001
  reason = "test"
[[real_gas]]
id = "air"
scene = "cavity_nonboussinesq"
set = ["fluid.epsilon=0.005", "fluid.properties='constant'"]
bounds = "rg"
level = 0.01
  [[real_gas.gate]]
  check = "mu_variation"
  expect = "within"
  reason = "test"
'''

BASE = {"nu_hot": 2.25, "u_max": 16.0, "p_th_ratio": 1.0}
COEF = {"constant": {"nu_hot": (0.03, 2), "u_max": (0.25, 1), "p_th_ratio": (-0.4, 2)},
        "sutherland": {"nu_hot": (-0.05, 2), "u_max": (0.12, 1), "p_th_ratio": (-0.25, 2)}}
"""Synthetic deviations d = c epsilon^p, the sizes and orders the FiPy map measures at Ra 1e4."""


class FakeExecutor:
    """Returns a synthetic FiPy record for each task: q = q_B (1 + c eps^p), coarse grids 5 % off in the deviation."""

    def __init__(self):
        self.tasks = 0

    def describe(self):
        return "synthetic"

    def run(self, tasks, use_cache=True):
        for i, (solver, scene) in enumerate(tasks):
            self.tasks += 1
            fluid, grid = scene["fluid"], scene["reference"]["grid"]
            ra_factor = fluid["Ra"] / 1e4
            m = {k: v * ra_factor ** 0.5 if k != "p_th_ratio" else v for k, v in BASE.items()}
            if "buoyancy_nonboussinesq" in scene["effects"]:
                for k, (c, p) in COEF[fluid["properties"]].items():
                    m[k] *= 1 + c * fluid["epsilon"] ** p * (1.0 if grid == 20 else 1.05)
            yield i, {"status": "ok", "metrics": m, "scene": scene, "wall_time_s": 0.0}


@pytest.fixture()
def study_runs(tmp_path):
    path = tmp_path / "regimes.toml"
    path.write_text(SUITE)
    suite = load_suite(str(path))
    runs = plan(suite)
    ex = FakeExecutor()
    execute(suite, runs, ex, RunStore(tmp_path / "store"), log=lambda s: None)
    return suite, runs, ex


def test_crossing_is_exact_for_power_laws_and_marks_the_sweep_ends():
    eps = [0.01, 0.02, 0.05, 0.1, 0.2, 0.4]
    lin = [0.25 * e for e in eps]
    quad = [0.04 * e * e for e in eps]
    assert regime_map.crossing(eps, lin, 0.01)["epsilon"] == pytest.approx(0.04, rel=1e-12)
    assert regime_map.crossing(eps, quad, 0.001)["epsilon"] == pytest.approx(math.sqrt(0.025), rel=1e-12)
    assert regime_map.crossing(eps, quad, 0.5)["kind"] == "above"
    below = regime_map.crossing(eps, [0.02] + lin[1:], 0.01)
    assert below["kind"] == "below" and below["epsilon"] == 0.01
    assert regime_map.deviation_at(eps, lin, 0.03) == (pytest.approx(0.0075, rel=1e-12), "interpolated")
    assert regime_map.deviation_at(eps, quad, 0.005)[0] == pytest.approx(0.04 * 0.005 ** 2, rel=1e-9)
    assert regime_map.deviation_at(eps, lin, 0.5)[0] is None


def test_shared_run_is_computed_once_and_given_to_both_cases(study_runs):
    suite, runs, ex = study_runs
    # 2 Boussinesq (grids 20, 10) + 2 laws x (6 epsilons + 1 check) + 2 Ra neighbours = 18 distinct runs
    assert len(runs) == 18 and ex.tasks == 18
    path = suite.path.parent / "twice.toml"
    path.write_text(SUITE + '''
[[case]]
id = "fv.same"
scene = "cavity_boussinesq"
solver = "fv"
set = ["fluid.Ra=1e4"]
levels = [20]
metrics = ["nu_hot"]
''')
    twice = load_suite(str(path))
    runs2 = plan(twice)
    ex2 = FakeExecutor()
    logs = []
    execute(twice, runs2, ex2, RunStore(suite.path.parent / "store2"), log=logs.append)
    assert len(runs2) == 19 and ex2.tasks == 18 and "1 shared by two cases" in logs[0]
    same = [r for r in runs2 if r.case_id in ("fv.same", "rg.boussinesq") and r.level == 20]
    assert [r.source for r in same] == ["computed", "computed"]
    assert same[0].record["metrics"] == same[1].record["metrics"]
    assert {r.record["harness"]["case"] for r in same} == {"fv.same", "rg.boussinesq"}


def test_study_thresholds_bounds_and_gates(study_runs, tmp_path):
    suite, runs, _ = study_runs
    study = suite.regimes[0]
    res = regime_map.evaluate(study, runs)
    assert not res["missing"]
    # u_max, constant: d = 0.25 eps -> 1 % at 0.04, 5 % at 0.2 (a sweep point: reached there)
    t = res["thresholds"]["constant"]["u_max"]
    assert t["0.01"]["epsilon"] == pytest.approx(0.04, rel=1e-9) and t["0.05"]["epsilon"] == pytest.approx(0.2)
    assert res["thresholds"]["constant"]["nu_hot"]["0.01"]["kind"] == "above"
    # Ra sensitivity: every synthetic q ~ Ra^0.5 -> slope 0.5 to O(step^2), beta bound 1 %/0.5 = 2 %
    assert res["ra_sensitivity"]["beta_bound"]["0.01"] == pytest.approx(0.02, rel=1e-3)
    # property effect: (1 + 0.12 e)/(1 + 0.25 e) - 1 reaches 1 % in u_max near e = 0.08
    pb = res["property_effect"]["bound"]["0.01"]
    assert pb["metric"] == "u_max" and 0.07 < pb["epsilon"] < 0.09
    assert pb["variation"] == pytest.approx(regime_map.sutherland_variation(600.0, pb["epsilon"]))
    # the record gate needs the file: missing -> fail, written -> pass, a moved threshold -> fail
    by = {g["name"]: g for g in study_gates.evaluate(suite, runs)}
    assert by["rg/record"]["status"] == "fail" and "no regime thresholds file" in by["rg/record"]["note"]
    write_json_checked(study.record, thresholds.record_of(suite, study, res, runs))
    by = {g["name"]: g for g in study_gates.evaluate(suite, runs)}
    assert {n: g["status"] for n, g in by.items()} == {n: "pass" for n in by}, by
    assert by["rg/limit"]["value"] == pytest.approx(0.25 * 0.01)
    assert by["rg/order"]["value"] == pytest.approx(2.0, abs=0.01)
    assert by["rg/grid"]["value"] == pytest.approx(0.05, rel=1e-6)
    assert by["air/mu_variation"]["reference"] == pytest.approx(pb["variation"])
    moved = json.loads(study.record.read_text())
    moved["regime"]["thresholds"]["constant"]["u_max"]["0.01"]["epsilon"] *= 1.01
    write_json_checked(study.record, moved)
    assert next(g for g in study_gates.evaluate(suite, runs) if g["name"] == "rg/record")["status"] == "fail"


def test_a_deviation_that_falls_fails_the_monotonic_gate_and_a_wrong_order_fails_order(study_runs):
    suite, runs, _ = study_runs
    bad = next(r for r in runs if r.case_id == "rg.constant.eps0.05" and r.level == 20)
    bad.record = {**bad.record, "metrics": {**bad.record["metrics"], "nu_hot": BASE["nu_hot"] * (1 + 0.03 * 0.05)}}
    by = {g["name"]: g for g in study_gates.evaluate(suite, runs)}
    assert by["rg/monotonic"]["status"] == "fail" and "constant nu_hot 0.05->0.1" in by["rg/monotonic"]["note"]
    assert by["rg/order"]["status"] == "fail"          # nu_hot's d now grows as eps^5.3 from 0.02 to 0.05


def test_report_has_the_regime_figure_and_tables(study_runs, tmp_path):
    from verification.report import write_report

    suite, runs, _ = study_runs
    gates = study_gates.evaluate(suite, runs)
    summary = write_report(tmp_path / "rep", suite, runs, gates, elapsed_s=0.0)
    html = (tmp_path / "rep" / "index.html").read_text()
    assert 'id="fig-regime_map"' in html and "Regime map rg" in html and "Real-gas checks air" in html
    assert summary["regimes"][0]["thresholds"]["constant"]["u_max"]["0.01"]["kind"] == "interpolated"
    rows = (tmp_path / "rep" / "regimes.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 3 * 2                  # laws x metrics x levels
    assert "mu_variation" in (tmp_path / "rep" / "real_gas.csv").read_text()


def test_bad_regime_tables_name_the_key(tmp_path):
    for old, new, key in (('check = "limit"', 'check = "slope"', "check"),
                          ("epsilon = 0.01\n", "epsilon = 0.03\n", "epsilon"),
                          ('bounds = "rg"', 'bounds = "other"', "bounds"),
                          ("grid = 10", "grid = 20", "grid"),
                          ('check = "mu_variation"', 'check = "mu"', "check")):
        path = tmp_path / "bad.toml"
        assert old in SUITE, old
        path.write_text(SUITE.replace(old, new, 1))
        with pytest.raises(SceneError) as err:
            load_suite(str(path))
        assert err.value.key.endswith(key), (old, str(err.value))


def _state(eps, law="constant", T0=600.0):
    return coolprop_checks.State(T0=T0, p0=101325.0, epsilon=eps, T_cold=T0 * (1 - eps), T_hot=T0 * (1 + eps), law=law)


BOUNDS = coolprop_checks.Bounds(level=0.01, beta=0.017, beta_source="test", properties=0.08, properties_source="test")


def test_coolprop_checks_of_air():
    small = {c.name: c for c in coolprop_checks.run_checks(_state(0.005), BOUNDS)}
    assert all(c.within for c in small.values()), small
    # air at 1 atm near 600 K: Z - 1 ~ 4e-4 (CoolProp, Lemmon et al. 2000); mu ~ T^0.7 so 2 eps x 0.7
    assert 1e-4 < small["ideal_gas_Z"].value < 1e-3
    assert small["mu_variation"].value == pytest.approx(0.7 * 0.01, rel=0.1)
    wide = {c.name: c for c in coolprop_checks.run_checks(_state(0.6, "sutherland"), BOUNDS)}
    assert not wide["mu_variation"].within and not wide["k_variation"].within
    # Sutherland's mu*(T) within about 2 % of air's over 240-960 K (White 2006, Table 1-2)
    assert wide["law_mu"].value < 0.025
    with pytest.raises(SceneError, match="fluid.epsilon"):
        coolprop_checks.state_of({"fluid": {"epsilon": None}, "domain": {}})


class FakeSphExecutor(FakeExecutor):
    """FiPy tasks as :class:`FakeExecutor` (the map's grid); SPH tasks the same solution 1 % high in nu_hot
    and u_max (a resolution bias), with no p_th_ratio in the Boussinesq run (as the SPH core reports)."""

    def run(self, tasks, use_cache=True):
        for i, (solver, scene) in enumerate(tasks):
            if solver != "sph":
                yield from ((i, rec) for _, rec in super().run([(solver, scene)]))
                continue
            self.tasks += 1
            fluid, m = scene["fluid"], dict(BASE)
            if "buoyancy_nonboussinesq" in scene["effects"]:
                for k, (c, p) in COEF[fluid["properties"]].items():
                    m[k] *= 1 + c * fluid["epsilon"] ** p
            else:
                m.pop("p_th_ratio")
            m["nu_hot"] *= 1.01
            m["u_max"] *= 1.01
            yield i, {"status": "ok", "metrics": m, "scene": scene, "wall_time_s": 0.0}


def test_the_sph_side_of_a_regime_study(tmp_path):
    """``[regime.sph]`` adds SPH cases (one Boussinesq, one per law and epsilon of its subset) at its level,
    with its run overrides; with a bias common to every SPH run the SPH deviations equal FiPy's (the bias
    cancels in q_nonB / q_B) and each SPH value sits 1 % from FiPy's; the Boussinesq p_th/p0 is 1; a bad
    key of the table is named."""
    path = tmp_path / "regimes.toml"
    path.write_text(SUITE.replace('  [[regime.check]]\n', '  [regime.sph]\n  level = 12\n  epsilons = [0.1, 0.2, 0.4]\n'
                                  '  properties = ["constant"]\n  set = ["run.t_end=3"]\n  [[regime.check]]\n', 1))
    suite = load_suite(str(path))
    study = suite.regimes[0]
    sph = [c for c in suite.cases if c.solver == "sph"]
    assert [c.id for c in sph] == ["rg.sph.boussinesq", "rg.sph.constant.eps0.1", "rg.sph.constant.eps0.2",
                                   "rg.sph.constant.eps0.4"]
    assert all(c.levels == [12] and c.overrides[-1] == "run.t_end=3" and c.study == "rg" for c in sph)
    runs = plan(suite)
    execute(suite, runs, FakeSphExecutor(), RunStore(tmp_path / "store"), log=lambda s: None)
    res = regime_map.evaluate(study, runs)["sph"]
    assert not res["missing"] and res["boussinesq"]["p_th_ratio"] == 1.0
    fv = {(p["properties"], p["epsilon"]): p for p in regime_map.evaluate(study, runs)["points"]}
    for p in res["points"]:
        for m in ("nu_hot", "u_max", "p_th_ratio"):
            assert p["deviation"][m] == pytest.approx(fv[("constant", p["epsilon"])]["deviation"][m], rel=1e-9)
        assert p["against_fipy"]["nu_hot"] == pytest.approx(0.01, rel=1e-9)
        assert p["against_fipy"]["p_th_ratio"] == pytest.approx(0.0, abs=1e-12)
    assert res["thresholds"]["constant"]["u_max"]["0.05"]["epsilon"] == pytest.approx(0.2)
    bad = tmp_path / "bad.toml"
    bad.write_text(SUITE.replace('  [[regime.check]]\n', '  [regime.sph]\n  level = 12\n  epsilons = [0.3]\n'
                                 '  [[regime.check]]\n', 1))
    with pytest.raises(SceneError) as err:
        load_suite(str(bad))
    assert err.value.key == "regime 'rg'.sph.epsilons"
