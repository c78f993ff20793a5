"""Running a suite: one run per (case, level), each taken from the store, a record, or computed.

For each case and level the scene is loaded with the case's overrides and
``<level key>=<level>``, hashed, and looked up:

1. the run store (``verification.store.RunStore``) under
   ``run_key(solver, scene_hash, level, digest)`` -- unless ``force``;
2. the suite's committed records, if it has a ``records`` folder: a fresh
   record is used as it is; a stale one (code digest changed) is used and
   marked stale when the suite says ``stale = "report"`` (the full suite:
   hours of runs), recomputed when it says ``"recompute"`` -- unless ``force``;
3. otherwise it is computed by the executor, and the result is put in the
   store (and, for a suite with records, the records folder) as soon as it
   comes back (a run that ended "ok" or was stopped by a monitor; not one interrupted or at
   max_steps), so a suite killed part-way recomputes only what had not finished. SIGINT or SIGTERM
   stops the case it reaches (its result says "interrupted") and then the suite
   (:class:`SuiteInterrupted`; ``sphv verify`` exits 128 + the signal's number).

A case with ``start_from`` (a warm start) has runs that begin from the final
state of a *start run*, the case's scene at the start level with the start's
overrides: its key includes the start run's key, and the start run's final
state is kept in the store beside its record (``RunStore.put_state``). The
start runs a computation needs are computed first, those whose state the
store lacks (a record alone does not serve), and the warm runs after them,
their source state given in the task. A start run is not a case: it has no
gates and no committed record, and the warm run's ``started_from`` carries its
cost (``chain_wall_time_s``).

A case with ``as_long_again`` has runs whose lengths come from another case's steady-stop runs
(:func:`plan`); :func:`verification.verify.run_suite` computes those first when the store and the
records lack them, then plans and computes the derived runs.

A case whose solver refuses its scene (``Solver.refuses``) is not run: its
runs are ``pending`` with the solver's reason. Runs of different cases with
the same key (the same resolved scene, level and digest: a regime study's
Boussinesq solution is also the FiPy case at that grid) are computed once.
"""
from __future__ import annotations

import copy
import math
import signal
import time
from dataclasses import dataclass, field

from sphv_common.errors import SceneError
from sphv_common.provenance import code_version
from sphv_common.scene import check_cavity_walls, load_scene

from .solvers import FINAL_STATE, get
from .store import Records, RunStore, run_key


class SuiteInterrupted(Exception):
    """A case came back "interrupted" (SIGINT or SIGTERM reached the solver loop): the suite stops there.
    ``signum`` is the signal's number; the finished cases are already in the store."""

    def __init__(self, signum: int, case: str):
        super().__init__(f"{case}: interrupted by {signal.Signals(signum).name}")
        self.signum, self.case = signum, case


def _interrupted(status) -> int | None:
    """The signal number of an "interrupted: SIGNAME at ..." status, else None."""
    text = str(status or "")
    if not text.startswith("interrupted: "):
        return None
    name = text.split()[1]
    return int(getattr(signal, name, signal.SIGTERM))


@dataclass
class Run:
    case_id: str
    solver: str
    level: int
    scene_hash: str
    key: str
    digest: str
    scene: dict = field(repr=False, default=None)
    record: dict | None = None
    source: str = ""          # store | record | computed | pending | error
    stale: bool = False
    note: str = ""
    start: "Run | None" = field(repr=False, default=None)   # the start run of a warm start
    is_start: bool = False    # this is a start run (no case of its own: no gates, no committed record)

    @property
    def ok(self) -> bool:
        return self.record is not None and self.record.get("status") == "ok"

    @property
    def complete(self) -> bool:
        """Ended "ok" or stopped by a monitor: a result the same code gives again, so it is stored
        (a stability study expects some to stop), unlike an interrupted run or one at max_steps."""
        return self.ok or (self.record is not None and str(self.record.get("status", "")).startswith("monitor:"))

    def provenance(self) -> dict:
        rec = self.record or {}
        return {"case": self.case_id, "solver": self.solver, "level": self.level, "scene_hash": self.scene_hash,
                "code_version": rec.get("code_version"), "digest": rec.get("harness", {}).get("digest", self.digest),
                "source": self.source, "stale": self.stale, "status": rec.get("status", self.source),
                "wall_time_s": rec.get("wall_time_s"), "note": self.note,
                "started_from": ({"level": self.start.level, "key": self.start.key,
                                  "chain_wall_time_s": (rec.get("started_from") or {}).get("chain_wall_time_s")}
                                 if self.start is not None else None)}


