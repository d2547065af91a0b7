"""The English parser built from the rules, against lark reading the grammar's whole text.

The parser is made from the built rules (not from their text) and, for a map whose names
are words of their own, from one grammar for every map, a name being a terminal the run
resolves. The reference is what the parser was before: lark reading the text of the grammar
with the map's names in it, and lexing and parsing each sentence with every rule. Every
sentence found in the repository's tests, scenarios, examples and docs, and sentences made
from them and from the grammar's words, must be understood (or refused) by both alike.
"""

from __future__ import annotations

import ast
import copy
import random
import re
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from lark import Lark, Token
from lark.exceptions import UnexpectedInput

from sneps.english import Lexicon, NotUnderstood, understand
from sneps.english.grammar import _expanded, _parser, _understand
from sneps.english.parsing import LARKS, is_number
from sneps.english.rules import BuiltGrammar
from sneps.english.tree import TreeToResult
from sneps.english.understood import Understood
from sneps.english.words import words_of
from uxo.mission import load_lexicon

ROOT = Path(__file__).resolve().parent.parent


class _Reference:
    """The parser as it was: lark's own reading of the grammar text, the names in it.

    Its lexer, and the first pass as it was (the rules all of whose words the sentence has,
    by lark's objects).
    """

    def __init__(self, lark: Lark) -> None:
        self.lark = lark
        self.earley = lark.parser.parser
        self.types = {str(t.pattern.value): t.name for t in lark.terminals
                      if t.pattern.type == "str"}
        self.terms: dict[Any, frozenset[str]] = {}
        self.need: dict[Any, int] = {}
        self.by_term: dict[str, list[Any]] = {}
        self.users: dict[Any, list[Any]] = {}
        self.empty: list[Any] = []
        for r in lark.rules:
            terms = frozenset(x.name for x in r.expansion if x.is_term)
            parts = {x for x in r.expansion if not x.is_term}
            self.terms[r], self.need[r] = terms, len(parts)
            for t in terms:
                self.by_term.setdefault(t, []).append(r)
            for n in parts:
                self.users.setdefault(n, []).append(r)
            if not r.expansion:
                self.empty.append(r)

    def alive(self, types: frozenset[str]) -> set[Any]:
        alive: set[Any] = set()
        derived: set[Any] = set()
        todo: list[Any] = []
        left: dict[Any, int] = {}

        def done(r: Any) -> None:
            alive.add(r)
            if r.origin not in derived:
                derived.add(r.origin)
                todo.append(r.origin)

        for r in self.empty:
            done(r)
        for t in types:
            for r in self.by_term.get(t, ()):
                if self.need[r] == 0 and self.terms[r] <= types:
                    done(r)
        while todo:
            for r in self.users.get(todo.pop(), ()):
                count = left.get(r)
                if count is None:
                    count = self.need[r] if self.terms[r] <= types else -1
                if count < 0:
                    left[r] = count
                    continue
                left[r] = count = count - 1
                if count == 0:
                    done(r)
        return alive

    def tokens(self, words: list[str], types: Any, numbers: bool = True) -> list[str]:
        return words

    def first(self, words: list[str], dead: Any) -> Any:
        tokens: list[Token] = []
        pos = 0
        for w in words:
            kind = "NUMBER" if is_number(w) else self.types.get(w)
            if kind is None:
                return None
            end = pos + len(w)
            tokens.append(Token(kind, w, pos, 1, pos + 1, 1, end + 1, end))
            pos = end + 1
        alive = self.alive(frozenset(t.type for t in tokens))
        pruned = copy.copy(self.earley)
        pruned.predictions = _Kept(self.earley.predictions, alive)
        try:
            return pruned.parse(_Tokens(tokens), "start")
        except UnexpectedInput:
            return None

    def whole(self, words: list[str], dead: Any) -> Any:
        return self.lark.parse(" ".join(words))


