"""The SNePSLOG parser: text to :class:`Command` objects holding interned terms.

The grammar (``snepslog.lark``, shipped beside this module) is LALR(1); the terms are built
while it parses (:mod:`sneps.snepslog.builder`) and lark's complaints are said in words
(:mod:`sneps.snepslog.messages`). The :class:`lark.Lark` object is built once, on first
use, and shared; the state of one parse lives in a thread-local slot, so parsing is safe
from several threads.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from typing import Any

from lark import Lark
from lark.exceptions import UnexpectedInput

from sneps.caching import lark_cache
from sneps.terms import App, Term, Variable, parts, variables

from .builder import LOCAL, Builder, State, Track
from .lisp import attach_pairs, blank_escapes
from .messages import translate

__all__ = ["Command", "parse", "parse_term", "COMMAND_KINDS"]

COMMAND_KINDS = frozenset(
    {
        "assert", "assert-forward", "ask", "ask-noinfer", "perform", "clearkb",
        "clear-infer", "set-mode", "define-frame", "list-asserted-wffs", "list-wffs",
        # issue 15 (sneps-commands): SNePS 2.8's other commands
        "lisp", "expert", "normal", "unlabeled", "copyright", "resetnet", "trace", "untrace",
        "describe-terms", "list-terms", "beliefs-about", "undefine-frame", "ask-pos",
        "askifnot", "askwh", "askwhnot", "activate", "activate!", "load", "demo",
        "attach-primaction",
    }
) | frozenset(  # ---- contexts and belief revision (SNeBR)
    {
        "br-mode", "br-tie-mode", "set-order", "set-context", "set-default-context",
        "add-to-context", "remove-from-context", "list-contexts", "describe-context", "reply",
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

    Issue 15: ``arg`` is the gloss of ``define-frame``, the file of ``load`` and ``demo``,
    ``t``/``nil`` of ``set-mode-3``; ``slots`` also holds the words of ``trace`` and
    ``untrace``, the limits ``i j`` of ``?(i j)`` (an ``ask`` command), and the act and
    function names, in pairs, of ``attach-primaction`` and of a Lisp escape (``lisp``,
    whose ``name`` is its marker ``^^``, ``^`` or ``%``). ``ask`` of the ``ask`` keyword is
    the kind ``ask-pos``.
    """

    kind: str
    term: Term | None
    line: int
    column: int
    text: str
    name: str | None = None
    slots: tuple[str, ...] = ()
    arg: str | None = None
    # its molecular terms in the order written (SNePS 2.8 numbers wffs so): not compared
    built: tuple[Term, ...] = field(default=(), compare=False, repr=False)



@cache
def _lark() -> Lark:
    grammar = resources.files("sneps.snepslog").joinpath("snepslog.lark").read_text("utf-8")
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


def _run(st: State, start: str) -> Any:
    previous = getattr(LOCAL, "state", None)
    LOCAL.state = st
    try:
        return _lark().parse(st.text, start=start)
    except UnexpectedInput as exc:
        raise translate(st, exc, [t.name for t in _lark().terminals]) from None
    finally:
        LOCAL.state = previous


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
    blanked, escapes = blank_escapes(text)
    st = State(blanked, file, arities)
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


def _refuse_free_query_variables(st: State, term: Term, start: int, end: int) -> None:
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
    st = State(text, file, arities)
    term: Term = _run(st, "single")
    return term
