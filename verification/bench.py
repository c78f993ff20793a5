"""``sphv bench``: throughput of the SPH core on the Taylor-Green scene.

For each particle count and thread count it times ``--steps`` steps after a
warm-up (so JIT compilation and cache loading are excluded; the compile or
cache-load time of the first force evaluation is reported apart), repeats
``--repeats`` times and reports the median particle-steps per second and pair
interactions per second (pairs within 2h, counted once per step for one pass;
each step runs the density and the rates pass over them). The Boussinesq
cavity as shipped follows at the same sizes (its pairs: fluid-fluid only), then the non-Boussinesq
cavity as shipped with its cost over the Boussinesq one, from blocks of steps of the two
timed alternately in one process (:func:`paired_cost`). The per-effect cost
is the median time per particle-step of scene variants that add one effect
at a time. ``--developed T`` measures only the non-Boussinesq cost, after both cavities ran to buoyant time T
(:func:`developed_cost`). Where PySPH is importable (or ``--pysph-python`` names an
interpreter that has it), its own Taylor-Green example runs beside ours with
the same particle counts, thread counts and h/dx, and the ratio is printed.
"""
from __future__ import annotations

import importlib.util
import math
import os
import re
import subprocess
import sys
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
    if all(sim.layout.periodic):
        tree = cKDTree(np.column_stack([f.x % lx, f.y % ly]), boxsize=[lx, ly])
    else:   # a walled box: fluid-fluid pairs only (the fluid-wall pairs come on top)
        tree = cKDTree(np.column_stack([f.x, f.y]))
    return int(tree.count_neighbors(tree, SUPPORT * h * (1 - 1e-12)) - f.n)


def _time_steps(sim: Simulation, steps: int) -> float:
    t0 = time.perf_counter()
    for _ in range(steps):
        kick_drift_kick(sim, stable_dt(sim))
    return time.perf_counter() - t0


CAVITY = SCENE_DIR / "cavity_boussinesq.toml"
"""The Boussinesq cavity as shipped (issue #8): walls, buoyancy, conduction, shifting, Ra 1e5."""
CAVITY_SETS = ["fluid.Ra=1e5"]
LEQUERE = SCENE_DIR / "cavity_lequere.toml"
"""The non-Boussinesq cavity as shipped (issue #9): rest density, exact buoyancy, Sutherland, h per particle."""


def measure(resolution: int, threads: int, steps: int, repeats: int, extra=(), scene_file=None) -> dict:
    numba.set_num_threads(threads)
    if scene_file is None:
        scene = load_scene(SCENE, [*BASE_OVERRIDES, f"resolution={resolution}", *extra])
    else:
        scene = load_scene(scene_file, [f"resolution={resolution}", *extra])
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


def paired_cost(resolution: int, threads: int, steps: int, repeats: int, developed: float = 0.0,
                sets=()) -> dict:
    """The non-Boussinesq cavity's step over the Boussinesq cavity's, both as shipped at ``resolution``
    per side, timed in alternating blocks of ``steps`` steps within one process (after a warm-up of each),
    so that both see the machine in the same state: the median of the ``repeats`` block ratios. On this
    shared machine the throughput of one scene moves by tens of per cent between runs minutes apart, and
    two separate medians gave ratios from 1.03 to 1.87 for one code (README, issue #9's cost).

    ``developed``: first advance both to this buoyant time (untimed), so that the blocks time a developed
    flow rather than the start, where every particle has the lattice's h and neighbours; ``sets``:
    overrides applied to both scenes (e.g. ``fluid.Ra=1e4``, where the shipped Le Quere scene at Ra 1e6
    does not develop at 100 per side: it stops on the density monitor at t = 4.6). The neighbour counts
    (fluid and wall neighbours of each fluid particle) of both are returned as they were at the end of
    the timed blocks.
    """
    from sph_core.diagnostics import neighbour_counts
    numba.set_num_threads(threads)
    sims = [Simulation(load_scene(CAVITY, [f"resolution={resolution}", *CAVITY_SETS, *sets])),
            Simulation(load_scene(LEQUERE, [f"resolution={resolution}", *sets]))]
    for sim in sims:
        _time_steps(sim, 3)
        while sim.t < developed:
            kick_drift_kick(sim, stable_dt(sim))
    t_from = [sim.t for sim in sims]
    pairs = [(_time_steps(sims[0], steps), _time_steps(sims[1], steps)) for _ in range(repeats)]
    ratios = [n / b for b, n in pairs]
    counts = [neighbour_counts(sim) for sim in sims]
    return {"resolution": resolution, "threads": threads, "steps": steps, "repeats": repeats,
            "developed": developed, "sets": list(sets), "timed_from_t": t_from,
            "ratios": ratios, "cost_over_boussinesq": statistics.median(ratios),
            "neighbours": {"boussinesq": counts[0], "nonboussinesq": counts[1]}}


