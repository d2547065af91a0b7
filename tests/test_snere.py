"""SNeRE as SNePS 2.8 users know it, run from SNePSLOG with `perform`."""

from __future__ import annotations

import pytest

from sneps.acting.scripted import ActScript
from sneps.snepslog import parse_term

from acting_helpers import Agent
from conftest import Runner


def says(kb: Runner, text: str) -> list[str]:
    return [r.text or "" for r in kb(text) if r.type == "say"]


def test_say_prints_its_arguments_joined_by_spaces_without_quotes(kb: Runner) -> None:
    assert says(kb, 'perform say("Hello", there, 3)') == ["Hello there 3"]


def test_snsequence_performs_any_number_of_acts_in_order(kb: Runner) -> None:
    assert says(kb, 'perform snsequence(say("a"), say("b"), say("c"), say("d"))') == [
        "a",
        "b",
        "c",
        "d",
    ]


def test_a_complex_act_is_performed_through_its_plan(kb: Runner) -> None:
    kb('ActPlan(greet(Stu), snsequence(say("Hello"), say(Stu))).')
    assert says(kb, "perform greet(Stu)") == ["Hello", "Stu"]


def test_a_quantified_plan_applies_to_each_instance(kb: Runner) -> None:
    kb('all(x)(ActPlan(greet(x), say("Hi", x))).')
    assert says(kb, "perform greet(Bill)") == ["Hi Bill"]


def test_believe_and_disbelieve_change_what_is_believed(kb: Runner) -> None:
    kb("perform believe(Sunny)")
    assert kb.ask("Sunny?") == ["Sunny"]
    kb("perform disbelieve(Sunny)")
    assert kb.ask("Sunny?") == []


def test_believe_withdraws_the_told_negation_first(kb: Runner) -> None:
    kb("~Sunny. perform believe(Sunny)")
    assert kb.ask("Sunny?") == ["Sunny"]
    assert kb.warnings() == []


def test_believe_forward_chains_so_that_rules_apply(kb: Runner) -> None:
    kb("all(x)(Man(x) => Mortal(x)). perform believe(Man(Plato))")
    assert kb.ask("Mortal(Plato)??") == ["Mortal(Plato)"]


def test_snif_performs_the_act_whose_condition_holds_or_else(kb: Runner) -> None:
    kb("Raining.")
    assert says(kb, 'perform snif({if(Raining, say("umbrella")), else(say("hat"))})') == [
        "umbrella"
    ]
    assert says(kb, 'perform snif({if(Snowing, say("boots")), else(say("hat"))})') == ["hat"]


def test_snif_conditions_are_found_by_inference(kb: Runner) -> None:
    kb("Clouds => Raining. Clouds.")
    assert says(kb, 'perform snif({if(Raining, say("umbrella"))})') == ["umbrella"]


def test_sniterate_repeats_while_a_condition_holds(kb: Runner) -> None:
    kb("Count(3). ActPlan(tick(3), snsequence(say(3), disbelieve(Count(3)), believe(Count(2)))).")
    kb("ActPlan(tick(2), snsequence(say(2), disbelieve(Count(2)), believe(Count(1)))).")
    kb("ActPlan(tick(1), snsequence(say(1), disbelieve(Count(1)))).")
    out = says(
        kb,
        'perform sniterate({if(Count(3), tick(3)), if(Count(2), tick(2)), if(Count(1), tick(1)), '
        'else(say("liftoff"))})',
    )
    assert out == ["3", "2", "1", "liftoff"]


def test_withall_performs_the_act_for_every_instance(kb: Runner) -> None:
    kb("Person({Stu, Bill, Ann}).")
    out = says(kb, "perform withall(?x, Person(?x), say(?x), say(nobody))")
    assert sorted(out) == ["Ann", "Bill", "Stu"]
    assert says(kb, "perform withall(?x, Dog(?x), say(?x), say(nobody))") == ["nobody"]


def test_withsome_performs_the_act_for_one_instance(kb: Runner) -> None:
    kb("Person({Stu, Bill, Ann}).")
    (one,) = says(kb, "perform withsome(?x, Person(?x), say(?x), say(nobody))")
    assert one in ("Ann", "Bill", "Stu")


def test_do_one_chooses_by_the_seed_and_do_all_does_all(kb: Runner) -> None:
    (one,) = says(kb, 'perform do-one({say("a"), say("b"), say("c")})')
    assert one in ("a", "b", "c")
    assert sorted(says(kb, 'perform do-all({say("a"), say("b")})')) == ["a", "b"]


