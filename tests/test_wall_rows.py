"""``python -m verification.wall_rows``: per-row time means next to a wall of the SPH cavity."""
import numpy as np
import pytest

from sph_core.simulation import Simulation
from sphv_common.scene import load_scene
from verification import wall_rows

SCENE = "verification/scenes/cavity_boussinesq.toml"


def _sim(*sets):
    return Simulation(load_scene(SCENE, ["resolution=12", "fluid.Ra=1e4", *sets]))


def test_rows_lie_in_their_bins_and_the_shift_velocity_is_the_shift():
    """Each row's mean distance lies inside its one-dx bin; the wall-normal shift velocity is exactly zero
    without shifting and is not with it; the run ends at t_end and leaves the simulation's methods as
    they were."""
    for sets, shifted in ((["numerics.shifting=none"], False), ([], True)):
        sim = _sim(*sets)
        m = wall_rows.row_means(sim, 0.6, 0.3, "bottom", 4, (0.2, 0.8))
        assert sim.t == pytest.approx(0.6)
        assert "evaluate" not in vars(sim) and "shift" not in vars(sim)
        assert np.all(m["weight"] > 0)
        assert np.all((m["d"] >= np.arange(4)) & (m["d"] < np.arange(4) + 1))
        assert np.any(m["du_n"] != 0.0) == shifted
        assert np.any(m["gain"] != 0.0) == shifted      # the correction of the shifted velocities


def test_rows_of_another_width_and_a_shift_that_moves_nothing_gain_nothing():
    """Rows half a dx wide hold their own distances, and the non-Boussinesq scene runs through the same
    path (rho/rho* - 1 there); the gain is the shift's velocity correction, so it is zero where the
    scene asks the shift to move no particle (shifting_factor = 0)."""
    sim = Simulation(load_scene("verification/scenes/cavity_nonboussinesq.toml",
                                ["resolution=12", "fluid.epsilon=0.3", "numerics.shifting_factor=0"]))
    m = wall_rows.row_means(sim, 0.4, 0.2, "right", 4, (0.2, 0.8), width=0.5)
    held = m["weight"] > 0
    assert held.sum() >= 2
    assert np.all((m["d"][held] >= 0.5 * np.arange(4)[held]) & (m["d"][held] < 0.5 * np.arange(4)[held] + 0.5))
    assert np.all(m["gain"][held] == 0.0) and np.all(m["du_n"][held] == 0.0)
    assert np.all(np.abs(m["rho"][held]) < 0.02)        # against each particle's own rest density


def test_the_command_prints_its_rows_and_refuses_a_window_longer_than_the_run(capsys):
    assert wall_rows.main(["--resolution", "12", "--Ra", "1e4", "--t-end", "0.6", "--average", "0.3",
                           "--rows", "3"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1].split()[:3] == ["row", "d/dx", "rho-1"]
    assert [line.split()[0] for line in out[2:5]] == ["0", "1", "2"]
    assert out[5].startswith("first dummy layer")
    with pytest.raises(SystemExit) as exc:
        wall_rows.main(["--t-end", "1", "--average", "2"])
    assert exc.value.code == 2
    for bad in (["--scene", "taylor_green"], ["--scene", "no_such_scene"], ["--row-width", "0"]):
        with pytest.raises(SystemExit) as exc:
            wall_rows.main(["--t-end", "0.1", "--average", "0.1", *bad])
        assert exc.value.code == 2
