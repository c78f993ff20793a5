"""verification.tension: the mean tension of a final state, binned by rest spacing."""
import numpy as np
import pytest

from verification.tension import binned


def test_tension_bins_separate_a_pressure_level_from_its_density_error():
    # a uniform pressure level p = -0.003 rho0 c0^2 read on particles of different rest densities: e grows
    # with the rest spacing, e rho*/rho0 does not
    theta = np.linspace(-0.5, 0.5, 201)
    m = np.ones_like(theta)
    T = 1.0 + 1.2 * theta
    P = float(np.sum(m * T) / np.sum(m))
    rest = P / T
    state = {"m": m, "T": theta, "rho_rest": rest, "rho": rest - 0.003}
    out = binned(state, 0.6)
    es = [row[3] for row in out["bins"]]
    assert es == sorted(es, reverse=True) and es[0] > es[-1] + 1e-3
    assert all(row[4] == pytest.approx(-0.003, rel=1e-9) for row in out["bins"])
