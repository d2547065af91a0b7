"""The robot's battery in a mission.

Going low, going flat, false readings, recharging when told, and tasks out of reach of one charge.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from mission_helpers import (
    TWO_UXOS,
    Events,
    appendix_a,
    appendix_a_zones,
    explorers_map,
    run,
    started,
    three_objects,
    uxo,
    zone,
)
from uxo.world import Fault


def test_a_robot_that_starts_with_a_low_battery_recharges_first_and_then_clears_the_field() -> None:
    text, events = run(three_objects(battery_start=10.0))
    assert "I recharged the battery." in text
    end = events[-1]
    assert end["type"] == "end" and end["status"] == "done"
    assert end["uxo"]["in_dropoff"] == 2


def test_a_real_low_battery_next_to_the_station_is_recharged_not_taken_for_a_false_reading() -> None:  # noqa: E501 - the test name is its sentence
    sc = three_objects(faults=[Fault("battery-low", at=0.0)], start=(20.0, -20.0))
    text, events = run(sc)
    assert "I recharged the battery." in text
    assert "The battery is not low after all." not in text
    assert not [e for e in events if e["type"] == "act" and e["phase"] == "abort"]


def test_of_two_recharging_stations_the_robot_goes_to_the_nearest_whatever_the_seed() -> None:
    far = zone("Z5", "recharge", 200.0, 410.0, 220.0, 420.0)
    low = [Fault("battery-low", at=100.0)]
    for seed in range(1, 7):
        sc = three_objects(zones=[*appendix_a_zones(), far], faults=low, seed=seed)
        text, events = run(sc)
        assert "I am going to Z3." in text and "I am going to Z5." not in text, seed
        assert not events[-1]["battery_dead"], seed


def test_after_a_false_battery_reading_the_user_can_still_have_the_battery_recharged() -> None:
    from uxo.world.scenario import builtin_scenario

    sc = replace(builtin_scenario("false-battery-low"),
                 commands=("Clear the field.", "@300 Recharge the battery now."))
    text, _events = run(sc)
    after = text[text.index(": Recharge the battery now."):]
    assert "I recharged the battery." in after
    assert "I gave up recharging the battery." not in after


def test_a_robot_whose_battery_goes_flat_says_so_asks_for_help_and_starts_nothing_more() -> None:
    # The station is too far for what is left in the battery when it goes low.
    text, events = run(three_objects(battery=10.0, battery_low=5.0, drain_per_metre=0.2))
    i = text.index("**<<<THE BATTERY IS FLAT>>>.**")
    after = text[i:]
    assert "The battery is flat." in after
    assert "I cannot move any more: please come and recharge me." in after
    flat_at = next(
        e["t"] for e in events if e["type"] == "percept" and e["percept"] == "battery-flat"
    )
    assert not [
        e
        for e in events
        if e["type"] == "act"
        and e["phase"] == "start"
        and e["t"] > flat_at
        and not e["act"].startswith("say(")
    ]
    assert events[-1]["status"] == "aborted"


def test_a_robot_that_starts_with_a_flat_battery_says_so_and_gives_up_the_task() -> None:
    text, events = run(three_objects(battery_start=0.0))
    assert "I cannot move any more: please come and recharge me." in text
    assert "I cannot clear the field: the battery is flat." in text
    assert events[-1]["status"] == "aborted"


def test_with_a_flat_battery_a_command_is_given_up_at_once_without_starting_an_act() -> None:
    # (The robot starts in Z2, parked: it would need not go there, nor park. Z4 and Z3 it
    # must drive to.)
    sc = three_objects("Clear the field.", "Go to Z4.", "Recharge the battery.", battery_start=0.0)
    text, events = run(sc)
    for said, answer in (
        (": Go to Z4.", "I cannot go to Z4: the battery is flat."),
        (": Recharge the battery.", "I cannot recharge the battery: the battery is flat."),
    ):
        i = text.index(said)
        assert text[i + 1] == answer
    assert "I am going to Z4." not in text and "I could not go to Z4." not in text
    assert not [
        e for e in events if e["type"] == "act" and e["phase"] == "start" and e["act"] == "Goto(Z4)"
    ]


def test_a_task_waiting_behind_a_recharge_when_the_battery_goes_flat_is_said_to_be_given_up() -> None:  # noqa: E501 - the test name is its sentence
    text, events = run(three_objects(battery_start=0.5))
    assert "I gave up clearing the field." in text
    assert "I cannot move any more: please come and recharge me." in text
    assert events[-1]["status"] == "aborted"


def test_a_battery_flat_at_the_recharging_station_is_recharged_there_without_a_call_for_help() -> None:  # noqa: E501 - the test name is its sentence
    sc = three_objects(battery_start=0.0, start=(10.0, -20.0))  # in Z3, the station
    text, _ = run(sc)
    assert "I gave up my task, and I am recharging the battery here." in text
    assert "I cannot move any more: please come and recharge me." not in text
    assert "I recharged the battery." in text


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
    assert answers == [
        "Yes, the battery is full.",
        "No, the battery is not full.",
        "Yes, the battery is full.",
    ]


def test_a_real_low_battery_sensed_while_recharging_is_not_taken_for_a_false_reading() -> None:
    faults = [
        Fault("battery-low", on="start:Search"),
        Fault("battery-low", on="start:Recharge-battery", after=5.0),
    ]
    text, events = run(explorers_map(faults=faults))
    assert "The battery is not low after all." not in text
    assert not [e for e in events if e["type"] == "percept" and e["percept"] == "battery-ok"]
    assert not [e for e in events if e["type"] == "act" and e["act"] == "Recharge-battery"
                and e["phase"] in ("abort", "stop")]
    assert "I recharged the battery." in text
    assert events[-1]["status"] == "done"


def battery_beliefs_never_clash(events: list[dict[str, Any]]) -> bool:
    """Replay the belief records of the battery.

    Are Battery-full and Battery-low ever believed together?
    """
    held: set[str] = set()
    for e in events:
        if e["type"] == "belief" and e["prop"] in ("Battery-full", "Battery-low"):
            (held.add if e["op"] == "assert" else held.discard)(e["prop"])
            if len(held) == 2:
                return False
    return True


def test_a_battery_low_sensed_in_the_instant_the_battery_went_full_makes_it_low_not_full_and_low() -> None:  # noqa: E501 - the test name is its sentence
    for second in ("false-battery-low", "battery-low"):
        faults = [Fault("battery-low", on="start:Search"), Fault(second, on="end:Recharge-battery")]
        text, events = run(explorers_map(faults=faults))
        assert not [s for s in text if "full" in s and "low" in s], second
        assert battery_beliefs_never_clash(events), second
        # The later reading wins, and is acted on: the robot recharges again.
        i = text.index("**<<<THE BATTERY IS LOW>>>.**", text.index("I am recharging the battery."))
        assert text[i + 1: i + 3] == ["The battery is low.", "I am recharging the battery."], second
        assert "The battery is full." in text[i:], second
        assert events[-1]["status"] == "done" and events[-1]["battery_min"] > 20.0, second


def _out_of_reach(command: str) -> tuple[list[str], Events]:
    # 200 m of driving from full to the low mark; the second UXO is some 430 m from the
    # station: it cannot be reached on one charge above the mark.
    return run(
        appendix_a(
            command,
            objects=[uxo(20.0, 50.0), uxo(200.0, 390.0)],
            battery=100.0,
            battery_low=80.0,
            drain_per_metre=0.1,
            blast_radius=40.0,
            charge_delay=90.0,
        )
    )


def test_a_task_out_of_reach_of_one_charge_is_given_up_not_recharged_for_ever() -> None:
    for command in ("Clear the field.", "Blow up the UXOs."):
        text, events = _out_of_reach(command)
        end = events[-1]
        assert end["status"] == "aborted", command
        assert end["t"] < 20_000, command
        recharges = [e for e in events if e["type"] == "act" and e["phase"] == "end"
                     and e["act"] == "Recharge-battery"]
        assert 2 <= len(recharges) <= 4, command
        assert any("out of reach of one charge" in line for line in text), command
        assert not end["battery_dead"]
        assert end["uxo"]["in_field"] == 1  # the near UXO is disposed of, the far one is not


def test_a_battery_that_falls_low_on_the_way_again_and_again_is_recharged_each_time() -> None:
    # Each of the first three searches starts with the battery falling to its low mark at
    # once (a failing cell, not the task's use of it): the meter shows the acts drew almost
    # nothing, so the task is not out of reach of one charge, and is not given up.
    faults = [Fault("battery-low", on="start:Search", nth=n) for n in (1, 2, 3)]
    text, events = run(appendix_a("Clear the field.", objects=TWO_UXOS, faults=faults))
    assert not any("out of reach of one charge" in line for line in text)
    recharges = [e for e in events if e["type"] == "act" and e["phase"] == "end"
                 and e["act"] == "Recharge-battery"]
    assert len(recharges) >= 3
    assert events[-1]["status"] == "done"
    assert events[-1]["uxo"]["in_dropoff"] == 2
