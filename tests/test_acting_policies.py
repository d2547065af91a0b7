"""Policies (whendo, wheneverdo): when they act, and how often for a quantified one."""

from __future__ import annotations

from conftest import Runner, says


def test_a_policy_acts_as_soon_as_a_forward_assertion_makes_its_condition_true(kb: Runner) -> None:
    kb('all(x)(wheneverdo(Arrived(x), say("welcome", x))).')
    assert says(kb, "Arrived(cy)!") == ["welcome cy"]
    kb("Sunny.")
    assert says(kb, 'whendo(Sunny, say("sunny already")).') == ["sunny already"]


def test_a_quantified_whendo_fires_once_for_each_instance_and_stays(kb: Runner) -> None:
    kb('all(x)(whendo(P(x), say("once for", x))).')
    assert says(kb, "perform believe(P(a))") == ["once for a"]
    assert says(kb, "perform believe(P(b))") == ["once for b"]
    assert says(kb, "perform disbelieve(P(a)) perform believe(P(a))") == []
    assert kb.ask('all(x)(whendo(P(x), say("once for", x)))?') != []


def test_a_quantified_whendo_adopted_again_fires_again_for_each_instance(kb: Runner) -> None:
    kb('P(a).')
    policy = 'all(x)(whendo(P(x), say("for", x)))'
    assert says(kb, f"perform adopt({policy})") == ["for a"]
    assert says(kb, f"perform unadopt({policy})") == []
    assert says(kb, f"perform adopt({policy})") == ["for a"]