class _Kept(dict[Any, list[Any]]):
    def __init__(self, full: dict[Any, list[Any]], alive: set[Any]) -> None:
        super().__init__()
        self.full, self.alive = full, alive

    def __missing__(self, origin: Any) -> list[Any]:
        kept = self[origin] = [r for r in self.full[origin] if r in self.alive]
        return kept


class _Tokens:
    def __init__(self, tokens: list[Token]) -> None:
        self.tokens = tokens

    def lex(self, expects: Any) -> Iterator[Token]:
        return iter(self.tokens)


_TEXTS: dict[str, Lark] = {}


_MADE: dict[int, tuple[Lexicon, BuiltGrammar, Lark, frozenset[str]]] = {}


def _reference_lark(lex: Lexicon) -> tuple[BuiltGrammar, Lark]:
    made = _MADE.get(id(lex))
    if made is None or made[0] is not lex:
        g = BuiltGrammar(lex)  # the names in it
        source = g.text()
        if source not in _TEXTS:
            _TEXTS[source] = Lark(source, parser="earley", lexer="basic", start="start")
        lark = _TEXTS[source]
        made = _MADE[id(lex)] = (lex, g, lark, frozenset(
            str(t.pattern.value) for t in lark.terminals if t.pattern.type == "str"))
    return made[1], made[2]


def _reference_vocabulary(lex: Lexicon) -> frozenset[str]:
    _reference_lark(lex)
    return _MADE[id(lex)][3]


def _reference_understand(text: str, lex: Lexicon) -> Understood:
    """``understand`` as it was, through lark's parser of the whole grammar text."""
    made = _parser(lex)
    g, lark = _reference_lark(lex)
    ref = object.__new__(type(made))
    ref.__dict__.update(made.__dict__)
    ref.grammar, ref.lark, ref.pruning = g, lark, _Reference(lark)
    ref.vocabulary = _reference_vocabulary(lex)
    ref.build, ref.names, ref.dead, ref.understood = TreeToResult(g, lex), {}, frozenset(), {}
    lex.parser_cache = ref
    try:
        return _understand(text, lex)
    except Exception:  # as understand says a bug
        return NotUnderstood("I do not understand that.")
    finally:
        lex.parser_cache = made


# ------------------------------------------------------------------ the sentences


def _strings_of_tests() -> Iterator[str]:
    for path in sorted((ROOT / "tests").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Constant) and isinstance(node.value, str)
                    and 0 < len(node.value) < 160 and "\n" not in node.value
                    and re.search(r"[A-Za-z]", node.value)):
                yield node.value


def _commands_of_tomls() -> Iterator[str]:
    for path in sorted([*(ROOT / "src").rglob("*.toml"), *(ROOT / "examples").rglob("*.toml"),
                        *(ROOT / "tests").rglob("*.toml")]):
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError):
            continue
        yield from (c for c in data.get("commands", []) if isinstance(c, str))


def _quoted_in_docs() -> Iterator[str]:
    paths = [*(ROOT / "docs").rglob("*.md"), ROOT / "README.md",
             *(ROOT / "tests" / "golden").glob("*")]
    for path in sorted(p for p in paths if p.is_file()):
        text = path.read_text(encoding="utf-8")
        yield from re.findall(r'"([^"\n]{2,120})"', text)
        yield from (m.strip() for m in re.findall(r"^: (.+)$", text, re.M))


def collected() -> list[str]:
    """Every sentence the repository says, once each, in a fixed order."""
    found = dict.fromkeys([*_strings_of_tests(), *_commands_of_tomls(), *_quoted_in_docs()])
    return list(found)


