"""Unification refuses a binding that would make the bindings cyclic (the occurs check).

What it returns is a unifier: both sides, the bindings followed all the way down, are the
same term.
"""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from sneps.inference import Reasoner
from sneps.matching import resolve, unify
from sneps.snepslog import parse
from sneps.terms import Term, app, sym, var


def test_a_rule_conclusion_whose_unifier_with_the_goal_would_be_cyclic_is_not_relevant() -> None:
    y, g = var("y"), var("#1")
    conclusion = app("Q", app("f", y, y), app("f", y, y))
    goal = app("Q", g, app("f", g, g))
    assert unify(conclusion, goal, {}) is None
    assert unify(goal, conclusion, {}) is None
    assert unify(var("x"), app("f", sym("a"), var("x")), {}) is None
    assert unify(app("f", var("x"), var("z")), app("f", var("z"), app("g", var("x"))), {}) is None
    # (but a variable still unifies with itself, and with a term it does not occur in)
    x, z = var("x"), var("z")
    assert unify(x, x, {}) == {}
    assert unify(x, z, {z: x}) == {z: x}  # (z is x already: nothing to bind)
    assert unify(app("f", x, z), app("f", z, app("g", sym("a"))), {}) is not None


def test_asking_a_goal_that_unifies_with_a_conclusion_only_cyclically_answers_nothing() -> None:
    r = Reasoner()
    for c in parse("all(y)(R(y) => Q(f(y, y), f(y, y))).\nR(a)."):
        assert c.term is not None
        r.tell(c.term)
    # (before: the cyclic bindings sent resolve past Python's stack)
    assert r.ask(app("Q", var("z"), app("f", var("z"), var("z")))) == []
    assert r.ask(app("Q", var("z"), var("w"))) == [
        app("Q", app("f", sym("a"), sym("a")), app("f", sym("a"), sym("a")))
    ]


_leaves = st.sampled_from([sym("a"), sym("b"), var("x"), var("y"), var("#0"), var("#1")])
_terms: st.SearchStrategy[Term] = st.recursive(
    _leaves,
    lambda inner: st.builds(lambda f, args: app(f, *args), st.sampled_from(["f", "g"]),
                            st.lists(inner, min_size=1, max_size=3)),
    max_leaves=8,
)


@given(_terms, _terms)
def test_what_unify_gives_makes_both_sides_the_same_term(a: Term, b: Term) -> None:
    s = unify(a, b, {})
    if s is not None:
        assert resolve(a, s) is resolve(b, s)
