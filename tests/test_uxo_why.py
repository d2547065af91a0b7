"""Why the agent is doing what it is doing, asked in the middle of a mission."""

from __future__ import annotations

import io

from mission_helpers import (
    run,
    three_objects,
)
from uxo.cli import Transcript
from uxo.mission import Mission
from uxo.world import Fault, builtin_scenario


def test_why_of_an_act_that_is_over_says_it_is_not_being_done() -> None:
    text, _ = run(three_objects("Clear the field.", "@2000 Why are you going to Z3?",
                                     "@2000 Why are you searching?"))
    i = text.index(": Why are you going to Z3?")
    assert text[i + 1] == "I am not going to Z3."
    assert text[i + 3] == "I am not searching."


def test_an_act_whose_preconditions_are_being_achieved_is_not_being_done_yet() -> None:
    text, _ = run(
        three_objects(
            "Clear the field.",
            "@10 Why are you searching?",
            "@10 Why are you clearing the field?",
            "@10 Why are you going to Z1?",
        )
    )
    i = text.index(": Why are you searching?")
    assert text[i + 1] == "I am not searching."
    assert text[i + 3] == "I am clearing the field, because you told me to."
    # Searching heads the cascade a policy scheduled when the robot was empty handed; since
    # an act keeps what it is done for through a decision (issue 16), the why says so.
    assert text[i + 5] == "I am going to Z1 to search, because I am empty handed."


def test_why_does_not_give_a_priority_that_put_the_act_first_once_and_no_longer_holds() -> None:
    # Dropping came before recharging at the drop-off zone, the first time; on the second
    # trip there, with a full battery and far from the zone, that is no reason.
    faults = [
        Fault("battery-low", on="start:Drop"),
        Fault("battery-low", on="start:Drop", nth=2, after=1.0),
    ]
    text, _ = run(three_objects("Clear the field.", "@550 Why are you going to Z4?", faults=faults))
    i = text.index(": Why are you going to Z4?")
    assert text[i + 1] == "I am going to Z4 to drop the UXO."


def test_why_are_you_talking_to_me_after_recharging_gives_the_battery_low_that_started_it() -> None:
    # Appendix A: the talking begun when the battery went low is stopped while recharging
    # and resumes after it, when the battery is no longer low.
    out = io.StringIO()
    Mission(builtin_scenario("appendix-a-gather"), line=Transcript(out)).run(
        ["Clear the field.", "@530 Why are you talking to me?", "@620 Why are you talking to me?"])
    lines = out.getvalue().splitlines()
    asked = [i for i, line in enumerate(lines) if line == ": Why are you talking to me?"]
    assert [lines[i + 1] for i in asked] == [
        "I am talking to you, because the battery is low.",
        "I am talking to you, because the battery was low.",
    ]
