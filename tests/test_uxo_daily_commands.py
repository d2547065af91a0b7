"""Commands and questions a new user tries (issue 18), in the phrasings of a few people.

"Continue." after "Stop.", "Wait 10 seconds.", "What is the battery level?", "How many UXOs
are left?".
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from english_helpers import uxo_lexicon
from mission_helpers import run, shipped
from sneps.english import NotUnderstood, Perform, ResumeCommand, understand
from sneps.snepslog import parse_term


def _replies(text: list[str], said: str) -> list[str]:
    """The lines after the user's last ``said`` up to the next input."""
    i = len(text) - 1 - text[::-1].index(f": {said}")
    out: list[str] = []
    for line in text[i + 1:]:
        if line.startswith(": "):
            break
        out.append(line)
    return out


@pytest.mark.parametrize("said", [
    "Continue.", "continue", "Carry on.", "Go on, please.", "Please continue what you were doing.",
    "Resume the mission.", "Keep going!", "OK, go ahead.", "Continue where you left off.",
])
def test_continue_on_its_own_is_understood_as_taking_up_what_was_stopped(said: str) -> None:
    assert understand(said, uxo_lexicon()) == ResumeCommand()


def test_continue_with_an_act_is_still_that_act() -> None:
    assert understand("Continue searching.", uxo_lexicon()) == Perform(parse_term("Search"))


def test_continue_takes_up_again_the_task_stop_gave_up() -> None:
    sc = replace(shipped("appendix-a-gather"), commands=(
        "Clear the field.", "@200 Stop.", "@210 Carry on."))
    text, events = run(sc)
    assert _replies(text, "Carry on.")[0] == "I am going on: I will clear the field."
    assert [e["text"] for e in events if e["type"] == "input"][-1] == "Carry on."
    end = [e for e in events if e["type"] == "end"][-1]
    assert end["status"] == "done" and end["uxo"]["in_field"] == 0


@pytest.mark.parametrize(("commands", "reply"), [
    (("Continue.",), "Nothing was stopped, so there is nothing to continue."),
    (("Go to Z1.", "@1 Go on."), "Nothing was stopped: I am going on with what I am doing."),
    (("Go to Z1.", "@5 Stop.", "@6 Continue.", "@100 Continue."),
     "Nothing was stopped, so there is nothing to continue."),
])
def test_continue_with_nothing_stopped_says_so(commands: tuple[str, ...], reply: str) -> None:
    text, _ = run(replace(shipped("appendix-a-gather"), commands=commands))
    last = commands[-1].split(" ", 1)[-1] if commands[-1].startswith("@") else commands[-1]
    assert _replies(text, last)[0] == reply


@pytest.mark.parametrize(("said", "seconds"), [
    ("Wait 10 seconds.", "10"), ("Please wait for 10 seconds.", "10"), ("wait 1 second", "1"),
    ("Could you wait 2.5 seconds?", "2.5"), ("Pause for 30 seconds.", "30"),
    ("Stay here for 5 seconds, please.", "5"),
])
def test_wait_a_number_of_seconds_is_the_wait_act(said: str, seconds: str) -> None:
    assert understand(said, uxo_lexicon()) == Perform(parse_term(f"Wait({seconds})"))


def test_wait_without_a_number_says_what_it_needs() -> None:
    u = understand("Wait.", uxo_lexicon())
    assert isinstance(u, NotUnderstood) and "wait some number of seconds" in u.message


def test_waiting_is_said_and_takes_its_seconds() -> None:
    sc = replace(shipped("appendix-a-gather"), commands=(
        "Wait 10 seconds.", "@5 What are you doing?", "@12 What are you doing?"))
    text, events = run(sc)
    assert _replies(text, "Wait 10 seconds.") == ["I will wait 10 seconds."]
    acts = [(e["t"], e["phase"]) for e in events if e["type"] == "act" and e["act"] == "Wait(10)"]
    assert acts == [(0.0, "start"), (10.0, "end")]
    i = text.index(": What are you doing?")
    assert text[i + 1] == "I am waiting 10 seconds."
    assert text[i + 3] == "I am not doing anything."
