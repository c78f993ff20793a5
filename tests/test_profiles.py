"""Profile gates (``of = "profile"``): the deviation of a centreline profile from another case's, on
profiles whose answer is known, and the suite file's checks of such a gate."""
import copy
import math

import numpy as np
import pytest

from sphv_common.errors import SceneError
from sphv_common.scene import SCENE_DIR, load_scene
from verification.gates import evaluate_gate
from verification.harness import Run
from verification.profiles import deviation
from verification.suite_file import load_suite

PTS = np.linspace(0.0, 1.0, 101)
SUITE = '''
name = "profiles"
[[case]]
id = "a"
scene = "cavity_boussinesq"
solver = "sph"
levels = [40]
metrics = ["nu_hot"]
  [[case.gate]]
  metric = "{metric}"
  of = "profile"
  at = 40
  reference = {reference}
  {bound}
  reason = "a test bound"
[[case]]
id = "b"
scene = "cavity_boussinesq"
solver = "fv"
levels = [24, 64]
metrics = ["nu_hot"]
'''


def _record(u, v, T, hot=0.5, cold=-0.5):
    scene = load_scene(SCENE_DIR / "cavity_boussinesq.toml")
    scene["domain"]["left"]["temperature"], scene["domain"]["right"]["temperature"] = hot, cold
    return {"status": "ok", "scene": scene,
            "metrics": {"profile_points": PTS.tolist(), "u_profile": list(u), "v_profile": list(v), "T_profile": list(T)}}


def _fields():
    u = 30.0 * np.sin(2 * np.pi * PTS)           # max |u| = 30
    v = 60.0 * np.sin(2 * np.pi * PTS) ** 3
    T = 0.5 - PTS                                 # hot +1/2 at x = 0, cold -1/2 at x = 1
    return u, v, T


def test_a_bump_at_one_point_is_its_height_over_the_reference_maximum():
    u, v, T = _fields()
    ref = _record(u, v, T)
    bumped = u.copy()
    bumped[37] += 0.9                              # 0.9 / 30 = 3 %
    d, note = deviation(_record(bumped, v, T), ref, "u_profile")
    assert d == pytest.approx(0.03, rel=1e-12)
    assert "0.37" in note and "3.00% without the two wall points" in note
    assert deviation(ref, ref, "v_profile")[0] == 0.0


def test_temperature_is_compared_as_theta_of_each_runs_own_walls():
    u, v, T = _fields()
    ref = _record(u, v, T)                                     # walls +-1/2
    same = _record(u, v, 300.0 + 20.0 * (1.0 - PTS), hot=320.0, cold=300.0)   # the same theta in kelvin
    assert deviation(same, ref, "T_profile")[0] == pytest.approx(0.0, abs=1e-12)
    warm = _record(u, v, T + 0.01)                            # 0.01 of the unit wall difference
    assert deviation(warm, ref, "T_profile")[0] == pytest.approx(0.01, rel=1e-9)


def test_no_deviation_where_the_profiles_cannot_be_compared():
    u, v, T = _fields()
    ref = _record(u, v, T)
    other = _record(u, v, T)
    other["metrics"]["profile_points"] = np.linspace(0.0, 1.0, 101)[::-1].tolist()
    assert deviation(other, ref, "u_profile") == (None, "the two profiles are sampled at different points")
    assert deviation(ref, ref, "nu_hot")[0] is None
    del other["metrics"]["T_profile"]
    d, note = deviation(other, ref, "T_profile")
    assert d is None and "missing from the run's record" in note


def _suite(tmp_path, metric="u_profile", reference='{ case = "b" }', bound="max = 0.02"):
    path = tmp_path / "s.toml"
    path.write_text(SUITE.format(metric=metric, reference=reference, bound=bound))
    return load_suite(str(path))


def _runs(case_rec, ref_recs):
    mk = lambda cid, solver, level, rec, source="computed": Run(cid, solver, level, "h", "k", "d", record=rec,
                                                                 source=source)
    return [mk("a", "sph", 40, case_rec)] + [mk("b", "fv", lvl, rec) for lvl, rec in ref_recs]


def test_a_profile_gate_reads_the_reference_at_its_finest_level(tmp_path):
    suite = _suite(tmp_path)
    case = suite.cases[0]
    u, v, T = _fields()
    coarse, fine = _record(u * 1.1, v, T), _record(u, v, T)
    run = _record(u + 0.3, v, T)                              # 0.3 / 30 = 1 % from the fine grid
    out = evaluate_gate(case.gates[0], case, _runs(run, [(24, coarse), (64, fine)]))
    assert out["status"] == "pass" and out["value"] == pytest.approx(0.01, rel=1e-9)
    assert "finest level (64)" in out["reference_source"]
    out = evaluate_gate(case.gates[0], case, _runs(_record(u + 0.9, v, T), [(24, coarse), (64, fine)]))
    assert out["status"] == "fail" and out["value"] == pytest.approx(0.03, rel=1e-9)
    broken = copy.deepcopy(fine)
    broken["status"] = "diverged"
    out = evaluate_gate(case.gates[0], case, _runs(run, [(24, coarse), (64, broken)]))
    assert out["status"] == "fail" and out["value"] is None and "did not end ok" in out["note"]


