"""The worked examples of the paper, replayed with a scripted body in simulated time."""

from __future__ import annotations

from sneps.acting.scripted import ActScript
from sneps.snepslog import parse_term
from sneps.terms import Term

from acting_helpers import Agent


def uxo_acts() -> dict[str, ActScript]:
    return {
        "Search": ActScript("locomotion", 10, then=["Near(UXO)"]),
        "Pick-up": ActScript(
            "manipulation", 2, then=["Holding(UXO)"], unless=["Near(UXO)", "Empty-handed"]
        ),
        "Drop": ActScript("manipulation", 3, then=["Empty-handed"], unless=["Holding(UXO)"]),
        "Goto": ActScript("locomotion", 8),
        "Recharge-battery": ActScript(
            "locomotion", 20, then=["Battery-full"], unless=["Battery-low"]
        ),
        "Talk-to": ActScript("speech", 4),
        "React": ActScript("locomotion", 5),
    }


def test_section_4_1_recharging_comes_before_the_search_loop_resumes() -> None:
    agent = Agent(
        """
        wheneverdo(Battery-low, Recharge-battery).
        Holds(p-higher(Drop, Recharge-battery), NOW).
        Holds(p-higher(Recharge-battery, Search), NOW).
        """,
        uxo_acts(),
    )
    agent.perform("cascade(Drop, Search, Pick-up, Drop)")
    agent.body.at(1, ["Battery-low"])
    agent.run()
    assert agent.acts("start", "end", "stop") == [
        ("start", "Drop"), ("end", "Drop"),
        ("start", "Recharge-battery"), ("end", "Recharge-battery"),
        ("start", "Search"), ("end", "Search"),
        ("start", "Pick-up"), ("end", "Pick-up"),
        ("start", "Drop"), ("end", "Drop"),
    ]
    first, second = agent.decisions()
    assert sorted(first["acts"]) == ["Drop", "Recharge-battery"]
    assert first["top"] == ["Drop"] and first["stopped"] == []
    assert sorted(second["acts"]) == ["Recharge-battery", "cascade(Search, Pick-up, Drop)"]
    assert second["top"] == ["Recharge-battery"]


def test_section_4_2_the_ongoing_drop_continues_then_recharge_then_the_rest_of_the_cascade() -> None:  # noqa: E501 - the test name is its sentence
    agent = Agent(
        """
        wheneverdo(Battery-low, Recharge-battery).
        Holds(p-higher(Drop, Recharge-battery), NOW).
        Holds(p-higher(Recharge-battery, Goto(Safe-zone)), NOW).
        """,
        uxo_acts(),
    )
    agent.perform("cascade(Drop, Goto(Safe-zone), Talk-to(Bill))")
    agent.body.at(1.5, ["Battery-low"])
    agent.run()
    assert agent.acts("start", "end", "stop") == [
        ("start", "Drop"), ("end", "Drop"),
        ("start", "Recharge-battery"), ("end", "Recharge-battery"),
        ("start", "Goto(Safe-zone)"), ("end", "Goto(Safe-zone)"),
        ("start", "Talk-to(Bill)"), ("end", "Talk-to(Bill)"),
    ]
    during, after = agent.decisions()
    assert during["top"] == ["Drop"] and during["stopped"] == []
    assert sorted(after["acts"]) == ["Recharge-battery", "cascade(Goto(Safe-zone), Talk-to(Bill))"]


