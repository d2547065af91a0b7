"""The SNePSLOG parser: text to :class:`Command` objects holding interned terms.

The grammar (``snepslog.lark``, shipped beside this module) is LALR(1). The terms are built
*while* parsing, by a lark transformer given to the parser (lark calls it at each reduction,
in source order), so:

- the first problem in the text is the one reported, whether it is a syntax error or a
  misuse found while building a term (a wrong ``andor`` number, a wrong number of arguments
  after ``define-frame``);
- the variables of ``all(x)(...)`` and ``nexists(...)(x)(...)`` are known before their body
  is read: the head of a quantifier is reduced before its body, so the builder keeps a stack
  of the names in scope and turns an identifier into a variable when its name is bound.

The :class:`lark.Lark` object is built once, on first use, and shared; the state of one
parse (the text, the arities, the scopes) lives in a thread-local slot that the builder's
callbacks read, so parsing is safe from several threads.
"""

from __future__ import annotations

import math
import re
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cache
from importlib import resources
from operator import itemgetter
from typing import Any

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.lark import PostLex
from lark.parsers.lalr_analysis import Shift

from sneps.errors import SnepslogSyntaxError
from sneps.terms import (
    AndOr,
    App,
    Not,
    Term,
    TermSet,
    Thresh,
    Variable,
    andor,
    app,
    entail,
    forall,
    members,
    neg,
    nexists,
    num,
    parts,
    string,
    sym,
    thresh,
    tset,
    var,
    variables,
)

__all__ = ["Command", "parse", "parse_term", "COMMAND_KINDS"]

COMMAND_KINDS = frozenset(
    {
        "assert", "assert-forward", "ask", "ask-noinfer", "perform", "clearkb",
        "clear-infer", "set-mode", "define-frame", "list-asserted-wffs", "list-wffs",
    }
)


@dataclass(frozen=True, slots=True)
class Command:
    """One SNePSLOG command.

    ``kind`` is one of :data:`COMMAND_KINDS`. ``term`` is the wff of ``assert``,
    ``assert-forward``, ``ask`` and ``ask-noinfer`` and the act of ``perform`` (``None``
    for the other kinds). ``line`` and ``column`` (1-based) locate the command's first
    character; ``text`` is the command as written, from its first to its last character
    (comments inside it included). ``name`` is the frame name of ``define-frame`` and the
    mode of ``set-mode`` (``"set-mode-1"``...); ``slots`` the slot names of
    ``define-frame``.
    """

    kind: str
    term: Term | None
    line: int
    column: int
    text: str
    name: str | None = None
    slots: tuple[str, ...] = ()


# --------------------------------------------------------------------------- state


@dataclass(slots=True)
class _Pending:
    kind: str
    term: Term | None
    name: str | None
    slots: tuple[str, ...]
    last: Token | None  # the command's last token, unless it is the file's last command
    lookahead: Token | None  # the token lexed last when the command was reduced


class _State:
    """What one call of :func:`parse` or :func:`parse_term` knows while it parses."""

    __slots__ = ("text", "file", "arities", "bound", "first", "last1", "last2", "pending",
                 "qvars", "_lines")

    def __init__(self, text: str, file: str | None, arities: dict[str, int] | None) -> None:
        self.text = text
        self.file = file
        self.arities: dict[str, int] = dict(arities) if arities else {}
        self.bound: dict[str, int] = {}  # names bound by an enclosing quantifier -> depth
        self.first: Token | None = None  # the first token of the text
        self.last1: Token | None = None  # the token lexed last
        self.last2: Token | None = None  # the one before it
        self.pending: list[_Pending] = []
        self.qvars: list[Token] = []  # every query variable's token, in source order
        self._lines: list[str] | None = None

    def source_line(self, line: int) -> str:
        if self._lines is None:
            self._lines = self.text.split("\n")
        if 1 <= line <= len(self._lines):
            return self._lines[line - 1].rstrip("\r")
        return ""

    def error(self, message: str, line: int, column: int) -> SnepslogSyntaxError:
        return SnepslogSyntaxError(
            message, file=self.file, line=line, column=column,
            source_line=self.source_line(line),
        )

    def error_at(self, tok: Token, message: str) -> SnepslogSyntaxError:
        return self.error(message, tok.line or 1, tok.column or 1)

    def bind(self, names: list[str]) -> None:
        for n in names:
            self.bound[n] = self.bound.get(n, 0) + 1

    def unbind(self, names: tuple[str, ...]) -> None:
        for n in names:
            left = self.bound[n] - 1
            if left:
                self.bound[n] = left
            else:
                del self.bound[n]


