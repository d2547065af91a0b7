r"""English in: understand a sentence, or say why it was not understood.

The parser is Earley (the lexicon's phrases overlap freely) over whole words, over the
grammar built from the lexicon (:mod:`sneps.english.rules`), and is built once per
lexicon, on first use; its trees become results in :mod:`sneps.english.tree`.

>>> from sneps.english import Lexicon, understand
>>> lex = Lexicon.loads('[acts.Goto]\nargs = ["name"]\nverb = "go"\nrest = "to {0}"')
>>> understand("Go to Z3 now.", lex.with_names({}, names=["Z3"]))
Perform(act=<App Goto(Z3)>, urgent=True)
"""

from __future__ import annotations

import copy
import re
import threading
from collections import deque
from collections.abc import Iterator, Mapping, Sequence
from functools import cache
from typing import Any, NamedTuple

from lark import Lark, Token, Tree
from lark.exceptions import (
    GrammarError,
    UnexpectedCharacters,
    UnexpectedEOF,
    UnexpectedInput,
    UnexpectedToken,
)
from lark.grammar import NonTerminal, Rule, RuleOptions, Terminal
from lark.lexer import PatternStr, TerminalDef
from lark.load_grammar import Grammar, load_grammar
from lark.parsers import earley as lark_earley

from sneps.caching import load_pickled, save_pickled
from sneps.english.entries import ActEntry
from sneps.english.lexicon import Lexicon
from sneps.english.rules import NAME, SLOTS, BuiltGrammar, Lit, static_grammar
from sneps.english.tree import TreeToResult
from sneps.english.understood import (
    Ask,
    AskKind,
    NotUnderstood,
    Perform,
    ResumeCommand,
    StopCommand,
    Tell,
    Understood,
)
from sneps.english.words import join_and, words_of
from sneps.terms import Term, sym

__all__ = [
    "Ask",
    "AskKind",
    "NotUnderstood",
    "Perform",
    "ResumeCommand",
    "StopCommand",
    "Tell",
    "Understood",
    "grammar_text",
    "understand",
]


def grammar_text(lexicon: Lexicon) -> str:
    """Return the whole grammar for ``lexicon`` (the skeleton and the built rules), for reading."""
    return _parser(lexicon).grammar.text()


# --------------------------------------------------------------------------- the parser


class _Compiled(Grammar):
    """A grammar compiled already (lark's BNF rules and terminals), for :class:`Lark`."""

    def __init__(self, compiled: tuple[Any, Any, Any]) -> None:
        self.compiled = compiled

    def compile(self, start: Any, terminals_to_keep: Any) -> Any:
        """The rules, terminals and ignored terminals, as compiled for ``start``."""
        if list(start) != _START or terminals_to_keep:  # pragma: no cover - not ours
            raise ValueError("compiled for another start symbol")
        return self.compiled


_START = ["start"]
_LARKS: dict[str, Lark] = {}  # the parser of each grammar text, per process
_LARKS_LIMIT = 16


class _Analysis:
    """lark's analysis of a grammar for Earley (FIRST, NULLABLE, the predictions), kept.

    Standing in for :class:`lark.parsers.grammar_analysis.GrammarAnalyzer` while a parser
    of kept rules is built: it gives what was computed for those rules (the same objects),
    and lets lark analyse any other rules itself.
    """

    def __init__(self, rules: Any, first: Any, nullable: Any, predictions: Any) -> None:
        self.rules = rules
        self.FIRST = first
        self.NULLABLE = nullable
        self.predictions = predictions

    def expand_rule(self, origin: Any) -> list[Any]:
        """What lark's analyser gives: items whose ``rule`` is each rule predicted."""
        return [_Item(r) for r in self.predictions[origin]]


class _Item(NamedTuple):
    rule: Any


_ANALYSING = threading.Lock()
_PRUNINGS: dict[int, tuple[Lark, _Pruning]] = {}


