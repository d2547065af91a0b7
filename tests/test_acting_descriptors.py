"""What the executive knows of an act is asked of the reasoner again only when needed.

Its preconditions, effects, goal and plans, and the conditions it tests, are asked again
only when the beliefs they rest on change (issue 17).
"""

from __future__ import annotations

from typing import Any

from sneps.acting.executive import Executive
from sneps.inference import Reasoner
from sneps.snepslog import parse, parse_term
from sneps.terms import App, Term


def _loaded(text: str) -> tuple[Reasoner, list[str]]:
    reasoner = Reasoner()
    for c in parse(text):
        assert c.term is not None
        reasoner.tell(c.term)
    asked: list[str] = []
    ask = reasoner.ask

    def counting(p: Term, infer: bool = True) -> list[Term]:
        asked.append(p.functor if isinstance(p, App) else str(p))
        return ask(p, infer)

    reasoner.ask = counting  # type: ignore[method-assign]
    return reasoner, asked


def test_an_acts_preconditions_are_asked_again_only_when_what_they_rest_on_changes() -> None:
    reasoner, asked = _loaded(
        "Precondition(Work, Ready).\nReady.\n"
        "ActPlan(Shift, snsequence(Work, Work, Work, Work, Work, Work, Work, Work)).")
    ex = Executive(reasoner)
    done: list[Any] = []
    ex.attach("Work", lambda act, _ex: done.append(act))
    ex.perform(parse_term("Shift"))
    assert len(done) == 8
    # The first two questions make the reasoner remember its answer; then it stands.
    assert asked.count("Precondition") <= 2, asked.count("Precondition")
    assert asked.count("Effect") <= 2, asked.count("Effect")
    # What it rests on changes: the next performance sees the new effect at once.
    reasoner.tell(parse_term("Effect(Work, Worked)"))
    ex.perform(parse_term("Work"))
    assert reasoner.kb.believes(parse_term("Worked"))



def test_a_condition_that_a_rule_could_conclude_is_asked_again_only_when_what_it_rests_on_changes() -> None:  # noqa: E501 - the test name is its sentence
    step = "snif(if(Late, say(late)), else(Work))"
    reasoner, asked = _loaded(
        f"Dark => Late.\nActPlan(Shift, snsequence({', '.join([step] * 8)})).")
    ex = Executive(reasoner)
    done: list[Any] = []
    ex.attach("Work", lambda act, _ex: done.append(act))
    ex.perform(parse_term("Shift"))
    assert len(done) == 8
    assert asked.count("Late") <= 2, asked.count("Late")
    reasoner.tell(parse_term("Dark"))
    ex.perform(parse_term("Shift"))
    assert len(done) == 8  # it is late now: every step says so
