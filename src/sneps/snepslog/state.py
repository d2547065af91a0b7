"""The state of one SNePSLOG parse: its tokens, names in scope, commands found, errors."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from lark import Token
from lark.lark import PostLex

from sneps.errors import SnepslogSyntaxError
from sneps.terms import Term

from .common import (
    FOLDED,
    KEYWORD_TYPES,
    MAX_COUNT_DIGITS,
    bind,
    brief,
    count_value,
    keyword_text,
    line_ends,
    spelled,
    unbind,
    unquote,
)
from .lexer import escaped_symbol

__all__ = ["LINE_COMMANDS", "LOCAL", "MAX_COUNT_DIGITS", "Pending", "State", "Track", "state"]


@dataclass(slots=True)
class Pending:
    """A command reduced by the parser, waiting to be checked and carried out."""
    kind: str
    term: Term | None
    name: str | None
    slots: tuple[str, ...]
    last: Token | None  # the command's last token, unless it is the file's last command
    lookahead: Token | None  # the token lexed last when the command was reduced
    arg: str | None = None  # issue 15: a command's other argument (a gloss, a path)
    built: tuple[Term, ...] = ()  # the molecular terms built for it, in source order


class State:
    """What one call of :func:`parse` or :func:`parse_term` knows while it parses."""

    __slots__ = ("text", "file", "arities", "bound", "first", "last1", "last2", "pending",
                 "qvars", "_lines", "escapes", "built", "symbols")

    def __init__(
        self, text: str, file: str | None, arities: dict[str, int] | None,
        symbols: dict[str, str] | None = None,
    ) -> None:
        self.text = text
        self.symbols = symbols  # names read without regard to case (common.spelled), if given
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
        self.built: list[Term] = []  # molecular terms built since the last command, in order

    def source_line(self, line: int) -> str:
        """The text of line ``line`` of the source (empty when there is none)."""
        if self._lines is None:
            self._lines = self.text.split("\n")
        if 1 <= line <= len(self._lines):
            return self._lines[line - 1].rstrip("\r")
        return ""

    def error(self, message: str, line: int, column: int) -> SnepslogSyntaxError:
        """A syntax error at ``line`` and ``column``, with its source line."""
        return SnepslogSyntaxError(
            message, file=self.file, line=line, column=column,
            source_line=self.source_line(line),
        )

    def error_at(self, tok: Token, message: str) -> SnepslogSyntaxError:
        """A syntax error at the token ``tok``."""
        return self.error(message, tok.line or 1, tok.column or 1)

    def bind(self, names: list[str]) -> None:
        """The quantified variables ``names`` come into scope."""
        bind(self.bound, names)

    def unbind(self, names: tuple[str, ...]) -> None:
        """The quantified variables ``names`` go out of scope."""
        unbind(self.bound, names)


LOCAL = threading.local()


def state() -> State:
    """The parse state of this thread's parse."""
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
    """Sees every significant token on its way from the lexer to the parser.

    It remembers the first and the last two: a command's first and last tokens are found
    from them. It also ends a keyword command of :data:`LINE_COMMANDS` at the end of its
    line.
    """

    always_accept: tuple[str, ...] = ()

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        """Pass each token on, ending a line command's arguments at its line's end."""
        st: State = LOCAL.state
        line_mode = False
        depth = 0
        prev: Token | None = None
        symbols = st.symbols
        for tok in stream:
            if symbols is not None:
                if tok.type in FOLDED:
                    tok = Token.new_borrow_pos(tok.type, spelled(symbols, tok.value), tok)
                elif tok.type in KEYWORD_TYPES:
                    tok = Token.new_borrow_pos(tok.type, keyword_text(tok.type, tok.value), tok)
                elif tok.type == "QID" and (named := escaped_symbol(symbols, tok.value)):
                    tok = Token.new_borrow_pos(named[0], named[1], tok)
            if line_mode:
                if (
                    depth == 0
                    and prev is not None
                    and line_ends(st.text, prev.end_pos or 0, tok.start_pos or 0)
                ):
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



_unquote = unquote
_brief = brief


def _name_of(tok: Token) -> str:
    return _unquote(tok.value) if tok.type in ("QID", "STRING") else tok.value


def _whole(st: State, tok: Token, what: str, text: str | None = None) -> int:
    """The whole number of ``tok`` (or ``text``, a part of it), a count of arguments.

    One of more than :data:`MAX_COUNT_DIGITS` digits is refused, at the token.
    """
    value = tok.value if text is None else text
    n = count_value(value)
    if n == "whole":
        raise st.error_at(tok, f"{what} takes whole numbers, not {_brief(value)}")
    if isinstance(n, str):
        digits = len(value.lstrip("-").lstrip("0") or "0")
        raise st.error_at(tok, f"{what} takes a count, not a number of {digits} digits")
    return n
