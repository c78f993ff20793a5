"""An interrupted or damaged run loses nothing (issue #11, "Nothing lost").

* Real processes, real signals: `sphv run` and `sphv reference` are killed with
  SIGKILL after their first checkpoint, started again with the same arguments,
  stopped with SIGINT / SIGTERM after the next checkpoint (exit 130 / 143, a
  result with status `interrupted`), and started once more to the end; the
  final state equals an uninterrupted run's bit for bit (1 thread). The SPH
  runs, the uninterrupted one included, are separate processes compiled with
  strict IEEE arithmetic (``SPHV_FASTMATH=0``): under fast-math a pass loaded
  from Numba's cache and the same pass compiled afresh may contract and order
  its sums differently, so two processes need not agree at round-off
  (2026-12-20: this Poiseuille run to t = 6, 8003 steps, in process against
  ``sphv run``: equal when the in-process run compiled its passes afresh,
  x apart by up to 8.6e-13 when it loaded them from the cache, as
  ``NUMBA_DEBUG_CACHE=1`` showed). What a resume
  must show is that it restores the state exactly; strict arithmetic takes
  the compiler out of that comparison.
* A truncated or altered checkpoint, result or cache entry is refused by its
  checksum (the cache recomputes instead).
* A write that fails (ENOSPC, simulated by failing the write or the rename)
  leaves the previous checkpoint intact and no temporary file behind.

The scenes are small so that the whole file runs in about 30 s on 2 cores:
Poiseuille at 40 per side to t = 6 (about 7600 steps, 1.4 s of stepping) and
the Boussinesq cavity on a 12-cell grid for 60 sweeps (2.4 s).
"""
from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from sphv_common.errors import DamagedFile
from sphv_common.integrity import read_json_checked, read_npz_checked, write_json_checked
from verification.cli import main

from .conftest import SCENES, scene

POIS_SET = ["resolution=40", "run.t_end=6", "run.checkpoint_every=0.5"]
REF_SET = ["fluid.Ra=1e4", "reference.grid=12", "reference.tolerance=1e-14", "reference.max_sweeps=60",
           "reference.checkpoint_every=10"]


