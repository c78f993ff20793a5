"""Particle snapshots (VTK, via meshio) and checkpoints, all written atomically.

Snapshots are VTK UnstructuredGrid files of vertex cells that ParaView reads,
with a ``particles.vtu.series`` index (ParaView's file-series JSON) beside
them. A checkpoint is an ``.npz`` of whatever named arrays the run hands it
(today the fluid arrays in particle-id order), the time, the step count, the
scene hash and a checksum of all of it (``sphv_common.integrity``), so ``sphv
run`` can resume and a damaged checkpoint is refused rather than resumed from.
"""
from __future__ import annotations

import json
from pathlib import Path

import meshio
import numpy as np

from sphv_common.atomic import write_atomic
from sphv_common.integrity import read_npz_checked, write_npz_checked

CHECKPOINT = "checkpoint.npz"


def write_snapshot(out_dir: Path, index: int, t: float, fields: dict[str, np.ndarray]) -> Path:
    """Write ``snapshots/particles_NNNNNN.vtu`` and update the series index."""
    snap_dir = Path(out_dir) / "snapshots"
    name = f"particles_{index:06d}.vtu"
    x, y = fields["x"], fields["y"]
    points = np.column_stack([x, y, np.zeros_like(x)])
    cells = [("vertex", np.arange(x.size).reshape(-1, 1))]
    data = {k: v for k, v in fields.items() if k not in ("x", "y") and v.ndim == 1}
    if "u" in fields:
        data["velocity"] = np.column_stack([fields["u"], fields["v"], np.zeros_like(x)])
    mesh = meshio.Mesh(points, cells, point_data=data)
    path = write_atomic(snap_dir / name, lambda tmp: meshio.write(tmp, mesh, file_format="vtu"))
    series = snap_dir / "particles.vtu.series"
    entries = json.loads(series.read_text())["files"] if series.exists() else []
    entries = [e for e in entries if e["name"] != name] + [{"name": name, "time": t}]
    write_atomic(series, lambda tmp: tmp.write_text(json.dumps({"file-series-version": "1.0", "files": entries}, indent=1)))
    return path


def write_checkpoint(out_dir: Path, fields: dict[str, np.ndarray], t: float, steps: int,
                     scene_hash: str, snapshots: int, **extra) -> Path:
    """Atomically write the run's state: any dict of named arrays, plus the run's counters and ``extra`` metadata."""
    meta = {"t": t, "steps": steps, "scene_hash": scene_hash, "snapshots": snapshots, **extra}
    return write_npz_checked(Path(out_dir) / CHECKPOINT, fields, meta)


def read_checkpoint(out_dir: Path):
    """(fields, meta) of the checkpoint in ``out_dir``, or None if there is none.

    Raises ``sphv_common.errors.DamagedFile`` (one line, exit 2 at the command)
    if the file is truncated or fails its checksum.
    """
    return read_npz_checked(Path(out_dir) / CHECKPOINT)
