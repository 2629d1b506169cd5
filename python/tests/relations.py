"""Causal relations written the way copct's users write them: a ``causes`` function from a
tuple of child ``(state, task, args)`` triples to the set of possible parent triples, a parent
carrying the state of its first child. Each has a twin ``.htn`` domain for htnc's own EXPLAIN."""

from typing import FrozenSet, List, Tuple

Fact = Tuple[str, ...]
State = FrozenSet[Fact]

# The paper's toy relations (domains/toy.htn): Fig. 2(e), and <g m r> -> p, <p p> -> t, ...
TOY = {
    ("v1", "v3"): {"u1"},
    ("v2", "v4"): {"u2"},
    ("!w1", "!w2"): {"v1", "v2"},
    ("!w3", "!w4"): {"v3", "v4"},
    ("!g", "!m", "!r"): {"p"},
    ("p", "p"): {"t"},
    ("p", "!g"): {"x"},
    ("!r", "p"): {"z"},
}
TOY_M = 3


def toy_causes(v):
    names = tuple(task for (_, task, _) in v)
    return {(v[0][0], parent, ()) for parent in TOY.get(names, ())}


def toy_observations(actions: str) -> Tuple[Tuple[None, str, tuple], ...]:
    """'gmr' -> ((None, '!g', ()), ...): the toy relation needs no state."""
    return tuple((None, "!" + a, ()) for a in actions.split())


def _on(state: State, b: str):
    return [f[2] for f in state if f[0] == "on" and f[1] == b]


def _below(state: State, b: str):
    return [f[1] for f in state if f[0] == "on" and f[2] == b]


STACKING_M = 3


def stacking_causes(v):
    """tests/data/stacking.htn, by hand."""
    states, tasks, args = zip(*v)
    s = states[0]
    out = set()
    if tasks == ("!unstack", "!putdown") and args[0][0] == args[1][0] and args[0][1] in _on(s, args[0][0]):
        out.add((s, "move-to-table", (args[0][0],)))
    if tasks == ("!pickup", "!stack") and args[0][0] == args[1][0] and ("ontable", args[0][0]) in s:
        out.add((s, "move", (args[0][0], args[1][1])))
    if tasks == ("!unstack", "!stack") and args[0][0] == args[1][0] and _on(s, args[0][0]):
        out.add((s, "move", (args[0][0], args[1][1])))
    if tasks == ("move-to-table",):
        for b in _on(s, args[0][0]):
            out.add((s, "clear-off", (b,)))
    if tasks == ("move", "move") and args[1][1] == args[0][0]:
        out.add((s, "stack-two", (args[1][0], args[0][0], args[0][1])))
    if tasks == ("move-to-table", "move", "move") and args[2] == (args[0][0], args[1][0]):
        out.add((s, "restack", (args[0][0], args[1][0], args[1][1])))
    return out


def apply(state: State, action: str, args: tuple) -> State:
    """The stacking operators' effects."""
    s = set(state)
    b = args[0]
    if action == "!pickup":
        s -= {("ontable", b), ("handempty",)}
        s.add(("holding", b))
    elif action == "!putdown":
        s -= {("holding", b)}
        s |= {("ontable", b), ("handempty",)}
    elif action == "!unstack":
        s -= {("on", b, args[1]), ("handempty",)}
        s.add(("holding", b))
    elif action == "!stack":
        s -= {("holding", b)}
        s |= {("on", b, args[1]), ("handempty",)}
    return frozenset(s)


def stacking_observations(init: List[Fact], actions: List[tuple]):
    """The (state, action, args) triples of a run from ``init``: each state before its action."""
    state, out = frozenset(init), []
    for name, *args in actions:
        out.append((state, name, tuple(args)))
        state = apply(state, name, tuple(args))
    return tuple(out)