def _records_for(suite, records, run) -> bool:
    """Whether this run's result belongs in the suite's committed records."""
    return records is not None and (suite.record_solvers is None or run.solver in suite.record_solvers)


def plan(suite, store: RunStore | None = None) -> list[Run]:
    """Every run of the suite, its scene resolved and hashed (SceneError on a bad scene or override, or on
    a warm start whose start run the solver cannot start from).

    A case with ``as_long_again`` (``verification.suite_file``) is planned after the others: each of its
    runs takes ``run.t_end`` = 2 floor(t_s) and ``run.average_window`` = floor(t_s) from the time to steady
    state t_s of the named case's run at its level, read from that run's record in ``store`` or the
    suite's records (a stale record serves when the suite reports stale records). Until that record
    exists the run is a placeholder, pending without a scene; :func:`run_suite` plans again once the
    steady-stop runs are computed."""
    runs = []
    for case in suite.cases:
        if case.as_long_again is None:
            runs.extend(_plan_case(case))
    records = Records(suite.records) if suite.records else None
    for case in suite.cases:
        if case.as_long_again is not None:
            runs.extend(_plan_as_long_again(suite, case, runs, store, records))
    order = {c.id: i for i, c in enumerate(suite.cases)}
    return sorted(runs, key=lambda r: order[r.case_id])       # the suite's order (a stable sort keeps the levels')


def _plan_as_long_again(suite, case, runs: list[Run], store, records) -> list[Run]:
    """The runs of an ``as_long_again`` case, their lengths derived from the steady-stop runs (:func:`plan`)."""
    out = []
    for level in case.levels:
        src = next(r for r in runs if r.case_id == case.as_long_again and r.level == level)
        rec, _, stale = _record_of(suite, src, store, records)
        where = f"{src.case_id}@{level}"
        if rec is None:
            out.append(Run(case.id, case.solver, level, "", "", src.digest, None, source="pending",
                           note=f"waits for the time to steady state of {where} (as_long_again)"))
            continue
        t_s = (rec.get("metrics") or {}).get("time_to_steady") if rec.get("status") == "ok" else None
        if not isinstance(t_s, (int, float)) or isinstance(t_s, bool) or t_s < 1:
            why = (f"stopped at steady state at t = {t_s:.3g}, before one whole unit" if isinstance(t_s, (int, float))
                   else f"did not stop at steady state ({rec.get('stopped_by') or rec.get('status')})")
            out.append(Run(case.id, case.solver, level, "", "", src.digest, None, source="error",
                           note=f"{where} {why}: no run length to derive (as_long_again)"))
            continue
        whole = math.floor(t_s)
        derived = [f"run.t_end={2 * whole}", f"run.average_window={whole}"]
        run, = _plan_case(case, level, derived)
        run.note = (f"t_end {2 * whole} = 2 floor(t_s), t_s = {t_s:.4g} at {where}"
                    + (" (a stale record)" if stale else ""))
        out.append(run)
    return out


def _record_of(suite, run: Run, store, records, log=None) -> tuple[dict | None, str | None, bool]:
    """(record, source, stale) of a planned run: from the store ("store"), else from the suite's records
    ("record"; a stale one unless the suite recomputes stale records; a warm run's only if it started
    from the same run); (None, None, False) if neither holds it. ``log`` is told of a damaged store entry."""
    rec, state = store.get(run.key) if store is not None else (None, None)
    if state == "damaged" and log is not None:
        log(f"  damaged store entry for {run.case_id}@{run.level}: recomputing")
    if rec is not None:
        return rec, "store", False
    if records is not None:
        rec, state = records.get(run.case_id, run.level, run.scene_hash, run.digest, get(run.solver).scene_hash)
        if rec is not None and run.start is not None and rec.get("harness", {}).get("start") != run.start.key:
            rec = None          # a record of the same scene that started elsewhere (or from rest)
        if rec is not None and not (state == "stale" and suite.stale == "recompute"):
            return rec, "record", state == "stale"
    return None, None, False


