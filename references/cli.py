"""``sphv reference SCENE.toml [--set KEY=VALUE ...] [--grid N] [--out DIR]`` (also ``python -m references``)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sphv_common.atomic import write_json_atomic
from sphv_common.errors import SceneError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scene", help="scene file (TOML), e.g. verification/scenes/cavity_boussinesq.toml")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a scene key, e.g. fluid.Ra=1e5 (repeatable)")
    parser.add_argument("--grid", type=int, default=None, help="cells per side (same as --set reference.grid=N)")
    parser.add_argument("--out", default=None, help="output folder for result.json (default runs/reference/NAME-gN)")
    parser.add_argument("--no-cache", action="store_true", help="solve even if a cached result exists")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")


def main(args: argparse.Namespace) -> int:
    from .result import solve
    from .scene import load

    overrides = list(args.overrides)
    if args.grid is not None:
        overrides.append(f"reference.grid={args.grid}")
    try:
        scene = load(args.scene, overrides)
        progress = None
        if not args.quiet:
            def progress(n, r):
                if n % 100 == 0:
                    print(f"  sweep {n:5d}  residuals u {r.u:.2e} v {r.v:.2e} mass {r.mass:.2e} "
                          f"energy {r.energy:.2e}", file=sys.stderr, flush=True)
        result = solve(scene, use_cache=not args.no_cache, progress=progress)
    except SceneError as err:
        print(f"sphv reference: {err}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else Path("runs") / "reference" / f"{scene['name']}-g{result['resolution']}"
    write_json_atomic(out / "result.json", result)
    m = result["metrics"]
    print(f"{scene['name']} grid {result['resolution']}: status {result['status']}, "
          f"Nu_hot {m['nu_hot']:.5f} Nu_cold {m['nu_cold']:.5f} u_max {m['u_max']:.4f} v_max {m['v_max']:.4f} "
          f"p_th/p0 {m['p_th_ratio']:.6f}, {result['sweeps']} sweeps, {result['wall_time_s']:.1f} s"
          f"{' (cached)' if result.get('cached') else ''} -> {out / 'result.json'}")
    return 0 if result["status"] == "ok" else 1


def run(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m references", description="FiPy finite-volume reference solution")
    add_arguments(parser)
    return main(parser.parse_args(argv))
