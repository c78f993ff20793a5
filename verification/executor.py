"""Where the cases run: in this process, in local worker processes, or on a Dask cluster.

Every executor takes a list of tasks ``(solver name, resolved scene)`` or
``(solver name, resolved scene, options)`` (``options``: ``keep_state``,
``start``, passed to ``Solver.compute``) and yields ``(index, record or
exception)`` as each finishes, in any order. The driver alone writes the run
store, so workers (on other machines, for Dask) need no shared disk: a warm
start's source state travels in its task, a kept final state in its record.

* ``LocalExecutor(jobs=1)`` -- serial, in this process;
* ``LocalExecutor(jobs=N)`` -- N worker processes (``spawn``), each started
  with ``NUMBA_NUM_THREADS`` = ``threads`` (1 unless told otherwise) before
  Numba is imported, so N workers use N x threads cores;
* ``DaskExecutor(address)`` -- ``distributed.Client(address)``, one
  ``submit`` per task (``pure=False``: the store, not Dask, decides reuse).
"""
from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from typing import Iterable, Iterator


def run_task(solver: str, scene: dict, threads: int = 1, use_cache: bool = True, options: dict | None = None) -> dict:
    """The work of one task, wherever it runs: the solver's result record."""
    from .solvers import get
    return get(solver).compute(scene, threads=threads, use_cache=use_cache, **(options or {}))


def _unpack(task: tuple) -> tuple[str, dict, dict]:
    solver, scene, *rest = task
    return solver, scene, (rest[0] if rest else {})


def _init_worker(threads: int) -> None:
    os.environ["NUMBA_NUM_THREADS"] = str(threads)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


class LocalExecutor:
    def __init__(self, jobs: int = 1, threads: int = 1):
        self.jobs, self.threads = jobs, threads

    def describe(self) -> str:
        return "in process" if self.jobs == 1 else f"{self.jobs} local worker processes"

    def run(self, tasks: list[tuple], use_cache: bool = True) -> Iterator[tuple[int, object]]:
        if self.jobs == 1:
            for i, task in enumerate(tasks):
                solver, scene, options = _unpack(task)
                try:
                    yield i, run_task(solver, scene, self.threads, use_cache, options)
                except Exception as err:          # a crashed case is reported as failed, the suite goes on
                    yield i, err
            return
        with ProcessPoolExecutor(self.jobs, mp_context=get_context("spawn"), initializer=_init_worker,
                                 initargs=(self.threads,)) as pool:
            futures = {}
            for i, task in enumerate(tasks):
                solver, scene, options = _unpack(task)
                futures[pool.submit(run_task, solver, scene, self.threads, use_cache, options)] = i
            for fut in as_completed(futures):
                try:
                    yield futures[fut], fut.result()
                except Exception as err:
                    yield futures[fut], err


class DaskExecutor:
    def __init__(self, address, threads: int = 1):
        from distributed import Client
        self.client = address if hasattr(address, "submit") else Client(address)
        self.threads = threads

    def describe(self) -> str:
        return f"Dask scheduler {self.client.scheduler.address}"

    def run(self, tasks: list[tuple], use_cache: bool = True) -> Iterator[tuple[int, object]]:
        from distributed import as_completed as dask_completed
        futures = {}
        for i, task in enumerate(tasks):
            solver, scene, options = _unpack(task)
            fut = self.client.submit(run_task, solver, scene, self.threads, use_cache, options, pure=False)
            futures[fut] = i
        for fut in dask_completed(list(futures)):
            try:
                yield futures[fut], fut.result()
            except Exception as err:
                yield futures[fut], err


def make_executor(jobs: int = 1, scheduler=None, threads: int = 1):
    if scheduler is not None:
        return DaskExecutor(scheduler, threads=threads)
    return LocalExecutor(jobs=jobs, threads=threads)


