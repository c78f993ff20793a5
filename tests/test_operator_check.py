"""``python -m verification.operator_check``: the viscous and conductive operators against exact fields."""
import json

import pytest

from sphv_common.errors import SceneError
from sphv_common.scene import load_scene
from verification import operator_check


@pytest.mark.parametrize("laplacian", ["renormalised", "tensor"])
def test_on_the_start_lattice_both_operators_are_exact_for_every_field_to_second_order(laplacian):
    """The renormalised Laplacians, scalar or tensor, reproduce x, y, x^2, y^2 and x y exactly on the
    lattice (to round-off), in the core and in each wall band: the command's own pair sums match the
    solver's construction."""
    res = operator_check.check(load_scene("cavity_boussinesq", ["resolution=20", f"numerics.laplacian='{laplacian}'"]))
    assert set(res["operators"]) == {"viscosity", "conduction"}
    for per in res["operators"].values():
        assert set(per) == {"core", "left", "right", "bottom", "top"}
        for row in per.values():
            assert row["n"] > 0
            for name in operator_check.FIELDS:
                assert abs(row[name]["mean"]) < 1e-9 and row[name]["rms"] < 1e-9, (name, row[name])


def test_a_jittered_start_shows_the_operators_particle_scale_error(tmp_path, capsys):
    """Positions displaced by up to 0.2 dx: the operators are no longer exact (an rms error of order 0.1
    to 1 in L^2 units at 20 per side, far above round-off), and the table and the JSON say so."""
    out = tmp_path / "ops.json"
    assert operator_check.main(["cavity_boussinesq", "--set", "resolution=20", "--set", "initial.jitter=0.2",
                                "--json", str(out)]) == 0
    res = json.loads(out.read_text())
    core = res["operators"]["viscosity"]["core"]
    assert all(core[name]["rms"] > 1e-3 for name in operator_check.FIELDS), core
    assert "viscosity" in capsys.readouterr().out


def test_scenes_it_cannot_take_are_refused_naming_the_key(capsys):
    with pytest.raises(SceneError) as err:
        operator_check.check(load_scene("cavity_nonboussinesq", ["resolution=20"]))
    assert err.value.key == "effects"
    assert operator_check.main(["cavity_boussinesq", "--band", "0.7"]) == 2
    assert "--band" in capsys.readouterr().out