def _plan_case(case, only_level: int | None = None, extra: list | None = None) -> list[Run]:
    """The runs of one case (at ``only_level``, with the overrides ``extra`` added, where given)."""
    runs = []
    solver = get(case.solver)
    digest = solver.digest()
    start = None
    if case.start_from is not None:
        sf = case.start_from
        src_scene = load_scene(case.scene, case.overrides + sf["overrides"] + [f"{solver.level_key}={sf['level']}"])
        sh = solver.scene_hash(src_scene)
        start = Run(f"{case.id}.start", case.solver, sf["level"], sh, run_key(case.solver, sh, sf["level"], digest),
                    digest, src_scene, is_start=True)
    for level in case.levels if only_level is None else [only_level]:
        scene = load_scene(case.scene, case.overrides + (extra or []) + [f"{solver.level_key}={level}"])
        check_cavity_walls(scene)
        if start is not None:
            try:
                solver.check_start(scene, start.scene)
            except SceneError as err:
                raise SceneError(f"case {case.id!r}.start_from", str(err)) from None
        h = solver.scene_hash(scene)
        key = run_key(case.solver, h, level, digest, start=start.key if start else None)
        runs.append(Run(case.id, case.solver, level, h, key, digest, scene, start=start))
    return runs


def execute(suite, runs: list[Run], executor, store: RunStore, force: bool = False, log=print,
            compute: bool = True) -> list[Run]:
    """Fill every run's record (see the module docstring); returns ``runs``. ``compute=False``: a run that
    neither the store nor the records hold is marked pending, "not computed", and nothing is run."""
    records = Records(suite.records) if suite.records else None
    todo = []
    refused: dict[str, str | None] = {}
    for run in runs:
        if run.scene is None:           # an as_long_again run still waiting for its length (pending) or without one
            continue
        if run.case_id not in refused:
            refused[run.case_id] = get(run.solver).refuses(run.scene)
        if refused[run.case_id]:
            run.source, run.note = "pending", f"not available: {refused[run.case_id]}"
            continue
        if not force:
            rec, source, stale = _record_of(suite, run, store, records, log)
            if source == "store":
                run.record, run.source = rec, "store"
                if _records_for(suite, records, run) and records.get(run.case_id, run.level, run.scene_hash,
                                                                     run.digest, get(run.solver).scene_hash)[1] != "fresh":
                    records.put(run.case_id, run.level, run.key, rec)     # the records follow the store
                continue
            if source == "record":
                run.record, run.source, run.stale = rec, "record", stale
                if stale:
                    run.note = "stale record: computed with another code digest (--force recomputes)"
                continue
        todo.append(run)
    # a warm run needs its start run's final state: from the store, or computed first
    states: dict[str, tuple] = {}
    starts: dict[str, Run] = {}
    for run in todo:
        src = run.start
        if src is None or src.key in starts:
            continue
        starts[src.key] = src
        if not force:
            rec, _ = store.get(src.key)
            state, how = store.get_state(src.key)
            if how == "damaged":
                log(f"  damaged final state of {src.case_id}@{src.level}: recomputing")
            if rec is not None and state is not None:
                src.record, src.source, states[src.key] = rec, "store", state
    first_wave = [r for r in todo if r.start is None] + [s for k, s in starts.items() if k not in states]
    second_wave = [r for r in todo if r.start is not None]
    waiting = sum(r.scene is None for r in runs)
    refused_n = sum(r.source == "pending" for r in runs) - sum(r.scene is None and r.source == "pending" for r in runs)
    n_unique = len({r.key for r in todo})
    n_starts = len({r.key for r in first_wave if r.is_start} - {r.key for r in todo})
    if not compute:
        for run in todo:
            run.source, run.note = "pending", "not computed (--no-compute: neither the store nor the records hold it)"
        first_wave = second_wave = []
    log(f"{len(runs)} runs: {sum(r.source == 'store' for r in runs)} from the store, "
        f"{sum(r.source == 'record' for r in runs)} from committed records, "
        f"{refused_n} not available, " + (f"{waiting} waiting for their steady-stop runs' lengths, " if waiting else "")
        + (f"{len(todo)} not computed (--no-compute)" if not compute else
                                          f"{n_unique} to compute")
        + (f" ({len(todo) - n_unique} shared by two cases)" if compute and len(todo) > n_unique else "")
        + (f", after {n_starts} start run{'s' if n_starts != 1 else ''} of warm starts" if compute and n_starts else "")
        + f" ({executor.describe()})")
    t0 = time.perf_counter()
    keep = set(starts)
    _wave(first_wave, lambda r: {"keep_state": True} if r.key in keep else {}, suite, records, executor, store,
          force, log, t0, states)
    ready = []
    for run in second_wave:
        src = run.start
        if src.key in states:
            src.record, src.source = starts[src.key].record, starts[src.key].source
            ready.append(run)
        else:
            status = (src.record or {}).get("status", src.note or src.source)
            run.source, run.note = "error", f"its start run {src.case_id}@{src.level} has no final state ({status})"
            log(f"  {run.case_id}@{run.level}: not run, {run.note}")
    # two cases may start from the same run: its record is on the first case's start Run (``starts``)
    _wave(ready, lambda r: {"start": {"key": r.start.key, "record": starts[r.start.key].record,
                                      "state": states[r.start.key]}},
          suite, records, executor, store, force, log, t0, states)
    return runs


