"""The FiPy mesh of the cavity and the structured-grid operators the solver needs.

The cavity [0, Lx] x [0, Ly] is covered by a FiPy ``Grid2D`` of N x M cells,
uniform or stretched towards the walls by the tanh law

    x_i = (Lx/2) * (1 + tanh(s (2 i/N - 1)) / tanh(s)),   i = 0..N   (s = 0: uniform)

FiPy numbers cells ``id = i + j*N`` (x fastest), so a cell field reshapes to
``(M, N)``.  The operators here are plain NumPy on that layout:

* ``cell_gradient(q, bvals)`` -- second-order central differences inside,
  second-order one-sided differences through the wall values at the wall
  cells.  FiPy's own Gauss gradient, with its zero-gradient wall values,
  would halve the pressure gradient in wall cells, which upsets the
  hydrostatic balance next to the adiabatic walls.
* ``face_average(q)`` -- linear interpolation to faces with FiPy's own weights.
* ``face_normal_difference(q)`` -- the compact gradient (q_N - q_P)/d_PN.
"""
from __future__ import annotations

import numpy as np
from fipy import Grid2D


def stretched_edges(n: int, length: float, s: float) -> np.ndarray:
    """Cell-edge coordinates on [0, length]: uniform for s = 0, tanh-clustered at both walls."""
    xi = np.linspace(0.0, 1.0, n + 1)
    if s <= 0.0:
        return xi * length
    return 0.5 * length * (1.0 + np.tanh(s * (2.0 * xi - 1.0)) / np.tanh(s))


class CavityGrid:
    """A FiPy Grid2D plus the index arrays of a structured N x M cavity grid."""

    def __init__(self, nx: int, ny: int, lx: float = 1.0, ly: float = 1.0, stretch: float = 0.0):
        self.nx, self.ny = int(nx), int(ny)
        self.xe = stretched_edges(self.nx, lx, stretch)
        self.ye = stretched_edges(self.ny, ly, stretch)
        dx, dy = np.diff(self.xe), np.diff(self.ye)
        self.mesh = Grid2D(dx=dx, dy=dy) if stretch > 0 else Grid2D(nx=self.nx, ny=self.ny,
                                                                     dx=lx / self.nx, dy=ly / self.ny)
        m = self.mesh
        self.xc = 0.5 * (self.xe[1:] + self.xe[:-1])
        self.yc = 0.5 * (self.ye[1:] + self.ye[:-1])
        self.volumes = np.asarray(m.cellVolumes)
        self.face_areas = np.asarray(m._faceAreas)
        self.normals = np.asarray(m.faceNormals)
        self.face_centers = np.asarray(m.faceCenters)
        ids = m.faceCellIDs
        self.interior = np.asarray(m.interiorFaces.value)
        self.exterior = ~self.interior
        self.P = np.asarray(ids[0].filled(0))
        self.N = np.asarray(ids[1].filled(-1))
        self.Pi = self.P[self.interior]
        self.Ni = self.N[self.interior]
        self.d = np.asarray(m._cellDistances)            # P..N, or P..face on the boundary
        self.alpha = np.asarray(m._faceToCellDistanceRatio)
        self.side = {"left": np.asarray(m.facesLeft.value), "right": np.asarray(m.facesRight.value),
                     "bottom": np.asarray(m.facesBottom.value), "top": np.asarray(m.facesTop.value)}

    @property
    def cells(self) -> int:
        return self.nx * self.ny

    def to2d(self, q) -> np.ndarray:
        return np.asarray(q).reshape(self.ny, self.nx)

    def face_average(self, q) -> np.ndarray:
        """Cell -> face linear interpolation (FiPy's arithmetic face value); boundary faces get q_P."""
        q = np.asarray(q)
        out = q[self.P].copy()
        a = self.alpha[self.interior]
        out[self.interior] = q[self.Pi] + a * (q[self.Ni] - q[self.Pi])
        return out

    def face_normal_difference(self, q) -> np.ndarray:
        """Compact normal gradient (q_N - q_P)/d on interior faces (normal from P to N)."""
        q = np.asarray(q)
        return (q[self.Ni] - q[self.Pi]) / self.d[self.interior]

    def cell_gradient(self, q, walls: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Second-order cell gradient of a cell field.

        Inside: central differences on the (possibly stretched) centres.  At
        wall cells: with ``walls`` (dict side -> wall values, one per face along
        that side) the one-sided three-point formula through the wall value;
        without, a second-order one-sided difference through the first three
        cells (used for the pressure, which has no wall value).
        """
        q2 = self.to2d(q)
        if walls is None:
            gx = np.gradient(q2, self.xc, axis=1, edge_order=2)
            gy = np.gradient(q2, self.yc, axis=0, edge_order=2)
            return gx.ravel(), gy.ravel()
        xs = np.concatenate(([self.xe[0]], self.xc, [self.xe[-1]]))
        ys = np.concatenate(([self.ye[0]], self.yc, [self.ye[-1]]))
        ext = np.empty((self.ny + 2, self.nx + 2))
        ext[1:-1, 1:-1] = q2
        ext[1:-1, 0], ext[1:-1, -1] = walls["left"], walls["right"]
        ext[0, 1:-1], ext[-1, 1:-1] = walls["bottom"], walls["top"]
        ext[0, 0] = ext[0, -1] = ext[-1, 0] = ext[-1, -1] = 0.0
        gx = np.gradient(ext, xs, axis=1, edge_order=2)[1:-1, 1:-1]
        gy = np.gradient(ext, ys, axis=0, edge_order=2)[1:-1, 1:-1]
        return gx.ravel(), gy.ravel()
