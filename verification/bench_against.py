"""``sphv bench --against DIR``: this checkout's SPH core against another's, timed side by side.

Two throughputs measured minutes apart on a shared machine compare the
machine's moods as much as the code: its speed has been seen to switch
between levels 1.6 times apart from minute to minute (README, issue #7). Here
each checkout runs in a worker process of its own (its own imports, its own
Numba cache), both hold the Taylor-Green scene as shipped at the same size,
and the two take turns: one block of ``steps`` steps in this checkout, then
one in the other, the order swapped every pair, the worker that waits
blocked on its pipe. Each block pair gives a ratio of throughputs
(this / other); the median of ``repeats`` pairs is reported with its
quartiles, and beside it each checkout's throughput from its median block
time. JIT compilation and cache loading fall in the workers' warm-up
and are not timed. The other checkout needs only the API both sides share:
``sphv_common.scene.load_scene``, ``sph_core.simulation.Simulation``,
``sph_core.integrator.kick_drift_kick`` and ``sph_core.timestep.stable_dt``
(present since the seed commit, so ``git worktree add ../base 0d29cc7`` serves).
"""
from __future__ import annotations

import math
import statistics
import subprocess
import sys
from pathlib import Path

from sphv_common.errors import SceneError

WORKER = r"""
import sys, time
sys.path.insert(0, sys.argv[1])
import numba
numba.set_num_threads(int(sys.argv[3]))
from sphv_common.scene import SCENE_DIR, load_scene
from sph_core.integrator import kick_drift_kick
from sph_core.simulation import Simulation
from sph_core.timestep import stable_dt
sim = Simulation(load_scene(SCENE_DIR / "taylor_green.toml", [f"resolution={sys.argv[2]}"]))
for _ in range(3):
    kick_drift_kick(sim, stable_dt(sim))
print(sim.fluid.x.size, flush=True)
for line in sys.stdin:
    steps = int(line)
    t0 = time.perf_counter()
    for _ in range(steps):
        kick_drift_kick(sim, stable_dt(sim))
    print(time.perf_counter() - t0, flush=True)
"""


def check_checkout(path: str) -> Path:
    """``path`` resolved, if it is a checkout of this project (else a SceneError naming ``--against``)."""
    root = Path(path).resolve()
    if not (root / "sph_core" / "simulation.py").is_file() or not (root / "sphv_common" / "scene.py").is_file():
        raise SceneError("--against", f"{path!r} is not a checkout of this project "
                                      "(needs sph_core/simulation.py and sphv_common/scene.py); "
                                      "accepted: a directory such as a git worktree of another commit")
    return root


class _Worker:
    def __init__(self, root: Path, resolution: int, threads: int):
        self.proc = subprocess.Popen([sys.executable, "-c", WORKER, str(root), str(resolution), str(threads)],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, cwd=root)
        self.particles = int(self._read())

    def _read(self) -> str:
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"the bench worker in {self.proc.args[3]} stopped (exit {self.proc.wait()})")
        return line

    def block(self, steps: int) -> float:
        self.proc.stdin.write(f"{steps}\n")
        self.proc.stdin.flush()
        return float(self._read())

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait()


def compare(other: Path, resolution: int, threads: int, steps: int, repeats: int) -> dict:
    """Block ratios of this checkout's throughput over ``other``'s at one size and thread count."""
    here = Path(__file__).resolve().parents[1]
    mine = _Worker(here, resolution, threads)
    try:
        theirs = _Worker(other, resolution, threads)
    except BaseException:
        mine.close()
        raise
    try:
        times = []
        for i in range(repeats):
            if i % 2 == 0:
                a, b = mine.block(steps), theirs.block(steps)
            else:
                b, a = theirs.block(steps), mine.block(steps)
            times.append((a, b))
    finally:
        mine.close()
        theirs.close()
    ratios = [b / a for a, b in times]      # equal steps and particles: the throughput ratio is the time ratio
    work = mine.particles * steps
    return {"particles": mine.particles, "threads": threads, "steps": steps, "repeats": repeats,
            "ratios": ratios, "median_ratio": statistics.median(ratios),
            "particle_steps_per_s": work / statistics.median(a for a, _ in times),
            "other_particle_steps_per_s": work / statistics.median(b for _, b in times)}


def main(args) -> int:
    other = check_checkout(args.against)
    sizes = [int(s) for s in args.sizes.split(",")]
    threads = [int(t) for t in args.threads.split(",")]
    repeats = max(args.repeats, 9)
    print(f"sphv bench --against {other}: Taylor-Green scene as shipped, {repeats} pairs of {args.steps}-step "
          f"blocks, alternating (order swapped each pair); this checkout's throughput over the other's")
    print(f"{'particles':>10} {'threads':>7} {'median':>7} {'quartiles':>13} {'this (p-steps/s)':>17} {'other':>10}")
    rows = []
    for n in sizes:
        for t in threads:
            r = compare(other, int(round(math.sqrt(n))), t, args.steps, repeats)
            q1, _, q3 = statistics.quantiles(r["ratios"], n=4)
            print(f"{r['particles']:>10} {t:>7} {r['median_ratio']:>7.3f} {q1:>6.3f}-{q3:<6.3f} "
                  f"{r['particle_steps_per_s']:>17.3e} {r['other_particle_steps_per_s']:>10.3e}", flush=True)
            rows.append(r)
    if args.json:
        from sphv_common.atomic import write_json_atomic
        write_json_atomic(args.json, {"against": str(other), "rows": rows})
    return 0
