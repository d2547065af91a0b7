"""What the executive records of each act is forgotten when the act is over.

That record serves why questions and giving up.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from sneps.acting.executive import PRUNE_SLACK
from sneps.acting.scripted import ActScript
from sneps.snepslog import parse_term

sys.path.insert(0, str(Path(__file__).parent))
from acting_helpers import Agent

KB = """
all(x)(wheneverdo(Tick(x), cascade(Go(x), Handle(x)))).
all(x)(Precondition(Handle(x), Ready)).
GoalPlan(Ready, Prepare).
all(x)(Tick(x) => Holds(p-higher(Go(x), Talk), NOW)).
"""
ACTS = {
    "Go": ActScript("locomotion", 2),
    "Prepare": ActScript("locomotion", 1, then=["Ready"]),
    "Handle": ActScript("manipulation", 1, unless=["Ready"]),
    "Talk": ActScript("speech", 1000),
}


def _ticks(n: int) -> tuple[Agent, list[int]]:
    agent = Agent(KB, ACTS)
    agent.perform("Talk")
    sizes = []
    for i in range(n):
        agent.ex.perceive([parse_term(f"Tick(T{i})")])
        agent.run(until=agent.env.now + 10)
        sizes.append(len(agent.ex.remembered()))
    return agent, sizes


# Slow: 200 rounds of acts come and go, to see the records kept do not grow.
@pytest.mark.slow
def test_the_records_of_acts_that_are_over_are_forgotten() -> None:
    agent, sizes = _ticks(200)
    handled = [a for p, a in agent.acts("end") if a.startswith("Handle")]
    assert len(handled) == 200  # every round was done
    # What is kept does not grow with the rounds (about 5 records a round, kept until
    # they are twice those under way plus PRUNE_SLACK, then pruned).
    assert max(sizes) <= 2 * min(sizes) + PRUNE_SLACK + 10, sizes
    assert max(sizes[100:]) <= max(sizes[:100])
    kept = {str(a) for a in agent.ex.remembered()}
    assert not any("T1)" in a for a in kept), kept  # nothing of a round long over


def test_why_still_answers_for_an_act_under_way_after_earlier_rounds_are_forgotten() -> None:
    agent, _ = _ticks(5)
    agent.ex.perceive([parse_term("Tick(T9)")])
    agent.run(until=agent.env.now + 1)  # going, for the policy's cascade
    why = agent.ex.why(parse_term("Go(T9)"))
    assert why is not None and why.trigger == parse_term("Tick(T9)")
    assert parse_term("Holds(p-higher(Go(T9), Talk), NOW)") in why.priorities


def test_whether_an_act_is_in_the_chain_of_another_is_what_the_chain_says() -> None:
    import random

    from sneps.acting.provenance import How, Provenance, Reason
    from sneps.terms import sym

    acts = [sym(f"a{i}") for i in range(6)]
    rng = random.Random(7)
    for _ in range(300):
        prov = Provenance()
        for a in acts:  # parents, aliases and roots at random: cycles and repeats too
            if rng.random() < 0.7:
                prov.purpose[a] = Reason(How.CASCADE, rng.choice(acts))
            if rng.random() < 0.2:
                prov.aliases[a] = rng.choice(acts)
            if rng.random() < 0.2:
                prov.root[a] = rng.choice(acts)
        for a in acts:
            chain = prov.chain(a)
            assert [b for b in acts if prov.in_chain(b, a)] == [b for b in acts if b in chain]
