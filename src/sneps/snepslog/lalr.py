"""The LALR(1) SNePSLOG parser (lark, ``snepslog.lark``): the reference, and the words of errors.

:func:`sneps.snepslog.parse` reads a text with the hand-written parser
(:mod:`sneps.snepslog.fast`); only a text that parser gives up on comes here, so that
every refusal is said as the grammar's parser says it. The terms are built while it parses
(:mod:`sneps.snepslog.builder`) and lark's complaints are said in words
(:mod:`sneps.snepslog.messages`). The :class:`lark.Lark` object is built once, on first
use, and shared; the state of one parse lives in a thread-local slot, so parsing is safe
from several threads.
"""

from __future__ import annotations

import re
from functools import cache
from importlib import resources
from typing import Any

from lark import Lark
from lark.exceptions import UnexpectedInput

from sneps.caching import lark_cache
from sneps.terms import Term, Variable

from .builder import LOCAL, Builder, State, Track
from .common import KEYWORD_TYPES
from .lisp import attach_pairs, blank_escapes
from .messages import translate
from .parser import Command, _refuse_free_query_variables

__all__ = ["parse_lalr", "parse_term_lalr"]


@cache
def _lark(fold: bool = False) -> Lark:
    """The parser; with ``fold``, its keywords read without regard to case (:func:`_folded`)."""
    grammar = resources.files("sneps.snepslog").joinpath("snepslog.lark").read_text("utf-8")
    if fold:
        grammar = _folded(grammar)
    return Lark(
        grammar,
        parser="lalr",
        lexer="contextual",
        start=["start", "single"],
        transformer=Builder(),
        postlex=Track(),
        maybe_placeholders=False,
        # The grammar's analysis (its LALR tables), saved by the grammar's digest: a later
        # process loads it in a fifth of the time (sneps.caching).
        cache=lark_cache("snepslog", grammar),
    )


_KEYWORD_RULE = re.compile(r"^([A-Z0-9]+)(\.[0-9]+)?: /(.*)/$", re.M)
_WORDS = re.compile(r"\b(load|demo|auto|manual|activate)\b|^[a-z][a-z0-9-]*")


def _folded(grammar: str) -> str:
    """``grammar`` with the words of its keyword terminals matched in any case.

    As SNePS 2.8's reader reads them (``PERFORM``, ``ALL``, ``br-mode AUTO``): each
    keyword's word becomes ``(?i:word)``; names stay as the grammar reads them.
    """
    def fold(m: re.Match[str]) -> str:
        name, pattern = m.group(1), m.group(3)
        if name not in KEYWORD_TYPES:
            return m.group(0)
        if name == "LOADFILE":  # (its pause control too)
            pattern = f"(?i:{pattern})"
        else:
            pattern = _WORDS.sub(lambda w: f"(?i:{w.group(0)})", pattern)
        return f"{name}{m.group(2) or ''}: /{pattern}/"

    return _KEYWORD_RULE.sub(fold, grammar).replace('VIMPL.2: "v=>"\n', 'VIMPL.2: "v=>"i\n')


def _run(st: State, start: str) -> Any:
    previous = getattr(LOCAL, "state", None)
    LOCAL.state = st
    try:
        return _lark(st.symbols is not None).parse(st.text, start=start)
    except UnexpectedInput as exc:
        names = [t.name for t in _lark(st.symbols is not None).terminals]
        raise translate(st, exc, names) from None
    except ValueError as exc:  # a term's constructor refused what was written (a defect):
        # said at the token lexed last, never a traceback
        tok = st.last1
        if tok is None:  # pragma: no cover - a term is built from tokens
            raise st.error(str(exc), 1, 1) from None
        raise st.error_at(tok, str(exc)) from None
    finally:
        LOCAL.state = previous


def parse_lalr(
    text: str, file: str | None = None, arities: dict[str, int] | None = None,
    symbols: dict[str, str] | None = None,
) -> list[Command]:
    """:func:`sneps.snepslog.parse` by lark's LALR(1) parser of ``snepslog.lark``.

    The same arguments, result and errors; this is the parser whose words for a problem
    are the reference (``parse`` hands it what the fast parser gives up on).
    """
    blanked, escapes = blank_escapes(text)
    seen = None if symbols is None else dict(symbols)
    st = State(blanked, file, arities, seen)
    st.escapes = escapes
    if escapes:
        st._lines = text.split("\n")  # errors quote the text as written
    _run(st, "start")
    commands: list[Command] = []
    count = len(st.pending)
    for i, p in enumerate(st.pending):
        first = st.first if i == 0 else st.pending[i - 1].lookahead
        last = p.lookahead if i == count - 1 else p.last
        assert first is not None and last is not None
        if p.kind in ("assert", "assert-forward") and isinstance(p.term, Variable):
            raise st.error_at(
                first, f"{p.term} is a variable, not a proposition: it cannot be asserted"
            )
        start_pos = first.start_pos or 0
        end_pos = last.end_pos if last.end_pos is not None else len(text)
        if p.kind in ("assert", "assert-forward") and p.term is not None:
            _refuse_free_query_variables(st, p.term, start_pos, end_pos)
        kind, slots = p.kind, p.slots
        if kind == "lisp":
            esc = escapes.get(start_pos)
            if esc is not None:
                end_pos = esc.end
                slots = tuple(x for pair in attach_pairs(esc.forms) for x in pair)
        commands.append(
            Command(
                kind=kind, term=p.term, line=first.line or 1, column=first.column or 1,
                text=text[start_pos:end_pos], name=p.name, slots=slots, arg=p.arg,
                built=p.built,
            )
        )
    if arities is not None:  # the frames after the text (a set-mode-N forgets those before)
        arities.clear()
        arities.update(st.arities)
    if symbols is not None and seen is not None:
        symbols.update(seen)
    return commands


def parse_term_lalr(
    text: str, file: str | None = None, arities: dict[str, int] | None = None,
    symbols: dict[str, str] | None = None,
) -> Term:
    """Parse one wff or term, with no terminator: ``parse_term(str(t)) is t``.

    ``arities`` (read, not changed) are the ``define-frame`` arities to check against;
    ``symbols`` as for :func:`sneps.snepslog.parse`.
    """
    seen = None if symbols is None else dict(symbols)
    st = State(text, file, arities, seen)
    term: Term = _run(st, "single")
    if symbols is not None and seen is not None:
        symbols.update(seen)
    return term
