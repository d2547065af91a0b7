"""Answers to questions, from the knowledge base, the on-going acts and explanations."""

from __future__ import annotations

from dataclasses import dataclass

from english_helpers import reply, t
from sneps.english import Explanation, Lexicon
from sneps.terms import Term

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
    assert reply(
        "Why are you going to Z3?", lex, now, ongoing=["Goto(Z3)"], why={"Goto(Z3)": why}
    ) == (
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
    assert reply(
        "Why are you dropping the UXO?", lex, now, ongoing=["Drop"], why={"Drop": why}
    ) == (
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
    assert (
        reply("Why are you hiding?", lex, ongoing=["Hide"]) == "I am hiding, but I do not know why."
    )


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
    assert (
        reply(
            "Why are you recharging the battery?",
            lex,
            ["Battery-low"],
            ongoing=["Recharge-battery"],
            why={"Recharge-battery": why},
        )
        == "I am recharging the battery, because the battery is low."
    )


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


def test_where_are_you_going_names_the_trip_and_what_it_is_for(lex: Lexicon) -> None:
    why = Explanation(act=t("Goto(Z3)"), purpose=t("Recharge-battery"), how="precondition")
    assert reply("Where are you going?", lex, ongoing=["Goto(Z3)", "Talk-to(you)"],
                 why={"Goto(Z3)": why}) == "I am going to Z3 to recharge the battery."
    assert (
        reply("Where are you going?", lex, ongoing=["Search"])
        == "I am not going anywhere: I am searching."
    )
    assert reply("Where are you going?", lex) == "I am not going anywhere."


def test_are_you_doing_an_act_is_answered_yes_or_no_with_what_is_done(lex: Lexicon) -> None:
    assert reply("Are you searching?", lex, ongoing=["Search"]) == "Yes, I am searching."
    assert reply("Are you going to Z3?", lex, ongoing=["Search"]) == "No, I am searching."
    assert reply("Are you searching?", lex) == "No, I am not doing anything."
    # a complex act is being done when the executive explains it
    why = Explanation(act=t("Clear-field"), how="command")
    assert reply(
        "Are you clearing the field?", lex, ongoing=["Search"], why={"Clear-field": why}
    ) == ("Yes, I am clearing the field.")


def test_how_is_the_battery_says_what_holds_of_the_battery(lex: Lexicon) -> None:
    assert reply("How is the battery?", lex, ["Battery-low"]) == "The battery is low."
    assert reply("What's your battery level?", lex, ["~Battery-full"]) == "The battery is not full."
    assert reply("How is your battery?", lex) == "I do not know how my battery is."


def test_how_are_you_says_the_states_that_hold_and_what_it_is_doing(lex: Lexicon) -> None:
    assert reply(
        "How are you?", lex, ["In(Z1)", "Empty-handed", "~Battery-full"], ongoing=["Search"]
    ) == ("I am in Z1, I am empty handed and the battery is not full. I am searching.")
    # what holds of the battery says enough: not also what does not
    assert reply("How are you?", lex, ["Battery-low", "~Battery-full"]) == (
        "The battery is low. I am not doing anything.")


def test_help_says_what_the_agent_can_do_from_its_lexicon(lex: Lexicon) -> None:
    said = reply("What can you do?", lex)
    assert said.startswith(
        "I can clear the field, blow up the UXOs, park, wait some number of seconds, go to Z1, "
        "Z2, Z3 or Z4,"
    )
    assert "talk to you or Bill" in said and 'say "Stop."' in said
    assert reply("Hi!", lex).startswith(
        "Hello. I can clear the field, blow up the UXOs, park and wait some number of seconds"
    )
    assert reply("Thanks.", lex) == "You are welcome."


def test_where_is_a_zone_says_its_role(lex: Lexicon) -> None:
    assert reply("Where is the recharging station?", lex) == "Z3 is the recharging station."
    assert reply("What zones do you know?", lex) == (
        "I know Z1 (the field), Z2 (the parking zone), Z3 (the recharging station) and Z4 (the "
        "drop-off zone)."
    )


def test_what_are_you_trying_to_do_follows_the_purposes_to_the_top(lex: Lexicon) -> None:
    why = {"Goto(Z1)": Explanation(act=t("Goto(Z1)"), purpose=t("Search"), how="precondition"),
           "Search": Explanation(act=t("Search"), purpose=t("Clear-field"), how="plan"),
           "Clear-field": Explanation(act=t("Clear-field"), how="command")}
    assert (
        reply("What are you trying to do?", lex, ongoing=["Goto(Z1)"], why=why)
        == "I am trying to clear the field."
    )


def test_why_did_you_about_an_act_over_says_the_reasons_are_not_kept(lex: Lexicon) -> None:
    assert reply("Why did you go to Z3?", lex) == (
        "I do not remember why I went to Z3: I can say why I do what I am doing now.")
