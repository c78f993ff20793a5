"""Shipped scenes by name: ``taylor_green`` means ``verification/scenes/taylor_green.toml``.

The scene files ship as package data of ``verification`` (``pyproject.toml``),
so after ``pip install`` they live inside site-packages where a user never
looks. ``resolve_scene_path`` lets every command accept a bare name; a path
that exists, or anything with a directory part or a ``.toml`` suffix, is
left as it is, so a missing file still reads "no such scene file".
"""
from __future__ import annotations

import tomllib
from pathlib import Path

SCENE_DIR = Path(__file__).resolve().parent.parent / "verification" / "scenes"


def shipped_names() -> list[str]:
    """Names of the shipped scenes, sorted."""
    return sorted(p.stem for p in SCENE_DIR.glob("*.toml"))


def resolve_scene_path(path: str | Path) -> Path:
    """The shipped file for a bare scene name, else ``path`` unchanged."""
    p = Path(path)
    if p.exists() or p.suffix == ".toml" or len(p.parts) != 1:
        return p
    candidate = SCENE_DIR / f"{p.name}.toml"
    return candidate if candidate.exists() else p


def describe(name: str) -> dict:
    """``name``, ``description``, ``case`` and ``effects`` of a shipped scene, read from its file."""
    raw = tomllib.loads((SCENE_DIR / f"{name}.toml").read_text())
    return {"name": raw.get("name", name), "description": raw.get("description", ""),
            "case": raw.get("case", ""), "effects": list(raw.get("effects", []))}
