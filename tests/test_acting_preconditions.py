"""Preconditions of acts: achieved by GoalPlans, tried three times, for every kind of act."""

from __future__ import annotations

from conftest import Runner, says


def test_a_goalplan_that_does_not_achieve_a_precondition_is_tried_three_times_then_warned(
    kb: Runner,
) -> None:
    # The achieving plan says something, which moves NOW: it used to be tried for ever.
    kb('Precondition(fly, HasWings). GoalPlan(HasWings, say("trying to grow wings")).'
       ' ActPlan(fly, say("flying")).')
    assert says(kb, "perform fly") == ["trying to grow wings"] * 3
    assert any("preconditions HasWings were not achieved" in w for w in kb.warnings())
    assert says(kb, 'perform say("next")') == ["next"]


def test_effects_and_preconditions_apply_to_say_and_to_control_acts(kb: Runner) -> None:
    kb('Effect(say("x"), Said).')
    assert says(kb, 'perform say("x")') == ["x"]
    assert kb.ask("Said?") == ["Said"]
    kb('Precondition(say("secret"), Allowed).'
       ' GoalPlan(Allowed, snsequence(say("getting permission"), believe(Allowed))).')
    assert says(kb, 'perform say("secret")') == ["getting permission", "secret"]
    kb('Effect(snsequence(say("a"), say("b")), DidAB).')
    assert says(kb, 'perform snsequence(say("a"), say("b"))') == ["a", "b"]
    assert kb.ask("DidAB?") == ["DidAB"]


def test_each_top_level_perform_gets_its_own_three_tries_at_its_preconditions(kb: Runner) -> None:
    kb('ActPlan(fly, say("flying")). Precondition(fly, HasWings(me)).')
    kb("perform fly")  # no GoalPlan yet: one try, and a warning
    kb('GoalPlan(HasWings(me), say("flapping arms")).')
    assert says(kb, "perform fly") == ["flapping arms"] * 3
