"""How much the SPH cavity's probed velocities scatter in time, and what the probe cadence does to the averages.

``python -m verification.probe_scatter [--Ra 1e5] [--resolution 100] [--t-end 35] [--average-window 15]
[--lengths 10,20]``

One run of ``cavity_boussinesq`` to ``--t-end`` with the steady stop off and the probes read every
0.05 time units over the last ``--average-window`` (``run.diagnostics_every``, ``run.average_window``;
reading them does not change the steps). It prints

* the standard deviation, from sample to sample over the last 5 units, of u(x = 1/2, y) at the point of
  the largest |u| (kappa/L) and its autocorrelation at lags of 0.05, 0.1, 0.2, 0.4: how fast the
  scatter about the steady field forgets itself;
* nu_hot, u_max, v_max and the u(y), v(x) profile deviations from the FiPy record given
  (``verification.profiles.deviation``, the full suite's profile gate), with T(x) and y_nu_max, for the
  mean over subsets of the same samples: the last 5 units, the last ``--average-window`` and each of
  ``--lengths``, each every 0.5 (the cadence of the earlier records) and every 0.05;
* the standard error of the longest window's mean u(y) and v(x) by batch means (batches of one time
  unit), the noise floor of the profile gates.

Measured with it on 2026-12-16 (Ra 1e5, 100 per side, t_end 35, 1 thread, about 9 minutes): standard
deviation 2.51 kappa/L at y = 0.15 (7 % of u_max), autocorrelation 0.65 / 0.11 / 0.01 / -0.18; over the last 5
units u_max 35.44 and a u(y) deviation of 7.35 % from 11 samples, 34.90 and 3.98 % from 101. The full
suite's SPH Boussinesq cases read their probes every 0.05 since. With ``--t-end 60 --average-window 40
--lengths 10,20`` (about 25 minutes sharing the machine): over the last 40 units u(y) 3.82 % and v(x)
4.34 % against a standard error of 0.44 % and 0.27 % (medians over the points): the profiles'
deviations are systematic, not noise.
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
    p.add_argument("--average-window", type=float, default=15.0,
                   help="time units of samples kept before the end (default 15; at most t_end)")
    p.add_argument("--lengths", default="",
                   help="more window lengths to report, ending at t_end (comma separated, e.g. 10,20)")
    p.add_argument("--reference", default=str(HERE / "records/full/fv.boussinesq.ra1e5/128.json"),
                   help="a FiPy result record on the same profile points (default: the full suite's Ra 1e5, 128 grid)")
    args = p.parse_args(argv)
    scene = load_scene("cavity_boussinesq", [f"fluid.Ra={args.Ra:g}", f"resolution={args.resolution}",
                                             f"run.t_end={args.t_end:g}", f"run.diagnostics_every={EVERY:g}",
                                             "run.steady_tolerance=0", f"run.average_window={args.average_window:g}"])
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

    lengths = sorted({5.0, args.average_window, *(float(v) for v in args.lengths.split(",") if v.strip())})
    for length in lengths:
        within = t >= args.t_end - length - 1e-9
        for cadence, keep in (("0.5", within & (tick % COARSE == 0)), ("0.05", within)):
            m = _subset_metrics(scene, outcome, np.nonzero(keep)[0])
            rec = {"metrics": m, "scene": scene}
            du, dv, dt = (deviation(rec, ref, name)[0] for name in ("u_profile", "v_profile", "T_profile"))
            print(f"{f'last {length:g}, every {cadence}':20s} {int(keep.sum()):4d} samples: nu_hot {m['nu_hot']:.4f} "
                  f"u_max {m['u_max']:.3f} v_max {m['v_max']:.3f} y_nu_max {m['y_nu_max']:.4f} "
                  f"u(y) {du:.2%} v(x) {dv:.2%} T(x) {dt:.2%}")
    _standard_errors(outcome.sim.samples, t, args.t_end - lengths[-1], to_kappa, ref)
    return 0


def _standard_errors(samples, t, t_from, to_kappa, ref) -> None:
    """The standard error of the window's mean profile at each point, by batch means over batches of
    one time unit (20 samples; the scatter forgets itself within 0.1, so the batch means are nearly
    independent), over the reference's max |u| or max |v|: the noise floor of the profile gates."""
    keep = t >= t_from - 1e-9
    batch = np.floor((t[keep] - t_from) + 1e-9).astype(int)
    for name in ("u_profile", "v_profile"):
        values = np.stack(samples[name])[keep] * to_kappa
        means = np.stack([values[batch == b].mean(axis=0) for b in np.unique(batch)])
        se = means.std(axis=0, ddof=1) / np.sqrt(means.shape[0])
        scale = float(np.max(np.abs(ref["metrics"][name])))
        i = int(np.argmax(se))
        print(f"{name[0]} profile: standard error of the {means.shape[0]}-batch mean, largest {se[i] / scale:.2%} "
              f"of the reference maximum (at point {i}), median {np.median(se) / scale:.2%}")


if __name__ == "__main__":
    raise SystemExit(main())