def _pruning(parser: Lark) -> _Pruning:
    """The first pass of ``parser``, made once per parser."""
    found = _PRUNINGS.get(id(parser))
    if found is None or found[0] is not parser:
        if len(_PRUNINGS) >= _LARKS_LIMIT:
            del _PRUNINGS[next(iter(_PRUNINGS))]
        found = _PRUNINGS[id(parser)] = (parser, _Pruning(parser))
    return found[1]


def _built(compiled: tuple[Any, Any, Any], analysis: _Analysis | None) -> Lark:
    """The Earley parser of compiled rules; with their kept analysis when there is one."""
    if analysis is None:
        return Lark(_Compiled(compiled), parser="earley", lexer="basic", start=_START[0])
    real = getattr(lark_earley, "GrammarAnalyzer")  # noqa: B009 - not in its __all__

    def analyser(parser_conf: Any, *args: Any, **kwargs: Any) -> Any:
        if parser_conf.rules is analysis.rules:
            return analysis
        return real(parser_conf, *args, **kwargs)

    with _ANALYSING:
        setattr(lark_earley, "GrammarAnalyzer", analyser)  # noqa: B010
        try:
            return Lark(_Compiled(compiled), parser="earley", lexer="basic", start=_START[0])
        finally:
            setattr(lark_earley, "GrammarAnalyzer", real)  # noqa: B010


class _Skeleton(NamedTuple):
    """The sentence skeleton as lark compiles it, once per process (and kept between them)."""

    terminals: list[TerminalDef]
    rules: list[Rule]    # its own rules, in the order of the text
    helpers: list[Rule]  # the rules lark makes of its EBNF (``_pre*``), put after every other
    ignore: list[str]


@cache
def _skeleton() -> _Skeleton:
    """The skeleton compiled by lark, with its slots (``act_cmd``...) left for the built rules.

    Each slot is defined by a placeholder for lark to compile the text, and the placeholders
    are dropped; ``number`` is kept whether or not the skeleton uses it (the built rules do).
    What lark makes of the text is kept in the user's cache (:mod:`sneps.caching`).
    """
    text = static_grammar() + "".join(f'\n{slot}: "{{nothing}}"' for slot in SLOTS) + "\n"
    kept = load_pickled("english-skeleton", text)
    if isinstance(kept, _Skeleton):
        return kept
    grammar, _ = load_grammar(text, "<english>", [], False)  # type: ignore[no-untyped-call]
    terminals, rules, ignore = grammar.compile([*_START, "number"], set())
    slots = set(SLOTS)
    own = [r for r in rules if r.origin.name not in slots and not r.origin.name.startswith("__")]
    helpers = [r for r in rules if r.origin.name.startswith("__")]
    made = _Skeleton(terminals, own, helpers, list(ignore))
    save_pickled("english-skeleton", text, made)
    return made


def _compiled(g: BuiltGrammar) -> tuple[list[TerminalDef], list[Rule], list[str]]:
    """What lark's compilation of ``g.text()`` gives, made from the built rules themselves.

    The skeleton's rules (compiled once), the built rules, then the skeleton's EBNF helpers,
    which is lark's order; then, as lark does, the rules nothing uses and their words are
    dropped. Only the names of the words lark would call ``__ANON_n`` differ.
    """
    sk = _skeleton()
    terminals = list(sk.terminals)
    by_word = {str(t.pattern.value): t.name for t in terminals if t.pattern.type == "str"}
    rules = list(sk.rules)
    for name, priority, alternatives in g.definitions:
        origin = NonTerminal(name)
        options = RuleOptions(priority=priority)
        for i, alt in enumerate(alternatives):
            expansion: list[Any] = []
            for part in alt:
                if isinstance(part, Lit):
                    term = by_word.get(part)
                    if term is None:
                        term = by_word[part] = f"'{part}'"  # never a name lark gives
                        terminals.append(TerminalDef(term, PatternStr(str(part))))
                    expansion.append(Terminal(term, filter_out=True))
                elif part == NAME:  # a name of the run: its word kept in the tree
                    expansion.append(Terminal(NAME, filter_out=False))
                else:
                    expansion.append(NonTerminal(part))
            rules.append(Rule(origin, expansion, i, None, options))
    rules += sk.helpers
    if len(set(rules)) != len(rules):
        raise GrammarError("Rules defined twice")
    while True:  # lark's: drop the rules nothing uses, until none is left
        count = len(rules)
        used = {s for r in rules for s in r.expansion if not s.is_term and s != r.origin}
        used.add(NonTerminal(_START[0]))
        rules = [r for r in rules if r.origin in used]
        if len(rules) == count:
            break
    words = {s.name for r in rules for s in r.expansion if s.is_term}
    terminals = [t for t in terminals if t.name in words or t.name in sk.ignore]
    return terminals, rules, sk.ignore


