"""The SNePSLOG commands a session carries out, each a handler in one registry by its kind."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

from ..acting.base import CONTROL
from ..errors import SnepsError, read_source
from ..matching import match
from ..snepslog import Command
from ..snepslog.common import MODE3_FRAMES, set_mode_frames
from ..snepslog.lisp import Form, blank_escapes
from ..terms import All, AndOr, Entail, NExists, Not, Term, Thresh, members, neg, parts
from ..walks import subterms, variables
from .acts import BUILTIN_ACTS
from .functors import answers_with_functors, functor_variables, with_functors
from .printing import describe
from .record import Record

if TYPE_CHECKING:
    from .core import Session

__all__ = ["COMMANDS", "COPYRIGHT", "Handler", "handles"]

Handler = Callable[["Session", Command], None]

COMMANDS: dict[str, Handler] = {}
"""The handler of each command kind (``Command.kind``, as the parser names it)."""


def handles(*kinds: str) -> Callable[[Handler], Handler]:
    """Register the decorated function as the handler of the command kinds."""

    def register(fn: Handler) -> Handler:
        for kind in kinds:
            COMMANDS[kind] = fn
        return fn

    return register


COPYRIGHT = """sneps: a Python implementation of SNePS 2.8's SNePSLOG, SNIP and SNeRE.
SNePS 2.8 is Copyright (C) 1984--2013 by Research Foundation of State University of
New York, distributed under the University at Buffalo Public License (UBPL)."""


# ---------------------------------------------------------------- telling and asking


@handles("assert", "assert-forward")
def _assert(s: Session, c: Command) -> None:
    assert c.term is not None
    if c.kind == "assert-forward":
        started = s.acts_started
        s.reasoner.tell(c.term, forward=True)
        s.executive.settle()  # a policy forward inference reached acts at once
        s.told(c, c.term, acted=s.acts_started != started)
        return
    s.reasoner.tell(c.term)
    s.told(c, c.term)
    s.executive.settle()  # a policy whose condition now holds acts at once


@handles("ask", "ask-noinfer")
def _ask(s: Session, c: Command) -> None:
    assert c.term is not None
    if functor_variables(c.term):  # ?p(a)? (Mode 1)
        answers = [a for a, _ in answers_with_functors(s, c.term, infer=(c.kind == "ask"))]
    else:
        answers = s.reasoner.ask(c.term, infer=(c.kind == "ask"))
    if s.settle():  # a contradiction met on the way: answer what holds after it
        answers = [a for a in answers if s.kb.believes(a)]
    s.answer(c, answers)
    s.executive.settle()  # what the question derived may trigger a policy


@handles("ask-pos", "askifnot", "askwh", "askwhnot")
def _ask_kind(s: Session, c: Command) -> None:
    assert c.term is not None
    term = c.term
    functors: dict[Term, dict[str, str]] = {}
    if functor_variables(term):  # ?p(a) (Mode 1): each answer with what ?p stands for
        functors = dict(answers_with_functors(s, term))
        answers = list(functors)
    else:
        answers = s.reasoner.ask(term)
    positive = [a for a in answers if not is_negation_of(a, term)]
    negative = [a for a in answers if is_negation_of(a, term)]
    if c.kind == "ask-pos":
        s.answer(c, positive)
    elif c.kind == "askifnot":
        s.answer(c, negative)
    else:
        chosen = positive if c.kind == "askwh" else negative
        qvars = [str(v) for v in variables(term)]
        named = functor_variables(term)
        subs: list[str] = []
        for a in sorted(chosen, key=s.newest_first):
            target = a.arg if c.kind == "askwhnot" and isinstance(a, Not) else a
            binding = functors.get(a, {})
            m = match(with_functors(term, binding) if binding else term, target, {})
            if m is not None:
                got = {str(v): str(x) for v, x in m.items()} | binding
                subs.append("{" + ", ".join(
                    f"{v}/{got.get(v, v)}" for v in [*sorted(named), *qvars]) + "}")
        s.emit(Record("answer", c.line, s.file, query=c.text, answers=subs, lines=subs))
    s.executive.settle()


@handles("activate", "activate!")
def _activate(s: Session, c: Command) -> None:
    """Forward inference from ``p`` and from the believed propositions that dominate it."""
    assert c.term is not None
    p, r = c.term, s.reasoner
    started = s.acts_started
    if c.kind == "activate!":
        r.tell(p, forward=True)
        activated = [p]
    else:
        activated = [p] if s.kb.believes(p) else []
        if activated:
            r.tell(p, forward=True)
        for q in s.beliefs():
            if q is not p and dominates(q, p):
                r.tell(q, forward=True)
                activated.append(q)
    # A rule believed already fires on what is believed of its antecedents, as a rule told
    # with ! does: forward inference from those beliefs.
    seeds = _antecedent_instances(s, [q for q in activated if s.kb.believes(q)])
    if seeds:
        r.forward(seeds)
    s.executive.settle()
    s.told(c, p, acted=s.acts_started != started)


@handles("perform")
def _perform(s: Session, c: Command) -> None:
    assert c.term is not None
    s.perform(c.term)


# ---------------------------------------------------------------- the network


@handles("clearkb")
def _clearkb(s: Session, c: Command) -> None:
    s.reasoner.clearkb()
    s.wff_table.clear()
    s.made.clear()
    s.schemas.clear()
    s.reductions.clear()
    s.hidden.clear()
    s.message("Knowledge Base Cleared")


@handles("clear-infer")
def _clear_infer(s: Session, c: Command) -> None:
    s.reasoner.clear_infer()
    s.schemas.renew()
    s.reductions.renew()


@handles("resetnet")
def _resetnet(s: Session, c: Command) -> None:
    s.reasoner.clearkb()
    s.wff_table.clear()
    s.made.clear()
    s.schemas.clear()
    s.reductions.clear()
    s.hidden.clear()
    s.message("Net reset")


@handles("set-mode")
def _set_mode(s: Session, c: Command) -> None:
    """Do ``set-mode-N``.

    SNeBR's defaults of the mode (mode 3: auto, fluent); SNePS 2.8 clears the network ("Net
    reset", all that ``set-mode-1`` prints in its transcripts; Mode 2 is taken to print the
    same) and its wff names, and undefines the frames: Mode 3 has its predefined ones,
    which it lists, unless ``set-mode-3 t`` asks for no feedback (then ``define-frame``
    says nothing either, until the mode changes).
    """
    name = c.name or "set-mode-1"
    three = name == "set-mode-3"
    s.snepslog_mode = int(name[-1])
    s.revision.mode = s.revision.tie_mode = "auto" if three else "manual"
    s.revision.order = "fluent" if three else "null-order"
    s.reasoner.clearkb()
    s.wff_table.clear()
    s.made.clear()
    s.schemas.clear()
    s.reductions.clear()
    s.hidden.clear()
    set_mode_frames(s.arities, name)
    s.glosses.clear()
    s.frameless_told.clear()
    s.frames_quiet = three and c.arg == "t"
    if s.frames_quiet or not three:  # the transcripts' set-mode-1 says "Net reset" alone
        s.message("Net reset")
        return
    s.message("Net reset\nIn SNePSLOG Mode 3.\nUse define-frame <pred> <list-of-arc-labels>.\n"
              + "\n".join(_represented(f, rels) for f, rels in MODE3_FRAMES.items()))


def _represented(name: str, rels: tuple[str, ...]) -> str:
    """How SNePS 2.8 says a frame represents its terms: ``say(x1) will be represented by ...``."""
    xs = [f"x{i}" for i in range(1, len(rels))]
    arcs = [] if rels[0].lower() == "nil" else [f"<{rels[0]}, {name}>"]
    arcs += [f"<{rel}, {x}>" for rel, x in zip(rels[1:], xs, strict=True)]
    return f"{name}({','.join(xs)}) will be represented by {{{', '.join(arcs)}}}"


@handles("define-frame")
def _define_frame(s: Session, c: Command) -> None:
    """Define the frame: its symbol's arity from now on, its gloss.

    In Mode 3, say how its terms are represented, as SNePS 2.8 does (``say(x1,x2) will be
    represented by {<action, say>, <object1, x1>, ...}``).
    """
    if c.name is None or not c.slots:
        return
    s.arities[c.name] = len(c.slots) - 1
    if c.arg is not None:
        s.glosses[c.name] = (c.slots, c.arg)
    if s.snepslog_mode == 3 and not s.frames_quiet:
        s.message(_represented(c.name, c.slots))


@handles("undefine-frame")
def _undefine_frame(s: Session, c: Command) -> None:
    s.glosses.pop(c.name or "", None)
    s.arities.pop(c.name or "", None)


# ---------------------------------------------------------------- listings and printing


@handles("list-asserted-wffs", "list-wffs")
def _list_wffs(s: Session, c: Command) -> None:
    if c.kind == "list-wffs":
        s.listing(c, s.beliefs(s.kb.beliefs_anywhere()))
    elif c.name is not None and c.name != s.kb.current_context:
        if c.name not in s.kb.contexts:
            s.warn(f"there is no context named {c.name}")
            return
        s.listing(c, s.beliefs(s.kb.beliefs_in(c.name)))
    else:
        s.listing(c, s.beliefs())


@handles("list-terms", "describe-terms", "beliefs-about")
def _terms_command(s: Session, c: Command) -> None:
    terms = list(s.wff_table.terms)
    if c.term is not None:
        patterns = list(c.term.items) if hasattr(c.term, "items") else [c.term]
        terms = [t for t in terms if any(p is t or match(p, t, {}) is not None for p in patterns)]
    if c.kind == "beliefs-about":
        # the terms the patterns describe: the closed ones matched, and a ground pattern
        # itself (an individual constant such as ``Bob``, which is no functional term)
        about = set(terms)
        if c.term is not None:
            about.update(p for p in patterns if p.is_ground)
        terms = [b for b in s.beliefs() if any(b is t or dominates(b, t) for t in about)]
        s.listing(c, terms)
    elif c.kind == "list-terms":
        s.listing(c, terms, newest_first=False)
    else:
        lines = [describe(s, t) for t in terms]
        s.emit(
            Record(
                "listing", c.line, s.file, query=c.text, wffs=[str(t) for t in terms], lines=lines
            )
        )


@handles("expert", "normal", "unlabeled")
def _print_mode(s: Session, c: Command) -> None:
    s.print_mode = c.kind


@handles("trace", "untrace")
def _trace(s: Session, c: Command) -> None:
    on = c.kind == "trace"
    for w in c.slots or ("inference", "acting"):
        if w.lower() == "inference":
            s.trace_inference = on
        elif w.lower() == "acting":
            s.trace_acting = on
            s.executive.trace = on
        else:
            s.warn(f"{c.kind} {w}: only inference and acting can be traced")


@handles("copyright")
def _copyright(s: Session, c: Command) -> None:
    s.message(COPYRIGHT)


# ---------------------------------------------------------------- files, Lisp, primitive acts

_LISP_WHAT = {"^^": "a Lisp read-eval-print loop (^^ ... ^^)", "^": "a Lisp form (^)",
              "%": "a SNePSUL command (%)"}


_WORD_SKIPPED = {
    "define-path": "define-path skipped: sneps has no path-based inference",
    "undefine-path": "undefine-path skipped: sneps has no path-based inference",
    "show": "show skipped: sneps draws no network (list-terms and describe-terms list it)",
    "lisp": "lisp skipped, with the Lisp up to (snepslog): sneps has no Lisp "
            "(primitive acts come from Python)",
}


@handles("lisp")
def _lisp(s: Session, c: Command) -> None:
    skipped = _WORD_SKIPPED.get(c.name or "^")
    if skipped is not None:
        s.warn(skipped)
    else:
        what = _LISP_WHAT.get(c.name or "^", "a Lisp escape")
        s.warn(f"{what} skipped: sneps has no Lisp (primitive acts come from Python)")
    _attach_pairs(s, c.slots)
    fluents = _fluents_set(c.text)
    if fluents is not None:
        s.revision.fluents = {s.spelled(n) for n in fluents}


def _fluents_set(text: str) -> list[str] | None:
    """The predicate names a Lisp escape gives ``*fluents*`` (``set-order fluent``), if it does.

    ``(setq *fluents* '(P Q))`` (or ``setf``, or ``nil``), read as data, never evaluated; the
    last such setting in the escape counts.
    """
    found: list[str] | None = None
    for esc in blank_escapes(text)[1].values():
        stack = list(reversed(esc.forms))
        while stack:
            f = stack.pop()
            if not isinstance(f, list) or not f:
                continue
            head = f[0]
            if isinstance(head, str) and head.lower() in ("setq", "setf"):
                for var, value in zip(f[1::2], f[2::2], strict=False):
                    if isinstance(var, str) and var.lower() == "*fluents*":
                        names = _quoted_symbols(value)
                        if names is not None:
                            found = names
                continue
            stack.extend(reversed(f))
    return found


def _quoted_symbols(value: Form) -> list[str] | None:
    """The symbols of ``'(a b)`` (``(quote (a b))``) or of ``nil``; None for anything else."""
    if isinstance(value, str):
        return [] if value.lower() == "nil" else None
    if len(value) != 2 or value[0] != "quote":
        return None
    quoted = value[1]
    if isinstance(quoted, str):
        return [] if quoted.lower() == "nil" else None
    names = [x for x in quoted if isinstance(x, str)]
    if len(names) != len(quoted):
        return None
    return [x[1:-1] if len(x) >= 2 and x[0] == x[-1] == "|" else x for x in names]


@handles("attach-primaction")
def _attach_primaction(s: Session, c: Command) -> None:
    _attach_pairs(s, c.slots)


def _attach_pairs(s: Session, slots: tuple[str, ...]) -> None:
    for written, fn_written in zip(slots[0::2], slots[1::2], strict=True):
        # Lisp symbols both (an escape's are read here, not by the parser): the act's name
        # is the session's symbol, the function's any registered one of that name's case
        name, fn_name = s.spelled(written), _function_named(s, fn_written)
        fn = s.acts.get(fn_name)
        if fn is not None:
            s.executive.attach(name, fn)
        elif fn_name in BUILTIN_ACTS and name == fn_name:
            pass  # the engine's own primitive act, attached already
        elif fn_name in CONTROL:
            # another name for a control act (the manual's ``snsequence4`` of four acts)
            s.executive.aliases[name] = fn_name
        elif fn_name in BUILTIN_ACTS:
            s.warn(
                f"attach-primaction {name} {fn_name}: "
                "another name for a mental act is not supported"
            )
        else:
            s.warn(f"attach-primaction {name} {fn_name}: no primitive act {fn_name} is registered "
                   "(give its module with --acts MODULE.py)")


def _function_named(s: Session, name: str) -> str:
    """The name of a primitive function as registered, ``name`` read as SNePS 2.8 does.

    Its own spelling if registered (or if the session's names are case-sensitive), else one
    registered, or of the engine's acts, that differs from it in case only.
    """
    if s.symbols is None or name in s.acts or name in BUILTIN_ACTS:
        return name
    key = name.upper()
    return next((n for n in sorted(s.acts) + sorted(BUILTIN_ACTS) if n.upper() == key), name)


@handles("load", "demo")
def _load(s: Session, c: Command) -> None:
    """``load FILE`` / ``demo FILE``.

    The file's commands, its path relative to the file that names it (or to the current
    directory at the prompt).
    """
    if c.arg is None:
        s.warn("demo without a file: sneps has no menu of demonstrations; give the file")
        return
    path = c.arg
    here = s.file if s.file and not s.file.startswith("<") else None
    base = os.path.dirname(os.path.abspath(here)) if here else os.getcwd()
    full = os.path.normpath(os.path.join(base, os.path.expanduser(path)))
    if full in s.loading or (here and os.path.abspath(here) == full):
        raise SnepsError(f"{c.kind} {path}: {full} is already being loaded (a cycle of loads)")
    try:
        commands = s.parse(read_source(full), full)
    except SnepsError as err:  # said on the line of the load, naming the file and where in it
        where = "" if err.line is None else f"line {err.line}" + (
            "" if err.column is None else f", column {err.column}") + ": "
        raise SnepsError(f"{c.kind} {path}: {where}{err.message}") from None
    outer_file, outer_line = s.file, s.line
    s.loading.append(os.path.abspath(here) if here else "")
    s.loading.append(full)
    quiet = 1 if c.kind == "load" else 0  # load prints nothing (manual); demo echoes
    s.quiet += quiet
    try:
        s.run(commands, full)
    finally:
        s.quiet -= quiet
        s.loading.pop()
        s.loading.pop()
        s.file, s.line = outer_file, outer_line


# ---------------------------------------------------------------- helpers


def is_negation_of(a: Term, query: Term | None) -> bool:
    """Whether the answer ``a`` is the negative answer to ``query`` (``~P`` to ``P?``)."""
    return isinstance(a, Not) and not isinstance(query, Not)


def _antecedent_instances(s: Session, rules: list[Term]) -> list[Term]:
    """The beliefs the rules among ``rules`` fire on, oldest first.

    Those that match an antecedent of an entailment, a restriction or scope of ``nexists``,
    or an argument of ``andor`` and ``thresh`` (or its negation), through the quantifiers.
    """
    patterns: list[Term] = []
    for q in rules:
        while isinstance(q, All):
            q = q.body
        if isinstance(q, Entail):
            patterns += _members_of(q.ants)
        elif isinstance(q, NExists):
            patterns += _members_of(q.ants) + _members_of(q.cqs)
        elif isinstance(q, (AndOr, Thresh)):
            args = _members_of(q.args)
            patterns += args + [neg(a) for a in args]
    if not patterns:
        return []
    return [b for b in s.beliefs() if any(match(a, b, {}) is not None for a in patterns)]


def _members_of(ts: Iterable[Term]) -> list[Term]:
    """The members of ``ts``, a set argument's members in its place."""
    return [m for t in ts for m in members(t)]


def dominates(q: Term, p: Term) -> bool:
    """Whether ``p`` is a part of ``q`` at some depth."""
    return any(u is p for u in subterms(parts(q)))
