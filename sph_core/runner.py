"""Run a scene to its end time: events (snapshots, checkpoints), monitors, resume, timing.

Throughput (``particle_steps_per_s``) counts only the stepping loop; the
set-up, first force evaluation and JIT compilation (or cache load) are timed
apart as ``startup_s``.

Before anything is allocated a run is refused (``SceneError``, exit 2 at the
command) when its memory estimate exceeds what the machine has available
(:func:`estimate_memory`) or its output folder cannot be written. While it
steps, SIGINT and SIGTERM stop it at the end of the current step with a
checkpoint and status ``interrupted`` (``sphv_common.interrupt``).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from sphv_common.atomic import ensure_writable_dir
from sphv_common.errors import SceneError
from sphv_common.interrupt import StopRequest
from sphv_common.provenance import code_version, scene_hash
from sphv_common.resources import gib, memory_bytes

from .geometry import lattice_counts
from . import diagnostics, monitors
from .integrator import kick_drift_kick
from .kernel import SUPPORT
from .output import read_checkpoint, write_checkpoint, write_snapshot
from .simulation import Simulation
from .timestep import stable_dt

MONITOR_EVERY = 50
"""Steps between the NaN monitor's checks."""

SERIAL_BELOW = 4000
"""Default thread count is 1 below this many fluid particles: there a parallel
loop's start-up (tens of microseconds idle, milliseconds on a loaded machine)
costs more than the loop."""

BYTES_PER_FLUID = 40 * 8
"""Bytes per fluid particle besides its neighbour lists: up to 32 float64
columns of :class:`.state.Fluid` (the two-column shifting gradients counted
twice) plus the set-up's lattice temporaries."""

BYTES_PER_WALL = 24 * 8
"""Bytes per dummy wall particle (:class:`.state.Walls` and its mirror points)."""


def estimate_memory(scene: dict) -> tuple[int, int, int]:
    """(fluid particles, wall particles, bytes) a run of ``scene`` needs, from its lattice alone.

    Neighbour lists dominate: int32 rows of ``capacity`` entries per fluid
    particle, one list against the fluid and one against the walls, with the
    capacity :class:`.simulation.Simulation` starts from, 2 pi (2h/dx)^2 + 8.
    Python integers throughout, so an absurd resolution gives a number, not an
    overflow. It is a lower bound of the peak (rows grow when a list overflows).
    """
    nx, ny = lattice_counts(scene)
    h_over_dx = scene["numerics"]["h_over_dx"]
    layers = math.ceil(SUPPORT * h_over_dx - 1e-9)
    dom = scene["domain"]
    walls_x = (dom["left"]["kind"] == "wall") + (dom["right"]["kind"] == "wall")
    walls_y = (dom["bottom"]["kind"] == "wall") + (dom["top"]["kind"] == "wall")
    n_fluid = nx * ny
    n_wall = (nx + walls_x * layers) * (ny + walls_y * layers) - n_fluid
    capacity = int(2.0 * math.pi * (SUPPORT * h_over_dx) ** 2) + 8
    lists = 2 if n_wall else 1
    nbytes = n_fluid * (BYTES_PER_FLUID + lists * 4 * (capacity + 1)) + n_wall * BYTES_PER_WALL
    return n_fluid, n_wall, nbytes


def check_fits(scene: dict) -> None:
    """Raise ``SceneError('resolution')`` when the run's estimate exceeds the memory available now."""
    n_fluid, n_wall, need = estimate_memory(scene)
    available, total = memory_bytes()
    if available is not None and need > available:
        has = f"{gib(available)} available" + (f" of {gib(total)}" if total else "")
        raise SceneError("resolution", f"{scene['resolution']} gives {n_fluid:.3g} fluid and {n_wall:.3g} wall "
                                       f"particles, about {gib(need)} with neighbour lists, and this machine has "
                                       f"{has}; accepted: a resolution whose run fits in memory")


@dataclass
class RunOutcome:
    """What a run gives back: the result fields (result.json, less metrics) and the final particles.

    ``signal`` is the signal number (SIGINT, SIGTERM) that stopped the run early, else None.
    """

    result: dict
    fields: dict[str, np.ndarray]
    sim: Simulation
    signal: int | None = None


