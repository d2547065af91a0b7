"""A derived belief costs less (issue 17): fewer calls, no constant rendered twice.

The first p-do-all decision among 100 acts whose priorities one rule derives, and the
backward chain of 1,000 rules, counted in Python calls (steadier than time); a constant's
text is made when it is built, so the first rendering of the answers renders none.
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Callable
from types import FrameType
from typing import Any

from sneps.acting.executive import Executive
from sneps.inference import Reasoner
from sneps.terms import app, entail, forall, num, string, sym, var

from conftest import tell_all


def _calls(job: Callable[[], object], qualname: str | None = None) -> int:
    """Python calls ``job`` makes (of the function of that qualified name only, when given)."""
    calls = 0

    def count(frame: FrameType, event: str, arg: Any) -> None:
        nonlocal calls
        if event == "call" and (qualname is None or frame.f_code.co_qualname == qualname):
            calls += 1

    sys.setprofile(count)
    try:
        job()
    finally:
        sys.setprofile(None)
    return calls


def _decision(prefix: str) -> tuple[Executive, list[Any]]:
    # (terms are interned for the whole process: each test names acts of its own)
    r = Reasoner()
    tell_all("all(x, y)(Before(x, y) => Holds(p-higher(x, y), NOW)).", r)
    acts = [sym(f"{prefix}{i}") for i in range(100)]
    for a, b in itertools.pairwise(acts):
        r.tell(app("Before", a, b))
    return Executive(r), acts


def test_the_first_decision_among_100_acts_makes_fewer_calls_than_in_the_fifth_session() -> None:
    # 2,973 Python calls on main before these changes
    ex, acts = _decision("Cheap")
    assert _calls(lambda: ex.prioritize(acts)) < 2_600


def test_the_first_decision_renders_no_constant_its_answers_are_made_of() -> None:
    ex, acts = _decision("Unrendered")
    assert _calls(lambda: ex.prioritize(acts), "Constant._render") == 0
    d = ex.prioritize(acts)
    assert d.top == (acts[0],)


def test_a_constant_prints_as_before_when_its_text_is_made_as_it_is_built() -> None:
    assert [str(t) for t in (sym("and"), sym("a b"), sym("x|y"), num("007"), num(2.5),
                             string('say "hi"'), var("?x"))] == [
        "|and|", "|a b|", "|x\\|y|", "7", "2.5", '"say \\"hi\\""', "?x"]


def test_the_backward_chain_of_1000_rules_makes_fewer_calls_than_in_the_fifth_session() -> None:
    # 17,053 Python calls on main before these changes
    x = var("x")
    r = Reasoner()
    for i in range(1, 1_001):
        r.tell(forall([x], entail([app(f"P{i}", x)], [app(f"P{i + 1}", x)])))
    r.tell(app("P1", sym("a")))
    last = app("P1001", sym("a"))
    answers: list[Any] = []
    assert _calls(lambda: answers.extend(r.ask(last))) < 16_500
    assert answers == [last]
