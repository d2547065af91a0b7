"""The lexicon format: any domain's words, read from TOML; errors that say where."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from sneps.english import (
    Ask,
    Lexicon,
    LexiconError,
    NotUnderstood,
    Perform,
    Reporter,
    Tell,
    inflect,
    understand,
)
from sneps.snepslog import parse_term
from sneps.terms import Term, app, sym

KITCHEN = """
[names]
kind = "room"

[roles.cooking]
hear = ["the kitchen"]

[individuals.Ann]
kind = "person"
say = "Ann"

[acts.Cook]
args = ["dish"]
verb = "cook"
rest = "{0}"

[acts.Serve]
args = ["dish", "person"]
verb = "serve"
rest = "{0} to {1}"

[acts.Walk]
args = ["room"]
verb = "walk"
rest = "to {0}"

[acts.Sweep]
verb = "sweep"
rest = "my floor"

[individuals.soup]
kind = "dish"
say = "the soup"
hear = ["the soup", "soup"]

[states.Hot]
say = "the oven is hot"

[states.Located]
term = "Location(robot, ?room)"
args = ["room"]
say = "I am in {0}"

[states.Ready]
args = ["dish"]
say = "{0} is ready"
"""


def t(text: str) -> Term:
    return parse_term(text)


@pytest.fixture(scope="module")
def kitchen() -> Lexicon:
    return Lexicon.loads(KITCHEN).with_names({"cooking": "Kitchen"}, names=["Kitchen", "Hall"])


def test_another_domain_is_understood_from_its_own_lexicon(kitchen: Lexicon) -> None:
    assert understand("Cook the soup.", kitchen) == Perform(t("Cook(soup)"))
    assert understand("Serve soup to Ann now", kitchen) == Perform(
        t("Serve(soup, Ann)"), urgent=True
    )
    assert understand("Walk to the kitchen.", kitchen) == Perform(t("Walk(Kitchen)"))
    assert understand("Sweep your floor.", kitchen) == Perform(t("Sweep"))
    assert understand("Is the oven hot?", kitchen) == Ask("yes-no", t("Hot"))
    assert understand("Are you in the hall?", kitchen) == NotUnderstood(
        'I do not understand "hall" after "Are you in the". Say "help" to hear what I can do.'
    )
    assert understand("Are you in Hall?", kitchen) == Ask("yes-no", t("Location(robot, Hall)"))
    assert understand("Why are you serving the soup to Ann?", kitchen) == Ask(
        "why", t("Serve(soup, Ann)")
    )
    u = understand(
        "When the oven is hot, cooking soup has higher priority than sweeping your floor.", kitchen
    )
    assert isinstance(u, Tell)
    assert u.terms == (t("Hot => Holds(p-higher(Cook(soup), Sweep), NOW)"),)
    assert understand("Launch the missiles.", kitchen) == NotUnderstood(
        'I do not know the word "Launch". Say "help" to hear what I can do.')


def test_another_domain_is_reported_from_its_own_lexicon(kitchen: Lexicon) -> None:
    lines: list[str] = []
    r = Reporter(kitchen, lines.append)
    r.act("start", t("Serve(soup, Ann)"))
    r.act("end", t("Serve(soup, Ann)"))
    r.act("start", t("Sweep"))
    r.believed(t("Ready(soup)"))
    r.believed(t("Location(robot, Kitchen)"))
    r.flush()
    assert lines == [
        "I am serving the soup to Ann.", "I served the soup to Ann.", "I am sweeping my floor.",
        "The soup is ready and I am in Kitchen.",
    ]


def test_the_logic_vocabulary_can_be_renamed() -> None:
    lex = Lexicon.loads(
        '[logic]\nholds = "H"\nhigher = "before"\nnow = "T0"\n'
        '[acts.Nap]\nverb = "nap"\n[acts.Eat]\nverb = "eat"'
    )
    u = understand("Napping has higher priority than eating.", lex)
    assert isinstance(u, Tell) and u.terms == (t("H(before(Nap, Eat), T0)"),)


def test_verb_forms_come_from_lemminflect() -> None:
    assert [inflect("go", f) for f in ("progressive", "past", "base")] == ["going", "went", "go"]
    assert inflect("hide", "past") == "hid"
    assert inflect("hide", "gerund") == "hiding"
    assert inflect("pick", "past") == "picked"
    assert inflect("search", "progressive") == "searching"


def test_the_shipped_lexicon_stores_no_verb_forms() -> None:
    path = Path(__file__).resolve().parents[1] / "src" / "uxo" / "lexicon.toml"
    acts = tomllib.loads(path.read_text())["acts"]
    said = " ".join(str(v) for table in acts.values() for v in table.values()).split()
    for form in ("going", "went", "hiding", "hid", "picking", "picked", "searched", "placed"):
        assert form not in said


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            '[acts.Go]\nverb = "go"\nrest = "to {1}"',
            "acts.Go.rest: {1} but the term has 0 argument(s)",
        ),
        ('[acts.Go]\nrest = "to"', "acts.Go.verb: one verb lemma is needed"),
        ('[acts.Go]\nverb = "go"\ncolour = "red"', "acts.Go: unknown key 'colour'"),
        ('[states.Hot]\nhear = ["hot"]', "states.Hot.say: the sentence the agent says is needed"),
        ('[states.Hot]\nsay = "it is hot"\nexcludes = ["Cold"]', "no state 'Cold'"),
        (
            '[states.In]\nargs = ["zone"]\nterm = "In(a, b)"\nsay = "I am in {0}"',
            "has 0 variable(s)",
        ),
        ('[acts.Go]\nargs = ["zone"]\nverb = "go"\nrest = "to {0:later}"', "unknown form 'later'"),
        ('[acts.Go]\nverb = "go"\nreport = "yes"', "acts.Go.report: expected a bool"),
        ("[acts.Go\n", "Expected"),
        ("[spells]\nx = 1", "unknown key 'spells'"),
    ],
)
def test_a_malformed_lexicon_is_refused_with_where_and_why(text: str, message: str) -> None:
    with pytest.raises(LexiconError) as info:
        Lexicon.loads(text, source="my.toml")
    assert message in str(info.value)
    assert str(info.value).startswith("my.toml")


def test_a_missing_lexicon_file_is_a_lexicon_error(tmp_path: Path) -> None:
    with pytest.raises(LexiconError, match="cannot read the lexicon"):
        Lexicon.load(tmp_path / "none.toml")


def test_with_names_returns_a_new_lexicon_and_ignores_unknown_roles(kitchen: Lexicon) -> None:
    base = Lexicon.loads(KITCHEN)
    named = base.with_names({"cooking": "Kitchen", "dungeon": "Cellar"})
    assert named is not base and base.names == ()
    assert named.names == ("Kitchen", "Cellar")
    assert understand("Walk to the kitchen.", named) == Perform(t("Walk(Kitchen)"))
    assert understand("Walk to Cellar.", named) == Perform(t("Walk(Cellar)"))
    assert isinstance(understand("Walk to the kitchen.", base), NotUnderstood)


def test_an_empty_lexicon_understands_stop_and_nothing_of_a_domain() -> None:
    lex = Lexicon.loads("")
    assert type(understand("Stop.", lex)).__name__ == "StopCommand"
    assert understand("Where are you?", lex) == Ask("where")
    assert isinstance(understand("Go to Z1.", lex), NotUnderstood)


_UXO = Path(__file__).resolve().parents[1] / "src" / "uxo" / "lexicon.toml"
_UXO_LEXICON: list[Lexicon] = []


# Slow: each example builds a grammar (about 0.5 s, whatever the number of names) and parses
# two sentences a name (about 0.05 s each). What is checked is of each name, so 12 lists of 4
# to 16 names (9 a list on average, and a lone name) hear as many names as 40 lists of 1 to 4
# did (2.5 a list: some 100 names), among more neighbours, with 13 grammars instead of 40.
# The parses are most of its time now: with the machine's two cores shared by a dozen
# processes it took 151 s (the 40 grammars, 217 s), so it may take longer than the 120 s
# the other tests are given.
@pytest.mark.slow
@pytest.mark.timeout(600)
@settings(max_examples=12, deadline=None)
@example(["A"])
@given(
    st.lists(
        st.from_regex(r"[A-Za-z][A-Za-z0-9_-]{0,8}", fullmatch=True),
        min_size=4,
        max_size=16,
        unique_by=str.lower,
    )
)
def test_any_zone_names_of_a_scenario_are_heard_as_themselves(names: list[str]) -> None:
    if not _UXO_LEXICON:
        _UXO_LEXICON.append(Lexicon.load(_UXO))
    lex = _UXO_LEXICON[0].with_names({}, names=names)
    for n in names:
        assert understand(f"Go to {n}.", lex) == Perform(app("Goto", sym(n)))
        assert understand(f"Are you in {n.upper()}?", lex) == Ask("yes-no", app("In", sym(n)))


def test_odd_names_do_not_break_the_grammar() -> None:
    names = ['a\\b', 'Z"1', "zone one", "now", "the", "*", "", "x{0}", "%ignore", "->", "|a|"]
    lex = Lexicon.load(_UXO).with_names({"field": "a\\b"}, names=names)
    assert understand("Go to zone one.", lex) == Perform(app("Goto", sym("zone one")))
    assert understand("Go to %ignore.", lex) == Perform(app("Goto", sym("%ignore")))
    assert understand("Clear the field.", lex) == Perform(sym("Clear-field"))
