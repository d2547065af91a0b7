"""English in: commands, knowledge told, questions, and sentences not understood."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sneps.english import (
    Ask,
    Lexicon,
    NotUnderstood,
    Perform,
    ResumeCommand,
    StopCommand,
    Tell,
    Understood,
    grammar_text,
    understand,
)
from sneps.snepslog import parse_term
from sneps.terms import Term, num

LEXICON_PATH = Path(__file__).resolve().parents[1] / "src" / "uxo" / "lexicon.toml"
ROLES = {"field": "Z1", "parking": "Z2", "recharge": "Z3", "drop-off": "Z4", "safe": "Z5"}
NAMES = ["Z1", "Z2", "Z3", "Z4", "Z5"]


@pytest.fixture(scope="module")
def lex() -> Lexicon:
    return _shared()


def t(text: str) -> Term:
    return parse_term(text)


def heard(text: str, lex: Lexicon) -> Understood:
    return understand(text, lex)


# --------------------------------------------------------------------------- commands


@pytest.mark.parametrize(
    ("text", "act"),
    [
        ("Clear the field.", "Clear-field"),
        ("Blow up the UXOs.", "Blow-up"),
        ("Go to Z3.", "Goto(Z3)"),
        ("Go to the recharging station.", "Goto(Z3)"),
        ("Go to the drop-off zone.", "Goto(Z4)"),
        ("Go to the field.", "Goto(Z1)"),
        ("Go to the safe zone.", "Goto(Z5)"),
        ("Recharge the battery.", "Recharge-battery"),
        ("Talk to Bill.", "Talk-to(Bill)"),
        ("Talk to me.", "Talk-to(you)"),
        ("Search.", "Search"),
        ("Pick up the UXO.", "Pick-up"),
        ("Drop the UXO.", "Drop"),
        ("Turn to Z4.", "Turn-to(Z4)"),
        ("Hide.", "Hide"),
        ("Park.", "Park"),
        ("Place a charge.", "Place-charge"),
        ("Wait.", "Wait"),
    ],
)
def test_every_command_of_the_brief_is_a_perform_of_its_act(
    text: str, act: str, lex: Lexicon
) -> None:
    assert heard(text, lex) == Perform(t(act))


def test_go_to_the_parking_zone_is_parking_not_going_to_the_parking_zone_by_name(
    lex: Lexicon,
) -> None:
    assert heard("Go to the parking zone.", lex) == Perform(t("Park"))
    assert heard("Go to Z2.", lex) == Perform(t("Goto(Z2)"))


def test_now_makes_a_command_urgent(lex: Lexicon) -> None:
    assert heard("Go to Z3 now.", lex) == Perform(t("Goto(Z3)"), urgent=True)
    assert heard("Now go to Z3.", lex) == Perform(t("Goto(Z3)"), urgent=True)
    assert heard("Recharge the battery immediately", lex) == Perform(
        t("Recharge-battery"), urgent=True
    )
    assert heard("Go to Z3.", lex) == Perform(t("Goto(Z3)"), urgent=False)


@pytest.mark.parametrize(
    "text",
    ["Clear the field.", "clear the field", "CLEAR THE FIELD!", "  Clear   the  field .  ",
     "Please clear the field.", "Clear the field, please."],
)
def test_case_punctuation_spacing_and_please_do_not_matter(text: str, lex: Lexicon) -> None:
    assert heard(text, lex) == Perform(t("Clear-field"))


def test_zone_names_are_heard_in_any_case_and_keep_their_own(lex: Lexicon) -> None:
    assert heard("go to z3", lex) == Perform(t("Goto(Z3)"))


def test_zone_names_are_those_of_the_run(lex: Lexicon) -> None:
    other = Lexicon.load(LEXICON_PATH).with_names(
        {"field": "North-field", "recharge": "Dock"}, names=["North-field", "Dock", "Yard"]
    )
    assert heard("Go to Yard.", other) == Perform(t("Goto(Yard)"))
    assert heard("Go to the recharging station.", other) == Perform(t("Goto(Dock)"))
    assert heard("Turn to the field.", other) == Perform(t("Turn-to(North-field)"))
    assert isinstance(heard("Go to Z3.", other), NotUnderstood)


@pytest.mark.parametrize(
    "text",
    [
        "Stop.",
        "Stop what you are doing.",
        "stop",
        "Stop everything!",
        "Stop now.",
        "Please stop immediately.",
        "Stop what you are doing right now.",
    ],
)
def test_stop_and_stop_what_you_are_doing_are_the_stop_command(text: str, lex: Lexicon) -> None:
    assert heard(text, lex) == StopCommand()


@pytest.mark.parametrize(
    "text", ["Abort.", "Abort what you are doing.", "Give up.", "Please abort everything."]
)
def test_abort_and_give_up_said_on_their_own_are_the_stop_command(text: str, lex: Lexicon) -> None:
    # (They were "not finished": only "If ..., abort what you are doing." was understood.)
    assert heard(text, lex) == StopCommand()


# --------------------------------------------------------------------------- knowledge told


def told(text: str, lex: Lexicon) -> tuple[Term, ...]:
    u = heard(text, lex)
    assert isinstance(u, Tell), u
    assert u.text == " ".join(text.split())
    return u.terms


def test_a_priority_told_in_english_is_the_holds_p_higher_belief(lex: Lexicon) -> None:
    assert told("Recharging the battery has higher priority than searching.", lex) == (
        t("Holds(p-higher(Recharge-battery, Search), NOW)"),
    )


def test_a_priority_under_a_condition_is_a_rule_from_the_state(lex: Lexicon) -> None:
    assert told(
        "If you are in Z4, dropping the UXO has higher priority than recharging the battery.", lex
    ) == (t("In(Z4) => Holds(p-higher(Drop, Recharge-battery), NOW)"),)


def test_the_papers_own_wording_of_the_drop_priority_is_understood(lex: Lexicon) -> None:
    assert told(
        "Dropping the UXO has higher priority over recharging the battery if in Z4.", lex
    ) == (t("In(Z4) => Holds(p-higher(Drop, Recharge-battery), NOW)"),)


def test_when_the_battery_is_low_gives_a_rule_from_battery_low(lex: Lexicon) -> None:
    assert told(
        "When the battery is low, recharging the battery has higher priority than talking to me.",
        lex,
    ) == (t("Battery-low => Holds(p-higher(Recharge-battery, Talk-to(you)), NOW)"),)


def test_if_a_motor_needs_service_abort_is_a_rule_for_abort_on(lex: Lexicon) -> None:
    assert told("If a motor needs service, abort what you are doing.", lex) == (
        t("Motor-fault => Holds(abandon(everything), NOW)"),
    )


@pytest.mark.parametrize(
    ("clause", "state"),
    [
        ("you are in Z4", "In(Z4)"),
        ("you are in the drop-off zone", "In(Z4)"),
        ("you are at the drop-off zone", "At(drop-off)"),
        ("you are near a UXO", "Near(UXO)"),
        ("you are near the UXO", "Near(UXO)"),
        ("you are holding the UXO", "Holding(UXO)"),
        ("you are looking at Z4", "Facing(Z4)"),
        ("you are empty handed", "Empty-handed"),
        ("the battery is low", "Battery-low"),
        ("your battery is low", "Battery-low"),
        ("the battery is full", "Battery-full"),
        ("Z1 is cleared", "Cleared(Z1)"),
        ("the field is cleared", "Cleared(Z1)"),
        ("you are safe", "Safe"),
        ("you are sensing an explosion", "Explosion"),
        ("the charge is on the UXO", "Charge-placed"),
        ("a motor needs service", "Motor-fault"),
        ("the charge is armed", "Armed"),
        ("you could not go to Z3", "Failed(Goto(Z3))"),
        ("in Z4", "In(Z4)"),
    ],
)
def test_every_state_of_the_lexicon_can_be_a_condition(
    clause: str, state: str, lex: Lexicon
) -> None:
    assert told(f"If {clause}, searching has higher priority than hiding.", lex) == (
        t(f"{state} => Holds(p-higher(Search, Hide), NOW)"),
    )


def test_conditions_joined_by_and_make_an_and_entailment(lex: Lexicon) -> None:
    assert told(
        "If you are in Z4 and the battery is low, dropping the UXO has higher priority than "
        "searching.",
        lex,
    ) == (t("{In(Z4), Battery-low} &=> Holds(p-higher(Drop, Search), NOW)"),)


def test_conditions_joined_by_or_make_an_or_entailment(lex: Lexicon) -> None:
    assert told(
        "When you are safe or the battery is low, hiding has higher priority than searching.", lex
    ) == (t("{Safe, Battery-low} v=> Holds(p-higher(Hide, Search), NOW)"),)


def test_priority_over_several_acts_gives_one_belief_each(lex: Lexicon) -> None:
    assert told(
        "Recharging the battery has higher priority than searching and talking to Bill.", lex
    ) == (
        t("Holds(p-higher(Recharge-battery, Search), NOW)"),
        t("Holds(p-higher(Recharge-battery, Talk-to(Bill)), NOW)"),
    )


def test_lower_priority_is_the_other_way_round(lex: Lexicon) -> None:
    assert told("Searching has lower priority than recharging the battery.", lex) == (
        t("Holds(p-higher(Recharge-battery, Search), NOW)"),
    )


@pytest.mark.parametrize(
    "text",
    [
        "Hiding is more important than recharging the battery.",
        "Hiding comes before recharging the battery.",
        "Hiding has priority over recharging the battery.",
        "Hiding has a higher priority than recharging the battery.",
    ],
)
def test_other_ways_of_saying_higher_priority(text: str, lex: Lexicon) -> None:
    assert told(text, lex) == (t("Holds(p-higher(Hide, Recharge-battery), NOW)"),)


def test_acts_with_arguments_can_be_compared(lex: Lexicon) -> None:
    assert told(
        "Going to the parking zone has higher priority than recharging the battery.", lex
    ) == (t("Holds(p-higher(Goto(Z2), Recharge-battery), NOW)"),)
    assert told("Placing a charge has higher priority than turning to Z4.", lex) == (
        t("Holds(p-higher(Place-charge, Turn-to(Z4)), NOW)"),
    )


def test_when_a_state_then_a_command_is_a_policy(lex: Lexicon) -> None:
    assert told("When the battery is low, recharge the battery.", lex) == (
        t("wheneverdo(Battery-low, Recharge-battery)"),
    )
    assert told("Talk to Bill whenever you are sensing an explosion.", lex) == (
        t("wheneverdo(Explosion, Talk-to(Bill))"),
    )


# --------------------------------------------------------------------------- questions


def test_where_are_you_and_what_are_you_doing(lex: Lexicon) -> None:
    assert heard("Where are you?", lex) == Ask("where")
    assert heard("What are you doing?", lex) == Ask("doing")
    assert heard("what are you doing now", lex) == Ask("doing")


@pytest.mark.parametrize(
    ("text", "state"),
    [
        ("Is the battery low?", "Battery-low"),
        ("Is your battery low?", "Battery-low"),
        ("Is the battery full?", "Battery-full"),
        ("Are you in Z1?", "In(Z1)"),
        ("Are you in the field?", "In(Z1)"),
        ("Are you holding the UXO?", "Holding(UXO)"),
        ("Are you holding a UXO?", "Holding(UXO)"),
        ("Are you near a UXO?", "Near(UXO)"),
        ("Are you looking at Z4?", "Facing(Z4)"),
        ("Are you empty handed?", "Empty-handed"),
        ("Is Z1 cleared?", "Cleared(Z1)"),
        ("Is the field clear?", "Cleared(Z1)"),
        ("Are you safe?", "Safe"),
        ("Are you sensing an explosion?", "Explosion"),
        ("Is the charge on the UXO?", "Charge-placed"),
        ("Does a motor need service?", "Motor-fault"),
        ("Did you fail to go to Z3?", "Failed(Goto(Z3))"),
        ("Are you at the recharging station?", "At(recharge)"),
    ],
)
def test_yes_no_questions_ask_about_a_state(text: str, state: str, lex: Lexicon) -> None:
    assert heard(text, lex) == Ask("yes-no", t(state))


@pytest.mark.parametrize(
    ("text", "act"),
    [
        ("Why are you going to Z3?", "Goto(Z3)"),
        ("Why are you going to the recharging station?", "Goto(Z3)"),
        ("Why are you recharging the battery?", "Recharge-battery"),
        ("Why are you talking to me?", "Talk-to(you)"),
        ("Why are you searching?", "Search"),
        ("Why are you picking up the UXO?", "Pick-up"),
        ("Why are you turning to Z4?", "Turn-to(Z4)"),
        ("Why are you hiding?", "Hide"),
        ("Why are you placing a charge?", "Place-charge"),
        ("Why are you clearing the field?", "Clear-field"),
    ],
)
def test_why_questions_ask_about_an_act_in_the_progressive(
    text: str, act: str, lex: Lexicon
) -> None:
    assert heard(text, lex) == Ask("why", t(act))


def test_every_act_said_in_the_progressive_is_understood_in_a_why_question(lex: Lexicon) -> None:
    for entry in lex.acts:
        if "person" in entry.kinds:
            continue
        act = entry.build([num(10) if k == "number" else t("Z3") for k in entry.kinds])
        text = f"Why are you {lex.describe_act(act, 'progressive')}?"
        assert heard(text, lex) == Ask("why", act), text


def test_every_act_said_in_the_base_form_is_understood_as_a_command(lex: Lexicon) -> None:
    for entry in lex.acts:
        args = [t("Bill") if k == "person" else num(10) if k == "number" else t("Z4")
                for k in entry.kinds]
        act = entry.build(args)
        text = f"{lex.describe_act(act, 'base')}."
        assert heard(text, lex) == Perform(act), text


# --------------------------------------------------------------------------- not understood


HINT = 'Say "help" to hear what I can do.'


def test_an_unknown_word_is_named_with_a_pointer_to_help(lex: Lexicon) -> None:
    assert heard("Frobnicate the field.", lex) == NotUnderstood(
        f'I do not know the word "Frobnicate". {HINT}'
    )
    # After "to", "in", "at" or "from", an unknown word is most likely a place: the zones are said.
    assert heard("Go to Z9.", lex) == NotUnderstood(
        'I do not know the word "Z9": the zones I know are Z1, Z2, Z3, Z4 and Z5.')


def test_an_unknown_word_in_a_command_is_named_with_what_its_verb_can_do(lex: Lexicon) -> None:
    assert heard("Go to the purple zone.", lex) == NotUnderstood(
        'I do not know the word "purple". I can go to Z1, Z2, Z3, Z4 or Z5 and go to the parking '
        'zone.'
    )


def test_known_words_in_the_wrong_place_name_the_first_word_not_understood(lex: Lexicon) -> None:
    assert heard("Where is the UXO?", lex) == NotUnderstood(
        f'I do not understand "UXO" after "Where is the". {HINT}'
    )
    assert heard("Battery low.", lex) == NotUnderstood(f'I do not understand "Battery low". {HINT}')


def test_a_command_with_a_known_verb_not_understood_says_what_the_verb_can_do(lex: Lexicon) -> None:
    assert heard("Clear Z1.", lex) == NotUnderstood(
        "I do not know how to clear Z1. I can clear the field."
    )
    assert heard("Please clear the battery now.", lex) == NotUnderstood(
        "I do not know how to clear the battery. I can clear the field.")
    assert heard("Could you talk to the field?", lex) == NotUnderstood(
        "I do not know how to talk to the field. I can talk to you or Bill.")


def test_an_unfinished_sentence_is_said_to_be_unfinished(lex: Lexicon) -> None:
    assert heard("Go to", lex) == NotUnderstood(
        'I do not understand "Go to": it is not finished. I can go to Z1, Z2, Z3, Z4 or Z5 and go '
        "to the parking zone."
    )
    assert heard("Is the battery", lex) == NotUnderstood(
        f'I do not understand "Is the battery": it is not finished. {HINT}'
    )


def test_an_empty_sentence_is_not_understood(lex: Lexicon) -> None:
    assert heard("", lex) == NotUnderstood("I did not hear anything.")
    assert heard(" ?! ", lex) == NotUnderstood("I did not hear anything.")


def test_a_statement_of_a_state_is_not_taken_as_knowledge(lex: Lexicon) -> None:
    assert isinstance(heard("The battery is low.", lex), NotUnderstood)


# Slow: 300 random texts, each parsed or refused by the Earley parser.
@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(st.text())
def test_random_garbage_never_raises(text: str) -> None:
    lex = _shared()
    u = understand(text, lex)
    assert isinstance(u, (Perform, StopCommand, ResumeCommand, Tell, Ask, NotUnderstood))


# Slow: 300 Earley parses of up to 12 words of the grammar.
@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(st.data())
def test_random_sentences_of_known_words_never_raise(data: st.DataObject) -> None:
    words = data.draw(st.lists(st.sampled_from(_words_of_grammar()), max_size=12))
    u = understand(" ".join(words), _shared())
    assert isinstance(u, (Perform, StopCommand, ResumeCommand, Tell, Ask, NotUnderstood))
    if isinstance(u, NotUnderstood):
        assert u.message.startswith(
            ("I do not understand", "I did not hear", "I do not know", "I cannot")
        )
        assert u.message.endswith(".")


_CACHE: list[Lexicon] = []


def _shared() -> Lexicon:
    if not _CACHE:
        _CACHE.append(Lexicon.load(LEXICON_PATH).with_names(ROLES, names=NAMES))
    return _CACHE[0]


def _words_of_grammar() -> list[str]:
    import re

    return sorted(set(re.findall(r'"([^"{}]+)"', grammar_text(_shared()))))


def test_the_parser_is_built_once_per_lexicon(lex: Lexicon) -> None:
    heard("Search.", lex)
    built = lex.parser_cache
    heard("Hide.", lex)
    assert lex.parser_cache is built