def test_section_5_the_mental_act_takes_no_part_in_priorities_and_recharge_meets_the_rest_of_c1() -> None:  # noqa: E501 - the test name is its sentence
    agent = Agent(
        """
        In(Z1).
        Precondition(Drop, In(Z4)).
        GoalPlan(In(Z4), Goto(Z4)).
        Goal(Goto(Z4), In(Z4)).
        wheneverdo(Battery-low, Recharge-battery).
        Holds(p-higher(cascade(Goto(Z4), Drop), Recharge-battery), NOW).
        Holds(p-higher(Recharge-battery, Goto(Safe-zone)), NOW).
        """,
        # Going somewhere makes the agent perceive that it is in Z4 (and no longer in Z1).
        {**uxo_acts(), "Goto": ActScript("locomotion", 8, then=["In(Z4)"], unless=["In(Z1)"])},
    )
    # Battery low before c2 starts: c2 and Recharge-battery are prioritized together.
    agent.perform("cascade(Drop, Goto(Safe-zone), Talk-to(Bill))", settle=False)
    agent.ex.perceive([agent_term("Battery-low")])
    agent.run()
    assert agent.acts("start", "end") == [
        ("start", "Goto(Z4)"), ("end", "Goto(Z4)"),
        ("start", "Drop"), ("end", "Drop"),
        ("start", "Recharge-battery"), ("end", "Recharge-battery"),
        ("start", "Goto(Safe-zone)"), ("end", "Goto(Safe-zone)"),
        ("start", "Talk-to(Bill)"), ("end", "Talk-to(Bill)"),
    ]
    decisions = agent.decisions()
    for d in decisions:
        assert not any("believe" in a for a in d["acts"]), d
    first, last = decisions[0], decisions[-1]
    assert first["top"] == ["cascade(Goto(Z4), Drop)"]
    assert sorted(last["acts"]) == ["Recharge-battery", "cascade(Goto(Safe-zone), Talk-to(Bill))"]
    assert last["top"] == ["Recharge-battery"]
    assert agent.reasoner.kb.believes(agent_term("complete(cascade(Goto(Z4), Drop))"))


def test_section_3_an_ongoing_act_of_top_priority_keeps_running_while_lower_ones_stop() -> None:
    agent = Agent(
        """
        wheneverdo(Battery-low, Recharge-battery).
        Holds(p-higher(Goto(Z1), Recharge-battery), NOW).
        Holds(p-higher(Recharge-battery, Talk-to(you)), NOW).
        """,
        uxo_acts(),
    )
    agent.perform("do-all({Goto(Z1), Talk-to(you)})")
    agent.body.at(2, ["Battery-low"])
    agent.run()
    log = agent.acts("start", "end", "stop")
    assert ("stop", "Talk-to(you)") in log
    assert ("stop", "Goto(Z1)") not in log
    assert log.index(("end", "Goto(Z1)")) < log.index(("start", "Recharge-battery"))
    restarts = [i for i, e in enumerate(log) if e == ("start", "Talk-to(you)")]
    assert len(restarts) == 2 and restarts[1] > log.index(("end", "Recharge-battery"))
    assert log[-1] == ("end", "Talk-to(you)")
    first, second = agent.decisions()
    assert first["top"] == ["Goto(Z1)"] and first["stopped"] == ["Talk-to(you)"]
    assert sorted(second["acts"]) == ["Recharge-battery", "Talk-to(you)"]
    assert second["top"] == ["Recharge-battery"]


def test_appendix_a_an_explosion_sensed_while_recharging_does_not_interrupt_it() -> None:
    agent = Agent(
        """
        wheneverdo(Explosion, React).
        Holds(p-higher(Recharge-battery, React), NOW).
        """,
        uxo_acts(),
    )
    agent.perform("Recharge-battery")
    agent.body.at(5, ["Explosion"])
    agent.run()
    assert agent.acts("start", "end", "stop") == [
        ("start", "Recharge-battery"), ("end", "Recharge-battery"),
        ("start", "React"), ("end", "React"),
    ]
    (decision,) = agent.decisions()
    assert decision["top"] == ["Recharge-battery"] and decision["stopped"] == []


SITUATED = """
wheneverdo(Battery-low, Recharge-battery).
all(t)(Holds(In(Z4), t) => Holds(p-higher(Drop, Recharge-battery), t)).
all(t)(~Holds(In(Z4), t) => Holds(p-higher(Recharge-battery, Drop), t)).
"""


