"""The Laplacian renormalisations of sph_core.laplacian on lattices where the scalar factor falls short.

A particle's operator L_a[f] = 2 sum_b V_b (f_a - f_b) F_ab phi_ab (phi_ab the pair factor) is taken here
by brute force on a lattice patch about one particle, with the solver's own kernel and factor functions,
and compared with the exact Laplacian of x^2, y^2 and x y (2, 2, 0). On a square lattice the scalar factor
and the tensor agree and are exact; on a rectangular or a sheared lattice (the columns of the vertical slot
slide past each other so) only the tensor is exact for each quadratic, the scalar factor for their trace.
"""
from __future__ import annotations

import numpy as np
import pytest

from sph_core.effects.conduction import ETA2
from sph_core.kernel import dw_over_r
from sph_core.laplacian import laplacian_factor, tensor_factor, tensor_weight

H = 1.3


def _patch(ax: float, ay: float, shear: float):
    """Neighbours (rx, ry = x_a - x_b) and cell area of the lattice (i ax + shear j ay, j ay) about the origin."""
    i, j = np.meshgrid(np.arange(-8, 9), np.arange(-8, 9))
    x, y = (i * ax + shear * j * ay).ravel(), (j * ay).ravel()
    keep = (x * x + y * y > 0) & (x * x + y * y < (2 * H) ** 2)
    return -x[keep], -y[keep], ax * ay


def _operator(rx, ry, vol, form: str, kind: str):
    """L[f] of the centre particle for f = x^2, y^2, x y, with the scalar factor or the tensor."""
    r2 = rx * rx + ry * ry
    dwr = np.array([dw_over_r(q, H) for q in r2])
    F = dwr if kind == "viscosity" else r2 * dwr / (r2 + ETA2 * H * H)
    if form == "scalar":
        lam = laplacian_factor(1.0, np.sum(vol * r2 * F))
        phi = np.full(r2.size, lam)
    else:
        weight = vol * F / r2
        m = [np.sum(weight * rx ** p * ry ** (4 - p)) for p in (4, 3, 2, 1, 0)]
        c = tensor_factor(1.0, *m)
        phi = np.array([tensor_weight(*c, a, b, q) for a, b, q in zip(rx, ry, r2)])
    xb, yb = -rx, -ry                     # f_a = 0 at the centre
    return {name: float(2.0 * np.sum(vol * (0.0 - fb) * F * phi))
            for name, fb in (("x^2", xb * xb), ("y^2", yb * yb), ("xy", xb * yb))}


EXACT = {"x^2": 2.0, "y^2": 2.0, "xy": 0.0}


@pytest.mark.parametrize("kind", ["viscosity", "conduction"])
def test_on_a_square_lattice_the_tensor_is_the_scalar_factor(kind):
    rx, ry, vol = _patch(1.0, 1.0, 0.0)
    for form in ("scalar", "tensor"):
        got = _operator(rx, ry, vol, form, kind)
        assert all(abs(got[k] - EXACT[k]) < 1e-12 for k in EXACT), (form, got)


@pytest.mark.parametrize("kind", ["viscosity", "conduction"])
@pytest.mark.parametrize("lattice", [(1.0, 0.85, 0.0), (1.0, 1.0, 0.3)], ids=["rectangular", "sheared"])
def test_off_the_square_lattice_only_the_tensor_is_exact_for_each_quadratic(kind, lattice):
    rx, ry, vol = _patch(*lattice)
    scalar, tensor = _operator(rx, ry, vol, "scalar", kind), _operator(rx, ry, vol, "tensor", kind)
    assert abs(scalar["x^2"] + scalar["y^2"] - 4.0) < 1e-12          # the trace, which it is built on
    assert max(abs(scalar[k] - EXACT[k]) for k in EXACT) > 1e-3, scalar
    assert all(abs(tensor[k] - EXACT[k]) < 1e-12 for k in EXACT), tensor


def test_the_tensor_falls_back_to_the_scalar_factor_where_its_moments_are_degenerate():
    """Neighbours on one line give a singular fourth-moment system: C = lambda I, lambda from the trace."""
    c11, c12, c22 = tensor_factor(1.0, -3.0, 0.0, 0.0, 0.0, 0.0)
    assert (c11, c12, c22) == (2.0 / 3.0, 0.0, 2.0 / 3.0)
    assert tensor_factor(1.0, 0.0, 0.0, 0.0, 0.0, 0.0) == (1.0, 0.0, 1.0)
