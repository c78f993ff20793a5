"""The mean tension of a non-Boussinesq run's final state, binned by each particle's rest spacing.

``python -m verification.tension RUN_DIR [RUN_DIR ...]``

RUN_DIR is the output folder of ``sphv run`` on a non-Boussinesq scene (its ``result.json`` gives
epsilon, its ``checkpoint.npz`` the final state). For every fluid particle this takes the density
error e = rho / rho* - 1 against its rest density and its rest spacing s = (T* / P)^(1/2) dx (the
square root of its rest volume over the lattice's), and prints the mean of e over all particles and
over bins of s, with the mean of e rho* / rho0, which is the dynamic pressure (p - p_b) / (rho0 c0^2).
A run whose particles fill their rest volumes reads e = 0 in the mean (the thermodynamic pressure sets
the rest volumes to fill the cavity); a mean e below 0 is a tension, and whether it is a uniform
pressure level or a local error shows in the bins: a uniform pressure gives e rho* / rho0 the same in
every bin, while e itself grows with s (hot particles, light, read a larger e for the same pressure).

It also prints the pressure level that the smoothing length's floor alone would give. A particle colder
than the reference state keeps h = h_over_dx dx while its rest spacing s shrinks, so its kernel sum
reads low by the bias b(h / s) of a lattice of spacing s (:mod:`verification.kernel_sums`; isotropic,
or across one direction only, the two bounds of a cooling layer). To first order the summation reads
e_a = (J_a - 1) + b_a, J_a the particle's true compression. If the particles fill the cavity,
sum_a V*_a (J_a - 1) = 0, and the pressure is one level pi rho0 c0^2, e_a = pi rho0 / rho*_a, then
pi = sum_a V*_a b_a / sum_a V*_a rho0 / rho*_a.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

BINS = (0.0, 0.8, 0.9, 1.0, 1.1, 1.3, np.inf)
"""Edges of the rest-spacing bins, in dx."""


def binned(fields: dict[str, np.ndarray], epsilon: float, rho0: float = 1.0) -> dict:
    """{"P", "mean_e", "mean_pressure", "bins": [(lo, hi, n, mean e, mean e rho*/rho0), ...]} of one state
    (the masses give P = sum m T* / sum m; rest densities over ``rho0``)."""
    m, T = fields["m"], 1.0 + 2.0 * epsilon * fields["T"]
    rest = fields["rho_rest"] / rho0
    P = float(np.sum(m * T) / np.sum(m))
    e = fields["rho"] / fields["rho_rest"] - 1.0
    s = np.sqrt(T / P)
    rows = []
    for lo, hi in zip(BINS, BINS[1:]):
        k = (s >= lo) & (s < hi)
        if k.any():
            rows.append((lo, hi, int(k.sum()), float(e[k].mean()), float((e * rest)[k].mean())))
    return {"P": P, "mean_e": float(e.mean()), "mean_pressure": float((e * rest).mean()), "bins": rows}


def floor_level(fields: dict[str, np.ndarray], dx: float, h_over_dx: float, rho0: float = 1.0) -> tuple[float, float]:
    """(isotropic, one-direction) pressure level over rho0 c0^2 that the floor on h gives (module docstring)."""
    from sph_core.kernel import lattice_volume
    from verification.kernel_sums import lattice_sum
    m, rest, h = fields["m"], fields["rho_rest"] / rho0, fields["h"]
    v_rest = m / rest
    ratio = (h / dx) * np.sqrt(rest)          # h over the rest spacing (V*_a / V*_ref)^(1/2) dx
    grid = np.linspace(h_over_dx, max(h_over_dx, float(ratio.max())) + 0.05, 40)
    v_lat = lattice_volume(1.0, h_over_dx)
    levels = []
    for across_only in (False, True):
        table = [v_lat * ((h_over_dx / r) if across_only else (h_over_dx / r) ** 2)
                 * lattice_sum(1.0 if across_only else h_over_dx / r, h_over_dx / r, h_over_dx) - 1.0 for r in grid]
        b = np.interp(ratio, grid, table)
        levels.append(float(np.sum(v_rest * b) / np.sum(v_rest / rest)))
    return levels[0], levels[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m verification.tension", description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", type=Path, help="sphv run output folders")
    args = ap.parse_args(argv)
    from sph_core.output import read_checkpoint
    for run in args.runs:
        try:
            result = json.loads((run / "result.json").read_text())
            state = read_checkpoint(run)
        except (OSError, ValueError) as err:          # DamagedFile is a ValueError
            print(f"python -m verification.tension: {run}: {err}", file=sys.stderr)
            return 2
        if state is None or "rho_rest" not in state[0]:
            print(f"python -m verification.tension: {run}: no checkpoint.npz of a non-Boussinesq run "
                  "(a run of the effect buoyancy_nonboussinesq that kept its final state)", file=sys.stderr)
            return 2
        fields, meta = state
        scene = result["scene"]
        rho0 = scene["fluid"]["rho0"]
        out = binned(fields, scene["fluid"]["epsilon"], rho0)
        iso, across = floor_level(fields, scene["domain"]["size"][0] / scene["resolution"],
                                  scene["numerics"]["h_over_dx"], rho0)
        print(f"{run} (t = {meta['t']:.2f}, P = {out['P']:.5f}): mean e {100 * out['mean_e']:+.3f} %, "
              f"mean e rho*/rho0 {100 * out['mean_pressure']:+.3f} %; the floor on h alone: "
              f"{100 * iso:+.3f} % (isotropic), {100 * across:+.3f} % (across one direction)")
        for lo, hi, n, e, p in out["bins"]:
            print(f"  rest spacing {lo:.1f}-{hi:.1f} dx: {n:6d} particles, e {100 * e:+.3f} %, "
                  f"e rho*/rho0 {100 * p:+.3f} %")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
