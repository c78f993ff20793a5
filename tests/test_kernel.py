"""The Wendland C2 kernel: normalisation, support and its derivative."""
import math

import numpy as np
import pytest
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


def test_combined_evaluation_matches_the_separate_ones():
    from sph_core.kernel import w_and_dw_over_r
    h = 0.6
    for r in np.linspace(0.0, 1.3, 14):
        wv, dv = w_and_dw_over_r(r * r, h)
        assert wv == pytest.approx(w(r * r, h), rel=1e-14, abs=0.0) and dv == pytest.approx(dw_over_r(r * r, h), rel=1e-14, abs=0.0)
