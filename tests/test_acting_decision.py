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