def _analysis(rules: list[Rule]) -> _Analysis:
    """What lark's analyser gives the Earley parser, computed as it does, without FOLLOW.

    The predictions of a rule's origin are the rules of each part reached by first parts,
    breadth first, in the order of the rules (lark's ``expand_rule``).
    """
    by_origin: dict[Any, list[Rule]] = {}
    for r in rules:
        by_origin.setdefault(r.origin, []).append(r)
    predictions: dict[Any, list[Rule]] = {}
    for origin in by_origin:
        seen = {origin}
        todo = deque([origin])
        found: list[Rule] = []
        while todo:
            for r in by_origin[todo.popleft()]:
                found.append(r)
                if r.expansion and not r.expansion[0].is_term and r.expansion[0] not in seen:
                    seen.add(r.expansion[0])
                    todo.append(r.expansion[0])
        predictions[origin] = found
    nullable: set[Any] = set()
    first: dict[Any, set[Any]] = {s: {s} for r in rules for s in r.expansion if s.is_term}
    for origin in by_origin:
        first[origin] = set()
    changed = True
    while changed:  # lark's FIRST and NULLABLE, to their fixpoint
        changed = False
        for r in rules:
            if r.origin not in nullable and all(s in nullable for s in r.expansion):
                nullable.add(r.origin)
                changed = True
            into = first[r.origin]
            for s in r.expansion:
                more = first[s] - into
                if more:
                    into |= more
                    changed = True
                if s not in nullable:
                    break
    return _Analysis(rules, first, nullable, predictions)


def _lark(g: BuiltGrammar) -> Lark:
    """The Earley parser of a built grammar: one per grammar text and process.

    Built from the rules themselves, not from the text: lark reads and compiles only the
    skeleton, once, so a new lexicon or map costs milliseconds, not the half second lark
    takes to read and analyse a grammar of a thousand rules.
    """
    text = g.text()
    found = _LARKS.get(text)
    if found is not None:
        return found
    compiled = _compiled(g)
    made = _built(compiled, _analysis(compiled[1]))
    if len(_LARKS) >= _LARKS_LIMIT:
        del _LARKS[next(iter(_LARKS))]
    _LARKS[text] = made
    return made


class _Words:
    """The tokens of a sentence of known words, for lark's Earley parser (``lex``)."""

    def __init__(self, tokens: list[Token]) -> None:
        self.tokens = tokens

    def lex(self, expects: Any) -> Iterator[Token]:
        """The tokens, one a word, as lark's basic lexer makes them."""
        return iter(self.tokens)


class _Pruned(dict[Any, list[Any]]):
    """lark's predictions, each list without the rules a sentence cannot use."""

    def __init__(self, full: Mapping[Any, list[int]], rules: Sequence[Any],
                 alive: bytearray) -> None:
        super().__init__()
        self.full = full
        self.rules = rules
        self.alive = alive

    def __missing__(self, origin: Any) -> list[Any]:
        rules, alive = self.rules, self.alive
        kept = [rules[i] for i in self.full[origin] if alive[i]]
        self[origin] = kept
        return kept


