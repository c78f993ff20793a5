"""Where Numba keeps the compiled passes: a directory keyed on the solver's source.

Numba's on-disk cache (``cache=True``) checks only the timestamp of the file
that defines a compiled function, not of the files whose functions it inlines
(``inline="always"``: the kernel and every effect's pair term). Edit
``effects/pressure.py`` alone and ``passes.py`` would keep running the old pair
term from the cache. The cache directory therefore carries a digest of every
source file of this package, so a change anywhere in the solver compiles
afresh: ``sph_core/__pycache__/numba-<digest>/`` (or
``$NUMBA_CACHE_DIR/sphv-<digest>/`` when that variable is set).
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba

from sphv_common.provenance import code_text

PACKAGE = Path(__file__).resolve().parent


def source_digest() -> str:
    """SHA-256 (first 16 hex digits) of the package's Python sources, each file's path and code (its text
    without comments and docstrings, :func:`sphv_common.provenance.code_text`, so that prose can be mended
    without making every record stale), and of the ``SPHV_FASTMATH`` setting (:mod:`.fastmath`), which
    changes the compiled code too."""
    h = hashlib.sha256(f"SPHV_FASTMATH={os.environ.get('SPHV_FASTMATH', '')}".encode())
    for path in sorted(PACKAGE.rglob("*.py")):
        if "__pycache__" in path.parts:   # the generated passes live there (sph_core.assembly)
            continue
        h.update(path.relative_to(PACKAGE).as_posix().encode())
        h.update(code_text(path.read_text(encoding="utf-8")).encode())
    return h.hexdigest()[:16]


def use_keyed_cache() -> Path | None:
    """Point Numba's cache at the digest-keyed directory (None, Numba's default kept, if it is not writable)."""
    base = os.environ.get("NUMBA_CACHE_DIR")
    digest = source_digest()
    target = Path(base) / f"sphv-{digest}" if base else PACKAGE / "__pycache__" / f"numba-{digest}"
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    if not os.access(target, os.W_OK):
        return None
    numba.config.CACHE_DIR = str(target)
    return target
