"""The kernel sum on particle arrangements other than the start's square lattice.

``python -m verification.kernel_sums [--h-over-dx 1.3] [--jitter 0.1] [--seed 0]``

The summation density counts a neighbour with the lattice volume V_lat = 1 / sum_b W_ab of the start's
square lattice of spacing dx (:func:`sph_core.kernel.lattice_volume`), so on that lattice the sum
S_a = V_lat sum_b W_ab of every particle is 1 exactly. On any other arrangement at the same number
density it is not, and the summation density reads the difference as a compression (S > 1) or a
dilatation (S < 1), which the equation of state turns into a pressure c0^2 rho (S - 1). This command
prints S - 1 for the arrangements a run may settle into, at the same number density 1 / dx^2 and the
same h:

* the continuum (the kernel's integral, 1 by construction, over V_lat);
* a hexagonal packing;
* the square lattice with a Gaussian jitter of ``--jitter`` dx in each coordinate (the mean over the
  particles of a 64 x 64 periodic patch, and its standard deviation);
* a square lattice of spacing s < dx with the smoothing length held at h (the smoothing length's floor
  of ``sph_core.effects.variable_density``: a particle colder than the reference state keeps h), and
  the same with s across one direction only (a cooling layer that contracts towards its wall), each
  sum weighted with the particle's rest volume s^2 (s dx) as in the rest-volume density.

Measured with it (h = 1.3 dx, the scenes' value; 4 s): continuum -1.036 %, hexagonal -0.161 %, jittered
by 0.1 dx +1.17 % in the mean (standard deviation 5.2 % over the particles; seed 0), spacing 0.8 dx -0.65 %
(-0.34 % across one direction only), 0.63 dx (the cold wall of epsilon 0.6) -0.93 % (-0.52 %). So the sum
is 1 on the start's lattice only; the sign of its departure depends on the arrangement.
"""
from __future__ import annotations

import argparse
import math

import numpy as np

from sph_core.kernel import SUPPORT, lattice_volume, w


def _w(r2: np.ndarray, h: float) -> np.ndarray:
    """The kernel of :func:`sph_core.kernel.w` over an array of squared distances."""
    return np.array([w(float(r), h) for r in np.ravel(r2)])


def lattice_sum(ax: float, ay: float, h: float, hexagonal: bool = False) -> float:
    """sum_b W(r_ab, h) about one particle of the lattice with spacings ``ax`` and ``ay`` (every other
    row offset by ax / 2 when ``hexagonal``), self included."""
    m = math.ceil(SUPPORT * h / min(ax, ay)) + 2
    i, j = np.meshgrid(np.arange(-m, m + 1), np.arange(-m, m + 1))
    x = i * ax + (0.5 * ax * (j % 2) if hexagonal else 0.0)
    y = j * ay
    return math.fsum(_w(x * x + y * y, h))


def jittered_sums(h: float, jitter: float, seed: int, n: int = 64) -> np.ndarray:
    """S_a - 1 of every particle of an n x n periodic patch of the unit lattice, each coordinate moved by a
    Gaussian of standard deviation ``jitter``."""
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(n), np.arange(n))
    x = i.ravel() + rng.normal(0.0, jitter, n * n)
    y = j.ravel() + rng.normal(0.0, jitter, n * n)
    v_lat = lattice_volume(1.0, h)
    out = np.empty(n * n)
    for a in range(n * n):
        dx = (x - x[a] + n / 2) % n - n / 2
        dy = (y - y[a] + n / 2) % n - n / 2
        r2 = dx * dx + dy * dy
        out[a] = v_lat * math.fsum(_w(r2[r2 < (SUPPORT * h) ** 2], h)) - 1.0
    return out


def sums(h: float, jitter: float, seed: int) -> dict[str, float]:
    """S - 1 of each arrangement of the module docstring, at dx = 1 and smoothing length ``h``."""
    v_lat = lattice_volume(1.0, h)
    a = math.sqrt(2.0 / math.sqrt(3.0))           # hexagonal spacing at number density 1
    jit = jittered_sums(h, jitter, seed)
    out = {"continuum": v_lat - 1.0,
           "hexagonal": v_lat * lattice_sum(a, a * math.sqrt(3.0) / 2.0, h, hexagonal=True) - 1.0,
           f"jittered {jitter:g} dx (mean)": float(jit.mean()),
           f"jittered {jitter:g} dx (std)": float(jit.std())}
    for s in (0.9, 0.8, 0.7, 0.63, 0.5):
        out[f"spacing {s:g} dx, h kept"] = v_lat * s * s * lattice_sum(s, s, h) - 1.0
        out[f"spacing {s:g} dx across only, h kept"] = v_lat * s * lattice_sum(1.0, s, h) - 1.0
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m verification.kernel_sums", description=__doc__.split("\n")[0])
    ap.add_argument("--h-over-dx", type=float, default=1.3)
    ap.add_argument("--jitter", type=float, default=0.1, help="standard deviation of the jitter, in dx")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    if not args.h_over_dx > 0.0 or args.jitter < 0.0:
        ap.error("--h-over-dx must be > 0 and --jitter >= 0")
    print(f"S - 1 at h = {args.h_over_dx:g} dx (1 on the square lattice of spacing dx by construction):")
    for name, value in sums(args.h_over_dx, args.jitter, args.seed).items():
        print(f"  {name:38s} {100.0 * value:+.3f} %")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
