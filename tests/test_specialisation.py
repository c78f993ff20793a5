"""A run carries exactly the scene's effects: no arrays and no compiled branch for the others."""
import numpy as np
from numba import types

from sph_core import passes
from sph_core.simulation import Simulation

from .conftest import run_case, scene


def test_isothermal_scene_has_no_temperature_field():
    sim = Simulation(scene("taylor_green", "resolution=20"))
    f = sim.fluid
    assert f.T is None and f.k is None and f.dT is None and f.lam_c is None
    assert f.u is not None and f.p is not None
    assert sim.walls is None


def test_conduction_only_scene_has_no_velocity_and_never_moves():
    result, outcome = run_case("conduction", "resolution=16", "run.t_end=0.01")
    f = outcome.sim.fluid
    assert f.u is None and f.v is None and f.p is None and f.ax is None
    start = Simulation(scene("conduction", "resolution=16"))
    assert np.array_equal(outcome.fields["x"], start.in_original_order()["x"])
    assert np.array_equal(outcome.fields["y"], start.in_original_order()["y"])
    assert result["steps"] > 10


def _signature_args(dispatcher, n_args):
    return [sig for sig in dispatcher.signatures if len(sig) == n_args]


def test_compiled_rates_pass_is_specialised_on_absent_effects():
    """The rates pass compiled for a conduction scene has NoneType for every flow field.

    Numba prunes ``if x is not None`` branches on arguments typed NoneType
    before it types the function, so these signatures carry no code (and no
    per-pair branch) for the absent effects.
    """
    Simulation(scene("conduction", "resolution=12"))
    Simulation(scene("taylor_green", "resolution=20"))
    names = passes.fluid_rates.py_func.__code__.co_varnames[: passes.fluid_rates.py_func.__code__.co_argcount]
    sigs = [dict(zip(names, sig)) for sig in passes.fluid_rates.signatures]
    conduction = [s for s in sigs if s["T"] != types.none and s["p"] == types.none]
    flow = [s for s in sigs if s["p"] != types.none and s["T"] == types.none and s["wx"] == types.none]
    assert conduction, "no conduction-only specialisation compiled"
    assert flow, "no isothermal periodic specialisation compiled"
    for s in conduction:
        for field in ("p", "u", "v", "eta", "ax", "ay", "grho", "kgc", "bx"):
            assert s[field] == types.none, field
    for s in flow:
        for field in ("T", "k", "dT", "wx", "wu", "wT", "bx"):
            assert s[field] == types.none, field


def test_result_does_not_depend_on_the_thread_count():
    """Gather loops write only their own particle, each sum in a fixed order: 1 and 2 threads agree bit for bit."""
    import numba

    from sph_core import run

    if numba.config.NUMBA_NUM_THREADS < 2:
        import pytest
        pytest.skip("needs two cores")
    for sc in (scene("poiseuille", "run.t_end=0.05"),                      # summation, walls
               scene("taylor_green", "resolution=30", "run.t_end=0.05")):  # continuity, corrected, shifting
        one = run(sc, threads=1).fields
        two = run(sc, threads=2).fields
        for name in ("x", "y", "u", "v", "rho"):
            assert np.array_equal(one[name], two[name]), (sc["name"], name)


def test_jit_cache_is_keyed_on_every_source_file(tmp_path, monkeypatch):
    """Numba's cache checks only the defining file's timestamp; ours changes directory when
    any solver source changes, e.g. an inlined pair term in effects/pressure.py."""
    import shutil
    import numba
    from sph_core import jit_cache

    assert numba.config.CACHE_DIR.endswith("numba-" + jit_cache.source_digest()) or "sphv-" in numba.config.CACHE_DIR
    copy = tmp_path / "sph_core"
    shutil.copytree(jit_cache.PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(jit_cache, "PACKAGE", copy)
    before = jit_cache.source_digest()
    pressure = copy / "effects" / "pressure.py"
    pressure.write_text(pressure.read_text() + "\n# edited\n")
    assert jit_cache.source_digest() != before
