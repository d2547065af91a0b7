"""Start-up: verb forms shipped as data, one English parser per process, cached grammars."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import lark
import pytest

from sneps.english import _skeleton_data
from sneps.english.forms import (
    forms_file,
    forms_of,
    lemminflect_forms,
    lexicon_words,
    read_forms,
    write_forms,
)

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = [ROOT / "src" / "uxo" / "lexicon.toml", ROOT / "examples" / "delivery" / "lexicon.toml"]


@pytest.mark.parametrize("lexicon", SHIPPED, ids=lambda p: p.parent.name)
def test_the_shipped_verb_forms_are_what_lemminflect_says(lexicon: Path) -> None:
    pytest.importorskip("lemminflect")
    shipped = read_forms(forms_file(lexicon).read_text(encoding="utf-8"), str(lexicon))
    wrong = {w: f for w, f in shipped.items() if lemminflect_forms(w) != f}
    assert not wrong, f"regenerate: python -m sneps.english.make_forms {lexicon}"


@pytest.mark.parametrize("lexicon", SHIPPED, ids=lambda p: p.parent.name)
def test_the_shipped_verb_forms_cover_every_word_of_their_lexicon(lexicon: Path) -> None:
    shipped = read_forms(forms_file(lexicon).read_text(encoding="utf-8"), str(lexicon))
    words = lexicon_words(tomllib.loads(lexicon.read_text(encoding="utf-8")))
    missing = sorted(words - set(shipped))
    assert not missing, (f"{missing[:10]}: regenerate with "
                         f"python -m sneps.english.make_forms {lexicon.relative_to(ROOT)}")


def test_the_demo_runs_without_loading_lemminflect_or_numpy(
    demo_modules: tuple[str, frozenset[str]],
) -> None:
    out, loaded = demo_modules
    assert "I am in Z1." in out
    assert not loaded.intersection(("lemminflect", "numpy"))


def test_a_word_no_data_file_has_gets_its_forms_from_lemminflect() -> None:
    pytest.importorskip("lemminflect")
    forms = forms_of("forsake")  # in no shipped lexicon
    assert (forms.ing, forms.past, forms.verb) == ("forsaking", "forsook", True)
    assert forms_of("forsook")[3:5] == ("forsake", "past")


def test_a_data_file_of_verb_forms_reads_back_what_was_written() -> None:
    pytest.importorskip("lemminflect")
    table = read_forms(write_forms(["Hide", "hid", "battery"]))
    assert set(table) == {"hide", "hid", "battery"}
    assert table["hide"].past == "hid" and table["hide"].verb
    assert (table["hid"].lemma, table["hid"].tense) == ("hide", "past")


def test_a_malformed_data_file_of_verb_forms_is_refused_with_its_line() -> None:
    with pytest.raises(ValueError, match=r"^f\.tsv:2: expected 7 tab-separated columns"):
        read_forms("# a comment\ngo\tgoing\n", "f.tsv")


def _snepslog_in_a_process(cache: Path) -> subprocess.CompletedProcess[str]:
    # issue 17: lark's LALR parser (and its grammar's analysis) only words a refusal
    code = (
        "from sneps.snepslog import parse\n"
        "print(len(parse("
        "'man(socrates).\\nall(x)(man(x) => mortal(x)).\\nmortal(socrates)?')))\n"
        "try:\n    parse('man(socrates')\n"
        "except Exception as exc:\n    assert 'error' in str(exc)\n"
    )
    env = {**os.environ, "XDG_CACHE_HOME": str(cache)}
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, check=True, env=env)


def test_the_snepslog_grammar_is_analysed_once_and_kept_in_the_user_cache(tmp_path: Path) -> None:
    assert _snepslog_in_a_process(tmp_path).stdout == "3\n"
    kept = list((tmp_path / "sneps-uxo").glob("snepslog-*.pickle"))
    assert len(kept) == 1 and kept[0].stat().st_size > 0
    assert (tmp_path / "sneps-uxo").stat().st_mode & 0o077 == 0  # private


def test_a_damaged_grammar_cache_is_rebuilt_not_trusted(tmp_path: Path) -> None:
    _snepslog_in_a_process(tmp_path)
    (kept,) = (tmp_path / "sneps-uxo").glob("snepslog-*.pickle")
    kept.write_bytes(b"not a cache")
    assert _snepslog_in_a_process(tmp_path).stdout == "3\n"
    assert kept.read_bytes() != b"not a cache"


def test_two_lexicons_of_one_grammar_share_one_parser_in_a_process() -> None:
    from sneps.english import Lexicon, understand
    from sneps.english.grammar import _parser

    text = '[acts.Goto]\nargs = ["name"]\nverb = "go"\nrest = "to {0}"'
    a = Lexicon.loads(text).with_names({}, names=["Z3"])
    b = Lexicon.loads(text).with_names({}, names=["Z3"])
    assert understand("Go to Z3.", a) == understand("Go to Z3.", b)
    assert _parser(a) is not _parser(b) and _parser(a).lark is _parser(b).lark


_STALE = ("import sneps.english._skeleton_data as shipped\n"
          "shipped.SHA256 = 'stale'  # english.lark edited since the data were written\n")


def test_the_english_grammar_compiled_in_one_process_serves_the_next(tmp_path: Path) -> None:
    code = (_STALE + "from sneps.english import Lexicon, understand\n"
            "lex = Lexicon.loads('[acts.Goto]\\nargs = [\"name\"]\\nverb = \"go\"\\n"
            "rest = \"to {0}\"').with_names({}, names=['Z3', 'Z4'])\n"
            "print(understand('Go to Z4 now.', lex), understand('Go to Z5.', lex))\n")
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           timeout=60, check=True, env=env).stdout for _ in range(2)]
    assert runs[0] == runs[1] and "Goto(Z4)" in runs[0] and "I do not know the word" in runs[0]
    assert len(list((tmp_path / "sneps-uxo").glob("english-*.pickle"))) == 1


@pytest.mark.skipif(lark.__version__ != _skeleton_data.LARK,
                    reason="the shipped skeleton serves only the lark it was made with")
def test_the_first_run_with_an_empty_cache_compiles_no_english_grammar(tmp_path: Path) -> None:
    code = ("import lark.load_grammar\n"
            "def refused(*args, **kwargs):\n"
            "    raise AssertionError('lark compiled a grammar')\n"
            "lark.load_grammar.load_grammar = refused\n"
            "from sneps.english import parsing, understand\n"
            "parsing.load_grammar = refused\n"
            "from uxo.mission import load_lexicon\n"
            "lex = load_lexicon().with_names({'field': 'Z1'}, names=['Z1', 'Z2'])\n"
            "print(understand('Go to Z2 now.', lex), understand('Clear the field.', lex))\n")
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, check=True, env=env)
    assert "Goto(Z2)" in done.stdout and "NotUnderstood" not in done.stdout
    assert not list((tmp_path / "sneps-uxo").glob("english-*.pickle"))


def test_a_parser_built_from_the_cache_understands_as_one_built_afresh(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from sneps.english import _skeleton_data, grammar, parsing, understand
    from uxo.mission import load_lexicon

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    sentences = ["Go to the parking zone.", "Go to Z3 now, please.", "Are you going to Z4?",
                 "If the battery is low then recharging has priority over searching.",
                 "Searching has higher priority than going to Z2 and talking to me.",
                 "Go to the field Z1.", "Stop searching.", "Go to Z9.", "Tell me where you are.",
                 "Clear", "Why did you go to Z3?", "How is the battery?", "Could you clear it"]
    said = []
    for stale in (False, True, True):  # shipped, then afresh (and kept), then from what was kept
        if stale:
            monkeypatch.setattr(_skeleton_data, "SHA256", "stale")
        grammar._LARKS.clear()
        parsing._skeleton.cache_clear()
        lex = load_lexicon().with_names({"field": "Z1", "parking": "Z5"},
                                        names=["Z1", "Z2", "Z3", "Z4", "Z5"])
        said.append([understand(s, lex) for s in sentences])
    parsing._skeleton.cache_clear()
    grammar._LARKS.clear()
    assert list((tmp_path / "sneps-uxo").glob("english-*.pickle"))
    assert said[0] == said[1] == said[2]


CORPUS = [
    "go to z3 now", "where are you going", "could you please clear the field for me",
    "why are you going to z4", "is the battery low", "go to the parking zone and then search",
    "recharging the battery has higher priority than searching and talking to me",
    "if the battery is low and you are in z2 then recharging the battery has priority over "
    "searching", "tell me what you are doing", "are you in z2", "how is the battery", "stop",
    "what is your goal", "pick up the uxo please", "go to z1 and then go to z2 and then go to z3",
    "when the battery is low talk to me", "talk to me when the battery is low", "abort",
    "are you searching", "why did you go to z3", "stop searching now", "do not search",
    "i want you to go to z2", "hello", "thanks", "help",
]


@pytest.mark.parametrize("sentence", CORPUS)
def test_the_first_pass_parses_a_sentence_as_the_whole_grammar_does(sentence: str) -> None:
    from sneps.english.grammar import _parser
    from uxo.mission import load_lexicon

    lex = load_lexicon().with_names({"field": "Z1", "parking": "Z5", "recharge": "Z3"},
                                    names=["Z1", "Z2", "Z3", "Z4", "Z5"])
    p = _parser(lex)
    tokens = p.pruning.tokens(sentence.split(), p.types)
    assert tokens is not None
    first = p.pruning.first(tokens, p.dead)
    assert first is not None and first == p.pruning.whole(tokens, p.dead)
    assert sum(p.pruning.alive(frozenset(t.type for t in tokens), p.dead)) < 200


def test_a_sentence_the_first_pass_cannot_parse_is_refused_as_before() -> None:
    from sneps.english import NotUnderstood, understand
    from sneps.english.grammar import _parser
    from uxo.mission import load_lexicon

    lex = load_lexicon().with_names({"field": "Z1"}, names=["Z1", "Z2"])
    p = _parser(lex)
    tokens = p.pruning.tokens("is the field z1".split(), p.types)
    assert tokens is not None and p.pruning.first(tokens, p.dead) is None
    said = understand("Is the field Z1?", lex)
    assert said == NotUnderstood('I do not understand "Z1" after "Is the field". Say "help" to '
                                 'hear what I can do.')


def test_a_cache_directory_others_can_write_into_is_not_used(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from sneps.caching import cache_dir

    shared = tmp_path / "sneps-uxo"
    shared.mkdir()
    shared.chmod(0o777)  # anyone could leave a pickle there
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache_dir() is None
    shared.chmod(0o700)
    assert cache_dir() == shared