def _restore(sim: Simulation, fields: dict[str, np.ndarray], meta: dict) -> None:
    sim.restore(fields, meta["t"], meta["steps"])


def _next_event(every: float, t: float) -> float:
    return math.inf if every <= 0 else (math.floor(t / every + 1e-9) + 1) * every


def trajectory_hash(scene: dict) -> str:
    """The scene's hash without ``run.t_end``: runs that differ only in their end follow one trajectory."""
    return scene_hash({**scene, "run": {k: v for k, v in scene["run"].items() if k != "t_end"}})


def _resumable(meta: dict, hashes: tuple[str, str], t_end: float) -> bool:
    """Whether a checkpoint continues this run (``hashes``: its scene and trajectory hashes): the same
    scene, or the same trajectory stopped before this run's end (a run extended to a later ``run.t_end``;
    its steps land on the same checkpoint times, so where the earlier end was one of them the extended run
    equals one made in a single go)."""
    if meta["scene_hash"] == hashes[0]:
        return True
    return meta.get("trajectory_hash") == hashes[1] and meta["t"] < t_end


def run(scene: dict, out_dir: str | Path | None = None, threads: int | None = None,
        progress: bool = False, resume: bool = True) -> RunOutcome:
    """Advance ``scene`` to ``run.t_end``; write snapshots and checkpoints to ``out_dir``.

    With ``resume`` a checkpoint in ``out_dir`` of the same scene, or of the same scene with an earlier
    ``run.t_end`` (:func:`_resumable`), is continued from."""
    shash, thash = scene_hash(scene), trajectory_hash(scene)
    out = Path(out_dir) if out_dir is not None else None
    runc = scene["run"]
    t_end = runc["t_end"]
    check_fits(scene)
    if out is not None:
        ensure_writable_dir(out, "--out")

    t0 = time.perf_counter()
    sim = Simulation(scene)
    startup = time.perf_counter() - t0
    if threads is None:
        threads = 1 if sim.fluid.n < SERIAL_BELOW else numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))

    snapshots = 0
    resumed_from = None
    if out is not None and resume:
        found = read_checkpoint(out)
        if found is not None and _resumable(found[1], (shash, thash), t_end):
            _restore(sim, *found)
            snapshots = found[1]["snapshots"]
            resumed_from = sim.t

    bar = _progress(progress, t_end, sim.t)
    steps0 = sim.step_count
    t_loop = time.perf_counter()
    with StopRequest() as stop:
        status, snapshots = _step_loop(sim, runc, out, (shash, thash), snapshots, bar, stop)
    loop_s = time.perf_counter() - t_loop
    if bar is not None:
        bar[0].stop()
    if status.startswith("ok") and not _finite(sim):
        status = f"nan: non-finite state at step {sim.step_count}, t = {sim.t:.6g}"
    tripped = status.startswith(("monitor:", "nan:"))
    fields = sim.in_original_order()
    if tripped:
        pass   # the last good checkpoint stays; the failing state is not written over it
    elif out is not None and stop.signum is not None:
        # no snapshot: the resumed run then writes exactly the snapshots an uninterrupted one does
        write_checkpoint(out, sim.checkpoint_arrays(), sim.t, sim.step_count, shash, snapshots,
                         trajectory_hash=thash)
    elif out is not None:
        write_snapshot(out, snapshots, sim.t, fields)
        write_checkpoint(out, sim.checkpoint_arrays(), sim.t, sim.step_count, shash, snapshots + 1,
                         trajectory_hash=thash)
    steps = sim.step_count - steps0
    result = {
        "solver": "sph",
        "scene": scene,
        "scene_hash": shash,
        "code_version": code_version(),
        "resolution": scene["resolution"],
        "particles": int(sim.fluid.n),
        "wall_particles": int(sim.walls.n) if sim.walls is not None else 0,
        "steps": int(sim.step_count),
        "t_end": float(sim.t),
        "wall_time_s": loop_s,
        "startup_s": startup,
        "particle_steps_per_s": sim.fluid.n * steps / loop_s if loop_s > 0 and steps else 0.0,
        "threads": numba.get_num_threads(),
        "resumed_from_t": resumed_from,
        "status": "ok" if status.startswith("ok") else status,
        "stopped_by": ("steady_state" if status.startswith("ok:") else "t_end") if status.startswith("ok") else None,
        "steady": status[4:] if status.startswith("ok:") else None,
        "parameters": {k: v for k, v in vars(sim.params).items()},
        "history": sim.history,
    }
    if scene["case"] == "cavity" and not tripped:
        result["cavity"] = diagnostics.cavity(sim, averaged=runc["average_window"] > 0)
    if sim.rest_state is not None:
        result["variable_density"] = diagnostics.variable_density(sim)
    return RunOutcome(result=result, fields=fields, sim=sim, signal=stop.signum)


