"""How much the SPH cavity's probed velocities scatter in time, and what the probe cadence does to the averages.

``python -m verification.probe_scatter [--Ra 1e5] [--resolution 100] [--t-end 35]``

One run of ``cavity_boussinesq`` to ``--t-end`` with the steady stop off and the probes read every
0.05 time units over the last 15 (``run.diagnostics_every``, ``run.average_window``; reading them does
not change the steps). It prints

* the standard deviation, from sample to sample over the last 5 units, of u(x = 1/2, y) at the point of
  the largest |u| (kappa/L) and its autocorrelation at lags of 0.05, 0.1, 0.2, 0.4: how fast the
  scatter about the steady field forgets itself;
* nu_hot, u_max, v_max and the u(y), v(x) profile deviations from the FiPy record given
  (``verification.profiles.deviation``, the full suite's profile gate) for the mean over four subsets
  of the same samples: the last 5 units every 0.5 (11 samples, the cadence of the earlier records) and
  every 0.05, the last 15 every 0.5 and every 0.05.

Measured with it on 2026-12-16 (Ra 1e5, 100 per side, t_end 35, 1 thread, about 9 minutes): standard
deviation 2.51 kappa/L at y = 0.15 (7 % of u_max), autocorrelation 0.65 / 0.11 / 0.01 / -0.18; over the last 5
units u_max 35.44 and a u(y) deviation of 7.35 % from 11 samples, 34.90 and 3.98 % from 101. The full
suite's SPH Boussinesq cases read their probes every 0.05 since.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
EVERY = 0.05
COARSE = 10          # every 10th sample: the cadence of 0.5


def _subset_metrics(scene, outcome, keep):
    from sph_core import diagnostics

    from . import metrics
    sim = outcome.sim
    saved = sim.samples
    sim.samples = {k: [v[i] for i in keep] for k, v in saved.items()}
    try:
        result = dict(outcome.result, cavity=diagnostics.cavity(sim, averaged=True))
        return metrics.compute(scene, outcome.fields, result)
    finally:
        sim.samples = saved


def main(argv=None) -> int:
    from sph_core import run
    from sphv_common.scene import load_scene
    from sphv_common.units import buoyant

    from .profiles import deviation

    p = argparse.ArgumentParser(prog="python -m verification.probe_scatter", description=__doc__.split("\n")[0])
    p.add_argument("--Ra", type=float, default=1e5)
    p.add_argument("--resolution", type=int, default=100)
    p.add_argument("--t-end", type=float, default=35.0)
    p.add_argument("--reference", default=str(HERE / "records/full/fv.boussinesq.ra1e5/128.json"),
                   help="a FiPy result record on the same profile points (default: the full suite's Ra 1e5, 128 grid)")
    args = p.parse_args(argv)
    scene = load_scene("cavity_boussinesq", [f"fluid.Ra={args.Ra:g}", f"resolution={args.resolution}",
                                             f"run.t_end={args.t_end:g}", f"run.diagnostics_every={EVERY:g}",
                                             "run.steady_tolerance=0", "run.average_window=15"])
    outcome = run(scene, out_dir=None, threads=1)
    ref = json.loads(Path(args.reference).read_text())["record"]
    t = np.array([float(x[0]) for x in outcome.sim.samples["t"]])
    tick = np.round(t / EVERY).astype(int)             # a sample follows its time by under one step

    to_kappa = buoyant(scene["fluid"]["Ra"], scene["fluid"]["Pr"]).u_b_over_kappa
    last5 = t >= args.t_end - 5 - 1e-9
    u = np.stack(outcome.sim.samples["u_profile"])[last5] * to_kappa
    peak = int(np.argmax(np.abs(u.mean(axis=0))))
    x = u[:, peak] - u[:, peak].mean()
    lags = {k * EVERY: float(np.corrcoef(x[:-k], x[k:])[0, 1]) for k in (1, 2, 4, 8)}
    print(f"u at y = {peak / (u.shape[1] - 1):.2f}: standard deviation {x.std():.3g} kappa/L over {x.size} samples; "
          "autocorrelation " + ", ".join(f"{v:.2f} at {k:g}" for k, v in lags.items()))

    for label, keep in (("last 5, every 0.5", last5 & (tick % COARSE == 0)), ("last 5, every 0.05", last5),
                        ("last 15, every 0.5", tick % COARSE == 0), ("last 15, every 0.05", np.ones_like(last5))):
        m = _subset_metrics(scene, outcome, np.nonzero(keep)[0])
        rec = {"metrics": m, "scene": scene}
        du, dv = deviation(rec, ref, "u_profile")[0], deviation(rec, ref, "v_profile")[0]
        print(f"{label:20s} {int(keep.sum()):4d} samples: nu_hot {m['nu_hot']:.4f} u_max {m['u_max']:.3f} "
              f"v_max {m['v_max']:.3f} u(y) {du:.2%} v(x) {dv:.2%}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
