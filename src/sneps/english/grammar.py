"""English in: a sentence -> a command, knowledge, a question, or a polite refusal.

The grammar is the sentence skeleton ``english.lark`` (package data) followed by rules built
from the lexicon: one rule for every way of saying an act, a state or an argument. Each
built rule's name indexes a table of the parser (which entry, which slots in which order),
so the tree is turned into terms by table look-up; nothing is evaluated. The parser is
Earley (the lexicon's phrases overlap freely) over whole words, and is built once per
lexicon, on first use.

>>> from sneps.english import Lexicon, understand
>>> lex = Lexicon.loads('[acts.Goto]\\nargs = ["name"]\\nverb = "go"\\nrest = "to {0}"')
>>> understand("Go to Z3 now.", lex.with_names({}, names=["Z3"]))
Perform(act=<App Goto(Z3)>, urgent=True)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from importlib.resources import files
from typing import Any

from lark import Lark, Token, Transformer, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from sneps.english.lexicon import (
    ACT_KIND,
    Lexicon,
    Slot,
    Template,
    _Entry,
    join_and,
    words_of,
)
from sneps.terms import Term, app, entail

__all__ = [
    "Ask",
    "NotUnderstood",
    "Perform",
    "StopCommand",
    "Tell",
    "Understood",
    "grammar_text",
    "understand",
]


# --------------------------------------------------------------------------- results


@dataclass(frozen=True)
class Perform:
    """A command: perform ``act`` (``urgent``: "Go to Z3 now.")."""

    act: Term
    urgent: bool = False


@dataclass(frozen=True)
class StopCommand:
    """"Stop." / "Stop what you are doing."."""


@dataclass(frozen=True)
class Tell:
    """Knowledge told: the propositions to believe (rules or ``Holds(...)`` beliefs), and the
    sentence they were told in."""

    terms: tuple[Term, ...]
    text: str


@dataclass(frozen=True)
class Ask:
    """A question. ``kind`` is ``"where"``, ``"doing"``, ``"yes-no"`` (``term``: the state
    asked about) or ``"why"`` (``term``: the act)."""

    kind: str
    term: Term | None = None


@dataclass(frozen=True)
class NotUnderstood:
    """A sentence that was not understood; ``message`` is the reply, naming the word or the
    phrase at fault."""

    message: str


Understood = Perform | StopCommand | Tell | Ask | NotUnderstood


# --------------------------------------------------------------------------- building the grammar

_NOTHING = '"{nothing}"'  # a literal no input word can be (the splitter drops braces)


def _lit(word: str) -> str:
    return '"' + word.lower().replace("\\", "\\\\").replace('"', '\\"') + '"'


@dataclass(frozen=True)
class _Rule:
    """A built rule: the term it makes from its children (slot values in text order)."""

    entry: _Entry | None       # None for an argument phrase
    order: tuple[int, ...]     # the slot index of each child
    term: Term | None = None   # an argument phrase's term


class _Grammar:
    """The grammar of one lexicon: its text and the tables its rules index."""

    def __init__(self, lexicon: Lexicon) -> None:
        self.lexicon = lexicon
        self.rules: dict[str, _Rule] = {}
        self.lines: list[str] = []
        self._kinds: dict[str, str] = {}
        self._seen: set[tuple[str, tuple[str, ...]]] = set()
        self._build()

    def _nonterminal(self, kind: str, form: str | None) -> str:
        if kind == ACT_KIND:
            return "act_ing" if form in ("progressive", "gerund") else "act_cmd"
        name = self._kinds.get(kind)
        if name is None:
            name = f"arg_{len(self._kinds)}"
            self._kinds[kind] = name
        return name

    def _alternative(self, group: str, prefix: str, entry: _Entry | None, t: Template,
                     term: Term | None = None) -> str | None:
        parts: list[str] = []
        order: list[int] = []
        key: list[str] = []
        for piece in t:
            if isinstance(piece, Slot):
                assert entry is not None
                nt = self._nonterminal(entry.kinds[piece.index], piece.form)
                parts.append(nt)
                order.append(piece.index)
                key.append("<" + nt + ">")
            else:
                for w in words_of(piece):
                    parts.append(_lit(w))
                    key.append(w.lower())
        if not parts:
            return None
        seen = (group, tuple(key))
        if seen in self._seen:  # the first entry to claim a phrase keeps it
            return None
        self._seen.add(seen)
        name = f"{prefix}_{len(self.rules)}"
        self.rules[name] = _Rule(entry, tuple(order), term)
        # A phrase without slots beats one with slots ("go to the parking zone" is Park,
        # not Goto(the parking zone)).
        priority = ".2" if not order and entry is not None else ""
        self.lines.append(f"{name}{priority}: {' '.join(parts)}")
        return name

    def _group(self, group: str, names: Sequence[str | None]) -> None:
        alts = [n for n in names if n is not None]
        self.lines.append(f"{group}: " + (" | ".join(alts) if alts else _NOTHING))

    def _build(self) -> None:
        lex = self.lexicon
        cmds: list[str | None] = []
        ings: list[str | None] = []
        for act in lex.acts:
            for t in act.heard_phrases("base"):
                cmds.append(self._alternative("act_cmd", "ac", act, t))
            for t in act.heard_phrases("progressive"):
                ings.append(self._alternative("act_ing", "ag", act, t))
        stmts: list[str | None] = []
        questions: list[str | None] = []
        for state in lex.states:
            for t in state.statements():
                stmts.append(self._alternative("state_stmt", "ss", state, t))
                low = [p.lower() if isinstance(p, str) else p for p in t[:2]]
                if low == ["you", "are"] and len(t) > 2:  # "if in z4"
                    stmts.append(self._alternative("state_stmt", "ss", state, t[2:]))
            for t in state.question_forms():
                questions.append(self._alternative("state_q", "sq", state, t))
        self._group("act_cmd", cmds)
        self._group("act_ing", ings)
        self._group("state_stmt", stmts)
        self._group("state_q", questions)
        by_kind: dict[str, list[str | None]] = {k: [] for k in self._kinds}
        for phrase in lex.phrases():
            if phrase.kind in self._kinds:
                by_kind[phrase.kind].append(
                    self._alternative(self._kinds[phrase.kind], "an", None, phrase.words, phrase.term)
                )
        for kind, nt in list(self._kinds.items()):
            self._group(nt, by_kind.get(kind, []))

    def text(self) -> str:
        return _static_grammar() + "\n// ---- built from the lexicon\n" + "\n".join(self.lines) + "\n"


@cache
def _static_grammar() -> str:
    return files("sneps.english").joinpath("english.lark").read_text(encoding="utf-8")


def grammar_text(lexicon: Lexicon) -> str:
    """The whole grammar for ``lexicon`` (the skeleton and the built rules), for reading."""
    return _parser(lexicon).grammar.text()


# --------------------------------------------------------------------------- the tree -> terms


class _Build(Transformer[Token, Any]):
    def __init__(self, grammar: _Grammar) -> None:
        super().__init__()
        self.g = grammar
        self.lex = grammar.lexicon

    def __default__(self, data: str, children: list[Any], meta: Any) -> Any:
        rule = self.g.rules.get(str(data))
        if rule is None:
            # a group (act_cmd, arg_0, ...) passes its one child through
            if len(children) == 1:
                return children[0]
            return Tree(data, children, meta)
        if rule.entry is None:
            return rule.term
        args: list[Term | None] = [None] * len(rule.entry.slots)
        for index, value in zip(rule.order, children, strict=True):
            args[index] = value
        return rule.entry.build([a for a in args if a is not None])

    # commands
    def perform(self, ch: list[Any]) -> Perform:
        return Perform(ch[0])

    def perform_urgent(self, ch: list[Any]) -> Perform:
        return Perform(ch[0], urgent=True)

    def stop(self, ch: list[Any]) -> StopCommand:
        return StopCommand()

    # knowledge
    def higher(self, ch: list[Any]) -> list[Term]:
        return [self.lex.priority_term(ch[0], b) for b in ch[1]]

    def lower(self, ch: list[Any]) -> list[Term]:
        return [self.lex.priority_term(b, ch[0]) for b in ch[1]]

    def acts_ing(self, ch: list[Any]) -> list[Term]:
        return list(dict.fromkeys(ch))

    def abort(self, ch: list[Any]) -> list[Term]:
        return [self.lex.abort_term()]

    def one_condition(self, ch: list[Any]) -> tuple[str, list[Term]]:
        return ("or", ch)

    def all_conditions(self, ch: list[Any]) -> tuple[str, list[Term]]:
        return ("and", ch)

    def any_condition(self, ch: list[Any]) -> tuple[str, list[Term]]:
        return ("or", ch)

    def tell_plain(self, ch: list[Any]) -> tuple[Term, ...]:
        return tuple(ch[0])

    def tell_if(self, ch: list[Any]) -> tuple[Term, ...]:
        (kind, ants), cqs = ch
        return tuple(entail(ants, [c], kind) for c in cqs)

    def tell_if_after(self, ch: list[Any]) -> tuple[Term, ...]:
        cqs, (kind, ants) = ch
        return tuple(entail(ants, [c], kind) for c in cqs)

    def tell_policy(self, ch: list[Any]) -> tuple[Term, ...]:
        state, act = ch
        return (app(self.lex.logic["policy"], state, act),)

    def tell_policy_after(self, ch: list[Any]) -> tuple[Term, ...]:
        act, state = ch
        return (app(self.lex.logic["policy"], state, act),)

    # questions
    def ask_where(self, ch: list[Any]) -> Ask:
        return Ask("where")

    def ask_doing(self, ch: list[Any]) -> Ask:
        return Ask("doing")

    def ask_yes_no(self, ch: list[Any]) -> Ask:
        return Ask("yes-no", ch[0])

    def ask_why(self, ch: list[Any]) -> Ask:
        return Ask("why", ch[0])

    def start(self, ch: list[Any]) -> Any:
        return ch[0]


# --------------------------------------------------------------------------- the parser


class _Parser:
    def __init__(self, lexicon: Lexicon) -> None:
        self.grammar = _Grammar(lexicon)
        self.lark = Lark(self.grammar.text(), parser="earley", lexer="basic", start="start")
        self.vocabulary = frozenset(
            str(t.pattern.value) for t in self.lark.terminals if t.pattern.type == "str"
        )
        self.build = _Build(self.grammar)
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
    """What ``text`` says, as a :class:`Perform`, :class:`StopCommand`, :class:`Tell`,
    :class:`Ask` or :class:`NotUnderstood`. Case, punctuation and spacing do not matter.
    Never raises on any text."""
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


def _understand(text: str, lexicon: Lexicon) -> Understood:
    original = words_of(text)
    if not original:
        return NotUnderstood("I did not hear anything.")
    words = [w.lower() for w in original]
    p = _parser(lexicon)
    for i, (w, o) in enumerate(zip(words, original, strict=True)):
        if w not in p.vocabulary:
            if lexicon.names and i > 0 and words[i - 1] in ("to", "in", "at", "from") and len(lexicon.names) <= 12:
                # Most likely a place the map does not have: say which there are.
                known = join_and(list(lexicon.names))
                return NotUnderstood(f"I do not know the word {_quote([o])}: the {lexicon.names_kind}s "
                                     f"I know are {known}.")
            return NotUnderstood(f"I do not know the word {_quote([o])}.")
    starts: dict[int, int] = {}
    pos = 0
    for i, w in enumerate(words):
        starts[pos] = i
        pos += len(w) + 1
    try:
        tree = p.lark.parse(" ".join(words))
    except UnexpectedEOF:
        return NotUnderstood(f"I do not understand {_quote(original)}: it is not finished.")
    except UnexpectedToken as exc:
        if exc.token.type == "$END":
            return NotUnderstood(f"I do not understand {_quote(original)}: it is not finished.")
        return NotUnderstood(_at(original, starts.get(exc.token.start_pos or 0, 0)))
    except UnexpectedCharacters as exc:  # pragma: no cover - every word is in the vocabulary
        return NotUnderstood(_at(original, starts.get(exc.pos_in_stream or 0, 0)))
    except UnexpectedInput:  # pragma: no cover
        return NotUnderstood(f"I do not understand {_quote(original)}.")
    result = p.build.transform(tree)
    if isinstance(result, tuple):
        return Tell(result, " ".join(text.split()))
    if isinstance(result, (Perform, StopCommand, Ask)):
        return result
    return NotUnderstood(f"I do not understand {_quote(original)}.")  # pragma: no cover


def _at(original: Sequence[str], i: int) -> str:
    if i <= 0:
        return f"I do not understand {_quote(original)}."
    return f"I do not understand {_quote([original[i]])} after {_quote(original[:i])}."