def test_achieve_uses_a_goal_plan_unless_the_goal_holds(kb: Runner) -> None:
    kb('GoalPlan(Warm, snsequence(say("lighting a fire"), believe(Warm))).')
    assert says(kb, "perform achieve(Warm)") == ["lighting a fire"]
    assert says(kb, "perform achieve(Warm)") == []


def test_a_precondition_is_achieved_first(kb: Runner) -> None:
    kb('Precondition(eat, Hungry). GoalPlan(Hungry, snsequence(say("running"), believe(Hungry))).')
    kb('ActPlan(eat, say("eating")).')
    assert says(kb, "perform eat") == ["running", "eating"]


def test_an_effect_is_believed_after_the_act(kb: Runner) -> None:
    kb('ActPlan(eat, say("eating")). Effect(eat, Full).')
    kb("perform eat")
    assert kb.ask("Full?") == ["Full"]


def test_whendo_fires_once_and_wheneverdo_every_time(kb: Runner) -> None:
    kb('whendo(Bell, say("once")). wheneverdo(Bell, say("always")).')
    assert sorted(says(kb, "perform believe(Bell)")) == ["always", "once"]
    kb("perform disbelieve(Bell)")
    assert says(kb, "perform believe(Bell)") == ["always"]


def test_a_policy_with_a_variable_fires_for_each_instance(kb: Runner) -> None:
    kb("all(x)(wheneverdo(Arrived(x), say(\"welcome\", x))).")
    assert says(kb, "perform believe(Arrived(Bill))") == ["welcome Bill"]


def test_adopt_and_unadopt_a_policy(kb: Runner) -> None:
    kb('perform adopt(wheneverdo(Bell, say("ding")))')
    assert says(kb, "perform believe(Bell)") == ["ding"]
    kb('perform unadopt(wheneverdo(Bell, say("ding")))')
    kb("perform disbelieve(Bell)")
    assert says(kb, "perform believe(Bell)") == []


def test_ifdo_is_performed_to_decide_a_condition(kb: Runner) -> None:
    kb('ifdo(Raining, snsequence(say("looking outside"), believe(Raining))).')
    out = says(kb, 'perform snif({if(Raining, say("umbrella")), else(say("hat"))})')
    assert out == ["looking outside", "umbrella"]


def test_an_act_with_no_plan_is_a_warning_not_a_crash(kb: Runner) -> None:
    kb("perform fly")
    assert any("no ActPlan" in w for w in kb.warnings())


def test_a_cascade_skips_an_act_whose_goal_already_holds(kb: Runner) -> None:
    kb('ActPlan(go, say("going")). Goal(go, There). There.')
    assert says(kb, 'perform cascade(go, say("arrived"))') == ["arrived"]


def test_a_priority_cycle_is_a_warning_naming_the_acts_and_does_not_hang(kb: Runner) -> None:
    kb('Holds(p-higher(say("a"), say("b")), NOW). Holds(p-higher(say("b"), say("a")), NOW).')
    out = says(kb, 'perform p-do-all({say("a"), say("b")})')
    assert sorted(out) == ["a", "b"]
    assert any("priority cycle" in w and 'say("a")' in w and 'say("b")' in w for w in kb.warnings())


def test_p_do_all_performs_by_priority(kb: Runner) -> None:
    kb(
        'Holds(p-higher(say("first"), say("second")), NOW). Holds(p-higher(say("second"), '
        'say("third")), NOW).'
    )
    assert says(kb, 'perform p-do-all({say("third"), say("first"), say("second")})') == [
        "first",
        "second",
        "third",
    ]


def test_a_deeply_recursive_plan_does_not_overflow_the_stack(kb: Runner) -> None:
    plans = [f"ActPlan(count(c{i}), count(c{i + 1}))." for i in range(3000)]
    kb("\n".join(plans) + '\nActPlan(count(c3000), say("counted")).')
    assert says(kb, "perform count(c0)") == ["counted"]


# Slow: 2,000 rounds of a loop, each a plan performed and two beliefs changed.
@pytest.mark.slow
def test_sniterate_runs_for_thousands_of_rounds(kb: Runner) -> None:
    steps = [
        f"ActPlan(step(c{i}), snsequence(disbelieve(At(c{i})), believe(At(c{i + 1}))))."
        for i in range(2000)
    ]
    last = "ActPlan(step(c2000), snsequence(disbelieve(At(c2000)), disbelieve(Counting)))."
    kb("Counting. At(c0).\n" + "\n".join(steps) + "\n" + last)
    out = says(
        kb, 'perform sniterate({if(Counting, withsome(?y, At(?y), step(?y)))}, else(say("done")))'
    )
    assert out == ["done"]
    assert kb.ask("At(?x)?") == []
    assert kb.warnings() == []