class _Pruning:
    """A cheap first pass before the Earley parse: the rules a sentence can use.

    A rule with a word the sentence does not have, or a part that derives nothing from its
    words, can take no part in a parse of it. The Earley parser predicts only the others
    (a tenth of the grammar's thousand rules or fewer), so it does the same work for those
    and none for the rest: the same parse, the same tree. A sentence that does not parse so
    is parsed again with every rule, for lark to say where it goes wrong as it always did.

    Rules are numbered, and everything is looked up by number or by name, not by lark's
    objects (whose hashes are computed in Python).
    """

    def __init__(self, parser: Lark) -> None:
        self.frontend = parser.parser
        self.earley = self.frontend.parser
        self.types = {str(t.pattern.value): t.name for t in parser.terminals
                      if t.pattern.type == "str"}
        self.rules: list[Any] = list(parser.rules)
        number = {id(r): i for i, r in enumerate(self.rules)}
        self.predictions: dict[Any, list[int]] = {
            origin: [number[id(r)] for r in predicted]
            for origin, predicted in self.earley.predictions.items()}
        self.origins: list[str] = [r.origin.name for r in self.rules]
        self.terms: list[frozenset[str]] = []
        self.need: list[int] = []
        self.by_term: dict[str, list[int]] = {}
        self.users: dict[str, list[int]] = {}
        self.empty: list[int] = []
        for i, r in enumerate(self.rules):
            terms = frozenset(x.name for x in r.expansion if x.is_term)
            parts = {x.name for x in r.expansion if not x.is_term}
            self.terms.append(terms)
            self.need.append(len(parts))
            for t in terms:
                self.by_term.setdefault(t, []).append(i)
            for n in parts:
                self.users.setdefault(n, []).append(i)
            if not r.expansion:
                self.empty.append(i)

    def alive(self, types: frozenset[str], dead: frozenset[int] = frozenset()) -> bytearray:
        """The rules all of whose words are among ``types`` and whose parts derive some.

        ``dead``: rules that are not to be used at all (a role the run has no name for).
        """
        alive = bytearray(len(self.rules))
        derived: set[str] = set()
        todo: list[str] = []
        left: dict[int, int] = {}
        terms, need, origins = self.terms, self.need, self.origins

        def done(r: int) -> None:
            alive[r] = 1
            if origins[r] not in derived:
                derived.add(origins[r])
                todo.append(origins[r])

        for r in self.empty:
            if r not in dead:
                done(r)
        for t in types:
            for r in self.by_term.get(t, ()):
                if need[r] == 0 and terms[r] <= types and r not in dead:
                    done(r)
        while todo:
            for r in self.users.get(todo.pop(), ()):
                count = left.get(r)
                if count is None:
                    count = need[r] if terms[r] <= types and r not in dead else -1
                if count < 0:
                    left[r] = count
                    continue
                left[r] = count = count - 1
                if count == 0:
                    done(r)
        return alive

    def tokens(self, words: Sequence[str], types: Mapping[str, str]) -> list[Token] | None:
        """The tokens of ``words`` as lark's lexer makes them; None for a word it does not know."""
        tokens: list[Token] = []
        pos = 0
        for w in words:
            kind = _NUMBER if _is_number(w) else types.get(w)
            if kind is None:
                return None
            end = pos + len(w)
            tokens.append(Token(kind, w, pos, 1, pos + 1, 1, end + 1, end))
            pos = end + 1
        return tokens

    def parse(self, tokens: list[Token], alive: bytearray) -> Tree[Token]:
        """The tree of ``tokens`` with the rules ``alive``; lark's error where there is none."""
        pruned = copy.copy(self.earley)
        pruned.predictions = _Pruned(self.predictions, self.rules, alive)
        tree: Tree[Token] = pruned.parse(_Words(tokens), _START[0])
        return tree

    def first(self, tokens: list[Token], dead: frozenset[int]) -> Tree[Token] | None:
        """The tree of ``tokens`` with the rules they can use, or None."""
        try:
            return self.parse(tokens, self.alive(frozenset(t.type for t in tokens), dead))
        except UnexpectedInput:
            return None

    def whole(self, tokens: list[Token], dead: frozenset[int]) -> Tree[Token]:
        """The tree of ``tokens`` with every rule but ``dead``; lark's error where there is none."""
        alive = bytearray(b"\x01") * len(self.rules)
        for r in dead:
            alive[r] = 0
        return self.parse(tokens, alive)


