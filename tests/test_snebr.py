"""Supports, contexts and belief revision (SNeBR), as SNePS 2.8's manual describes them."""

from __future__ import annotations

import pytest

from sneps.inference import Reasoner
from sneps.kb import DEFAULT_CONTEXT, KnowledgeBase
from sneps.snebr import BeliefRevision, Choice
from sneps.snepslog import parse_term
from sneps.terms import Term


def t(text: str) -> Term:
    return parse_term(text)


def told(r: Reasoner, *texts: str, forward: bool = True) -> None:
    for text in texts:
        r.tell(t(text), forward=forward)


def sets(kb: KnowledgeBase, text: str) -> list[tuple[str, set[str]]]:
    return [(tag, {str(h) for h in s}) for tag, s in kb.origin_sets(t(text))]


# --------------------------------------------------------------------------- supports


def test_a_told_wff_has_the_hyp_support_of_itself() -> None:
    r = Reasoner()
    told(r, "P(a)")
    assert sets(r.kb, "P(a)") == [("hyp", {"P(a)"})]


def test_a_derived_belief_rests_on_the_union_of_what_derived_it() -> None:
    r = Reasoner()
    told(r, "all(x)(P(x) => Q(x))", "all(x)(Q(x) => R(x))", "P(a)")
    assert sets(r.kb, "R(a)") == [
        ("der", {"all(x)(P(x) => Q(x))", "all(x)(Q(x) => R(x))", "P(a)"})
    ]


def test_a_belief_derived_two_ways_has_two_origin_sets() -> None:
    r = Reasoner()
    told(r, "all(x)(P(x) => R(x))", "all(x)(Q(x) => R(x))", "P(a)", "Q(a)")
    got = sorted(sorted(s) for _, s in sets(r.kb, "R(a)"))
    assert got == [["P(a)", "all(x)(P(x) => R(x))"], ["Q(a)", "all(x)(Q(x) => R(x))"]]


def test_a_new_derivation_of_a_premise_reaches_what_was_derived_from_it() -> None:
    r = Reasoner()
    told(r, "all(x)(P(x) => Q(x))", "all(x)(Q(x) => R(x))", "P(a)")
    told(r, "Q(a)")  # Q(a) is now a hypothesis too: R(a) rests on it alone with the rule
    got = sorted(sorted(s) for _, s in sets(r.kb, "R(a)"))
    assert ["Q(a)", "all(x)(Q(x) => R(x))"] in got


# --------------------------------------------------------------------------- contexts


def test_switching_context_filters_beliefs_by_their_origin_sets_without_deriving() -> None:
    r = Reasoner()
    kb = r.kb
    told(r, "all(x)(P(x) => Q(x))", "P(a)")
    assert kb.believes(t("Q(a)"))
    kb.define_context("bare", [t("all(x)(P(x) => Q(x))")])
    kb.set_context("bare")
    assert not kb.believes(t("Q(a)")) and not kb.believes(t("P(a)"))
    assert list(kb.candidates(t("Q(?x)"))) == []
    kb.set_context(DEFAULT_CONTEXT)
    assert kb.believes(t("Q(a)"))
    assert sets(kb, "Q(a)")[0][0] == "der"


def test_a_wff_told_goes_into_the_current_context_only() -> None:
    r = Reasoner()
    kb = r.kb
    kb.define_context("other")
    kb.set_context("other")
    told(r, "P(a)")
    kb.set_context(DEFAULT_CONTEXT)
    assert not kb.believes(t("P(a)"))
    assert t("P(a)") in kb.contexts["other"]


def test_removing_a_hypothesis_from_the_context_withdraws_what_rests_on_it() -> None:
    r = Reasoner()
    kb = r.kb
    told(r, "all(x)(P(x) => Q(x))", "all(x)(Q(x) => R(x))", "P(a)")
    gone = kb.remove_from_context(DEFAULT_CONTEXT, [t("P(a)")])
    assert {str(g) for g in gone} == {"P(a)", "Q(a)", "R(a)"}
    kb.add_to_context(DEFAULT_CONTEXT, [t("P(a)")])
    assert kb.believes(t("R(a)"))  # held again, without inference


