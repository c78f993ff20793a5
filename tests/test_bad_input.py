"""Bad input to every `sphv` command: one line `sphv: error: KEY: ...`, exit 2, no traceback (issue #11).

Each case is run in-process through `verification.cli.main` (the same code the
console script runs; nothing is solved, so each takes milliseconds); two are
repeated as real subprocesses to check what a user sees. The three inputs
that used to end in a traceback (issue #11, "Found when tried as a new user
would") have their own tests at the end.
"""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from verification.cli import main

from .conftest import SCENES

COND, POIS, BOUS, NONB = (str(SCENES / f"{n}.toml") for n in
                          ("conduction", "poiseuille", "cavity_boussinesq", "cavity_nonboussinesq"))
FORBIDDEN = "/proc/forbidden/x"      # procfs refuses mkdir even to root


def _scene_file(tmp_path, source: str, old: str, new: str) -> str:
    """A copy of a shipped scene with one line changed (to drop a required key)."""
    text = open(source).read()
    assert old in text, old
    path = tmp_path / "edited.toml"
    path.write_text(text.replace(old, new))
    return str(path)


def _edited_thresholds(tmp_path) -> str:
    """A copy of the committed regime thresholds with one threshold changed and the checksum left as it was."""
    from verification.thresholds import available
    text = available()[0].read_text()
    path = tmp_path / "edited.json"
    path.write_text(text.replace('"epsilon": 0.04', '"epsilon": 0.05', 1))
    assert path.read_text() != text
    return str(path)


