"""A warm start: a run that begins from another run's final state, laid onto its own particles.

``sphv run SCENE --start-from RUN_FOLDER`` (issue #8 must-show 7: "starting from a coarser run, or from an
interpolated field, is welcome"). The source is a finished ``sphv run`` folder, its ``result.json`` and
its final ``checkpoint.npz``, of the same scene at another resolution. The start is made once, before the
run's first step:

1. the source's state is restored into a :class:`sph_core.simulation.Simulation` of its own scene;
2. this run's particles are laid on their start lattice as usual (:class:`Simulation` of this scene);
3. u, v and T at each of this run's fluid particles are the source's, sampled with the solver's linear
   moving-least-squares probe (:func:`sph_core.diagnostics.sample`, exact for linear fields; Marrone et
   al. 2011);
4. the masses stay those of the lattice at rest, as in a run from rest: a particle keeps its mass for
   the whole run, so a mass set at the start is an error that never leaves. Scaling each mass to the
   source's density (so that the own-mass summation would return the source's pressure at once) was
   tried and dropped: started from a 25-per-side run, Ra 1e4 at 50 per side settled 0.23 % below the run
   from rest in nu_hot (means over t = 35-75) and stayed there, against +0.02 % with the lattice's masses
   (the dropped variant was measured with an ad-hoc script on 2026-12-16; the current code cannot rerun
   it). The pressure that holds the stratified temperature then builds within a few sound crossings: the
   warm run's largest density error is 0.47 of ``run.max_density_error``, the run from rest's 0.56
   (``python -m verification.run_verdict`` on the two runs of the slow test in ``tests/test_warm_start.py``);
5. the rates are evaluated at that state, and it is written as this run's checkpoint at the source's
   time, with ``started_from.json`` beside it (the source's folder, scene hash, resolution, time and
   wall time); ``sph_core.run`` then continues from it as from any checkpoint of the same scene.

The run's clock goes on from the source's end: the wall ramp, if the scene has one, is long over, and
``run.t_end`` is the end of the whole chain. The history and the probes' averaging samples start empty at
the start. The run's ``result.json`` carries ``started_from`` with ``chain_wall_time_s``, the stepping
time of the source's chain and this run together (issue #8 must-show 7 counts the whole chain); like
``wall_time_s``, it counts only the stepping of the command that wrote the result, so a resumed warm run
under-counts its own part.

Only the resolution, the run control (``run``) and the start (``initial``) may differ between the source's
scene and this one; anything else is refused, naming the key. Non-Boussinesq scenes are refused: their
masses follow the start's temperature through the closed cavity's volume (``sph_core.effects.
variable_density``), which a laid-on field would have to respect; not built yet.

The harness starts a suite case's runs the same way (a case's ``start_from``, ``verification.harness``):
there the source is a run of the store, its record and the final state kept beside it, given to
:func:`start` directly (``path`` is then ``store:<key>``).

A run interrupted after its start resumes from its own checkpoint (``started_from.json`` names the same
source); a folder holding any other checkpoint is refused unless ``--fresh``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from sphv_common.errors import DamagedFile, SceneError

MAY_DIFFER = ("resolution", "run", "initial", "name", "description")
"""Top-level scene keys a source may differ in (the rest must match)."""


def _source(folder: Path) -> tuple[dict, dict, dict]:
    """(result, checkpoint fields, checkpoint meta) of a finished run folder; SceneError naming --start-from."""
    from sph_core.output import read_checkpoint
    from sphv_common.integrity import read_json_checked

    folder = Path(folder)
    if not (folder / "result.json").is_file():
        raise SceneError("--start-from", f"{folder} holds no result.json: give the folder of a finished sphv run")
    try:
        result = read_json_checked(folder / "result.json")
        found = read_checkpoint(folder)
    except DamagedFile as err:
        raise SceneError("--start-from", str(err)) from None
    if found is None:
        raise SceneError("--start-from", f"{folder} holds no checkpoint.npz: give the folder of a finished sphv run")
    check_final(result, found[1], str(folder))
    return result, found[0], found[1]


def check_final(result: dict, meta: dict, where: str, key: str = "--start-from") -> None:
    """SceneError unless ``meta`` is the final state of a run that ended ok, as ``result`` says."""
    if result.get("status") != "ok":
        raise SceneError(key, f"the run in {where} did not end ok ({result.get('status')}): "
                         "a warm start needs a finished run")
    if meta.get("scene_hash") != result.get("scene_hash") or abs(float(meta["t"]) - float(result["t_end"])) > 1e-9:
        raise SceneError(key, f"the checkpoint in {where} is not the final state of its result.json "
                         "(another scene or time): rerun the source into its folder")


def _differing_key(a, b, path: str = "") -> str | None:
    """The first dotted key at which two scene values differ, or None."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if path == "" and key in MAY_DIFFER:
                continue
            found = _differing_key(a.get(key), b.get(key), f"{path}.{key}" if path else key)
            if found is not None:
                return found
        return None
    return None if a == b else (path or "scene")


def check_compatible(scene: dict, source_scene: dict) -> None:
    """Raise SceneError unless ``source_scene`` is ``scene`` at another resolution, run control or start."""
    key = _differing_key(scene, source_scene)
    if key is not None:
        raise SceneError("--start-from", f"the source run's scene differs at {key!r} "
                         f"({_value(source_scene, key)!r} there, {_value(scene, key)!r} here); "
                         f"only {', '.join(MAY_DIFFER[:3])} may differ")


