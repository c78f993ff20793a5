"""Particle positions: the fluid lattice and the wall dummy layers.

Fluid particles sit on a square lattice of spacing dx at cell centres,
``x = (i + 1/2) dx``, filling ``[0, Lx] x [0, Ly]``; so a wall lies half a
spacing from the first fluid row. Each wall side gets ``n_layers`` rows of
dummy particles on the continued lattice, ``n_layers = ceil(2h/dx)`` so that
the wall is at least as thick as the kernel support (Adami et al. 2012). A
corner dummy belongs to the side it lies deeper behind (the vertical side on a tie).
Each dummy's mirror point (reflected across every wall line it lies behind)
is where the wall condition samples the fluid.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphv_common.errors import SceneError
from sphv_common.schema import SIDES

from .kernel import SUPPORT


@dataclass
class Layout:
    x: np.ndarray
    y: np.ndarray
    wall_x: np.ndarray
    wall_y: np.ndarray
    wall_side: np.ndarray  # index into SIDES
    mirror_x: np.ndarray   # each dummy's mirror point across the wall(s) it lies behind
    mirror_y: np.ndarray
    lo: tuple[float, float]  # corner of the box including wall layers
    hi: tuple[float, float]
    periodic: tuple[bool, bool]
    size: tuple[float, float]


def lattice_counts(scene: dict) -> tuple[int, int]:
    """Fluid particles along x and y; the domain must hold a whole number of spacings."""
    res = scene["resolution"]
    counts = []
    for axis, length in enumerate(scene["domain"]["size"]):
        n = round(length * res)
        if n < 1 or abs(n - length * res) > 1e-6 * max(1.0, length * res):
            raise SceneError("resolution", f"resolution * domain.size[{axis}] = {length * res:g} must be a whole number")
        counts.append(n)
    return counts[0], counts[1]


def build_layout(scene: dict, h: float) -> Layout:
    """Fluid lattice and dummy layers for a resolved scene."""
    dom = scene["domain"]
    lx, ly = dom["size"]
    nx, ny = lattice_counts(scene)
    dx = lx / nx
    layers = math.ceil(SUPPORT * h / dx - 1e-9)
    wall = {s: dom[s]["kind"] == "wall" for s in SIDES}
    ix0 = -layers if wall["left"] else 0
    ix1 = nx + layers if wall["right"] else nx
    iy0 = -layers if wall["bottom"] else 0
    iy1 = ny + layers if wall["top"] else ny
    i, j = np.meshgrid(np.arange(ix0, ix1), np.arange(iy0, iy1), indexing="xy")
    x = (i.ravel() + 0.5) * dx
    y = (j.ravel() + 0.5) * dx
    inside = (x > 0) & (x < lx) & (y > 0) & (y < ly)
    wx, wy = x[~inside], y[~inside]
    depth_x = np.maximum(-wx, wx - lx)
    depth_y = np.maximum(-wy, wy - ly)
    side = np.where(depth_x >= depth_y,
                    np.where(wx < 0, SIDES.index("left"), SIDES.index("right")),
                    np.where(wy < 0, SIDES.index("bottom"), SIDES.index("top")))
    return Layout(
        x=x[inside].copy(), y=y[inside].copy(),
        wall_x=wx.copy(), wall_y=wy.copy(), wall_side=side.astype(np.int64),
        mirror_x=np.where(wx < 0, -wx, np.where(wx > lx, 2 * lx - wx, wx)),
        mirror_y=np.where(wy < 0, -wy, np.where(wy > ly, 2 * ly - wy, wy)),
        lo=(ix0 * dx, iy0 * dx), hi=(ix1 * dx, iy1 * dx),
        periodic=(not wall["left"], not wall["bottom"]), size=(lx, ly),
    )
