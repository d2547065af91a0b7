"""``Reasoner.load``: a reasoner told a SNePSLOG file or text, as an agent's knowledge is."""

from __future__ import annotations

from pathlib import Path

import pytest

from sneps import Reasoner, parse_term
from sneps.errors import SnepsError


def test_a_reasoner_loads_a_snepslog_text_and_reasons_with_it() -> None:
    r = Reasoner()
    commands = r.load("Man(socrates).\nall(x)(Man(x) => Mortal(x)).")
    assert [c.kind for c in commands] == ["assert", "assert"]
    assert r.holds(parse_term("Mortal(socrates)"))


def test_a_reasoner_loads_a_file_by_its_path_as_a_string_or_a_path(tmp_path: Path) -> None:
    path = tmp_path / "house.snepslog"
    path.write_text("Room(hall).\nall(r)(Room(r) => Place(r))!\n")
    by_path, by_name = Reasoner(), Reasoner()
    by_path.load(path)
    by_name.load(str(path))
    assert by_path.holds(parse_term("Place(hall)")) and by_name.holds(parse_term("Place(hall)"))


def test_what_is_not_knowledge_is_passed_over_with_a_warning_naming_its_line() -> None:
    warnings: list[str] = []
    r = Reasoner(on_warning=warnings.append)
    r.load(("k.snepslog", "Lit(hall).\nLit(hall)?\nperform say(\"hi\")"))
    assert warnings == ["k.snepslog:2: only knowledge is taken from it; ignored: Lit(hall)?",
                        'k.snepslog:3: only knowledge is taken from it; ignored: perform say("hi")']


def test_a_text_with_a_syntax_error_is_refused_with_its_place_and_tells_nothing() -> None:
    r = Reasoner()
    with pytest.raises(SnepsError) as err:
        r.load(("bad.snepslog", "Lit(hall).\nLit(kitchen\n"))
    assert str(err.value).startswith("bad.snepslog:2:")
    assert not r.holds(parse_term("Lit(hall)"))