@pytest.mark.parametrize(
    "plan",
    [
        "snif({if(Ready, Work(a))})",
        "withsome(x, Item(?x), Work(x))",
        "withall(x, Item(?x), Work(x))",
        "do-one({Work(a)})",
        "sniterate({if(Ready, Work(a))})",
    ],
)
def test_an_act_chosen_by_a_control_act_of_a_commanded_plan_is_given_up_with_everything(
    plan: str,
) -> None:
    # The act a snif, withsome, withall, do-one or sniterate chooses is done for that
    # control act, and so for the command: giving up everything gives it up too.
    agent = Agent(
        f"ActPlan(Task, {plan}). Ready. Item(a). Alarm => Holds(abandon(everything), NOW).",
        {"Work": ActScript("locomotion", 10)},
    )
    agent.perform("Task")
    agent.run(until=5)
    agent.ex.perceive([parse_term("Alarm")])
    agent.run()
    phases = [r["phase"] for r in agent.records if r["type"] == "act" and r["act"] == "Work(a)"]
    assert phases == ["start", "abort"]


def test_a_plan_resumed_again_and_again_in_one_instant_for_an_act_that_cannot_go_on_is_given_up() -> None:  # noqa: E501 - the test name is its sentence
    # Step's precondition P cannot be achieved, so the cascade resumes at Task, whose plan
    # adopts the policy again, which performs the cascade again ... in the same instant.
    agent = Agent(
        "ActPlan(Task, snsequence(unadopt(wheneverdo(E, cascade(Step, Other))),"
        " adopt(wheneverdo(E, cascade(Step, Other))))). Precondition(Step, P). E.",
        {"Step": ActScript("locomotion", 1), "Other": ActScript("locomotion", 1),
         "Talk": ActScript("speech", 10)},
    )
    agent.perform("Talk")  # on-going: the cascade is decided among acts (p-do-all)
    agent.perform("Task")
    agent.run()
    assert agent.warnings() == ["cannot go on with Task: cascade(Step, Other) cannot be performed"]
    assert ("end", "Talk") in agent.acts()


def test_why_an_act_a_policy_performs_gives_the_belief_that_set_it_off_even_once_it_no_longer_holds() -> None:  # noqa: E501 - the test name is its sentence
    agent = Agent(
        "wheneverdo(Alarm, Ring).",
        {"Ring": ActScript("speech", 10)},
    )
    agent.ex.perceive([parse_term("Alarm")])
    agent.run(until=2)
    ring = parse_term("Ring")
    why = agent.ex.why(ring)
    assert why is not None and why.how == "policy" and why.trigger == parse_term("Alarm")
    agent.ex.perceive(retractions=[parse_term("Alarm")])
    agent.run(until=4)
    why = agent.ex.why(ring)
    assert why is not None and why.trigger == parse_term("Alarm")  # said in the past


def test_giving_up_everything_when_nothing_is_under_way_gives_nothing_up() -> None:
    agent = Agent(
        "Alarm => Holds(abandon(everything), NOW).",
        {"Work": ActScript("locomotion", 10)},
    )
    agent.ex.perceive([parse_term("Alarm")])
    agent.run()
    assert not agent.ex.aborted_task  # nothing was given up
    agent.ex.perceive(retractions=[parse_term("Alarm")])
    agent.perform("Work")
    agent.run(until=2)
    agent.ex.perceive([parse_term("Alarm")])
    agent.run()
    assert agent.ex.aborted_task
    assert [r["phase"] for r in agent.records if r["type"] == "act" and r["act"] == "Work"] == [
        "start",
        "abort",
    ]


def test_a_precondition_step_begun_for_a_plan_that_no_longer_holds_is_planned_again_when_its_turn_comes() -> None:  # noqa: E501 - the test name is its sentence
    # Charge needs the robot at a station; the plan goes to the nearest one (S1 when it is
    # chosen). Its first step waits for Work to free the wheels; meanwhile S2 becomes the
    # nearest: the step for S1 is passed over and the plan for S2 is taken.
    agent = Agent(
        "Precondition(Charge, At-station). Nearest(S1)."
        " all(z)(Nearest(z) => GoalPlan(At-station, Go(z))).",
        {"Work": ActScript("locomotion", 10), "Go": ActScript("locomotion", 5, then=["At-station"]),
         "Charge": ActScript("manipulation", 1)},
    )
    agent.perform("Work", settle=False)
    agent.perform("Charge")
    agent.run(until=4)
    agent.ex.perceive([parse_term("Nearest(S2)")], [parse_term("Nearest(S1)")])
    agent.run()
    assert [a for p, a in agent.acts("start")] == ["Work", "Go(S2)", "Charge"]
