"""The executive's warnings a user meets by a command are said in the agent's words.

"Pick up the UXO." far from any UXO is answered "I am not near a UXO, and I know of
nothing I can do about it.", not with the engine's `cannot achieve Near(UXO): no GoalPlan
for it`; the event log keeps the engine's words, and `--trace` shows them too (issue 18).
"""

from __future__ import annotations

import io
import json
from dataclasses import replace

from english_helpers import uxo_lexicon
from mission_helpers import shipped
from sneps.english import Lexicon
from sneps.english.troubles import say_trouble
from sneps.snepslog import parse_term
from uxo.cli import Transcript
from uxo.mission import Mission

ENGINE = "cannot achieve Near(UXO): no GoalPlan for it"
SAID = "I am not near a UXO, and I know of nothing I can do about it."


def _run(*commands: str, trace: bool = False) -> tuple[list[str], list[dict[str, object]]]:
    out, events = io.StringIO(), io.StringIO()
    sc = replace(shipped("appendix-a-gather"), commands=commands)
    Mission(sc, line=Transcript(out), events=events, trace=trace).run()
    return out.getvalue().splitlines(), [json.loads(x) for x in events.getvalue().splitlines()]


def test_picking_up_far_from_any_uxo_is_answered_in_english_not_in_the_engine_s_words() -> None:
    text, _ = _run("Go to Z3.", "Pick up the UXO.")
    i = text.index(": Pick up the UXO.")
    assert text[i + 1:i + 3] == [SAID, "I could not pick up the UXO."]
    assert not any(line.startswith("warning:") for line in text)


def test_the_event_log_keeps_the_engine_s_words_beside_what_the_agent_said() -> None:
    _, events = _run("Go to Z3.", "Pick up the UXO.")
    i = next(n for n, e in enumerate(events) if e["type"] == "warning")
    assert events[i]["message"] == ENGINE
    assert events[i + 1] == {"t": events[i]["t"], "type": "say", "text": SAID}


def test_with_trace_the_transcript_shows_the_engine_s_words_too() -> None:
    text, _ = _run("Go to Z3.", "Place a charge.", trace=True)
    assert f"warning: {ENGINE}" in text and SAID in text


def test_searching_with_every_field_cleared_says_why_it_cannot() -> None:
    text, _ = _run("Clear the field.", "Search.")
    i = text.index(": Search.")
    assert text[i + 1:i + 3] == ["I am not at the field, and I know of nothing I can do about it.",
                                 "I could not search."]


def _said(*cause: object, lexicon: Lexicon | None = None) -> str | None:
    terms = [parse_term(c) if isinstance(c, str) and c[0].isupper() else c for c in cause[1:]]
    return say_trouble((cause[0], *terms), lexicon or uxo_lexicon())


def test_each_warning_a_command_can_meet_has_its_english() -> None:
    assert _said("preconditions", "Drop", "At(drop-off)") == (
        "I tried three times to be ready to drop the UXO, and still I am not at the drop-off zone.")
    assert _said("cannot-go-on", "Clear-field", "Pick-up") == (
        "I cannot go on clearing the field: each time I come back to it, I cannot pick up the UXO.")
    assert _said("failed-again", "Goto(Z1)") == (
        "I tried to go to Z1 again and again, and it failed each time: I am giving it up.")
    assert _said("no-progress", "Search") == (
        "I gave up searching: it would have gone round in circles for ever.")
    assert _said("no-plan", "Park") == "I do not know how to park here."
    assert _said("priority-cycle", "Search", "Recharge-battery") == (
        "What I know of the priorities of searching and recharging the battery goes round in a "
        "circle: I take them as equal.")


def test_a_warning_the_lexicon_cannot_say_is_left_in_the_engine_s_words() -> None:
    assert _said("no-goal-plan", "Levitating") is None
    assert _said("no-plan", "Juggle(balls)") is None
    assert say_trouble(("a kind nobody gives", parse_term("Search")), uxo_lexicon()) is None
    assert say_trouble(None, uxo_lexicon()) is None and say_trouble((), uxo_lexicon()) is None


def test_another_domain_s_warnings_are_said_with_its_own_words() -> None:
    lamp = Lexicon.loads('[acts.Shine]\nverb = "shine"\n[states.Lit]\nsay = "the lamp is lit"\n')
    assert _said("no-goal-plan", "Lit", lexicon=lamp) == (
        "The lamp is not lit, and I know of nothing I can do about it.")
    assert _said("no-plan", "Shine", lexicon=lamp) == "I do not know how to shine here."
