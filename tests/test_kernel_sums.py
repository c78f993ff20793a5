"""verification.kernel_sums: the kernel sum on arrangements other than the start's lattice."""
import math

import pytest
from scipy.integrate import quad

from sph_core.kernel import lattice_volume, w
from verification.kernel_sums import jittered_sums, lattice_sum, main, sums


@pytest.mark.parametrize("h", [1.1, 1.3, 2.0])
def test_square_lattice_sums_to_one(h):
    # the two lattice sums (sph_core.kernel's and this module's) are the same sum
    assert lattice_volume(1.0, h) * lattice_sum(1.0, 1.0, h) == pytest.approx(1.0, rel=1e-12)


def test_continuum_is_the_kernel_integral():
    # the kernel integrates to 1 (Wendland C2 in 2-D), so the continuum's S is V_lat
    integral = quad(lambda r: 2.0 * math.pi * r * w(r * r, 1.3), 0.0, 2.6)[0]
    assert integral == pytest.approx(1.0, rel=1e-10)
    assert sums(1.3, 0.1, 0)["continuum"] == pytest.approx(lattice_volume(1.0, 1.3) - 1.0, rel=1e-12)


def test_every_arrangement_tends_to_the_continuum_as_h_grows():
    # the lattice sum converges to the integral as h/dx grows: at h = 3 dx every arrangement's S is within
    # 0.05 % of the continuum's (at h = 1.3 dx they spread over 1 %)
    cont = sums(3.0, 0.0, 0)
    for name, value in cont.items():
        if "std" not in name:
            assert abs(value - cont["continuum"]) < 5e-4, name
    near = sums(1.3, 0.0, 0)
    assert abs(near["hexagonal"] - near["continuum"]) > 5e-3


def test_kept_h_on_a_finer_lattice_tends_to_the_continuum():
    # a cold particle keeps h while its spacing shrinks: its S falls towards the continuum's V_lat
    v_lat = lattice_volume(1.0, 1.3)
    values = [v_lat * s * s * lattice_sum(s, s, 1.3) for s in (0.9, 0.63, 0.4, 0.25)]
    assert values[0] < 1.0 and all(b < a + 1e-4 for a, b in zip(values, values[1:]))
    assert values[-1] == pytest.approx(v_lat, rel=5e-4)


def test_jitter_zero_is_the_lattice():
    assert abs(jittered_sums(1.3, 0.0, 0, n=16)).max() < 1e-12


def test_command_rejects_a_bad_h(capsys):
    with pytest.raises(SystemExit) as err:
        main(["--h-over-dx", "0"])
    assert err.value.code == 2
    assert "--h-over-dx" in capsys.readouterr().err

