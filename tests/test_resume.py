"""A run restored from its checkpoint arrays continues bit for bit (issue #7, fix 2).

The checkpoint holds every field the next step reads: the fluid's state and
rates and the walls' dummy values (pressure, density, volume, ghost velocity
and temperature). Before, the walls were rebuilt from t = 0, and a continuity
scene with walls read their density and velocity from the start on its first
step after a resume. Every density formulation, with and without walls.
"""
from __future__ import annotations

import numpy as np
import pytest

from sph_core.integrator import kick_drift_kick
from sph_core.simulation import Simulation
from sph_core.timestep import stable_dt

from .conftest import scene

CASES = {
    "summation, periodic": ("taylor_green", "resolution=20", "numerics.density=summation",
                            "numerics.pressure_gradient=conservative"),
    "continuity, corrected, periodic": ("taylor_green", "resolution=20"),
    "summation, walls": ("poiseuille", "resolution=40"),
    "continuity, walls": ("poiseuille", "resolution=40", "numerics.density=continuity"),
    "continuity, corrected, walls": ("poiseuille", "resolution=40", "numerics.density=continuity",
                                     "numerics.pressure_gradient=corrected", "numerics.shifting=fickian"),
    "conduction only": ("conduction", "resolution=16"),
}


def _steps(sim: Simulation, n: int) -> None:
    for _ in range(n):
        kick_drift_kick(sim, stable_dt(sim))


@pytest.mark.parametrize("case", sorted(CASES))
def test_restored_run_continues_bit_for_bit(case):
    sc = scene(*CASES[case])
    whole = Simulation(sc)
    _steps(whole, 12)
    first = Simulation(sc)
    _steps(first, 5)
    saved = {k: v.copy() for k, v in first.checkpoint_arrays().items()}
    assert any(k.startswith("walls.") for k in saved) == (first.walls is not None)
    resumed = Simulation(sc)
    resumed.restore(saved, first.t, first.step_count)
    _steps(resumed, 7)
    assert resumed.t == whole.t
    a, b = whole.in_original_order(), resumed.in_original_order()
    for name in a:
        assert np.array_equal(a[name], b[name]), name


def test_averaged_cavity_metrics_survive_a_resume(tmp_path):
    """The averaging samples of run.average_window travel in the checkpoint: a simulation restored
    from a run's last checkpoint reports the run's time-averaged cavity data exactly."""
    from sph_core import diagnostics, run
    from sph_core.output import read_checkpoint

    sc = scene("cavity_boussinesq", "resolution=12", "run.diagnostics_every=0.25", "run.average_window=1.0",
               "run.checkpoint_every=0.5", "run.t_end=2.0")
    done = run(sc, out_dir=tmp_path, threads=1).result["cavity"]
    assert done["average"]["samples"] == 5
    fields, meta = read_checkpoint(tmp_path)
    restored = Simulation(sc)
    restored.restore(fields, meta["t"], meta["steps"])
    again = diagnostics.cavity(restored, averaged=True)
    for key in ("average", "u_profile", "v_profile", "T_profile", "hot_rows_heat", "wall_heat", "midplane_heat"):
        assert again[key] == done[key], key


def test_a_run_extended_to_a_later_end_equals_one_made_in_a_single_go(tmp_path):
    """``sphv run`` again with a later run.t_end continues from the earlier run's last checkpoint (it ended on a
    checkpoint time, so its steps are the single run's), and ends on the same state, history included."""
    from sph_core import run

    base = ("cavity_boussinesq", "resolution=10", "run.diagnostics_every=0.25", "run.checkpoint_every=0.5")
    first = run(scene(*base, "run.t_end=1.0"), out_dir=tmp_path / "a", threads=1)
    assert first.result["status"] == "ok"
    extended = run(scene(*base, "run.t_end=2.0"), out_dir=tmp_path / "a", threads=1)
    single = run(scene(*base, "run.t_end=2.0"), out_dir=tmp_path / "b", threads=1)
    assert extended.result["resumed_from_t"] == 1.0 and single.result["resumed_from_t"] is None
    assert extended.result["steps"] == single.result["steps"]
    for name, values in single.fields.items():
        assert np.array_equal(values, extended.fields[name]), name
    assert extended.result["history"] == single.result["history"]
    # a checkpoint of another trajectory, or one already past this run's end, is not resumed from
    other = run(scene(*base, "run.t_end=2.0", "fluid.Ra=2e4"), out_dir=tmp_path / "a", threads=1)
    assert other.result["resumed_from_t"] is None
    shorter = run(scene(*base, "run.t_end=1.5", "fluid.Ra=2e4"), out_dir=tmp_path / "a", threads=1)
    assert shorter.result["resumed_from_t"] is None
