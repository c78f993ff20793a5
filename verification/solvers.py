"""Solvers by name: what the harness needs of a solver, and the two it has today.

A suite names a solver (``solver = "sph"``); the harness reaches it only
through this table, never by importing a solver module itself, so a third
solver (an adapter around another code's command line, ROADMAP item 6) is one
more entry. Each entry gives:

* ``level_key`` -- the scene key a study level sets (``resolution`` for SPH,
  ``reference.grid`` for the FV reference);
* ``digest()`` -- the digest of the code that decides the solver's numbers,
  part of every run-store key (SPH: ``sph_core.jit_cache.source_digest`` and
  the metrics modules; FV: ``references.cache.numerics_hash`` and the library
  versions);
* ``refuses(scene)`` -- None, or why this solver cannot run the scene yet
  (the case is then reported "not available: <reason>");
* ``compute(scene, threads, use_cache, keep_state, start)`` -- the result
  record, i.e. result.json without snapshots (an SPH run stopped by SIGINT or
  SIGTERM leaves its checkpoint in a scratch folder, and the next computation
  of the same scene with the same code resumes from it: :func:`work_dir`).
  ``keep_state``: the record also carries the run's final state under
  ``FINAL_STATE`` (the driver moves it to the run store, for a run that another
  starts from); ``start``: the source run to start from, ``{"key", "record",
  "state"}`` (a warm start, ``verification.warm_start``), given by the driver,
  so a worker needs no shared disk. ``warm_start`` says whether a solver can;
* ``reads`` -- the parts of a resolved scene that decide the solver's numbers
  (:meth:`Solver.scene_hash` hashes only these): the FV reference reads no SPH
  numerics and no run control, the SPH core no ``reference`` table; the FV
  reference's checkpoint cadence does not enter its hash (a checkpoint leaves
  the sweeps alone), the SPH core's output and checkpoint cadences do when they
  are set (its steps land on them). A new SPH key then leaves the committed
  FiPy records valid.
"""
from __future__ import annotations

import hashlib
import importlib
import json
import os
import resource
import shutil
import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from sphv_common.errors import DamagedFile, SceneError

HERE = Path(__file__).resolve().parent


@dataclass(frozen=True)
class Solver:
    name: str
    level_key: str
    module: str          # "package.module" holding digest(), refuses(), compute()
    reads: tuple[str, ...] = ()          # scene sections that decide the numbers (() = all)
    ignores: tuple[str, ...] = ()        # dotted keys within them that do not (output control)
    ignores_at_zero: tuple[str, ...] = ()
    """Dotted keys that decide the numbers only when set: the SPH runner's steps land on its output and
    checkpoint times (``sph_core.runner``), so a cadence changes the trajectory, and a cadence of 0
    (none, the default) is left out of the hash, as it was before these keys counted."""
    ignores_at_default: tuple[tuple[str, object], ...] = ()
    """(dotted key, default) pairs left out of the hash while they hold that default: a key added to
    expose a constant the code had fixed (``numerics.shifting_factor``, 4) leaves the records of the
    runs made with that constant linked to their scenes."""
    warm_start: bool = False             # can start from another run's final state (``start``)

    def relevant(self, scene: dict) -> dict:
        """The part of a resolved scene this solver's numbers depend on."""
        part = {k: v for k, v in scene.items() if not self.reads or k in self.reads}
        for dotted in self.ignores + self.ignores_at_zero:
            section, _, key = dotted.partition(".")
            sec = part.get(section)
            if isinstance(sec, dict) and key in sec and (dotted in self.ignores or not sec[key]):
                part[section] = {k: v for k, v in sec.items() if k != key}
        for dotted, default in self.ignores_at_default:
            section, _, key = dotted.partition(".")
            sec = part.get(section)
            if isinstance(sec, dict) and key in sec and sec[key] == default:
                part[section] = {k: v for k, v in sec.items() if k != key}
        return part

    def scene_hash(self, scene: dict) -> str:
        from sphv_common.provenance import scene_hash
        return scene_hash(self.relevant(scene))

    def _mod(self):
        return importlib.import_module(self.module)

    def digest(self) -> str:
        return self._mod().digest()

    def refuses(self, scene: dict) -> str | None:
        return self._mod().refuses(scene)

    def check_start(self, scene: dict, source_scene: dict) -> None:
        """SceneError unless a run of ``scene`` can start from the final state of one of ``source_scene``."""
        return self._mod().check_start(scene, source_scene)

    def compute(self, scene: dict, threads: int = 1, use_cache: bool = True, keep_state: bool = False,
                start: dict | None = None) -> dict:
        if keep_state or start is not None:
            if not self.warm_start:
                raise ValueError(f"the {self.name} solver cannot start from another run")
            return self._mod().compute(scene, threads=threads, use_cache=use_cache, keep_state=keep_state,
                                       start=start)
        return self._mod().compute(scene, threads=threads, use_cache=use_cache)


