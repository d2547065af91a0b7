"""An act whose plan adopts policies is over when what they are for is done (issue 18).

"Clear the field and then park." waits for the field to be cleared: a plan that only adopts
policies and ends leaves its act going on through them, until its goal holds, or no policy
adopted for it is in force and nothing done for it is under way.
"""

from __future__ import annotations

from sneps.acting.scripted import ActScript
from sneps.snepslog import parse_term

from acting_helpers import Agent

ACTS = {
    "Ring": ActScript("speech", 1.0),
    "Leave": ActScript("locomotion", 1.0),
    "Look": ActScript("perception", 1.0),
}


def started_at(agent: Agent, act: str) -> list[float]:
    return [t for t, phase, a in agent.body.log if phase == "start" and a == act]


def test_the_next_act_of_a_cascade_waits_for_the_policies_its_first_act_adopted() -> None:
    agent = Agent("ActPlan(Watch, adopt(whendo(Alarm, Ring))).", ACTS)
    agent.body.at(5.0, ["Alarm"])
    agent.perform("cascade(Watch, Leave)")
    agent.run()
    assert started_at(agent, "Ring") == [5.0]
    assert started_at(agent, "Leave") == [6.0]


def test_a_sequence_waits_too_and_goes_on_once_the_policy_is_unadopted() -> None:
    agent = Agent(
        "ActPlan(Watch, adopt(wheneverdo(Alarm, Ring))).\n"
        "ActPlan(Ring, snsequence(say(ding), unadopt(wheneverdo(Alarm, Ring)))).\n",
        {"Leave": ACTS["Leave"]},
    )
    agent.body.at(4.0, ["Alarm"])
    agent.perform("snsequence(Watch, Leave)")
    agent.run()
    assert started_at(agent, "Leave") == [4.0]


def test_an_act_going_on_through_its_policies_is_over_when_its_goal_holds() -> None:
    agent = Agent("ActPlan(Guard, adopt(wheneverdo(Noise, Look))).\nGoal(Guard, Quiet).\n", ACTS)
    agent.body.at(3.0, ["Quiet"])
    agent.perform("snsequence(Guard, Leave)")
    agent.run()
    assert started_at(agent, "Leave") == [3.0]


def test_an_act_going_on_through_its_policies_is_not_over_while_they_can_still_act() -> None:
    agent = Agent("ActPlan(Watch, adopt(wheneverdo(Alarm, Ring))).", ACTS)
    told: list[bool] = []
    agent.ex.perform(parse_term("Watch"), told.append)
    agent.body.at(2.0, ["Alarm"])
    agent.run()
    assert started_at(agent, "Ring") == [2.0]
    assert told == []  # a wheneverdo still in force: the watch goes on
    assert agent.ex.idle()  # and it keeps nothing from being quiet


def test_stopping_gives_up_an_act_going_on_through_its_policies() -> None:
    agent = Agent("ActPlan(Watch, adopt(whendo(Alarm, Ring))).", ACTS)
    told: list[bool] = []
    agent.ex.perform(parse_term("cascade(Watch, Leave)"), told.append)
    agent.ex.stop_everything()
    agent.body.at(5.0, ["Alarm"])
    agent.run()
    assert told == [False]
    assert started_at(agent, "Ring") == [] and started_at(agent, "Leave") == []
