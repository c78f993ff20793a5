"""The ``sphv`` command: run a scene, run the reference, benchmark, verify, advise.

Bad input (a scene key, a --set value, an unknown effect, an argument, an
output folder that cannot be written, a run too large, a damaged checkpoint)
prints one line ``sphv: error: KEY: ...`` naming the key or path and what is
accepted, and exits with status 2. A write that fails mid-run (a full disk)
prints one line and exits 1; the previous checkpoint is kept. A run stopped by
SIGINT or SIGTERM writes a checkpoint and a result with status ``interrupted``
and exits 128 + the signal number (130, 143).
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from sphv_common.errors import SceneError
from sphv_common.interrupt import exit_status

from . import __doc__ as _pkg_doc


class _Parser(argparse.ArgumentParser):
    """argparse with its errors as the one line every other bad input gets (no usage block)."""

    def error(self, message: str):
        print(f"sphv: error: {message.removeprefix('argument ')}", file=sys.stderr)
        sys.exit(2)


def _count(minimum: int):
    """argparse type: an integer >= ``minimum``, with the accepted range in the message."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = None
        if value is None or value < minimum:
            raise argparse.ArgumentTypeError(f"expected an integer >= {minimum}, got {text!r}")
        return value
    return parse


def _counts(minimum: int):
    """argparse type: comma-separated integers >= ``minimum``."""
    one = _count(minimum)

    def parse(text: str) -> str:
        try:
            [one(part) for part in text.split(",")]
        except argparse.ArgumentTypeError:
            raise argparse.ArgumentTypeError(
                f"expected comma-separated integers >= {minimum}, got {text!r}") from None
        return text
    return parse


def _time(text: str) -> float:
    """argparse type: a finite time >= 0."""
    try:
        value = float(text)
    except ValueError:
        value = None
    if value is None or not math.isfinite(value) or value < 0.0:
        raise argparse.ArgumentTypeError(f"expected a finite time >= 0, got {text!r}")
    return value


def _add_run(sub):
    p = sub.add_parser("run", help="run a scene with the SPH solver; writes DIR/result.json")
    p.add_argument("scene", help="scene file (TOML)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene value by dotted path, e.g. --set run.t_end=0.5 (repeatable)")
    p.add_argument("--out", default=None, help="output folder (default runs/NAME-HASH)")
    p.add_argument("--threads", type=_count(1), default=None, help="Numba threads (default: all cores)")
    p.add_argument("--fresh", action="store_true", help="ignore a checkpoint in the output folder")
    p.add_argument("--start-from", default=None, metavar="RUN_FOLDER",
                   help="start from the final state of a finished run of the same scene at another resolution, "
                        "laid onto this run's particles (Boussinesq scenes; verification.warm_start)")
    p.set_defaults(func=_cmd_run)


def _cmd_run(args) -> int:
    from sphv_common.integrity import write_json_checked
    from sphv_common.provenance import scene_hash
    from sphv_common.scene import check_cavity_walls, load_scene

    from sph_core import run
    from sph_core.parameters import check_effects

    from . import metrics

    scene = load_scene(args.scene, args.overrides)
    check_effects(scene)
    check_cavity_walls(scene)
    out = Path(args.out) if args.out else Path("runs") / f"{scene['name']}-{scene_hash(scene)[:10]}"
    started = None
    if args.start_from is not None:
        from . import warm_start
        from sphv_common.atomic import ensure_writable_dir
        if args.out is None:       # not the from-rest run's folder, whose checkpoint would be resumed
            out = out.with_name(out.name + "-warm")
        ensure_writable_dir(out, "--out")
        started = warm_start.prepare(scene, args.start_from, out, fresh=args.fresh)
    outcome = run(scene, out_dir=out, threads=args.threads, progress=sys.stderr.isatty(),
                  resume=not args.fresh or started is not None)
    result = outcome.result
    if started is not None:
        warm_start.finish(result, started)
    result["metrics"] = metrics.compute(scene, outcome.fields, result)
    write_json_checked(out / "result.json", result)
    _print_summary(result, out)
    return exit_status(outcome.signal, result["status"])


