"""A derived literal is indexed by its argument in a place once a question asks by that place.

Most predicates that only rules conclude are never asked about with a ground argument:
each derived belief of theirs costs no place index. A question that does ask builds the
index of that place from the beliefs in the order they came, and keeps it up to date from
then on. A told literal's key is indexed by every place (told facts are asked about by
their arguments).
"""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from sneps.kb import Justification, KnowledgeBase
from sneps.terms import App, Not, Term, Variable, app, neg, sym, var


def _derived_links(kb: KnowledgeBase, n: int, last: Term | None = None) -> None:
    rule = sym("rule")
    kb.assert_hypothesis(rule)
    for i in range(n):
        why = Justification(rule, (rule,))
        kb.add_derived(app("Link", sym(f"n{i}"), last or sym(f"n{i + 1}")), why)


def test_derived_literals_never_asked_about_by_a_place_are_not_indexed_by_arguments() -> None:
    kb = KnowledgeBase()
    _derived_links(kb, 50)
    assert list(kb.candidates(app("Link", var("?x"), var("?y"))))
    assert not kb._by_arg


def test_a_question_with_a_ground_argument_indexes_that_place_only() -> None:
    kb = KnowledgeBase()
    _derived_links(kb, 5, sym("end"))
    found = kb.candidates(app("Link", var("?x"), sym("end")))
    assert [str(p) for p in found] == [f"Link(n{i}, end)" for i in range(5)]
    assert {place[1] for place in kb._by_arg} == {1}
    kb.assert_hypothesis(app("Link", sym("told"), sym("end")))  # (every place, from now on)
    assert {place[1] for place in kb._by_arg} == {0, 1}
    assert [str(p) for p in kb.candidates(app("Link", sym("n3"), var("?y")))] == [
        "Link(n3, end)"]


_NAMES = [sym(n) for n in ("a", "b", "c")]
_LITERALS = [app("R", x, y) for x in _NAMES for y in _NAMES]
_LITERALS += [neg(p) for p in _LITERALS[:3]]
_QUESTIONS = [app("R", x, var("?y")) for x in _NAMES] + [app("R", var("?x"), y) for y in _NAMES]
_QUESTIONS += [neg(q) for q in _QUESTIONS]
_ops = st.lists(
    st.one_of(
        st.tuples(st.sampled_from(["tell", "untell"]), st.sampled_from(_LITERALS)),
        st.tuples(st.just("ask"), st.sampled_from(_QUESTIONS)),
    ),
    max_size=40,
)


@settings(max_examples=300, deadline=None)
@given(_ops)
def test_the_candidates_of_a_place_are_the_beliefs_with_that_argument_in_the_order_they_came(
    ops: list[tuple[str, Term]],
) -> None:
    # The positive literals are derived (each from a told rule of its own, withdrawn with
    # it: places indexed when asked), the negated ones told (every place indexed).
    kb = KnowledgeBase()
    came: list[Term] = []  # the believed literals, in the order they came
    for op, p in ops:
        rule = sym(f"rule-for-{p}")
        if op == "tell":
            if p not in came:
                came.append(p)
            if isinstance(p, Not):
                kb.assert_hypothesis(p)
            else:
                kb.assert_hypothesis(rule)
                kb.add_derived(p, Justification(rule, (rule,)))
        elif op == "untell":
            if p in came:
                came.remove(p)
            kb.unassert(p if isinstance(p, Not) else rule)
        else:
            want = [c for c in came if _instance(p, c)]
            assert list(kb.candidates(p)) == want


def _instance(question: Term, c: Term) -> bool:
    if isinstance(question, Not) != isinstance(c, Not):
        return False
    q = question.arg if isinstance(question, Not) else question
    a = c.arg if isinstance(c, Not) else c
    assert isinstance(q, App) and isinstance(a, App)
    return all(isinstance(x, Variable) or x is y for x, y in zip(q.args, a.args, strict=True))