_LOCAL = threading.local()


def _state() -> _State:
    st: _State = _LOCAL.state
    return st


class _Track(PostLex):
    """Sees every significant token on its way from the lexer to the parser, and remembers
    the first and the last two: a command's first and last tokens are found from them."""

    always_accept: tuple[str, ...] = ()

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        st: _State = _LOCAL.state
        for tok in stream:
            if st.first is None:
                st.first = tok
            st.last2 = st.last1
            st.last1 = tok
            yield tok


# --------------------------------------------------------------------------- helpers

_ESCAPE = re.compile(r"\\(.)", re.S)
_ESCAPED = itemgetter(1)  # what an escape stands for (much faster than a template "\1")
MAX_COUNT_DIGITS = 18  # digits of a count (andor, thresh, nexists, i=>): more is refused


def _unquote(text: str) -> str:
    """The body of a ``"string"`` or ``|identifier|``, with ``\\c`` read as ``c``."""
    body = text[1:-1]
    return _ESCAPE.sub(_ESCAPED, body) if "\\" in body else body


def _brief(text: str) -> str:
    """``text`` as quoted in a message: at most 24 characters."""
    return text if len(text) <= 24 else text[:21] + "..."


def _name_of(tok: Token) -> str:
    return _unquote(tok.value) if tok.type == "QID" else tok.value


def _count(args: list[Term]) -> int:
    """The number of distinct members of a connective's arguments (sets flattened)."""
    out: set[Term] = set()
    for a in args:
        out.update(members(a))
    return len(out)


def _nonempty(kw: Token, args: list[Term]) -> int:
    """The number of arguments of a connective, which must have one (``and{{}}`` has none)."""
    n = _count(args)
    if n == 0:
        head = f"{kw.value}(...)" if kw.type in ("ANDOR", "THRESH") else kw.value
        raise _state().error_at(kw, f"{head}{{...}} needs at least one argument")
    return n


def _andor(lo: int, hi: int, args: list[Term]) -> Term:
    """``andor(lo, hi){args}``, where ``andor(0, 0){P}`` is ``neg(P)``: for a connective P
    that is its dual (``~and{...}`` is ``thresh(n, n){...}``), as it reads back from str()."""
    t = andor(lo, hi, args)
    if isinstance(t, Not) and isinstance(t.arg, (AndOr, Thresh)):
        return neg(t.arg)
    return t


def _and(args: list[Term]) -> Term:
    n = _count(args)
    return _andor(n, n, args)


def _or(args: list[Term]) -> Term:
    return _andor(1, _count(args), args)


def _whole(st: _State, tok: Token, what: str, text: str | None = None) -> int:
    """The whole number of ``tok`` (or ``text``, a part of it), a count of arguments:
    one of more than :data:`MAX_COUNT_DIGITS` digits is refused, at the token."""
    value = tok.value if text is None else text
    if not re.fullmatch(r"-?[0-9]+", value):
        raise st.error_at(tok, f"{what} takes whole numbers, not {_brief(value)}")
    sign, digits = ("-", value[1:]) if value.startswith("-") else ("", value)
    digits = digits.lstrip("0") or "0"
    if len(digits) > MAX_COUNT_DIGITS:
        raise st.error_at(tok, f"{what} takes a count, not a number of {len(digits)} digits")
    return int(sign + digits)


def _terms(children: list[Any]) -> list[Term]:
    return [c for c in children if isinstance(c, Term)]


# --------------------------------------------------------------------------- builder


