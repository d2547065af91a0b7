"""English for any domain: a lamp in a house, with its own names, questions and replies.

Nothing of the UXO agent (zones, roles, "where are you", "mission") is built into
``sneps.english``: a lexicon says which questions it answers, with which states and acts,
and what it replies when there is nothing to say.
"""

from __future__ import annotations

import re

import pytest

from english_helpers import t
from sneps.english import Ask, Lexicon, NotUnderstood, Perform, StopCommand, answer, understand
from sneps.english.lexicon import LexiconError
from sneps.inference import Reasoner
from sneps.snepslog import parse_term

LAMP = """
[names]
kind = "room"
article = "the"
after = ["to", "into"]
unknown = "I do not know the word {word}: I can light the rooms {known}."

[individuals.porch]
kind = "room"
say = "the porch"
hear = ["the porch", "porch"]
prepositions = { in = "on" }

[acts.Carry]
args = ["room"]
verb = "carry"
rest = "the light to {0}"
commands = ["bring the light to {0}", "take the light to {0}"]

[acts.Shine]
verb = "shine"
commands = ["light up", "glow"]

[acts.Dim]
verb = "dim"
rest = "the light"

[states.Lit]
args = ["room"]
say = "I light {0}"

[states.Standing]
args = ["room"]
say = "I am in {0}"
unique = true

[states.Bright]
args = ["room"]
say = "{0} is bright"

[states.Door-open]
say = "the door is open"

[questions.shining]
ask = ["which room do you light", "what do you light"]
embedded = ["which room you light"]
state = "Lit"
help = "which room I light"
none = "I light nothing."

[questions.brightness]
ask = ["how bright is {0}"]
embedded = ["how bright {0} is"]
state = "Bright"
help = "how bright a room is"
none = "I cannot tell how bright {0} is."

[questions.carrying]
ask = ["where are you carrying the light", "where is the light {verb}"]
act = "Carry"
none = "The light stays where it is."
busy = "The light stays where it is: I am {doing}."

[words]
task = ["chore"]
"""

ROOMS = ["kitchen", "hall"]

# Words of the UXO agent that a lamp must never say.
UXO_WORDS = re.compile(r"\b(zones?|UXOs?|field|mission|charge|drop-off|recharg\w*|"
                       r"going anywhere|where I am)\b", re.I)


@pytest.fixture(scope="module")
def lamp() -> Lexicon:
    return Lexicon.loads(LAMP, source="lamp.toml").with_names({}, names=ROOMS)


def reply(text: str, lex: Lexicon, beliefs: str = "", ongoing: tuple[str, ...] = ()) -> str:
    r = Reasoner()
    for b in beliefs.split(";"):
        if b.strip():
            r.tell(parse_term(b.strip()))
    asked = understand(text, lex)
    assert isinstance(asked, Ask), (text, asked)
    said = answer(asked, reasoner=r, ongoing=[t(a) for a in ongoing], explain=lambda a: None,
                  lexicon=lex)
    assert not UXO_WORDS.search(said), said
    return said


def test_names_of_the_run_are_heard_with_and_without_their_article(lamp: Lexicon) -> None:
    assert understand("Carry the light to the kitchen.", lamp) == Perform(t("Carry(kitchen)"))
    assert understand("Bring the light to kitchen now.", lamp) == Perform(t("Carry(kitchen)"),
                                                                         urgent=True)


def test_names_of_the_run_are_said_with_their_article(lamp: Lexicon) -> None:
    assert lamp.report("start", t("Carry(hall)")) == "I am carrying the light to the hall"
    assert lamp.describe_state(t("Bright(kitchen)")) == "the kitchen is bright"


def test_an_individual_says_its_own_preposition_and_is_heard_with_either(lamp: Lexicon) -> None:
    assert lamp.describe_state(t("Standing(porch)")) == "I am on the porch"
    assert lamp.describe_state(t("Standing(hall)")) == "I am in the hall"
    assert understand("Are you on the porch?", lamp) == Ask("yes-no", t("Standing(porch)"))
    assert understand("Are you in the hall?", lamp) == Ask("yes-no", t("Standing(hall)"))


def test_the_lexicons_questions_are_understood_with_what_they_ask_about(lamp: Lexicon) -> None:
    assert understand("Which room do you light?", lamp) == Ask("shining")
    assert understand("Tell me which room you light.", lamp) == Ask("shining")
    bright = understand("How bright is the kitchen?", lamp)
    assert isinstance(bright, Ask) and bright.kind == "brightness"
    assert bright.term is not None and str(bright.term) == "Bright(kitchen)"
    assert understand("Where is the light carrying?", lamp) == Ask("carrying")


