"""Commands joined by "and then": the second waits for the task of the first (issue 18).

"Clear the field." is done through the policies its plan adopts; the act after it in a
cascade begins only once the field is cleared and the robot has parked.
"""

from __future__ import annotations

from dataclasses import replace

from mission_helpers import run, shipped, started


def test_clear_the_field_and_then_park_parks_only_once_the_field_is_cleared() -> None:
    sc = replace(
        shipped("appendix-a-gather"), commands=("Go to Z3.", "Clear the field and then park.")
    )
    text, events = run(sc)
    acts = started(events)
    first = acts.index("Search")
    assert "Goto(Z2)" not in acts[:first] and "Turn-to(Z2)" not in acts[:first]
    assert "I am turning to Z2." not in text[:text.index("I am searching.")]
    assert events[-1]["status"] == "done" and events[-1]["uxo"]["in_dropoff"] == 2


def test_the_act_after_clearing_the_field_begins_once_every_uxo_is_dropped_and_the_robot_parked() -> None:  # noqa: E501 - the test name is its sentence
    sc = replace(shipped("appendix-a-gather"), commands=("Clear the field and then go to Z3.",))
    text, events = run(sc)
    acts = started(events)
    last_drop = max(i for i, a in enumerate(acts) if a == "Drop")
    parked = acts.index("Goto(Z2)", last_drop)
    assert acts[parked + 1:] == ["Goto(Z3)"]
    assert "I am in Z3." in text[-3:] and events[-1]["status"] == "done"


def test_stop_gives_up_a_cascade_waiting_for_the_field_to_be_cleared() -> None:
    sc = replace(
        shipped("appendix-a-gather"), commands=("Clear the field and then go to Z3.", "@300 Stop.")
    )
    _text, events = run(sc)
    assert "Goto(Z3)" not in started(events)
    assert events[-1]["status"] == "aborted"