class _Builder(Transformer[Token, Any]):
    """The callbacks lark calls at each reduction of the grammar, in source order.

    One instance is shared by the cached parser; the state of the parse in progress is
    :func:`_state`.
    """

    # ----------------------------------------------------------------- commands

    def _command(
        self, kind: str, term: Term | None, name: str | None = None,
        slots: tuple[str, ...] = (),
    ) -> None:
        st = _state()
        st.pending.append(_Pending(kind, term, name, slots, st.last2, st.last1))

    def assert_cmd(self, c: list[Any]) -> None:
        self._command("assert", c[0])

    def assert_forward(self, c: list[Any]) -> None:
        self._command("assert-forward", c[0])

    def ask(self, c: list[Any]) -> None:
        self._command("ask", c[0])

    def ask_noinfer(self, c: list[Any]) -> None:
        self._command("ask-noinfer", c[0])

    def perform(self, c: list[Any]) -> None:
        self._command("perform", c[1])

    def clearkb(self, c: list[Any]) -> None:
        self._command("clearkb", None)

    def clear_infer(self, c: list[Any]) -> None:
        self._command("clear-infer", None)

    def set_mode(self, c: list[Any]) -> None:
        self._command("set-mode", None, name=str(c[0].value))

    def list_asserted_wffs(self, c: list[Any]) -> None:
        self._command("list-asserted-wffs", None)

    def list_wffs(self, c: list[Any]) -> None:
        self._command("list-wffs", None)

    def define_frame(self, c: list[Any]) -> None:
        st = _state()
        name_tok: Token = c[1]
        slots = tuple(t.value for t in c[2:] if t.type == "ID")
        name = _name_of(name_tok)
        if not slots:
            rpar = next(t for t in c if t.type == "RPAR")
            raise st.error_at(
                rpar, f"define-frame {name} needs at least one slot (the first names the function)"
            )
        st.arities[name] = len(slots) - 1
        self._command("define-frame", None, name=name, slots=slots)

    def start(self, c: list[Any]) -> None:
        return None

    def single(self, c: list[Any]) -> Term:
        term: Term = c[0]
        return term

    # ----------------------------------------------------------------- atoms

    def ident(self, c: list[Any]) -> Term:
        name: str = c[0].value
        if name in _state().bound:
            return var(name)
        return sym(name)

    def qident(self, c: list[Any]) -> Term:
        return sym(_unquote(c[0].value))

    def number(self, c: list[Any]) -> Term:
        tok: Token = c[0]
        if not math.isfinite(float(tok.value)):
            raise _state().error_at(tok, f"number out of range: {_brief(tok.value)}")
        return num(tok.value)

    def string_(self, c: list[Any]) -> Term:
        return string(_unquote(c[0].value))

    def qvar(self, c: list[Any]) -> Term:
        tok: Token = c[0]
        _state().qvars.append(tok)
        return var(tok.value)

    def application(self, c: list[Any]) -> Term:
        st = _state()
        tok: Token = c[0]
        name = _name_of(tok)
        args: list[Term] = c[1:]
        expected = st.arities.get(name)
        if expected is not None and expected != len(args):
            raise st.error_at(
                tok,
                f"function {name} takes {expected} argument{'' if expected == 1 else 's'}"
                f" (define-frame), given {len(args)}",
            )
        return app(name, *args)

    def empty_application(self, c: list[Any]) -> Term:
        tok: Token = c[0]
        raise _state().error_at(
            tok,
            f"{tok.value}() has no arguments: write the constant {tok.value} without parentheses",
        )

    def set_(self, c: list[Any]) -> Term:
        return tset(c)

    def empty_set(self, c: list[Any]) -> Term:
        return tset(())

    # ----------------------------------------------------------------- connectives

    def negation(self, c: list[Any]) -> Term:
        return neg(c[0])

    def and_infix(self, c: list[Any]) -> Term:
        return _and(_terms(c))

    def or_infix(self, c: list[Any]) -> Term:
        return _or(_terms(c))

    def entail_op(self, c: list[Any]) -> Term:
        left: Term = c[0]
        op: Token = c[1]
        right: Term = c[2]
        try:
            if op.type == "AIMPL":
                return entail([left], [right], "and")
            if op.type == "NIMPL":
                return entail([left], [right], "num", _whole(_state(), op, "a numerical entailment", op.value[:-2]))
            return entail([left], [right], "or")
        except ValueError as exc:
            raise _state().error_at(op, str(exc)) from None

    def biconditional(self, c: list[Any]) -> Term:
        left: Term = c[0]
        right: Term = c[2]
        if isinstance(left, TermSet) or isinstance(right, TermSet) or left is right:
            return _and([entail([left], [right], "and"), entail([right], [left], "and")])
        return thresh(1, 1, [left, right])

    def body(self, c: list[Any]) -> list[Term]:
        # The members, as one set: the connective flattens it once, so a set written as a
        # member stays a member (``and{{a, b}, c}`` has two arguments), as str() shows.
        return [tset(c)]

    def connective(self, c: list[Any]) -> Term:
        kw: Token = c[0]
        args: list[Term] = c[1]
        n = _nonempty(kw, args)
        try:
            match kw.type:
                case "AND":
                    return _and(args)
                case "OR":
                    return _or(args)
                case "NAND":
                    return _andor(0, n - 1, args)
                case "NOR":
                    return _andor(0, 0, args)
                case "XOR":
                    return _andor(1, 1, args)
                case _:  # IFF
                    if n < 2:
                        raise ValueError("iff{...} needs at least two arguments")
                    return thresh(1, n - 1, args)
        except ValueError as exc:
            raise _state().error_at(kw, str(exc)) from None

    def andor_(self, c: list[Any]) -> Term:
        st = _state()
        kw: Token = c[0]
        _nonempty(kw, c[3])
        lo = _whole(st, c[1], "andor")
        hi = _whole(st, c[2], "andor")
        try:
            return _andor(lo, hi, c[3])
        except ValueError as exc:
            raise st.error_at(kw, str(exc)) from None

    def thresh_(self, c: list[Any]) -> Term:
        st = _state()
        kw: Token = c[0]
        args: list[Term] = c[-1]
        n = _nonempty(kw, args)
        lo = _whole(st, c[1], "thresh")
        hi = _whole(st, c[2], "thresh") if len(c) == 4 else n - 1
        try:
            return thresh(lo, hi, args)
        except ValueError as exc:
            raise st.error_at(kw, str(exc)) from None

    # ----------------------------------------------------------------- quantifiers

    def _head_vars(self, toks: list[Token]) -> tuple[str, ...]:
        st = _state()
        names: list[str] = []
        for tok in toks:
            if tok.value in names:
                raise st.error_at(tok, f"variable {tok.value} is listed twice")
            names.append(tok.value)
        st.bind(names)
        return tuple(names)

    def all_head(self, c: list[Any]) -> tuple[str, ...]:
        return self._head_vars(c[1:])

    def all_(self, c: list[Any]) -> Term:
        names: tuple[str, ...] = c[0]
        _state().unbind(names)
        return forall([var(n) for n in names], c[1])

    def nexists_head(self, c: list[Any]) -> tuple[Token, list[int | None], tuple[str, ...]]:
        st = _state()
        nums = [None if t.type == "UNDERSCORE" else _whole(st, t, "nexists") for t in c[1:4]]
        return (c[0], nums, self._head_vars(c[4:]))

    def nexists_(self, c: list[Any]) -> Term:
        st = _state()
        kw, nums, names = c[0]
        st.unbind(names)
        vs: list[Variable] = [var(n) for n in names]
        try:
            return nexists(nums[0], nums[1], nums[2], vs, [c[1]], [c[2]])
        except ValueError as exc:
            raise st.error_at(kw, str(exc)) from None


