"""The run store: every result record, cached under the hash of what decides its numbers.

Key = SHA-256 of ``{"solver", "scene_hash", "level", "digest"}``: the solver's
name, the hash of the resolved scene (``sphv_common.provenance.scene_hash``,
the level already set in it), the level, and the solver's code digest
(``verification.solvers``); a warm-started run adds ``"start"``, the key of
the run it starts from. An entry is ``<root>/<key[:2]>/<key>.json``::

    {"format": 1, "key": ..., "checksum": sha256(canonical JSON of record), "record": {...}}

written atomically (``sphv_common.atomic``). A read that fails to parse, or
whose checksum does not match its record, is *damaged*: it is never
returned, and the harness recomputes and overwrites it.

A run that another run starts from (a warm start, ``start_from`` in a suite case) also keeps its
final state beside its record, ``<root>/<key[:2]>/<key>.state.npz`` (the solver's checkpoint arrays and
counters, with their own checksum: ``sphv_common.integrity.write_npz_checked``); a damaged one is
recomputed like a damaged record.

Committed result records (``Records``) are the same entries in a tracked
folder, one per case and level (``<folder>/<case id>/<level>.json``): the
result.json of the run (an SPH record has no snapshots; a few kB). A record applies to a run when its scene hash
matches; it is *fresh* when its digest matches the code's as well, *stale*
otherwise (reported as such; ``--force`` recomputes it).
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from sphv_common.atomic import write_json_atomic

FORMAT = 1


def default_root() -> Path:
    """``$SPHV_CACHE/store`` when set, else ``.cache/store`` under the repository root."""
    env = os.environ.get("SPHV_CACHE")
    return Path(env) / "store" if env else Path(__file__).resolve().parent.parent / ".cache" / "store"


def run_key(solver: str, scene_hash: str, level: int, digest: str, start: str | None = None) -> str:
    """The store key of a run; ``start``: the key of the run it starts from (a warm start), which is part
    of what decides its numbers (a run from rest has none, and its key is what it always was)."""
    fields = {"solver": solver, "scene_hash": scene_hash, "level": level, "digest": digest}
    if start is not None:
        fields["start"] = start
    blob = json.dumps(fields, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


def checksum(record: dict) -> str:
    return hashlib.sha256(json.dumps(record, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def _read_entry(path: Path) -> tuple[dict | None, str]:
    """(record, state) with state 'hit', 'missing' or 'damaged'."""
    try:
        entry = json.loads(path.read_text())
    except FileNotFoundError:
        return None, "missing"
    except (OSError, ValueError):
        return None, "damaged"
    if not isinstance(entry, dict) or entry.get("format") != FORMAT or "record" not in entry \
            or entry.get("checksum") != checksum(entry["record"]):
        return None, "damaged"
    return entry["record"], "hit"


def _write_entry(path: Path, key: str, record: dict) -> Path:
    return write_json_atomic(path, {"format": FORMAT, "key": key, "checksum": checksum(record), "record": record})


class RunStore:
    """Content-addressed cache of result records."""

    def __init__(self, root: str | Path | None = None):
        self.root = Path(root) if root is not None else default_root()

    def path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.json"

    def get(self, key: str) -> tuple[dict | None, str]:
        return _read_entry(self.path(key))

    def put(self, key: str, record: dict) -> Path:
        return _write_entry(self.path(key), key, record)

    def state_path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.state.npz"

    def get_state(self, key: str) -> tuple[tuple[dict, dict] | None, str]:
        """((arrays, meta), 'hit'), (None, 'missing') or (None, 'damaged'): the final state of run ``key``."""
        from sphv_common.errors import DamagedFile
        from sphv_common.integrity import read_npz_checked
        try:
            found = read_npz_checked(self.state_path(key))
        except DamagedFile:
            return None, "damaged"
        return (found, "hit") if found is not None else (None, "missing")

    def put_state(self, key: str, arrays: dict, meta: dict) -> Path:
        from sphv_common.integrity import write_npz_checked
        return write_npz_checked(self.state_path(key), arrays, meta)

    def drop_state(self, key: str) -> None:
        """Remove the final state of run ``key``, if any: its record was written again without one, and
        a state must be the final state of the record beside it."""
        self.state_path(key).unlink(missing_ok=True)


class Records:
    """The tracked folder of committed result records of one suite."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)

    def path(self, case_id: str, level: int) -> Path:
        return self.folder / case_id / f"{level}.json"

    def get(self, case_id: str, level: int, scene_hash: str, digest: str, rehash=None) -> tuple[dict | None, str]:
        """(record, state): 'fresh', 'stale' (digest differs), 'missing' (none, or another scene) or 'damaged'.

        ``rehash``: the solver's hash of the scene part it reads (``Solver.scene_hash``); a
        record matches when that hash of its stored scene equals ``scene_hash``."""
        record, state = _read_entry(self.path(case_id, level))
        if record is None:
            return None, state
        stored = record.get("scene")
        if record.get("scene_hash") != scene_hash and not (rehash and stored and rehash(stored) == scene_hash):
            return None, "missing"
        return record, "fresh" if record.get("harness", {}).get("digest") == digest else "stale"

    def put(self, case_id: str, level: int, key: str, record: dict) -> Path:
        return _write_entry(self.path(case_id, level), key, record)
