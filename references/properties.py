"""The property laws of the FV solver: those of :mod:`sphv_common.properties`, which both solvers read.

Kept as the name the solver imports, so that the reference cache's numerics hash
(:mod:`.cache`, which reads the laws' code from ``sphv_common``) is the one the
laws had when they lived here: moving them changed no number.
"""
from sphv_common.properties import LAWS, PropertyLaw, coolprop_prandtl, sutherland_mu  # noqa: F401