# --------------------------------------------------------------------------- the parser

# How the expected terminals are named in messages: as they are written.
_SPELLING = {
    "DOT": ".", "BANG": "!", "QQ": "??", "QMARK": "?", "RPAR": ")", "LPAR": "(",
    "LBRACE": "{", "RBRACE": "}", "COMMA": ",", "COLON": ":", "TILDE": "~",
    "PERFORM": "perform", "CLEARKB": "clearkb", "CLEARINFER": "clear-infer",
    "SETMODE1": "set-mode-1", "SETMODE2": "set-mode-2", "SETMODE3": "set-mode-3",
    "LISTASSERTED": "list-asserted-wffs", "LISTWFFS": "list-wffs",
    "DEFINEFRAME": "define-frame", "AND": "and", "OR": "or", "NAND": "nand", "NOR": "nor",
    "XOR": "xor", "IFF": "iff", "ANDOR": "andor", "THRESH": "thresh", "ALL": "all",
    "NEXISTS": "nexists", "UNDERSCORE": "_", "IFFOP": "<=>", "IMPL": "=>", "VIMPL": "v=>",
    "AIMPL": "&=>",
}
_DESCRIPTION = {
    "NIMPL": "a numerical entailment like 2=>",
    "ID": "an identifier",
    "QID": "a |quoted| identifier",
    "STRING": "a string",
    "QVAR": "a query variable like ?x",
    "NUMBER": "a number",
    "$END": "end of input",
}
_TERMINATORS = frozenset({"DOT", "BANG", "QMARK", "QQ"})
_CLOSERS = ("COMMA", "RPAR", "RBRACE", "COLON")
_IGNORED = frozenset({"WS", "COMMENT"})
_EMPTY = re.compile(
    r"(?:(?<![\w*-])(?:(and|or|nand|nor|xor|iff)|(andor|thresh)\s*\([^()]*\))\s*)?"
    r"\{\s*\Z"
)


