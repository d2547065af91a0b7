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
- a proposition told outright whose negation is told outright too.

Nothing read is evaluated; the check only looks at the terms.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence

from ..errors import SnepsError
from ..snepslog import Command
from ..terms import App, Constant, Term, TermSet, Variable, act_name, complement, is_literal, parts
from .base import CONTROL, MENTAL
from .policies import POLICIES

__all__ = ["check_knowledge"]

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
    knowledge is taken as it is, but a file added to it may close a cycle with it)."""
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
    for file, commands in files:
        blamed = checked(file)
        for c in commands:
            if c.term is None or c.kind not in ("assert", "assert-forward", "perform"):
                continue
            if blamed:
                for act in _acts_in(c.term, top=c.kind == "perform"):
                    if not performable(act_name(act)):
                        raise _error(f"{act} cannot be performed: it is not a primitive act and "
                                     "no ActPlan is known for it", file, c)
            if c.kind != "perform":
                _check_told(c.term, file, c, blamed, told, edges)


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
    return SnepsError(message, file=file, line=c.line, column=c.column,
                      source_line=" " * (c.column - 1) + first_line if first_line is not None else None)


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
    """The acts named in act positions of ``t``: the act of a policy, the plan of an
    ``ActPlan`` or ``GoalPlan``, and the acts inside control acts there (a term with a
    variable for its name, or a variable, is not an act name)."""
    if top:
        yield from _act_terms(t)
        return
    for s in _subterms(t):
        if isinstance(s, App) and len(s.args) == 2 and (s.functor in POLICIES or s.functor in ("ActPlan", "GoalPlan")):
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
