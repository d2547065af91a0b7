"""Bad or huge SNePSLOG input: located errors, bounded memory and short messages."""

from __future__ import annotations

import subprocess
import sys
import tracemalloc
from pathlib import Path

import pytest

from sneps.errors import SnepsError, window
from sneps.snepslog import parse
from sneps.terms import App, Constant

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "src" / "uxo" / "scenarios" / "concurrency.toml"
HUGE = "1" * 5000  # more digits than Python turns into an int from a string


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True,
                          timeout=120, check=False)


@pytest.mark.parametrize("text", [
    f"andor({HUGE}, 1){{P, Q}}.",
    f"thresh(1, {HUGE}){{P, Q}}.",
    f"nexists(1, _, {HUGE})(x)({{P(x)}}: {{Q(x)}}).",
    f"{{P, Q}} {HUGE}=> R.",
])
def test_a_count_of_thousands_of_digits_is_a_located_error(text: str) -> None:
    with pytest.raises(SnepsError) as err:
        parse(text, "k.snepslog")
    assert err.value.format().startswith("k.snepslog:1:")
    assert "a count, not a number of 5000 digits" in err.value.message


def test_a_number_with_thousands_of_leading_zeros_is_that_number() -> None:
    (c,) = parse("P(" + "0" * 5000 + "7).")
    assert str(c.term) == "P(7)"


def test_sneps_run_and_uxo_kb_refuse_a_huge_count_with_exit_2(tmp_path: Path) -> None:
    f = tmp_path / "k.snepslog"
    f.write_text(f"P.\nandor({HUGE}, 1){{P, Q}}.\n", encoding="utf-8")
    for done in (_run("sneps", "run", str(f)), _run("uxo", "run", str(SCENARIO), "--kb", str(f))):
        assert done.returncode == 2, done.stderr
        assert f"{f}:2:7: error: andor takes a count" in done.stderr
        assert "internal error" not in done.stderr
        assert len(done.stderr) < 400


# Slow: a megabyte of text parsed with tracemalloc measuring every allocation.
@pytest.mark.slow
@pytest.mark.parametrize("body", ["a" * 1_000_000, '\\"' * 500_000, "\\\\" * 500_000])
def test_a_megabyte_string_literal_is_read_in_linear_memory(body: str) -> None:
    text = f'say("{body}", |{body.replace(chr(34), "|")}|).'
    parse("warm.")
    tracemalloc.start()
    try:
        (c,) = parse(text)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 20 * len(text)  # was about 600 bytes a character
    assert isinstance(c.term, App) and isinstance(c.term.args[0], Constant)
    assert len(c.term.args[0].name) == len(body.replace("\\\\", "\\").replace('\\"', '"'))


def test_an_error_on_a_very_long_line_shows_a_window_of_it_with_the_caret_in_place() -> None:
    text = "P(" + "a," * 50_000 + ")."  # (the error's text was 2 MB for 1,000,000 characters)
    with pytest.raises(SnepsError) as err:
        parse(text, "long.snepslog")
    lines = err.value.format().split("\n")
    assert lines[0] == "long.snepslog:1:100003: error: unexpected ')': expected a wff"
    shown, caret = lines[1][4:], lines[2][4:]
    assert len(shown) <= 90 and shown.startswith("...")
    assert caret == " " * (len(caret) - 1) + "^"
    assert shown[len(caret) - 1] == ")" and shown[len(caret) - 2] == ","


def test_the_window_cuts_a_long_line_at_both_ends_around_the_column() -> None:
    line = "".join(chr(ord("a") + i % 26) for i in range(1000))
    shown, caret = window(line, 500)
    assert shown.startswith("...") and shown.endswith("...")
    assert caret is not None and shown[caret] == line[499]
    assert window("short line", 3) == ("short line", 2)
    shown, caret = window(line, 2)
    assert shown == line[:80] + "..." and caret == 1


@pytest.mark.parametrize(("text", "col"), [
    ("P(?x).", 3),
    ("P(a).\nQ(b, ?y)!", 6),
    ('P("?x", ?x).', 9),
    ("all(x)(P(x) => Q(x, ?z)).", 21),
    ("ActPlan(A, withall(?x, P(?x), say(?x), say(?w))).", 44),
])
def test_a_told_wff_with_a_free_query_variable_is_refused_where_it_is(text: str, col: int) -> None:
    with pytest.raises(SnepsError) as err:
        parse(text, "t.snepslog")
    line = text.count("\n") + 1
    assert err.value.format().startswith(f"t.snepslog:{line}:{col}: error: ?")
    assert "a told wff may not contain" in err.value.message


def test_query_variables_bound_by_withall_or_withsome_may_be_told() -> None:
    (c,) = parse("ActPlan(Greet, withsome(?x, Here(?x, ?y), say(?x, ?y), say(nobody))).")
    assert c.kind == "assert"
    assert [c.kind for c in parse("P(?x)?\nperform withall(?x, P(?x), say(?x))")] == [
        "ask",
        "perform",
    ]
