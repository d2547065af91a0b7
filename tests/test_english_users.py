"""What new users typed at the agent's prompt: natural phrasings, politeness, questions the
agent did not understand, and the reasons of an act whose cause is gone."""

from __future__ import annotations

import io

import pytest

from english_helpers import LEXICON_PATH, NAMES, ROLES, reply, t
from sneps.english import (
    Ask,
    Explanation,
    Lexicon,
    NotUnderstood,
    Perform,
    StopCommand,
    Tell,
    understand,
)
from sneps.english.lexicon import past_of, words_of
from uxo.cli import Transcript
from uxo.mission import Mission
from uxo.world import builtin_scenario


@pytest.fixture(scope="module")
def lex() -> Lexicon:
    return Lexicon.load(LEXICON_PATH).with_names(ROLES, names=NAMES)


# --------------------------------------------------------------------------- commands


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
def test_politeness_before_and_after_a_command_does_not_change_the_act(lex: Lexicon, text: str, act: str) -> None:
    assert understand(text, lex) == Perform(t(act)), text


@pytest.mark.parametrize("text", ["Go and recharge.", "Go recharge.", "Please go and recharge the battery."])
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


def test_a_command_for_something_the_agent_cannot_do_says_what_it_can_do_with_that_verb(lex: Lexicon) -> None:
    # The knowledge has no act for clearing one zone: the agent says it clears the field.
    assert understand("Clear Z1.", lex) == NotUnderstood("I do not know how to clear Z1. I can clear the field.")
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
        "I cannot be told not to do something. Tell me what has higher priority than talking to Bill instead.")


def test_always_in_a_policy_is_the_policy(lex: Lexicon) -> None:
    u = understand("Always recharge when the battery is low.", lex)
    assert isinstance(u, Tell)
    assert u.terms == (t("wheneverdo(Battery-low, Recharge-battery)"),)


# --------------------------------------------------------------------------- questions understood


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
def test_yes_no_questions_in_other_words_ask_about_the_state(lex: Lexicon, text: str, state: str) -> None:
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


# --------------------------------------------------------------------------- answers


def test_where_are_you_going_names_the_trip_and_what_it_is_for(lex: Lexicon) -> None:
    why = Explanation(act=t("Goto(Z3)"), purpose=t("Recharge-battery"), how="precondition")
    assert reply("Where are you going?", lex, ongoing=["Goto(Z3)", "Talk-to(you)"],
                 why={"Goto(Z3)": why}) == "I am going to Z3 to recharge the battery."
    assert reply("Where are you going?", lex, ongoing=["Search"]) == "I am not going anywhere: I am searching."
    assert reply("Where are you going?", lex) == "I am not going anywhere."


def test_are_you_doing_an_act_is_answered_yes_or_no_with_what_is_done(lex: Lexicon) -> None:
    assert reply("Are you searching?", lex, ongoing=["Search"]) == "Yes, I am searching."
    assert reply("Are you going to Z3?", lex, ongoing=["Search"]) == "No, I am searching."
    assert reply("Are you searching?", lex) == "No, I am not doing anything."
    # a complex act is being done when the executive explains it
    why = Explanation(act=t("Clear-field"), how="command")
    assert reply("Are you clearing the field?", lex, ongoing=["Search"], why={"Clear-field": why}) == (
        "Yes, I am clearing the field.")


def test_how_is_the_battery_says_what_holds_of_the_battery(lex: Lexicon) -> None:
    assert reply("How is the battery?", lex, ["Battery-low"]) == "The battery is low."
    assert reply("What's your battery level?", lex, ["~Battery-full"]) == "The battery is not full."
    assert reply("How is your battery?", lex) == "I do not know how my battery is."


def test_how_are_you_says_the_states_that_hold_and_what_it_is_doing(lex: Lexicon) -> None:
    assert reply("How are you?", lex, ["In(Z1)", "Empty-handed", "~Battery-full"], ongoing=["Search"]) == (
        "I am in Z1, I am empty handed and the battery is not full. I am searching.")
    # what holds of the battery says enough: not also what does not
    assert reply("How are you?", lex, ["Battery-low", "~Battery-full"]) == (
        "The battery is low. I am not doing anything.")


