"""``sphv scenes``: the shipped scenes, their one-line descriptions and effects (usable by name)."""
from __future__ import annotations

from sphv_common.shipped import describe, shipped_names


def main(args=None) -> int:
    for name in shipped_names():
        d = describe(name)
        print(f"{name:<22} {d['description']}")
        print(f"{'':<22} case {d['case']}; effects: {', '.join(d['effects'])}")
    print("\nrun one by name: sphv run NAME  (or sphv reference NAME for a cavity)")
    return 0