# --------------------------------------------------------------------------- SNeBR


def revising(r: Reasoner, **kw: object) -> BeliefRevision:
    return BeliefRevision(r.kb, holds=r.holds, ask=r.ask, mode="auto", tie_mode="auto", **kw)  # type: ignore[arg-type]


def test_a_told_contradiction_of_a_derived_belief_is_recognised_with_both_sides_supports() -> None:
    r = Reasoner()
    br = revising(r)
    told(r, "all(x)(Pirate(x) => ~Educated(x))", "Pirate(bb)", "Educated(bb)")
    (c,) = br.contradictions()
    assert str(c.proposition) == "Educated(bb)" and str(c.against) == "~Educated(bb)"
    assert [{str(h) for h in ng} for ng in c.nogoods] == [
        {"all(x)(Pirate(x) => ~Educated(x))", "Pirate(bb)", "Educated(bb)"}
    ]


def test_auto_revision_removes_one_culprit_with_what_rests_on_it_and_believes_its_negation(
) -> None:
    r = Reasoner()
    br = revising(r)
    told(r, "all(x)(Pirate(x) => ~Educated(x))", "Pirate(bb)", "Educated(bb)")
    (rev,) = br.settle()
    assert [str(c) for c in rev.culprits] == ["all(x)(Pirate(x) => ~Educated(x))"]  # first told
    assert "~Educated(bb)" in {str(w) for w in rev.withdrawn}
    assert not (r.kb.believes(t("Educated(bb)")) and r.kb.believes(t("~Educated(bb)")))
    n = t("~all(x)(Pirate(x) => ~Educated(x))")
    assert r.kb.believes(n)
    assert sets(r.kb, str(n)) == [("ext", {"Pirate(bb)", "Educated(bb)"})]


def test_a_proposition_told_against_a_nor_of_it_is_a_contradiction_revised() -> None:
    # The manual: SNeBR recognises a contradiction when p and nor{p, ...} are asserted, in
    # either order (no inference needed to meet ~p).
    for order in (
        ("nor{Icy(road), Wet(road)}", "Wet(road)"),
        ("Wet(road)", "nor{Icy(road), Wet(road)}"),
    ):
        r = Reasoner()
        br = revising(r)
        told(r, *order, forward=False)
        (c,) = br.contradictions()
        assert {str(c.proposition), str(c.against)} == set(order)
        assert c.nogoods == ((t(order[0]), t(order[1])),)
        (rev,) = br.settle()
        assert [str(x) for x in rev.culprits] == [order[0]]  # (a tie: the first told)
        assert not r.kb.believes(t(order[0])) and r.kb.believes(t(order[1]))
        assert sets(r.kb, f"~{order[0]}") == [("ext", {order[1]})]


def test_the_explicit_order_removes_what_is_said_to_be_less_entrenched() -> None:
    r = Reasoner()
    br = revising(r, order="explicit")
    rule = "all(x)(Pirate(x) => ~Educated(x))"
    told(r, rule, "Pirate(bb)", f"IsLessEntrenched(Pirate(bb), {rule})",
         "IsLessEntrenched(Pirate(bb), Educated(bb))", "Educated(bb)")
    (rev,) = br.settle()
    assert [str(c) for c in rev.culprits] == ["Pirate(bb)"]
    assert r.kb.believes(t(rule)) and r.kb.believes(t("Educated(bb)"))


