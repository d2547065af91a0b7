"""Commands in English: politeness, synonyms, cascades, and commands the agent cannot take."""

from __future__ import annotations

import pytest

from english_helpers import t
from sneps.english import (
    Lexicon,
    NotUnderstood,
    Perform,
    StopCommand,
    Tell,
    understand,
)


@pytest.mark.parametrize(
    ("text", "act"),
    [
        ("Please clear the field.", "Clear-field"),
        ("Could you please clear the field for me?", "Clear-field"),
        ("Can you go to Z4?", "Goto(Z4)"),
        ("Would you recharge the battery, please?", "Recharge-battery"),
        ("Kindly go to the drop-off zone.", "Goto(Z4)"),
        ("I want you to blow up the UXOs.", "Blow-up"),
        ("I'd like you to park.", "Park"),
        ("Try to pick up the UXO.", "Pick-up"),
        ("Clear the field again, thanks.", "Clear-field"),
    ],
)
def test_politeness_before_and_after_a_command_does_not_change_the_act(
    lex: Lexicon, text: str, act: str
) -> None:
    assert understand(text, lex) == Perform(t(act)), text


@pytest.mark.parametrize(
    "text", ["Go and recharge.", "Go recharge.", "Please go and recharge the battery."]
)
def test_go_and_before_a_command_is_the_command(lex: Lexicon, text: str) -> None:
    assert understand(text, lex) == Perform(t("Recharge-battery"))


def test_commands_joined_by_and_or_then_are_one_cascade_as_the_lexicon_says(lex: Lexicon) -> None:
    assert understand("Go to Z4 and drop the UXO.", lex) == Perform(t("cascade(Goto(Z4), Drop)"))
    assert understand("Go to Z3, then recharge the battery and then talk to me.", lex) == Perform(
        t("cascade(Goto(Z3), Recharge-battery, Talk-to(you))"))
    assert understand("Go to Z4 and drop the UXO now.", lex) == Perform(
        t("cascade(Goto(Z4), Drop)"), urgent=True)


def test_starting_or_keeping_on_an_act_in_its_ing_form_is_the_command(lex: Lexicon) -> None:
    assert understand("Start clearing the field.", lex) == Perform(t("Clear-field"))
    assert understand("Keep searching.", lex) == Perform(t("Search"))


@pytest.mark.parametrize(
    ("text", "act"),
    [
        ("Destroy the UXOs.", "Blow-up"),
        ("Detonate the UXOs.", "Blow-up"),
        ("Collect the UXOs.", "Clear-field"),
        ("Search the field.", "Search"),
        ("Head for the recharging station.", "Goto(Z3)"),
        ("Go back to the field.", "Goto(Z1)"),
        ("Charge.", "Recharge-battery"),
        ("Take shelter.", "Hide"),
    ],
)
def test_synonyms_in_the_lexicon_are_commands(lex: Lexicon, text: str, act: str) -> None:
    assert understand(text, lex) == Perform(t(act)), text


def test_a_command_for_something_the_agent_cannot_do_says_what_it_can_do_with_that_verb(
    lex: Lexicon,
) -> None:
    # The knowledge has no act for clearing one zone: the agent says it clears the field.
    assert understand("Clear Z1.", lex) == NotUnderstood(
        "I do not know how to clear Z1. I can clear the field."
    )
    assert understand("Could you clear Z2, please?", lex) == NotUnderstood(
        "I do not know how to clear Z2. I can clear the field.")


def test_stopping_one_act_is_answered_with_what_stop_does(lex: Lexicon) -> None:
    assert understand("Stop searching.", lex) == NotUnderstood(
        'I cannot stop only searching: "Stop." stops everything I am doing.')
    assert understand("Stop moving.", lex) == NotUnderstood(
        'I cannot stop only one act: "Stop." stops everything I am doing.')
    assert understand("Cancel that.", lex) == StopCommand()
    assert understand("Stop it now, please.", lex) == StopCommand()


def test_a_command_not_to_do_something_is_answered_with_what_can_be_told(lex: Lexicon) -> None:
    assert understand("Don't talk to Bill.", lex) == NotUnderstood(
        "I cannot be told not to do something. Tell me what has higher priority than talking to "
        "Bill instead."
    )


def test_always_in_a_policy_is_the_policy(lex: Lexicon) -> None:
    u = understand("Always recharge when the battery is low.", lex)
    assert isinstance(u, Tell)
    assert u.terms == (t("wheneverdo(Battery-low, Recharge-battery)"),)
