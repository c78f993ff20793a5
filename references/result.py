"""Solving a scene and assembling ``result.json`` (one job: the result record)."""
from __future__ import annotations

import dataclasses

from sphv_common.provenance import code_version, scene_hash

from . import cache, linsolvers, metrics
from .scene import case_from_scene
from .solver import CavitySolver


def solve(scene: dict, use_cache: bool = True, progress=None) -> dict:
    """The result record of the FV reference for a resolved cavity scene.

    Keys: ``solver`` ("fipy"), ``scene`` (resolved), ``scene_hash``,
    ``code_version``, ``numerics_hash``, ``resolution`` (grid N), ``cells``,
    ``steps`` and ``sweeps`` (SIMPLE sweeps), ``t_end`` (pseudo-time reached,
    sweeps*dt in L^2/kappa, or null without pseudo-time), ``wall_time_s`` (of the solve
    that produced it), ``status`` ("ok" or why it stopped), ``metrics``
    (``references.metrics`` plus ``residual_history``), ``versions``,
    ``case`` (the solver inputs), ``cached`` (True if read from the cache).
    """
    case = case_from_scene(scene)
    if use_cache:
        hit = cache.lookup(case)
        if hit is not None:
            hit["cached"] = True
            return hit
    s = CavitySolver(case)
    run = s.run(progress=progress)
    m = metrics.compute(s)
    m["residual_history"] = s.history
    m["nu_balance"] = abs(m["nu_hot"] - m["nu_cold"]) / max(abs(m["nu_hot"]), 1e-300)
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
    }
    if use_cache and run["status"] == "ok":
        cache.store(case, result)
    return result
