"""A compact 2-D weakly compressible SPH solver, assembled from a scene's effects.

Numerics: :mod:`.kernel`, :mod:`.neighbours`, :mod:`.integrator`,
:mod:`.timestep`, :mod:`.shifting`. Physics, one effect a module:
:mod:`.effects`. Assembly: :mod:`.simulation` (arrays) and :mod:`.passes`
(compiled loops). Running: :mod:`.runner`; output: :mod:`.output`.
"""
from .jit_cache import use_keyed_cache

use_keyed_cache()   # before any compiled module is imported

from .parameters import IMPLEMENTED_EFFECTS  # noqa: E402
from .runner import RunOutcome, run  # noqa: E402

__all__ = ["run", "RunOutcome", "IMPLEMENTED_EFFECTS"]
