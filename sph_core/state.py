"""Particle arrays. A field belonging to an effect the scene lacks is ``None`` (never allocated)."""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np


class _ParticleArrays:
    """Named arrays of one particle set, any of which may be absent (None)."""

    def arrays(self) -> dict[str, np.ndarray]:
        """The fields that exist, by name (dataclass fields only; not the diagnostics' scratch arrays,
        which a diagnostic stage fills when it runs and nothing else reads)."""
        return {f.name: getattr(self, f.name) for f in fields(self)
                if getattr(self, f.name) is not None and f.name not in self.SCRATCH}

    SCRATCH: tuple[str, ...] = ()

    DERIVED: tuple[str, ...] = ()
    """Fields every force evaluation recomputes from the others before use."""

    def permute(self, order: np.ndarray, derived: bool = True) -> None:
        """Reorder every existing field by ``order`` (the derived ones too unless ``derived=False``)."""
        for name, arr in self.arrays().items():
            if derived or name not in self.DERIVED:
                setattr(self, name, arr[order])

    @property
    def n(self) -> int:
        return self.x.size


@dataclass
class Fluid(_ParticleArrays):
    """Fluid particles, kept in cell order (``pid`` is the original index)."""

    DERIVED = ("p", "vol", "ax", "ay", "dT", "drho", "lam_v", "lam_c", "gc", "gu", "gv", "grho",
               "gxx", "gxy", "gyx", "gyy", "sxx", "sxy", "syx", "syy")
    SCRATCH = ("qwall",)

    x: np.ndarray
    y: np.ndarray
    m: np.ndarray
    rho: np.ndarray
    pid: np.ndarray
    vol: np.ndarray | None = None    # V = m / rho
    u: np.ndarray | None = None      # moving fluid (effect "pressure")
    v: np.ndarray | None = None
    p: np.ndarray | None = None
    ax: np.ndarray | None = None
    ay: np.ndarray | None = None
    bx: np.ndarray | None = None     # body acceleration (effect "body_force")
    by: np.ndarray | None = None
    T: np.ndarray | None = None      # temperature (effect "conduction")
    k: np.ndarray | None = None
    dT: np.ndarray | None = None
    drho: np.ndarray | None = None   # continuity density
    lam_v: np.ndarray | None = None  # Laplacian factors (viscosity, conduction)
    lam_c: np.ndarray | None = None
    gc: np.ndarray | None = None     # shifting: concentration gradient (n, 2)
    gu: np.ndarray | None = None     # shifting: grad u, grad v (n, 2), uncorrected sums
    gv: np.ndarray | None = None
    grho: np.ndarray | None = None   # shifting with continuity density: grad rho (n, 2)
    h: np.ndarray | None = None      # per-particle smoothing length (numerics.smoothing_length)
    rho_rest: np.ndarray | None = None  # rest density rho0 p_th / T (effect "buoyancy_nonboussinesq")
    v_rest: np.ndarray | None = None    # rest volume m / rho_rest over V_lat (effect "buoyancy_nonboussinesq")
    eta: np.ndarray | None = None    # dynamic viscosity (effect "variable_properties")
    gxx: np.ndarray | None = None    # velocity gradient G_ij = d_j u_i, corrected (numerics.viscous_stress = "full")
    gxy: np.ndarray | None = None
    gyx: np.ndarray | None = None
    gyy: np.ndarray | None = None
    sxx: np.ndarray | None = None    # compressible stress tau' (numerics.viscous_stress = "full")
    sxy: np.ndarray | None = None
    syx: np.ndarray | None = None
    syy: np.ndarray | None = None
    qwall: np.ndarray | None = None  # diagnostics: heat from each wall side (n, 4)


@dataclass
class Walls(_ParticleArrays):
    """Dummy wall particles (fixed in place, sorted by cell once)."""

    x: np.ndarray
    y: np.ndarray
    m: np.ndarray
    rho: np.ndarray
    side: np.ndarray
    vol: np.ndarray | None = None      # V = m / rho
    mx: np.ndarray | None = None       # mirror point across the wall
    my: np.ndarray | None = None
    p: np.ndarray | None = None        # extrapolated pressure (moving fluid)
    u: np.ndarray | None = None        # ghost velocity (no-slip walls)
    v: np.ndarray | None = None
    u_wall: np.ndarray | None = None   # the wall's own velocity
    v_wall: np.ndarray | None = None
    T: np.ndarray | None = None        # ghost temperature (thermal scenes)
    k: np.ndarray | None = None        # conductivity (0 on adiabatic walls)
    T_wall: np.ndarray | None = None   # held temperature (fixed-temperature walls)
    ud: np.ndarray | None = None       # ghost velocity seen by the divergence (continuity density)
    vd: np.ndarray | None = None
    h: np.ndarray | None = None        # per-particle smoothing length
    rho_rest: np.ndarray | None = None  # rest density (effect "buoyancy_nonboussinesq")
    T_held: np.ndarray | None = None   # held theta of a fixed-temperature dummy, NaN elsewhere (properties)
    T_mirror: np.ndarray | None = None  # fluid theta at the dummy's mirror point (rest density)
    eta: np.ndarray | None = None      # dynamic viscosity (effect "variable_properties")
    sxx: np.ndarray | None = None      # compressible stress tau' of the ghost field (numerics.viscous_stress)
    sxy: np.ndarray | None = None
    syx: np.ndarray | None = None
    syy: np.ndarray | None = None
    rank: np.ndarray | None = None     # index of the dummy's mirror point in the cell-sorted mirror set
    image_s2: np.ndarray | None = None  # squared wall distance of a dummy behind one wall, 0 in a corner
    heat_side: np.ndarray | None = None  # the side whose thermal condition the dummy carries (diagnostics)
    qd: np.ndarray | None = None       # diagnostics: heat the dummy passes into the fluid
