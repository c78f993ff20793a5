"""How exact the SPH viscous and conductive operators are on a run's own particles.

``python -m verification.operator_check SCENE [--set KEY=VALUE ...] [--run DIR] [--band 0.1] [--json FILE]``

The renormalised Laplacians of :mod:`sph_core.laplacian` are exact on the start lattice for every field
up to second order. A flow moves the particles off it, and the operators are then exact only for the
field their factor is built on (|r|^2). This command takes the particle positions and volumes of a
run's checkpoint (``--run DIR``; without it, the scene's start lattice), evaluates the scene once (for
the volumes and the Laplacian factors), applies each operator that the scene's effects compile, with its
own pair function (:func:`sph_core.effects.viscosity.viscous_pair`,
:func:`sph_core.effects.conduction.conduction_pair`) and the same factor, to the fields
x, y, x^2, y^2 and x y (coordinates over L, about the domain's centre), and prints, per region, the mean
and rms over particles of L^2 (L_h[f] - Laplacian f): the mean is the operator's systematic error (a
viscosity or conductivity that is too large or too small for that component, or a spurious first
derivative), the rms its particle-scale noise.

Regions: ``core`` (the middle 60 % along each axis) and, along each wall side, the band of particles
between 2 h (beyond the reach of the wall's dummies, so only fluid pairs count) and 2 h + ``--band`` L
from it, over the middle 60 % of the wall: the boundary layers of a cavity. Only fluid-fluid pairs
enter, so a region's figures are the operator's own, without the wall condition.

Uniform smoothing length and constant properties only (the Boussinesq scenes): a scene with a rest
density that follows temperature, a per-particle h or ``variable_properties`` is refused (exit 2).

Measured with it on 2026-12-21 (``cavity_boussinesq --set fluid.Ra=1e5 --set resolution=50`` after
``sphv run`` to t = 30, 1 thread): see the README (section on the cavity's convergence).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from numba import njit

from sph_core.effects.conduction import conduction_pair
from sph_core.effects.viscosity import viscous_pair
from sph_core.kernel import SUPPORT, dw_over_r
from sph_core.laplacian import tensor_weight
from sphv_common.errors import SceneError
from sphv_common.schema import SIDES

FIELDS = {          # name: (f(x, y), its Laplacian), x and y over L about the centre
    "x": (lambda x, y: x, 0.0),
    "y": (lambda x, y: y, 0.0),
    "x^2": (lambda x, y: x * x, 2.0),
    "y^2": (lambda x, y: y * y, 2.0),
    "xy": (lambda x, y: x * y, 0.0),
}


@njit(cache=True)
def _scalar_weights(a, b, lam):
    """The pair factor (lambda_a + lambda_b) / 2 of the scalar renormalisation."""
    out = np.empty(a.size)
    for i in range(a.size):
        out[i] = 0.5 * (lam[a[i]] + lam[b[i]])
    return out


@njit(cache=True)
def _tensor_weights(a, b, rx, ry, r2, lam):
    """The pair factor (phi_a + phi_b) / 2 of ``numerics.laplacian = "tensor"`` (sph_core.laplacian)."""
    out = np.empty(a.size)
    for i in range(a.size):
        p, q = a[i], b[i]
        out[i] = tensor_weight(0.5 * (lam[p, 0] + lam[q, 0]), 0.5 * (lam[p, 1] + lam[q, 1]),
                               0.5 * (lam[p, 2] + lam[q, 2]), rx[i], ry[i], r2[i])
    return out


def _weights(a, b, rx, ry, r2, lam):
    if lam is None:
        return np.ones(a.size)
    return _tensor_weights(a, b, rx, ry, r2, lam) if lam.ndim == 2 else _scalar_weights(a, b, lam)


@njit(cache=True)
def _viscous(a, b, r2, h, vol, lam, eta, fld, out):
    """out_a += sum_b lam_ab (V_a^2 + V_b^2) eta (f_a - f_b) (dW/dr)/r, the viscosity effect's pair sum
    (``lam``: the pair factors of :func:`_weights`)."""
    for i in range(a.size):
        p, q = a[i], b[i]
        s = lam[i] * viscous_pair(vol[p] * vol[p], vol[q] * vol[q], eta, dw_over_r(r2[i], h))
        d = s * (fld[p] - fld[q])
        out[p] += d
        out[q] -= d


@njit(cache=True)
def _conductive(a, b, r2, h, vol, lam, k, fld, out):
    """out_a += sum_b lam_ab conduction_pair(...), the conduction effect's pair sum (m_a c_p dT_a/dt)."""
    for i in range(a.size):
        p, q = a[i], b[i]
        d = lam[i] * conduction_pair(vol[p], vol[q], k, k, fld[p], fld[q], r2[i],
                                                      dw_over_r(r2[i], h), h)
        out[p] += d
        out[q] -= d