def _step_loop(sim, runc, out, hashes, snapshots, bar, stop) -> tuple[str, int]:
    """Step to ``run.t_end`` or to steady state; (status, snapshots written). Ends early on
    max_steps, a tripped monitor (:mod:`.monitors`) or a stop request."""
    t_end = runc["t_end"]
    next_out = _next_event(runc["output_every"], sim.t)
    next_ckpt = _next_event(runc["checkpoint_every"], sim.t)
    next_diag = _next_event(runc["diagnostics_every"], sim.t)
    dt0 = stable_dt(sim)
    while sim.t < t_end * (1 - 1e-12):
        if stop.signum is not None:
            return f"interrupted: {stop.name} at step {sim.step_count}, t = {sim.t:.6g}", snapshots
        if sim.step_count >= runc["max_steps"]:
            return f"max_steps: stopped at step {sim.step_count} (run.max_steps), t = {sim.t:.6g}", snapshots
        # steps land on outputs and checkpoints; diagnostics are taken at the first step end past their time:
        # a step cut short to land on it would start from the state just after the last shift, with no
        # drift to answer it, and its wall heats were biased (the non-Boussinesq cavity, epsilon 0.6, 50 per
        # side: a net -2.5e-4 through the walls sampled so, while its heat content changed by under 1e-5)
        target = min(t_end, next_out, next_ckpt)
        dt = stable_dt(sim)
        if sim.t + dt >= target * (1 - 1e-12) and target > sim.t:
            dt = target - sim.t
        # wall heats of a step that ends at a diagnostics time (or the end) are taken at its evaluation
        sim.measure_heat = sim.t + dt >= min(next_diag, t_end) * (1 - 1e-12)
        kick_drift_kick(sim, dt)
        if sim.step_count % MONITOR_EVERY == 0:
            tripped = monitors.check(sim, runc, stable_dt(sim), dt0)
            if tripped:
                return tripped, snapshots
        if sim.t >= next_diag * (1 - 1e-12):
            sim.record_history(stable_dt(sim))
            if runc["average_window"] > 0 and sim.scene["case"] == "cavity":
                diagnostics.record_probes(sim, runc["average_window"])
            next_diag = _next_event(runc["diagnostics_every"], sim.t)
            if runc["steady_tolerance"] > 0:
                residual = monitors.steady(sim.history, runc, monitors.fixed_sides(sim.scene))
                if residual is not None and residual < runc["steady_tolerance"]:
                    return f"ok: steady at t = {sim.t:.6g} (residual {residual:.2e} per time unit)", snapshots
        if sim.t >= next_out * (1 - 1e-12):
            if out is not None:
                write_snapshot(out, snapshots, sim.t, sim.in_original_order())
                snapshots += 1
            next_out = _next_event(runc["output_every"], sim.t)
        if sim.t >= next_ckpt * (1 - 1e-12):
            if out is not None:
                write_checkpoint(out, sim.checkpoint_arrays(), sim.t, sim.step_count, hashes[0], snapshots,
                                 trajectory_hash=hashes[1])
            next_ckpt = _next_event(runc["checkpoint_every"], sim.t)
        if bar is not None:
            bar[0].update(bar[1], completed=sim.t)
    return "ok", snapshots


def _finite(sim: Simulation) -> bool:
    return all(np.isfinite(a).all() for a in sim.fluid.arrays().values() if a.dtype.kind == "f")


def _progress(enabled: bool, t_end: float, t: float):
    if not enabled:
        return None
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn
    bar = Progress(TextColumn("t"), BarColumn(), TextColumn("{task.completed:.4g}/{task.total:.4g}"),
                   TimeRemainingColumn(), transient=True)
    task = bar.add_task("run", total=t_end, completed=t)
    bar.start()
    return bar, task
