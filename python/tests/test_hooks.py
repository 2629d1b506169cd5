"""Python functions as hooks, in planning and in explaining; values crossing the boundary;
a failing hook as htnc's run-time diagnostic."""

import pytest

import htnc

PLACES = {"home": 0, "shop": 1, "park": 5}

TRIP = """
(defdomain trip
  ((:operator (!go ?from ?to) ((at ?from) (place ?to) (near ?from ?to)) ((at ?from)) ((at ?to)))
   (:method (walk ?to) ((at ?from) (place ?to) (near ?from ?to)) ((!go ?from ?to)))
   (:operator (!measure ?rows)
              ((assign ?m (matrix ?rows)) (assign ?d (doubled ?m)) (assign ?n (frobenius ?d)))
              () ((size ?n)))))
"""

STATE = [["at", "home"], ["place", "shop"], ["place", "park"]]


def near(a, b):
    assert isinstance(a, str) and isinstance(b, str)
    return abs(PLACES[a] - PLACES[b]) <= 2


def doubled(m):
    return m * 2


def frobenius(m):
    return float((m * m).sum()) ** 0.5


def hooks(**extra):
    found = {"near": (near, "test", 2), "doubled": (doubled, "function", 1), "frobenius": (frobenius, "function", 1)}
    found.update(extra)
    return found


def test_a_python_test_hook_plans_and_explains():
    trip = htnc.load(TRIP, hooks())
    assert trip.plan(STATE, tasks=[["walk", "shop"]])["plans"][0]["actions"] == [["!go", "home", "shop"]]
    assert trip.plan(STATE, tasks=[["walk", "park"]])["plans"] == []
    cover = trip.explain({"init": STATE, "actions": [["!go", "home", "shop"]]}, parsimony="top-level")
    assert [r["task"] for r in cover["covers"][0]["roots"]] == [["walk", "shop"]]


def test_matrices_cross_as_numpy_arrays_and_come_back_as_matrices():
    pytest.importorskip("numpy", reason="NOTICE: numpy is not installed; matrices cross as lists without it")
    trip = htnc.load(TRIP, hooks())
    out = trip.plan([], tasks=[["!measure", [[1.0, 2.0], [3.0, 4.0]]]], final_state=True)
    [size] = [f for f in out["plans"][0]["final_state"] if f[0] == "size"]
    assert size[1] == pytest.approx(2 * 30**0.5)


def test_an_exception_in_a_hook_is_the_hook_failed_diagnostic():
    def broken(a, b):
        raise ValueError("no map of " + a)

    trip = htnc.load(TRIP, hooks(near=(broken, "test", 2)))
    with pytest.raises(htnc.HtncError) as e:
        trip.plan(STATE, tasks=[["walk", "shop"]])
    assert e.value.code == "htnc::eval::hook_failed"
    assert "hook `near`" in e.value.message and "ValueError: no map of home" in e.value.message
    assert e.value.labels[0]["message"] == "called here"


def test_a_value_python_cannot_give_is_the_hook_failed_diagnostic():
    trip = htnc.load(TRIP, hooks(doubled=(lambda m: {"not": "a value"}, "function", 1)))
    with pytest.raises(htnc.HtncError, match="cannot be an htnc value"):
        trip.plan([], tasks=[["!measure", [[1.0]]]])


def test_bad_hook_specifications_are_refused():
    with pytest.raises(ValueError, match="already a built-in"):
        htnc.load(TRIP, hooks(norm=(frobenius, "function", 1)))
    with pytest.raises(ValueError, match="neither"):
        htnc.load(TRIP, hooks(near=(near, "predicate", 2)))
    with pytest.raises(TypeError, match="callable"):
        htnc.load(TRIP, hooks(near=("near", "test", 2)))
    with pytest.raises(htnc.HtncError, match="near"):
        htnc.load(TRIP, hooks(near=(near, "test", 3)))
