"""Warm starts in the harness (a suite case's ``start_from``, ``verification.harness``): the start run is
computed once and its final state kept in the store, the warm run's key and record name it, a stored
state serves again, a lost or damaged one is recomputed, the bad set-ups are refused before anything
runs, and a cost gate reads no stepping time from a resumed run."""
import pytest

from sphv_common.errors import SceneError
from verification import gates as gates_mod
from verification.executor import LocalExecutor
from verification.harness import Run, plan
from verification.store import RunStore
from verification.suite_file import load_suite
from verification.verify import run_suite

SUITE = '''
name = "warm"
[[case]]
id = "sph.rest"
scene = "cavity_boussinesq"
solver = "sph"
set = ["fluid.Ra=1e3", "run.t_end=0.5"]
levels = [10]
metrics = ["nu_hot"]
[[case]]
id = "sph.warm"
scene = "cavity_boussinesq"
solver = "sph"
set = ["fluid.Ra=1e3", "run.t_end=1.0"]
levels = [16]
start_from = {{ level = 10, set = [{start_set}] }}
metrics = ["nu_hot"]
  [[case.gate]]
  metric = "chain_wall_time_s"
  max = 600
  reason = "a loose bound for the test: the chain takes a few seconds"
'''


def _suite(tmp_path, start_set='"run.t_end=0.5"', extra=""):
    path = tmp_path / "warm.toml"
    path.write_text(SUITE.format(start_set=start_set) + extra)
    return load_suite(str(path))


