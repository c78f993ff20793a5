"""The pass assembly: effects declare pair terms, and each pass is generated for the scene's effect set.

An effect (:mod:`.effects`) declares one or more :class:`Term`\\ s: the pass it
belongs to, its accumulators and their start values, its pair term for a
fluid neighbour and for a wall neighbour, and its per-particle finish. Terms
name their data by role, after PySPH's ``d_``/``s_`` convention:

* ``d_X``: field X of the particle being updated, loaded once per particle;
* ``s_X[b]``: field X of the neighbour b (the fluid's or the walls' array,
  whichever source set the loop runs over);
* ``t_X[a]``: field X of the particle being updated, written (or re-read) in
  place;
* ``prm_X``: a scalar constant of the run (:class:`.parameters.Parameters`
  or the simulation);
* pair quantities every loop provides: ``b``, ``rx, ry`` (r_ab = x_a - x_b,
  minimum image), ``r2``, ``hab`` (the pair's smoothing length), ``dwr``
  ((dW/dr)/r at r_ab, hab) and, where a term asks for it, ``wab``; ``ha`` is
  the updated particle's own smoothing length.
* pair sums ``pfx, pfy, pq``: a pair's force and heat, summed over its terms
  and then added to the accumulators ``fx, fy, q`` (so the order of the
  floating-point sums is that of one pair's terms, then the particles).

How passes are compiled, and why: the assembly **generates the source** of
each pass for the set of terms (PySPH's way, ``acceleration_eval_cython.mako``)
rather than dispatching at typing time with ``numba.extending.overload``. An
absent effect is code never written, accumulators are named locals, and the
generated function takes each array as its own argument, so Numba's caching
works on plain array signatures (a namedtuple view type would have to be
importable for the cache to reload it). The generated module is written under
the digest-keyed Numba cache (:mod:`.jit_cache`), named by the SHA-256 of its
own text, and loaded from there, so ``cache=True`` reuses the machine code
across runs. The argument list of a generated pass is bound by name from the
particle views (:class:`.state.Fluid`, :class:`.state.Walls`) at each call:
no hand-kept positional lists.

A smoothing length per particle: with ``numerics.smoothing_length =
"per_particle"`` each particle carries h_a, and a pair uses the arithmetic
mean h_ab = (h_a + h_b) / 2 (symmetric, so pair terms keep their
antisymmetry, and the pair support 2 h_ab = h_a + h_b is what the
neighbour lists use; Hernquist & Katz 1989 use the same pair mean). With a
uniform h the passes are generated with a scalar h that the compiler hoists;
a uniform array reproduces them exactly ((h + h)/2 = h in floating point).
"""
from __future__ import annotations

import hashlib
import importlib.util
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numba

from .fastmath import FASTMATH

PAIR_SUMS = {"pfx": "fx", "pfy": "fy", "pq": "q"}
"""Pair-level sums and the accumulators they are added to after a pair's terms."""

IMPORTS = """\
from numba import njit, prange
from sph_core.kernel import w, w_and_dw_over_r, dw_over_r
from sph_core.neighbours import listed_pair
"""


@dataclass(frozen=True)
class Term:
    """One effect's contribution to one pass.

    ``acc``: accumulators and their start values (shared by name between terms
    of a pass: the first declaration gives the start value). ``pair``: source
    lines by source kind (``"fluid"``, ``"walls"``); a kind absent from the
    mapping contributes nothing for that source. ``finish``: source lines run
    once per particle after the neighbour loops, in the order of the terms.
    ``imports``: ``module: names`` the snippets call (inline functions of the
    effect modules). ``wab``: the pair term needs W_ab. ``order``: finishes run
    by (order, position): 0 for the effects' own sums, 1 for terms added to the
    sums (a body force), 2 for the rates written out.
    """

    name: str
    stage: str
    doc: str
    acc: dict[str, str] = field(default_factory=dict)
    pair: dict[str, str] = field(default_factory=dict)
    finish: str = ""
    imports: dict[str, str] = field(default_factory=dict)
    wab: bool = False
    order: int = 0


@dataclass(frozen=True)
class PassSpec:
    """A gather pass: a loop over the ``target`` set reading ``sources`` through neighbour lists.

    ``sources`` are ``(kind, lists)`` pairs: the source set's kind (its arrays'
    prefix is ``f`` for the fluid, ``w`` for the walls) and the name of the
    neighbour lists that connect the targets to it.
    """

    name: str
    target: str
    sources: tuple[tuple[str, str], ...]
    terms: tuple[Term, ...]
    per_particle_h: bool = False


PREFIX = {"fluid": "f", "walls": "w"}
_ROLE = re.compile(r"\b([dst]|prm)_([A-Za-z0-9_]+)")


def _flags_literal(flags) -> str:
    """The fast-math flags as source text in sorted order. A set's repr follows the string hashes,
    which change from process to process (PYTHONHASHSEED), and the generated module is named by the
    hash of its text: written as ``{flags!r}`` the same pass got another name, and was compiled
    afresh instead of loaded from the cache, in most processes."""
    if isinstance(flags, (set, frozenset)):
        return "{" + ", ".join(repr(f) for f in sorted(flags)) + "}"
    return repr(flags)