def generated(lex: Lexicon, seed: int, count: int) -> list[str]:
    """Sentences made from collected ones and from the grammar's words, drawn with ``seed``.

    A word dropped, doubled, replaced by a word of the grammar or a name (of the run or
    not), or a word of politeness added; or a few words of the grammar and names at random.
    """
    rng = random.Random(seed)
    words = sorted({w for t in BuiltGrammar(lex).definitions for alt in t[2] for w in alt
                    if isinstance(w, str) and not w.startswith(("ac_", "ag_", "an_", "ss_", "sq_"))
                    and w.islower() and "{" not in w and "_" not in w})
    names = [*lex.names, "Z9", "purple", "10", "2.5"]
    base = [s for s in collected() if words_of(s)]
    out: list[str] = []
    while len(out) < count:
        s = words_of(rng.choice(base))
        how = rng.randrange(6)
        at = rng.randrange(len(s))
        if how == 0 and len(s) > 1:
            del s[at]
        elif how == 1:
            s.insert(at, s[at])
        elif how == 2:
            s[at] = rng.choice(words)
        elif how == 3:
            s[at] = rng.choice(names)
        elif how == 4:
            s = [rng.choice(words + names) for _ in range(rng.randrange(1, 7))]
        else:
            s.insert(at, rng.choice(["please", "now", "the", "and", "then", "if", "not"]))
        out.append(" ".join(s) + rng.choice([".", "?", "", "!"]))
    return out


def _uxo(roles: dict[str, str], names: list[str]) -> Lexicon:
    return load_lexicon().with_names(roles, names=names)


MAPS = {
    "the demo's map": lambda: _uxo({"drop-off": "Z4", "field": "Z1", "parking": "Z5",
                                    "recharge": "Z3", "safe": "Z2"},
                                   ["Z1", "Z2", "Z3", "Z4", "Z5"]),
    "a map without a drop-off zone, roles in another order": lambda: _uxo(
        {"recharge": "Y3", "field": "Y1", "parking": "Y2"}, ["Y1", "Y2", "Y3", "Y7"]),
    "a map whose names are not words of their own": lambda: _uxo(
        {"field": "North field", "parking": "park", "recharge": "10"},
        ["North field", "park", "10", "Z2"]),
    "the delivery robot's rooms": lambda: Lexicon.load(
        ROOT / "examples" / "delivery" / "lexicon.toml").with_names(
            {}, names=["kitchen", "hall", "office", "cellar"]),
}


def _heard(lex: Lexicon, sentences: list[str]) -> list[str]:
    """The sentences all of whose words the parser knows: the others are refused before it."""
    vocabulary = _parser(lex).vocabulary
    return [s for s in sentences
            if (ws := _expanded(words_of(s), vocabulary))
            and all(w.lower() in vocabulary or is_number(w) for w in ws)]


def _first_pass_parses(text: str, lex: Lexicon) -> bool:
    """Whether the parser as it was understands ``text`` with its first pass (cheaply)."""
    vocabulary = _reference_vocabulary(lex)
    lark = _reference_lark(lex)[1]
    if lark not in _REFERENCES:
        _REFERENCES[lark] = _Reference(lark)
    words = [w.lower() for w in _expanded(words_of(text), vocabulary)]
    return _REFERENCES[lark].first(words, None) is not None


_REFERENCES: dict[Lark, _Reference] = {}


@pytest.mark.slow  # lark reads each map's whole grammar (1 s), and parses with every rule
@pytest.mark.timeout(600)
@pytest.mark.parametrize("name", list(MAPS))
def test_every_sentence_is_understood_as_lark_reading_the_whole_grammar_understands_it(
        name: str) -> None:
    """Every sentence understood, and every refusal's words for a tenth of those refused.

    lark's whole parse of a sentence refused (which says where it goes wrong) takes 50 ms
    or more: the other refusals are checked to be refused by the first pass as it was, and
    every sentence with a word that is both a number and a word of the grammar is checked
    in full. (The demo's map takes every sentence; the others a third of them.)
    """
    lex = MAPS[name]()
    every = collected() + generated(lex, seed=17, count=400)
    heard = _heard(lex, every)
    assert len(every) > 3000 and len(heard) > 400
    vocabulary = _parser(lex).vocabulary
    assert vocabulary == _reference_vocabulary(lex)
    if name != "the demo's map":  # a third of them: the same code with other names
        heard = heard[::3]
    differ, refused = [], 0
    for s in heard:
        now = understand(s, lex)
        both = any(is_number(w) and w.lower() in vocabulary for w in words_of(s))
        if ((_first_pass_parses(s, lex) or not isinstance(now, NotUnderstood)
                or refused % 10 == 0 or both) and now != _reference_understand(s, lex)):
            differ.append((s, now, _reference_understand(s, lex)))
        refused += isinstance(now, NotUnderstood)
    assert differ == []


