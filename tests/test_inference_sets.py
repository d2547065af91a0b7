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
