"""Grid-convergence study of the FV reference: ``python -m verification.reference_study --suite quick|full``.

For each reference case it solves the scene on three grids (cached, see
``references.cache``), prints grid, Nu_hot, Nu_cold, u_max, v_max, p_th/p0,
sweeps and wall time, then for each quantity the observed order p, the
Richardson value and GCI_fine (``verification.convergence``, Celik et al.
2008) and the error of the Richardson value against the published one with
the goal tolerance of the must-show list:

* Boussinesq Nu within 0.5 % of the converged values (Ra 1e3..1e5; at 1e3 the
  de Vahl Davis value, no later one being tabulated), 1 % at 1e6;
  u_max, v_max within 1 % of de Vahl Davis at 1e3..1e5;
* low Mach, eps = 0.6, Sutherland, Ra = 1e6: Nu within 1 % of 8.6866 and
  p_th/p0 within 0.2 % of 0.924487 (Le Quéré et al. 2005);
* low Mach with eps = 0.005 against Boussinesq at Ra = 1e4: Nu within 0.2 %
  (grid by grid and extrapolated);
* hot- and cold-wall Nu within 0.5 % on every converged grid.

Suites: ``quick`` -- grids 24/40/64, Ra <= 1e4, both modes (must compute cold
in <= 5 min on 2 cores); ``full`` -- adds Ra 1e5, 1e6 and the Le Quéré case
on finer grids (long; run once, then cached).
"""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass, field

from references import published
from references.result import solve
from references.scene import load
from sphv_common.scene import SCENE_DIR as SCENES

from .convergence import gci_from_grids


QUANTITIES = ("nu_hot", "u_max", "v_max", "p_th_ratio")


@dataclass
class Case:
    label: str
    scene: str
    overrides: list
    grids: tuple
    targets: dict = field(default_factory=dict)   # quantity -> (reference value, relative tolerance, source)


def _dvd(Ra, q):
    return published.value(published.de_vahl_davis(), Ra, q)


def _conv(Ra, q):
    return published.value(published.converged_boussinesq(), Ra, q)


def boussinesq_case(Ra: float, grids) -> Case:
    nu_ref = _conv(Ra, "nu_avg")
    targets = {"nu_hot": (nu_ref, 0.005 if Ra < 1e6 else 0.01, "converged")} if nu_ref else \
        {"nu_hot": (_dvd(Ra, "nu_avg"), 0.005, "de Vahl Davis")}
    if Ra < 1e6:
        targets["u_max"] = (_dvd(Ra, "u_max"), 0.01, "de Vahl Davis")
        targets["v_max"] = (_dvd(Ra, "v_max"), 0.01, "de Vahl Davis")
    else:
        targets["u_max"] = (_conv(Ra, "u_max"), 0.01, "converged")
        targets["v_max"] = (_conv(Ra, "v_max"), 0.01, "converged")
    return Case(f"Boussinesq Ra={Ra:g}", "cavity_boussinesq.toml", [f"fluid.Ra={Ra:g}"], tuple(grids), targets)


def lowmach_case(Ra: float, eps: float, props: str, grids, targets=None) -> Case:
    return Case(f"low-Mach Ra={Ra:g} eps={eps:g} {props}", "cavity_nonboussinesq.toml",
                [f"fluid.Ra={Ra:g}", f"fluid.epsilon={eps:g}", f'fluid.properties="{props}"'],
                tuple(grids), targets or {})


def lequere_case(grids, stretch: float = 0.0) -> Case:
    lq = published.le_quere()
    label = "Le Quéré 2005 Ra=1e6 eps=0.6 Sutherland" + (f" stretched s={stretch:g}" if stretch else "")
    return Case(label, "cavity_lequere.toml", [f"reference.stretch={stretch:g}"], tuple(grids),
                {"nu_hot": (published.value(lq, 1e6, "nu_avg"), 0.01, "Le Quéré 2005"),
                 "p_th_ratio": (published.value(lq, 1e6, "p_th_ratio"), 0.002, "Le Quéré 2005")})


def suite(name: str) -> list[Case]:
    quick = [boussinesq_case(1e3, (24, 40, 64)), boussinesq_case(1e4, (24, 40, 64)),
             lowmach_case(1e4, 0.005, "constant", (24, 40, 64))]
    if name == "quick":
        return quick
    if name == "full":
        return quick + [lequere_case((64, 96, 144)), boussinesq_case(1e5, (48, 80, 128)),
                        boussinesq_case(1e6, (64, 96, 144)), lequere_case((64, 96, 144), stretch=1.5)]
    raise SystemExit(f"unknown suite {name!r}; accepted: quick, full")


