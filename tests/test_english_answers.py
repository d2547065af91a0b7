"""Answers to questions, from the knowledge base, the on-going acts and explanations."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from english_helpers import LEXICON_PATH, ROLES, reply, t
from sneps.english import Explanation, Lexicon
from sneps.terms import Term


@pytest.fixture(scope="module")
def lex() -> Lexicon:
    return Lexicon.load(LEXICON_PATH).with_names(ROLES, names=["Z1", "Z2", "Z3", "Z4"])


# --------------------------------------------------------------------------- where, doing


def test_where_are_you_answers_from_in(lex: Lexicon) -> None:
    assert reply("Where are you?", lex, ["In(Z1)"]) == "I am in Z1."


def test_where_are_you_uses_inference(lex: Lexicon) -> None:
    assert reply("Where are you?", lex, ["Safe", "Safe => In(Z3)"]) == "I am in Z3."


def test_where_are_you_without_a_location_says_so(lex: Lexicon) -> None:
    assert reply("Where are you?", lex, ["Safe"]) == "I do not know where I am."


def test_what_are_you_doing_lists_the_on_going_reported_acts(lex: Lexicon) -> None:
    assert reply("What are you doing?", lex, ongoing=["Goto(Z3)", "Talk-to(you)"]) == (
        "I am going to Z3 and talking to you."
    )
    assert reply("What are you doing?", lex, ongoing=["Search"]) == "I am searching."


def test_what_are_you_doing_when_idle_or_only_in_unreported_acts(lex: Lexicon) -> None:
    assert reply("What are you doing?", lex) == "I am not doing anything."
    assert reply("What are you doing?", lex, ongoing=["Clear-field", "cascade(Search, Drop)"]) == (
        "I am not doing anything."
    )


# --------------------------------------------------------------------------- yes-no


def test_yes_when_the_state_is_believed(lex: Lexicon) -> None:
    assert reply("Is the battery low?", lex, ["Battery-low"]) == "Yes, the battery is low."
    assert reply("Are you holding the UXO?", lex, ["Holding(UXO)"]) == "Yes, I am holding the UXO."
    assert reply("Are you in Z1?", lex, ["In(Z1)"]) == "Yes, I am in Z1."


def test_yes_when_the_state_is_derived(lex: Lexicon) -> None:
    assert reply("Is Z1 cleared?", lex, ["Safe", "Safe => Cleared(Z1)"]) == "Yes, Z1 is cleared."


def test_no_when_the_negation_is_believed_or_derived(lex: Lexicon) -> None:
    assert reply("Is the battery low?", lex, ["~Battery-low"]) == "No, the battery is not low."
    assert reply("Are you safe?", lex, ["Explosion", "Explosion => ~Safe"]) == "No, I am not safe."
    assert reply("Does a motor need service?", lex, ["~Motor-fault"]) == (
        "No, a motor does not need service."
    )
    assert reply("Did you fail to go to Z3?", lex, ["~Failed(Goto(Z3))"]) == (
        "No, I did not fail to go to Z3."
    )


def test_no_with_where_it_is_for_a_state_held_in_one_place_at_a_time(lex: Lexicon) -> None:
    assert reply("Are you in Z1?", lex, ["In(Z3)"]) == "No, I am in Z3."
    assert reply("Are you looking at Z4?", lex, ["Facing(Z1)"]) == "No, I am looking at Z1."


def test_no_with_the_state_that_excludes_it(lex: Lexicon) -> None:
    assert reply("Is the battery low?", lex, ["Battery-full"]) == "No, the battery is full."
    assert reply("Are you holding the UXO?", lex, ["Empty-handed"]) == "No, I am empty handed."
    assert reply("Are you empty handed?", lex, ["Holding(UXO)"]) == "No, I am holding the UXO."


def test_i_do_not_know_when_neither_is_derivable(lex: Lexicon) -> None:
    assert reply("Is the battery low?", lex) == "I do not know whether the battery is low."
    assert reply("Are you in Z1?", lex) == "I do not know whether I am in Z1."


# --------------------------------------------------------------------------- why


def test_why_cites_the_purpose_the_situation_and_the_priority(lex: Lexicon) -> None:
    why = Explanation(
        act=t("Goto(Z3)"), purpose=t("Recharge-battery"), how="policy", trigger=t("Battery-low"),
        priorities=(t("Holds(p-higher(Recharge-battery, Search), NOW)"),),
        situation=(t("Battery-low"),),
    )
    now = ["Battery-low", "Holds(p-higher(Recharge-battery, Search), NOW)"]
    assert reply("Why are you going to Z3?", lex, now, ongoing=["Goto(Z3)"], why={"Goto(Z3)": why}) == (
        "I am going to Z3 to recharge the battery, because the battery is low, "
        "and recharging the battery has higher priority than searching."
    )


def test_why_dropping_first_cites_being_in_z4(lex: Lexicon) -> None:
    why = Explanation(
        act=t("Drop"), how="priority",
        priorities=(t("Holds(p-higher(Drop, Recharge-battery), NOW)"),),
        situation=(t("Role(Z4, drop-off)"), t("In(Z4)")),
    )
    now = ["In(Z4)", "Holds(p-higher(Drop, Recharge-battery), NOW)"]
    assert reply("Why are you dropping the UXO?", lex, now, ongoing=["Drop"], why={"Drop": why}) == (
        "I am dropping the UXO, because I am in Z4, "
        "and dropping the UXO has higher priority than recharging the battery."
    )


def test_why_for_a_step_of_a_plan_names_what_it_is_for(lex: Lexicon) -> None:
    why = Explanation(act=t("Search"), purpose=t("Clear-field"), how="plan")
    assert reply("Why are you searching?", lex, ongoing=["Search"], why={"Search": why}) == (
        "I am searching to clear the field."
    )


def test_why_for_a_command(lex: Lexicon) -> None:
    why = Explanation(act=t("Goto(Z3)"), how="command")
    assert reply("Why are you going to Z3?", lex, ongoing=["Goto(Z3)"], why={"Goto(Z3)": why}) == (
        "I am going to Z3, because you told me to."
    )


def test_why_for_an_act_not_being_done(lex: Lexicon) -> None:
    assert reply("Why are you going to Z3?", lex, ongoing=["Goto(Z1)"]) == "I am not going to Z3."


def test_why_for_an_act_being_done_without_an_explanation(lex: Lexicon) -> None:
    assert reply("Why are you hiding?", lex, ongoing=["Hide"]) == "I am hiding, but I do not know why."


@dataclass(frozen=True)
class OtherWhy:
    """The executive's own record, with Explanation's attributes."""

    act: Term
    purpose: Term | None
    how: str
    trigger: Term | None
    priorities: tuple[Term, ...]
    situation: tuple[Term, ...]


def test_any_explanation_with_the_same_attributes_is_accepted(lex: Lexicon) -> None:
    why = OtherWhy(t("Recharge-battery"), None, "policy", t("Battery-low"), (), (t("Battery-low"),))
    assert reply("Why are you recharging the battery?", lex, ["Battery-low"], ongoing=["Recharge-battery"],
                 why={"Recharge-battery": why}) == "I am recharging the battery, because the battery is low."


def test_parts_of_an_explanation_the_lexicon_cannot_say_are_left_out(lex: Lexicon) -> None:
    why = Explanation(
        act=t("Hide"), purpose=t("cascade(Search, Hide)"), how="priority",
        priorities=(t("Holds(p-higher(Hide, Finish-clearing), NOW)"),),
        situation=(t("Zone(Z1)"), t("Armed")),
    )
    assert reply("Why are you hiding?", lex, ["Armed"], ongoing=["Hide"], why={"Hide": why}) == (
        "I am hiding, because the charge is armed."
    )


def test_priorities_of_one_act_over_several_are_said_in_one_clause(lex: Lexicon) -> None:
    why = Explanation(
        act=t("Recharge-battery"), how="policy", trigger=t("Battery-low"),
        priorities=(t("Holds(p-higher(Recharge-battery, Search), NOW)"),
                    t("Holds(p-higher(Recharge-battery, Talk-to(you)), NOW)")),
        situation=(t("Battery-low"), t("In(Z3)")),
    )
    now = ["Battery-low", "In(Z3)", "Holds(p-higher(Recharge-battery, Search), NOW)",
           "Holds(p-higher(Recharge-battery, Talk-to(you)), NOW)"]
    assert reply("Why are you recharging the battery?", lex, now, ongoing=["Recharge-battery"],
                 why={"Recharge-battery": why}) == (
        "I am recharging the battery, because the battery is low and I am in Z3, and recharging "
        "the battery has higher priority than searching and talking to you."
    )