def test_the_start_run_is_computed_once_kept_and_served_again(tmp_path):
    suite = _suite(tmp_path)
    store = RunStore(tmp_path / "store")
    logs = []
    runs, gates = run_suite(suite, LocalExecutor(1), store, log=logs.append)
    rest, warm = runs
    strip = lambda rec: {k: v for k, v in rec.items() if k != "harness"}      # noqa: E731 (case names differ)
    assert strip(warm.start.record) == strip(rest.record)
    # the start run is the case sph.rest's run (the same scene, level and code): one computation serves both
    assert warm.start.key == rest.key and warm.key != rest.key
    assert [r.source for r in runs] == ["computed", "computed"]
    assert any("2 to compute" in s for s in logs) and not any("start run" in s for s in logs), logs
    assert store.get_state(rest.key)[1] == "hit"
    started = warm.record["started_from"]
    assert started["path"] == f"store:{rest.key}" and started["resolution"] == 10
    assert started["t"] == rest.record["t_end"] == 0.5
    assert started["wall_time_s"] == rest.record["wall_time_s"]
    assert started["chain_wall_time_s"] == pytest.approx(rest.record["wall_time_s"] + warm.record["wall_time_s"])
    assert warm.record["harness"]["start"] == rest.key and warm.record["t_end"] == pytest.approx(1.0)
    assert warm.record["resumed_from_t"] == 0.5 and not started["chain_resumed"]
    by = {g["name"]: g for g in gates}
    assert by["sph.warm/chain_wall_time_s:value@finest"]["status"] == "pass"
    assert by["sph.warm/chain_wall_time_s:value@finest"]["value"] == pytest.approx(started["chain_wall_time_s"])

    from verification.report import write_report
    summary = write_report(tmp_path / "rep", suite, runs, gates, elapsed_s=0.0)
    row = next(r for r in summary["runs"] if r["case"] == "sph.warm")
    assert row["started_from"] == {"level": 10, "key": rest.key, "chain_wall_time_s": started["chain_wall_time_s"]}
    assert "warm from level 10; the chain" in (tmp_path / "rep" / "report.md").read_text()

    # again: both from the store, nothing computed
    runs2, _ = run_suite(suite, LocalExecutor(1), store, log=lambda s: None)
    assert [r.source for r in runs2] == ["store", "store"]
    assert runs2[1].record["metrics"]["nu_hot"] == warm.record["metrics"]["nu_hot"]

    # the warm run lost: recomputed from the stored state, the start run not run again
    store.path(warm.key).unlink()
    logs = []
    runs3, _ = run_suite(suite, LocalExecutor(1), store, log=logs.append)
    assert [r.source for r in runs3] == ["store", "computed"]
    assert runs3[1].start.source == "store" and not any("start run" in s for s in logs), logs
    assert runs3[1].record["started_from"]["path"] == started["path"]

    # the state lost as well: the start run is computed again first (its record alone does not serve)
    store.path(warm.key).unlink()
    store.state_path(rest.key).unlink()
    logs = []
    runs4, _ = run_suite(suite, LocalExecutor(1), store, log=logs.append)
    assert [r.source for r in runs4] == ["store", "computed"] and runs4[1].start.source == "computed"
    assert any("after 1 start run of warm starts" in s for s in logs), logs
    assert store.get_state(rest.key)[1] == "hit"

    # a damaged state is said so and recomputed, never laid on
    store.path(warm.key).unlink()
    raw = bytearray(store.state_path(rest.key).read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    store.state_path(rest.key).write_bytes(bytes(raw))
    assert store.get_state(rest.key)[1] == "damaged"
    logs = []
    runs5, _ = run_suite(suite, LocalExecutor(1), store, log=logs.append)
    assert any("damaged final state of sph.warm.start@10" in s for s in logs), logs
    assert runs5[1].source == "computed" and store.get_state(rest.key)[1] == "hit"

    # the run recomputed for its own case (a damaged record) with no state: the older state goes with it
    path = store.path(rest.key)
    path.write_text(path.read_text().replace('"status": "ok"', '"status": "OK"', 1))
    case_only = load_suite(str(tmp_path / "warm.toml"))
    case_only.cases = case_only.cases[:1]
    runs6, _ = run_suite(case_only, LocalExecutor(1), store, log=lambda s: None)
    assert runs6[0].source == "computed" and store.get_state(rest.key)[1] == "missing"


@pytest.mark.parametrize("start_set, scene, key, words", [
    ('"run.t_end=0.5", "fluid.Ra=1e4"', "cavity_boussinesq", "case 'sph.warm'.start_from", "fluid.Ra"),
    ('"run.t_end=1.5"', "cavity_boussinesq", "case 'sph.warm'.start_from", "run.t_end"),
    ('"run.t_end=0.5"', "cavity_nonboussinesq", "case 'sph.warm'.start_from", "Boussinesq scenes only"),
])
def test_a_start_run_that_does_not_fit_is_refused_before_anything_runs(tmp_path, start_set, scene, key, words):
    suite = _suite(tmp_path, start_set=start_set)
    suite.case("sph.warm").scene = suite.case("sph.rest").scene.with_name(f"{scene}.toml")
    with pytest.raises(SceneError, match=words) as err:
        plan(suite)
    assert err.value.key == key


@pytest.mark.parametrize("table, key, words", [
    ("{ level = 10, set = [] }", "case 'fv.x'.start_from", "cannot start from another run"),
])
def test_a_solver_without_warm_starts_is_refused(tmp_path, table, key, words):
    extra = f'''
[[case]]
id = "fv.x"
scene = "cavity_boussinesq"
solver = "fv"
levels = [16]
start_from = {table}
metrics = ["nu_hot"]
'''
    with pytest.raises(SceneError, match=words) as err:
        _suite(tmp_path, extra=extra)
    assert err.value.key == key


@pytest.mark.parametrize("table, key", [
    ("{ level = 1 }", "case 'sph.warm'.start_from.level"),
    ("{ set = [] }", "case 'sph.warm'.start_from.level"),
    ("{ level = 10, set = 3 }", "case 'sph.warm'.start_from.set"),
    ("{ level = 10, from = 3 }", "case 'sph.warm'.start_from.from"),
    ("10", "case 'sph.warm'.start_from"),
])
def test_a_bad_start_from_table_names_its_key(tmp_path, table, key):
    path = tmp_path / "warm.toml"
    path.write_text(SUITE.format(start_set="").replace("start_from = { level = 10, set = [] }", f"start_from = {table}"))
    with pytest.raises(SceneError) as err:
        load_suite(str(path))
    assert err.value.key == key


def _record(**extra):
    return {"status": "ok", "wall_time_s": 100.0, "resumed_from_t": None, "metrics": {"nu_hot": 1.0}, **extra}


@pytest.mark.parametrize("record, chain", [
    (_record(), 100.0),                                                    # from rest: its own stepping
    (_record(resumed_from_t=3.0), None),                                   # resumed: part of it is missing
    (_record(resumed_from_t=2.0, started_from={"t": 2.0, "chain_wall_time_s": 150.0, "chain_resumed": False}), 150.0),
    (_record(resumed_from_t=2.5, started_from={"t": 2.0, "chain_wall_time_s": 150.0, "chain_resumed": False}), None),
    (_record(resumed_from_t=2.0, started_from={"t": 2.0, "chain_wall_time_s": 150.0, "chain_resumed": True}), None),
    (_record(status="monitor: mach"), None),
])
def test_a_cost_gate_reads_no_stepping_time_from_a_resumed_chain(record, chain):
    run = Run("c", "sph", 10, "h", "k", "d", record=record)
    assert gates_mod._metric(run, "chain_wall_time_s") == chain
    assert gates_mod._metric(run, "wall_time_s") == (None if chain is None else 100.0)


def test_two_cases_that_start_from_the_same_run_share_it(tmp_path):
    extra = '''
[[case]]
id = "sph.warm.other"
scene = "cavity_boussinesq"
solver = "sph"
set = ["fluid.Ra=1e3", "run.t_end=1.0"]
levels = [12]
start_from = { level = 10, set = ["run.t_end=0.5"] }
metrics = ["nu_hot"]
'''
    suite = _suite(tmp_path, extra=extra)
    store = RunStore(tmp_path / "store")
    runs, _ = run_suite(suite, LocalExecutor(1), store, log=lambda s: None)
    rest, warm, other = runs
    assert warm.start is not other.start and warm.start.key == other.start.key == rest.key
    assert [r.source for r in runs] == ["computed"] * 3
    assert other.record["started_from"]["path"] == warm.record["started_from"]["path"] == f"store:{rest.key}"
    # from a stored state, too: both warm runs lost, both recomputed from the one state
    for r in (warm, other):
        store.path(r.key).unlink()
    runs2, _ = run_suite(suite, LocalExecutor(1), store, log=lambda s: None)
    assert [r.source for r in runs2] == ["store", "computed", "computed"]
    assert runs2[2].record["started_from"]["t"] == 0.5


def test_a_stability_study_may_start_warm(tmp_path):
    path = tmp_path / "stab.toml"
    path.write_text('''
name = "stab"
[[stability]]
id = "stability.warm"
scene = "cavity_boussinesq"
set = ["fluid.Ra=1e3", "run.t_end=1.0"]
level = 16
start_from = { level = 10, set = ["run.t_end=0.5", "run.steady_tolerance=1e-3"] }
expect = "bounded"
why = "a warm start"
''')
    suite = load_suite(str(path))
    case = suite.case("stability.warm")
    assert case.start_from == {"level": 10, "overrides": ["run.t_end=0.5", "run.steady_tolerance=1e-3"]}
    (run,) = plan(suite)
    # the study's own steady_tolerance=0 (it runs to t_end) is followed by the start's overrides
    assert run.start.scene["run"]["steady_tolerance"] == 1e-3 and run.scene["run"]["steady_tolerance"] == 0
    assert run.start.level == 10 and run.start.scene["resolution"] == 10