def _indent(block: str, n: int) -> list[str]:
    return [" " * n + line for line in block.strip("\n").splitlines() if line.strip()]


def generate_source(spec: PassSpec) -> tuple[str, list[str]]:
    """The Python source of the pass and its argument names (in order)."""
    tp = PREFIX[spec.target]
    code_all = "\n".join(list(t.finish for t in spec.terms) + [s for t in spec.terms for s in t.pair.values()]
                         + [v for t in spec.terms for v in t.acc.values()])
    own = sorted({name for role, name in _ROLE.findall(code_all) if role == "d"})
    written = {name for role, name in _ROLE.findall(code_all) if role == "t"}
    prms = sorted({name for role, name in _ROLE.findall(code_all) if role == "prm"})
    src_fields = {}
    for kind, _ in spec.sources:
        snippets = "\n".join(t.pair.get(kind, "") for t in spec.terms)
        src_fields[kind] = sorted({name for role, name in _ROLE.findall(snippets) if role == "s"})
    hp = spec.per_particle_h
    arrays = {f"{tp}_{n}" for n in (*own, *written)} | {f"{tp}_x", f"{tp}_y"}
    if hp:
        arrays.add(f"{tp}_h")
    for kind, lists in spec.sources:
        sp = PREFIX[kind]
        arrays |= {f"{sp}_{n}" for n in src_fields[kind]} | {f"{sp}_x", f"{sp}_y", f"{lists}_nbr", f"{lists}_cnt"}
        if hp:
            arrays.add(f"{sp}_h")
    args = ["grid", "ipx", "ipy"] + ([] if hp else ["h"]) + [f"prm_{p}" for p in prms] + sorted(arrays)

    lines = [f"@njit(parallel=True, cache=True, fastmath={_flags_literal(FASTMATH)})",
             f"def {spec.name}({', '.join(args)}):"]
    body = [f"for a in prange({tp}_x.size):", f"    xa = {tp}_x[a]", f"    ya = {tp}_y[a]",
            f"    ha = {tp}_h[a]" if hp else "    ha = h"]
    body += [f"    d_{n} = {tp}_{n}[a]" for n in own if n not in ("x", "y")]
    seen = set()
    for t in spec.terms:
        for name, start in t.acc.items():
            if name not in seen:
                seen.add(name)
                body.append(f"    {name} = {start}")
    for kind, lists in spec.sources:
        sp = PREFIX[kind]
        snippets = [t.pair[kind] for t in spec.terms if kind in t.pair]
        if not snippets:
            continue
        text = "\n".join(snippets)
        need_w = any(t.wab for t in spec.terms if kind in t.pair)
        body.append(f"    for j in range({lists}_cnt[a]):")
        body.append(f"        b, rx, ry, r2 = listed_pair(a, j, {lists}_nbr, xa, ya, {sp}_x, {sp}_y, grid, ipx, ipy)")
        body.append(f"        hab = 0.5 * (ha + {sp}_h[b])" if hp else "        hab = h")
        body.append("        wab, dwr = w_and_dw_over_r(r2, hab)" if need_w else "        dwr = dw_over_r(r2, hab)")
        used = [p for p in PAIR_SUMS if re.search(rf"\b{p}\b", text)]
        body += [f"        {p} = 0.0" for p in used]
        for s in snippets:
            body += _indent(re.sub(r"\bs_", f"{sp}_", s), 8)
        body += [f"        {PAIR_SUMS[p]} += {p}" for p in used]
    for t in sorted(spec.terms, key=lambda t: t.order):
        if t.finish:
            body += _indent(re.sub(r"\bt_", f"{tp}_", t.finish), 4)
    lines += ["    " + line for line in body]
    imports = {}
    for t in spec.terms:
        for mod, names in t.imports.items():
            imports.setdefault(mod, set()).update(n.strip() for n in names.split(","))
    head = IMPORTS + "".join(f"from {m} import {', '.join(sorted(n))}\n" for m, n in sorted(imports.items()))
    doc = f'"""Generated by sph_core.assembly: pass {spec.name!r} over the {spec.target}, terms: ' \
          f'{", ".join(t.name for t in spec.terms)}."""\n'
    return doc + head + "\n\n" + "\n".join(lines) + "\n", args


_LOADED: dict[str, object] = {}


def compile_pass(spec: PassSpec):
    """The compiled pass for ``spec`` and its argument names (generated once per source text)."""
    source, args = generate_source(spec)
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    key = f"gen_{spec.name}_{digest}"
    if key not in _LOADED:
        directory = Path(numba.config.CACHE_DIR or Path(__file__).parent / "__pycache__") / "generated"
        directory.mkdir(parents=True, exist_ok=True)
        path = directory / f"{key}.py"
        if not path.exists() or path.read_text(encoding="utf-8") != source:
            tmp = path.with_suffix(f".tmp{id(spec)}")
            tmp.write_text(source, encoding="utf-8")
            tmp.replace(path)
        module_spec = importlib.util.spec_from_file_location(f"sph_core._generated.{key}", path)
        module = importlib.util.module_from_spec(module_spec)
        sys.modules[module_spec.name] = module
        module_spec.loader.exec_module(module)
        _LOADED[key] = getattr(module, spec.name)
    return _LOADED[key], args, source
