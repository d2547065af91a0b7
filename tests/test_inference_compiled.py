"""Rules compiled when told: goals bind them without unifying, beliefs wake what waits.

A rule's flat conclusions carry a plan (places of constants, of repeated variables, of each
variable) and its linear ones are unified by one walk; an activation of a rule of one
antecedent waits under its antecedent's instance, and the belief wakes it without matching.
What is derived, from what and in which order is what the general path derives; the work is
observed (which functions run), not timed.
"""

from __future__ import annotations

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import sneps.backward as backward
from sneps.backward import Query
from sneps.chaining import Chaining
from sneps.inference import Reasoner
from sneps.matching import canonical, linear, resolve, unify, unify_linear
from sneps.rules import compile_rule
from sneps.terms import App, Term, Variable, app, entail, forall, sym, var

from conftest import calls_of, tell_all


def test_a_backward_chain_wakes_each_rule_by_its_antecedent_without_matching(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    n = 30
    r = tell_all("\n".join(f"all(x)(CmpP{i}(x) => CmpP{i + 1}(x))." for i in range(1, n + 1)))
    a = sym("cmp-chain-a")
    r.tell(app("CmpP1", a))
    matched = calls_of(monkeypatch, Chaining, "_one_triggered")
    assert r.ask(app(f"CmpP{n + 1}", a)) == [app(f"CmpP{n + 1}", a)]
    assert matched == []  # (before: each rule matched its antecedent when it came)
    derived = [p for p in r.kb.derived if str(p).startswith("CmpP")]
    assert derived == [app(f"CmpP{i}", a) for i in range(2, n + 2)]
    assert [j.premises for p in derived for j in r.kb.justifications(p)] == [
        (app(f"CmpP{i}", a),) for i in range(1, n + 1)
    ]


def test_a_question_through_a_nested_conclusion_is_answered_without_unifying(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    r = tell_all("all(x, y)(CmpSucc(x, y) => CmpPlan(cmp-count(x), cmp-count(y))).\n"
              "CmpSucc(cmp-n1, cmp-n2).\nCmpSucc(cmp-n2, cmp-n3).")
    unified = calls_of(monkeypatch, backward, "unify")
    answers = r.ask(app("CmpPlan", app("cmp-count", sym("cmp-n2")), var("?p")))
    assert answers == [
        app("CmpPlan", app("cmp-count", sym("cmp-n2")), app("cmp-count", sym("cmp-n3")))
    ]
    assert unified == []  # (before: unify, then resolve of each variable)


_consts = st.sampled_from([sym("a"), sym("b")])
_rule_vars = [var("x"), var("y"), var("z")]


def _terms(leaves: st.SearchStrategy[Term]) -> st.SearchStrategy[Term]:
    return st.recursive(
        leaves,
        lambda inner: st.builds(
            lambda f, args: app(f, *args), st.sampled_from(["f", "g"]),
            st.lists(inner, min_size=1, max_size=2),
        ),
        max_leaves=5,
    )


_goal_vars = st.sampled_from([var("#0"), var("#1")])
_conclusions = st.builds(
    lambda f, args: app(f, *args),
    st.sampled_from(["Q"]),
    st.lists(_terms(st.one_of(_consts, st.sampled_from(_rule_vars))), min_size=1, max_size=3),
)
_goals = st.builds(
    lambda f, args: app(f, *args),
    st.sampled_from(["Q"]),
    st.lists(_terms(st.one_of(_consts, _goal_vars)), min_size=1, max_size=3),
)  # (of any arity: unify_linear refuses what does not fit)


@given(_conclusions, _goals)
def test_unifying_linear_terms_by_one_walk_agrees_with_unify_and_resolve(
    concl: Term, goal: Term
) -> None:
    if not (linear(concl) and linear(goal)):
        return
    want = tuple(_rule_vars)
    found = unify(concl, goal, {})
    expected = None if found is None else {
        v: value for v in want
        if (value := resolve(v, found)) is not v and value.is_ground
    }
    assert unify_linear(concl, goal, want) == expected


def _activation(rule_term: Term, goal: Term, compiled: bool) -> tuple[object, ...]:
    r = Reasoner()
    r.tell(rule_term)
    (rule,) = r.rules.values()
    if not compiled:
        rule.plans.clear()
        rule.linear.clear()
    q = Query(r)
    goal = canonical(goal)
    subgoals = q._activate(rule, rule.conclusions[0], goal, goal.is_ground)
    return (subgoals, [(b, ant) for _, b, ant in q.pending], dict(q.shapes.get(rule, {})))


@given(_conclusions, st.data())
def test_a_compiled_activation_binds_what_the_general_unification_binds(
    concl: Term, data: st.DataObject
) -> None:
    assert isinstance(concl, App)
    used = [v for v in _rule_vars if v in set(_vars_of(concl))]
    # (a variable repeated in the conclusion can make unify's bindings cyclic, with no
    # occurs check: resolve then runs past the stack; not a goal a rule meets)
    assume(used and linear(concl))
    # a goal of its predicate (the index on conclusions gives only those), ground or not
    leaves = _consts if data.draw(st.booleans()) else st.one_of(_consts, _goal_vars)
    n = len(concl.args)
    goal = app("Q", *data.draw(st.lists(_terms(leaves), min_size=n, max_size=n)))
    rule_term = forall(used, entail([app("R", *used)], [concl]))
    rule = compile_rule(rule_term)
    assert rule is not None and rule.one
    assert _activation(rule_term, goal, True) == _activation(rule_term, goal, False)


def _vars_of(t: Term) -> list[Variable]:
    if isinstance(t, Variable):
        return [t]
    if isinstance(t, App):
        return [v for a in t.args for v in _vars_of(a)]
    return []