SOLVERS = {
    "sph": Solver("sph", "resolution", "verification.solvers",
                  reads=("case", "effects", "resolution", "domain", "fluid", "body_force", "initial", "run",
                         "numerics"),
                  ignores_at_zero=("run.output_every", "run.checkpoint_every"),
                  ignores_at_default=(("numerics.shifting_factor", 4.0), ("numerics.viscous_stress", "full"),
                                      ("numerics.density_weights", "mass")),
                  warm_start=True),
    "fv": Solver("fv", "reference.grid", "verification.solvers_fv",
                 reads=("case", "effects", "domain", "fluid", "body_force", "reference"),
                 ignores=("reference.checkpoint_every",)),
}


def get(name: str) -> Solver:
    return SOLVERS[name]


# --- the SPH core ----------------------------------------------------------------

@lru_cache(maxsize=1)
def digest() -> str:
    """SPH solver source digest plus the metric and exact-solution modules that turn particles into numbers,
    and the buoyant units the SPH parameters are derived from; code only, as ``source_digest`` takes it
    (:func:`sphv_common.provenance.code_text`)."""
    from sph_core.jit_cache import source_digest
    from sphv_common.provenance import code_text
    h = hashlib.sha256(source_digest().encode())
    for name in ("metrics.py", "analytic.py"):
        h.update(code_text((HERE / name).read_text(encoding="utf-8")).encode())
    h.update(code_text((HERE.parent / "sphv_common" / "units.py").read_text(encoding="utf-8")).encode())   # nu, kappa of buoyancy scenes
    return "sph-" + h.hexdigest()[:16]


def refuses(scene: dict) -> str | None:
    from sph_core.parameters import check_effects
    try:
        check_effects(scene)
    except SceneError as err:
        return str(err)
    return None


FINAL_STATE = "_final_state"
"""The record key under which ``compute(..., keep_state=True)`` hands back the final state, (arrays, meta);
the driver takes it out before the record is stored."""


def check_start(scene: dict, source_scene: dict) -> None:
    """The warm start's scene checks, made before anything runs (``verification.warm_start``): a Boussinesq
    scene, the same as the source's but for resolution, run control and start, and a source that ends
    before this run does."""
    from sph_core.registry import Config

    from . import warm_start
    if Config.of(scene, has_walls=True).variable_density:     # what warm_start.lay_on refuses, said at once
        raise SceneError("effects", "a warm start is built for Boussinesq scenes only (here the rest density "
                         "follows temperature, and the masses with it)")
    warm_start.check_compatible(scene, source_scene)
    if source_scene["run"]["t_end"] >= scene["run"]["t_end"]:
        raise SceneError("run.t_end", f"must be later than the start run's end, {source_scene['run']['t_end']!r} "
                         "(the warm run's clock goes on from there)")


def work_dir(scene: dict, start: str | None = None) -> Path:
    """The scratch folder of one harness run of ``scene``: ``$SPHV_CACHE/sph-work/<digest>-<scene hash>``
    (``.cache/sph-work/...`` without SPHV_CACHE), on the machine that runs it.

    ``sph_core.run`` writes its checkpoint there when SIGINT or SIGTERM stops it (and at
    ``run.checkpoint_every``, if the scene sets it), and resumes from it when the same scene is
    computed again with the same code (the resumed run ends bit for bit where an uninterrupted one
    does with strict IEEE sums, ``SPHV_FASTMATH=0``; under fast-math two processes may differ in the
    last digits, README "Threads"); the folder is removed once the run has a result, except that of a
    run a monitor stopped, which :func:`compute` moves to :func:`kept_dir`. A long case of the full suite
    stopped with Ctrl-C then loses only the step it was in. A warm-started run (``start``: the store key of
    its source) has a folder of its own, ``...-from-<start[:16]>``."""
    return _cache_root() / "sph-work" / (_run_name(scene) + (f"-from-{start[:16]}" if start else ""))


