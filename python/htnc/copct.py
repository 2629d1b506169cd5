"""A drop-in for the copct module (Katz et al., IEEE TCDS 2017): the same functions with the
same signatures and result shapes, over the caller's own ``causes`` function.

``import htnc.copct as copct`` in place of ``import copct``. ``causes(v)`` receives a tuple of
child elements (whatever the observations are, e.g. ``(state, task, args)`` triples) and
returns the set of their possible parents. The table of singleton sub-covers is computed in
Rust, asking ``causes`` once per distinct child sequence instead of once per combination per
level; the result is the same least fixed point. Elements are compared as Python compares them
(equal and equally hashed elements are one), as in copct's sets.

A top-level cover is ``(u, k, d_min, d_max, ts)``: its roots, the index where each root's span
starts (and the end), and per root the shortest and longest causal chain and the tree's size.
"""

from __future__ import annotations

import gc
import time
from typing import Any, Callable, Dict, Hashable, Iterable, List, Optional, Set, Tuple, cast

from . import _htnc

__all__ = [
    "explain",
    "singletonSubCovers",
    "minCardinalityTLCovers",
    "maxDepthTLCovers",
    "minimaxDepthTLCovers",
    "minForestSizeTLCovers",
    "maxForestSizeTLCovers",
    "irredundantTLCovers",
    "minParametersTLCovers",
]

#: A top-level cover: (roots, start indices, shortest chains, longest chains, tree sizes).
TLCover = Tuple[Tuple[Any, ...], Tuple[int, ...], Tuple[int, ...], Tuple[int, ...], Tuple[int, ...]]
#: The table of singleton sub-covers: (j, k) -> {(u, v, d_min, d_max, ts)}.
Table = Dict[Tuple[int, int], Set[Tuple[Any, Tuple[Any, ...], int, int, int]]]


def explain(
    causes: Callable[[Tuple[Any, ...]], Iterable[Hashable]],
    w: Iterable[Hashable],
    M: Optional[int] = None,
    verbose: bool = False,
    timeout: Optional[float] = 300,
    max_tlcovs: int = 100000,
) -> Tuple[str, List[TLCover], Table]:
    """Every top-level cover of ``w``: ``(status, tlcovs, g)``, status ``"Success"``,
    ``"Timed out"`` or ``"Maxed out"`` (more than ``max_tlcovs`` covers; the list then holds
    ``max_tlcovs + 1``). ``M`` bounds the length of a child sequence (default ``len(w)``)."""
    return cast(Tuple[str, List[TLCover], Table], _without_gc(causes, tuple(w), M, verbose, timeout, max_tlcovs, True))


def _without_gc(*args: Any) -> Any:
    """The extension's call with Python's cycle collector paused: building thousands of result
    tuples otherwise triggers collections that take most of the time (UM: 8,192 covers), and
    nothing made here is a cycle."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        return _htnc.copct_explain(*args)
    finally:
        if enabled:
            gc.enable()


def singletonSubCovers(
    causes: Callable[[Tuple[Any, ...]], Iterable[Hashable]],
    M: Optional[int],
    w: Iterable[Hashable],
    verbose: bool = False,
    timeout: Optional[float] = 300,
) -> Tuple[bool, Table]:
    """The table of singleton sub-covers alone: ``(finished, g)``."""
    status, _, g = _without_gc(causes, tuple(w), M, verbose, timeout, 0, False)
    return status != "Timed out", g


def _best(tlcovs: List[TLCover], score: Callable[[TLCover], Any], pick: Callable[..., Any]) -> Tuple[List[TLCover], Any]:
    """The covers whose score is the best one (``pick`` is ``min`` or ``max``), and that score."""
    scores = [score(t) for t in tlcovs]
    best = pick(scores)
    return [t for t, s in zip(tlcovs, scores) if s == best], best


def minCardinalityTLCovers(tlcovs: List[TLCover]) -> Tuple[List[TLCover], int]:
    """The covers with the fewest roots, and that number."""
    return _best(tlcovs, lambda t: len(t[0]), min)


def maxDepthTLCovers(tlcovs: List[TLCover]) -> Tuple[List[TLCover], int]:
    """The covers with the longest causal chain, and its length."""
    return _best(tlcovs, lambda t: max(t[3]), max)


def minimaxDepthTLCovers(tlcovs: List[TLCover]) -> Tuple[List[TLCover], int]:
    """The covers whose shortest causal chain is longest, and its length."""
    return _best(tlcovs, lambda t: min(t[2]), max)


def minForestSizeTLCovers(tlcovs: List[TLCover]) -> Tuple[List[TLCover], int]:
    """The covers with the fewest nodes in their covering forest, and that number."""
    return _best(tlcovs, lambda t: sum(t[4]), min)


def maxForestSizeTLCovers(tlcovs: List[TLCover]) -> Tuple[List[TLCover], int]:
    """The covers with the most nodes in their covering forest, and that number."""
    return _best(tlcovs, lambda t: sum(t[4]), max)


def minParametersTLCovers(tlcovs: List[TLCover]) -> Tuple[List[TLCover], int]:
    """The covers whose roots name the fewest distinct parameters (the third item of each root
    triple), and that number."""
    return _best(tlcovs, lambda t: len({p for root in t[0] for p in root[2]}), min)


_END = object()


def _trie(roots: List[Tuple[Any, ...]]) -> Dict[Any, Any]:
    """The root sequences as a trie of nested dicts; a sequence ends where ``_END`` is a key."""
    trie: Dict[Any, Any] = {}
    for u in roots:
        node = trie
        for x in u:
            node = node.setdefault(x, {})
        node[_END] = u
    return trie


def _has_other_subsequence(trie: Dict[Any, Any], u: Tuple[Any, ...]) -> bool:
    """Whether a sequence of the trie other than ``u`` is a subsequence of ``u``: a search over
    (trie node, position in ``u``) pairs, each visited once, matching each element at its
    next occurrence in ``u`` (taking the earliest is never worse)."""
    at: Dict[Any, List[int]] = {}
    for i, x in enumerate(u):
        at.setdefault(x, []).append(i)
    stack, seen = [(trie, 0)], set()
    while stack:
        node, pos = stack.pop()
        if node.get(_END, u) != u:
            return True
        for x, child in node.items():
            if x is _END or x not in at:
                continue
            nxt = next((i for i in at[x] if i >= pos), None)
            if nxt is not None and (id(child), nxt) not in seen:
                seen.add((id(child), nxt))
                stack.append((child, nxt + 1))
    return False


def irredundantTLCovers(tlcovs: List[TLCover], timeout: Optional[float] = 300) -> Tuple[bool, List[TLCover]]:
    """The covers of which no other cover's roots are a subsequence: ``(finished, covers)``
    (when the time runs out, the irredundant ones among those checked so far)."""
    started = time.perf_counter()
    roots = list(dict.fromkeys(t[0] for t in tlcovs))
    trie = _trie(roots)
    redundant: Set[Tuple[Any, ...]] = set()
    for i, u in enumerate(roots):
        if timeout is not None and time.perf_counter() - started > timeout:
            done = set(roots[:i]) - redundant
            return False, [t for t in tlcovs if t[0] in done]
        if _has_other_subsequence(trie, u):
            redundant.add(u)
    return True, [t for t in tlcovs if t[0] not in redundant]
