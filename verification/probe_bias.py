"""What the SPH probe alone does to an exact profile: the part of a profile gate's deviation that is the probe's.

``python -m verification.probe_bias [--resolution 100] [--reference RECORD]``

The full suite's profile gates (:mod:`verification.profiles`) compare the SPH run's probed centreline
profiles with the FiPy reference's. The probe is a linear moving-least-squares fit over the fluid
particles within 2h (:mod:`sph_core.probe`): it reproduces linear fields and smooths curvature, by about
phi'' times the kernel's second moment in the interior, and it fits one-sidedly beside a wall. To see
how much of a deviation that smoothing makes, this command lays the reference's own profiles on the
particles of an SPH cavity at rest (the lattice of ``--resolution`` per side): v(x) on y = 1/2 as a field
of x only, u(y) on x = 1/2 as a field of y only, each the cubic spline through the reference's 101
points; it then samples them with the solver's probe (:func:`sph_core.diagnostics.sample`, the code the
runs use) at the same points and prints the deviation of the probed profile from the reference profile,
on the profile gate's scale: the largest, where it sits, and at the points given.

Measured with it on 2026-12-16 (Ra 1e5, 100 per side, the FiPy 128 grid; seconds): v(x) 1.62 % at
x = 0.02 and 0.98 over the interior points, 2.51 % at the wall points, 0.84 % at v's peak (x = 0.06);
u(y) at most 0.27 % (y = 0.09). The SPH run's deviations there are 3.98 % (x = 0.02) and 5.95 % (y = 0.66,
where the probe's part is 0.05 %).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def probed(reference: dict, resolution: int, overrides=()) -> dict[str, np.ndarray]:
    """The reference record's u(y) and v(x) profiles laid on the lattice of a cavity at rest with
    ``resolution`` particles per side and sampled back by the SPH probe at the profile points (the
    scene's own probe, quadratic since 2026-12-21; ``overrides`` as ``--set``)."""
    from scipy.interpolate import CubicSpline

    from sph_core.diagnostics import sample
    from sph_core.simulation import Simulation
    from sphv_common.scene import load_scene

    m = reference["metrics"]
    pts = np.asarray(m["profile_points"], dtype=float)
    scene = load_scene("cavity_boussinesq", [f"resolution={resolution}", *overrides])
    lx, ly = scene["domain"]["size"]
    sim = Simulation(scene)
    f = sim.fluid
    f.v = CubicSpline(pts * lx, np.asarray(m["v_profile"], dtype=float))(f.x)
    f.u = CubicSpline(pts * ly, np.asarray(m["u_profile"], dtype=float))(f.y)
    u = sample(sim, np.full_like(pts, 0.5 * lx), pts * ly, ["u"])["u"]
    v = sample(sim, pts * lx, np.full_like(pts, 0.5 * ly), ["v"])["v"]
    return {"profile_points": pts, "u_profile": u, "v_profile": v}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m verification.probe_bias", description=__doc__.split("\n")[0])
    p.add_argument("--resolution", type=int, default=100, help="SPH particles per side (default 100)")
    p.add_argument("--reference", default=str(HERE / "records/full/fv.boussinesq.ra1e5/128.json"),
                   help="a FiPy result record (default: the full suite's Ra 1e5, 128 grid)")
    p.add_argument("--run", default=str(HERE / "records/full/sph.cavity_boussinesq.ra1e5/100.json"),
                   help="an SPH record to set beside it (default: the full suite's Ra 1e5, 100 per side)")
    p.add_argument("--at", default="0.01,0.02,0.03,0.06,0.3,0.66,0.98",
                   help="profile coordinates to print (comma separated)")
    args = p.parse_args(argv)
    try:
        ref = json.loads(Path(args.reference).read_text())["record"]
        run = json.loads(Path(args.run).read_text())["record"] if args.run else None
    except (OSError, ValueError, KeyError) as err:        # one line, exit 2 (no traceback)
        print(f"probe_bias: error: --reference/--run: not a readable result record ({err})", file=sys.stderr)
        return 2
    got = probed(ref, args.resolution)
    pts = got["profile_points"]
    at = [int(np.argmin(np.abs(pts - float(s)))) for s in args.at.split(",") if s.strip()]
    for name in ("u_profile", "v_profile"):
        b = np.asarray(ref["metrics"][name], dtype=float)
        scale = float(np.max(np.abs(b)))
        probe = (got[name] - b) / scale
        inner = int(np.argmax(np.abs(probe[1:-1]))) + 1
        line = (f"{name}: the probe on the reference, largest {np.max(np.abs(probe)):.2%} "
                f"(at {pts[int(np.argmax(np.abs(probe)))]:.2f}), over the interior points {abs(probe[inner]):.2%} "
                f"(at {pts[inner]:.2f})")
        sph = None
        if run is not None:
            sph = (np.asarray(run["metrics"][name], dtype=float) - b) / scale
            line += f"; the SPH run, largest {np.max(np.abs(sph)):.2%} (at {pts[int(np.argmax(np.abs(sph)))]:.2f})"
        print(line)
        for i in at:
            print(f"  at {pts[i]:.2f}: probe {probe[i]:+.2%}" + (f", SPH run {sph[i]:+.2%}" if sph is not None else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
