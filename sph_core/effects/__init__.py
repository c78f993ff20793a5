"""Physical effects, one per module; each is a pair term (or a per-particle term).

The compiled passes in :mod:`sph_core.passes` call these inline functions only
for the effects a scene lists: a disabled effect's arrays are ``None`` and
Numba removes its branch when it compiles the pass for that signature.
"""