def _pysph_python(explicit: str | None) -> str | None:
    """The interpreter that has PySPH: ``--pysph-python``, else this one if it imports pysph."""
    if explicit:
        return explicit
    return sys.executable if importlib.util.find_spec("pysph") is not None else None


def pysph_taylor_green(python: str, nx: int, threads: int, h_over_dx: float, t_end: float) -> dict:
    """PySPH's own Taylor-Green example (``--scheme wcsph --kernel WendlandQuintic --openmp``).

    Particle-steps per second from the example's own "Run took" time (its set-up
    and compilation excluded, as for ours), with steps = ceil(t_end / dt) from
    the dt it prints. Its Wendland quintic has support 2h like ours; h/dx is matched.
    """
    cmd = [python, "-m", "pysph.examples.taylor_green", "--scheme", "wcsph", "--kernel", "WendlandQuintic",
           "--openmp", "--nx", str(nx), "--hdx", str(h_over_dx), "--tf", str(t_end), "--disable-output",
           "-d", os.path.join(os.environ.get("TMPDIR", "/tmp"), f"sphv_pysph_tg_{nx}")]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=3600).stdout
    head = re.search(r"nfluid = (\d+), dt = ([0-9.eE+-]+)", out)
    took = re.search(r"Run took: ([0-9.eE+-]+) secs", out)
    if not (head and took):
        raise RuntimeError("could not read PySPH's output: " + out[-300:])
    n, dt, secs = int(head.group(1)), float(head.group(2)), float(took.group(1))
    steps = math.ceil(t_end / dt - 1e-9)
    return {"particles": n, "threads": threads, "steps": steps, "run_s": secs, "particle_steps_per_s": n * steps / secs}


BASE_OVERRIDES: list[str] = []


def _scene_rows(scene_file, extra, sizes, threads, args, cost: bool = False) -> list[dict]:
    """:func:`measure` a shipped scene at every size and thread count, printing a row for each; with
    ``cost``, also the non-Boussinesq step's cost over the Boussinesq step's (:func:`paired_cost`)."""
    rows = []
    for res, t in _runnable(sizes, threads):
        m = measure(res, t, args.steps, args.repeats, extra, scene_file=scene_file)
        note = ""
        if cost:                    # from alternating blocks, not from the two scenes' row medians
            paired = paired_cost(res, t, args.steps, max(args.repeats, 9))
            m["cost_over_boussinesq"], m["cost_ratios"] = paired["cost_over_boussinesq"], paired["ratios"]
            note = "   " + _cost_note(paired)
        rows.append(m)
        print(f"{m['particles']:>10} {t:>7} {m['particle_steps_per_s']:>17.3e} "
              f"{m['pair_interactions_per_s']:>12.3e} {m['pairs_per_particle']:>5.1f} {m['setup_and_jit_s']:>12.2f}{note}")
    return rows


def _runnable(sizes, threads):
    """(particles per side, threads) for every size and every thread count this machine has."""
    for n in sizes:
        for t in threads:
            if t <= numba.config.NUMBA_NUM_THREADS:
                yield int(round(math.sqrt(n))), t


def _cost_note(paired: dict) -> str:
    """``x1.41 (quartiles 1.33-1.52, 9 paired blocks)`` from :func:`paired_cost`'s result."""
    q1, _, q3 = statistics.quantiles(paired["ratios"], n=4)
    return f"x{paired['cost_over_boussinesq']:.2f} (quartiles {q1:.2f}-{q3:.2f}, {len(paired['ratios'])} paired blocks)"


