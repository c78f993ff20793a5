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



RATCHET = 1.5
"""A ratchet allows an error to grow to this many times its recorded value (tests/baselines/errors.json)."""


def recorded(name: str) -> float:
    """An error recorded in tests/baselines/errors.json."""
    import json
    from pathlib import Path
    return json.loads((Path(__file__).parent / "baselines" / "errors.json").read_text())[name]