@cache
def _lark() -> Lark:
    grammar = resources.files("sneps.snepslog").joinpath("snepslog.lark").read_text("utf-8")
    return Lark(
        grammar,
        parser="lalr",
        lexer="contextual",
        start=["start", "single"],
        transformer=_Builder(),
        postlex=_Track(),
        maybe_placeholders=False,
    )


def _spell(name: str) -> str:
    if name in _SPELLING:
        return f"'{_SPELLING[name]}'"
    return _DESCRIPTION.get(name, name)


def _join(names: list[str]) -> str:
    spelled = [_spell(n) for n in names]
    if len(spelled) == 1:
        return spelled[0]
    return ", ".join(spelled[:-1]) + " or " + spelled[-1]


def _shown(tok: Token) -> str:
    if tok.type == "$END":
        return "end of input"
    text = tok.value if len(tok.value) <= 24 else tok.value[:21] + "..."
    return f"'{text}'"


def _acceptable(state: Any) -> set[str] | None:
    """The terminals the parser in ``state`` can go on with, found by running the LALR
    table on a copy of its stack (lark's own ``expected`` set may name terminals that
    only an LALR state merged with this one accepts)."""
    try:
        conf = state.parse_conf
        states = conf.states
        end_state = conf.end_state
        stack0: list[Any] = list(state.state_stack)
    except AttributeError:  # pragma: no cover
        return None
    names = [t.name for t in _lark().terminals if t.name not in _IGNORED] + ["$END"]
    out: set[str] = set()
    for name in names:
        stack = list(stack0)
        for _ in range(10_000):
            entry = states[stack[-1]].get(name)
            if entry is None:
                break
            action, arg = entry
            if action is Shift:
                out.add(name)
                break
            size = len(arg.expansion)
            if size:
                del stack[-size:]
            stack.append(states[stack[-1]][arg.origin.name][1])
            if name == "$END" and stack[-1] == end_state:
                out.add(name)
                break
    return out


def _translate(st: _State, exc: UnexpectedInput) -> SnepslogSyntaxError:
    """A human message, at the right place, for lark's complaint."""
    text = st.text
    if isinstance(exc, UnexpectedCharacters):
        pos: int = exc.pos_in_stream or 0
        ch = text[pos] if pos < len(text) else ""
        if text.startswith("^^", pos):
            message = ("^^ (a Lisp escape in SNePS 2.8) is not supported: "
                       "primitive acts are attached from Python")
        elif ch == '"':
            message = "unterminated string"
        elif ch == "|":
            message = "unterminated |quoted| identifier"
        else:
            message = f"unexpected character {ch!r}"
        return st.error(message, exc.line, exc.column)
    if isinstance(exc, UnexpectedToken):
        tok: Token = exc.token
        expected = _acceptable(exc.state)
        if expected is None:  # pragma: no cover - lark always gives the parser state
            expected = {e for e in exc.expected if e not in _IGNORED}
        line, column = tok.line or 1, tok.column or 1
        at_end = tok.type == "$END"
        if at_end:
            if getattr(tok, "end_line", None) is not None and st.last1 is not None:
                line, column = tok.end_line or line, tok.end_column or column
            else:
                line, column = 1, 1
        found = _shown(tok)
        if _TERMINATORS <= expected:
            if at_end:
                message = "missing terminator (., !, ? or ??) at end of input"
            else:
                message = f"unexpected {found}: expected one of: ., !, ?, ?? after the wff"
        elif tok.type == "RBRACE" and (empty := _EMPTY.search(text, 0, tok.start_pos or 0)):
            if empty.group(1):
                message = f"{empty.group(1)}{{}} needs at least one argument"
            elif empty.group(2):
                message = f"{empty.group(2)}(...){{}} needs at least one argument"
            else:
                message = "empty set {} where a wff is expected"
        elif "TILDE" in expected:  # a wff may start here
            if "CLEARKB" not in expected:
                what = "a wff"
            elif "DOT" in expected:  # after `perform ACT` or a keyword command
                what = "'.' or the next command"
            else:
                what = "a wff or a command"
            message = f"unexpected {found}: expected {what}"
        elif closers := [n for n in _CLOSERS if n in expected]:
            extra = ["ID"] if "ID" in expected else []
            message = f"unexpected {found}: expected {_join(extra + closers)}"
        elif expected and len(expected) <= 5:
            message = f"unexpected {found}: expected {_join(sorted(expected, key=_spell))}"
        else:
            message = f"unexpected {found}"
        return st.error(message, line, column)
    return st.error(str(exc), exc.line or 1, exc.column or 1)  # pragma: no cover


