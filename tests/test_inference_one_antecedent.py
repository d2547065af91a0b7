"""A rule of one antecedent fires by matching it, without the general join.

What it derives, and in which order, is what the general path derives; the work it does is
observed (which methods run), not timed. The matcher and the instantiator it uses agree
with :func:`~sneps.matching.match_literal` and :func:`~sneps.walks.substitute` on every
pattern.
"""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sneps.chaining import Chaining
from sneps.keys import literal_key
from sneps.matching import literal_args, match_args, match_literal
from sneps.terms import App, Not, Term, Variable, app, neg, sym, tset, var
from sneps.walks import instantiator, substitute

from conftest import calls_of, tell_all


def test_an_open_question_through_a_rule_of_one_antecedent_joins_nothing(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    r = tell_all("all(x, y)(OneBefore(x, y) => Holds(p-higher(x, y), NOW)).")
    acts = [sym(f"one-act-{i}") for i in range(6)]
    for a, b in itertools.pairwise(acts):
        r.tell(app("OneBefore", a, b))
    joins = calls_of(monkeypatch, Chaining, "_bindings")
    answers = r.ask(app("Holds", app("p-higher", var("?a"), var("?b")), sym("NOW")))
    assert answers == sorted(
        (app("Holds", app("p-higher", a, b), sym("NOW")) for a, b in itertools.pairwise(acts)),
        key=str,
    )
    assert joins == []
    # derived in the order their antecedents were believed, each from its own
    derived = [p for p in r.kb.derived if str(p).startswith("Holds")]
    assert derived == [
        app("Holds", app("p-higher", a, b), sym("NOW")) for a, b in itertools.pairwise(acts)
    ]
    assert [j.premises for p in derived for j in r.kb.justifications(p)] == [
        (app("OneBefore", a, b),) for a, b in itertools.pairwise(acts)
    ]


def test_a_backward_chain_evaluates_no_rule_through_the_general_path(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    n = 30
    r = tell_all("\n".join(f"all(x)(OneP{i}(x) => OneP{i + 1}(x))." for i in range(1, n + 1)))
    a = sym("one-chain-a")
    r.tell(app("OneP1", a))
    evaluations = calls_of(monkeypatch, Chaining, "_evaluate")
    assert r.ask(app(f"OneP{n + 1}", a)) == [app(f"OneP{n + 1}", a)]
    assert evaluations == []  # (before: each rule twice, once before its antecedent came)
    assert [p for p in r.kb.derived] == [app(f"OneP{i}", a) for i in range(2, n + 2)]


def test_a_rule_whose_antecedent_holds_a_set_still_takes_the_general_path() -> None:
    r = tell_all("all(x)(OneMember({x, b}) => OneGot(x)).\nOneMember({a, b}).")
    assert not next(iter(r.rules.values())).one
    assert r.ask(app("OneGot", var("?x"))) == [app("OneGot", sym("a"))]


_consts = st.sampled_from([sym("a"), sym("b"), sym("c")])
_vars = st.sampled_from([var("x"), var("y")])
_sets = st.builds(lambda xs: tset(xs), st.lists(_consts, min_size=2, max_size=3))


def _terms(leaves: st.SearchStrategy[Term]) -> st.SearchStrategy[Term]:
    return st.recursive(
        leaves,
        lambda inner: st.builds(
            lambda f, args: app(f, *args), st.sampled_from(["f", "g"]),
            st.lists(inner, min_size=1, max_size=3),
        ),
        max_leaves=6,
    )


_patterns = st.builds(
    lambda f, args, negated: (neg if negated else (lambda t: t))(app(f, *args)),
    st.sampled_from(["P", "Q"]),
    st.lists(_terms(st.one_of(_consts, _vars, _sets)), min_size=1, max_size=3),
    st.booleans(),
)
@given(_patterns, st.data(), st.sampled_from([{}, {var("z"): sym("a")}]))
def test_matching_argument_by_argument_agrees_with_match_literal(
    pattern: Term, data: st.DataObject, s: dict[Variable, Term]
) -> None:
    pargs = literal_args(pattern)
    assert pargs is not None
    atom = pattern.arg if isinstance(pattern, Not) else pattern
    assert isinstance(atom, App)
    if data.draw(st.booleans()):  # an instance of it (its variables bound to ground terms)
        values = data.draw(st.fixed_dictionaries({v: _terms(st.one_of(_consts, _sets))
                                                  for v in (var("x"), var("y"))}))
        t = substitute(pattern, values)
    else:  # any ground literal of its key
        args = data.draw(st.lists(_terms(st.one_of(_consts, _sets)),
                                  min_size=len(atom.args), max_size=len(atom.args)))
        t = app(atom.functor, *args)
        t = neg(t) if isinstance(pattern, Not) else t
    assert literal_key(t) == literal_key(pattern)
    assert match_args(pargs, t, s) == match_literal(pattern, t, dict(s))


@given(_patterns, st.dictionaries(_vars, _terms(_consts), max_size=2))
def test_an_instantiator_builds_what_substitute_does(
    pattern: Term, s: dict[Variable, Term]
) -> None:
    assert instantiator(pattern)(s) is substitute(pattern, s)


@pytest.mark.parametrize("pattern, t", [
    (app("P", app("f", var("x")), var("x")), app("P", app("f", tset([sym("a"), sym("b")])),
                                                  tset([sym("a"), sym("b")]))),
    (app("P", var("x"), app("f", var("x"))), app("P", tset([sym("a"), sym("b")]),
                                                  app("f", tset([sym("a"), sym("b")])))),
    (neg(app("P", app("g", var("x"), var("y")), var("x"), var("y"))),
     neg(app("P", app("g", tset([sym("a"), sym("b")]), sym("c")), tset([sym("a"), sym("b")]),
             sym("c")))),
])
def test_a_variable_for_a_whole_argument_takes_no_set_another_argument_binds_it_to(
    pattern: Term, t: Term
) -> None:
    # (the case hypothesis found: matched argument by argument, the set bound inside f(x)
    # was let through at the whole argument x)
    pargs = literal_args(pattern)
    assert pargs is not None
    assert match_literal(pattern, t, {}) is None
    assert match_args(pargs, t, {}) is None
    x = var("x")
    bound = {x: tset([sym("a"), sym("b")])}  # (bound before, by another antecedent: it matches)
    assert match_args(pargs, t, bound) == match_literal(pattern, t, dict(bound)) is not None


@pytest.mark.parametrize("rule, fact", [
    ("all(x)(OneSetP(f(x), x) => OneSetQ(x)).", "OneSetP(f({a, b}), {a, b})."),
    ("all(x)(OneSetP(x, f(x)) => OneSetQ(x)).", "OneSetP({a, b}, f({a, b}))."),
])
def test_a_rule_of_one_antecedent_binds_no_set_to_a_whole_argument_in_either_order(
    rule: str, fact: str
) -> None:
    for text in (f"{rule}\n{fact}", f"{fact}\n{rule}"):
        r = tell_all(text)
        assert r.ask(app("OneSetQ", var("?x"))) == []
        assert not [p for p in r.kb.derived if str(p).startswith("OneSetQ")]
