"""The Wendland C2 kernel: normalisation, support and its derivative."""
import math

import numpy as np
from scipy import integrate

from sph_core.kernel import dw_over_r, w


def test_normalised_to_one_over_its_support():
    h = 0.37
    total, _ = integrate.quad(lambda r: 2 * math.pi * r * w(r * r, h), 0.0, 2 * h)
    assert abs(total - 1.0) < 1e-10


def test_zero_at_and_beyond_two_h():
    h = 0.5
    assert w((2 * h) ** 2, h) == 0.0 and w((2.5 * h) ** 2, h) == 0.0
    assert dw_over_r((2 * h) ** 2, h) == 0.0


def test_derivative_matches_finite_difference():
    h = 0.8
    for r in np.linspace(0.05, 1.55, 9):
        fd = (w((r + 1e-6) ** 2, h) - w((r - 1e-6) ** 2, h)) / 2e-6
        assert abs(dw_over_r(r * r, h) * r - fd) < 1e-6 * max(1.0, abs(fd))