# (case id, argv builder taking tmp_path, the key the message must start with)
CASES = [
    # unknown keys
    ("unknown-top", lambda d: ["run", COND, "--set", "bogus=1"], "bogus"),
    ("unknown-in-section", lambda d: ["run", COND, "--set", "numerics.foo=1"], "numerics.foo"),
    ("average-without-samples", lambda d: ["run", BOUS, "--set", "run.diagnostics_every=0"], "run.average_window"),
    ("cavity-one-wall-temperature", lambda d: ["run", BOUS, "--set", "domain.left.temperature=-0.5"],
     "domain.left.temperature"),
    ("cavity-one-wall-temperature-fv", lambda d: ["reference", NONB, "--set", "domain.right.temperature=0.5"],
     "domain.left.temperature"),
    ("converge-unknown-metric", lambda d: ["converge", COND, "--levels", "8,12,16", "--metric", "nu_hot",
                                           "--set", "run.t_end=0.001", "--store", str(d / "store")], "--metric"),
    ("converge-repeated-levels", lambda d: ["converge", COND, "--levels", "8,8,16"], "--levels"),
    ("cavity-one-fixed-wall", lambda d: ["run", BOUS, "--set", "domain.right.thermal='adiabatic'"],
     "domain.left.temperature"),
    ("unknown-reference", lambda d: ["reference", BOUS, "--set", "fluid.Rb=1"], "fluid.Rb"),
    ("unknown-bench", lambda d: ["bench", "--set", "numerics.foo=1"], "numerics.foo"),
    # wrong types
    ("type-int", lambda d: ["run", COND, "--set", "resolution=abc"], "resolution"),
    ("type-float", lambda d: ["run", COND, "--set", "run.t_end=[1, 2]"], "run.t_end"),
    ("type-strlist", lambda d: ["run", COND, "--set", "effects=3"], "effects"),
    ("type-vec2", lambda d: ["run", COND, "--set", "domain.size=[1]"], "domain.size"),
    ("type-str", lambda d: ["reference", BOUS, "--set", "reference.algorithm=2"], "reference.algorithm"),
    ("type-threads", lambda d: ["run", COND, "--threads", "two"], "--threads"),
    ("start-from-missing", lambda d: ["run", BOUS, "--start-from", str(d / "no-such-run")], "--start-from"),
    ("start-from-out-unwritable", lambda d: ["run", BOUS, "--start-from", str(d), "--out", "/proc/no-such"], "--out"),
    ("type-sizes", lambda d: ["bench", "--sizes", "abc"], "--sizes"),
    ("type-steps", lambda d: ["bench", "--steps", "0"], "--steps"),
    ("type-developed", lambda d: ["bench", "--developed", "-1"], "--developed"),
    ("cavity-set-alone", lambda d: ["bench", "--cavity-set", "fluid.Ra=1e4"], "--cavity-set"),
    ("unknown-cavity-set", lambda d: ["bench", "--developed", "1", "--cavity-set", "fluid.Rb=1e4"], "fluid.Rb"),
    ("developed-against", lambda d: ["bench", "--developed", "1", "--against", str(d)], "--developed"),
    ("type-verify-threads", lambda d: ["verify", "--threads", "0"], "--threads"),
    ("type-grid", lambda d: ["reference", BOUS, "--grid", "abc"], "reference.grid"),
    ("set-syntax", lambda d: ["run", COND, "--set", "novalue"], "novalue"),
    # missing required fields
    ("missing-t_end", lambda d: ["run", _scene_file(d, COND, "t_end = 0.05", ""), "--out", str(d / "o")], "run.t_end"),
    ("missing-name", lambda d: ["reference", _scene_file(d, BOUS, 'name = "cavity_boussinesq"', ""),
                                "--out", str(d / "o")], "name"),
    ("missing-wall-T", lambda d: ["run", _scene_file(d, COND, 'left = { kind = "wall", thermal = "fixed", '
                                                        'temperature = 0.0 }', 'left = { kind = "wall", '
                                                        'thermal = "fixed" }')], "domain.left.temperature"),
    ("missing-Pr-reference", lambda d: ["reference", _scene_file(d, BOUS, "Pr = 0.71", "Pe = 1.0")], "fluid.Pr"),
    # non-finite and non-positive numbers
    ("nan", lambda d: ["run", COND, "--set", "fluid.Pe=nan"], "fluid.Pe"),
    ("inf", lambda d: ["run", COND, "--set", "run.t_end=inf"], "run.t_end"),
    ("nan-in-vector", lambda d: ["bench", "--set", "body_force.g=[nan, 0]"], "body_force.g"),
    ("zero", lambda d: ["run", COND, "--set", "fluid.Pe=0"], "fluid.Pe"),
    ("negative-Ra", lambda d: ["reference", BOUS, "--set", "fluid.Ra=-1e4"], "fluid.Ra"),
    ("zero-size", lambda d: ["run", COND, "--set", "domain.size=[0, 1]"], "domain.size"),
    # out of range
    ("h-over-dx", lambda d: ["run", COND, "--set", "numerics.h_over_dx=5"], "numerics.h_over_dx"),
    ("grid-too-small", lambda d: ["reference", BOUS, "--grid", "2"], "reference.grid"),
    ("relax-above-1", lambda d: ["reference", BOUS, "--set", "reference.relax_velocity=1.5"],
     "reference.relax_velocity"),
    ("epsilon-above-1", lambda d: ["reference", NONB, "--set", "fluid.epsilon=1.5"], "fluid.epsilon"),
    ("epsilon-1", lambda d: ["run", NONB, "--set", "fluid.epsilon=1.0"], "fluid.epsilon"),
    ("epsilon-0", lambda d: ["run", NONB, "--set", "fluid.epsilon=0"], "fluid.epsilon"),
    ("wall-below-0-K", lambda d: ["run", NONB, "--set", "domain.right.temperature=-1"], "domain.right.temperature"),
    ("initial-below-0-K", lambda d: ["reference", NONB, "--set", "initial.temperature=-0.9"], "initial.temperature"),
    ("jitter-half-dx", lambda d: ["run", COND, "--set", "initial.jitter=0.5"], "initial.jitter"),
    ("conduction-without-a-wall-pair", lambda d: ["run", NONB, "--set", "initial.temperature_profile='conduction'",
                                                  "--set", "domain.right.thermal='adiabatic'",
                                                  "--set", "domain.top.thermal='fixed'", "--set", "domain.top.temperature=-0.5"],
     "initial.temperature_profile"),
    ("coolprop-out-of-range", lambda d: ["run", NONB, "--set", "fluid.properties='coolprop'", "--set", "fluid.T0=150"],
     "fluid.T0"),
    ("nonboussinesq-continuity", lambda d: ["run", NONB, "--set", "numerics.density='continuity'"], "numerics.density"),
    ("resolution-not-whole", lambda d: ["run", POIS, "--set", "resolution=42"], "resolution"),
    # effects that need keys the scene lacks, or a solver that cannot take them
    ("conduction-needs-Pr", lambda d: ["run", POIS, "--set", 'effects=["pressure", "viscosity", "body_force", '
                                       '"no_slip_walls", "conduction"]'], "fluid.Pr"),
    ("buoyancy-needs-g", lambda d: ["reference", BOUS, "--set", "body_force.g=[0, 0]"], "body_force.g"),
    ("law-needs-effect", lambda d: ["run", COND, "--set", "fluid.properties=sutherland"], "effects"),
    ("Ra-Pr-without-Re", lambda d: ["run", _scene_file(d, COND, "Pe = 1.0 ", "Ra = 1e4\nPr = 0.71 ")], "fluid.Re"),
    ("reference-needs-cavity", lambda d: ["reference", COND], "case"),
    # a buoyancy scene without conduction, without Ra, with a thermal wall condition missing (issue #8)
    ("buoyancy-without-conduction", lambda d: ["run", BOUS, "--set", "effects=['pressure', 'viscosity', "
                                               "'buoyancy_boussinesq', 'no_slip_walls']", "--set",
                                               "domain.left.thermal='none'", "--set", "domain.right.thermal='none'",
                                               "--set", "domain.bottom.thermal='none'", "--set",
                                               "domain.top.thermal='none'"], "effects"),
    ("buoyancy-without-Ra", lambda d: ["run", _scene_file(d, BOUS, "Ra = 1e4", "")], "fluid.Ra"),
    ("buoyancy-thermal-wall-missing", lambda d: ["run", BOUS, "--set", "domain.left.thermal='none'"],
     "domain.left.thermal"),
    # contradictory settings
    ("simplec-divides-by-zero", lambda d: ["reference", BOUS, "--set", "reference.algorithm=simplec",
                                           "--set", "reference.relax_velocity=1", "--set",
                                           "reference.pseudo_dt=1e30"], "reference.relax_velocity"),
    ("periodic-not-paired", lambda d: ["run", POIS, "--set", "domain.left.kind=wall"], "domain.right.kind"),
    ("periodic-with-thermal", lambda d: ["run", COND, "--set", "domain.left.kind=periodic",
                                         "--set", "domain.right.kind=periodic"], "domain.left.thermal"),
    # time step fixed above the stable limit
    ("therm-safety-unstable", lambda d: ["run", COND, "--set", "numerics.therm_safety=0.5"], "numerics.therm_safety"),
    ("visc-safety-unstable", lambda d: ["run", POIS, "--set", "numerics.visc_safety=0.4"], "numerics.visc_safety"),
    # output that cannot be written
    ("run-out", lambda d: ["run", COND, "--out", FORBIDDEN], "--out"),
    ("reference-out", lambda d: ["reference", BOUS, "--out", FORBIDDEN], "--out"),
    ("verify-out", lambda d: ["verify", "--out", FORBIDDEN], "--out"),
    ("bench-json", lambda d: ["bench", "--json", FORBIDDEN + "/bench.json"], "--json"),
    ("bench-against", lambda d: ["bench", "--against", str(d)], "--against"),
    # too large for the machine
    ("run-too-large", lambda d: ["run", COND, "--set", "resolution=1000000000"], "resolution"),
    ("reference-too-large", lambda d: ["reference", BOUS, "--grid", "1000000"], "reference.grid"),
    ("bench-too-large", lambda d: ["bench", "--sizes", "1000,1000000000000000000"], "--sizes"),
    # sphv advise: an epsilon CoolProp's air cannot take, a level the regime map has no threshold for,
    # a thresholds file missing or edited by hand
    ("advise-epsilon-negative", lambda d: ["advise", BOUS, "--set", "fluid.epsilon=-0.1"], "fluid.epsilon"),
    ("advise-epsilon-too-cold", lambda d: ["advise", BOUS, "--set", "fluid.epsilon=0.95"], "fluid.epsilon"),
    ("advise-tolerance-unmeasured", lambda d: ["advise", BOUS, "--set", "fluid.epsilon=0.1", "--tolerance", "0.03"],
     "--tolerance"),
    ("advise-tolerance-type", lambda d: ["advise", BOUS, "--tolerance", "abc"], "--tolerance"),
    ("advise-unknown-key", lambda d: ["advise", BOUS, "--set", "fluid.dT=10"], "fluid.dT"),
    ("advise-thresholds-missing", lambda d: ["advise", BOUS, "--set", "fluid.epsilon=0.1", "--thresholds",
                                             str(d / "none.json")], "none.json"),
    ("advise-thresholds-edited", lambda d: ["advise", BOUS, "--set", "fluid.epsilon=0.1", "--thresholds",
                                            _edited_thresholds(d)], "edited.json"),
    # files
    ("no-scene-file", lambda d: ["run", str(d / "nope.toml")], str("nope.toml")),
    ("not-toml", lambda d: ["reference", _scene_file(d, BOUS, "[fluid]", "[fluid")], "edited.toml"),
]