def test_priorities_are_deduced_from_the_situation_at_each_decision() -> None:
    away = Agent(SITUATED + "~Holds(In(Z4), NOW).", uxo_acts())
    away.perform("Drop")
    away.body.at(1, ["Battery-low"])
    away.run()
    # Not in Z4: recharging is more urgent; the drop is stopped at once and done afterwards.
    assert (1, "stop", "Drop") in away.body.log and (
        1,
        "start",
        "Recharge-battery",
    ) in away.body.log
    assert away.acts("start", "end")[-2:] == [("start", "Drop"), ("end", "Drop")]

    there = Agent(SITUATED + "Holds(In(Z4), NOW).", uxo_acts())
    there.perform("Drop")
    there.body.at(1, ["Battery-low"])
    there.run()
    # In Z4: the drop goes on, recharging follows.
    assert there.acts("start", "end", "stop") == [
        ("start", "Drop"),
        ("end", "Drop"),
        ("start", "Recharge-battery"),
        ("end", "Recharge-battery"),
    ]


def agent_term(text: str) -> Term:
    return parse_term(text)


def test_a_failed_act_becomes_a_belief_that_a_policy_reacts_to() -> None:
    acts = uxo_acts()
    acts["Goto"] = ActScript("locomotion", 8, fails_on={1})
    agent = Agent(
        """
        all(z)(wheneverdo(Failed(Goto(z)), Call-for-help)).
        """,
        {**acts, "Call-for-help": ActScript("speech", 1)},
    )
    agent.perform("cascade(Goto(Z4), Drop)")
    agent.run()
    assert agent.acts("start", "end", "fail") == [
        ("start", "Goto(Z4)"),
        ("fail", "Goto(Z4)"),
        ("start", "Call-for-help"),
        ("end", "Call-for-help"),
    ]
    assert agent.reasoner.kb.believes(parse_term("Failed(Goto(Z4))"))
    # The cascade did not go on to Drop: its first act did not succeed.
    assert ("start", "Drop") not in agent.acts()


def test_a_stopped_act_can_be_performed_again_and_then_succeeds() -> None:
    agent = Agent(
        """
        wheneverdo(Battery-low, Recharge-battery).
        Holds(p-higher(Recharge-battery, Goto(Z1)), NOW).
        """,
        uxo_acts(),
    )
    agent.perform("cascade(Goto(Z1), Talk-to(Bill))")
    agent.body.at(3, ["Battery-low"])
    agent.run()
    assert agent.acts() == [
        ("start", "Goto(Z1)"), ("percept", "Battery-low"), ("stop", "Goto(Z1)"),
        ("start", "Recharge-battery"), ("end", "Recharge-battery"),
        ("start", "Goto(Z1)"), ("end", "Goto(Z1)"),
        ("start", "Talk-to(Bill)"), ("end", "Talk-to(Bill)"),
    ]


def test_nondeterministic_choices_follow_the_seed() -> None:
    def choices(seed: int) -> list[str]:
        agent = Agent("", {f"A{i}": ActScript("speech", 1) for i in range(6)}, seed=seed)
        agent.perform("do-one({A0, A1, A2, A3, A4, A5})")
        agent.perform("do-one({A0, A1, A2, A3, A4, A5})")
        agent.run()
        return [a for p, a in agent.acts("start")]

    assert choices(7) == choices(7)
    assert len({tuple(choices(s)) for s in range(8)}) > 1


def test_an_act_of_the_rest_waits_only_for_the_top_acts_above_it_not_for_unrelated_ones() -> None:
    acts = {**uxo_acts(), "Talk-to": ActScript("speech", 60)}
    agent = Agent(
        """
        wheneverdo(Battery-low, p-do-all({Recharge-battery, Talk-to(you)})).
        Holds(p-higher(Drop, Recharge-battery), NOW).
        """,
        acts,
    )
    agent.perform("Drop")
    agent.body.at(1, ["Battery-low"])
    agent.run()
    # Talking (unrelated to dropping) starts at once and goes on; recharging waits for the
    # drop only, not for the talk.
    assert (1, "start", "Talk-to(you)") in agent.body.log
    assert (3, "end", "Drop") in agent.body.log and (
        3,
        "start",
        "Recharge-battery",
    ) in agent.body.log
