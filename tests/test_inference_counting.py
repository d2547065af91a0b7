"""Counting by subgoals (issue 17): what a new number's question costs, observed.

Each goal of the counting agent asks ``ActPlan(count(n5), ?x)`` of a number never asked
about: one rule concludes it from one ``Succ`` belief, and it has one answer. What is made
for it is observed (texts rendered, terms built, functions run), not timed.
"""

from __future__ import annotations

import itertools

import pytest

from sneps.acting.executive import Executive
from sneps.inference import Reasoner
from sneps.terms import Term, app, sym, var

from conftest import tell_all

RULE = "all(x, y)(CtSucc(x, y) => CtPlan(ctc(x), ctc(y)))."
PLANS = "all(x, y)(CtSucc(x, y) => ActPlan(ctc(x), ctc(y)))."


def _numbers(r: Reasoner, prefix: str, n: int) -> list[Term]:
    ns: list[Term] = [sym(f"{prefix}{i}") for i in range(n)]
    for a, b in itertools.pairwise(ns):
        r.tell(app("CtSucc", a, b))
    return ns


def test_a_lone_answer_is_given_without_rendering_its_text_and_several_sorted_by_it() -> None:
    r = tell_all(RULE)
    ns = _numbers(r, "ct-a", 3)
    answer = app("CtPlan", app("ctc", ns[0]), app("ctc", ns[1]))
    assert r.ask(app("CtPlan", app("ctc", ns[0]), var("?x"))) == [answer]
    assert answer._text is None  # (before: rendered for a sort of one)
    r = tell_all("CtQ(ct-b2). CtQ(ct-b10). CtQ(ct-b1).")
    assert [str(a) for a in r.ask(app("CtQ", var("?x")))] == ["CtQ(ct-b1)", "CtQ(ct-b10)",
                                                               "CtQ(ct-b2)"]
    r.tell(app("CtR", sym("ct-c"), sym("ct-b2")))
    r.tell(app("CtR", sym("ct-c"), sym("ct-b1")))
    assert [str(a) for a in r.ask(app("CtR", sym("ct-c"), var("?y")))] == [
        "CtR(ct-c, ct-b1)", "CtR(ct-c, ct-b2)",
    ]


def test_a_question_of_a_predicate_never_negated_builds_no_negation_others_answer_it() -> None:
    r = tell_all(RULE)
    ns = _numbers(r, "ct-d", 3)
    question = app("CtPlan", app("ctc", ns[0]), var("?x"))
    r.ask(question)
    assert ("n", question) not in Term._table  # (before: ~question built, to look it up)
    r = tell_all("~CtN(ct-e1). CtN(ct-e2).")
    assert [str(a) for a in r.ask(app("CtN", var("?x")))] == ["CtN(ct-e2)", "~CtN(ct-e1)"]
    assert [str(a) for a in r.ask(app("CtN", sym("ct-e1")))] == ["~CtN(ct-e1)"]


def test_the_antecedent_of_an_activated_rule_is_built_once(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    r = tell_all(RULE)
    ns = _numbers(r, "ct-f", 6)
    (rule,) = r.rules.values()
    made: list[object] = []
    assert rule.ant_make is not None
    original = rule.ant_make

    def counted(s: dict[object, Term]) -> Term:
        made.append(s)
        return original(s)  # type: ignore[arg-type]

    monkeypatch.setattr(rule, "ant_make", counted)
    for i in range(4):
        assert r.ask(app("CtPlan", app("ctc", ns[i]), var("?x"))) == [
            app("CtPlan", app("ctc", ns[i]), app("ctc", ns[i + 1]))
        ]
    # activated twice (the third and fourth come from the shape's template), fired four
    # times: before, firing built the antecedent of each again
    assert len(made) == 2


def test_an_untraced_plan_renders_no_text_of_its_acts() -> None:
    r = tell_all(PLANS + " ActPlan(ctc(ct-g3), believe(CtDone(ct-g3))).")
    ns = _numbers(r, "ct-g", 4)
    ex = Executive(r)
    ex.perform(app("ctc", ns[0]))
    assert r.kb.believes(app("CtDone", ns[3]))
    assert app("ctc", ns[2])._text is None  # (before: rendered for a trace nobody read)
    texts: list[str] = []
    tr = tell_all(PLANS + " ActPlan(ctc(ct-h2), believe(CtDone(ct-h2))).")
    _numbers(tr, "ct-h", 3)
    traced = Executive(tr, trace=True, emit=lambda rec: texts.append(str(rec.get("text"))))
    traced.perform(app("ctc", sym("ct-h0")))
    assert "plan for ctc(ct-h0): ctc(ct-h1)" in texts
    assert "mental act believe(CtDone(ct-h2))" in texts
