"""Commands and questions a new user tries (issue 18), in the phrasings of a few people.

"Continue." after "Stop.", "Wait 10 seconds.", "What is the battery level?", "How many UXOs
are left?".
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from english_helpers import uxo_lexicon
from mission_helpers import run, shipped
from sneps.english import Ask, Lexicon, Perform, ResumeCommand, answer, understand
from sneps.inference import Reasoner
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


def test_waiting_is_said_and_takes_its_seconds() -> None:
    sc = replace(shipped("appendix-a-gather"), commands=(
        "Wait 10 seconds.", "@5 What are you doing?", "@6 How are you?",
        "@12 What are you doing?"))
    text, events = run(sc)
    assert _replies(text, "Wait 10 seconds.") == ["I will wait 10 seconds."]
    acts = [(e["t"], e["phase"]) for e in events if e["type"] == "act" and e["act"] == "Wait(10)"]
    assert acts == [(0.0, "start"), (10.0, "end")]
    i = text.index(": What are you doing?")
    assert text[i + 1] == "I am waiting 10 seconds."
    assert _replies(text, "How are you?")[0].endswith(" I am waiting 10 seconds.")
    assert _replies(text, "What are you doing?") == ["I am not doing anything."]


# --------------------------------------------------------------------------- how many, level

LAMP = """
[names]
kind = "room"

[acts.Shine]
verb = "shine"

[states.Bright]
args = ["room"]
say = "{0} is bright"

[states.Dark]
args = ["room"]
say = "{0} is dark"
hear = ["{0} is unlit"]

[states.Bulb-hot]
say = "the bulb is hot"

[questions.bright-count]
ask = ["how many {names} are bright", "how many {names} have you lit"]
count = "Bright"
zero = "No room is bright."
one = "Only {list} is bright."
say = "{value} rooms are bright: {list}."

[questions.heat]
ask = ["how hot is the bulb", "what is the bulb temperature"]
embedded = ["how hot the bulb is"]
reading = "heat"
subject = "the bulb"
say = "The bulb is at {value} degrees."
none = "I cannot feel the bulb."
"""


def _lamp_answer(said: str, beliefs: tuple[str, ...] = (),
                 read: dict[str, float] | None = None) -> str:
    lex = Lexicon.loads(LAMP).with_names({}, names=["hall", "attic", "cellar"])
    r = Reasoner()
    for b in beliefs:
        r.tell(parse_term(b))
    u = understand(said, lex)
    assert isinstance(u, Ask), u
    return answer(u, reasoner=r, ongoing=[], explain=lambda a: None, lexicon=lex,
                  read=None if read is None else read.get)


@pytest.mark.parametrize(("beliefs", "reply"), [
    ((), "No room is bright."),
    (("Bright(attic)",), "Only attic is bright."),
    (("Bright(hall)", "Bright(attic)", "~Bright(cellar)"), "2 rooms are bright: attic and hall."),
])
def test_how_many_counts_what_another_agent_believes(beliefs: tuple[str, ...],
                                                    reply: str) -> None:
    assert _lamp_answer("How many rooms are bright?", beliefs) == reply
    assert _lamp_answer("how many rooms have you lit", beliefs) == reply


@pytest.mark.parametrize(("beliefs", "reply"), [
    ((), "None that I know of."),
    (("Dark(cellar)", "Bright(hall)"), "One that I know of: cellar."),
    (("Dark(cellar)", "Dark(attic)"), "2 that I know of: attic and cellar."),
])
def test_how_many_of_any_state_of_a_name_is_derived_from_how_it_is_said(
        beliefs: tuple[str, ...], reply: str) -> None:
    assert _lamp_answer("How many rooms are dark?", beliefs) == reply
    assert _lamp_answer("how many rooms are unlit", beliefs) == reply
    assert _lamp_answer("Can you tell me how many rooms are dark?", beliefs) == reply


def test_a_reading_of_another_agents_body_is_said_with_its_number() -> None:
    assert _lamp_answer("How hot is the bulb?", read={"heat": 61.5}) == (
        "The bulb is at 61.5 degrees.")
    assert _lamp_answer("Tell me how hot the bulb is.", read={"heat": 40}) == (
        "The bulb is at 40 degrees.")


def test_without_a_reading_what_is_believed_of_its_subject_is_said() -> None:
    assert _lamp_answer("What is the bulb temperature?", ("Bulb-hot",), read={}) == (
        "The bulb is hot.")
    assert _lamp_answer("What is the bulb temperature?", read={}) == "I cannot feel the bulb."
    assert _lamp_answer("What is the bulb temperature?") == "I cannot feel the bulb."


@pytest.mark.parametrize("said", [
    "What is the battery level?", "What's your battery level?", "How much battery do you have?",
    "How much charge is left?", "How full is your battery?", "Can you tell me what the battery "
    "level is?", "What is the battery at?", "How charged is the battery?",
])
def test_the_battery_level_is_the_bodys_reading_in_percent(said: str) -> None:
    sc = replace(shipped("appendix-a-gather"), commands=(said,))
    text, events = run(sc)
    assert _replies(text, said) == ["The battery is at 100 percent."]
    assert not [e for e in events if e["type"] == "belief"]  # a reading is not believed


def test_the_battery_level_falls_as_the_robot_works() -> None:
    sc = replace(shipped("appendix-a-gather"), commands=(
        "Clear the field.", "@300 What is the battery level?"))
    text, _ = run(sc)
    level = _replies(text, "What is the battery level?")[0]
    assert level.startswith("The battery is at ") and level != "The battery is at 100 percent."


@pytest.mark.parametrize(("said", "before", "after"), [
    ("How many UXOs are left?",
     "I know of none left to dispose of; I see only what I search, so there may be more "
     "where I have not searched.",
     "I know of none left to dispose of; I see only what I search, so there may be more "
     "where I have not searched."),
    ("How many UXOs have you found?", "I have found no UXO yet; I see only what I search.",
     "I have found 2 UXOs so far; I see only what I search, so there may be more."),
    ("How many UXOs are there?", "I have found no UXO yet; I see only what I search.",
     "I have found 2 UXOs so far; I see only what I search, so there may be more."),
    ("How many UXOs have you disposed of?", "I have disposed of no UXO yet.",
     "I have disposed of 2 UXOs."),
    ("How many zones are cleared?", "None that I know of: I have not found any zone clear yet.",
     "One: Z1."),
])
def test_how_many_uxos_says_what_the_robot_has_sensed(said: str, before: str, after: str) -> None:
    sc = replace(shipped("appendix-a-gather"), commands=(said, "Clear the field.", said))
    text, _ = run(sc)
    i = text.index(f": {said}")
    assert text[i + 1] == before
    assert _replies(text, said) == [after]


def test_a_uxo_found_and_not_yet_disposed_of_is_left() -> None:
    sc = replace(shipped("appendix-a-gather"), commands=(
        "Go to Z1.", "Search.", "How many UXOs are left?", "How many are left?"))
    text, _ = run(sc)
    assert _replies(text, "How many UXOs are left?") == [
        "I know of one UXO I have not disposed of yet; I see only what I search, so there may "
        "be more."]