def test_help_says_what_the_agent_can_do_from_its_lexicon(lex: Lexicon) -> None:
    said = reply("What can you do?", lex)
    assert said.startswith("I can clear the field, blow up the UXOs, park, wait, go to Z1, Z2, Z3 or Z4,")
    assert "talk to you or Bill" in said and 'say "Stop."' in said
    assert reply("Hi!", lex).startswith("Hello. I can clear the field, blow up the UXOs, park and wait")
    assert reply("Thanks.", lex) == "You are welcome."


def test_where_is_a_zone_says_its_role(lex: Lexicon) -> None:
    assert reply("Where is the recharging station?", lex) == "Z3 is the recharging station."
    assert reply("What zones do you know?", lex) == (
        "I know Z1 (the field), Z2 (the parking zone), Z3 (the recharging station) and Z4 (the drop-off zone).")


def test_what_are_you_trying_to_do_follows_the_purposes_to_the_top(lex: Lexicon) -> None:
    why = {"Goto(Z1)": Explanation(act=t("Goto(Z1)"), purpose=t("Search"), how="precondition"),
           "Search": Explanation(act=t("Search"), purpose=t("Clear-field"), how="plan"),
           "Clear-field": Explanation(act=t("Clear-field"), how="command")}
    assert reply("What are you trying to do?", lex, ongoing=["Goto(Z1)"], why=why) == "I am trying to clear the field."


def test_why_did_you_about_an_act_over_says_the_reasons_are_not_kept(lex: Lexicon) -> None:
    assert reply("Why did you go to Z3?", lex) == (
        "I do not remember why I went to Z3: I can say why I do what I am doing now.")


# --------------------------------------------------------------------------- why, once its cause is gone


def test_the_past_of_a_statement_is_derived() -> None:
    def past(text: str) -> str | None:
        said = past_of(tuple(words_of(text)))
        return None if said is None else " ".join(str(w) for w in said)

    assert past("the battery is low") == "the battery was low"
    assert past("I am in Z4") == "I was in Z4"
    assert past("a motor needs service") == "a motor needed service"
    assert past("I have a UXO") == "I had a UXO"
    assert past("the charge did not go off") == "the charge did not go off"


def test_why_says_a_cause_that_no_longer_holds_in_the_past(lex: Lexicon) -> None:
    why = Explanation(act=t("Talk-to(you)"), how="policy", trigger=t("Battery-low"),
                      situation=(t("Battery-low"),))
    assert reply("Why are you talking to me?", lex, ["Battery-low"], ongoing=["Talk-to(you)"],
                 why={"Talk-to(you)": why}) == "I am talking to you, because the battery is low."
    assert reply("Why are you talking to me?", lex, ["Battery-full"], ongoing=["Talk-to(you)"],
                 why={"Talk-to(you)": why}) == "I am talking to you, because the battery was low."


def test_why_finds_the_gone_cause_of_an_act_started_by_a_policy_in_the_policies(lex: Lexicon) -> None:
    # The executive gives no trigger once it no longer holds; the policy that starts the act
    # says what it was.
    policies = ["wheneverdo(Battery-low, Talk-to(you))", "wheneverdo(Battery-low, Recharge-battery)"]
    why = Explanation(act=t("Talk-to(you)"), how="policy")
    assert reply("Why are you talking to me?", lex, [*policies, "Battery-full"], ongoing=["Talk-to(you)"],
                 why={"Talk-to(you)": why}) == "I am talking to you, because the battery was low."
    # and for an act done for it (going to the recharging station to recharge)
    whys = {"Goto(Z3)": Explanation(act=t("Goto(Z3)"), purpose=t("Recharge-battery"), how="precondition"),
            "Recharge-battery": Explanation(act=t("Recharge-battery"), how="policy")}
    assert reply("Why are you going to Z3?", lex, policies, ongoing=["Goto(Z3)"], why=whys) == (
        "I am going to Z3 to recharge the battery, because the battery was low.")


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
