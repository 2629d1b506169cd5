"""htnc.copct over causes functions written in Python equals htnc's own EXPLAIN over the same
relation written as a domain: the same top-level covers, and the same subset under every
parsimony criterion."""

import pytest

import htnc
import htnc.copct as copct
from conftest import ROOT
from relations import STACKING_M, TOY_M, stacking_causes, stacking_observations, toy_causes, toy_observations

CRITERIA = {
    "min-cardinality": lambda t: copct.minCardinalityTLCovers(t)[0],
    "irredundancy": lambda t: copct.irredundantTLCovers(t)[1],
    "max-depth": lambda t: copct.maxDepthTLCovers(t)[0],
    "minimax-depth": lambda t: copct.minimaxDepthTLCovers(t)[0],
    "min-forest-size": lambda t: copct.minForestSizeTLCovers(t)[0],
    "max-forest-size": lambda t: copct.maxForestSizeTLCovers(t)[0],
    "min-parameters": lambda t: copct.minParametersTLCovers(t)[0],
}

TOWER_INIT = [("ontable", "a"), ("ontable", "b"), ("on", "c", "a"), ("handempty",)]
TOWER = [("!unstack", "c", "a"), ("!putdown", "c"), ("!pickup", "a"), ("!stack", "a", "b"), ("!pickup", "c"), ("!stack", "c", "a")]
TALL_INIT = [("ontable", "a"), ("ontable", "b"), ("on", "c", "a"), ("on", "d", "c"), ("ontable", "e"), ("handempty",)]
TALL = [
    ("!unstack", "d", "c"), ("!putdown", "d"), ("!unstack", "c", "a"), ("!stack", "c", "e"),
    ("!pickup", "a"), ("!stack", "a", "b"), ("!pickup", "d"), ("!stack", "d", "a"),
    ("!unstack", "c", "e"), ("!stack", "c", "d"),
]


def toy(actions):
    w = toy_observations(actions)
    return ROOT / "domains/toy.htn", toy_causes, w, TOY_M, {"actions": [[t] for (_, t, _) in w]}


def stacking(init, actions):
    w = stacking_observations(init, actions)
    obs = {"init": [list(f) for f in init], "actions": [list(a) for a in actions]}
    return ROOT / "python/tests/data/stacking.htn", stacking_causes, w, STACKING_M, obs


CASES = {
    "toy fig. 2(e)": toy("w1 w2 w3 w4"),
    "toy gmrgmr": toy("g m r g m r"),
    "toy long": toy("g m r g m r g r g m r g m r"),
    "tower": stacking(TOWER_INIT, TOWER),
    "tall": stacking(TALL_INIT, TALL),
}


def shim_key(t):
    u, k = t[0], t[1]
    return tuple((task, tuple(args), k[i], k[i + 1]) for i, (_, task, args) in enumerate(u))


def htnc_key(cover):
    return tuple((r["task"][0], tuple(r["task"][1:]), r["start"], r["end"]) for r in cover["roots"])


@pytest.mark.parametrize("case", CASES)
def test_top_level_covers_and_every_criterion_agree(case):
    path, causes, w, m, obs = CASES[case]
    status, tlcovs, g = copct.explain(causes, w, M=m)
    assert status == "Success"
    domain = htnc.load(path)
    every = domain.explain(obs, parsimony="top-level", max_covers=100000)
    assert every["status"] == "complete"
    assert {shim_key(t) for t in tlcovs} == {htnc_key(c) for c in every["covers"]}
    assert len({shim_key(t) for t in tlcovs}) == every["counts"]["top_level"]
    for criterion, prune in CRITERIA.items():
        mine = domain.explain(obs, parsimony=criterion, max_covers=100000)
        assert {shim_key(t) for t in prune(tlcovs)} == {htnc_key(c) for c in mine["covers"]}, criterion


def test_the_table_holds_each_observation_and_its_causes():
    _, causes, w, m, _ = CASES["toy gmrgmr"]
    finished, g = copct.singletonSubCovers(causes, m, w)
    assert finished
    assert set(g) == {(j, k) for j in range(7) for k in range(j + 1, 7)}
    assert g[0, 1] == {(w[0], (), 0, 0, 1)}
    p = (None, "p", ())
    assert g[0, 3] == {(p, w[0:3], 1, 1, 4)}
    assert g[0, 6] == {((None, "t", ()), (p, p), 2, 2, 9)}


def test_statuses_maxed_out_and_timed_out():
    _, causes, w, m, _ = CASES["toy long"]
    status, tlcovs, _ = copct.explain(causes, w, M=m, max_tlcovs=1)
    assert status == "Maxed out" and len(tlcovs) == 2
    status, tlcovs, _ = copct.explain(causes, w, M=m, timeout=0)
    assert status == "Timed out" and tlcovs == []


def test_causes_is_asked_once_per_child_sequence():
    asked = []

    def counting(v):
        asked.append(v)
        return toy_causes(v)

    _, _, w, m, _ = CASES["toy long"]
    copct.explain(counting, w, M=m)
    assert len(asked) == len(set(asked))


def test_an_exception_in_causes_reaches_the_caller():
    def broken(v):
        raise ZeroDivisionError("no causes today")

    with pytest.raises(ZeroDivisionError, match="no causes today"):
        copct.explain(broken, toy_observations("g m r"), M=3)


def _naive_irredundant(tlcovs):
    def sub(a, b):
        it = iter(b)
        return all(x in it for x in a)

    return [t for t in tlcovs if not any(o[0] != t[0] and sub(o[0], t[0]) for o in tlcovs)]


def test_irredundancy_drops_covers_with_another_as_a_subsequence():
    def cover(*u):
        return (u, tuple(range(len(u) + 1)), (0,) * len(u), (0,) * len(u), (1,) * len(u))

    tlcovs = [cover("a", "b", "c"), cover("a", "c"), cover("b"), cover("a", "d"), cover("a", "c")]
    finished, kept = copct.irredundantTLCovers(tlcovs)
    assert finished and [t[0] for t in kept] == [("a", "c"), ("b",), ("a", "d"), ("a", "c")]
    import random

    rng = random.Random(5)
    for _ in range(200):
        tlcovs = [cover(*rng.choices("abcd", k=rng.randint(1, 5))) for _ in range(rng.randint(1, 12))]
        assert copct.irredundantTLCovers(tlcovs)[1] == _naive_irredundant(tlcovs)