def test_a_map_whose_names_are_words_of_their_own_shares_the_parser_of_every_other() -> None:
    demo, other = MAPS["the demo's map"](), _uxo(
        {"drop-off": "A4", "field": "A1", "parking": "A5", "recharge": "A3", "safe": "A2"},
        ["A1", "A2", "A3", "A4", "A5", "A6"])
    assert _parser(demo).lark is _parser(other).lark
    assert _parser(demo).grammar is _parser(other).grammar
    assert str(understand("Go to A6 now.", other)) == "Perform(act=<App Goto(A6)>, urgent=True)"
    assert str(understand("Go to the safe zone.", other)) == (
        "Perform(act=<App Goto(A2)>, urgent=False)")
    assert str(understand("Go to the safe zone.", demo)) == (
        "Perform(act=<App Goto(Z2)>, urgent=False)")


def test_a_name_that_is_a_word_of_the_grammar_gets_a_parser_with_the_names_in_it() -> None:
    odd = MAPS["a map whose names are not words of their own"]()
    assert not _parser(odd).grammar.names_apart
    assert _parser(MAPS["the demo's map"]()).grammar.names_apart
    assert is_number("10") and "10" in odd.names


def test_a_role_the_map_has_no_zone_for_is_not_understood_as_a_name() -> None:
    lex = MAPS["a map without a drop-off zone, roles in another order"]()
    said = understand("Go to the drop-off zone.", lex)
    assert said == _reference_understand("Go to the drop-off zone.", lex)
    assert type(said).__name__ == "NotUnderstood"


def test_a_new_map_costs_no_new_parser(monkeypatch: pytest.MonkeyPatch) -> None:
    understand("Search.", MAPS["the demo's map"]())
    built, made = dict(LARKS), []
    real = BuiltGrammar.__init__

    def counted(self: BuiltGrammar, *args: Any, **kwargs: Any) -> None:
        made.append(args)
        real(self, *args, **kwargs)

    monkeypatch.setattr(BuiltGrammar, "__init__", counted)
    lex = _uxo({"field": "B1", "parking": "B2"}, ["B1", "B2", "B3"])
    assert str(understand("Go to B3.", lex)) == "Perform(act=<App Goto(B3)>, urgent=False)"
    assert made == [] and built == LARKS


SMALL_GRAMMARS = {
    "ambiguous, with priorities": (
        """
        start: s
        s: a b | c | a _x
        a: "go" | "go" "to"
        b: "to" "z" | "z"
        c.2: "go" "to" "z"
        _x: "to" "z"
        %ignore " "
        """, ["go to z", "go z"]),
    "ambiguous, no priorities, splits alike": (
        """
        start: w+
        w: "a" | "a" "a"
        %ignore " "
        """, ["a", "a a", "a a a", "a a a a"]),
    "a cycle": (
        """
        start: x
        x: x | y | "a"
        y: x
        %ignore " "
        """, ["a"]),
}


@pytest.mark.parametrize("name", list(SMALL_GRAMMARS))
def test_the_tree_of_a_forest_is_the_one_lark_makes_of_it(name: str) -> None:
    from sneps.english.parsing import Pruning

    text, sentences = SMALL_GRAMMARS[name]
    lark = Lark(text, parser="earley", lexer="basic", start="start")
    first = Pruning(lark)
    for s in sentences:
        tokens = first.tokens(s.split(), first.types)
        assert tokens is not None
        assert first.whole(tokens, frozenset()) == lark.parse(s), s
