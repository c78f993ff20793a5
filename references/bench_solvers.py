"""Measure the FiPy linear-solver set-ups on the cavity: ``python -m references.bench_solvers``.

Each set-up (transport solver / pressure solver) solves the same Boussinesq
cavity from rest to the steady-state tolerance; the table gives sweeps,
wall time, time per sweep and Nu_hot (which must agree between set-ups).
The fastest set-up that converges is the default in ``sphv_common.schema``.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time

from .metrics import wall_nusselt
from .scene import case_from_scene, load
from sphv_common.scene import SCENE_DIR as SCENES
from .solver import CavitySolver

SETUPS = [("lu", "lu"), ("lu", "pcg"), ("bicgstab", "lu"), ("gmres", "lu"),
          ("bicgstab-jacobi", "lu"), ("gmres-jacobi", "lu"), ("bicgstab-jacobi", "pcg")]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m references.bench_solvers")
    ap.add_argument("--grid", type=int, default=48)
    ap.add_argument("--Ra", type=float, default=1e4)
    ap.add_argument("--setups", default=None, help="comma list of transport/pressure, e.g. lu/lu,lu/pcg")
    args = ap.parse_args(argv)
    setups = [tuple(s.split("/")) for s in args.setups.split(",")] if args.setups else SETUPS
    base = case_from_scene(load(SCENES / "cavity_boussinesq.toml",
                                [f"fluid.Ra={args.Ra:g}", f"reference.grid={args.grid}"]))
    print(f"Boussinesq Ra={args.Ra:g}, grid {args.grid}: transport/pressure solver, sweeps, wall s, ms/sweep, Nu_hot, status")
    for tr, pr in setups:
        case = dataclasses.replace(base, solver_transport=tr, solver_pressure=pr)
        s = CavitySolver(case)
        t0 = time.perf_counter()
        out = s.run()
        wall = time.perf_counter() - t0
        nu = wall_nusselt(s, "left", 1.0)
        print(f"  {tr:>16}/{pr:<5} {out['sweeps']:6d} {wall:8.1f} {1e3 * wall / out['sweeps']:8.1f} {nu:.6f}  {out['status']}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
