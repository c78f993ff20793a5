"""Shared helpers for the tests: scene loading and running a scene in-process."""
from __future__ import annotations

from sphv_common.scene import SCENE_DIR as SCENES
from sphv_common.scene import load_scene


def scene(name: str, *overrides: str) -> dict:
    """A shipped scene with ``--set`` style overrides."""
    return load_scene(SCENES / f"{name}.toml", list(overrides))


def run_case(name: str, *overrides: str, threads: int | None = None):
    """Run a shipped scene and return (result with metrics, outcome)."""
    from sph_core import run
    from verification import metrics

    sc = scene(name, *overrides)
    outcome = run(sc, threads=threads)
    outcome.result["metrics"] = metrics.compute(sc, outcome.fields, outcome.result)
    return outcome.result, outcome



def moment_matrix(sim, a):
    """M_a = sum_b V_b (x_b - x_a) (x) grad_a W_ab over the fluid by brute force (minimum image in the unit
    box, uniform h): the first-moment matrix of sph_core.gradient_correction."""
    import numpy as np

    from sph_core.kernel import w_and_dw_over_r
    f = sim.fluid
    rx = (f.x[a] - f.x + 0.5) % 1.0 - 0.5
    ry = (f.y[a] - f.y + 0.5) % 1.0 - 0.5
    dwr = np.array([w_and_dw_over_r(r2, sim.params.h)[1] for r2 in rx * rx + ry * ry])
    dwr[a] = 0.0
    return -np.array([[np.sum(f.vol * rx * rx * dwr), np.sum(f.vol * rx * ry * dwr)],
                      [np.sum(f.vol * ry * rx * dwr), np.sum(f.vol * ry * ry * dwr)]])


RATCHET = 1.5
"""A ratchet allows an error to grow to this many times its recorded value (tests/baselines/errors.json)."""


def recorded(name: str) -> float:
    """An error recorded in tests/baselines/errors.json."""
    import json
    from pathlib import Path
    return json.loads((Path(__file__).parent / "baselines" / "errors.json").read_text())[name]
