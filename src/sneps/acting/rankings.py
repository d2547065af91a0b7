"""Told priorities: the priorities a belief concludes, and a cycle a new one would close.

Before anything is told, :func:`rankings` reads the priorities a belief can conclude (a
rule's antecedents are their conditions) and :func:`closing_cycle` finds a cycle of them
whose conditions can hold together: a priority that would make one is refused
(:mod:`sneps.acting.checks`, and the English refusals). The decision itself, over the
priorities deduced at NOW, is :mod:`sneps.acting.priority`'s.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ..matching import match
from ..terms import All, App, Constant, Entail, Term, Variable, complement, substitute
from .priority import ANYTHING

__all__ = ["Ranking", "closing_cycle", "rankings"]


@dataclass(frozen=True)
class Ranking:
    """A priority a belief concludes.

    ``higher`` over ``lower`` whenever every one of ``conditions`` holds (none: always).
    ``source`` is the belief that says so. The acts and conditions may hold variables of the
    rule (``all(a)(Urgent(a) => ...)``).
    """

    higher: Term
    lower: Term
    conditions: tuple[Term, ...] = ()
    source: Term | None = None


def rankings(belief: Term, holds: str = "Holds", higher: str = "p-higher",
             now: tuple[str, ...] = ("NOW", "*NOW")) -> list[Ranking]:
    """The priorities ``belief`` concludes.

    ``Holds(p-higher(a, b), NOW)`` itself, and the consequents of that form of a rule
    (``=>``, ``&=>``, ``v=>``, ``i=>``, nested, under ``all``), with its antecedents as the
    conditions (for an or-entailment, each antecedent alone). ``p-higher(a, anything)`` is
    left out: it never ranks an act over one said to be above it, so it closes no cycle.
    """
    out: list[Ranking] = []
    _rankings_in(belief, (), (belief, holds, higher, now, out))
    return out


def _rankings_in(t: Term, conds: tuple[Term, ...],
                 how: tuple[Term, str, str, tuple[str, ...], list[Ranking]]) -> None:
    """:func:`rankings` of the part ``t`` of a belief, under the conditions ``conds``.

    ``how``: the belief, the arguments of :func:`rankings` and the list of rankings found.
    (A function of the module, not a closure referring to itself: no cycle for the collector.)
    """
    if isinstance(t, All):
        _rankings_in(t.body, conds, how)
    elif isinstance(t, Entail):
        ants = sorted(t.ants, key=str)
        options = [(a,) for a in ants] if t.kind == "or" else [tuple(ants)]
        for cq in sorted(t.cqs, key=str):
            for extra in options:
                _rankings_in(cq, conds + extra, how)
    else:
        belief, holds, higher, now, out = how
        if (isinstance(t, App) and t.functor == holds and len(t.args) == 2
                and isinstance(t.args[1], Constant) and t.args[1].name in now):
            p = t.args[0]
            if (isinstance(p, App) and p.functor == higher and len(p.args) == 2
                    and p.args[1] is not ANYTHING):
                out.append(Ranking(p.args[0], p.args[1], conds, belief))


def closing_cycle(new: Iterable[Ranking], known: Iterable[Ranking]) -> list[Ranking] | None:
    """A cycle of priorities through one of ``new`` whose conditions can all hold at once.

    The others of ``new`` and ``known`` may make it; none is the negation of another.
    Returned as the rankings in order, the new one first (its higher act is the lower act of
    the last); None when there is none. The acts of a ranking with variables stand for every
    act they match, the conditions so bound.

    Such a cycle is a situation where each act of it is above the next: no decision could
    say which goes first.
    """
    new_l = list(new)
    pool = [*new_l, *known]
    for start in new_l:
        if _variables(start.higher) or _variables(start.lower):
            continue
        found = _path(start.lower, start.higher, pool, list(start.conditions))
        if found is not None:
            return [start, *found]
    return None


def _path(frm: Term, goal: Term, pool: list[Ranking], conds: list[Term]) -> list[Ranking] | None:
    """Rankings from ``frm`` to ``goal`` whose conditions, with ``conds``, can hold together.

    Depth first, each act at most once on a path.
    """
    seen: set[Term] = set()

    def go(x: Term, held: list[Term]) -> list[Ranking] | None:
        if x in seen:
            return None
        seen.add(x)
        found = steps(x, held)
        seen.discard(x)
        return found

    def steps(x: Term, held: list[Term]) -> list[Ranking] | None:
        for r in pool:
            s = match(r.higher, x, {})
            if s is None:
                continue
            lower = substitute(r.lower, s)
            ends: list[tuple[Term, dict[Variable, Term]]] = []
            if _variables(lower):
                s2 = match(lower, goal, dict(s))
                if s2 is not None:
                    ends.append((goal, s2))
            else:
                ends.append((lower, s))
            for y, sy in ends:
                now_held = held + [substitute(c, sy) for c in r.conditions]
                if not _consistent(now_held):
                    continue
                step = Ranking(substitute(r.higher, sy), y,
                               tuple(substitute(c, sy) for c in r.conditions), r.source)
                if y == goal:
                    return [step]
                rest = go(y, now_held)
                if rest is not None:
                    return [step, *rest]
        return None

    found = go(frm, conds)
    go = _no_path  # (go and steps referred to each other: freed now, not by the collector)
    return found


def _no_path(x: Term, held: list[Term]) -> list[Ranking] | None:
    """What a search of :func:`_path` is left as, once done with."""
    return None


def _consistent(conds: list[Term]) -> bool:
    have = set(conds)
    return not any(complement(c) in have for c in conds)


def _variables(t: Term) -> bool:
    return not t.is_ground
