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

import re
from collections.abc import Mapping, Sequence

from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from sneps.english.entries import ActEntry
from sneps.english.lexicon import Lexicon
from sneps.english.parsing import LARKS as _LARKS  # noqa: F401 - the parsers, for tests to clear
from sneps.english.parsing import earley_parser, is_number, pruning
from sneps.english.rules import NAME, BuiltGrammar, Lit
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


def _apart(lexicon: Lexicon) -> BuiltGrammar | None:
    """The lexicon's grammar apart from the run's names, if it serves them; else None.

    It serves names that are each one word of its own: not a word of the grammar, not a
    number, so that a word is a name or something else, never both, and a name has one
    word as each of its phrases had. One such grammar serves every lexicon made from one
    by :meth:`Lexicon.with_names`: its roles are in the lexicon's order, not the run's, which
    changes nothing unless a role's phrase ends another's ("the zone", "the parking zone"),
    when the two could end a parse at the same word, or is another's (the first role would
    claim it): then the run's order is kept, and the grammar serves the runs with roles in
    that order.
    """
    origin = lexicon.origin
    roles = tuple(lexicon.roles)
    ends = [tuple(w.lower() for w in h) for r in roles for h in lexicon.roles[r].hear]
    if any(i != j and len(a) <= len(b) and b[-len(a):] == a
           for i, a in enumerate(ends) for j, b in enumerate(ends)):
        roles = (*lexicon.role_names, *(r for r in roles if r not in lexicon.role_names))
    g = origin.apart_cache.get(roles)
    if not isinstance(g, BuiltGrammar):
        g = origin.apart_cache[roles] = BuiltGrammar(lexicon, names_apart=True, roles=roles)
    words = {w for t in g.definitions for alt in t[2] for w in alt if isinstance(w, Lit)}
    for n in lexicon.names:
        said = words_of(n)
        if len(said) != 1 or said[0].lower() in words or is_number(said[0]):
            return None
    return g


class _Parser:
    """The parser of one lexicon (one run's names): a grammar's, and what the run says of it."""

    def __init__(self, lexicon: Lexicon) -> None:
        self.lexicon = lexicon
        self.grammar = _apart(lexicon) or BuiltGrammar(lexicon)
        self.lark = earley_parser(self.grammar)
        self.pruning = pruning(self.lark)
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
            lexed = p.pruning.tokens(words, p.types, numbers=False)
            assert lexed is not None
            tree = p.pruning.whole(lexed, p.dead)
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
        if w in p.vocabulary or is_number(w):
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
