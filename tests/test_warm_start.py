"""Warm starts (``sphv run --start-from``, :mod:`verification.warm_start`; issue #8 must-show 7): a source's
state laid on another lattice, the refusals, the resume, and what the start does to nu_hot."""
import json
import os
from pathlib import Path

import numpy as np
import pytest

from sph_core.output import write_checkpoint
from sph_core.runner import trajectory_hash
from sph_core.simulation import Simulation
from sphv_common.integrity import write_json_checked
from sphv_common.provenance import scene_hash
from sphv_common.scene import load_scene
from verification import warm_start
from verification.cli import main

SCENE = str(Path(__file__).resolve().parent.parent / "verification" / "scenes" / "cavity_boussinesq.toml")


def _linear(x, y):
    return {"u": 0.3 + 0.2 * x - 0.1 * y, "v": -0.2 + 0.05 * x + 0.4 * y, "T": 0.5 - x}


def _source_folder(folder: Path, overrides=(), t=2.0) -> dict:
    """A finished-run folder whose fluid holds the linear fields of :func:`_linear`."""
    scene = load_scene(SCENE, ["resolution=12", f"run.t_end={t}", *overrides])
    sim = Simulation(scene)
    f = sim.fluid
    for name, values in _linear(f.x, f.y).items():
        setattr(f, name, values)
    folder.mkdir(parents=True, exist_ok=True)
    write_checkpoint(folder, sim.checkpoint_arrays(), t, 10, scene_hash(scene), 1, trajectory_hash=trajectory_hash(scene))
    write_json_checked(folder / "result.json", {"status": "ok", "scene": scene, "scene_hash": scene_hash(scene),
                                                "resolution": 12, "wall_time_s": 1.5, "t_end": t})
    return scene


def test_a_linear_state_is_laid_on_a_finer_lattice_exactly(tmp_path):
    """u, v and T linear in x and y on the source's 12-per-side particles come out on the 20-per-side
    lattice as the same linear functions to round-off, beside the walls too (the linear MLS probe is exact
    for linear fields), at the source's time; the masses are the lattice's, as from rest."""
    source = _source_folder(tmp_path / "src")
    from sph_core.output import read_checkpoint
    fields, meta = read_checkpoint(tmp_path / "src")
    scene = load_scene(SCENE, ["resolution=20", "run.t_end=3"])
    sim = warm_start.lay_on(scene, source, fields, meta)
    f = sim.fluid
    for name, exact in _linear(f.x, f.y).items():
        assert np.max(np.abs(getattr(f, name) - exact)) < 1e-12, name
    assert sim.t == 2.0 and sim.history == {} and f.n == 400
    rest = Simulation(scene).fluid
    assert np.array_equal(np.sort(f.m), np.sort(rest.m))


@pytest.mark.parametrize("source_set, here_set, key", [
    (["fluid.Ra=1e5"], [], "fluid.Ra"),
    ([], ["run.t_end=1.5"], "run.t_end"),
    ([], ["numerics.c0_factor=20"], "numerics.c0_factor"),
])
def test_a_source_that_does_not_fit_exits_2_with_one_line(tmp_path, capsys, source_set, here_set, key):
    _source_folder(tmp_path / "src", source_set)
    args = ["run", SCENE, "--set", "resolution=20", "--set", "run.t_end=3", "--out", str(tmp_path / "warm"),
            "--start-from", str(tmp_path / "src")]
    for item in here_set:
        args += ["--set", item]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0], err


