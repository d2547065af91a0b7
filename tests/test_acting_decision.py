"""Deciding what to do first: priorities over every act, with and without a condition."""

from __future__ import annotations

from conftest import Runner, says


def test_a_rule_that_ranks_an_act_over_every_act_orders_p_do_all(kb: Runner) -> None:
    kb('all(a)(Holds(p-higher(say("zz first"), a), NOW)).')
    assert says(kb, 'perform p-do-all({say("b"), say("zz first"), say("a")})')[0] == "zz first"
    kb('all(a)(Holds(p-higher(a, say("a last")), NOW)).')
    assert says(kb, 'perform p-do-all({say("a last"), say("c"), say("b")})')[-1] == "a last"


def test_a_conditional_priority_over_every_act_holds_when_its_condition_does(kb: Runner) -> None:
    kb('ActPlan(fight-fire, say("fighting fire")). ActPlan(eat, say("eating")).'
       " all(x)(Emergency => Holds(p-higher(fight-fire, x), NOW)).")
    assert says(kb, "perform p-do-all({eat, fight-fire})")[0] in ("eating", "fighting fire")
    kb("Emergency.")
    for _ in range(3):
        assert says(kb, "perform p-do-all({eat, fight-fire})") == ["fighting fire", "eating"]
    assert not kb.warnings()  # fight-fire over fight-fire is no cycle


def test_a_priority_that_a_condition_closes_in_a_cycle_is_found_with_the_condition() -> None:
    from sneps.acting.priority import closing_cycle, rankings
    from sneps.snepslog import parse_term

    known = [r for t in ("Holds(p-higher(Recharge, Search), NOW)",
                         "all(a)({Urgent(a), Armed} &=> Holds(p-higher(Hide, a), NOW))")
             for r in rankings(parse_term(t))]
    cycle = closing_cycle(
        rankings(parse_term("Low => Holds(p-higher(Search, Recharge), NOW)")), known
    )
    assert cycle is not None
    assert [(str(r.higher), str(r.lower)) for r in cycle] == [
        ("Search", "Recharge"),
        ("Recharge", "Search"),
    ]
    assert cycle[0].conditions == (parse_term("Low"),)
    # Through a rule with a variable: hiding over searching when searching is urgent.
    cycle = closing_cycle(rankings(parse_term("Holds(p-higher(Search, Hide), NOW)")), known)
    assert cycle is not None and [str(c) for c in cycle[-1].conditions] == [
        "Armed",
        "Urgent(Search)",
    ]


def test_a_cycle_whose_conditions_cannot_hold_together_is_no_cycle() -> None:
    from sneps.acting.priority import closing_cycle, rankings
    from sneps.snepslog import parse_term

    known = rankings(parse_term("At(dock) => Holds(p-higher(Drop, Recharge), NOW)"))
    told = rankings(parse_term("~At(dock) => Holds(p-higher(Recharge, Drop), NOW)"))
    assert closing_cycle(told, known) is None
    assert closing_cycle(rankings(parse_term("Holds(p-higher(Recharge, Drop), NOW)")), known)
    # p-higher(a, anything) is over every act but those said to be above it: no cycle.
    anything = rankings(parse_term("all(a)(Urgent(a) => Holds(p-higher(a, anything), NOW))"))
    assert (
        closing_cycle(rankings(parse_term("Holds(p-higher(Drop, Recharge), NOW)")), anything)
        is None
    )


def test_of_acts_tied_in_a_cycle_that_need_one_modality_the_one_kept_goes_first() -> None:
    from sneps.acting.priority import decide
    from sneps.snepslog import parse_term

    a, b = parse_term("Goto(Z3)"), parse_term("Turn-to(Z1)")
    higher = [(a, b), (b, a)]
    d = decide([b, a], higher)
    assert set(d.top) == {a, b} and d.cycles  # equal: both would start, and race
    d = decide([b, a], higher, contend=[(a, b)])  # the first tie: the first takes it
    assert set(d.top) == {a, b} and d.chosen == (b,)
    d = decide([b, a], higher, contend=[(a, b)], kept=[a])
    assert d.top == (a,) and d.rest == (b,) and d.chosen == (a,)
    # Acts of different modalities still run side by side.
    assert set(decide([b, a], higher, contend=[], kept=[a]).top) == {a, b}
