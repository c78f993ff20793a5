"""Stability studies (``[[stability]]``, ``verification.stability``): the suite format, the verdicts on
histories whose answer is known, and two real coarse cases through the harness and its store."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sphv_common.errors import SceneError
from sphv_common.scene import load_scene
from verification.harness import Run
from verification.stability import outcome
from verification.store import RunStore
from verification.suite_file import load_suite
from verification.verify import run_suite
from verification.executor import LocalExecutor

from .conftest import SCENES

STUDY = '''
name = "stab"
[[case]]
id = "other"
scene = "conduction"
solver = "sph"
levels = [8]
[[stability]]
id = "stability.x"
scene = "cavity_boussinesq"
set = [{set}]
level = 16
{extra}
'''


def _suite(tmp_path, extra='expect = "steady"\nwhy = "a test"', overrides='"run.t_end=40"'):
    path = tmp_path / "stab.toml"
    path.write_text(STUDY.format(extra=extra, set=overrides))
    return load_suite(str(path))


@pytest.mark.parametrize("extra, key", [
    ('expect = "steady"', "why"),
    ('expect = "sometimes"\nwhy = "w"', "expect"),
    ('expect = "steady"\nmonitor = "density"\nwhy = "w"', "monitor"),
    ('expect = "stops"\nmonitor = "pressure"\nwhy = "w"', "monitor"),
    ('expect = "steady"\nsteady_tolerance = 0\nwhy = "w"', "steady_tolerance"),
    ('expect = "steady"\nreference = "fv.none"\nwhy = "w"', "reference"),
    ('expect = "steady"\nwhy = "w"\nbogus = 1', "bogus"),
])
def test_a_bad_stability_table_names_its_key(tmp_path, extra, key):
    with pytest.raises(SceneError) as err:
        _suite(tmp_path, extra)
    assert err.value.key.endswith(key), str(err.value)


def _run(suite, status, t_reached, t_flat=10.0, t_end=40.0):
    """A run of the study's case with a synthetic history: KE and the wall heats ramp until ``t_flat``
    and are constant after it, sampled every 0.5 up to ``t_reached``."""
    case = suite.case("stability.x")
    scene = load_scene(case.scene, case.overrides + ["resolution=16"])
    t = np.arange(1, int(round(t_reached / 0.5)) + 1) * 0.5
    ramp = np.minimum(t, t_flat) / t_flat
    hist = {"t": t.tolist(), "kinetic_energy": (0.01 * ramp).tolist(), "heat_left": (2.0 * ramp).tolist(),
            "heat_right": (-2.0 * ramp).tolist(), "max_density_error": (0.01 * ramp).tolist(),
            "rms_mach": (0.02 * ramp).tolist(), "dt": [1e-3] * t.size, "escaped": [0.0] * t.size}
    rec = {"status": status, "t_end": t_reached, "history": hist, "metrics": {}, "scene": scene}
    return [Run("stability.x", "sph", 16, "h", "k", "d", scene, record=rec, source="computed")]


def test_the_time_to_steady_state_and_the_verdicts_on_known_histories(tmp_path):
    """Flat from t = 10 with a 5-unit window: the criterion first reads 0 at t = 15 (both half-windows
    flat). t_end 40: steady by t_end / 2, pass; t_end 25: steady later than 12.5, fail; a history that
    never flattens fails; "bounded" passes without steady state but not when a monitor stopped it;
    "stops" passes on the named monitor only, and fails a run that did not stop."""
    steady = _suite(tmp_path)
    row = outcome(steady.stability[0], steady.case("stability.x"), _run(steady, "ok", 40.0))
    assert row["t_steady"] == pytest.approx(15.0) and row["verdict"] == "pass", row["note"]
    assert row["peaks"]["density"] == pytest.approx(0.01 / 0.02) and row["peaks"]["dt_min_over_first"] == 1.0

    late = _suite(tmp_path, overrides='"run.t_end=25"')
    row = outcome(late.stability[0], late.case("stability.x"), _run(late, "ok", 25.0))
    assert row["t_steady"] == pytest.approx(15.0) and row["verdict"] == "fail" and "t_end / 2" in row["note"]

    row = outcome(steady.stability[0], steady.case("stability.x"), _run(steady, "ok", 40.0, t_flat=1e3))
    assert row["t_steady"] is None and row["verdict"] == "fail"

    bounded = _suite(tmp_path, 'expect = "bounded"\nwhy = "w"')
    row = outcome(bounded.stability[0], bounded.case("stability.x"), _run(bounded, "ok", 40.0, t_flat=1e3))
    assert row["verdict"] == "pass" and "not steady" in row["note"]
    trip = "monitor: density: |rho/rho0 - 1| = 0.03 > 0.02 (run.max_density_error) at t = 7, particle 3"
    row = outcome(bounded.stability[0], bounded.case("stability.x"), _run(bounded, trip, 7.0))
    assert row["verdict"] == "fail"

    stops = _suite(tmp_path, 'expect = "stops"\nmonitor = "density"\nwhy = "beyond it"')
    row = outcome(stops.stability[0], stops.case("stability.x"), _run(stops, trip, 7.0))
    assert row["verdict"] == "pass" and "beyond the method: beyond it" in row["note"]
    mach = "monitor: mach: rms Mach number 0.4 > 0.3 (run.max_mach) at t = 7, particle 3"
    assert outcome(stops.stability[0], stops.case("stability.x"), _run(stops, mach, 7.0))["verdict"] == "fail"
    row = outcome(stops.stability[0], stops.case("stability.x"), _run(stops, "ok", 40.0))
    assert row["verdict"] == "fail" and "out of date" in row["note"]
    assert "run.checkpoint_every = 0" in outcome(stops.stability[0], stops.case("stability.x"),
                                                 _run(stops, trip, 7.0))["note"]

    # a case that checkpoints must keep its last good checkpoint when it stops past the first one
    ck = _suite(tmp_path, 'expect = "stops"\nmonitor = "density"\nwhy = "beyond it"',
                '"run.t_end=40", "run.checkpoint_every=2"')
    lost = _run(ck, trip, 7.0)
    row = outcome(ck.stability[0], ck.case("stability.x"), lost)
    assert row["verdict"] == "fail" and "no checkpoint was kept" in row["note"]
    lost[0].record["kept_checkpoint"] = {"path": "/somewhere", "t": 6.0}
    row = outcome(ck.stability[0], ck.case("stability.x"), lost)
    assert row["verdict"] == "pass" and "(t = 6) kept in /somewhere" in row["note"]
    early = outcome(ck.stability[0], ck.case("stability.x"), _run(ck, trip.replace("t = 7", "t = 1.5"), 1.5))
    assert early["verdict"] == "pass" and "before the first" in early["note"]


def test_a_warm_started_case_is_steady_and_on_for_as_long_again_from_its_start(tmp_path):
    """Warm from t = 20, flat from t = 30 (5-unit window: the criterion reads 0 at t = 35, 15 units after
    the start): t_end 60 is on for as long again (25 more), t_end 45 is not (10 more), though both are
    past t_end / 2 counted from 0."""
    for t_end, verdict in ((60.0, "pass"), (45.0, "fail")):
        suite = _suite(tmp_path, overrides=f'"run.t_end={t_end}"')
        run = _run(suite, "ok", t_end, t_flat=30.0)[0]
        h = run.record["history"]
        keep = [i for i, t in enumerate(h["t"]) if t > 20.0]
        run.record["history"] = {k: [v[i] for i in keep] for k, v in h.items()}
        run.record["started_from"] = {"t": 20.0}
        row = outcome(suite.stability[0], suite.case("stability.x"), [run])
        assert row["t_steady"] == pytest.approx(35.0) and row["t_start"] == 20.0
        assert row["verdict"] == verdict, row["note"]
        if verdict == "fail":
            assert "halfway from its warm start at t = 20 to t_end, 32.5" in row["note"]


REAL = '''
name = "stab-real"
[[stability]]
id = "stability.on_purpose"
scene = "cavity_boussinesq"
set = ["fluid.Ra=1e4", "numerics.c0_factor=1", "run.t_end=20", "run.checkpoint_every=0.5"]
level = 12
expect = "stops"
monitor = "density"
why = "c0 = U_b"
[[stability]]
id = "stability.jittered"
scene = "cavity_boussinesq"
set = ["fluid.Ra=1e4", "initial.jitter=0.2", "run.t_end=3"]
level = 12
expect = "bounded"
why = "a disordered start"
'''


def test_coarse_hard_cases_through_the_harness_and_a_tripped_run_is_stored(tmp_path, monkeypatch):
    """Issue #11 in ``make test`` at coarse resolution: a sound speed of U_b stops on the density monitor
    (the study passes: it expects that), a start jittered by 0.2 dx runs bounded with every monitor
    green, and each gate says so; the tripped run is a complete result, stored like an "ok" one, so the
    second run of the suite computes nothing; its last good checkpoint (it checkpoints every 0.5 and
    trips at t = 1.24) is kept, named in the record and the verdict, and readable, while the run that
    ended well leaves no folder behind."""
    from sph_core.output import read_checkpoint
    monkeypatch.setenv("SPHV_CACHE", str(tmp_path / "cache"))
    path = tmp_path / "real.toml"
    path.write_text(REAL)
    suite = load_suite(str(path))
    store = RunStore(tmp_path / "store")
    runs, gates = run_suite(suite, LocalExecutor(1), store, log=lambda s: None)
    by = {g["name"]: g for g in gates}
    assert by["stability.on_purpose/outcome"]["status"] == "pass", by["stability.on_purpose/outcome"]["note"]
    assert by["stability.jittered/outcome"]["status"] == "pass", by["stability.jittered/outcome"]["note"]
    trip = next(r for r in runs if r.case_id == "stability.on_purpose")
    assert trip.record["status"].startswith("monitor: density:")
    hist = trip.record["history"]
    assert len(hist["max_density_error"]) == len(hist["t"]) >= 1
    kept = trip.record["kept_checkpoint"]
    assert kept is not None and 0.5 <= kept["t"] < trip.record["t_end"]
    assert kept["t"] == pytest.approx(0.5 * math.floor(trip.record["t_end"] / 0.5), rel=1e-9)
    fields, meta = read_checkpoint(Path(kept["path"]))
    assert meta["t"] == kept["t"] and fields["x"].size > 0
    assert f"t = {kept['t']:.4g}) kept in" in by["stability.on_purpose/outcome"]["note"]
    assert not (tmp_path / "cache" / "sph-work").exists() or not any((tmp_path / "cache" / "sph-work").iterdir())
    assert [p.name for p in (tmp_path / "cache" / "sph-kept").iterdir()] == [Path(kept["path"]).name]
    lines = []
    again, _ = run_suite(suite, LocalExecutor(1), store, log=lines.append)
    assert "2 from the store" in lines[0] and "0 to compute" in lines[0], lines[0]
    assert all(r.source == "store" for r in again)


def test_the_run_verdict_counts_from_a_warm_runs_start():
    """``python -m verification.run_verdict``: a history that settles at once is steady one criterion
    window after its first sample. From rest (t0 = 0) over t = 0-8 that is t = 5, more than half of 8:
    not on for as long again. The same history shifted to a warm start at t0 = 30 (t = 30-40) is steady
    at 35, half of the 10 units run: it passes. A run a monitor stopped fails whatever its history."""
    import numpy as np

    from sphv_common.scene import load_scene
    from verification.run_verdict import verdict

    scene = load_scene("cavity_boussinesq", ["run.t_end=8"])
    def result(t0, t_end, **extra):
        t = np.round(np.arange(t0, t_end + 1e-9, 0.5), 10)
        one = [1.0] * t.size
        history = {"t": list(t), "kinetic_energy": one, "heat_left": one, "heat_right": [-1.0] * t.size,
                   "max_density_error": [0.005] * t.size, "rms_mach": [0.01] * t.size, "dt": one, "escaped": [0] * t.size}
        return {"status": "ok", "scene": scene, "t_end": t_end, "history": history, **extra}
    ok, text = verdict(result(0.0, 8.0), 1e-3)
    assert not ok and "steady at t = 5" in text and "not on for as long again" in text
    ok, text = verdict(result(30.0, 40.0, started_from={"t": 30.0}), 1e-3)
    assert ok and "steady at t = 35" in text
    ok, text = verdict(dict(result(30.0, 40.0, started_from={"t": 30.0}), status="monitor: density: ..."), 1e-3)
    assert not ok and "monitor: density" in text