def _print_summary(result: dict, out: Path) -> None:
    sc = result["scene"]
    lines = [
        f"scene      {sc['name']}  ({sc['case']}; effects: {', '.join(sc['effects'])})",
        f"particles  {result['particles']} fluid + {result['wall_particles']} wall, resolution {result['resolution']}",
        f"run        t = {result['t_end']:.6g} in {result['steps']} steps, status: {result['status']}",
        f"time       {result['wall_time_s']:.3f} s stepping ({result['particle_steps_per_s']:.3g} particle-steps/s"
        f" on {result['threads']} threads), start-up incl. JIT {result['startup_s']:.2f} s",
    ]
    for key, val in result.get("metrics", {}).items():
        if isinstance(val, list):       # profiles: in result.json
            val = f"({len(val)} values)"
        lines.append(f"  {key:<22} {val:.6g}" if isinstance(val, float) else f"  {key:<22} {val}")
    if result.get("started_from"):
        from .warm_start import describe
        lines.append(f"start      {describe(result['started_from'])}")
    lines.append(f"result     {out / 'result.json'}")
    print("\n".join(lines))


def _add_reference(sub):
    from references import cli as ref_cli

    p = sub.add_parser("reference", help="solve a cavity scene with the FiPy finite-volume reference")
    ref_cli.add_arguments(p)
    p.set_defaults(func=ref_cli.main)


def _add_bench(sub):
    p = sub.add_parser("bench", help="throughput of the SPH core (particle-steps/s, pairs/s, per-effect cost)")
    p.add_argument("--sizes", type=_counts(16), default="10000,40000", help="particle counts (comma separated)")
    p.add_argument("--threads", type=_counts(1), default="1,2", help="thread counts (comma separated)")
    p.add_argument("--steps", type=_count(1), default=60, help="timed steps per repeat")
    p.add_argument("--repeats", type=_count(1), default=3, help="repeats; the median is reported")
    p.add_argument("--json", default=None, help="also write the figures to this JSON file")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a key of the Taylor-Green scene, e.g. numerics.h_over_dx=1.3")
    p.add_argument("--pysph-python", default=None, metavar="PATH",
                   help="a Python interpreter with PySPH installed, for the side-by-side run")
    p.add_argument("--pysph-t-end", type=float, default=0.1, help="end time of the PySPH runs (default 0.1)")
    p.add_argument("--against", default=None, metavar="DIR",
                   help="another checkout (e.g. a git worktree of an older commit): only time this one against it, "
                        "in alternating blocks of --steps steps (at least 9 pairs), and print the throughput ratios")
    p.add_argument("--developed", type=_time, default=0.0, metavar="T",
                   help="only the non-Boussinesq step's cost over the Boussinesq step's, both cavities first "
                        "advanced to buoyant time T (untimed), with their neighbour counts")
    p.add_argument("--cavity-set", dest="cavity_sets", action="append", default=[], metavar="KEY=VALUE",
                   help="with --developed: override a key of both cavity scenes, e.g. fluid.Ra=1e4")
    p.set_defaults(func=_cmd_bench)


def _cmd_bench(args) -> int:
    """Check what bench would otherwise find out part-way (a size too large, an unwritable --json), then run it."""
    from sphv_common.atomic import ensure_writable_dir
    from sphv_common.scene import load_scene

    from sph_core.runner import check_fits

    from . import bench

    for n in args.sizes.split(","):
        try:
            check_fits(load_scene(bench.SCENE, [*args.overrides, f"resolution={round(math.sqrt(int(n)))}"]))
        except SceneError as err:
            if err.key != "resolution":
                raise
            raise SceneError("--sizes", f"{n} particles: {str(err).split(': ', 1)[1]}") from None
    if args.cavity_sets and not args.developed:
        raise SceneError("--cavity-set", "applies only with --developed T (T > 0)")
    if args.developed and args.against is not None:
        raise SceneError("--developed", "not with --against (that times the Taylor-Green scene only)")
    for scene_file in (bench.CAVITY, bench.LEQUERE) if args.developed else ():
        load_scene(scene_file, args.cavity_sets)           # a bad --cavity-set key: its SceneError
    if args.json:
        ensure_writable_dir(Path(args.json).resolve().parent, "--json")
    if args.against is not None:
        from . import bench_against
        bench_against.check_checkout(args.against)
        return bench_against.main(args)
    return bench.main(args)


