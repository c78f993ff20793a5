"""Pieces shared by the SPH core, the FiPy reference and the verification harness.

Only the scene format (schema, loading, ``--set`` overrides), run provenance and
atomic file writes live here; nothing in this package knows any solver's numerics.
"""
