"""``sphv bench --against``: the side-by-side mechanics (workers, alternation, ratios), not the speed
(throughput is measured by the benchmark itself, never asserted in a test)."""
from __future__ import annotations

import math
from pathlib import Path

from verification.bench_against import compare

ROOT = Path(__file__).resolve().parents[1]


def test_a_checkout_against_itself_gives_one_finite_ratio_per_block_pair():
    r = compare(ROOT, 12, 1, 2, 9)
    assert r["particles"] == 144 and r["threads"] == 1 and r["steps"] == 2
    assert len(r["ratios"]) == 9 and all(math.isfinite(x) and x > 0 for x in r["ratios"])
    assert math.isfinite(r["particle_steps_per_s"]) and math.isfinite(r["other_particle_steps_per_s"])
