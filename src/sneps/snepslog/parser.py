"""The SNePSLOG parser: text to :class:`Command` objects holding interned terms.

The language is the LALR(1) grammar ``snepslog.lark`` (shipped beside this module). A text
is read by a hand-written lexer and recursive descent (:mod:`sneps.snepslog.fast`), which
needs no grammar analysis and builds the very commands and terms lark's parser builds; a
text it gives up on (one with a problem, or a construct it leaves to the grammar) is read
again by lark's parser (:mod:`sneps.snepslog.lalr`, built on first use), whose words say
what is wrong. So a text without a problem never loads lark. Each call's state is its
own: parsing is safe from several threads.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from sneps.terms import App, Term, Variable, parts, var, variables

from .fast import Unparsed, parse_commands, parse_single
from .lisp import attach_pairs, blank_escapes

if TYPE_CHECKING:
    from .state import State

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



def parse(
    text: str, file: str | None = None, arities: dict[str, int] | None = None,
    symbols: dict[str, str] | None = None,
) -> list[Command]:
    """Parse a SNePSLOG text into its commands, in order.

    ``file`` names the text in error messages. ``arities`` maps function names to their
    number of arguments, as declared by ``define-frame``: an application with another
    number of arguments is an error. The ``define-frame`` commands of ``text`` add to it,
    ``undefine-frame`` takes from it, and ``set-mode-N`` forgets it (``set-mode-3`` puts in
    the frames SNePS 2.8 predefines in Mode 3, and a key that makes a function symbol with
    no frame an error: :func:`~sneps.snepslog.common.set_mode_frames`). The dictionary
    passed in is set to the frames after the text when, and only when, the whole text
    parses, so a caller keeps one dictionary across files and commands.

    ``symbols``, if given, makes names (symbols and query variables, not ``|escaped|``
    ones nor strings) case-insensitive as SNePS 2.8 reads them: each is read as the
    spelling first written for it (:func:`~sneps.snepslog.common.spelled`), which
    ``symbols`` holds by the name in capitals. Like ``arities`` it is updated when the
    whole text parses. ``None`` (the default) keeps every name as written.

    Raises :class:`~sneps.errors.SnepslogSyntaxError` for the first problem of the text;
    nothing of a text with a problem is returned.
    """
    seen = None if symbols is None else dict(symbols)
    try:
        commands, found = _parse_fast(text, arities, seen)
    except Exception:  # a problem, or what the fast parser leaves to the grammar (its depth)
        from .lalr import parse_lalr

        return parse_lalr(text, file, arities, symbols)
    if arities is not None:  # the frames after the text (a set-mode-N forgets those before)
        arities.clear()
        arities.update(found)
    if symbols is not None and seen is not None:
        symbols.update(seen)
    return commands


def _parse_fast(
    text: str, arities: dict[str, int] | None, symbols: dict[str, str] | None = None
) -> tuple[list[Command], dict[str, int]]:
    """The commands of ``text`` by the fast parser, and the arities after them.

    Raises :class:`~sneps.snepslog.fast.Unparsed` where the LALR parser must say more.
    """
    blanked, escapes = blank_escapes(text)
    parsed, found = parse_commands(blanked, arities, symbols)
    commands: list[Command] = []
    line, line_start, seen = 1, 0, 0
    name: str | None
    for p in parsed:
        term, start, end, kind, slots = p.term, p.start, p.end, p.kind, p.slots
        if kind in ("assert", "assert-forward") and term is not None and (
            isinstance(term, Variable)
            or ("?" in blanked[start:end] and free_query_variables(term))  # from ?x tokens
        ):
            raise Unparsed  # told: a variable, or a wff with a free query variable
        if kind == "lisp":
            esc = escapes.get(start)
            name = esc.marker if esc is not None else "^"
            if esc is not None:
                end = esc.end
                slots = tuple(x for pair in attach_pairs(esc.forms) for x in pair)
        else:
            name = p.name
        newlines = blanked.count("\n", seen, start)
        if newlines:
            line += newlines
            line_start = blanked.rfind("\n", 0, start) + 1
        seen = start
        commands.append(
            Command(
                kind=kind, term=term, line=line, column=start - line_start + 1,
                text=text[start:end], name=name, slots=slots, arg=p.arg, built=p.built,
            )
        )
    return commands, found


_BINDERS = frozenset({"withall", "withsome"})  # acts whose first argument binds ?x


def free_query_variables(t: Term) -> set[Variable]:
    """The query variables (``?x``) of ``t`` that nothing in it binds.

    A function symbol that is a query variable (``?p(a)``, Mode 1) is one too.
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
        if isinstance(u, App) and u.functor.startswith("?"):  # ?p(a): Mode 1
            f = var(u.functor)
            if f not in bound:
                free.add(f)
        elif isinstance(u, App) and u.functor in _BINDERS and len(u.args) >= 2:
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
    tok = min(
        (q for q in st.qvars if q.value in free and start <= (q.start_pos or 0) < end),
        key=lambda q: q.start_pos or 0, default=None,
    )
    name = tok.value if tok is not None else min(free)
    message = (f"{name} is a query variable: a told wff may not contain one "
               "(ask with ?, or quantify with all(x)(...))")
    if tok is None:  # pragma: no cover - every query variable comes from a token
        raise st.error(message, 1, 1)
    raise st.error_at(tok, message)


def parse_term(
    text: str, file: str | None = None, arities: dict[str, int] | None = None,
    symbols: dict[str, str] | None = None,
) -> Term:
    """Parse one wff or term, with no terminator: ``parse_term(str(t)) is t``.

    ``arities`` (read, not changed) are the ``define-frame`` arities to check against;
    ``symbols`` as for :func:`parse` (updated when the term parses).
    """
    seen = None if symbols is None else dict(symbols)
    try:
        term = parse_single(text, arities, seen)
    except Exception:  # see parse()
        from .lalr import parse_term_lalr

        return parse_term_lalr(text, file, arities, symbols)
    if symbols is not None and seen is not None:
        symbols.update(seen)
    return term