def _sphv(argv, capsys) -> tuple[int, str]:
    try:
        rc = main(argv)
    except SystemExit as stop:           # argparse's errors leave through sys.exit
        rc = stop.code
    return rc, capsys.readouterr().err


@pytest.mark.parametrize("argv, key", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_naming_the_key(argv, key, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)          # a default output folder, if one were made, lands here
    rc, err = _sphv(argv(tmp_path), capsys)
    assert rc == 2, err
    assert err.count("\n") == 1 and err.endswith("\n"), err
    assert "Traceback" not in err
    head = "sphv: error: "
    assert err.startswith(head), err
    # the key comes first; a path may be printed whole, so match its tail
    assert err[len(head):].split(": ")[0].endswith(key), err


def test_at_least_thirty_inputs_across_every_command(tmp_path):
    commands = {c[1](tmp_path)[0] for c in CASES}
    assert len(CASES) >= 30 and {"run", "reference", "bench", "verify"} <= commands


def _subprocess(*args, cwd):
    return subprocess.run([sys.executable, "-m", "verification", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=120)


def test_run_too_large_is_refused_before_allocating(tmp_path):
    """Issue #11: resolution 1e9 ended in numpy's _ArrayMemoryError; now one line with the estimate."""
    proc = _subprocess("run", COND, "--set", "resolution=1000000000", cwd=tmp_path)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert proc.stderr.startswith("sphv: error: resolution: 1000000000 gives 1e+18 fluid")
    assert "GiB available" in proc.stderr and "Traceback" not in proc.stderr


def test_unwritable_output_folder_is_refused_at_the_start(tmp_path):
    """Issue #11: --out /proc/forbidden/x ended in FileNotFoundError after the run."""
    proc = _subprocess("run", COND, "--out", FORBIDDEN, cwd=tmp_path)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert proc.stderr.startswith(f"sphv: error: --out: '{FORBIDDEN}' cannot be created")


def test_reference_breakdown_ends_with_a_status_and_a_result(tmp_path):
    """Issue #11: Ra 1e12 on a 16-cell grid ended in "Factor is exactly singular"; now a status naming
    the equation and the sweep, written into result.json, exit 1 (about 1 s of sweeps)."""
    out = tmp_path / "ref"
    env_cache = {"SPHV_CACHE": str(tmp_path / "cache")}
    proc = subprocess.run([sys.executable, "-m", "verification", "reference", BOUS, "--set", "fluid.Ra=1e12",
                           "--grid", "16", "--set", "reference.max_sweeps=50", "--out", str(out), "--quiet"],
                          capture_output=True, text=True, cwd=tmp_path, timeout=120,
                          env={**__import__("os").environ, **env_cache})
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    status = json.loads((out / "result.json").read_text())["status"]
    assert status.startswith("breakdown: pressure correction solve failed at sweep "), status
    assert "singular" in status
