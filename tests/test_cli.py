"""The `sphv` command: result.json contract, one-line errors with exit 2, checkpoint and resume."""
import json
import subprocess
import sys

import numpy as np
import pytest

from .conftest import SCENES

CONTRACT = {"solver", "scene", "scene_hash", "code_version", "resolution", "particles", "steps",
            "t_end", "wall_time_s", "particle_steps_per_s", "status", "metrics"}


def _sphv(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "verification", *args], capture_output=True, text=True, cwd=cwd)


def test_run_writes_result_json_with_the_contract(tmp_path):
    out = tmp_path / "run"
    proc = _sphv("run", str(SCENES / "conduction.toml"), "--set", "resolution=12", "--set", "run.t_end=0.01",
                 "--out", str(out), "--threads", "1")
    assert proc.returncode == 0, proc.stderr
    result = json.loads((out / "result.json").read_text())
    assert CONTRACT <= set(result)
    assert result["solver"] == "sph" and result["status"] == "ok"
    assert result["particles"] == 144 and result["resolution"] == 12
    assert abs(result["t_end"] - 0.01) < 1e-12
    assert "l2_rel_error" in result["metrics"]
    assert (out / "snapshots" / "particles.vtu.series").exists()
    import meshio
    mesh = meshio.read(out / "snapshots" / "particles_000000.vtu")
    assert mesh.points.shape == (144, 3) and "T" in mesh.point_data


@pytest.mark.parametrize("args, words", [
    (["--set", "resolution=-3"], "resolution: expected an integer >= 4"),
    (["--set", "fluid.Pe=abc"], "fluid.Pe: expected a number"),
    (["--set", "numerics.kernel=cubic"], "numerics.kernel: expected one of 'wendland_c2'"),
    (["--set", "bogus.key=1"], "bogus: unknown key"),
    (["--set", "novalue"], "KEY=VALUE"),
])
def test_bad_input_is_one_line_with_exit_2(tmp_path, args, words):
    proc = _sphv("run", str(SCENES / "conduction.toml"), *args, "--out", str(tmp_path))
    assert proc.returncode == 2
    assert words in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1


def test_missing_scene_file_and_unimplemented_effect_exit_2(tmp_path):
    proc = _sphv("run", str(tmp_path / "nope.toml"))
    assert proc.returncode == 2 and "no such scene file" in proc.stderr
    bad = tmp_path / "buoyant.toml"
    bad.write_text((SCENES / "hydrostatic.toml").read_text().replace(
        'effects = ["pressure", "viscosity", "body_force", "no_slip_walls"]',
        'effects = ["pressure", "viscosity", "body_force", "no_slip_walls", "variable_properties"]'))
    proc = _sphv("run", str(bad), "--out", str(tmp_path / "o"))
    assert proc.returncode == 2 and "'variable_properties' needs effect 'buoyancy_nonboussinesq'" in proc.stderr


@pytest.mark.parametrize("name, resolution", [("poiseuille", 40), ("taylor_green", 30)])
def test_resume_from_checkpoint_gives_the_uninterrupted_result(tmp_path, name, resolution):
    """A run stopped at t = 0.5 t_end and resumed ends where the uninterrupted run ends, bit for bit
    (summation density with walls; continuity density, corrected gradients and shifting)."""
    from sph_core import run
    from sphv_common.scene import load_scene

    scene = load_scene(SCENES / f"{name}.toml", [f"resolution={resolution}", "run.t_end=0.2",
                                                   "run.checkpoint_every=0.1"])
    whole = run(scene, threads=1)
    half = dict(scene, run=dict(scene["run"], t_end=0.1))
    run(half, out_dir=tmp_path, threads=1)                   # leaves checkpoint.npz at t = 0.1
    import sph_core.output as output
    fields, meta = output.read_checkpoint(tmp_path)
    meta["scene_hash"] = __import__("sphv_common.provenance", fromlist=["x"]).scene_hash(scene)
    output.write_checkpoint(tmp_path, fields, meta["t"], meta["steps"], meta["scene_hash"], meta["snapshots"])
    resumed = run(scene, out_dir=tmp_path, threads=1)
    assert resumed.result["resumed_from_t"] == pytest.approx(0.1)
    assert resumed.result["steps"] == whole.result["steps"]
    for name in ("x", "y", "u", "v", "rho"):
        assert np.array_equal(resumed.fields[name], whole.fields[name]), name   # bit for bit
