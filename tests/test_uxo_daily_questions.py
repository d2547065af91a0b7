"""Questions and lines a new user tries (issue 18).

Why a state holds, and two sentences on one line, each in the phrasings of a few people.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from english_helpers import uxo_lexicon
from mission_helpers import run, shipped
from sneps.english import Ask, AskKind, understand
from sneps.english.sentences import sentences
from sneps.snepslog import parse_term


@pytest.mark.parametrize("said", [
    "Why are you holding the UXO?", "why are you carrying a UXO", "Why do you have the UXO?",
    "Why are you holding a UXO?", "Why are you carrying the UXO?",
])
def test_why_a_state_holds_is_asked_in_several_phrasings(said: str) -> None:
    assert understand(said, uxo_lexicon()) == Ask(AskKind.WHY, parse_term("Holding(UXO)"))


def test_why_the_robot_holds_the_uxo_is_answered_with_the_act_that_made_it_so() -> None:
    sc = replace(shipped("appendix-a-gather"), commands=(
        "Why are you holding the UXO?", "Go to Z1.", "Why are you at the field?",
        "Search.", "Pick up the UXO.", "Why are you carrying a UXO?", "Why are you in Z1?"))
    text, _ = run(sc)

    def reply(q: str) -> str:
        return text[text.index(f": {q}") + 1]

    assert reply("Why are you holding the UXO?") == "I am not holding the UXO."
    assert reply("Why are you at the field?") == "I am at the field because I am in Z1."
    assert reply("Why are you carrying a UXO?") == (
        "I am holding the UXO because I picked up the UXO."
    )
    assert reply("Why are you in Z1?") == "I am in Z1 because I went to Z1."


@pytest.mark.parametrize(("line", "parts"), [
    ("Where are you? What are you doing?", ["Where are you?", "What are you doing?"]),
    ("Go to Z3. Where are you going?", ["Go to Z3.", "Where are you going?"]),
    ("Stop!  Where are you?", ["Stop!", "Where are you?"]),
    ("Wait 10.5 seconds.", ["Wait 10.5 seconds."]),
    ("where are you", ["where are you"]),
    ("   ", []),
])
def test_a_line_is_split_into_its_sentences(line: str, parts: list[str]) -> None:
    assert sentences(line) == parts


def test_two_sentences_on_one_line_are_both_answered() -> None:
    sc = replace(shipped("appendix-a-gather"), commands=(
        "Where are you? What are you doing?", "Is the battery low? How is the battery?"))
    text, events = run(sc)
    i = text.index(": Where are you? What are you doing?")
    assert text[i + 1:i + 3] == ["I am in Z2.", "I am not doing anything."]
    j = text.index(": Is the battery low? How is the battery?")
    assert text[j + 1].startswith("No") and text[j + 2].startswith("The battery is full")
    assert [e["text"] for e in events if e["type"] == "input"] == [
        "Where are you?", "What are you doing?", "Is the battery low?", "How is the battery?"]