def developed_cost(args, sizes, threads) -> dict:
    """``--developed T``: only the non-Boussinesq step's cost over the Boussinesq step's
    (:func:`paired_cost`), each pair of cavities first advanced to buoyant time T (``--cavity-set``
    overrides on both), with the neighbour counts the cost follows."""
    print(f"sphv bench: the non-Boussinesq cavity's step over the Boussinesq cavity's after both ran to "
          f"t = {args.developed:g}{' with ' + ' '.join(args.cavity_sets) if args.cavity_sets else ''} "
          f"(untimed), in alternating blocks of {args.steps} steps (issue #9 goal: at most 1.5); "
          f"machine cores {numba.config.NUMBA_NUM_THREADS}")
    rows = []
    for res, t in _runnable(sizes, threads):
        paired = paired_cost(res, t, args.steps, max(args.repeats, 9), args.developed, args.cavity_sets)
        nb = paired["neighbours"]
        print(f"{res * res:>10} particles, {t} threads: {_cost_note(paired)}; neighbours min/mean/max "
              f"{nb['boussinesq']['min']}/{nb['boussinesq']['mean']:.1f}/{nb['boussinesq']['max']} (Boussinesq), "
              f"{nb['nonboussinesq']['min']}/{nb['nonboussinesq']['mean']:.1f}/{nb['nonboussinesq']['max']} "
              f"(non-Boussinesq)")
        rows.append(paired)
    return {"numba_threading_layer": numba.threading_layer(), "developed_cost": rows}


def main(args) -> int:
    BASE_OVERRIDES[:] = args.overrides
    sizes = [int(s) for s in args.sizes.split(",")]
    threads = [int(t) for t in args.threads.split(",")]
    if args.developed > 0.0:
        out = developed_cost(args, sizes, threads)
        if args.json:
            from sphv_common.atomic import write_json_atomic
            write_json_atomic(args.json, out)
        return 0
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
    print(f"\nBoussinesq cavity as shipped (Ra 1e5, walls, buoyancy, conduction, shifting), "
          f"{args.steps} steps x {args.repeats} repeats:")
    out["cavity"] = _scene_rows(CAVITY, CAVITY_SETS, sizes, threads, args)
    print(f"\nnon-Boussinesq cavity as shipped (the Le Quere scene: epsilon 0.6, Sutherland, h per particle; "
          f"from its start at T0), {args.steps} steps x {args.repeats} repeats, and its step's cost over the "
          f"Boussinesq cavity's (issue #9 goal: at most 1.5):")
    out["cavity_nonboussinesq"] = _scene_rows(LEQUERE, [], sizes, threads, args, cost=True)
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
    python = _pysph_python(args.pysph_python)
    if python is None:
        print("\nPySPH: not importable here (pass --pysph-python PATH to an interpreter that has it); "
              "no side-by-side run.")
    else:
        h_over_dx = load_scene(SCENE, args.overrides)["numerics"]["h_over_dx"]
        print(f"\nPySPH Taylor-Green example beside ours (wcsph, WendlandQuintic, --openmp, h/dx {h_over_dx}, "
              f"t_end {args.pysph_t_end}; its own 'Run took' time):")
        out["pysph"] = []
        for m in out["throughput"]:
            ref = pysph_taylor_green(python, m["resolution"], m["threads"], h_over_dx, args.pysph_t_end)
            ref["ratio_sphv_over_pysph"] = m["particle_steps_per_s"] / ref["particle_steps_per_s"]
            out["pysph"].append(ref)
            print(f"  {m['particles']:>8} particles, {m['threads']} threads: PySPH {ref['particle_steps_per_s']:.3e}, "
                  f"sphv {m['particle_steps_per_s']:.3e}, ratio {ref['ratio_sphv_over_pysph']:.2f}")
    if args.json:
        from sphv_common.atomic import write_json_atomic
        write_json_atomic(args.json, out)
    return 0
