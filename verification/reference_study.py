"""Grid-convergence study of the FV reference: ``python -m verification.reference_study --suite quick|full``.

The cases, grids, references and tolerances are the FiPy cases (``solver =
"fv"``) of the suite files ``verification/suites/quick.toml`` and
``full.toml`` -- nothing about a case is written here. This command runs just
those cases through the harness (run store, records) and prints, per case,
each grid's values and sweeps and then each gate with its order, Richardson
value and GCI (``verification.studies``, Celik et al. 2008). ``sphv verify``
runs the same cases with the rest of the suite and writes the report.
"""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace

from .executor import LocalExecutor
from .gates import case_study
from .store import RunStore
from .suite_file import load_suite
from .verify import run_suite


def fv_suite(name: str, only: str | None = None):
    """The suite's FiPy cases (optionally those whose id contains ``only``)."""
    suite = load_suite(name)
    cases = [c for c in suite.cases if c.solver == "fv" and (only is None or only in c.id)]
    return replace(suite, cases=cases)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m verification.reference_study", description=__doc__.splitlines()[0])
    ap.add_argument("--suite", default="quick", help="quick, full or a suite file")
    ap.add_argument("--no-cache", action="store_true", help="recompute every grid")
    ap.add_argument("--only", default=None, help="run only cases whose id contains this text")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    suite = fv_suite(args.suite, args.only)
    runs, gates = run_suite(suite, LocalExecutor(1), RunStore(), force=args.no_cache)
    failed = 0
    for case in suite.cases:
        print(f"\n{case.id}  ({case.scene.name} {' '.join(case.overrides)})")
        print(f"  {'grid':>5} {'Nu_hot':>10} {'Nu_cold':>10} {'u_max':>10} {'v_max':>10} {'p_th/p0':>10} "
              f"{'sweeps':>7} {'wall_s':>8}")
        for r in (r for r in runs if r.case_id == case.id):
            if r.record is None:
                print(f"  {r.level:5d} {r.note}")
                continue
            m = r.record["metrics"]
            print(f"  {r.level:5d} {m['nu_hot']:10.5f} {m['nu_cold']:10.5f} {m['u_max']:10.4f} {m['v_max']:10.4f} "
                  f"{m['p_th_ratio']:10.6f} {r.record['sweeps']:7d} {r.record['wall_time_s']:8.1f}  "
                  f"{r.record['status']} ({r.source})")
        for metric in case.metrics:
            st = case_study(runs, case.id, metric)
            if st:
                print(f"  {metric:>12}: p {st['p']:7.3f}  Richardson {st['richardson']:12.6f}  "
                      f"GCI_fine {100 * st['gci_fine']:7.4f}%  {st['note']}")
        for g in (g for g in gates if g["case"] == case.id):
            failed += g["status"] == "fail"
            err = "" if g["error"] is None else f" error {100 * g['error']:+.3f}%"
            print(f"  gate {g['name']}: {g['status']} value {g['value']}{err}, needs {g['tolerance']} "
                  f"({g['reference_source']}) {g['note']}")
    print(f"\nstudy wall time {time.perf_counter() - t0:.1f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