_NUMBER = "NUMBER"  # the skeleton's terminal of a number ("10", "10.5")
_NUMERAL = re.compile(r"[0-9]+(?:\.[0-9]+)?")


def _is_number(word: str) -> bool:
    return _NUMERAL.fullmatch(word) is not None


def _apart(lexicon: Lexicon) -> BuiltGrammar | None:
    """The lexicon's grammar apart from the run's names, if it serves them; else None.

    It serves names that are each one word of its own: not a word of the grammar, not a
    number, so that a word is a name or something else, never both, and a name has one
    word as each of its phrases had. Such a grammar is built once for every lexicon made
    from one by :meth:`Lexicon.with_names` whose roles come in the same order.
    """
    origin = lexicon.origin
    order = (*lexicon.role_names, *(r for r in lexicon.roles if r not in lexicon.role_names))
    g = origin.apart_cache.get(order)
    if not isinstance(g, BuiltGrammar):
        g = origin.apart_cache[order] = BuiltGrammar(lexicon, names_apart=True)
    words = {w for t in g.definitions for alt in t[2] for w in alt if isinstance(w, Lit)}
    for n in lexicon.names:
        said = words_of(n)
        if len(said) != 1 or said[0].lower() in words or _is_number(said[0]):
            return None
    return g


class _Parser:
    """The parser of one lexicon (one run's names): a grammar's, and what the run says of it."""

    def __init__(self, lexicon: Lexicon) -> None:
        self.lexicon = lexicon
        self.grammar = _apart(lexicon) or BuiltGrammar(lexicon)
        self.lark = _lark(self.grammar)
        self.pruning = _pruning(self.lark)
        self.types: Mapping[str, str] = self.pruning.types
        self.names: dict[str, Term] = {}  # the run's names by their word, apart
        dead: set[int] = set()
        if self.grammar.names_apart:
            if any(r.named for r in self.grammar.rules.values()):
                for n in lexicon.names:
                    self.names.setdefault(n.lower(), sym(n))
                self.types = {**self.types, **dict.fromkeys(self.names, NAME)}
            # the phrases of a role no name plays are not there
            idle = {name for name, r in self.grammar.rules.items()
                    if r.role is not None and r.role not in lexicon.role_names}
            dead = {i for i, r in enumerate(self.pruning.rules) if r.origin.name in idle
                    or any(s.name in idle for s in r.expansion)}
        self.dead = frozenset(dead)
        self.vocabulary = frozenset(self.types)
        self.build = TreeToResult(self.grammar, lexicon, self.names)
        # What each text was understood as: an Earley parse with this grammar takes some
        # milliseconds, and users say the same few sentences again and again.
        self.understood: dict[str, Understood] = {}


_UNDERSTOOD_LIMIT = 10_000  # texts remembered per lexicon


def _parser(lexicon: Lexicon) -> _Parser:
    cached = lexicon.parser_cache
    if isinstance(cached, _Parser):
        return cached
    made = _Parser(lexicon)
    lexicon.parser_cache = made
    return made


def _quote(words: Sequence[str]) -> str:
    return '"' + " ".join(words) + '"'


def understand(text: str, lexicon: Lexicon) -> Understood:
    """Return what ``text`` says, as a command, knowledge, a question or a refusal.

    The result is a :class:`Perform`, :class:`StopCommand`, :class:`Tell`, :class:`Ask` or
    :class:`NotUnderstood`. Case, punctuation and spacing do not matter. Never raises on
    any text.
    """
    try:
        remembered = _parser(lexicon).understood
        found = remembered.get(text)
        if found is None:
            found = _understand(text, lexicon)
            if len(remembered) < _UNDERSTOOD_LIMIT:
                remembered[text] = found
        return found
    except Exception:  # a bug must not reach the user: say so plainly
        return NotUnderstood("I do not understand that.")