def _wave(todo: list[Run], options, suite, records, executor, store, force, log, t0, states) -> None:
    """Compute ``todo`` (each key once, its record given to every run that has it; ``options(run)``: the
    task's options), store what comes back, keep final states in ``states`` and the store."""
    # two cases may hold the same run (a regime study's Boussinesq solution is also a case of its own):
    # each key is computed once and its record given to every run that has it
    same: dict[str, list[Run]] = {}
    for run in todo:
        same.setdefault(run.key, []).append(run)
    unique = [group[0] for group in same.values()]
    tasks = [(r.solver, r.scene, options(r)) if options(r) else (r.solver, r.scene) for r in unique]
    for n, (i, result) in enumerate(executor.run(tasks, use_cache=not force), 1):
        first = unique[i]
        if isinstance(result, BaseException):
            for run in same[first.key]:
                run.source, run.note = "error", f"{type(result).__name__}: {result}"
            log(f"  [{n}/{len(unique)}] {first.case_id}@{first.level}: ERROR {first.note}")
            continue
        state = result.pop(FINAL_STATE, None)
        if state is not None:
            store.put_state(first.key, *state)
            states[first.key] = state
        for j, run in enumerate(same[first.key]):
            rec = result if j == 0 else copy.deepcopy(result)
            rec["harness"] = {"digest": run.digest, "key": run.key, "case": run.case_id, "level": run.level,
                              "harness_code_version": code_version()}
            if run.start is not None:
                rec["harness"]["start"] = run.start.key
            run.record, run.source = rec, "computed"
            if run.complete:
                if j == 0:
                    store.put(run.key, rec)
                    if state is None:
                        store.drop_state(run.key)     # an older computation's state would not match this record
                if _records_for(suite, records, run) and not run.is_start:
                    records.put(run.case_id, run.level, run.key, rec)
        log(f"  [{n}/{len(unique)}] {first.case_id}@{first.level}: {result.get('status')}, "
            f"{result.get('wall_time_s', 0.0):.1f} s{' (reference cache)' if result.get('cached') else ''}"
            f"  [{time.perf_counter() - t0:.0f} s]")
        signum = _interrupted(result.get("status"))
        if signum is not None:     # the signal was meant for the suite, not only for the case it reached
            raise SuiteInterrupted(signum, f"{first.case_id}@{first.level}")
