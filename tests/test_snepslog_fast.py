"""The hand-written SNePSLOG parser reads every text as the grammar's LALR parser does (issue 17).

``sneps.snepslog.parse`` reads a text with :mod:`sneps.snepslog.fast` and gives a text it
gives up on to lark's LALR parser of ``snepslog.lark`` (:mod:`sneps.snepslog.lalr`). These
tests put the two side by side: wherever the fast parser reads a text to its end, lark's
parser reads the same commands (kinds, terms, places, texts, names, slots, arguments, and
the order their wffs were built in) and the same ``define-frame`` arities; and ``parse``
gives the same commands or the same error text as lark's parser, on every SNePSLOG file of
the repository, SNePS 2.8's demos, and drawn and mutated texts.
"""

from __future__ import annotations

import re
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lark import Lark

from fuzz.snepslog import GRAMMAR, grammar_scripts, mutated_scripts, scripts
from sneps.errors import SnepsError
from sneps.snepslog import Command, fast, lexer, parse, parse_term
from sneps.snepslog.lalr import parse_lalr, parse_term_lalr
from sneps.snepslog.parser import _parse_fast

ROOT = Path(__file__).resolve().parents[1]
DEMOS = Path("/work/shared/sneps28/demos")


def _lalr(text: str, arities: dict[str, int] | None = None) -> list[Command] | str:
    """Lark's commands for ``text``, or its error's text."""
    try:
        return parse_lalr(text, "t.snlog", arities)
    except SnepsError as exc:
        return str(exc)


def _same_as_lalr(text: str) -> bool:
    """Whether the fast parser read ``text``; if it did, it read what lark's parser reads.

    And ``parse`` gives lark's commands or lark's error text, whichever parser read it.
    """
    before = {"Old": 1}
    ref_arities = dict(before)
    ref = _lalr(text, ref_arities)
    try:  # any exception but a syntax error is a defect (a traceback to the user)
        public = parse(text, "t.snlog", dict(before))
    except SnepsError as exc:
        public = str(exc)  # type: ignore[assignment]
    assert public == ref
    if isinstance(ref, list):
        assert [c.built for c in public] == [c.built for c in ref]  # type: ignore[union-attr]
    try:
        commands, arities = _parse_fast(text, dict(before))
    except fast.Unparsed:
        return False
    assert isinstance(ref, list), f"the fast parser reads what lark refuses: {ref}"
    assert commands == ref
    assert [c.built for c in commands] == [c.built for c in ref]
    assert arities == ref_arities  # the frames after the text (set-mode-N forgets)
    return True


# ------------------------------------------------------------------ the grammar's terminals


def _parsed(pattern: str) -> str:
    """A regular expression as the ``re`` module reads it."""
    return repr(list(re._parser.parse(pattern)))  # type: ignore[attr-defined]


def test_the_fast_parser_knows_the_terminals_as_the_grammar_writes_them() -> None:
    grammar = Lark(GRAMMAR.read_text("utf-8"), parser="lalr", start=["start", "single"])
    terminals = {t.name: t for t in grammar.terminals}
    for name, pattern in lexer.PATTERNS.items():  # lark writes \t and \n as the characters
        assert _parsed(terminals[name].pattern.value) == _parsed(pattern), name
        assert lexer._RE[name].flags & re.S == (re.S if "s" in terminals[name].pattern.flags
                                               else 0), name
    keywords: dict[str, str] = {}
    for t in grammar.terminals:
        m = re.fullmatch(r"\(\?:([a-z|]+)\)\(\?!\[\\w\*-\]\)|([a-z0-9_-]+)\(\?!\[\\w\*!?-\]\)",
                         t.pattern.value)
        if m:
            for word in (m.group(1) or m.group(2)).split("|"):
                keywords[word] = t.name
    assert keywords == lexer.KEYWORDS
    assert set(terminals) - {"WS", "COMMENT"} == lexer._ALL_TERMINALS  # CONT: a pattern too
    # lark's priorities: what the fast lexer tries first, it tries first
    prio = {name: terminals[name].priority for name in lexer.PATTERNS}
    assert prio["LOADFILE"] > prio["ANSWER"] == prio["LISTASSERTEDCTX"] == prio["DIGITID"]
    assert prio["DIGITID"] > terminals["PERFORM"].priority > terminals["VIMPL"].priority
    assert terminals["VIMPL"].priority == prio["NIMPL"] > prio["ID"] == prio["NUMBER"]


