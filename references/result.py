"""Solving a scene and assembling ``result.json`` (one job: the result record).

With an output folder, the solve keeps ``DIR/checkpoint.npz`` (the iterate,
every ``reference.checkpoint_every`` sweeps, atomic and checksummed, see
``sphv_common.integrity``) and a solve started again with the same inputs
continues from it, so a killed reference run loses only the sweeps since then;
the resumed run ends bit for bit where an uninterrupted one ends (the sweep is
a deterministic function of the saved iterate). The checkpoint is keyed on the
cache key of the case, so a changed scene or changed numerics starts over.
"""
from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

from sphv_common.errors import SceneError
from sphv_common.integrity import read_npz_checked, write_npz_checked
from sphv_common.interrupt import StopRequest
from sphv_common.provenance import code_version, scene_hash
from sphv_common.resources import gib, memory_bytes

from . import cache, linsolvers, metrics
from .scene import case_from_scene
from .solver import CavitySolver

CHECKPOINT = "checkpoint.npz"

BYTES_PER_CELL = 7000
"""Peak memory per cell of a solve with the LU solvers, measured from the resident-set growth over
three sweeps: 12.9 kB per cell on a 32 grid, 7.4 kB on a 96 grid (the fixed overhead spreads out;
the factor's fill grows slowly with N), so 7 kB is a lower bound for large grids."""


def check_fits(case) -> None:
    """Raise ``SceneError('reference.grid')`` when the solve's estimate exceeds the memory available now."""
    ny = max(2, int(round(case.grid * case.size[1] / case.size[0])))
    cells = case.grid * ny
    available, total = memory_bytes()
    if available is not None and cells * BYTES_PER_CELL > available:
        has = f"{gib(available)} available" + (f" of {gib(total)}" if total else "")
        raise SceneError("reference.grid", f"{case.grid} gives {cells:.3g} cells, about "
                                           f"{gib(cells * BYTES_PER_CELL)}, and this machine has {has}; "
                                           "accepted: a grid whose solve fits in memory")


def solve(scene: dict, use_cache: bool = True, progress=None, out_dir: str | Path | None = None,
          resume: bool = True) -> dict:
    """The result record of the FV reference for a resolved cavity scene.

    Keys: ``solver`` ("fipy"), ``scene`` (resolved), ``scene_hash``,
    ``code_version``, ``numerics_hash``, ``resolution`` (grid N), ``cells``,
    ``steps`` and ``sweeps`` (SIMPLE sweeps), ``t_end`` (pseudo-time reached,
    sweeps*dt in L^2/kappa, or null without pseudo-time), ``wall_time_s`` (of the solve
    that produced it), ``status`` ("ok" or why it stopped), ``metrics``
    (``references.metrics`` plus ``residual_history``; empty when the stopped
    iterate has none), ``versions``, ``case`` (the solver inputs), ``cached``
    (True if read from the cache), ``resumed_from_sweep`` (null for a fresh
    solve), ``signal`` (the signal number that interrupted it, else null).
    """
    case = case_from_scene(scene)
    check_fits(case)
    if use_cache:
        hit = cache.lookup(case)
        if hit is not None:
            hit["cached"] = True
            return hit
    s = CavitySolver(case)
    key = cache.cache_key(case)
    ckpt = Path(out_dir) / CHECKPOINT if out_dir is not None else None
    resumed_from, final = None, None
    if ckpt is not None and resume:
        found = read_npz_checked(ckpt)
        if found is not None and found[1].get("case_key") == key:
            s.restore(*found)
            resumed_from, final = s.sweeps, found[1].get("final_status")

    def save(solver, final_status=None):
        arrays, meta = solver.state()
        write_npz_checked(ckpt, arrays, {**meta, "case_key": key, "final_status": final_status})

    if final is not None:      # the checkpoint is of a finished solve: its answer, without sweeping again
        run = {"status": final, "sweeps": s.sweeps, "wall_time_s": 0.0}
        signum = None
    else:
        t0 = time.perf_counter()
        with StopRequest() as stop:
            run = s.run(progress=progress, checkpoint=save if ckpt is not None else None,
                        checkpoint_every=scene["reference"]["checkpoint_every"], stop=stop)
        signum = stop.signum
        if ckpt is not None:
            save(s, None if signum is not None else run["status"])
        run["wall_time_s"] = time.perf_counter() - t0
    m = _metrics(s, run["status"])
    result = {
        "solver": "fipy",
        "scene": scene,
        "scene_hash": scene_hash(scene),
        "code_version": code_version(),
        "numerics_hash": cache.numerics_hash(),
        "resolution": case.grid,
        "cells": s.grid.cells,
        "steps": run["sweeps"],
        "sweeps": run["sweeps"],
        "t_end": run["sweeps"] * s.dt if s.dt < 1e29 else None,
        "wall_time_s": run["wall_time_s"],
        "status": run["status"],
        "metrics": m,
        "versions": linsolvers.versions(),
        "case": dataclasses.asdict(case),
        "cached": False,
        "resumed_from_sweep": resumed_from,
        "signal": signum,
    }
    if use_cache and run["status"] == "ok":
        cache.store(case, result)
    return result


def _metrics(s: CavitySolver, status: str) -> dict:
    """The metrics of the final iterate; after a breakdown that iterate may hold no finite answer."""
    try:
        with np.errstate(all="ignore"):
            m = metrics.compute(s)
        m["nu_balance"] = abs(m["nu_hot"] - m["nu_cold"]) / max(abs(m["nu_hot"]), 1e-300)
    except Exception:          # noqa: BLE001 -- a stopped solve still reports its status and history
        if status == "ok":
            raise
        m = {}
    m["residual_history"] = s.history
    return m
