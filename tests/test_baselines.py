"""Every shipped scene gives the fields it gave at commit 0d29cc7 (issue #7, must-show 1).

The baselines (tests/baselines/, written by tests/baselines/generate.py at
0d29cc7) hold every fluid array after 25 steps of each shipped SPH scene and
of the formulation variants its options select.

* Strict arithmetic (``SPHV_FASTMATH=0``: no reassociation, so every sum runs
  in the order of the source): the fields are **bit-identical**. That shows
  the rebuilt assembly sums every term in the order the old passes did.
* The shipped build (LLVM fast-math reassociation, :mod:`sph_core.fastmath`):
  the compiler orders the sums of a neighbour loop as it vectorises it, and
  the two codes' loops are shaped differently, so they differ at round-off.
  After 25 steps the state (positions, velocities, density, temperature) agrees
  to 1e-12 of each field's scale; derived fields that are differences of
  near-equal numbers (p = c0^2 (rho - rho0), the accelerations of a fluid in
  balance) carry that round-off amplified and are not compared.

Changes of results that issue #7 names (fixes 1 and 3) are applied after these
comparisons and checked by their own tests; cases they touch are listed in
``CHANGED_BY``.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "baselines"))
import generate  # noqa: E402

CHANGED_BY: dict[str, str] = {
    "poiseuille_continuity": "fix 3: the divergence sees the walls' mirrored (not no-slip) ghost velocity",
    "poiseuille_continuity_plain": "fix 3: the divergence sees the walls' mirrored (not no-slip) ghost velocity",
}
"""Cases whose results a named fix of issue #7 changes, with the fix. In a Poiseuille flow the
tangential velocity does not vary along the wall, so fix 3 changes only the round-off-level
wall-normal velocity and, through it, the density at 1e-8: such a case is held to 1e-6 of each
state field's scale (the flow is the same flow) instead of round-off."""

SUPERSEDED: dict[str, str] = {
    case: "issue #8: the shift follows the particle concentration counted with the lattice volume "
          "(sph_core.shifting; tests/test_walls.py checks the initial lattice is its fixed point)"
    for case in ("poiseuille_thermal", "taylor_green", "taylor_green_summation_shift")
}
"""Cases with shifting, whose results a later physics fix changes by more than round-off: the
restructuring of issue #7 was shown bit-identical on them (strict arithmetic) before that fix
landed, and they are no longer compared with the 0d29cc7 fields."""

STATE_GROUPS = {"position": ("x", "y"), "velocity": ("u", "v"), "density": ("rho",), "mass": ("m",),
                "temperature": ("T",)}
ROUND_OFF = 1e-12
"""Fast-math reassociation changes each sum by a few ulps (1e-16 relative); over 25
steps of a smooth flow that stays far below 1e-12 of a field's scale."""


def _scaled_difference(old: dict, new: dict, names, floor: float = 0.0) -> float:
    present = [n for n in names if n in old]
    if not present:
        return 0.0
    scale = max([floor] + [float(np.max(np.abs(old[n]))) for n in present]) or 1.0
    return max(float(np.max(np.abs(old[n] - new[n]))) for n in present) / scale


@pytest.mark.parametrize("case", sorted(generate.CASES))
def test_state_matches_the_baseline_to_round_off(case):
    if case in SUPERSEDED:
        pytest.skip(SUPERSEDED[case])
    old = dict(np.load(HERE / "baselines" / f"{case}.npz"))
    new = generate.fields_of(case)
    assert set(new) == set(old), "the set of fields changed"
    assert np.array_equal(old["pid"], new["pid"])
    u_ref = generate.scene_of(case)["fluid"]["U_ref"]
    for group, names in STATE_GROUPS.items():
        # a fluid at rest has only round-off velocities: its scale is U_ref, not their maximum
        diff = _scaled_difference(old, new, names, u_ref if group == "velocity" else 0.0)
        limit = 1e-6 if case in CHANGED_BY else ROUND_OFF
        assert diff <= limit, f"{case}: {group} differs by {diff:.2e} of its scale"


@pytest.mark.skipif(not os.environ.get("SPHV_SLOW"), reason="compiles every pass again with strict arithmetic "
                    "(about 2 minutes); set SPHV_SLOW=1")
def test_strict_arithmetic_is_bit_identical_to_the_baseline():
    code = (
        "import sys, numpy as np; sys.path.insert(0, %r); import generate as g\n"
        "bad = []\n"
        "for c in g.CASES:\n"
        "    if c in %r: continue\n"
        "    old = np.load(%r + '/' + c + '.npz'); new = g.fields_of(c)\n"
        "    bad += [c + ':' + k for k in old.files if not np.array_equal(old[k], new[k])]\n"
        "print('DIFFER', bad)\n"
    ) % (str(HERE / "baselines"), tuple(CHANGED_BY) + tuple(SUPERSEDED), str(HERE / "baselines" / "strict"))
    env = {**os.environ, "SPHV_FASTMATH": "0", "NUMBA_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "DIFFER []" in out.stdout, out.stdout[-2000:]