# ------------------------------------------------------------------ files


def _files() -> list[Path]:
    skip = {".venv", ".git", "node_modules"}
    return sorted(
        p for p in ROOT.rglob("*")
        if p.suffix in (".snepslog", ".snlog") and not skip & set(p.parts)
    )


# written for names read without regard to case (keywords in capitals), as sneps run reads
_FOLDED_ONLY = frozenset({"tests/sneps28/reader.snlog"})


@pytest.mark.parametrize("path", _files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_snepslog_file_of_the_repository_reads_as_the_lalr_parser_reads_it(
    path: Path,
) -> None:
    if str(path.relative_to(ROOT)) in _FOLDED_ONLY:
        assert _same_folded(path.read_text("utf-8")), "left to the LALR parser"
        return
    assert _same_as_lalr(path.read_text("utf-8")), "left to the LALR parser"


@pytest.mark.skipif(not DEMOS.is_dir(), reason="SNePS 2.8's demos are not on this machine")
def test_sneps28_demos_read_as_the_lalr_parser_reads_them() -> None:
    read = 0
    for path in sorted(DEMOS.iterdir()):
        if path.is_file():
            text = path.read_bytes().decode("utf-8", "replace")
            read += _same_as_lalr(text)
    assert read


# ------------------------------------------------------------ what lark's lexer does by context

_TRICKY = [
    "Foo(perform). Bar(trace, ask, auto, _).",  # keywords where only a name may be
    "a\n1\nc ; SNeBR's answers alone on their lines\n",
    "a. c(x)? 1.",  # ... and names and numbers elsewhere
    "set-mode-3 t\nset-mode-3 NIL.\nset-mode-3\nP.",
    "trace a |b c|\nP(a).\nuntrace.\nexpert normal\n",
    'define-frame Likes (nil agent object) "the gloss"\nLikes(a, b).',
    'define-frame P (nil x)\n"a string".',
    "describe-terms P(a)\nQ(a).\nlist-terms {}\nbeliefs-about\n",
    "P(a)?(1 2) Q(b)?(3) R(c) ??",
    "adult(). 16R. P(13RC8-C2, 16R)!",
    "^^\n(attach-primaction f g)\n(foo)\n^^\nP. ^ (car x)\n% (assert a b)\nQ.",
    "wff1. wff2!",
    "list-asserted-wffs c\nlist-asserted-wffs\nlist-asserted-wffs.",
    'load f.snlog\ndemo "a b.snlog"\ndemo\nload g.',
    "activate! P(a)! activate Q(b). activate! R",
    "nexists(1, _, 2)(x, y)(P(x): Q(y)). all(x, y)(P(x) => all(z)(Q(z, y))).",
    "set-context c {}\nset-context d {a, b} or c.\nset-context e P(x)\nadd-to-context c Q",
    "br-mode auto. br-tie-mode manual\nbr-mode\nauto.\n",
    "perform a\nand{b}. perform c ~d.",
    "{P, Q} 2=> R. P v=> Q. {P, Q} &=> R. P <=> Q <=> R. ~P and Q or R => S.",
    "andor(0, 1){P, Q}. thresh(1){P, Q}. thresh(1, 2){P, Q, R}. iff{P, Q}.",
    "attach-primaction f g\nh(i). describe-context\ndescribe-context c\nreply.",
    "ask P(a). askwh Q(?x)? askifnot R?(1) askwhnot S",
    '"is a"(Bob, dog). 16R(a, "x"). "p"(). P("s").',  # strings, digit names as functors
]


@pytest.mark.parametrize("text", _TRICKY)
def test_the_fast_parser_reads_what_lark_reads_by_context(text: str) -> None:
    assert _same_as_lalr(text)


@pytest.mark.parametrize("text", [
    "P(a", "P(a)", "and{}.", "andor(2, 1){P}.", "f(a) foo.", "P(a)?x.", "all(x, x)(P(x)).",
    "add-to-context ;c\n0\n", "P(a ;b\n#)", "?x.", "P(?x).", "{}.", "perform", "^ (x) and",
    "set-mode-3 maybe", "load \"\"",
    "P(" * 3000 + "a" + ")" * 3000,
])
def test_a_text_with_a_problem_is_refused_in_the_lalr_parsers_words(text: str) -> None:
    assert not _same_as_lalr(text)
    with pytest.raises(SnepsError) as exc:
        parse(text, "t.snlog")
    assert str(exc.value) == _lalr(text)


def test_a_valid_text_nested_deeper_than_the_descent_goes_is_read_by_the_grammar() -> None:
    text = "P(" * 3000 + "a" + ")" * 3000 + "."
    assert not _same_as_lalr(text)
    assert parse(text) == parse_lalr(text)


def test_define_frame_arities_are_read_and_kept_as_the_lalr_parser_keeps_them() -> None:
    arities: dict[str, int] = {"Old": 2}
    text = "define-frame Likes (nil a b)\nLikes(x, y).\nundefine-frame Old\nOld(a)."
    assert _same_as_lalr(text)
    parse(text, None, arities)
    assert arities == {"Likes": 2}  # the frames after the text: Old undefined
    with pytest.raises(SnepsError) as exc:
        parse("Likes(a).", "t.snlog", {"Likes": 2})
    assert str(exc.value) == _lalr("Likes(a).", {"Likes": 2})


# ------------------------------------------------------------------ drawn texts

_SETTINGS = settings(max_examples=150, suppress_health_check=list(HealthCheck), deadline=None)
_WORDS = (
    "P Q x a c 1 2 -1 1.5 16R perform clearkb set-mode-3 t list-asserted-wffs define-frame "
    "br-mode auto set-context describe-context trace describe-terms undefine-frame ask askwh "
    "activate activate! demo attach-primaction and or nand iff andor thresh all nexists _ v "
    "v=> => &=> 2=> <=> ( ) { } , . ! ? ?? ?x ?(1) ?(2~1) : ~ |q| \"s\" load~f.snlog ^ andy "
    "{{}} wff1! ?p( \\ demo~f.snlog~bv"
).split()
_SEPARATORS = (" ", " ", "", "\n", "\t", " ;c\n")


@st.composite
def _soups(draw: st.DrawFn) -> str:
    """Tokens of every kind, in any order, separated by anything."""
    words = draw(st.lists(st.sampled_from(_WORDS), min_size=1, max_size=10))
    seps = draw(st.lists(st.sampled_from(_SEPARATORS), min_size=len(words),
                         max_size=len(words)))
    return "".join(w.replace("~", " ") + s for w, s in zip(words, seps, strict=True))


@_SETTINGS
@given(grammar_scripts())
def test_scripts_drawn_from_the_grammar_read_alike(text: str) -> None:
    _same_as_lalr(text)


@_SETTINGS
@given(scripts())
def test_well_formed_scripts_are_read_by_the_fast_parser_as_by_lark(text: str) -> None:
    if isinstance(_lalr(text), list):
        assert _same_as_lalr(text), "a well-formed script left to the LALR parser"


@_SETTINGS
@given(mutated_scripts())
def test_mutated_scripts_read_or_are_refused_alike(data: bytes) -> None:
    _same_as_lalr(data.decode("utf-8", "replace"))


@_SETTINGS
@given(_soups())
def test_token_soups_read_or_are_refused_alike(text: str) -> None:
    _same_as_lalr(text)


# ------------------------------------------------------------------ terms, threads, imports


@pytest.mark.parametrize("text", [
    "all(x)(Man(x) => Mortal(x))", "{}", "{a, {}}", "p()", "?x", "16R", "|a b|", '"s"',
    "nexists(_, 1, _)(x)(P(x): Q(x))", "~and{a, b}", "P(a) v=> Q(b)",
])
def test_parse_term_reads_as_the_lalr_parser_reads(text: str) -> None:
    assert fast.parse_single(text) is parse_term_lalr(text)
    assert parse_term(text) is parse_term_lalr(text)
    assert parse_term(str(parse_term(text))) is parse_term(text)


@pytest.mark.parametrize("text", ["P(a).", "P(a", "^ (x)", "f(a) b", ""])
def test_parse_term_refuses_in_the_lalr_parsers_words(text: str) -> None:
    with pytest.raises(SnepsError) as new:
        parse_term(text, "t")
    with pytest.raises(SnepsError) as ref:
        parse_term_lalr(text, "t")
    assert str(new.value) == str(ref.value)


def test_threads_parsing_at_once_each_read_their_own_text() -> None:
    texts = [f"all(x{i})(P{i}(x{i}) => Q{i}(x{i})). trace t{i}\nR{i}(a)?" for i in range(8)]
    expected = [parse(t) for t in texts]
    results: dict[int, list[Command]] = {}

    def work(i: int) -> None:
        for _ in range(200):
            got = parse(texts[i])
            if got != expected[i]:
                results[i] = got
                return

    threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == {}


def test_a_text_without_a_problem_never_imports_lark() -> None:
    code = (
        "import sys\n"
        "from sneps.snepslog import parse, parse_term\n"
        "parse(open(sys.argv[1], encoding='utf-8').read())\n"
        "parse_term('all(x)(P(x) => Q(x))')\n"
        "print(sorted(m for m in sys.modules if m == 'lark' or m.startswith('lark.')))\n"
    )
    agent = ROOT / "src" / "uxo" / "agent.snepslog"
    out = subprocess.run([sys.executable, "-c", code, str(agent)], capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "[]"


# ------------------------------------------- names read without regard to case (SNePS 2.8)


def _same_folded(text: str) -> bool:
    """With a table of symbols, both parsers read the same commands and the same spellings."""
    before = {"OLD": "Old", "SAY": "say"}
    ref_symbols = dict(before)
    try:
        ref: list[Command] | str = parse_lalr(text, "t.snlog", None, ref_symbols)
    except SnepsError as exc:
        ref = str(exc)
        assert ref_symbols == before  # a text that does not parse adds no symbol
    symbols = dict(before)
    try:
        public: list[Command] | str = parse(text, "t.snlog", None, symbols)
    except SnepsError as exc:
        public = str(exc)
    assert public == ref
    assert symbols == ref_symbols
    if isinstance(ref, list):
        assert [c.built for c in public] == [c.built for c in ref]  # type: ignore[union-attr]
    fast_symbols = dict(before)
    try:
        commands, _ = _parse_fast(text, None, fast_symbols)
    except fast.Unparsed:
        return False
    assert commands == ref
    assert fast_symbols == ref_symbols
    return True


@pytest.mark.parametrize("text", [
    *_TRICKY,
    "Man(socrates). all(X)(man(x) => MORTAL(X)). Mortal(?WHO)? mortal(?who)?",
    "P(|Bob|, bob, BOB, \"Bob\", 16r, 16R). old(x). ?P(Bob)? ?p(bob)?",
    "define-frame Likes (nil agent object)\nlikes(a, b). LIKES(b, c).",
    "define-frame Likes (nil agent object)\nlikes(a).",
])
def test_the_two_parsers_fold_the_case_of_names_alike(text: str) -> None:
    assert _same_folded(text) or text.endswith("likes(a).")


@pytest.mark.parametrize("path", _files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_snepslog_file_reads_alike_in_both_parsers_with_case_folded(path: Path) -> None:
    assert _same_folded(path.read_text("utf-8")), "left to the LALR parser"


@_SETTINGS
@given(scripts())
def test_well_formed_scripts_fold_case_alike_in_both_parsers(text: str) -> None:
    _same_folded(text)


# ---------------------------- keywords and |escaped| names as SNePS 2.8's reader reads them
# SNePS 2.8 reads a SNePSLOG text with the Lisp reader, which reads every unescaped word in
# capitals: PERFORM is perform, ALL is all, |FOO| is foo; |foo| is a symbol of its own.


@pytest.mark.parametrize("text", [
    "ALL(X)(DOG(X) => Barks(X)). PERFORM Say(\"hi\"). P(a) AND Q(a) Or R(a).",
    "Br-Mode AUTO\nBR-TIE-MODE Manual\nSET-MODE-3 T\nEXPERT\nList-Asserted-Wffs\n",
    "Dog(|REX|). dog(rex)? |ALL|(x). P(|16R|, |Foo|, |A B|). ACTIVATE! P(a). P v=> Q. P V=> Q.",
    "LOAD f.snlog\nDEMO g.snlog T\nANDOR(0, 1){P, Q}. NEXISTS(1, _, 2)(x)({P(x)}: {Q(x)}).",
])
def test_keywords_in_capitals_read_alike_in_both_parsers_with_case_folded(text: str) -> None:
    assert _same_folded(text)


def test_keywords_in_capitals_are_keywords_where_names_are_read_without_regard_to_case() -> None:
    (told, perform, mode, br) = parse(
        'ALL(X)(DOG(X) => Barks(X)).\nPERFORM Say("hi")\nSET-MODE-3 T\nBR-MODE AUTO\n',
        symbols={})
    assert str(told.term) == "all(X)(DOG(X) => Barks(X))"
    assert (perform.kind, mode.kind, mode.arg, br.kind, br.name) == (
        "perform", "set-mode", "t", "br-mode", "auto")
    with pytest.raises(SnepsError):  # the library's names and keywords keep their case
        parse("PERFORM Say(\"hi\")\n")


def test_an_escaped_name_in_capitals_is_the_unescaped_name_and_in_small_letters_its_own() -> None:
    (a, b, c) = parse("P(|FOO|). P(foo). all(x)(Q(|X|) => R(x)).", symbols={})
    assert a.term is b.term
    assert str(c.term) == "all(x)(Q(x) => R(x))"
    (d, e) = parse("P(|Foo|). P(foo).", symbols={})
    assert d.term is not e.term
    (f, g) = parse("P(|FOO|). P(foo).")  # (the library: as written)
    assert f.term is not g.term


def test_set_mode_n_resets_the_frames_alike_in_both_parsers() -> None:
    # set-mode-1 and -2 forget the frames; set-mode-3 puts in Mode 3's predefined ones
    assert _same_as_lalr("define-frame L (nil a)\nset-mode-1\nL(a, b).\nset-mode-2\nL(a, b, c).")
    assert _same_as_lalr("set-mode-3\nActPlan(a, b).\nset-mode-1\nActPlan(a, b, c).")
    assert not _same_as_lalr("set-mode-3\nActPlan(a, b, c).")
    assert _same_as_lalr("set-mode-3 t\nwithall(?x, P(?x), say(?x)).")  # ([else] is optional)
    assert not _same_as_lalr("set-mode-3 t\nwithall(?x, P(?x), say(?x), say(a), say(b)).")
    arities: dict[str, int] = {"Old": 1}
    parse("set-mode-1\ndefine-frame New (nil a)", None, arities)
    assert arities == {"New": 1}


def test_both_parsers_gather_a_withalls_variables_and_take_mode_3s_optional_else() -> None:
    for text in ("perform withall(?x, ?y, P(?x, ?y), Q(?x, ?y)).",
                 "set-mode-3\nperform withsome(?x, P(?x), Q(?x)).",
                 "set-mode-3\nperform withall(?x, ?y, ?z, P(?x, ?y, ?z), Q(?x), R(?y)).",
                 "set-mode-3\nperform withall(?x, P(?x), Q(?x), R(?x), S(?x))."):
        assert _same_as_lalr(text) or "error" in str(_lalr(text))
    commands = parse("perform withall(?x, ?y, P(?x, ?y), Q(?x, ?y)).")
    assert str(commands[0].term) == "withall({?x, ?y}, P(?x, ?y), Q(?x, ?y))"
    assert "takes 4 arguments" in str(_lalr("set-mode-3\nperform withall(?x, P(?x), Q, R, S)."))