def run_case(case: Case, use_cache=True, log=print) -> list[dict]:
    out = []
    for n in case.grids:
        scene = load(SCENES / case.scene, case.overrides + [f"reference.grid={n}"])
        res = solve(scene, use_cache=use_cache)
        out.append(res)
        m = res["metrics"]
        log(f"  {n:5d} {m['nu_hot']:10.5f} {m['nu_cold']:10.5f} {m['u_max']:10.4f} {m['v_max']:10.4f} "
            f"{m['p_th_ratio']:10.6f} {res['sweeps']:7d} {res['wall_time_s']:8.1f}"
            f"{' cached' if res.get('cached') else ''}  {res['status']}")
    return out


def analyse(case: Case, results: list[dict], log=print) -> dict:
    """Order, Richardson value, GCI and error vs the reference for each quantity; returns the checks."""
    checks = {}
    ok = all(r["status"] == "ok" for r in results)
    hs = [1.0 / r["resolution"] for r in results]
    for r in results:
        bal = r["metrics"]["nu_balance"]
        checks.setdefault("nu_balance", []).append(bal)
    log("  hot/cold Nu balance per grid: " + ", ".join(f"{100 * b:.4f}%" for b in checks["nu_balance"])
        + ("  (goal 0.5%: " + ("holds" if max(checks["nu_balance"]) < 0.005 and ok else "FAILS") + ")"))
    log(f"  {'quantity':>10} {'p':>7} {'Richardson':>12} {'GCI_fine':>9} {'reference':>10} {'error':>9} {'goal':>6}")
    for q in QUANTITIES:
        vals = [r["metrics"][q] for r in results]
        if q == "p_th_ratio" and all(abs(v - 1.0) < 1e-15 for v in vals):
            continue
        g = gci_from_grids(vals, hs)
        ref = case.targets.get(q)
        line = f"  {q:>10} {g.p:7.3f} {g.phi_ext:12.6f} {100 * g.gci_fine:8.4f}%"
        if ref and ref[0] is not None:
            err = (g.phi_ext - ref[0]) / ref[0]
            holds = ok and abs(err) <= ref[1]
            checks[q] = {"richardson": g.phi_ext, "p": g.p, "gci": g.gci_fine, "reference": ref[0],
                         "error": err, "tolerance": ref[1], "holds": holds}
            line += f" {ref[0]:10.5g} {100 * err:+8.3f}% {100 * ref[1]:5.2g}%  {'holds' if holds else 'FAILS'} ({ref[2]})"
        else:
            checks[q] = {"richardson": g.phi_ext, "p": g.p, "gci": g.gci_fine}
        if g.note:
            line += f"  [{g.note}]"
        log(line)
    if not ok:
        log("  NOTE: at least one grid did not converge; its numbers are not converged values")
    return checks


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m verification.reference_study", description=__doc__.splitlines()[0])
    ap.add_argument("--suite", default="quick", choices=("quick", "full"))
    ap.add_argument("--no-cache", action="store_true", help="recompute every grid")
    ap.add_argument("--only", default=None, help="run only cases whose label contains this text")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    all_results = {}
    for case in suite(args.suite):
        if args.only and args.only not in case.label:
            continue
        print(f"\n{case.label}  ({case.scene} {' '.join(case.overrides)})")
        print(f"  {'grid':>5} {'Nu_hot':>10} {'Nu_cold':>10} {'u_max':>10} {'v_max':>10} {'p_th/p0':>10} "
              f"{'sweeps':>7} {'wall_s':>8}")
        res = run_case(case, use_cache=not args.no_cache)
        all_results[case.label] = (case, res, analyse(case, res))
    bous = next((v for k, v in all_results.items() if k == "Boussinesq Ra=10000"), None)
    lm = next((v for k, v in all_results.items() if k.startswith("low-Mach Ra=10000 eps=0.005")), None)
    if bous and lm:
        print("\nlow Mach eps = 0.005 vs Boussinesq, Ra = 1e4 (goal: Nu within 0.2%)")
        for rb, rl in zip(bous[1], lm[1]):
            d = (rl["metrics"]["nu_hot"] - rb["metrics"]["nu_hot"]) / rb["metrics"]["nu_hot"]
            print(f"  grid {rb['resolution']:4d}: Nu {rb['metrics']['nu_hot']:.5f} vs {rl['metrics']['nu_hot']:.5f}"
                  f"  difference {100 * d:+.4f}%  {'holds' if abs(d) <= 0.002 else 'FAILS'}")
        d = (lm[2]["nu_hot"]["richardson"] - bous[2]["nu_hot"]["richardson"]) / bous[2]["nu_hot"]["richardson"]
        print(f"  Richardson: {bous[2]['nu_hot']['richardson']:.5f} vs {lm[2]['nu_hot']['richardson']:.5f}"
              f"  difference {100 * d:+.4f}%  {'holds' if abs(d) <= 0.002 else 'FAILS'}")
    print(f"\nstudy wall time {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
