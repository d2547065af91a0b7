"""The English layer's modules: one concern each, the old import paths, the lexicon docs."""

from __future__ import annotations

import ast
import doctest
import re
from pathlib import Path

import pytest

import sneps.english as english
from sneps.english import Ask, AskKind, Explanation, Lexicon, ReasonKind, ReportPhase, understand
from sneps.snepslog import parse_term

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "sneps" / "english"
DOCS = ROOT / "docs" / "lexicon.md"
MODULES = sorted(PACKAGE.glob("*.py"))


def _example_lexicon() -> Lexicon:
    blocks = re.findall(r"```toml\n(.*?)```", DOCS.read_text(encoding="utf-8"), re.S)
    assert len(blocks) == 1, "docs/lexicon.md has one example lexicon"
    return Lexicon.loads(blocks[0], source="docs/lexicon.md").with_names(
        {"cooking": "Kitchen"}, names=["Kitchen", "Hall"])


def test_the_examples_of_the_lexicon_docs_are_what_the_code_does() -> None:
    globs = {"understand": understand, "parse_term": parse_term, "kitchen": _example_lexicon()}
    result = doctest.testfile(str(DOCS), module_relative=False, globs=globs,
                              optionflags=doctest.ELLIPSIS)
    assert result.attempted >= 10
    assert result.failed == 0


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_an_english_module_is_under_600_lines_and_opens_with_its_one_concern(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 600
    doc = ast.get_docstring(ast.parse(text))
    assert doc, f"{path.name} has no docstring"
    first, _, rest = doc.partition("\n")
    assert first.endswith("."), first
    assert not rest or rest.startswith("\n"), f"{path.name}: a summary line, then a blank line"


def test_the_moved_names_are_the_same_objects_from_their_old_modules() -> None:
    from sneps.english import (
        entries,
        forms,
        grammar,
        lexicon,
        loading,
        templates,
        understood,
        words,
    )

    assert lexicon.ActEntry is entries.ActEntry and lexicon.StateEntry is entries.StateEntry
    assert lexicon.Slot is templates.Slot and lexicon.Template is templates.Template
    assert lexicon.inflect is forms.inflect and lexicon.past_of is forms.past_of
    assert lexicon.words_of is words.words_of and lexicon.join_and is words.join_and
    assert lexicon.LexiconError is loading.LexiconError
    assert grammar.Ask is understood.Ask and grammar.Perform is understood.Perform
    for name in english.__all__:
        assert getattr(english, name) is not None


def test_question_kinds_are_an_enum_equal_to_their_strings() -> None:
    lex = _example_lexicon()
    asked = understand("Is the oven hot?", lex)
    assert isinstance(asked, Ask) and asked.kind is AskKind.YES_NO
    assert asked == Ask("yes-no", parse_term("Hot"))
    assert repr(asked) == "Ask(kind='yes-no', term=<Constant Hot>, terms=(), subject='')"


def test_reason_kinds_and_report_phases_are_enums_equal_to_their_strings() -> None:
    assert english.HOWS == ("precondition", "plan", "policy", "command", "priority")
    assert tuple(ReasonKind) == english.HOWS
    assert Explanation(parse_term("Cook(soup)")).how is ReasonKind.COMMAND
    lex = _example_lexicon()
    act = parse_term("Cook(soup)")
    assert [lex.report(p, act) for p in ReportPhase] == [
        "I am cooking the soup", "I cooked the soup", None, "I could not cook the soup",
        "I gave up cooking the soup"]
