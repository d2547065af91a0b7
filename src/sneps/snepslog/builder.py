"""The terms of a SNePSLOG text, built while it parses: lark's callbacks and their state.

lark calls :class:`Builder` at each reduction of the grammar, in source order, so the first
problem in the text is the one reported, whether it is a syntax error or a misuse found
while building a term (a wrong ``andor`` number, a wrong number of arguments after
``define-frame``); and the variables of ``all(x)(...)`` and ``nexists(...)(x)(...)`` are
known before their body is read (the head of a quantifier is reduced first: a stack of the
names in scope turns an identifier into a variable when its name is bound). The state of
one parse lives in a thread-local slot that the callbacks read (:func:`state`).
"""

from __future__ import annotations

import math
import re
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from operator import itemgetter
from typing import Any

from lark import Token, Transformer
from lark.lark import PostLex

from sneps.errors import SnepslogSyntaxError
from sneps.terms import (
    AndOr,
    Not,
    Term,
    TermSet,
    Thresh,
    Variable,
    andor,
    app,
    app0,
    entail,
    forall,
    members,
    neg,
    nexists,
    num,
    string,
    sym,
    thresh,
    tset,
    var,
)

__all__ = ["MAX_COUNT_DIGITS", "LOCAL", "Builder", "Pending", "State", "Track", "state"]


@dataclass(slots=True)
class Pending:
    kind: str
    term: Term | None
    name: str | None
    slots: tuple[str, ...]
    last: Token | None  # the command's last token, unless it is the file's last command
    lookahead: Token | None  # the token lexed last when the command was reduced
    arg: str | None = None  # issue 15: a command's other argument (a gloss, a path)


class State:
    """What one call of :func:`parse` or :func:`parse_term` knows while it parses."""

    __slots__ = ("text", "file", "arities", "bound", "first", "last1", "last2", "pending",
                 "qvars", "_lines", "escapes")

    def __init__(self, text: str, file: str | None, arities: dict[str, int] | None) -> None:
        self.text = text
        self.file = file
        self.arities: dict[str, int] = dict(arities) if arities else {}
        self.bound: dict[str, int] = {}  # names bound by an enclosing quantifier -> depth
        self.first: Token | None = None  # the first token of the text
        self.last1: Token | None = None  # the token lexed last
        self.last2: Token | None = None  # the one before it
        self.pending: list[Pending] = []
        self.qvars: list[Token] = []  # every query variable's token, in source order
        self._lines: list[str] | None = None
        self.escapes: dict[int, Any] = {}  # issue 15: Lisp escapes by offset (lisp.Escape)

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


LOCAL = threading.local()


def state() -> State:
    st: State = LOCAL.state
    return st


# ---- begin: issue 15 (sneps-commands) ----
#: The keyword commands whose optional arguments end with their line (SNePS 2.8 reads a
#: command on, past its line, only when it could not end there): after one of these, the
#: post-lexer puts an ``EOL`` token before the first token of a later line met outside
#: brackets, unless a ``.`` ended the command first.
LINE_COMMANDS = {
    "EXPERT", "NORMAL", "UNLABELED", "COPYRIGHT", "RESETNET", "TRACE", "UNTRACE",
    "DESCRIBETERMS", "LISTTERMS", "BELIEFSABOUT", "UNDEFINEFRAME", "LISTASSERTEDCTX",
    "LOADFILE", "DEMO", "SETMODE1", "SETMODE2", "SETMODE3", "ATTACHPRIMACTION", "DEFINEFRAME",
}
_OPENERS = frozenset({"LPAR", "LBRACE"})
_CLOSERS_ = frozenset({"RPAR", "RBRACE"})
# ---- end: issue 15 ----


class Track(PostLex):
    """Sees every significant token on its way from the lexer to the parser, and remembers
    the first and the last two: a command's first and last tokens are found from them.
    It also ends a keyword command of :data:`LINE_COMMANDS` at the end of its line."""

    always_accept: tuple[str, ...] = ()

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        st: State = LOCAL.state
        line_mode = False
        depth = 0
        prev: Token | None = None
        for tok in stream:
            if line_mode:
                if depth == 0 and prev is not None and (tok.line or 0) > (prev.end_line or prev.line or 0):
                    eol = Token.new_borrow_pos("EOL", "", prev)
                    st.last2, st.last1 = st.last1, eol
                    yield eol
                    line_mode = False
                elif depth == 0 and tok.type == "DOT":
                    line_mode = False
                elif tok.type in _OPENERS:
                    depth += 1
                elif tok.type in _CLOSERS_:
                    depth = max(0, depth - 1)
            if tok.type in LINE_COMMANDS:
                line_mode, depth = True, 0
            if st.first is None:
                st.first = tok
            st.last2 = st.last1
            st.last1 = tok
            prev = tok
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
        raise state().error_at(kw, f"{head}{{...}} needs at least one argument")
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