def _start(args, cwd, env=None):
    return subprocess.Popen([sys.executable, "-m", "verification", *args], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for_new_checkpoint(proc, path, old_inode=None, timeout=120.0):
    """Poll until ``path`` exists with an inode other than ``old_inode`` (an atomic replace gives a new one)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            if os.stat(path).st_ino != old_inode:
                return os.stat(path).st_ino
        except FileNotFoundError:
            pass
        assert proc.poll() is None, f"ended before its checkpoint: {proc.communicate()}"
        time.sleep(0.005)
    proc.kill()
    raise AssertionError("no checkpoint appeared")


def _kill_interrupt_finish(args, out, cwd, stop_signal, env=None):
    """SIGKILL after the first checkpoint, ``stop_signal`` after the next one, then run to the end."""
    ckpt = out / "checkpoint.npz"
    first = _start(args, cwd, env)
    _wait_for_new_checkpoint(first, ckpt)
    first.send_signal(signal.SIGKILL)
    first.wait()
    inode = os.stat(ckpt).st_ino        # after the death: a later checkpoint of the first run is not "new"
    assert not (out / "result.json").exists()          # it died mid-run

    second = _start(args, cwd, env)
    _wait_for_new_checkpoint(second, ckpt, inode)
    second.send_signal(stop_signal)
    _, err = second.communicate(timeout=120)
    assert second.returncode == 128 + stop_signal, err
    stopped = read_json_checked(out / "result.json")
    assert stopped["status"].startswith(f"interrupted: {signal.Signals(stop_signal).name}"), stopped["status"]

    third = subprocess.run([sys.executable, "-m", "verification", *args], cwd=cwd, env=env, capture_output=True,
                           text=True, timeout=300)
    return stopped, third


def test_sph_run_killed_interrupted_and_resumed_ends_bit_for_bit(tmp_path):
    strict = {**os.environ, "SPHV_FASTMATH": "0"}   # the module docstring says why
    out = tmp_path / "run"
    common = ["run", str(SCENES / "poiseuille.toml"), *sum((["--set", s] for s in POIS_SET), []), "--threads", "1"]
    args = [*common, "--out", str(out)]
    stopped, third = _kill_interrupt_finish(args, out, tmp_path, signal.SIGINT, strict)
    assert third.returncode == 0, third.stderr
    final = read_json_checked(out / "result.json")
    assert 0.0 < final["resumed_from_t"] < 6.0 and final["status"] == "ok"
    # the SIGINT checkpoint holds the state at the interrupt, which the last start resumed from
    assert final["resumed_from_t"] == pytest.approx(stopped["t_end"], abs=0)

    uninterrupted = tmp_path / "whole"
    done = subprocess.run([sys.executable, "-m", "verification", *common, "--out", str(uninterrupted)],
                          cwd=tmp_path, env=strict, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    whole_meta = read_json_checked(uninterrupted / "result.json")
    assert whole_meta["resumed_from_t"] is None
    fields, meta = read_npz_checked(out / "checkpoint.npz")
    whole, meta_whole = read_npz_checked(uninterrupted / "checkpoint.npz")
    assert meta["steps"] == meta_whole["steps"] == whole_meta["steps"] == final["steps"]
    assert set(fields) == set(whole) and "x" in fields
    for name, arr in whole.items():                           # the fluid's, the walls' and the history
        assert np.array_equal(fields[name], arr, equal_nan=True), name   # bit for bit, not within a tolerance


def test_reference_killed_terminated_and_resumed_ends_bit_for_bit(tmp_path):
    from references.result import solve

    out = tmp_path / "ref"
    args = ["reference", str(SCENES / "cavity_boussinesq.toml"), *sum((["--set", s] for s in REF_SET), []),
            "--out", str(out), "--no-cache", "--quiet"]
    stopped, third = _kill_interrupt_finish(args, out, tmp_path, signal.SIGTERM)
    assert third.returncode == 1, third.stderr                 # the sweep limit, as uninterrupted
    final = read_json_checked(out / "result.json")
    assert final["status"] == "not_converged: sweep limit 60 reached"
    assert final["resumed_from_sweep"] == stopped["sweeps"] and 10 <= stopped["sweeps"] < 60

    whole_dir = tmp_path / "whole"
    whole = solve(scene("cavity_boussinesq", *REF_SET), use_cache=False, out_dir=whole_dir)
    assert whole["sweeps"] == final["sweeps"] == 60
    assert json.dumps(final["metrics"]) == json.dumps(whole["metrics"])     # incl. the residual history
    a, _ = read_npz_checked(out / "checkpoint.npz")
    b, _ = read_npz_checked(whole_dir / "checkpoint.npz")
    for name in b:
        assert np.array_equal(a[name], b[name]), name


# --- damaged files ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    """A conduction run at 12 per side with a checkpoint (milliseconds of stepping)."""
    from sph_core import run

    out = tmp_path_factory.mktemp("cond")
    sc = scene("conduction", "resolution=12", "run.t_end=0.01", "run.checkpoint_every=0.005")
    run(sc, out_dir=out, threads=1)
    return out, sc


def _cli_resume(out, capsys):
    rc = main(["run", str(SCENES / "conduction.toml"), "--set", "resolution=12", "--set", "run.t_end=0.01",
               "--set", "run.checkpoint_every=0.005", "--out", str(out), "--threads", "1"])
    return rc, capsys.readouterr().err


def test_truncated_checkpoint_is_refused_in_one_line(small_run, tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    data = (small_run[0] / "checkpoint.npz").read_bytes()
    (out / "checkpoint.npz").write_bytes(data[: len(data) // 2])
    rc, err = _cli_resume(out, capsys)
    assert rc == 2 and err.count("\n") == 1, err
    assert err.startswith(f"sphv: error: {out / 'checkpoint.npz'}: unreadable")


def test_altered_checkpoint_fails_its_checksum(small_run, tmp_path, capsys):
    """Content changed but still a well-formed file (the zip CRCs agree): only the stored checksum can tell."""
    out = tmp_path / "o"
    out.mkdir()
    with np.load(small_run[0] / "checkpoint.npz") as data:
        arrays = {k: np.array(data[k]) for k in data.files}
    arrays["T"][3] += 1e-12
    np.savez(out / "checkpoint.npz", **arrays)
    rc, err = _cli_resume(out, capsys)
    assert rc == 2 and err.count("\n") == 1, err
    assert err.startswith(f"sphv: error: {out / 'checkpoint.npz'}: checksum mismatch")


def test_damaged_result_is_refused(tmp_path):
    path = tmp_path / "result.json"
    write_json_checked(path, {"status": "ok", "metrics": {"l2_rel_error": 1.8e-4}})
    assert read_json_checked(path)["metrics"]["l2_rel_error"] == 1.8e-4
    path.write_text(path.read_text().replace("0.00018", "0.00017"))
    with pytest.raises(DamagedFile, match="checksum mismatch"):
        read_json_checked(path)
    path.write_text(path.read_text()[:30])
    with pytest.raises(DamagedFile, match="unreadable"):
        read_json_checked(path)


def test_damaged_cache_entry_is_recomputed(tmp_path, monkeypatch, capsys):
    from references import cache
    from references.scene import case_from_scene

    monkeypatch.setenv("SPHV_CACHE", str(tmp_path))
    case = case_from_scene(scene("cavity_boussinesq", "reference.grid=12"))
    path = cache.store(case, {"status": "ok", "metrics": {"nu_hot": 2.2}})
    assert cache.lookup(case)["metrics"]["nu_hot"] == 2.2
    path.write_text(path.read_text().replace("2.2", "9.9"))
    assert cache.lookup(case) is None                       # so `solve` computes it again
    assert "damaged (checksum mismatch); recomputing" in capsys.readouterr().err


# --- failed writes ---------------------------------------------------------------------------

def _enospc(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_failed_rename_keeps_the_previous_checkpoint(small_run, tmp_path, monkeypatch):
    from sph_core import output

    before, meta = read_npz_checked(small_run[0] / "checkpoint.npz")
    counters = ("t", "steps", "scene_hash", "snapshots")
    output.write_checkpoint(tmp_path, before, *(meta[k] for k in counters),
                            **{k: v for k, v in meta.items() if k not in counters})
    monkeypatch.setattr("sphv_common.atomic.os.replace", _enospc)
    changed = {k: v + 1.0 if v.dtype.kind == "f" else v for k, v in before.items()}
    with pytest.raises(OSError, match="No space left"):
        output.write_checkpoint(tmp_path, changed, 1.0, 1, meta["scene_hash"], 0)
    after, meta_after = read_npz_checked(tmp_path / "checkpoint.npz")
    assert meta_after == meta and all(np.array_equal(after[k], before[k]) for k in before)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["checkpoint.npz"]     # no temporary left


def test_disk_full_mid_run_exits_1_and_keeps_the_last_checkpoint(small_run, tmp_path, monkeypatch, capsys):
    """The first checkpoint is written; the next write runs out of space half-way through the file."""
    import sphv_common.integrity as integrity

    real_savez, calls = np.savez, []

    def savez_then_full(fh, **arrays):
        calls.append(1)
        if len(calls) == 1:
            return real_savez(fh, **arrays)
        fh.write(b"PK\x03\x04 half a file")
        _enospc()

    monkeypatch.setattr(integrity.np, "savez", savez_then_full)
    out = tmp_path / "o"
    rc, err = _cli_resume(out, capsys)
    assert rc == 1 and err.count("\n") == 1 and "No space left on device" in err, err
    fields, meta = read_npz_checked(out / "checkpoint.npz")
    assert meta["t"] == pytest.approx(0.005)
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp.npz")]
