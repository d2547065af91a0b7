"""Remembered answers and activations are never stale.

Every change that could alter an answer is seen, whatever the predicate, the head of the first
argument or the rules.
"""

from __future__ import annotations

from sneps.inference import Reasoner
from sneps.kb import change_keys, dependency_key
from sneps.snepslog import parse_term


def t(text: str):
    return parse_term(text)


def answers(r: Reasoner, q: str) -> list[str]:
    return [str(a) for a in r.ask(t(q))]


def test_an_answer_about_one_head_is_recomputed_when_a_literal_with_that_head_changes() -> None:
    r = Reasoner()
    r.tell(t("Motor-fault => Holds(abandon(everything), NOW)"))
    r.tell(t("Battery-low => Holds(p-higher(Recharge, Search), NOW)"))
    assert answers(r, "Holds(abandon(?a), NOW)") == []
    r.tell(t("Battery-low"), forward=True)  # changes Holds(p-higher(...)), not abandon
    assert answers(r, "Holds(abandon(?a), NOW)") == []
    r.tell(t("Motor-fault"))  # no forward inference: only a new question finds it
    assert answers(r, "Holds(abandon(?a), NOW)") == ["Holds(abandon(everything), NOW)"]
    r.untell(t("Motor-fault"))
    assert answers(r, "Holds(abandon(?a), NOW)") == []


def test_a_question_no_rule_concludes_sees_every_new_and_withdrawn_fact() -> None:
    r = Reasoner()
    r.tell(t("Goal(Search, Near(UXO))"))
    assert answers(r, "Goal(Search, ?g)") == ["Goal(Search, Near(UXO))"]
    r.tell(t("Goal(Search, Found(UXO))"))
    assert answers(r, "Goal(Search, ?g)") == ["Goal(Search, Found(UXO))", "Goal(Search, Near(UXO))"]
    r.untell(t("Goal(Search, Near(UXO))"))
    assert answers(r, "Goal(Search, ?g)") == ["Goal(Search, Found(UXO))"]
    r.tell(t("~Goal(Drop, Near(UXO))"))
    assert answers(r, "Goal(Drop, ?g)") == ["~Goal(Drop, Near(UXO))"]


def test_a_rule_that_comes_after_a_question_is_used_when_it_is_asked_again() -> None:
    r = Reasoner()
    r.tell(t("In(Z1)"))
    r.tell(t("Role(Z1, field)"))
    assert answers(r, "At(field)") == []  # no rule concludes At yet
    r.tell(t("all(z, r)({Role(z, r), In(z)} &=> At(r))"))
    assert answers(r, "At(field)") == ["At(field)"]
    r.untell(t("In(Z1)"))
    r.tell(t("In(Z2)"))
    assert answers(r, "At(field)") == []
    r.tell(t("Role(Z2, field)"))
    assert answers(r, "At(field)") == ["At(field)"]


def test_a_withdrawn_rule_is_no_longer_used_by_a_remembered_activation() -> None:
    r = Reasoner()
    rule = t("all(x)(Man(x) => Mortal(x))")
    r.tell(rule)
    r.tell(t("Man(Socrates)"))
    assert answers(r, "Mortal(Socrates)") == ["Mortal(Socrates)"]
    r.untell(rule)
    assert answers(r, "Mortal(Socrates)") == []
    r.tell(t("all(x)(Greek(x) => Mortal(x))"))
    r.tell(t("Greek(Socrates)"))
    assert answers(r, "Mortal(Socrates)") == ["Mortal(Socrates)"]


def test_a_set_in_first_place_counts_as_a_change_of_each_member() -> None:
    assert change_keys(t("P({a, b(c)}, d)")) == (("P", "2"), ("P", "2", "a"), ("P", "2", "b"))
    assert dependency_key(t("P({a, b}, ?x)")) == ("P", "2")
    assert dependency_key(t("~P(a, ?x)")) == ("P", "2", "a")
    assert dependency_key(t("P(?x, a)")) == ("P", "2")
    r = Reasoner()
    assert answers(r, "P(a, ?x)") == []
    r.tell(t("P({a, b}, d)"))
    assert answers(r, "P(a, ?x)") == ["P(a, d)"]
