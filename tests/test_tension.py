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


def test_floor_level_is_the_lattice_bias_where_every_particle_keeps_h():
    # every particle at rest spacing 0.8 dx with h kept at 1.3 dx: the level over rho* is the bias of that
    # lattice (verification.kernel_sums: -0.651 %); h that follows the volume gives no level
    from sph_core.kernel import lattice_volume
    from verification.kernel_sums import lattice_sum
    from verification.tension import floor_level
    n, dx = 50, 0.02
    rest = np.full(n, 1.0 / 0.64)
    state = {"m": np.full(n, 0.5), "rho_rest": rest, "h": np.full(n, 1.3 * dx)}
    iso, across = floor_level(state, dx, 1.3)
    bias = lattice_volume(1.0, 1.3) * 0.64 * lattice_sum(0.8, 0.8, 1.3) - 1.0
    assert iso / rest[0] == pytest.approx(bias, rel=1e-3)
    assert across / rest[0] == pytest.approx(lattice_volume(1.0, 1.3) * 0.8 * lattice_sum(1.0, 0.8, 1.3) - 1.0, rel=1e-3)
    state["h"] = 1.3 * dx * 0.8 * np.ones(n)
    assert floor_level(state, dx, 1.3) == pytest.approx((0.0, 0.0), abs=1e-12)