# Contractions, said in full before the words are looked up ("what's" is "what is"); a
# lexicon that has the contracted word itself keeps it.
_CONTRACTIONS: dict[str, tuple[str, ...]] = {
    "what's": ("what", "is"), "where's": ("where", "is"), "how's": ("how", "is"),
    "who's": ("who", "is"), "that's": ("that", "is"), "it's": ("it", "is"),
    "what're": ("what", "are"), "where're": ("where", "are"), "you're": ("you", "are"),
    "i'm": ("i", "am"), "i'd": ("i", "d"), "don't": ("do", "not"), "doesn't": ("does", "not"),
    "isn't": ("is", "not"), "aren't": ("are", "not"), "can't": ("can", "not"),
    "won't": ("will", "not"), "didn't": ("did", "not"),
}

# Words that may come before a command's verb ("could you please clear ..."), and after
# its end ("... for me, please"): skipped to find the verb a command was meant to have.
_BEFORE_VERB = frozenset({"please", "kindly", "pls", "can", "could", "would", "will", "you", "i",
                          "want", "need", "to", "d", "like", "should", "must", "may", "try",
                          "go", "and", "ok", "okay", "now", "then", "immediately"})
_AFTER_ACT = frozenset({"please", "pls", "now", "immediately", "thanks", "thank", "you", "for",
                        "me", "ok", "okay", "asap"})

_HELP_HINT = 'Say "help" to hear what I can do.'

_UNKNOWN_SLOT = re.compile(r"\{(word|kind|known)\}")


def _expanded(original: Sequence[str], vocabulary: frozenset[str]) -> list[str]:
    out: list[str] = []
    for o in original:
        full = _CONTRACTIONS.get(o.lower())
        if full is None or o.lower() in vocabulary:
            out.append(o)
            continue
        first = o[:len(full[0])] if o.lower().startswith(full[0]) else full[0]
        out.extend((first, *full[1:]))
    return out


def _verb_at(words: Sequence[str], verbs: Mapping[str, list[ActEntry]]) -> int | None:
    """Return where the verb of a command is: the first command's verb after politeness.

    A polite word that is also a verb ("go") is the verb if nothing follows it.
    """
    fallback: int | None = None
    for i, w in enumerate(words):
        if w in _BEFORE_VERB:
            if w in verbs and fallback is None:
                fallback = i
            continue
        return i if w in verbs else fallback
    return fallback


def _asked(original: Sequence[str], words: Sequence[str], at: int) -> str:
    """The command as asked, from its verb on, without the politeness after it."""
    end = len(words)
    while end > at + 1 and words[end - 1] in _AFTER_ACT:
        end -= 1
    return " ".join([original[at].lower(), *original[at + 1:end]])


def _can(verb: str, p: _Parser) -> str:
    """What the agent can do with ``verb``: "I can clear the field."."""
    lex, g = p.lexicon, p.grammar
    can: list[str] = []
    for act in g.verbs[verb]:
        phrases = [t for t in act.heard_phrases("base") if t and isinstance(t[0], str)
                   and t[0].lower() == verb]
        said = lex.command_phrase(act, phrases[0] if phrases else None)
        if said not in can:
            can.append(said)
    return f"I can {join_and(can)}."