def _regions(sim, band: float) -> dict[str, np.ndarray]:
    f, dom = sim.fluid, sim.scene["domain"]
    lx, ly = sim.layout.size
    reach = SUPPORT * sim.params.h
    mid_x = np.abs(f.x / lx - 0.5) < 0.3
    mid_y = np.abs(f.y / ly - 0.5) < 0.3
    out = {"core": mid_x & mid_y}
    dist = {"left": f.x, "right": lx - f.x, "bottom": f.y, "top": ly - f.y}
    length = {"left": lx, "right": lx, "bottom": ly, "top": ly}
    for side in SIDES:
        if dom[side]["kind"] == "wall":
            along = mid_y if side in ("left", "right") else mid_x
            out[side] = along & (dist[side] >= reach) & (dist[side] < reach + band * length[side])
    return out


def check(scene: dict, run_dir: str | Path | None = None, band: float = 0.1) -> dict:
    """{"t": time, "operators": {operator: {region: {"n": count, field: {"mean", "rms"}}}}} (module docstring)."""
    from scipy.spatial import cKDTree

    from sph_core.output import read_checkpoint
    from sph_core.simulation import Simulation

    sim = Simulation(scene)
    cfg = sim.cfg
    if cfg.variable_density or cfg.per_particle_h or cfg.variable_properties:
        raise SceneError("effects", "operator_check takes a uniform smoothing length and constant properties "
                                    "(no buoyancy_nonboussinesq, variable_properties or per-particle h)")
    t = 0.0
    if run_dir is not None:
        got = read_checkpoint(Path(run_dir))
        if got is None:
            raise SceneError("--run", f"no checkpoint in {run_dir}")
        fields, meta = got[:2]
        if len(fields["x"]) != sim.fluid.x.size:
            raise SceneError("--run", f"{run_dir} holds {len(fields['x'])} particles, the scene "
                                      f"{sim.fluid.x.size}: give the run's own --set resolution")
        sim.restore(fields, meta["t"], meta["steps"])
        t = float(meta["t"])
    sim.evaluate()
    f, P = sim.fluid, sim.params
    lx, ly = sim.layout.size
    L = max(lx, ly)
    pairs = cKDTree(np.c_[f.x, f.y]).query_pairs(SUPPORT * P.h, output_type="ndarray")
    a, b = pairs[:, 0].astype(np.int64), pairs[:, 1].astype(np.int64)
    rx, ry = f.x[a] - f.x[b], f.y[a] - f.y[b]
    r2 = rx * rx + ry * ry
    xs, ys = (f.x - 0.5 * lx) / L, (f.y - 0.5 * ly) / L
    ops = {}
    if cfg.viscous:
        lam_v = _weights(a, b, rx, ry, r2, f.lam_v)
        ops["viscosity"] = (lambda fld, out: _viscous(a, b, r2, P.h, f.vol, lam_v, P.eta, fld, out), P.nu)
    if cfg.thermal:
        lam_c = _weights(a, b, rx, ry, r2, f.lam_c)
        ops["conduction"] = (lambda fld, out: _conductive(a, b, r2, P.h, f.vol, lam_c, P.k, fld, out), P.kappa)
    regions = _regions(sim, band)
    result = {}
    for name, (apply, diffusivity) in ops.items():
        per = {r: {"n": int(m.sum())} for r, m in regions.items()}
        for fname, (fn, lap) in FIELDS.items():
            out = np.zeros(f.x.size)
            apply(np.ascontiguousarray(fn(xs, ys)), out)
            err = out / f.m / diffusivity * L * L - lap
            for r, m in regions.items():
                e = err[m]
                per[r][fname] = ({"mean": float(e.mean()), "rms": float(np.sqrt(np.mean(e * e)))} if e.size
                                 else {"mean": None, "rms": None})
        result[name] = per
    return {"t": t, "operators": result}


def _table(res: dict) -> str:
    lines = [f"t = {res['t']:.4g}; L^2 (L_h[f] - Laplacian f) over particles, mean / rms"]
    for name, per in res["operators"].items():
        lines.append(f"\n{name}")
        lines.append(f"{'region':8s} {'n':>6s} " + " ".join(f"{k:>17s}" for k in FIELDS))
        for r, row in per.items():
            cells = [("-" if row[k]["mean"] is None else f"{row[k]['mean']:+.4f} / {row[k]['rms']:.4f}")
                     for k in FIELDS]
            lines.append(f"{r:8s} {row['n']:6d} " + " ".join(f"{c:>17s}" for c in cells))
    return "\n".join(lines)


def main(argv=None) -> int:
    from sphv_common.scene import load_scene

    p = argparse.ArgumentParser(prog="python -m verification.operator_check", description=__doc__.split("\n")[0])
    p.add_argument("scene", help="scene name or file")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--run", default=None, metavar="DIR", help="a run folder with a checkpoint (default: the start lattice)")
    p.add_argument("--band", type=float, default=0.1, help="width of the wall bands over L (default 0.1)")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the figures as JSON")
    args = p.parse_args(argv)
    try:
        if not 0.0 < args.band < 0.5:
            raise SceneError("--band", f"expected a number in (0, 0.5), got {args.band}")
        res = check(load_scene(args.scene, args.overrides), args.run, args.band)
    except SceneError as err:
        print(f"operator_check: error: {err}")
        return 2
    print(_table(res))
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