def _whole(st: State, tok: Token, what: str, text: str | None = None) -> int:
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


class Builder(Transformer[Token, Any]):
    """The callbacks lark calls at each reduction of the grammar, in source order.

    One instance is shared by the cached parser; the state of the parse in progress is
    :func:`_state`.
    """

    # ----------------------------------------------------------------- commands

    def _command(
        self, kind: str, term: Term | None, name: str | None = None,
        slots: tuple[str, ...] = (), arg: str | None = None,
    ) -> None:
        st = state()
        st.pending.append(Pending(kind, term, name, slots, st.last2, st.last1, arg))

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
        st = state()
        name_tok: Token = c[1]
        slots = tuple(t.value for t in c[2:] if t.type == "ID")
        gloss = next((_unquote(t.value) for t in c[2:] if t.type == "STRING"), None)
        name = _name_of(name_tok)
        if not slots:
            rpar = next(t for t in c if t.type == "RPAR")
            raise st.error_at(
                rpar, f"define-frame {name} needs at least one slot (the first names the function)"
            )
        st.arities[name] = len(slots) - 1
        self._command("define-frame", None, name=name, slots=slots, arg=gloss)

    # ---- begin: SNePS 2.8 commands of issue 15 (sneps-commands) ----

    def cend(self, c: list[Any]) -> Token:
        tok: Token = c[0]
        return tok

    def punct(self, c: list[Any]) -> Token:
        tok: Token = c[0]
        return tok

    def lisp_escape(self, c: list[Any]) -> None:
        tok: Token = c[0]
        st = state()
        esc = st.escapes.get(tok.start_pos or 0)
        self._command("lisp", None, name=esc.marker if esc is not None else "^")

    def simple_cmd(self, c: list[Any]) -> None:
        self._command(str(c[0].value), None)

    def trace_cmd(self, c: list[Any]) -> None:
        words = tuple(_name_of(t) for t in c[1:] if t.type in ("ID", "QID"))
        self._command(str(c[0].value), None, slots=words)

    def term_listing(self, c: list[Any]) -> None:
        term = next((t for t in c[1:] if isinstance(t, Term)), None)
        self._command(str(c[0].value), term)

    def undefine_frame(self, c: list[Any]) -> None:
        st = state()
        name = _name_of(c[1])
        st.arities.pop(name, None)
        self._command("undefine-frame", None, name=name)

    def list_asserted_in(self, c: list[Any]) -> None:
        self._command("list-asserted-wffs", None, name=_name_of(c[1]))

    def ask_cmd(self, c: list[Any]) -> None:
        kw: Token = c[0]
        limits = ()
        if len(c) > 2 and c[2].type == "QLIMIT":
            limits = tuple(re.findall(r"[0-9]+", c[2].value))
        kind = "ask-pos" if kw.type == "ASK" else str(kw.value)
        self._command(kind, c[1], slots=limits)

    def ask_limited(self, c: list[Any]) -> None:
        tok: Token = c[1]
        limits = tuple(re.findall(r"[0-9]+", tok.value))
        st = state()
        for n in limits:
            _whole(st, tok, "a question's limit", n)
        self._command("ask", c[0], slots=limits)

    def activate(self, c: list[Any]) -> None:
        self._command("activate", c[1])

    def activate_forward(self, c: list[Any]) -> None:
        self._command("activate!", c[1])

    def load_cmd(self, c: list[Any]) -> None:
        tok: Token = c[0]
        kw, rest = tok.value.split(None, 1)
        quoted = rest.startswith('"')
        path = rest[1:-1] if quoted else rest
        if not quoted and path.endswith(".") and len(path) > 1:
            path = path[:-1]  # `load file.` : the command's own full stop
        if not path:
            raise state().error_at(tok, f"{kw} needs a file")
        self._command(kw, None, arg=path)

    def demo_menu(self, c: list[Any]) -> None:
        self._command("demo", None)

    def set_mode_arg(self, c: list[Any]) -> None:
        flag: Token = c[1]
        if flag.value.lower() not in ("t", "nil"):
            raise state().error_at(flag, f"set-mode-3 takes t or nil, not {_brief(flag.value)}")
        self._command("set-mode", None, name="set-mode-3", arg=flag.value.lower())

    def attach_primaction(self, c: list[Any]) -> None:
        st = state()
        names = [t for t in c[1:] if t.type in ("ID", "QID")]
        if len(names) % 2:
            raise st.error_at(names[-1], "attach-primaction takes pairs: an act name, then its function")
        self._command("attach-primaction", None, slots=tuple(_name_of(t) for t in names))

    # ---- end: issue 15 ----

    # ---- contexts and belief revision (SNeBR): begin

    def _word(self, c: list[Any], i: int) -> str | None:
        toks = [x for x in c if isinstance(x, Token) and x.type in ("ID", "QID", "BRARG")]
        return _name_of(toks[i]) if len(toks) > i else None

    def _ctx_terms(self, c: list[Any]) -> Term | None:
        return next((x for x in c if isinstance(x, Term)), None)

    def br_mode(self, c: list[Any]) -> None:
        self._command("br-mode", None, name=self._word(c, 0))

    def br_tie_mode(self, c: list[Any]) -> None:
        self._command("br-tie-mode", None, name=self._word(c, 0))

    def set_order(self, c: list[Any]) -> None:
        self._command("set-order", None, name=self._word(c, 0))

    def set_context(self, c: list[Any]) -> None:
        self._command("set-context", self._ctx_terms(c), name=self._word(c, 0))

    def set_default_context(self, c: list[Any]) -> None:
        self._command("set-default-context", None, name=self._word(c, 0))

    def add_to_context(self, c: list[Any]) -> None:
        self._command("add-to-context", self._ctx_terms(c), name=self._word(c, 0))

    def remove_from_context(self, c: list[Any]) -> None:
        self._command("remove-from-context", self._ctx_terms(c), name=self._word(c, 0))

    def list_contexts(self, c: list[Any]) -> None:
        self._command("list-contexts", None)

    def describe_context(self, c: list[Any]) -> None:
        self._command("describe-context", None, name=self._word(c, 0))

    def reply(self, c: list[Any]) -> None:
        self._command("reply", None, name=str(c[0].value))

    # ---- contexts and belief revision (SNeBR): end

    def start(self, c: list[Any]) -> None:
        return None

    def single(self, c: list[Any]) -> Term:
        term: Term = c[0]
        return term

    # ----------------------------------------------------------------- atoms

    def ident(self, c: list[Any]) -> Term:
        name: str = c[0].value
        if name in state().bound:
            return var(name)
        return sym(name)

    def qident(self, c: list[Any]) -> Term:
        return sym(_unquote(c[0].value))

    def number(self, c: list[Any]) -> Term:
        tok: Token = c[0]
        if not math.isfinite(float(tok.value)):
            raise state().error_at(tok, f"number out of range: {_brief(tok.value)}")
        return num(tok.value)

    def string_(self, c: list[Any]) -> Term:
        return string(_unquote(c[0].value))

    def qvar(self, c: list[Any]) -> Term:
        tok: Token = c[0]
        state().qvars.append(tok)
        return var(tok.value)

    def application(self, c: list[Any]) -> Term:
        st = state()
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
        # A predicate or function of no arguments (SNePS 2.8: Zero-Argument Predicates and
        # Functions): ``adult()``, a term of its own, not the constant ``adult``.
        st = state()
        tok: Token = c[0]
        name = _name_of(tok)
        expected = st.arities.get(name)
        if expected is not None and expected != 0:
            raise st.error_at(
                tok,
                f"function {name} takes {expected} argument{'' if expected == 1 else 's'}"
                " (define-frame), given 0",
            )
        return app0(name)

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
                return entail([left], [right], "num", _whole(state(), op, "a numerical entailment", op.value[:-2]))
            return entail([left], [right], "or")
        except ValueError as exc:
            raise state().error_at(op, str(exc)) from None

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
            raise state().error_at(kw, str(exc)) from None

    def andor_(self, c: list[Any]) -> Term:
        st = state()
        kw: Token = c[0]
        _nonempty(kw, c[3])
        lo = _whole(st, c[1], "andor")
        hi = _whole(st, c[2], "andor")
        try:
            return _andor(lo, hi, c[3])
        except ValueError as exc:
            raise st.error_at(kw, str(exc)) from None

    def thresh_(self, c: list[Any]) -> Term:
        st = state()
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
        st = state()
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
        state().unbind(names)
        return forall([var(n) for n in names], c[1])

    def nexists_head(self, c: list[Any]) -> tuple[Token, list[int | None], tuple[str, ...]]:
        st = state()
        nums = [None if t.type == "UNDERSCORE" else _whole(st, t, "nexists") for t in c[1:4]]
        return (c[0], nums, self._head_vars(c[4:]))

    def nexists_(self, c: list[Any]) -> Term:
        st = state()
        kw, nums, names = c[0]
        st.unbind(names)
        vs: list[Variable] = [var(n) for n in names]
        try:
            return nexists(nums[0], nums[1], nums[2], vs, [c[1]], [c[2]])
        except ValueError as exc:
            raise st.error_at(kw, str(exc)) from None