def _value(scene: dict, dotted: str):
    value = scene
    for part in dotted.split("."):
        value = value.get(part) if isinstance(value, dict) else None
    return value


def identity(result: dict, where: str, meta: dict) -> dict:
    """What a warm start records of its source (``where``: its folder, or the run store's entry)."""
    before = (result.get("started_from") or {}).get("chain_wall_time_s", 0.0)
    return {"path": where, "scene_hash": result["scene_hash"],
            "resolution": result["resolution"], "t": float(meta["t"]), "steps": int(meta["steps"]),
            "wall_time_s": float(result["wall_time_s"]), "source_chain_wall_time_s": float(before) + float(result["wall_time_s"]),
            "chain_resumed": resumed(result)}


def resumed(result: dict) -> bool:
    """Whether a run's stepping time (``wall_time_s``, and ``chain_wall_time_s`` of a warm run) misses a
    part: the run went on from a checkpoint of its own (not from its warm start), or a run of its chain
    did. Such a figure under-counts, and a cost gate reads none from it (``verification.gates``)."""
    started = result.get("started_from") or {}
    own = result.get("resumed_from_t")
    return (own is not None and own != started.get("t")) or bool(started.get("chain_resumed"))


def lay_on(scene: dict, source_scene: dict, fields: dict, meta: dict):
    """This scene's Simulation with the source's state laid on its particles (steps 1-5 of the module)."""
    from sph_core.diagnostics import sample
    from sph_core.simulation import Simulation

    sim = Simulation(scene)
    if sim.rest_state is not None:
        raise SceneError("--start-from", "a warm start is built for Boussinesq scenes only "
                         "(here the rest density follows temperature, and the masses with it)")
    src = Simulation(source_scene)
    src.restore(fields, float(meta["t"]), int(meta["steps"]))
    f = sim.fluid
    got = sample(src, f.x, f.y, ["u", "v", "T"])
    missing = ~np.isfinite(got["u"])
    if missing.any():
        raise SceneError("--start-from", f"{int(missing.sum())} particles have no fluid of the source run "
                         "within reach: the domains do not match")
    f.u, f.v, f.T = got["u"], got["v"], got["T"]
    sim.t = float(meta["t"])
    sim.history, sim.samples = {}, {}
    sim.evaluate()
    return sim


MARKER = "started_from.json"
"""Beside a warm run's checkpoints: the source it was started from (the runner's own checkpoints, written
as the run goes on, do not carry it)."""


def prepare(scene: dict, source_folder: str | Path, out_dir: str | Path, fresh: bool = False) -> dict:
    """Write the warm start from the finished run in ``source_folder`` into ``out_dir`` (:func:`start`)."""
    result, fields, meta = _source(Path(source_folder))
    return start(scene, result, fields, meta, str(Path(source_folder).resolve()), out_dir, fresh)


def start(scene: dict, result: dict, fields: dict, meta: dict, where: str, out_dir: str | Path,
          fresh: bool = False) -> dict:
    """Write the warm start from a source run (its result, final checkpoint arrays and meta; ``where`` it
    is kept) into ``out_dir`` as this run's checkpoint (unless ``out_dir`` already holds a checkpoint of
    this scene's trajectory started from the same source, which the run then resumes or, finished, reports
    again); return the ``started_from`` record. SceneError (exit 2) on an unusable source or a clashing
    checkpoint."""
    from sph_core.output import read_checkpoint, write_checkpoint
    from sph_core.runner import trajectory_hash
    from sphv_common.integrity import read_json_checked, write_json_checked
    from sphv_common.provenance import scene_hash

    check_compatible(scene, result["scene"])
    started = identity(result, where, meta)
    if float(meta["t"]) >= scene["run"]["t_end"]:
        raise SceneError("run.t_end", f"must be later than the source run's end, t = {float(meta['t']):.6g} "
                         "(the warm run's clock goes on from there)")
    out = Path(out_dir)
    if not fresh:
        try:
            own = read_checkpoint(out) if out.exists() else None
            theirs = read_json_checked(out / MARKER) if (out / MARKER).is_file() else None
        except DamagedFile:
            own = theirs = None
        if own is not None:
            same = theirs is not None and all(theirs.get(k) == started[k] for k in ("path", "scene_hash", "t"))
            if same and own[1].get("trajectory_hash") == trajectory_hash(scene):
                return started                      # an interrupted (or finished) warm run: it resumes
            raise SceneError("--out", f"{out} holds a checkpoint that was not started from {started['path']} "
                             "for this scene; give another --out, or --fresh to start over from the source")
    sim = lay_on(scene, result["scene"], fields, meta)
    out.mkdir(parents=True, exist_ok=True)
    write_json_checked(out / MARKER, started)
    write_checkpoint(out, sim.checkpoint_arrays(), sim.t, sim.step_count, scene_hash(scene), 0,
                     trajectory_hash=trajectory_hash(scene))
    return started


def finish(result: dict, started: dict) -> None:
    """Add ``started_from`` to a warm run's result, with the whole chain's stepping time."""
    result["started_from"] = dict(started, chain_wall_time_s=started["source_chain_wall_time_s"] + result["wall_time_s"])


def describe(started: dict) -> str:
    return (f"started from {started['path']} (resolution {started['resolution']}, t = {started['t']:.6g}); "
            f"the chain's stepping {started.get('chain_wall_time_s', float('nan')):.1f} s")
