"""Write the stored baselines of tests/test_baselines.py: every shipped SPH scene's fields after a few steps.

The baselines in this folder were written by this script at commit 0d29cc7,
before the pass assembly was rebuilt (issue #7), and are the fixed point that
every later formulation of the same numerics is compared with:

    python tests/baselines/generate.py        # writes tests/baselines/*.npz

and, with strict IEEE arithmetic (the compiler keeps the source's order of
every sum; see sph_core/fastmath.py), ``tests/baselines/strict/*.npz``:

    SPHV_FASTMATH=0 python tests/baselines/generate.py --strict

(at 0d29cc7, which had no such switch, by replacing ``fastmath=True`` with
``fastmath=False`` throughout ``sph_core/``).

Each case runs ``CASES[name]`` (a shipped scene and ``--set`` overrides) for
``STEPS`` steps and stores every fluid array in particle-id order. Rerunning
the script on a later commit overwrites them; do that only for a change that
is meant to alter results, and name the change in the commit.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
STEPS = 25

CASES: dict[str, tuple[str, ...]] = {
    # thermal only, fixed-temperature walls
    "conduction": ("conduction", "resolution=16"),
    # the shipped Taylor-Green scene: continuity, corrected gradients, shifting
    "taylor_green": ("taylor_green", "resolution=20"),
    # the lean formulation: summation, conservative gradient, no shifting
    "taylor_green_summation": ("taylor_green", "resolution=20", "numerics.density=summation",
                               "numerics.pressure_gradient=conservative", "numerics.shifting=none"),
    # summation with shifting; standard Laplacian
    "taylor_green_summation_shift": ("taylor_green", "resolution=20", "numerics.density=summation",
                                     "numerics.pressure_gradient=conservative", "numerics.laplacian=standard"),
    # walls, body force, summation
    "poiseuille": ("poiseuille", "resolution=40"),
    # walls with continuity density and corrected gradients
    "poiseuille_continuity": ("poiseuille", "resolution=40", "numerics.density=continuity",
                              "numerics.pressure_gradient=corrected"),
    # walls with continuity density, plain divergence
    "poiseuille_continuity_plain": ("poiseuille", "resolution=40", "numerics.density=continuity"),
    # closed box under gravity
    "hydrostatic": ("hydrostatic", "resolution=20"),
    # a moving, conducting fluid between fixed-temperature walls, with shifting
    "poiseuille_thermal": ("poiseuille", "resolution=40", "effects=['pressure', 'viscosity', 'body_force', "
                           "'no_slip_walls', 'conduction', 'fixed_temperature_walls']", "fluid.Pr=1.0",
                           "domain.bottom.thermal=fixed", "domain.bottom.temperature=0.5",
                           "domain.top.thermal=fixed", "domain.top.temperature=-0.5",
                           "numerics.shifting=fickian"),
}


def scene_of(name: str) -> dict:
    from sphv_common.scene import SCENE_DIR, load_scene
    shipped, *overrides = CASES[name]
    return load_scene(SCENE_DIR / f"{shipped}.toml", [*overrides, f"run.max_steps={STEPS}", "run.t_end=100.0"])


def fields_of(name: str, threads: int = 1) -> dict[str, np.ndarray]:
    """The case's fluid arrays after STEPS steps, in particle-id order."""
    from sph_core import run
    return run(scene_of(name), threads=threads).fields


def main(names=None, folder: Path = HERE) -> None:
    for name in names or CASES:
        np.savez_compressed(folder / f"{name}.npz", **fields_of(name))
        print("wrote", name)


if __name__ == "__main__":
    args = sys.argv[1:]
    strict = "--strict" in args
    main([a for a in args if a != "--strict"], HERE / "strict" if strict else HERE)