def kept_dir(scene: dict, start: str | None = None) -> Path:
    """Where the last good checkpoint of a harness run that a monitor (or a non-finite state) stopped is
    kept: ``$SPHV_CACHE/sph-kept/<digest>-<scene hash>``, the scratch folder moved there whole (its
    ``checkpoint.npz`` is read by ``sph_core.output.read_checkpoint``). Only a scene that sets
    ``run.checkpoint_every`` has one to keep (the runner writes none before the end otherwise)."""
    return _cache_root() / "sph-kept" / (_run_name(scene) + (f"-from-{start[:16]}" if start else ""))


def _cache_root() -> Path:
    env = os.environ.get("SPHV_CACHE")
    return Path(env) if env else HERE.parent / ".cache"


def _run_name(scene: dict) -> str:
    from sphv_common.provenance import scene_hash
    return f"{digest()}-{scene_hash(scene)[:16]}"


def compute(scene: dict, threads: int = 1, use_cache: bool = True, keep_state: bool = False,
            start: dict | None = None) -> dict:
    """Run the scene with ``sph_core.run`` in its :func:`work_dir` and add the case's metrics.

    ``use_cache=False`` (``--force``) starts afresh instead of resuming. ``start`` = {"key", "record",
    "state": (arrays, meta)}: begin from that run's final state (``verification.warm_start.start``; the
    record gets ``started_from``, its ``path`` the store entry ``store:<key>``). ``keep_state``: hand the
    final state back under :data:`FINAL_STATE` when the run ends ok."""
    from sph_core import run
    from sph_core.output import read_checkpoint

    from . import metrics, warm_start

    t0 = time.perf_counter()
    work = work_dir(scene, start["key"] if start else None)
    started = None
    if start is not None:
        arrays, meta = start["state"]
        warm_start.check_final(start["record"], meta, f"store:{start['key']}", key="start_from")
        started = warm_start.start(scene, start["record"], arrays, meta, f"store:{start['key']}", work,
                                   fresh=not use_cache)
    outcome = run(scene, out_dir=work, threads=threads, resume=use_cache or start is not None)
    res = outcome.result
    state = None
    if outcome.signal is None:          # a result: the checkpoint has served its purpose, unless the run tripped
        if keep_state and res["status"] == "ok":
            state = read_checkpoint(work)            # the final state, written by the runner at the end
        res["kept_checkpoint"] = _keep_if_tripped(scene, work, res["status"], start["key"] if start else None)
        shutil.rmtree(work, ignore_errors=True)
    if started is not None:
        warm_start.finish(res, started)
    res["metrics"] = metrics.compute(scene, outcome.fields, res)
    res["total_s"] = time.perf_counter() - t0
    res["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    res = json.loads(json.dumps(res, default=_plain))
    if state is not None:
        res[FINAL_STATE] = state
    return res


def _keep_if_tripped(scene: dict, work: Path, status: str, start: str | None = None) -> dict | None:
    """Move the scratch folder of a run stopped by a monitor or a non-finite state to :func:`kept_dir`
    (replacing an older one) when it holds a checkpoint; return {"path", "t"} of what was kept, or None.
    The runner never writes the failing state over its last good checkpoint (``sph_core.runner``)."""
    from sph_core.output import read_checkpoint
    if not status.startswith(("monitor:", "nan:")):
        return None
    try:
        found = read_checkpoint(work)
    except DamagedFile:                 # a damaged checkpoint is not worth keeping
        return None
    if found is None:
        return None
    target = kept_dir(scene, start)
    shutil.rmtree(target, ignore_errors=True)
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.move(str(work), str(target))
    return {"path": str(target), "t": float(found[1]["t"])}


def _plain(obj):
    import numpy as np
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    return str(obj)