def _understand(text: str, lexicon: Lexicon) -> Understood:
    p = _parser(lexicon)
    original = _expanded(words_of(text), p.vocabulary)
    if not original:
        return NotUnderstood("I did not hear anything.")
    words = [w.lower() for w in original]
    verb = _verb_at(words, p.grammar.verbs)
    unknown = _unknown_word(original, words, verb, p)
    if unknown is not None:
        return unknown
    tokens = p.pruning.tokens(words, p.types)
    assert tokens is not None  # every word is known
    tree = p.pruning.first(tokens, p.dead)
    if tree is None:
        try:
            tree = p.pruning.whole(tokens, p.dead)
        except UnexpectedInput as exc:
            return _not_parsed(exc, original, words, verb, p)
    result = p.build.transform(tree)
    if isinstance(result, tuple):
        return Tell(result, " ".join(text.split()))
    if isinstance(result, (Perform, StopCommand, ResumeCommand, Ask, NotUnderstood)):
        return result
    return _not_understood(original)  # pragma: no cover


def _not_understood(original: Sequence[str]) -> NotUnderstood:
    return NotUnderstood(f"I do not understand {_quote(original)}. {_HELP_HINT}")


def _unfinished(original: Sequence[str], hint: str) -> NotUnderstood:
    return NotUnderstood(f"I do not understand {_quote(original)}: it is not finished. {hint}")


def _unknown_word(original: Sequence[str], words: Sequence[str], verb: int | None,
                  p: _Parser) -> NotUnderstood | None:
    """Name the first word outside the vocabulary, with what the agent can do; None if none."""
    lexicon = p.lexicon
    for i, (w, o) in enumerate(zip(words, original, strict=True)):
        if w in p.vocabulary or _is_number(w):
            continue
        before = i - 1
        if before > 0 and lexicon.names_article and words[before] == lexicon.names_article.lower():
            before -= 1  # "to the cellar"
        if (lexicon.unknown_name and lexicon.names and before >= 0
                and words[before] in lexicon.unknown_after and len(lexicon.names) <= 12):
            # Most likely a name the run does not have (the lexicon's [names] unknown and
            # after): say which there are.
            return NotUnderstood(_unknown_name(o, lexicon, lexicon.unknown_name))
        hint = _can(words[verb], p) if verb is not None and verb < i else _HELP_HINT
        return NotUnderstood(f"I do not know the word {_quote([o])}. {hint}")
    return None


def _unknown_name(word: str, lexicon: Lexicon, template: str) -> str:
    """The lexicon's reply to an unknown word that is most likely a name of the run."""
    fills = {"word": _quote([word]), "kind": lexicon.names_kind,
             "known": join_and([lexicon.name_said(n) for n in lexicon.names])}
    return _UNKNOWN_SLOT.sub(lambda m: fills[m.group(1)], template)


def _not_parsed(exc: UnexpectedInput, original: Sequence[str], words: Sequence[str],
                verb: int | None, p: _Parser) -> NotUnderstood:
    """Say where a sentence of known words went wrong, and what the agent can do."""
    unfinished = isinstance(exc, UnexpectedEOF) or (
        isinstance(exc, UnexpectedToken) and exc.token.type == "$END")
    if verb is not None:  # a command meant: what can be done with its verb
        can = _can(words[verb], p)
        if unfinished:
            return _unfinished(original, can)
        return NotUnderstood(f"I do not know how to {_asked(original, words, verb)}. {can}")
    if unfinished:
        return _unfinished(original, _HELP_HINT)
    starts: dict[int, int] = {}  # the index of the word at each position of the text parsed
    pos = 0
    for i, w in enumerate(words):
        starts[pos] = i
        pos += len(w) + 1
    if isinstance(exc, UnexpectedToken):
        return NotUnderstood(_at(original, starts.get(exc.token.start_pos or 0, 0)))
    if isinstance(exc, UnexpectedCharacters):  # pragma: no cover - every word is known
        return NotUnderstood(_at(original, starts.get(exc.pos_in_stream or 0, 0)))
    return _not_understood(original)  # pragma: no cover


def _at(original: Sequence[str], i: int) -> str:
    if i <= 0:
        return f"I do not understand {_quote(original)}. {_HELP_HINT}"
    return (f"I do not understand {_quote([original[i]])} after {_quote(original[:i])}. "
            f"{_HELP_HINT}")