def _add_verify(sub):
    p = sub.add_parser("verify", help="run a verification suite, write its report, exit 1 if a gate fails")
    p.add_argument("--suite", default="quick", help="quick, full, smoke, or a suite file (TOML)")
    p.add_argument("--out", "--reports", dest="out", default=None,
                   help="report folder (default reports/verify for quick, reports/verify-NAME otherwise)")
    p.add_argument("--jobs", type=_count(1), default=1, help="local worker processes (default 1: in this process)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS", help="run the cases on this Dask scheduler")
    p.add_argument("--threads", type=_count(1), default=1, help="Numba threads per worker (default 1)")
    p.add_argument("--force", action="store_true", help="recompute every run, ignoring the store and records")
    p.add_argument("--store", default=None, help="run-store folder (default $SPHV_CACHE/store or .cache/store)")
    p.add_argument("--strict", action="store_true", help="count pending gates (solver not available) as failed")
    p.add_argument("--no-compute", dest="no_compute", action="store_true",
                   help="report from the store and the committed records only: a run found in neither is "
                        "listed 'not computed' and its gates are pending (with --strict, failed)")
    p.add_argument("--case", action="append", default=[], metavar="PATTERN",
                   help="run only the cases and studies whose ids match this shell-style pattern (repeatable), "
                        "and the cases their gates read")
    p.add_argument("--recompute-stale", dest="recompute_stale", action="store_true",
                   help="recompute runs whose committed record has another code digest, instead of reporting "
                        "them marked stale")
    p.set_defaults(func=_cmd_verify)


def _cmd_verify(args) -> int:
    from sphv_common.atomic import ensure_writable_dir

    if args.out is not None:
        ensure_writable_dir(args.out, "--out")
    return __import__("verification.verify", fromlist=["main"]).main(args)


def _add_converge(sub):
    p = sub.add_parser("converge", help="one h-refinement study of a scene: order, Richardson value, GCI")
    p.add_argument("scene", help="scene name or file")
    p.add_argument("--levels", required=True, help="resolutions (SPH) or grids (FV), comma separated, e.g. 20,40,80")
    p.add_argument("--metric", action="append", default=[], help="metric to study (repeatable; default: all scalars)")
    p.add_argument("--solver", default="sph", help="sph or fv (default sph)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--force", action="store_true", help="recompute, ignoring the run store")
    p.add_argument("--store", default=None, help="run-store folder")
    p.set_defaults(func=lambda a: __import__("verification.converge", fromlist=["main"]).main(a))


def _add_explain(sub):
    p = sub.add_parser("explain", help="print the evaluation stages and the terms compiled into each pass of a scene")
    p.add_argument("scene", help="scene name or file")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    p.set_defaults(func=_cmd_explain)


def _cmd_explain(args) -> int:
    from sphv_common.scene import load_scene

    from sph_core.parameters import check_effects
    from sph_core.simulation import Simulation

    scene = load_scene(args.scene, args.overrides)
    check_effects(scene)
    print(Simulation(scene).explain())
    return 0


def _add_advise(sub):
    p = sub.add_parser("advise", help="which effects and property law a buoyant scene needs, from the regime map "
                                      "and the CoolProp checks")
    p.add_argument("scene", help="scene name or file")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene value by dotted path, e.g. --set fluid.epsilon=0.3 (repeatable)")
    p.add_argument("--tolerance", type=_fraction, default=0.01,
                   help="the departure the advice tolerates: 0.01 (default), 0.02 or 0.05 (the measured levels)")
    p.add_argument("--thresholds", default=None, metavar="FILE",
                   help="a regime thresholds file (default: the committed one nearest the scene's Ra)")
    p.add_argument("--json", action="store_true", help="print the advice as JSON")
    p.set_defaults(func=lambda a: __import__("verification.advise", fromlist=["main"]).main(a))


def _fraction(text: str) -> float:
    """argparse type: a number in (0, 1)."""
    import math
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and 0.0 < value < 1.0):
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1), got {text!r}")
    return value


def _add_scenes(sub):
    p = sub.add_parser("scenes", help="list the shipped scenes with their descriptions and effects")
    p.set_defaults(func=lambda a: __import__("verification.scene_list", fromlist=["main"]).main(a))


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="sphv", description=(_pkg_doc or "").strip())
    sub = parser.add_subparsers(dest="command", required=True)
    _add_run(sub)
    _add_reference(sub)
    _add_bench(sub)
    _add_verify(sub)
    _add_converge(sub)
    _add_scenes(sub)
    _add_explain(sub)
    _add_advise(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except SceneError as err:
        print(f"sphv: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:    # a write failed mid-run (full disk, quota): atomic writes kept the last good files
        where = f"{err.filename}: " if err.filename else ""
        print(f"sphv: error: {where}{err.strerror or err} (files written before are intact)", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("sphv: interrupted (the last checkpoint is kept)", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