def test_the_explicit_order_asks_what_each_possible_culprit_is_less_entrenched_than() -> None:
    # As SNePS 2.8 does, each possible culprit h is asked about (IsLessEntrenched(h, ?x)), by
    # inference, and what that derives stays believed (here: the culprit, the rule, is less
    # entrenched than Sailor(bb) too, which is no possible culprit).
    r = Reasoner()
    asked: list[str] = []

    def ask(p: Term) -> list[Term]:
        asked.append(str(p))
        return r.ask(p)

    br = BeliefRevision(
        r.kb, holds=r.holds, ask=ask, mode="auto", tie_mode="auto", order="explicit"
    )
    trans = (
        "all(x, y, z)({IsLessEntrenched(x, y), IsLessEntrenched(y, z)} &=> IsLessEntrenched(x, z))"
    )
    rule = "all(x)(Pirate(x) => ~Educated(x))"
    told(r, trans, forward=False)
    told(r, rule, "Pirate(bb)")
    told(r, f"IsLessEntrenched({rule}, Pirate(bb))", "IsLessEntrenched(Pirate(bb), Educated(bb))",
         "IsLessEntrenched(Pirate(bb), Sailor(bb))", forward=False)
    told(r, "Educated(bb)")
    (rev,) = br.settle()
    assert [str(c) for c in rev.culprits] == [rule]
    assert asked == [f"IsLessEntrenched({h}, ?x)" for h in (rule, "Pirate(bb)", "Educated(bb)")]
    derived = t(f"IsLessEntrenched({rule}, Sailor(bb))")
    assert r.kb.believes(derived) and not r.kb.is_hypothesis(derived)


def test_the_fluent_order_removes_a_fluent_first() -> None:
    r = Reasoner()
    br = revising(r, order="fluent")
    br.fluents = {"At"}
    told(r, "all(x)(At(x) => ~Home(x))", "At(me)", "Home(me)")
    (rev,) = br.settle()
    assert [str(c) for c in rev.culprits] == ["At(me)"]


def test_the_source_order_keeps_what_the_better_source_says() -> None:
    r = Reasoner()
    br = revising(r, order="source")
    told(r, "Wet(road)", "~Wet(road)", forward=False)
    told(r, "HasSource(Wet(road), radio)", "HasSource(~Wet(road), eyes)",
         "IsBetterSource(eyes, radio)")
    (rev,) = br.settle()
    assert [str(c) for c in rev.culprits] == ["Wet(road)"]


def test_one_culprit_is_chosen_in_each_minimal_inconsistent_set() -> None:
    r = Reasoner()
    br = revising(r)
    told(r, "all(x)(Pirate(x) => ~Educated(x))", "all(x)(Criminal(x) => ~Educated(x))",
         "Pirate(bb)", "Criminal(bb)", "Educated(bb)")
    (rev,) = br.settle()
    assert len(rev.culprits) == 2
    assert not r.kb.believes(t("~Educated(bb)")) or not r.kb.believes(t("Educated(bb)"))


def test_a_tie_in_manual_tie_mode_is_broken_by_the_user() -> None:
    r = Reasoner()
    asked: list[Choice] = []

    def choose(c: Choice) -> str:
        asked.append(c)
        return "3"

    br = BeliefRevision(r.kb, holds=r.holds, choose=choose, mode="auto", tie_mode="manual")
    told(r, "all(x)(Pirate(x) => ~Educated(x))", "Pirate(bb)", "Educated(bb)")
    (rev,) = br.settle()
    assert asked[0].kind == "culprit" and len(asked[0].candidates) == 3
    assert rev.culprits == [asked[0].candidates[2]]


def test_manual_mode_asks_what_to_do_and_continue_keeps_both() -> None:
    r = Reasoner()
    br = BeliefRevision(r.kb, choose=lambda c: "c", mode="manual")
    told(r, "P", "~P", forward=False)
    (rev,) = br.settle()
    assert rev.how == "continue" and r.kb.believes(t("P")) and r.kb.believes(t("~P"))
    assert br.settle() == []


def test_manual_mode_discard_takes_the_new_assertion_back() -> None:
    r = Reasoner()
    br = BeliefRevision(r.kb, choose=lambda c: "d", mode="manual")
    told(r, "P", "~P", forward=False)
    (rev,) = br.settle()
    assert rev.how == "discard" and r.kb.believes(t("P")) and not r.kb.believes(t("~P"))


