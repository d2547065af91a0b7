"""Questions in English understood: natural phrasings of what the agent can be asked."""

from __future__ import annotations

import pytest

from english_helpers import t
from sneps.english import (
    Ask,
    Lexicon,
    Tell,
    understand,
)


@pytest.mark.parametrize(
    ("text", "kind"),
    [
        ("Where are you going?", "going"),
        ("Where are you heading now?", "going"),
        ("Where are you off to?", "going"),
        ("What are you doing now?", "doing"),
        ("What're you doing right now?", "doing"),
        ("What's going on?", "doing"),
        ("What are you up to?", "doing"),
        ("Tell me what you are doing.", "doing"),
        ("Can you tell me where you are?", "where"),
        ("How are you?", "status"),
        ("Are you OK?", "status"),
        ("Help.", "help"),
        ("What can you do?", "help"),
        ("Hello.", "hello"),
        ("Thank you.", "thanks"),
        ("Why?", "why"),
        ("What are you trying to do?", "goal"),
        ("Are you done?", "done"),
        ("What zones do you know?", "names"),
    ],
)
def test_natural_questions_are_understood(lex: Lexicon, text: str, kind: str) -> None:
    u = understand(text, lex)
    assert isinstance(u, Ask) and u.kind == kind, (text, u)


@pytest.mark.parametrize(
    ("text", "state"),
    [
        ("Are you carrying a UXO?", "Holding(UXO)"),
        ("Do you have the UXO?", "Holding(UXO)"),
        ("Are you holding anything?", "Holding(UXO)"),
        ("Is your battery dead?", "Battery-flat"),
        ("Is the battery charged?", "Battery-full"),
        ("Has Z1 been cleared?", "Cleared(Z1)"),
        ("Does your motor need service?", "Motor-fault"),
        ("Do you know whether the battery is low?", "Battery-low"),
        ("Are you looking at Z3?", "Facing(Z3)"),  # the state, not the act of turning to it
    ],
)
def test_yes_no_questions_in_other_words_ask_about_the_state(
    lex: Lexicon, text: str, state: str
) -> None:
    assert understand(text, lex) == Ask("yes-no", t(state)), text


def test_a_why_question_takes_the_ing_form_of_any_command(lex: Lexicon) -> None:
    assert understand("Why are you recharging?", lex) == Ask("why", t("Recharge-battery"))
    assert understand("Why are you heading to Z3?", lex) == Ask("why", t("Goto(Z3)"))
    # and a priority too
    u = understand("Recharging has higher priority than searching.", lex)
    assert isinstance(u, Tell) and u.terms == (t("Holds(p-higher(Recharge-battery, Search), NOW)"),)


def test_a_phrase_as_written_beats_one_made_from_a_command(lex: Lexicon) -> None:
    # "go to the parking zone" commands Park; "going to the parking zone" is still Goto(Z2).
    assert understand("Why are you going to the parking zone?", lex) == Ask("why", t("Goto(Z2)"))
