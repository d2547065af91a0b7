"""What comes in the middle of a task.

Faults of the motors and the battery, obstacles, "Stop." and second commands; the task goes on, is
given up, or is given again.
"""

from __future__ import annotations

from mission_helpers import (
    TWO_UXOS,
    Events,
    appendix_a,
    run,
    three_objects,
)
from uxo.world import Fault


def test_the_agent_says_its_motors_are_serviced_when_they_are() -> None:
    faults = [Fault("motor-fault", at=100.0), Fault("motor-repair", at=300.0)]
    text, _ = run(three_objects("Clear the field.", "@400 Clear the field.", faults=faults))
    assert "My motors are serviced. I am ready for a new task." in text


def test_after_stop_the_task_does_not_restart_by_itself_and_can_be_given_again() -> None:
    sc = three_objects("Clear the field.", "@40 Stop.", "@300 Drop the UXO.")
    text, events = run(sc)
    after = text[text.index(": Stop."):]
    assert "I am searching." not in after
    sc = three_objects("Clear the field.", "@40 Stop.", "@200 Clear the field.")
    text, events = run(sc)
    assert events[-1]["uxo"]["in_dropoff"] == 2


def test_a_second_command_in_the_middle_of_a_task_does_not_make_the_robot_shuttle_for_ever() -> None:  # noqa: E501 - the test name is its sentence
    # Dropping (ready in the drop-off zone) and going back to search (for the new command)
    # are not ranked: the act that can be done here goes first, instead of each undoing
    # the precondition of the other.
    sc = three_objects(
        "Clear the field.", "@100 Search.", drain_per_metre=0.0, drain_per_second=0.0
    )
    text, events = run(sc)
    assert text.count("I went to Z4.") < 10
    assert events[-1]["uxo"]["in_dropoff"] == 2


def test_the_task_given_again_while_holding_a_uxo_drops_it_and_goes_on() -> None:
    _text, events = run(three_objects("Clear the field.", "@100 Stop.", "@200 Clear the field."))
    assert events[-1]["uxo"]["in_dropoff"] == 2 and events[-1]["uxo"]["held"] == 0


def test_a_trip_under_way_is_not_stopped_and_begun_again_for_a_second_command_that_needs_it() -> None:  # noqa: E501 - the test name is its sentence
    # "Blow up the UXOs." while going to the field for "Clear the field.": the new search
    # needs the same trip. Its precondition cascade, not yet begun, was taken for an act
    # ready here, and put before the trip: Goto(Z1) was stopped and started again at once.
    sc = three_objects("Clear the field.", "@10 Blow up the UXOs.")
    text, events = run(sc)
    at_10 = [(e["act"], e["phase"]) for e in events if e["type"] == "act" and e["t"] == 10.0]
    assert ("Goto(Z1)", "stop") not in at_10
    assert text.count("I am going to Z1.") == 1


def test_a_command_given_while_a_motor_needs_service_is_answered_not_dropped_in_silence() -> None:
    faults = [Fault("motor-fault", at=100.0)]
    text, _ = run(three_objects("Clear the field.", "@200 Clear the field.", faults=faults))
    i = text.index(": Clear the field.", 1)
    assert text[i + 1] == "I cannot clear the field: a motor needs service."


MOTOR = (Fault("motor-fault", on="start:Goto(Z4)", after=60.0), Fault("motor-repair", at=500.0))


def test_a_task_given_up_is_behind_the_agent_once_a_later_command_completes() -> None:
    text, events = run(three_objects("Clear the field.", "@600 Go to Z3.", faults=MOTOR))
    assert "Please send someone to service my motors." in text and "I went to Z3." in text
    assert events[-1]["status"] == "done"
    # Told before the motors are serviced, the command is given up too: the run is aborted.
    text, events = run(three_objects("Clear the field.", "@300 Go to Z3.", faults=MOTOR))
    assert "I cannot go to Z3: a motor needs service." in text and events[-1]["status"] == "aborted"
    # And a task given up by "Stop." is behind the agent once the task given again is done.
    _, events = run(three_objects("Clear the field.", "@100 Stop.", "@200 Clear the field."))
    assert events[-1]["status"] == "done" and events[-1]["uxo"]["in_dropoff"] == 2


def test_a_task_that_cannot_be_carried_out_does_not_end_the_run_as_done() -> None:
    obstacles = [Fault("obstacle", at=float(t)) for t in (10, 12, 14, 16)]
    _, events = run(three_objects(faults=obstacles))
    assert events[-1]["status"] == "incomplete"


def _gather(*commands: str, faults: tuple[Fault, ...] = ()) -> tuple[list[str], Events]:
    return run(appendix_a(*commands, objects=TWO_UXOS, faults=faults))


def test_a_motor_repair_due_after_the_task_was_given_up_still_happens_before_the_run_ends() -> None:
    faults = (
        Fault("motor-fault", on="end:Pick-up"),
        Fault("motor-repair", on="end:Pick-up", after=50.0),
    )
    text, events = _gather("Clear the field.", faults=faults)
    assert "My motors are serviced. I am ready for a new task." in text
    end = events[-1]
    assert end["status"] == "aborted"  # the task given up is still the last word
    assert end["t"] >= 50.0


def test_a_fault_due_after_the_task_is_done_happens_and_the_agent_deals_with_it() -> None:
    text, events = _gather("Clear the field.", faults=(Fault("battery-low", at=3000.0),))
    end = events[-1]
    assert end["t"] > 3000.0 and end["status"] == "done"
    assert text[-1] == "The battery is full."


def test_a_motor_fault_due_after_every_task_is_done_gives_up_nothing_and_the_run_is_done() -> None:
    text, events = _gather("Clear the field.", faults=(Fault("motor-fault", at=3000.0),))
    assert "Please send someone to service my motors." in text
    end = events[-1]
    assert end["status"] == "done" and end["uxo"]["in_dropoff"] == 2
