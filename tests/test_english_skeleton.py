"""The sentence skeleton shipped as what lark compiles it to: plain data, never stale."""

from __future__ import annotations

import ast
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import lark
import pytest
from lark.grammar import NonTerminal, Rule

from sneps.english import _skeleton_data, parsing, skeleton
from sneps.english.make_skeleton import data_file, main, source


def _lark_says(xs: Sequence[Any]) -> list[Any]:
    return [x.serialize() for x in xs]


# A lark newer than the one the skeleton was made with is used by the fallback (compiling it, as
# the stale-data test shows); the tests that compare with what this lark compiles wait for the
# data to be made again with it.
same_lark = pytest.mark.skipif(
    lark.__version__ != _skeleton_data.LARK,
    reason=f"lark {lark.__version__}, the shipped skeleton's is {_skeleton_data.LARK}: "
           "regenerate with python -m sneps.english.make_skeleton")


def test_the_shipped_skeleton_is_made_from_english_lark_as_it_is() -> None:
    assert skeleton.digest(parsing.skeleton_text()) == _skeleton_data.SHA256, (
        "english.lark changed: regenerate with python -m sneps.english.make_skeleton")


@same_lark
def test_the_shipped_skeleton_is_up_to_date_with_english_lark_and_lark() -> None:
    assert data_file().read_text(encoding="utf-8") == source(), (
        "english.lark or lark changed: regenerate with python -m sneps.english.make_skeleton")


@same_lark
def test_the_shipped_skeleton_is_what_lark_compiles_english_lark_to_field_by_field() -> None:
    text = parsing.skeleton_text()
    compiled = parsing.compile_skeleton(text)
    shipped = skeleton.shipped(text)
    assert shipped is not None
    terminals, rules, helpers, ignore = shipped
    assert _lark_says(terminals) == _lark_says(compiled.terminals)
    assert _lark_says(rules) == _lark_says(compiled.rules)
    assert _lark_says(helpers) == _lark_says(compiled.helpers)
    assert ignore == compiled.ignore
    assert [hash(r) for r in rules] == [hash(r) for r in compiled.rules]


def test_the_shipped_skeleton_is_literals_only() -> None:
    tree = ast.parse(data_file().read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, (ast.Assign, ast.AnnAssign)) and node.value is not None:
            ast.literal_eval(node.value)  # raises on anything but a literal
        else:
            assert isinstance(node, (ast.Expr, ast.ImportFrom, ast.If)), ast.dump(node)


@pytest.mark.parametrize("field", ["SHA256", "LARK"])
def test_a_stale_shipped_skeleton_is_not_used_and_the_skeleton_is_compiled(
        field: str, monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(_skeleton_data, field, "stale")
    compiled = []
    real = parsing.compile_skeleton

    def counted(text: str) -> parsing._Skeleton:
        compiled.append(text)
        return real(text)

    monkeypatch.setattr(parsing, "compile_skeleton", counted)
    assert skeleton.shipped(parsing.skeleton_text()) is None
    parsing._skeleton.cache_clear()
    try:
        made = parsing._skeleton()
    finally:
        parsing._skeleton.cache_clear()
    assert compiled == [parsing.skeleton_text()]
    assert _lark_says(made.rules) == _lark_says(real(parsing.skeleton_text()).rules)


@same_lark
def test_the_shipped_skeleton_serves_only_the_text_it_was_made_from() -> None:
    assert skeleton.shipped(parsing.skeleton_text()) is not None
    assert skeleton.shipped(parsing.skeleton_text() + "extra: \"word\"\n") is None
    assert lark.__version__ == _skeleton_data.LARK


def test_a_rule_with_a_part_the_data_cannot_say_is_refused_when_shipped() -> None:
    class Odd(NonTerminal):
        pass

    with pytest.raises(ValueError, match="cannot ship the symbol"):
        skeleton.encode_rule(Rule(NonTerminal("start"), [Odd("x")]))
    with pytest.raises(ValueError, match="cannot ship an order"):
        skeleton.encode_rule(Rule(NonTerminal("start"), [], order="0"))  # type: ignore[arg-type]


def test_a_rule_shipped_reads_back_as_the_same_rule() -> None:
    for r in parsing.compile_skeleton(parsing.skeleton_text()).rules:
        back = skeleton.decode_rule(skeleton.encode_rule(r))
        assert _lark_says([back]) == _lark_says([r])


def test_making_the_skeleton_takes_no_argument(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--check"]) == 2
    assert "usage: python -m sneps.english.make_skeleton" in capsys.readouterr().err