def test_manual_mode_with_nobody_to_ask_revises_automatically() -> None:
    r = Reasoner()
    br = BeliefRevision(r.kb, choose=lambda c: None, mode="manual", tie_mode="manual")
    told(r, "P", "~P", forward=False)
    (rev,) = br.settle()
    assert rev.how == "auto" and [str(c) for c in rev.culprits] == ["P"]


# Slow: ten thousand hypotheses told and revised.
@pytest.mark.slow
def test_culprit_found_among_ten_thousand_hypotheses() -> None:
    r = Reasoner()
    br = revising(r)
    for i in range(10_000):
        r.kb.assert_hypothesis(t(f"F(a{i})"))
    told(r, "all(x)(F(x) => G(x))", "~G(a5000)")
    (rev,) = br.settle()
    assert len(rev.culprits) == 1
    assert not (r.kb.believes(t("G(a5000)")) and r.kb.believes(t("~G(a5000)")))


def test_a_culprit_candidate_lists_the_beliefs_it_supports() -> None:
    # The manual's assisted revision lists, with each possible culprit, every proposition
    # it supports (itself first).
    r = Reasoner()
    told(r, "all(x)(Pirate(x) => ~Educated(x))", "and{Pirate(bb), Criminal(bb)}")
    assert [str(p) for p in r.kb.supported_by(t("and{Pirate(bb), Criminal(bb)}"))] == [
        "and{Criminal(bb), Pirate(bb)}", "Criminal(bb)", "Pirate(bb)", "~Educated(bb)",
    ]
    assert [str(p) for p in r.kb.supported_by(t("all(x)(Pirate(x) => ~Educated(x))"))] == [
        "all(x)(Pirate(x) => ~Educated(x))", "~Educated(bb)",
    ]
    assert r.kb.supported_by(t("~Educated(bb)")) == []  # (no hypothesis)


def test_a_proposition_believed_with_priority_is_more_entrenched_than_any_other_culprit() -> None:
    # Prioritized belief revision (the believe act): p is more entrenched than any other
    # possible culprit, though the ordering says it is less entrenched.
    r = Reasoner()
    br = revising(r, order="explicit")
    told(r, "Wet(road)", "IsLessEntrenched(~Wet(road), Wet(road))")
    br.prioritize(t("~Wet(road)"))
    told(r, "~Wet(road)")
    (rev,) = br.settle()
    assert [str(c) for c in rev.culprits] == ["Wet(road)"]
    assert r.kb.believes(t("~Wet(road)"))
    assert not br.prioritized  # for that revision only: the ordering decides the next
    told(r, "Wet(road)")
    (rev,) = br.settle()
    assert [str(c) for c in rev.culprits] == ["~Wet(road)"]


def test_a_context_within_a_known_nogood_is_known_to_be_contradictory() -> None:
    r = Reasoner()
    br = revising(r)
    told(r, "all(x)(Pirate(x) => ~Educated(x))", "Pirate(bb)", "Educated(bb)")
    assert br.known_nogoods() == []
    (_rev,) = br.settle()
    (ng,) = br.nogoods
    assert br.known_nogoods() == []  # the culprit left the context
    assert br.known_nogoods(ng | {t("Sailor(bb)")}) == [ng]


def test_watching_for_contradictions_builds_no_negation_of_what_is_believed() -> None:
    from sneps.terms import built_complement

    r = Reasoner(KnowledgeBase())
    BeliefRevision(r.kb, holds=r.holds, ask=r.ask, mode="auto", tie_mode="auto")
    told(r, "Unusual(Zebedee, 17)", "all(x)(Unusual(x, 17) => Rare(x))")
    assert built_complement(t("Rare(Zebedee)")) is None
    assert built_complement(t("Unusual(Zebedee, 17)")) is None


def test_a_culprit_whose_negation_is_told_gives_that_negation_no_extended_support() -> None:
    r = Reasoner(KnowledgeBase())
    br = revising(r)
    told(r, "Hot(now)", "~Hot(now)")
    br.settle()
    assert not r.kb.believes(t("Hot(now)"))
    assert sets(r.kb, "~Hot(now)") == [("hyp", {"~Hot(now)"})]
