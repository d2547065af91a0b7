"""The first derivation costs less (issue 17).

A rule of one antecedent fired over many candidates, and the answers of a question tested
without a second matching.
"""

from __future__ import annotations

import itertools
import sys
from types import FrameType
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from sneps.acting.executive import Executive
from sneps.inference import Reasoner
from sneps.instances import args_test
from sneps.matching import match_args
from sneps.terms import Term, app, sym, tset, var

from conftest import tell_all


def test_the_first_decision_among_100_acts_makes_fewer_python_calls_than_before() -> None:
    # Python calls of the first p-do-all decision among 100 acts whose priorities one rule
    # derives: 4,027 on main before this change.
    r = Reasoner()
    tell_all("all(x, y)(Before(x, y) => Holds(p-higher(x, y), NOW)).", r)
    acts = [sym(f"Fused{i}") for i in range(100)]
    for a, b in itertools.pairwise(acts):
        r.tell(app("Before", a, b))
    ex = Executive(r)
    calls = 0

    def count(frame: FrameType, event: str, arg: Any) -> None:
        nonlocal calls
        if event == "call":
            calls += 1

    sys.setprofile(count)
    try:
        d = ex.prioritize(acts)
    finally:
        sys.setprofile(None)
    assert d.top == (acts[0],)
    assert calls < 3_400


def test_a_rule_of_one_antecedent_concludes_from_each_candidate_in_the_order_believed() -> None:
    r = Reasoner()
    tell_all("all(x, y)(Link(x, y) => Reach(f(x), y)).", r)
    for a, b in [("c", "d"), ("a", "b"), ("b", "b"), ("e", "f")]:
        r.tell(app("Link", sym(a), sym(b)))
    answers = r.ask(app("Reach", var("?p"), var("?q")))
    # Link(b, b) binds x and y to one term: the unique variable binding rule excludes it
    assert [str(t) for t in answers] == ["Reach(f(a), b)", "Reach(f(c), d)", "Reach(f(e), f)"]
    derived = [p for p in r.kb.derived if str(p).startswith("Reach")]
    assert [str(p) for p in derived] == ["Reach(f(c), d)", "Reach(f(a), b)", "Reach(f(e), f)"]


def test_a_pattern_with_a_variable_twice_or_a_nested_function_has_no_compiled_test() -> None:
    x, y = var("?x"), var("?y")
    assert args_test((x, x)) is None
    assert args_test((app("f", app("g", x)),)) is None
    assert args_test((x, app("f", y, sym("a")))) is not None


_ATOMS = [sym("a"), sym("b"), var("?x"), var("?y")]
_GROUND = [sym("a"), sym("b"), tset([sym("a"), sym("b")])]


def _pattern_args() -> st.SearchStrategy[tuple[Term, ...]]:
    inner = st.sampled_from(_ATOMS)
    arg = st.one_of(
        st.sampled_from(_ATOMS),
        st.lists(inner, min_size=1, max_size=2).map(lambda xs: app("f", *xs)),
    )
    return st.lists(arg, min_size=1, max_size=3).map(tuple)


def _cand_args(n: int) -> st.SearchStrategy[tuple[Term, ...]]:
    ground = st.sampled_from(_GROUND)
    arg = st.one_of(
        ground,
        st.lists(ground, min_size=1, max_size=2).map(lambda xs: app("f", *xs)),
        st.lists(ground, min_size=1, max_size=2).map(lambda xs: app("g", *xs)),
    )
    return st.lists(arg, min_size=n, max_size=n).map(tuple)


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_the_compiled_test_of_a_question_agrees_with_matching(data: st.DataObject) -> None:
    pargs = data.draw(_pattern_args())
    test = args_test(pargs)
    if test is None:
        return
    cargs = data.draw(_cand_args(len(pargs)))
    cand = app("P", *cargs)
    assert test(cargs) == (match_args(pargs, cand, {}) is not None)
