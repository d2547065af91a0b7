"""Priorities over complex acts, and "Stop." over cascades: issue 16's items 1 and 2.

Both are reproduced here with a scripted body, each beside its control (the same knowledge
without the policy that sets the bug off). ``tests/test_acting_oracle.py`` checks the same
promise on random plans, policies and priorities.
"""

from __future__ import annotations

import simpy

from sneps.acting.executive import Executive
from sneps.acting.scripted import ActScript, ScriptedBody
from sneps.inference import Reasoner
from sneps.snepslog import parse, parse_term

# A delivery: pick the parcel up, then hand it over at the destination (a precondition the
# robot achieves by going there). A low battery means recharging at the dock (a
# precondition too), and recharging has priority over delivering.
DELIVERY = """
ActPlan(Deliver, cascade(Pick, Hand)).
Goal(Pick, Holding).
Goal(Go, At-dest).
Goal(Go-dock, At-dock).
Precondition(Hand, At-dest).
GoalPlan(At-dest, Go).
Precondition(Recharge, At-dock).
GoalPlan(At-dock, Go-dock).
wheneverdo(Battery-low, Recharge).
Holds(p-higher(Recharge, Deliver), NOW).
"""
# A policy that fires as Pick ends: Hand is then decided in one p-do-all with Talk.
TALK = "wheneverdo(Holding, Talk).\n"

# A task of three acts, whose tail is decided with the same policy's act.
TASK = """
ActPlan(Task, cascade(Pick, Hand, Note)).
Goal(Pick, Holding).
Goal(Go, At-dest).
Precondition(Hand, At-dest).
GoalPlan(At-dest, Go).
"""

ACTS = {
    "Pick": ActScript("arm", 1, then=["Holding"]),
    "Go": ActScript("wheels", 10, then=["At-dest"], unless=["At-dock"]),
    "Go-dock": ActScript("wheels", 2, then=["At-dock"], unless=["At-dest"]),
    "Hand": ActScript("arm", 1),
    "Note": ActScript("arm", 1),
    "Recharge": ActScript("wheels", 3, unless=["Battery-low"]),
    "Talk": ActScript("speech", 1),
    "Chat": ActScript("speech", 5),
}


def _run(
    kb: str,
    act: str,
    *,
    low_at: float | None = None,
    stop_at: float | None = None,
    percepts: tuple[tuple[float, str], ...] = (),
) -> tuple[list[tuple[float, str, str]], list[bool]]:
    env = simpy.Environment()
    body = ScriptedBody(env, dict(ACTS))
    reasoner = Reasoner()
    for c in parse(kb):
        assert c.term is not None
        reasoner.tell(c.term, forward=c.kind == "assert-forward")
    ex = Executive(reasoner, body)
    body.executive = ex
    results: list[bool] = []
    ex.perform(parse_term(act), results.append)
    if low_at is not None:
        body.at(low_at, ["Battery-low"])
    for t, p in percepts:
        body.at(t, [p])
    if stop_at is not None:
        def stop() -> object:
            yield env.timeout(stop_at)
            ex.stop_everything()
        env.process(stop())
    body.run()
    return body.log, results


def test_a_priority_over_a_delivery_stops_its_going_when_the_battery_goes_low() -> None:
    log, results = _run(DELIVERY, "Deliver", low_at=4)
    assert (4, "stop", "Go") in log
    assert (4, "start", "Go-dock") in log
    assert results == [True]


def test_a_priority_over_a_delivery_still_stops_its_going_when_a_policy_fired_as_its_pick_ended(
) -> None:
    log, results = _run(DELIVERY + TALK, "Deliver", low_at=4)
    assert (1, "start", "Talk") in log
    # Going on is doing the delivery, which recharging is over: it is stopped for the dock.
    assert (4, "stop", "Go") in log
    assert (4, "start", "Go-dock") in log
    assert results == [True]


def test_stop_fails_a_three_act_task_once_when_no_policy_is_in_its_decisions() -> None:
    log, results = _run(TASK, "Task", stop_at=4)
    assert (4, "stop", "Go") in log
    assert results == [False]


def test_stop_fails_a_three_act_task_once_when_its_tail_was_decided_with_a_policys_act() -> None:
    log, results = _run(TASK + TALK, "Task", stop_at=4)
    assert (1, "start", "Talk") in log
    assert (4, "stop", "Go") in log
    assert results == [False]  # today: [False, False], "task FAILED" said twice


# A sequence whose second act needs a precondition: the cascade that achieves it first is
# made when the act comes up, and decided with a chat the agent began meanwhile.
HANDING = """
ActPlan(Task, snsequence(Pick, Hand)).
Precondition(Hand, At-dest).
GoalPlan(At-dest, Go).
Goal(Go, At-dest).
wheneverdo(Noise, Chat).
Holds(p-higher(Hand, Chat), NOW).
"""


def test_going_to_hand_over_stops_a_chat_that_handing_over_is_over() -> None:
    log, results = _run(HANDING, "Task", percepts=((0.5, "Noise"),))
    assert (0.5, "start", "Chat") in log
    # cascade(Go, Hand) is compared as going and as handing over, which is over chatting.
    assert (1, "stop", "Chat") in log
    assert (1, "start", "Go") in log
    assert results == [True]