def test_a_checkpoint_that_is_not_the_results_final_state_exits_2(tmp_path, capsys):
    """result.json of one run beside the checkpoint of another (here: the same scene at another time)."""
    _source_folder(tmp_path / "src")
    other = tmp_path / "other"
    _source_folder(other, t=2.5)
    (tmp_path / "src" / "checkpoint.npz").write_bytes((other / "checkpoint.npz").read_bytes())
    assert main(["run", SCENE, "--set", "resolution=20", "--set", "run.t_end=3", "--out", str(tmp_path / "warm"),
                 "--start-from", str(tmp_path / "src")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not the final state" in err[0]


def test_a_non_boussinesq_scene_is_refused(tmp_path):
    """The rest density follows temperature there, and the masses with it: not built yet."""
    from sphv_common.errors import SceneError
    scene = load_scene("cavity_nonboussinesq", ["resolution=12", "run.t_end=1"])
    with pytest.raises(SceneError, match="Boussinesq scenes only"):
        warm_start.lay_on(scene, scene, {}, {"t": 0.5, "steps": 1})


def test_a_folder_without_a_finished_run_exits_2(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert main(["run", SCENE, "--set", "resolution=20", "--start-from", str(tmp_path / "empty"),
                 "--out", str(tmp_path / "warm")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--start-from" in err[0] and "result.json" in err[0]


def test_a_warm_run_goes_on_from_its_own_checkpoint_and_refuses_another(tmp_path, capsys):
    """Run on to a later end in the same folder, a warm run resumes (it is not laid on again); a folder
    holding a from-rest run's checkpoint is refused, naming --out."""
    assert main(["run", SCENE, "--set", "resolution=12", "--set", "run.t_end=1", "--threads", "1",
                 "--out", str(tmp_path / "src")]) == 0
    base = ["run", SCENE, "--set", "resolution=20", "--start-from", str(tmp_path / "src"), "--threads", "1"]
    assert main(base + ["--set", "run.t_end=1.2", "--out", str(tmp_path / "warm")]) == 0
    assert main(base + ["--set", "run.t_end=1.4", "--out", str(tmp_path / "warm")]) == 0
    result = json.loads((tmp_path / "warm" / "result.json").read_text())
    assert result["resumed_from_t"] == pytest.approx(1.2) and result["t_end"] == pytest.approx(1.4)
    assert result["started_from"]["t"] == pytest.approx(1.0) and result["started_from"]["resolution"] == 12
    assert main(["run", SCENE, "--set", "resolution=20", "--set", "run.t_end=1.1", "--threads", "1",
                 "--out", str(tmp_path / "rest")]) == 0
    capsys.readouterr()
    assert main(base + ["--set", "run.t_end=1.4", "--out", str(tmp_path / "rest")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--out" in err[0]


@pytest.mark.slow
@pytest.mark.skipif(os.environ.get("SPHV_SLOW") != "1", reason="about 5 minutes on 1 thread: set SPHV_SLOW=1")
def test_a_warm_start_from_a_coarser_run_changes_nu_hot_by_at_most_a_thousandth(tmp_path):
    """Issue #8 must-show 7: Ra 1e4 at 50 per side, from rest against warm from the same scene at 25 per
    side (run to t = 30, steady by t = 25), nu_hot within 0.1 %.

    Both are means over the same 40 time units, t = 35-75 (probes every 0.05), the warm run's starting 5
    units after its start. Over the 5-unit window of the steady-stop cases the comparison would be noise:
    two from-rest runs of this scene in two processes (fast-math rounding, README "Threads") gave 2.2364
    and 2.2347, and 1-unit means of nu_hot scatter by 0.15 % here, so a 5-unit mean is uncertain by about
    0.07 %; over 40 units by about 0.025 %, a quarter of the bound. Not in ``make test``: 5 minutes."""
    common = ["--set", "fluid.Ra=1e4", "--set", "run.diagnostics_every=0.05", "--set", "run.steady_tolerance=0",
              "--set", "run.average_window=40", "--set", "run.t_end=75", "--set", "resolution=50", "--threads", "1"]
    assert main(["run", SCENE, "--set", "resolution=25", "--set", "run.t_end=30", "--set", "fluid.Ra=1e4",
                 "--threads", "1", "--out", str(tmp_path / "coarse")]) == 0
    assert main(["run", SCENE, "--out", str(tmp_path / "rest")] + common) == 0
    assert main(["run", SCENE, "--out", str(tmp_path / "warm"), "--start-from", str(tmp_path / "coarse")] + common) == 0
    rest, warm = (json.loads((tmp_path / name / "result.json").read_text()) for name in ("rest", "warm"))
    for r in (rest, warm):
        assert r["cavity"]["average"]["from_t"] == pytest.approx(35.0, abs=0.06)
    change = warm["metrics"]["nu_hot"] / rest["metrics"]["nu_hot"] - 1.0
    print(f"nu_hot from rest {rest['metrics']['nu_hot']:.5f}, warm {warm['metrics']['nu_hot']:.5f} ({change:+.3%}); "
          f"stepping {rest['wall_time_s']:.0f} s from rest to t = 75, the warm chain {warm['started_from']['chain_wall_time_s']:.0f} s")
    assert abs(change) <= 1e-3, f"the warm start changes nu_hot by {change:+.3%}"
