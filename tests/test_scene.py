"""The scene format: defaults, overrides, and one clear error per kind of bad input."""
import pytest

from sphv_common.errors import SceneError
from sphv_common.provenance import scene_hash
from sphv_common.scene import parse_override, resolve_scene

from .conftest import scene

BASE = {
    "name": "t", "case": "taylor_green", "effects": ["pressure", "viscosity"],
    "domain": {s: {"kind": "periodic"} for s in ("left", "right", "bottom", "top")},
    "fluid": {"Re": 100.0}, "initial": {"kind": "taylor_green"}, "run": {"t_end": 1.0},
}


def _err(raw) -> SceneError:
    with pytest.raises(SceneError) as info:
        resolve_scene(raw)
    return info.value


def test_defaults_are_filled_and_hash_is_stable():
    a = resolve_scene(BASE)
    assert a["numerics"]["h_over_dx"] == 1.3 and a["numerics"]["kernel"] == "wendland_c2"
    assert a["resolution"] == 40
    assert scene_hash(a) == scene_hash(resolve_scene(BASE))
    assert scene_hash(a) != scene_hash(resolve_scene(BASE | {"resolution": 41}))


def test_overrides_use_dotted_paths_and_toml_values():
    sc = scene("taylor_green", "resolution=80", "run.t_end=0.5", "numerics.density=continuity")
    assert sc["resolution"] == 80 and sc["run"]["t_end"] == 0.5 and sc["numerics"]["density"] == "continuity"
    assert parse_override("fluid.properties=sutherland") == (["fluid", "properties"], "sutherland")
    assert parse_override("effects=['pressure']") == (["effects"], ["pressure"])


@pytest.mark.parametrize("raw, key, words", [
    (BASE | {"colour": 1}, "colour", "unknown key"),
    (BASE | {"fluid": {"Re": 100.0, "Rey": 1.0}}, "fluid.Rey", "unknown key"),
    (BASE | {"resolution": "fine"}, "resolution", "an integer"),
    (BASE | {"fluid": {"Re": -5.0}}, "fluid.Re", "> 0"),
    (BASE | {"numerics": {"h_over_dx": 9.0}}, "numerics.h_over_dx", "<= 3"),
    (BASE | {"numerics": {"kernel": "cubic"}}, "numerics.kernel", "'wendland_c2'"),
    ({k: v for k, v in BASE.items() if k != "run"}, "run.t_end", "missing"),
    ({k: v for k, v in BASE.items() if k != "case"}, "case", "missing"),
    (BASE | {"effects": ["pressure", "viscosity", "magnetism"]}, "effects", "unknown entry"),
    (BASE | {"fluid": {}}, "fluid.Re", "needs fluid.Re"),
    (BASE | {"effects": ["pressure", "conduction"]}, "fluid.Pr", "conduction"),
    (BASE | {"domain": {"left": {"kind": "periodic"}}}, "domain.right.kind", "pairs"),
    (BASE | {"effects": ["pressure", "body_force"]}, "body_force.g", "non-zero"),
    (BASE | {"numerics": {"density_weights": "rest_volume"}}, "numerics.density_weights", "buoyancy_nonboussinesq"),
])
def test_bad_input_names_the_key(raw, key, words):
    err = _err(raw)
    assert err.key == key
    assert words in str(err)
    assert "\n" not in str(err)


def test_a_formulation_the_sph_core_does_not_offer_is_refused():
    """Every effect of the schema is simulated now; continuity density with a rest density that follows
    temperature is not (sph_core.parameters.check_effects), and is refused naming the key."""
    from sph_core.parameters import derive
    raw = BASE | {"effects": ["pressure", "viscosity", "conduction", "buoyancy_nonboussinesq"],
                  "fluid": {"Re": 1.0, "Ra": 1e4, "Pr": 0.71, "epsilon": 0.3}, "body_force": {"g": [0.0, -1.0]},
                  "numerics": {"density": "continuity"}}
    sc = resolve_scene(raw)
    with pytest.raises(SceneError, match="takes summation density") as err:
        derive(sc)
    assert err.value.key == "numerics.density"