def test_a_value_gate_can_read_another_case_at_its_finest_level(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text(SUITE.format(metric="u_profile", reference='{ case = "b" }', bound="max = 0.02") + '''
[[case]]
id = "c"
scene = "cavity_boussinesq"
solver = "sph"
levels = [40]
metrics = ["nu_max"]
  [[case.gate]]
  metric = "nu_max"
  at = 40
  reference = { case = "b", of = "finest" }
  tolerance = 0.03
  reason = "a test bound"
''')
    suite = load_suite(str(path))
    case = suite.cases[-1]
    rec = lambda x: {"status": "ok", "metrics": {"nu_max": x}}
    runs = [Run("c", "sph", 40, "h", "k", "d", record=rec(7.9)),
            Run("b", "fv", 24, "h", "k", "d", record=rec(9.0)), Run("b", "fv", 64, "h", "k", "d", record=rec(7.8))]
    out = evaluate_gate(case.gates[0], case, runs)
    assert out["reference"] == 7.8 and out["status"] == "pass"
    assert math.isclose(out["error"], 0.1 / 7.8)


@pytest.mark.parametrize("metric, reference, bound, key, words", [
    ("nu_hot", '{ case = "b" }', "max = 0.02", ".metric", "compares one of u_profile, v_profile, T_profile"),
    ("u_profile", '{ table = "de_vahl_davis_1983", Ra = 1e4, quantity = "u_max" }', "max = 0.02", ".reference",
     "compares with another case"),
    ("u_profile", '{ case = "b", of = "richardson" }', "max = 0.02", ".reference", "compares with another case"),
    ("u_profile", '{ case = "b" }', "tolerance = 0.02", ".max", "bounded by 'max'"),
    ("u_profile", '{ case = "b", of = "slope" }', "max = 0.02", ".reference.of", "expected one of richardson"),
])
def test_a_bad_profile_gate_names_its_key(tmp_path, metric, reference, bound, key, words):
    with pytest.raises(SceneError, match=words) as err:
        _suite(tmp_path, metric, reference, bound)
    assert err.value.key.endswith(key), err.value.key


def test_the_report_draws_each_case_beside_its_reference(tmp_path):
    from verification.report.figures import profile_comparison
    suite = _suite(tmp_path)
    u, v, T = _fields()
    runs = _runs(_record(u + 0.3, v, T), [(24, _record(u * 1.1, v, T)), (64, _record(u, v, T))])
    fig = profile_comparison(suite, runs, {})
    assert fig["id"] == "profile_comparison" and len(fig["png"]) > 1000
    broken = _runs(_record(u, v, T), [(64, dict(_record(u, v, T), status="diverged"))])
    assert profile_comparison(suite, broken, {}) is None        # no reference to draw against: no figure


def test_the_probe_bias_command_returns_a_linear_profile_unchanged_and_smooths_a_curved_one():
    """``python -m verification.probe_bias`` lays a reference's profiles on a cavity's lattice and probes
    them back with the solver's MLS probe, here the linear one (``numerics.wall_image = "linear"``). A linear profile comes back to round-off, beside the
    walls too (the fit reproduces linear fields on any arrangement). At a point the lattice surrounds
    symmetrically the first moments vanish and the fit is the kernel-weighted mean of its neighbours, so
    a sine's peak comes back as that mean, computed here from the kernel itself."""
    from scipy.interpolate import CubicSpline

    from sph_core.kernel import w
    from sph_core.simulation import Simulation
    from verification.probe_bias import probed

    u, v, T = _fields()
    line = _record(3.0 * PTS - 1.0, 2.0 - 5.0 * PTS, T)
    linear = ["numerics.wall_image='linear'"]
    got = probed(line, 20, linear)
    assert np.max(np.abs(got["u_profile"] - (3.0 * PTS - 1.0))) < 1e-12
    assert np.max(np.abs(got["v_profile"] - (2.0 - 5.0 * PTS))) < 1e-12

    curved = probed(_record(u, v, T), 20, linear)
    peak = 25                                     # y = 1/4 on x = 1/2: between lattice rows and columns
    h = Simulation(load_scene(SCENE_DIR / "cavity_boussinesq.toml", ["resolution=20"])).params.h
    c = (np.arange(20) + 0.5) / 20
    x, y = np.meshgrid(c, c, indexing="ij")
    r2 = ((x - 0.5) ** 2 + (y - 0.25) ** 2).ravel()
    wt = np.array([w(r, h) if r < 4 * h * h else 0.0 for r in r2])
    laid = CubicSpline(PTS, u)(y.ravel())         # the profile as the command lays it on the particles
    expected = np.sum(wt * laid) / np.sum(wt)
    assert curved["u_profile"][peak] == pytest.approx(expected, rel=1e-12)
    assert 0.0 < 1.0 - expected / 30.0 < 0.05    # the smoothing: 2.3 % at h = 1.3 / 20


def test_the_quadratic_probe_returns_linear_profiles_and_a_curved_peak_nearly_unchanged():
    """The cavity scene's own probe since 2026-12-21 is the quadratic fit: linear profiles come back to
    round-off of its 6x6 solve (1.2e-10 measured), and the sine's peak between lattice rows within
    0.2 % of its 30, where the linear fit's kernel mean is 2.3 % low (the test above)."""
    from verification.probe_bias import probed

    u, v, T = _fields()
    got = probed(_record(3.0 * PTS - 1.0, 2.0 - 5.0 * PTS, T), 20)
    assert np.max(np.abs(got["u_profile"] - (3.0 * PTS - 1.0))) < 1e-8
    assert np.max(np.abs(got["v_profile"] - (2.0 - 5.0 * PTS))) < 1e-8
    curved = probed(_record(u, v, T), 20)
    assert abs(curved["u_profile"][25] / 30.0 - 1.0) < 0.002
