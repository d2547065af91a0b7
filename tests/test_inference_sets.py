"""Set-valued arguments matched by subsets, with the Unique Variable Binding Rule.

SNePS 2.8 manual, Rules of Inference: Reduction Inference.
"""

from __future__ import annotations

from sneps.matching import match_subsets
from sneps.terms import app, sym, tset, var

from conftest import Runner


def test_a_set_of_variables_matches_each_ordered_pair_of_distinct_members(kb: Runner) -> None:
    kb("Siblings({ann, ben, cy}). all(s1, s2)(Siblings({s1, s2}) => Knows(s1, s2)).")
    assert kb.ask("Knows(?x, ?y)?") == [
        "Knows(ann, ben)",
        "Knows(ann, cy)",
        "Knows(ben, ann)",
        "Knows(ben, cy)",
        "Knows(cy, ann)",
        "Knows(cy, ben)",
    ]
    assert kb.ask("Knows(ann, ann)?") == []


def test_a_set_pattern_with_a_constant_matches_only_sets_holding_it(kb: Runner) -> None:
    kb("Team({ann, ben, cy}). Team({dee, eve}). all(x)(Team({ann, x}) => Teammate(x)).")
    assert kb.ask("Teammate(?who)?") == ["Teammate(ben)", "Teammate(cy)"]


def test_a_set_pattern_larger_than_the_set_matches_nothing() -> None:
    b1, b2, b3 = var("b1"), var("b2"), var("b3")
    fact = app("Team", tset([sym("a"), sym("b")]))
    assert list(match_subsets(app("Team", tset([b1, b2, b3])), fact, {})) == []
    assert len(list(match_subsets(app("Team", tset([b1, b2])), fact, {}))) == 2


def test_a_set_pattern_fires_on_forward_inference(kb: Runner) -> None:
    kb("all(s1, s2)(Siblings({s1, s2}) => Knows(s1, s2)).")
    kb("Siblings({ann, ben})!")
    assert kb.ask("Knows(?x, ?y)??") == ["Knows(ann, ben)", "Knows(ben, ann)"]


def test_a_question_about_a_subset_of_a_believed_set_is_answered(kb: Runner) -> None:
    kb("Team({ann, ben, cy}).")
    assert kb.ask("Team({ann, cy})?") == ["Team({ann, cy})"]
    assert kb.ask("Team({ann, dee})?") == []
    assert kb.ask("Team({ann, ?x})?") == ["Team({ann, ben})", "Team({ann, cy})"]



def listed(kb: Runner) -> list[str]:
    return next(r for r in kb("list-asserted-wffs") if r.type == "listing").wffs or []


def test_a_told_set_argument_is_one_belief_until_its_members_are_asked_for(kb: Runner) -> None:
    # SNePS 2.8 keeps P({a, b}) as one wff and derives P(a) by reduction inference when
    # asked: before the question, the listing holds the one wff; after it, the members too.
    kb("Person({Stu, Bill}).")
    assert listed(kb) == ["Person({Bill, Stu})"]
    assert kb.ask("Person(Stu)?") == ["Person(Stu)"]
    assert listed(kb) == ["Person({Bill, Stu})", "Person(Stu)"]
    assert kb.ask("Person(?who)?") == ["Person(Bill)", "Person(Stu)"]


def test_a_rule_and_an_act_find_the_members_of_a_told_set_when_they_need_them(kb: Runner) -> None:
    kb("Dark({kitchen, office}). all(r)(Dark(r) => Lamp(r)).")
    assert "Dark(kitchen)" not in listed(kb)
    assert kb.ask("Lamp(?r)?") == ["Lamp(kitchen)", "Lamp(office)"]
    assert "Dark(kitchen)" in listed(kb)
    kb("Light({hall, den}).")
    records = kb('perform withall(?r, Light(?r), say("lit", ?r), say("none"))')
    said = [r.text for r in records if r.type == "say"]
    assert sorted(said) == ["lit den", "lit hall"]


def test_forward_inference_from_a_set_argument_derives_its_members(kb: Runner) -> None:
    kb("all(x)(Person(x) => Mortal(x)).")
    kb("Person({Stu, Bill})!")
    assert kb.ask("Mortal(?x)??") == ["Mortal(Bill)", "Mortal(Stu)"]
    kb("clear-infer")
    assert listed(kb) == ["all(x)(Person(x) => Mortal(x))", "Person({Bill, Stu})"]
    assert kb.ask("Mortal(Stu)?") == ["Mortal(Stu)"]