def test_the_lexicons_questions_are_answered_from_its_states_and_acts(lamp: Lexicon) -> None:
    assert reply("What do you light?", lamp, "Lit(hall); Lit(porch)") == (
        "I light the hall and I light the porch.")
    assert reply("What do you light?", lamp) == "I light nothing."
    assert reply("How bright is the kitchen?", lamp, "Bright(kitchen)") == "The kitchen is bright."
    assert reply("How bright is the hall?", lamp, "Bright(kitchen)") == (
        "I cannot tell how bright the hall is.")
    assert reply("Where are you carrying the light?", lamp, ongoing=("Carry(hall)",)) == (
        "I am carrying the light to the hall.")
    assert reply("Where are you carrying the light?", lamp, ongoing=("Dim",)) == (
        "The light stays where it is: I am dimming the light.")
    assert reply("Where are you carrying the light?", lamp) == "The light stays where it is."


def test_a_yes_no_question_of_a_state_needs_no_question_table(lamp: Lexicon) -> None:
    assert understand("Is the door open?", lamp) == Ask("yes-no", t("Door-open"))
    assert reply("Is the door open?", lamp, "Door-open") == "Yes, the door is open."


def test_the_help_names_the_lexicons_questions_and_no_others(lamp: Lexicon) -> None:
    said = reply("Help.", lamp)
    assert said.startswith(
        "I can carry the light to the kitchen, the hall or the porch, shine and dim "
        "the light. Ask me which room I light, how bright a room is, what I "
        "am doing and why, or whether something holds;"
    ), said


def test_questions_the_lexicon_does_not_declare_are_not_understood(lamp: Lexicon) -> None:
    for text in ("Where are you?", "Where are you going?", "What zones do you know?",
                 "Where is the kitchen?"):
        u = understand(text, lamp)
        assert isinstance(u, NotUnderstood), (text, u)
        assert not UXO_WORDS.search(re.sub(r'"[^"]*"', "", u.message)), u.message


def test_an_unknown_name_gets_the_lexicons_reply_after_its_words(lamp: Lexicon) -> None:
    u = understand("Carry the light to the cellar.", lamp)
    assert u == NotUnderstood('I do not know the word "cellar": I can light the rooms the kitchen '
                              'and the hall.')
    other = understand("Shine in the cellar.", lamp)  # "in" is not one of its words
    assert isinstance(other, NotUnderstood) and "I can light the rooms" not in other.message


def test_the_lexicons_task_words_are_heard_and_the_uxo_agents_are_not(lamp: Lexicon) -> None:
    assert understand("Stop the chore.", lamp) == StopCommand()
    assert understand("What is your chore?", lamp) == Ask("goal")
    assert isinstance(understand("Stop the mission.", lamp), NotUnderstood)


def test_a_lexicon_without_questions_still_answers_where_it_is_by_default() -> None:
    plain = Lexicon.loads('[states.In]\nargs = ["name"]\nsay = "I am in {0}"\n'
                          '[questions]\nwhere = "In"\n').with_names({}, names=["Attic"])
    assert understand("Where are you?", plain) == Ask("where")
    r = Reasoner()
    r.tell(t("In(Attic)"))
    assert answer(Ask("where"), reasoner=r, ongoing=[], explain=lambda a: None,
                  lexicon=plain) == "I am in Attic."


@pytest.mark.parametrize(
    ("table", "error"),
    [
        ('[questions.why]\nask = ["why"]', "'why' is asked by the skeleton already"),
        ('[questions.q]\nask = ["where is {0}"]\nstate = "Nope"', "questions.q.state: no state"),
        ('[questions.q]\nask = ["how is {1}"]\nabout = "name"', "{1} but what it asks about"),
        ('[questions.q]\nask = ["where are you {flying}"]\nact = ""', "unknown placeholder"),
        ('[questions.q]\nask = ["x"]\nabout = "name"\nstate = "In"', "give one of state"),
        ('[questions]\nwhither = "In"', "questions.whither: expected a table"),
        ('[individuals.x]\nprepositions = { in = "on top of" }', "expected one word"),
    ],
)
def test_a_question_or_preposition_written_wrongly_is_refused_naming_it(table: str,
                                                                        error: str) -> None:
    with pytest.raises(LexiconError, match=re.escape(error)):
        Lexicon.loads('[states.In]\nargs = ["name"]\nsay = "I am in {0}"\n' + table)
