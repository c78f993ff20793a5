"""Files that carry their own checksum: checkpoints (``.npz``) and JSON records.

A run left overnight may be killed mid-write, or the disk may fill, or a file
may be copied half-way; :mod:`.atomic` keeps a reader from seeing half a file
*we* wrote, but cannot tell whether a file found on disk is whole. So every
checkpoint, result and cache entry stores the SHA-256 of its own content, and
reading recomputes it: a file that does not match is refused
(:class:`~.errors.DamagedFile`), never loaded silently.

* ``.npz`` checkpoint: any dict of named arrays plus a JSON-able metadata dict;
  the digest covers each array's name, dtype, shape and bytes, and the metadata.
* JSON record: the digest covers the canonical JSON (sorted keys, no spaces) of
  the record without its ``"checksum"`` key.
"""
from __future__ import annotations

import hashlib
import json
import zipfile
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from .atomic import _jsonable, write_atomic
from .errors import DamagedFile

META_KEY = "__meta__"
CHECKSUM_KEY = "checksum"


def arrays_digest(arrays: Mapping[str, np.ndarray], meta: Mapping[str, Any]) -> str:
    """SHA-256 over the arrays (sorted by name) and the canonical JSON of ``meta``."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
        h.update(a.tobytes())
    h.update(_canonical(meta).encode())
    return h.hexdigest()


def write_npz_checked(path: str | Path, arrays: Mapping[str, np.ndarray], meta: Mapping[str, Any]) -> Path:
    """Atomically write ``arrays`` and ``meta`` (plus their digest) as an uncompressed ``.npz``."""
    meta = json.loads(json.dumps(dict(meta), default=_jsonable))     # the form read back
    if META_KEY in arrays:
        raise ValueError(f"{META_KEY!r} is reserved for the metadata")
    stored = {"meta": meta, CHECKSUM_KEY: arrays_digest(arrays, meta)}

    def _write(tmp: Path) -> None:
        with open(tmp, "wb") as fh:
            np.savez(fh, **{META_KEY: np.array(json.dumps(stored))}, **arrays)
    return write_atomic(path, _write)


def read_npz_checked(path: str | Path) -> tuple[dict[str, np.ndarray], dict] | None:
    """(arrays, meta) of a file written by :func:`write_npz_checked`; None if there is none.

    Raises :class:`DamagedFile` when the file is truncated, unreadable or its
    digest does not match its content.
    """
    path = Path(path)
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            stored = json.loads(str(data[META_KEY]))
            arrays = {k: np.array(data[k]) for k in data.files if k != META_KEY}
        meta, digest = stored["meta"], stored[CHECKSUM_KEY]
    except (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile) as err:
        raise DamagedFile(path, f"unreadable ({type(err).__name__})") from None
    if arrays_digest(arrays, meta) != digest:
        raise DamagedFile(path, "checksum mismatch")
    return arrays, meta


def with_checksum(record: Mapping[str, Any]) -> dict:
    """A copy of a JSON record with ``"checksum"`` set to the digest of the rest."""
    plain = json.loads(json.dumps({k: v for k, v in record.items() if k != CHECKSUM_KEY}, default=_jsonable))
    plain[CHECKSUM_KEY] = hashlib.sha256(_canonical(plain).encode()).hexdigest()
    return plain


def write_json_checked(path: str | Path, record: Mapping[str, Any]) -> Path:
    """Atomically write a JSON record carrying its own checksum."""
    from .atomic import write_json_atomic
    return write_json_atomic(path, with_checksum(record))


def read_json_checked(path: str | Path) -> dict:
    """A record written by :func:`write_json_checked`; :class:`DamagedFile` if it is not whole."""
    path = Path(path)
    try:
        record = json.loads(path.read_text())
        digest = record.pop(CHECKSUM_KEY)
    except FileNotFoundError:
        raise
    except (OSError, ValueError, KeyError, AttributeError, TypeError) as err:
        raise DamagedFile(path, f"unreadable ({type(err).__name__})") from None
    if hashlib.sha256(_canonical(record).encode()).hexdigest() != digest:
        raise DamagedFile(path, "checksum mismatch")
    return record


def _canonical(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=_jsonable)
