"""The LLVM fast-math flags of every compiled loop, defined once.

``fastmath=True`` less ``nnan`` and ``ninf``: those two let the compiler
assume that no value is NaN or infinite, and so fold away exactly the checks
a monitor relies on. The flags kept (reassociation, contraction into fused
multiply-adds, reciprocal and fast library functions, signed zeros ignored)
let LLVM vectorise the pair sums; they also mean that the order of the
floating-point sums inside one particle's loop is the compiler's, so two
builds of the same formulation may differ at round-off (1e-16 relative per
operation).
"""
import os

FASTMATH = False if os.environ.get("SPHV_FASTMATH") == "0" else {"nsz", "arcp", "contract", "afn", "reassoc"}
"""``SPHV_FASTMATH=0`` compiles strict IEEE arithmetic instead, in which the order of every sum is
the source's: the bit-level comparison with a stored baseline (tests/test_baselines.py) uses it."""

FASTMATH_LISTS = False if os.environ.get("SPHV_FASTMATH") == "0" else True
"""Full fast-math for the neighbour-list builder alone: its output is integer (which points lie
within the support), no monitor reads it, and a NaN position is caught by the monitors on the
state arrays; nnan and ninf there let LLVM vectorise the compaction."""
