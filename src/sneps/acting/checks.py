"""Mistakes in acting knowledge that can be seen before anything runs.

A knowledge file given to an agent (``uxo run --kb FILE``) is checked as a whole with the
knowledge it is added to, and refused with ``FILE:LINE:COL: error: MESSAGE`` for:

- an act that nothing can perform: not a primitive act of the body, not a control or mental
  act, and with no ``ActPlan`` anywhere (told, or concluded by a rule) for an act of its
  name (``wheneverdo(Near(UXO), Dance)`` with no plan for dancing);
- priorities told outright that form a cycle (``Holds(p-higher(a, b), NOW)`` and
  ``Holds(p-higher(b, a), NOW)``): no situation can make them consistent. Priorities
  concluded by rules may still meet in a cycle in some situation; the executive warns of
  that and treats the acts as equal (docs/acting.md);
- a proposition told outright whose negation is told outright too;
- the mistakes :func:`find_mistakes` finds in one command: an act told as a belief
  (``disbelieve(Lit(hall)).``, where ``perform`` was meant: it is stored, never done); a
  variable nothing binds, which makes a policy or a plan that can never be used as meant
  (``all(x)(wheneverdo(Lit, say(x)))``: ``x`` is not in the condition; ``all(r)(ActPlan(
  Clean, snif(if(Dark(r), ...))))``: no ``Clean`` binds ``r``), or a performed act whose
  condition never holds (``perform sniterate(if(Dark(?r), ...))``: only ``withsome`` and
  ``withall`` bind a variable).

``sneps run`` warns of the mistakes of :func:`find_mistakes` (with ``FILE:LINE:COL``)
before a file runs, and runs it all the same, as SNePS 2.8 would.

Nothing read is evaluated; the check only looks at the terms.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

from ..errors import SnepsError
from ..snepslog import Command
from ..terms import (
    All,
    App,
    Constant,
    Term,
    TermSet,
    Variable,
    act_name,
    complement,
    is_literal,
    parts,
    var,
)
from .base import CONTROL, MENTAL
from .policies import POLICIES
from .priority import Ranking, closing_cycle, rankings

__all__ = ["Mistake", "check_knowledge", "find_mistakes"]

_NOW = ("NOW", "*NOW")


def check_knowledge(
    files: Sequence[tuple[str, Sequence[Command]]],
    primitive: Callable[[str], bool],
    checked: Callable[[str], bool] = lambda name: True,
) -> None:
    """Raise a located :class:`SnepsError` for the first mistake in the commands of ``files``.

    ``files`` are ``(file name, commands)``, in the order they are told (the mistakes are
    in the module's text). ``primitive(name)`` says whether the body has a primitive act of
    that name; only the files for which ``checked(name)`` holds are blamed (the agent's own
    knowledge is taken as it is, but a file added to it may close a cycle with it).
    """
    planned: set[str] = set()
    for _, commands in files:
        for c in commands:
            if c.term is not None:
                for t in _subterms(c.term):
                    if isinstance(t, App) and t.functor == "ActPlan" and len(t.args) == 2:
                        planned.add(act_name(t.args[0]))

    def performable(name: str) -> bool:
        return name in planned or name in CONTROL or name in MENTAL or primitive(name)

    told: dict[Term, tuple[str, Command]] = {}
    edges: dict[Term, list[Term]] = {}
    ranked: list[Ranking] = []
    for file, commands in files:
        blamed = checked(file)
        for c in commands:
            if c.term is None or c.kind not in ("assert", "assert-forward", "perform"):
                continue
            if blamed:
                _check_command(file, c, primitive, performable)
            if c.kind != "perform":
                _check_told(c.term, file, c, blamed, told, edges)
                _check_ranked(c.term, file, c, blamed, ranked)


def _check_ranked(term: Term, file: str, c: Command, blamed: bool, ranked: list[Ranking]) -> None:
    """Refuse a priority that closes a cycle with those told before, in some situation.

    A priority told, or concluded by a rule, that closes a cycle with those told before
    in a situation its conditions can make (:func:`~.priority.closing_cycle`), as a told
    sentence is refused in English (issue 18): in that situation no act of the cycle could
    go first. ``ranked`` are the rankings told before; this one's are added to them.
    """
    new = rankings(term)
    if not new:
        return
    cycle = closing_cycle(new, ranked) if blamed else None
    if cycle is not None:
        chain = ", which is higher than ".join(str(r.lower) for r in cycle)
        conds = list(dict.fromkeys(str(x) for r in cycle for x in r.conditions))
        when = f" when {' and '.join(conds)}" if conds else ""
        raise _error(f"a priority cycle{when}: {cycle[0].higher} would be higher than {chain}:"
                     " none of them could go first", file, c)
    ranked.extend(new)


def _check_command(file: str, c: Command, primitive: Callable[[str], bool],
                   performable: Callable[[str], bool]) -> None:
    """Raise the first mistake of one command on its own.

    One of :func:`find_mistakes`, or an act that nothing can perform.
    """
    for mistake in find_mistakes(file, [c], primitive):
        raise mistake.error()
    assert c.term is not None
    for act in _acts_in(c.term, top=c.kind == "perform"):
        if not performable(act_name(act)):
            raise _error(f"{act} cannot be performed: it is not a primitive act and "
                         "no ActPlan is known for it", file, c)


def _check_told(
    term: Term, file: str, c: Command, blamed: bool,
    told: dict[Term, tuple[str, Command]], edges: dict[Term, list[Term]],
) -> None:
    """Check one belief told against those told before: a contradiction, a priority cycle."""
    if is_literal(term):
        other = complement(term)
        if other in told and blamed:
            where, earlier = told[other]
            raise _error(f"{term} contradicts {earlier.text} ({where}:{earlier.line})", file, c)
        told.setdefault(term, (file, c))
    pair = _priority(term)
    if pair is not None:
        a, b = pair
        if a == b and blamed:
            raise _error(f"{a} cannot have priority over itself", file, c)
        edges.setdefault(a, []).append(b)
        if blamed and _reaches(edges, b, a):
            raise _error(f"a priority cycle: {a} is higher than {b}, which is told to be "
                         f"higher than {a} (directly or through other acts)", file, c)


def _error(message: str, file: str, c: Command) -> SnepsError:
    first_line = c.text.splitlines()[0] if c.text else None
    return SnepsError(
        message,
        file=file,
        line=c.line,
        column=c.column,
        source_line=" " * (c.column - 1) + first_line if first_line is not None else None,
    )


def _priority(t: Term) -> tuple[Term, Term] | None:
    """``(a, b)`` for a told ``Holds(p-higher(a, b), NOW)`` with no variable."""
    if not (isinstance(t, App) and t.functor == "Holds" and len(t.args) == 2):
        return None
    p, now = t.args
    if not (isinstance(now, Constant) and now.name in _NOW):
        return None
    if not (isinstance(p, App) and p.functor == "p-higher" and len(p.args) == 2):
        return None
    if any(isinstance(s, Variable) for s in _subterms(p)):
        return None
    return p.args[0], p.args[1]


def _reaches(edges: dict[Term, list[Term]], start: Term, goal: Term) -> bool:
    seen: set[Term] = set()
    todo = [start]
    while todo:
        cur = todo.pop()
        if cur == goal:
            return True
        if cur in seen:
            continue
        seen.add(cur)
        todo.extend(edges.get(cur, ()))
    return False


def _subterms(t: Term) -> Iterator[Term]:
    """``t`` and every term inside it, at any depth."""
    todo = [t]
    while todo:
        cur = todo.pop()
        yield cur
        todo.extend(parts(cur))


def _acts_in(t: Term, top: bool = False) -> Iterator[Term]:
    """The acts named in act positions of ``t``.

    The act of a policy, the plan of an ``ActPlan`` or ``GoalPlan``, and the acts inside
    control acts there (a term with a variable for its name, or a variable, is not an act
    name).
    """
    if top:
        yield from _act_terms(t)
        return
    for s in _subterms(t):
        if (
            isinstance(s, App)
            and len(s.args) == 2
            and (s.functor in POLICIES or s.functor in ("ActPlan", "GoalPlan"))
        ):
            yield from _act_terms(s.args[1])


def _act_terms(a: Term) -> Iterator[Term]:
    if isinstance(a, TermSet):
        for m in a.items:
            yield from _act_terms(m)
        return
    if not isinstance(a, App | Constant):
        return
    name = act_name(a)
    if name in MENTAL:
        return
    if name in CONTROL and isinstance(a, App):
        if name in ("withall", "withsome"):
            parts: Sequence[Term] = a.args[2:]
        elif name in ("snif", "sniterate"):
            parts = [c.args[-1] for c in _clause_terms(a.args) if c.args]
        elif name in ("achieve", "say"):
            parts = ()
        else:
            parts = a.args
        for p in parts:
            yield from _act_terms(p)
        return
    if name in CONTROL:
        return
    yield a


def _clause_terms(args: Sequence[Term]) -> Iterator[App]:
    for arg in args:
        for c in (arg.items if isinstance(arg, TermSet) else (arg,)):
            if isinstance(c, App) and c.functor in ("if", "else"):
                yield c


# ---------------------------------------------------------------------- one command's mistakes


@dataclass(frozen=True)
class Mistake:
    """A mistake in a command, where it is: ``FILE:LINE:COL``, and what it is."""

    message: str
    file: str
    line: int
    column: int
    source_line: str | None = None

    def error(self) -> SnepsError:
        """The mistake as a located error (an agent refuses the file)."""
        return SnepsError(self.message, file=self.file, line=self.line, column=self.column,
                          source_line=self.source_line)

    def format(self, severity: str = "warning") -> str:
        """``FILE:LINE:COL: warning: MESSAGE``."""
        return f"{self.file}:{self.line}:{self.column}: {severity}: {self.message}"


def find_mistakes(
    file: str, commands: Sequence[Command], primitive: Callable[[str], bool] = lambda name: False,
) -> list[Mistake]:
    """The mistakes each command of ``commands`` makes on its own, in order.

    A told wff that is an act (a mental or control act, or one for which ``primitive(name)``
    holds), and variables that nothing binds (see the module's text).
    """
    out: list[Mistake] = []
    for c in commands:
        t = c.term
        if t is None:
            continue
        if c.kind in ("assert", "assert-forward"):
            name = act_name(t) if isinstance(t, App | Constant) else None
            if name is not None and (name in MENTAL or name in CONTROL or primitive(name)):
                out.append(_mistake(
                    f"{t} is an act, told here as a belief: it is stored, not done "
                    f"(perform {t} performs it)", file, c))
                continue
            out.extend(_mistake(m, file, c, v) for m, v in _unbound_in_told(t))
        elif c.kind == "perform":
            for v, where in _free_in_act(t, frozenset()):
                out.append(_mistake(
                    f"the variable {v} of {where} is bound to nothing (only withsome and "
                    f"withall bind the variables of an act performed): {where} never holds "
                    "and is never done", file, c, v))
    return out


def _unbound_in_told(t: Term) -> Iterator[tuple[str, Variable]]:
    """A told ``all(...)(P)`` with a variable in its act that is not in its condition.

    ``P`` is a policy, ``ActPlan`` or ``GoalPlan`` with a variable in its act (or plan) that
    is not in its condition (or act, or goal).
    """
    vs: set[Variable] = set()
    body = t
    while isinstance(body, All):
        vs.update(body.vars)
        body = body.body
    if not vs or not (isinstance(body, App) and len(body.args) == 2):
        return
    f = body.functor
    if f not in POLICIES and f not in ("ActPlan", "GoalPlan"):
        return
    head, act = body.args
    binding = set(_vars(head))
    for v, _ in _free_in_act(act, frozenset(binding)):
        if v not in vs:
            continue
        if f in POLICIES:
            yield (f"the variable {v.name} of {body} is not in its condition {head}: nothing "
                   f"binds it when the policy fires"), v
        elif f == "ActPlan":
            yield (f"the variable {v.name} of the plan {act} is not in the act {head}: no "
                   f"act binds it, and {head} has no plan"), v
        else:
            yield (f"the variable {v.name} of the plan {act} is not in the goal {head}: "
                   f"nothing binds it"), v
        return


def _vars(t: Term) -> Iterator[Variable]:
    for s in _subterms(t):
        if isinstance(s, Variable):
            yield s


def _free_in_act(t: Term, bound: frozenset[Variable]) -> Iterator[tuple[Variable, Term]]:
    """The variables of the act ``t`` that nothing binds, each once.

    Each comes with the smallest term around it that is an act's part. A ``withsome`` or
    ``withall`` binds its variables, a bare name ``x`` there standing for ``?x``;
    ``all(x)(...)`` binds ``x``.
    """
    seen: set[Variable] = set()
    todo: list[tuple[Term, frozenset[Variable], Term]] = [(t, bound, t)]
    while todo:
        cur, b, around = todo.pop()
        if isinstance(cur, Variable):
            if cur not in b and cur not in seen:
                seen.add(cur)
                yield cur, around
            continue
        if isinstance(cur, All):
            todo.append((cur.body, b | set(cur.vars), around))
            continue
        if isinstance(cur, App) and cur.functor in ("withsome", "withall") and len(cur.args) >= 3:
            named = {m if isinstance(m, Variable) else var("?" + str(m).lstrip("?"))
                     for m in _members(cur.args[0])}
            todo.extend((a, b | named, a) for a in reversed(cur.args[1:]))
            continue
        if isinstance(cur, App) and cur.functor in ("if", "else"):
            todo.extend((a, b, a) for a in reversed(cur.args))
            continue
        todo.extend((a, b, cur if isinstance(cur, App) else around) for a in reversed(parts(cur)))


def _members(t: Term) -> tuple[Term, ...]:
    return tuple(t.items) if isinstance(t, TermSet) else (t,)


def _mistake(message: str, file: str, c: Command, v: Variable | None = None) -> Mistake:
    """A mistake of ``c``, at the variable ``v``'s first place in its text after the quantifiers.

    At the command's start when there is none.
    """
    lines = c.text.splitlines() or [""]
    line, column = c.line, c.column
    if v is not None:
        head = re.match(r"\s*(?:perform\s+)?(?:all\([^)]*\)\s*\(\s*)*", c.text)
        name = re.escape(v.name.lstrip("?"))
        found = re.compile(rf"(?<![\w?-])\??{name}(?![\w-])").search(
            c.text, head.end() if head else 0
        )
        if found is not None:
            before = c.text[:found.start()]
            nl = before.count("\n")
            line = c.line + nl
            column = (c.column + len(before)) if nl == 0 else len(before) - before.rfind("\n")
    shown = lines[line - c.line] if line - c.line < len(lines) else lines[0]
    source = " " * (c.column - 1) + shown if line == c.line else shown
    return Mistake(message, file, line, column, source)
