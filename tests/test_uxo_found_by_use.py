"""What a demanding user of the disposal agent found wrong, and is right now: each test is a
mission that went wrong (a crash, a run that never ended, a wrong report) before its fix."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from mission_helpers import appendix_a, appendix_a_zones, run, three_objects, uxo, zone
from uxo.world import Fault


def test_a_robot_that_starts_with_a_low_battery_recharges_first_and_then_clears_the_field() -> None:
    text, events = run(three_objects(battery_start=10.0))
    assert "I recharged the battery." in text
    end = events[-1]
    assert end["type"] == "end" and end["status"] == "done"
    assert end["uxo"]["in_dropoff"] == 2


def test_a_real_low_battery_next_to_the_station_is_recharged_not_taken_for_a_false_reading() -> None:
    sc = three_objects(faults=[Fault("battery-low", at=0.0)], start=(20.0, -20.0))
    text, events = run(sc)
    assert "I recharged the battery." in text
    assert "The battery is not low after all." not in text
    assert not [e for e in events if e["type"] == "act" and e["phase"] == "abort"]


def test_the_agent_says_its_motors_are_serviced_when_they_are() -> None:
    faults = [Fault("motor-fault", at=100.0), Fault("motor-repair", at=300.0)]
    text, _ = run(three_objects("Clear the field.", "@400 Clear the field.", faults=faults))
    assert "My motors are serviced. I am ready for a new task." in text


def test_a_zone_may_be_named_like_a_snepslog_connective() -> None:
    text, events = run(three_objects(zones=appendix_a_zones(field="and")))
    assert "I am going to and." in text
    assert events[-1]["status"] == "done" and events[-1]["uxo"]["in_dropoff"] == 2


def test_a_map_without_a_drop_off_zone_ends_the_run_with_the_task_incomplete() -> None:
    text, events = run(three_objects(zones=appendix_a_zones(dropoff=False)))
    end = events[-1]
    assert end["type"] == "end" and end["status"] == "incomplete"
    assert end["uxo"]["in_dropoff"] == 0
    assert text.count("I gave up dropping the UXO.") < 10


def test_after_stop_the_task_does_not_restart_by_itself_and_can_be_given_again() -> None:
    sc = three_objects("Clear the field.", "@40 Stop.", "@300 Drop the UXO.")
    text, events = run(sc)
    after = text[text.index(": Stop."):]
    assert "I am searching." not in after
    sc = three_objects("Clear the field.", "@40 Stop.", "@200 Clear the field.")
    text, events = run(sc)
    assert events[-1]["uxo"]["in_dropoff"] == 2


def test_a_task_that_cannot_be_carried_out_does_not_end_the_run_as_done() -> None:
    obstacles = [Fault("obstacle", at=float(t)) for t in (10, 12, 14, 16)]
    _, events = run(three_objects(faults=obstacles))
    assert events[-1]["status"] == "incomplete"


def test_why_of_an_act_that_is_over_says_it_is_not_being_done() -> None:
    text, _ = run(three_objects("Clear the field.", "@2000 Why are you going to Z3?",
                                     "@2000 Why are you searching?"))
    i = text.index(": Why are you going to Z3?")
    assert text[i + 1] == "I am not going to Z3."
    assert text[i + 3] == "I am not searching."


def test_a_second_command_in_the_middle_of_a_task_does_not_make_the_robot_shuttle_for_ever() -> None:
    # Dropping (ready in the drop-off zone) and going back to search (for the new command)
    # are not ranked: the act that can be done here goes first, instead of each undoing
    # the precondition of the other.
    sc = three_objects("Clear the field.", "@100 Search.", drain_per_metre=0.0, drain_per_second=0.0)
    text, events = run(sc)
    assert text.count("I went to Z4.") < 10
    assert events[-1]["uxo"]["in_dropoff"] == 2


def test_of_two_recharging_stations_the_robot_goes_to_the_nearest_whatever_the_seed() -> None:
    far = zone("Z5", "recharge", 200.0, 410.0, 220.0, 420.0)
    low = [Fault("battery-low", at=100.0)]
    for seed in range(1, 7):
        sc = three_objects(zones=[*appendix_a_zones(), far], faults=low, seed=seed)
        text, events = run(sc)
        assert "I am going to Z3." in text and "I am going to Z5." not in text, seed
        assert not events[-1]["battery_dead"], seed


def test_the_task_given_again_while_holding_a_uxo_drops_it_and_goes_on() -> None:
    text, events = run(three_objects("Clear the field.", "@100 Stop.", "@200 Clear the field."))
    assert events[-1]["uxo"]["in_dropoff"] == 2 and events[-1]["uxo"]["held"] == 0


def test_after_a_false_battery_reading_the_user_can_still_have_the_battery_recharged() -> None:
    from uxo.world.scenario import builtin_scenario

    sc = replace(builtin_scenario("false-battery-low"),
                 commands=("Clear the field.", "@300 Recharge the battery now."))
    text, events = run(sc)
    after = text[text.index(": Recharge the battery now."):]
    assert "I recharged the battery." in after
    assert "I gave up recharging the battery." not in after


def test_an_act_whose_preconditions_are_being_achieved_is_not_being_done_yet() -> None:
    text, _ = run(three_objects("Clear the field.", "@10 Why are you searching?",
                                     "@10 Why are you clearing the field?", "@10 Why are you going to Z1?"))
    i = text.index(": Why are you searching?")
    assert text[i + 1] == "I am not searching."
    assert text[i + 3] == "I am clearing the field, because you told me to."
    assert text[i + 5] == "I am going to Z1 to search."


def test_an_act_given_up_before_it_began_is_not_reported_as_given_up() -> None:
    text, events = run(three_objects(zones=appendix_a_zones(dropoff=False)))
    assert [e for e in events if e["type"] == "act" and e["phase"] == "abort" and e["act"] == "Drop"]
    assert "I gave up dropping the UXO." not in text  # it never began dropping


def test_a_precondition_that_another_act_achieved_needs_no_plan_of_its_own() -> None:
    from uxo.world.scenario import builtin_scenario

    sc = replace(builtin_scenario("appendix-a-blowup"), commands=("Blow up the UXOs.", "@700 Go to Z3 now."))
    text, _ = run(sc)
    i = text.index("I went to Z3.")
    assert text[i + 1] == "I am in Z3."
    assert text[i + 2] != "I am turning to Z3."  # it is there already: it recharges


def test_a_trip_under_way_is_not_stopped_and_begun_again_for_a_second_command_that_needs_it() -> None:
    # "Blow up the UXOs." while going to the field for "Clear the field.": the new search
    # needs the same trip. Its precondition cascade, not yet begun, was taken for an act
    # ready here, and put before the trip: Goto(Z1) was stopped and started again at once.
    sc = three_objects("Clear the field.", "@10 Blow up the UXOs.")
    text, events = run(sc)
    at_10 = [(e["act"], e["phase"]) for e in events if e["type"] == "act" and e["t"] == 10.0]
    assert ("Goto(Z1)", "stop") not in at_10
    assert text.count("I am going to Z1.") == 1


def test_why_does_not_give_a_priority_that_put_the_act_first_once_and_no_longer_holds() -> None:
    # Dropping came before recharging at the drop-off zone, the first time; on the second
    # trip there, with a full battery and far from the zone, that is no reason.
    faults = [Fault("battery-low", on="start:Drop"), Fault("battery-low", on="start:Drop", nth=2, after=1.0)]
    text, _ = run(three_objects("Clear the field.", "@550 Why are you going to Z4?", faults=faults))
    i = text.index(": Why are you going to Z4?")
    assert text[i + 1] == "I am going to Z4 to drop the UXO."


def test_a_robot_whose_battery_goes_flat_says_so_asks_for_help_and_starts_nothing_more() -> None:
    # The station is too far for what is left in the battery when it goes low.
    text, events = run(three_objects(battery=10.0, battery_low=5.0, drain_per_metre=0.2))
    i = text.index("**<<<THE BATTERY IS FLAT>>>.**")
    after = text[i:]
    assert "The battery is flat." in after
    assert "I cannot move any more: please come and recharge me." in after
    flat_at = next(e["t"] for e in events if e["type"] == "percept" and e["percept"] == "battery-flat")
    assert not [e for e in events if e["type"] == "act" and e["phase"] == "start" and e["t"] > flat_at
                and not e["act"].startswith("say(")]
    assert events[-1]["status"] == "aborted"


def test_a_command_given_while_a_motor_needs_service_is_answered_not_dropped_in_silence() -> None:
    faults = [Fault("motor-fault", at=100.0)]
    text, _ = run(three_objects("Clear the field.", "@200 Clear the field.", faults=faults))
    i = text.index(": Clear the field.", 1)
    assert text[i + 1] == "I gave up clearing the field."


def test_a_robot_that_starts_with_a_flat_battery_says_so_and_gives_up_the_task() -> None:
    text, events = run(three_objects(battery_start=0.0))
    assert "I cannot move any more: please come and recharge me." in text
    assert "I gave up clearing the field." in text
    assert events[-1]["status"] == "aborted"


def test_with_a_flat_battery_a_command_is_given_up_at_once_without_starting_an_act() -> None:
    # (The robot starts in Z2, parked: it would need not go there, nor park. Z4 and Z3 it
    # must drive to.)
    sc = three_objects("Clear the field.", "Go to Z4.", "Recharge the battery.", battery_start=0.0)
    text, events = run(sc)
    for said, answer in ((": Go to Z4.", "I gave up going to Z4."),
                         (": Recharge the battery.", "I gave up recharging the battery.")):
        i = text.index(said)
        assert text[i + 1] == answer
    assert "I am going to Z4." not in text and "I could not go to Z4." not in text
    assert not [e for e in events if e["type"] == "act" and e["phase"] == "start" and e["act"] == "Goto(Z4)"]


def test_a_task_waiting_behind_a_recharge_when_the_battery_goes_flat_is_said_to_be_given_up() -> None:
    text, events = run(three_objects(battery_start=0.5))
    assert "I gave up clearing the field." in text
    assert "I cannot move any more: please come and recharge me." in text
    assert events[-1]["status"] == "aborted"


def test_a_field_without_a_drop_off_zone_is_not_finished_while_the_robot_holds_its_only_uxo() -> None:
    sc = appendix_a("Clear the field.", objects=[uxo(204.0638, 22.035358)],
                    zones=appendix_a_zones(dropoff=False))
    text, events = run(sc)
    assert events[-1]["uxo"]["held"] == 1
    assert events[-1]["status"] == "incomplete"
    assert not any("ActPlan" in line for line in text)


def test_a_battery_flat_at_the_recharging_station_is_recharged_there_without_a_call_for_help() -> None:
    sc = three_objects(battery_start=0.0, start=(10.0, -20.0))  # in Z3, the station
    text, _ = run(sc)
    assert "I gave up my task, and I am recharging the battery here." in text
    assert "I cannot move any more: please come and recharge me." not in text
    assert "I recharged the battery." in text


def test_a_priority_told_in_english_against_what_the_agent_knows_is_refused_not_taken() -> None:
    sc = three_objects("Clear the field.", "@50 Searching has higher priority than recharging the battery.",
                            "@60 Going to Z3 has higher priority than going to Z3.")
    text, events = run(sc)
    i = text.index(": Searching has higher priority than recharging the battery.")
    assert text[i + 1] == ("I cannot take that: I know that recharging the battery has higher priority"
                           " than searching.")
    i = text.index(": Going to Z3 has higher priority than going to Z3.")
    assert text[i + 1] == "I cannot take that: going to Z3 cannot have priority over itself."
    assert not [e for e in events if e["type"] == "warning" and "priority cycle" in e["message"]]
    assert events[-1]["status"] == "done"


def test_a_command_that_cannot_even_begin_is_answered_that_it_could_not() -> None:
    text, events = run(three_objects("Pick up the UXO.", "Clear the field."))
    i = text.index(": Pick up the UXO.")
    assert "I could not pick up the UXO." in text[i + 1:i + 3]
    assert events[-1]["uxo"]["in_dropoff"] == 2


def test_stop_when_nothing_is_going_on_says_so_and_gives_nothing_up() -> None:
    text, events = run(three_objects("Stop.", "Clear the field."))
    assert text[text.index(": Stop.") + 1] == "I am not doing anything."
    assert events[-1]["status"] == "done"


def test_are_you_at_a_role_is_answered_with_where_the_robot_is_at() -> None:
    text, _ = run(three_objects("Clear the field.", "@30 Are you at the recharging station?"))
    assert text[text.index(": Are you at the recharging station?") + 1] == "No, I am at the field."


# ------------------------------------------------------------------ found by users (2)


def started(events: list[dict[str, Any]]) -> list[str]:
    return [e["act"] for e in events if e["type"] == "act" and e["phase"] == "start"]


def test_a_commanded_recharge_of_a_half_charged_battery_goes_to_the_station_and_recharges() -> None:
    text, events = run(three_objects("Recharge the battery.", battery_start=50.0))
    assert started(events) == ["Turn-to(Z3)", "Goto(Z3)", "Recharge-battery"]
    assert "I recharged the battery." in text and text[-1] == "The battery is full."
    assert events[-1]["status"] == "done"


def test_the_battery_is_full_only_until_it_is_used() -> None:
    text, _ = run(three_objects("Is the battery full?", "Is the battery low?", battery_start=50.0))
    assert text[1::2] == ["No, the battery is not full.", "No, the battery is not low."]
    text, _ = run(three_objects("Is the battery full?", "Go to Z3.", "Is the battery full?",
                                     "Recharge the battery.", "Is the battery full?"))
    answers = [text[i + 1] for i, s in enumerate(text) if s == ": Is the battery full?"]
    assert answers == ["Yes, the battery is full.", "No, the battery is not full.", "Yes, the battery is full."]


def test_dropping_with_empty_hands_goes_nowhere_and_says_there_is_nothing_to_drop() -> None:
    text, events = run(three_objects("Drop the UXO."))
    assert text[1:] == ["I need not drop the UXO: I am empty handed."]
    assert started(events) == [] and events[-1]["status"] == "done"


def test_a_command_whose_goal_holds_is_not_done_not_even_its_preconditions() -> None:
    text, events = run(three_objects("Recharge the battery.", "Go to Z2."))
    assert "I need not recharge the battery: the battery is full." in text
    assert "I need not go to Z2: I am in Z2." in text
    assert started(events) == []


MOTOR = (Fault("motor-fault", on="start:Goto(Z4)", after=60.0), Fault("motor-repair", at=500.0))


def test_a_task_given_up_is_behind_the_agent_once_a_later_command_completes() -> None:
    text, events = run(three_objects("Clear the field.", "@600 Go to Z3.", faults=MOTOR))
    assert "Please send someone to service my motors." in text and "I went to Z3." in text
    assert events[-1]["status"] == "done"
    # Told before the motors are serviced, the command is given up too: the run is aborted.
    text, events = run(three_objects("Clear the field.", "@300 Go to Z3.", faults=MOTOR))
    assert "I gave up going to Z3." in text and events[-1]["status"] == "aborted"
    # And a task given up by "Stop." is behind the agent once the task given again is done.
    _, events = run(three_objects("Clear the field.", "@100 Stop.", "@200 Clear the field."))
    assert events[-1]["status"] == "done" and events[-1]["uxo"]["in_dropoff"] == 2


def test_go_somewhere_and_then_elsewhere_skips_the_first_trip_when_the_robot_is_there_already() -> None:
    from uxo.world import builtin_scenario

    sc = builtin_scenario("appendix-a-blowup")  # the robot starts in Z2
    text, events = run(replace(sc, commands=("Go to Z2 and then go to Z3.",)))
    starts = [e["act"] for e in events if e["type"] == "act" and e["phase"] == "start"]
    assert "Goto(Z2)" not in starts and "Goto(Z3)" in starts
    assert events[-1]["status"] == "done"
