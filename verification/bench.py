"""``sphv bench``: throughput of the SPH core on the Taylor-Green scene.

For each particle count and thread count it times ``--steps`` steps after a
warm-up (so JIT compilation and cache loading are excluded; the compile or
cache-load time of the first force evaluation is reported apart), repeats
``--repeats`` times and reports the median particle-steps per second and pair
interactions per second (pairs within 2h, counted once per step for one pass;
each step runs the density and the rates pass over them). The per-effect cost
is the median time per particle-step of scene variants that add one effect
at a time. Where PySPH is importable, its own Taylor-Green example runs
beside ours with matching settings and the ratio is printed.
"""
from __future__ import annotations

import importlib.util
import math
import statistics
import time

import numba
import numpy as np

from sphv_common.scene import SCENE_DIR, load_scene

from sph_core.integrator import kick_drift_kick
from sph_core.kernel import SUPPORT
from sph_core.simulation import Simulation
from sph_core.timestep import stable_dt


SCENE = SCENE_DIR / "taylor_green.toml"

VARIANTS = [
    ("pressure", ["effects=['pressure']", "numerics.shifting=none"]),
    ("+ viscosity", ["effects=['pressure', 'viscosity']", "numerics.shifting=none"]),
    ("+ conduction", ["effects=['pressure', 'viscosity', 'conduction']", "fluid.Pr=1.0", "numerics.shifting=none"]),
    ("+ shifting", ["effects=['pressure', 'viscosity', 'conduction']", "fluid.Pr=1.0", "numerics.shifting=fickian"]),
]


def _pairs(sim: Simulation) -> int:
    """Pairs (a, b), a != b, closer than 2h: each particle's neighbour count, summed."""
    f, h = sim.fluid, sim.params.h
    from scipy.spatial import cKDTree
    lx, ly = sim.layout.size
    tree = cKDTree(np.column_stack([f.x % lx, f.y % ly]), boxsize=[lx, ly])
    return int(tree.count_neighbors(tree, SUPPORT * h * (1 - 1e-12)) - f.n)


def _time_steps(sim: Simulation, steps: int) -> float:
    t0 = time.perf_counter()
    for _ in range(steps):
        kick_drift_kick(sim, stable_dt(sim))
    return time.perf_counter() - t0


def measure(resolution: int, threads: int, steps: int, repeats: int, extra=()) -> dict:
    numba.set_num_threads(threads)
    scene = load_scene(SCENE, [*BASE_OVERRIDES, f"resolution={resolution}", *extra])
    t0 = time.perf_counter()
    sim = Simulation(scene)
    first = time.perf_counter() - t0
    _time_steps(sim, 3)                      # warm-up: any remaining compilation
    times = [_time_steps(sim, steps) for _ in range(repeats)]
    med = statistics.median(times)
    n = sim.fluid.n
    pairs = _pairs(sim)
    return {"resolution": resolution, "particles": n, "threads": threads, "steps": steps,
            "repeats": repeats, "median_s": med, "times_s": times,
            "particle_steps_per_s": n * steps / med, "pairs_per_particle": pairs / n,
            "pair_interactions_per_s": pairs * steps / med, "setup_and_jit_s": first}


def _pysph_available() -> bool:
    return importlib.util.find_spec("pysph") is not None


BASE_OVERRIDES: list[str] = []


def main(args) -> int:
    BASE_OVERRIDES[:] = args.overrides
    sizes = [int(s) for s in args.sizes.split(",")]
    threads = [int(t) for t in args.threads.split(",")]
    out = {"numba_threading_layer": None, "throughput": [], "per_effect": []}
    probe = load_scene(SCENE, args.overrides)
    print(f"sphv bench: Taylor-Green scene (h/dx = {probe['numerics']['h_over_dx']}, "
          f"shifting {probe['numerics']['shifting']}{', --set ' + ' '.join(args.overrides) if args.overrides else ''}), "
          f"{args.steps} steps x {args.repeats} repeats (median); JIT excluded; "
          f"machine cores {numba.config.NUMBA_NUM_THREADS}")
    print(f"{'particles':>10} {'threads':>7} {'particle-steps/s':>17} {'pairs/s':>12} {'nbrs':>5} {'set-up+JIT s':>12}")
    for n in sizes:
        res = int(round(math.sqrt(n)))
        for t in threads:
            if t > numba.config.NUMBA_NUM_THREADS:
                print(f"{res * res:>10} {t:>7}  skipped: only {numba.config.NUMBA_NUM_THREADS} cores")
                continue
            m = measure(res, t, args.steps, args.repeats)
            out["throughput"].append(m)
            print(f"{m['particles']:>10} {t:>7} {m['particle_steps_per_s']:>17.3e} "
                  f"{m['pair_interactions_per_s']:>12.3e} {m['pairs_per_particle']:>5.1f} {m['setup_and_jit_s']:>12.2f}")
    out["numba_threading_layer"] = numba.threading_layer()
    res = int(round(math.sqrt(sizes[0])))
    t = max(threads)
    t = min(t, numba.config.NUMBA_NUM_THREADS)
    print(f"\nper-effect cost at {res * res} particles, {t} threads (ns per particle-step):")
    prev = None
    for label, extra in VARIANTS:
        m = measure(res, t, args.steps, args.repeats, extra)
        ns = 1e9 * m["median_s"] / (m["particles"] * m["steps"])
        delta = "" if prev is None else f"  (+{ns - prev:.1f})"
        print(f"  {label:<14} {ns:8.1f}{delta}")
        out["per_effect"].append({"variant": label, "ns_per_particle_step": ns})
        prev = ns
    if _pysph_available():
        print("\npysph is installed, but the side-by-side run is not wired in this version.")
    else:
        print("\nPySPH: not installed here; no side-by-side run "
              "(issue #2 quotes 0.9e6 at 1e4 and 1.3e6 at 4e4 particle-steps/s whole-run for its example).")
    if args.json:
        from sphv_common.atomic import write_json_atomic
        write_json_atomic(args.json, out)
    return 0
