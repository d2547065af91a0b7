"""Activations compiled per shape of question (``sneps.shapes``).

A question asked again with other constants fills in the template of its shape instead of
activating; what is answered, wondered, derived and from what is what activation gives.
The work is observed (which functions run), not timed.
"""

from __future__ import annotations

import itertools

import pytest

import sneps.backward as backward
import sneps.shapes as shapes
from sneps.backward import Query
from sneps.inference import Reasoner
from sneps.snepslog import parse_term
from sneps.terms import Term, app, sym, var

from conftest import calls_of, tell_all


def test_a_question_of_a_shape_asked_twice_is_not_activated_for_a_new_constant(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    r = Reasoner()
    tell_all("all(x, y)(ShcSucc(x, y) => ShcPlan(shc(x), shc(y))).", r)
    ns = [sym(f"shc-n{i}") for i in range(5)]
    for a, b in itertools.pairwise(ns):
        r.tell(app("ShcSucc", a, b))
    x = var("?x")
    for i in (0, 1):
        assert r.ask(app("ShcPlan", app("shc", ns[i]), x)) == [
            app("ShcPlan", app("shc", ns[i]), app("shc", ns[i + 1]))
        ]
    activated = calls_of(monkeypatch, Query, "activate_goal")
    assert r.ask(app("ShcPlan", app("shc", ns[2]), x)) == [
        app("ShcPlan", app("shc", ns[2]), app("shc", ns[3]))
    ]
    assert activated == []  # (before: activated afresh, each number being new)
    (p,) = [p for p in r.kb.derived if p == app("ShcPlan", app("shc", ns[2]), app("shc", ns[3]))]
    assert [j.premises for j in r.kb.justifications(p)] == [(app("ShcSucc", ns[2], ns[3]),)]


KNOWLEDGE = """
all(x, y)(ShSucc(x, y) => ShPlan(shc(x), shc(y))).
all(x)(ShP(x) => ShQ(x)).
ShP(sha) => ShQ(sha).
ShT(sha).
all(x)(ShR(x, x) => ShQ(x)).
all(x, y)(ShPar(x, y) => ShAnc(x, y)).
all(x, y, z)({ShPar(x, y), ShAnc(y, z)} &=> ShAnc(x, z)).
all(x)(andor(1, 1){ShOn(x), ShOff(x)}).
all(x)(ShT(x) => ShP(x)).
ShSucc(s0, s1). ShSucc(s1, s2). ShSucc(s2, s3). ShSucc(s3, s4).
ShP(b1). ShR(c1, c1). ShR(c2, c3). ShT(b4).
ShPar(p0, p1). ShPar(p1, p2). ShPar(p2, p3). ShPar(q0, q1).
ShPar(r0, r1). ShPar(r1, r2). ShPar(r2, r3).
ShOn(l1). ShOff(l2).
all(x)(ShU({x, shu-k}) => ShV(x)). ShU({b1, shu-k}).
all(x)(ShW(x) => ~ShY(shf(x))). ShW(b2).
all(x)(~ShZ(x) => ShZZ(x)). ~ShZ(b1). ~ShZ(b3).
"""

QUESTIONS = [
    "ShPlan(shc(s0), ?x)", "ShPlan(shc(s1), ?x)", "ShPlan(shc(s2), ?x)", "ShPlan(shc(s9), ?x)",
    "ShQ(b1)", "ShQ(b2)", "ShQ(sha)", "ShQ(c1)", "ShQ(c2)", "ShQ(b4)", "ShQ(?w)",
    "ShAnc(p0, ?z)", "ShAnc(q0, ?z)", "ShAnc(r0, ?z)", "ShAnc(p1, ?z)", "ShAnc(p2, p3)",
    "ShAnc(q0, q1)",
    "ShOn(l1)", "ShOn(l2)", "ShOff(l1)", "ShOff(l2)", "ShOn(l3)", "~ShOn(l2)", "~ShOff(l1)",
    "ShR(c1, c1)", "ShR(c2, c2)",
    "ShV(b1)", "ShV(b2)", "ShV(b3)", "ShY(shf(b2))", "ShY(shf(b3))", "~ShY(shf(b2))",
    "ShZZ(b1)", "ShZZ(b2)", "ShZZ(b3)",
]
LATER = "all(x)(ShS(x) => ShQ(x)). ShS(b5). ShS(sha)."
AFTER = ["ShQ(b5)", "ShQ(b6)", "ShQ(sha)", "ShQ(b1)", "ShQ(b7)"]


def _run(monkeypatch: pytest.MonkeyPatch, templates: bool) -> tuple[list[object], int]:
    """Ask every question twice over, rules told in the middle; all that could be seen."""
    with monkeypatch.context() as m:
        if not templates:
            m.setattr(backward, "shape_of", lambda goal: None)
        filled = calls_of(m, backward, "instantiate")
        r = Reasoner()
        wondered: list[Term] = []
        r.on_wonder(wondered.append)
        tell_all(KNOWLEDGE, r)
        seen: list[object] = []
        for text in [*QUESTIONS, *QUESTIONS]:
            seen.append((text, r.ask(parse_term(text)), list(wondered)))
            wondered.clear()
        tell_all(LATER, r)
        for text in [*AFTER, *AFTER, *QUESTIONS]:
            seen.append((text, r.ask(parse_term(text)), list(wondered)))
            wondered.clear()
        seen.append([(p, r.kb.justifications(p), r.kb.support(p)) for p in r.kb.derived])
        return seen, len(filled)


def test_answers_wonders_and_supports_through_templates_are_those_of_activation(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    compiled, filled = _run(monkeypatch, templates=True)
    activated, none = _run(monkeypatch, templates=False)
    assert none == 0
    assert filled > 0  # (the templates served)
    assert compiled == activated


def test_a_constant_a_reached_rule_names_is_not_given_the_template_of_another() -> None:
    r = tell_all("all(x)(ShxP(x) => ShxQ(x)). ShxR(shx-a) => ShxQ(shx-a). ShxR(shx-a). "
                 "ShxP(shx-c2).")
    for name in ("shx-c1", "shx-c2"):
        r.ask(app("ShxQ", sym(name)))
    (known,) = [t for _, t, _ in r._shapes.values() if t is not None]
    assert sym("shx-a") in known.consts
    assert r.ask(app("ShxQ", sym("shx-a"))) == [app("ShxQ", sym("shx-a"))]
    assert r.ask(app("ShxQ", sym("shx-c2"))) == [app("ShxQ", sym("shx-c2"))]


def test_a_repeated_constant_is_a_shape_of_its_own() -> None:
    one = shapes.shape_of(parse_term("ShR(c1, c1)"))
    two = shapes.shape_of(parse_term("ShR(c1, c2)"))
    assert one is not None and two is not None
    assert one[0] != two[0]
    assert one[1] == (sym("c1"),) and two[1] == (sym("c1"), sym("c2"))
