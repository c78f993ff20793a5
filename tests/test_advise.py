"""``sphv advise`` (issue #10 must-show 7) on the committed regime thresholds: a Boussinesq cavity at
epsilon 0.3 is told to switch to the non-Boussinesq effect, one at epsilon 0.005 that Boussinesq suffices;
the committed thresholds file is whole, has its provenance, and its thresholds follow from its own
deviations (bad input to the command: tests/test_bad_input.py)."""
from __future__ import annotations

import json

import pytest

from verification import regime_map, thresholds
from verification.cli import main


def _advise(capsys, *args):
    rc = main(["advise", *args, "--json"])
    return rc, json.loads(capsys.readouterr().out)


def _actions(result):
    return {a["effect"]: a["action"] for a in result["advice"]}


def test_boussinesq_scene_at_epsilon_0_3_is_told_to_switch(capsys):
    rc, res = _advise(capsys, "cavity_boussinesq", "--set", "fluid.epsilon=0.3")
    assert rc == 0
    assert _actions(res)["buoyancy_nonboussinesq"] == "switch"
    switch = next(a for a in res["advice"] if a["effect"] == "buoyancy_nonboussinesq")
    assert switch["instead_of"] == "buoyancy_boussinesq" and "u_max" in switch["why"]
    # 420-780 K: mu and k of air vary by about 40 %, Sutherland's law stays close to air -> it is named
    props = next(a for a in res["advice"] if a["effect"] == "variable_properties")
    assert props["action"] == "add" and props["law"] == "sutherland"
    assert res["summary"].startswith("needs buoyancy_nonboussinesq")
    assert main(["advise", "cavity_boussinesq", "--set", "fluid.epsilon=0.3"]) == 0
    text = capsys.readouterr().out
    assert "SWITCH     buoyancy_nonboussinesq instead of buoyancy_boussinesq" in text


def test_boussinesq_scene_at_epsilon_0_005_is_told_boussinesq_suffices(capsys):
    rc, res = _advise(capsys, "cavity_boussinesq", "--set", "fluid.epsilon=0.005")
    assert rc == 0
    assert _actions(res) == {"buoyancy_boussinesq": "keep", "variable_properties": "not needed"}
    assert res["summary"] == "Boussinesq with constant properties suffices"
    assert all(m["status"] == "below" for m in res["regime"]["metrics"])
    assert all(c["within"] for c in res["real_gas"])


def test_non_boussinesq_scene_at_small_epsilon_is_over_modelled_and_le_quere_needs_its_effects(capsys):
    _, res = _advise(capsys, "cavity_nonboussinesq", "--set", "fluid.epsilon=0.005")
    assert _actions(res) == {"buoyancy_boussinesq": "simplify", "constant properties": "simplify"}
    _, res = _advise(capsys, "cavity_lequere")
    assert _actions(res)["buoyancy_nonboussinesq"] == "keep"
    assert any("Ra 1e+06" in w for w in res["warnings"])          # the map is at Ra 1e4: said so


def test_without_epsilon_or_buoyancy_nothing_is_decided(capsys):
    _, res = _advise(capsys, "cavity_boussinesq")
    assert _actions(res) == {"buoyancy_boussinesq": "undetermined"} and "fluid.epsilon" in res["summary"]
    _, res = _advise(capsys, "taylor_green")
    assert res["advice"] == [] and res["summary"].startswith("no buoyancy")


def test_committed_thresholds_are_whole_and_follow_from_their_deviations():
    rec, path = thresholds.nearest(1e4)
    prov = rec["provenance"]
    assert prov["command"] == "python -m verification.thresholds --suite quick --write"
    assert prov["grid"] == 40 and prov["code_version"] and prov["fv_digest"].startswith("fv-")
    reg = rec["regime"]
    assert reg["Ra"] == 1e4 and not reg["missing"]
    for law, by in reg["thresholds"].items():
        for m, levels in by.items():
            for lv, t in levels.items():
                assert regime_map.crossing(reg["epsilons"], reg["deviation"][law][m], float(lv)) == t, (law, m, lv)
    # the density effect alone first moves u_max past 1 % (measured 0.0436 at Ra 1e4 on the 40 grid)
    first = min(reg["thresholds"]["constant"].items(), key=lambda kv: kv[1]["0.01"]["epsilon"])
    assert first[0] == "u_max" and 0.02 < first[1]["0.01"]["epsilon"] < 0.1