def _run(st: _State, start: str) -> Any:
    previous = getattr(_LOCAL, "state", None)
    _LOCAL.state = st
    try:
        return _lark().parse(st.text, start=start)
    except UnexpectedInput as exc:
        raise _translate(st, exc) from None
    finally:
        _LOCAL.state = previous


def parse(
    text: str, file: str | None = None, arities: dict[str, int] | None = None
) -> list[Command]:
    """Parse a SNePSLOG text into its commands, in order.

    ``file`` names the text in error messages. ``arities`` maps function names to their
    number of arguments, as declared by ``define-frame``: an application with another
    number of arguments is an error. The ``define-frame`` commands of ``text`` add to it,
    and the dictionary passed in is updated with them when, and only when, the whole text
    parses, so a caller keeps one dictionary across files and commands.

    Raises :class:`~sneps.errors.SnepslogSyntaxError` for the first problem of the text;
    nothing of a text with a problem is returned.
    """
    st = _State(text, file, arities)
    _run(st, "start")
    commands: list[Command] = []
    count = len(st.pending)
    for i, p in enumerate(st.pending):
        first = st.first if i == 0 else st.pending[i - 1].lookahead
        last = p.lookahead if i == count - 1 else p.last
        assert first is not None and last is not None
        if p.kind in ("assert", "assert-forward") and isinstance(p.term, Variable):
            raise st.error_at(first, f"{p.term} is a variable, not a proposition: it cannot be asserted")
        start_pos = first.start_pos or 0
        end_pos = last.end_pos if last.end_pos is not None else len(text)
        if p.kind in ("assert", "assert-forward") and p.term is not None:
            _refuse_free_query_variables(st, p.term, start_pos, end_pos)
        commands.append(
            Command(
                kind=p.kind, term=p.term, line=first.line or 1, column=first.column or 1,
                text=text[start_pos:end_pos], name=p.name, slots=p.slots,
            )
        )
    if arities is not None:
        arities.update(st.arities)
    return commands


_BINDERS = frozenset({"withall", "withsome"})  # acts whose first argument binds ?x


def free_query_variables(t: Term) -> set[Variable]:
    """The query variables (``?x``) of ``t`` that nothing in it binds.

    A ``withall`` or ``withsome`` act binds the variables it names and those of its
    condition, in its variables, its condition and its act (not in its default act).
    """
    free: set[Variable] = set()
    stack: list[tuple[Term, frozenset[Variable]]] = [(t, frozenset())]
    seen: set[tuple[Term, frozenset[Variable]]] = set()
    while stack:
        item = stack.pop()
        if item in seen:  # (a subterm met again: terms are shared)
            continue
        seen.add(item)
        u, bound = item
        if isinstance(u, Variable):
            if u.name.startswith("?") and u not in bound:
                free.add(u)
            continue
        if isinstance(u, App) and u.functor in _BINDERS and len(u.args) >= 2:
            inner = bound | set(variables(u.args[0])) | set(variables(u.args[1]))
            stack.extend((a, inner) for a in u.args[:3])
            stack.extend((a, bound) for a in u.args[3:])
            continue
        stack.extend((a, bound) for a in parts(u))
    return free


def _refuse_free_query_variables(st: _State, term: Term, start: int, end: int) -> None:
    """A told wff is a belief: a query variable in it, bound by nothing, is an error."""
    free = {v.name for v in free_query_variables(term)}
    if not free:
        return
    tok = next(
        (q for q in st.qvars if q.value in free and start <= (q.start_pos or 0) < end), None
    )
    name = tok.value if tok is not None else min(free)
    message = (f"{name} is a query variable: a told wff may not contain one "
               "(ask with ?, or quantify with all(x)(...))")
    if tok is None:  # pragma: no cover - every query variable comes from a token
        raise st.error(message, 1, 1)
    raise st.error_at(tok, message)


def parse_term(
    text: str, file: str | None = None, arities: dict[str, int] | None = None
) -> Term:
    """Parse one wff or term, with no terminator: ``parse_term(str(t)) is t``.

    ``arities`` (read, not changed) are the ``define-frame`` arities to check against.
    """
    st = _State(text, file, arities)
    term: Term = _run(st, "single")
    return term
