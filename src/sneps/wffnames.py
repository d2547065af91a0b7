"""SNePS 2.8's wff names: every closed molecular term gets the next number as it is built.

SNePS numbers its molecular nodes (``m1``, ``m2``... which SNePSLOG prints ``wff1``,
``wff2``...) in the order it builds them, the parts of a term before the term, left to
right (as they were written: the members of a set in the order of the text); a term
keeps its number; ``clearkb`` (and a mode change) starts again at 1. Terms
with free variables are pattern nodes, which SNePS does not number. A ``wffN`` written in a
SNePSLOG command names the term numbered N once there is one, and is a constant before
(Semantics of wffNameCommands).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable

from .terms import (
    All,
    AndOr,
    App,
    Constant,
    Entail,
    NExists,
    Not,
    Term,
    TermSet,
    Thresh,
    Variable,
)
from .walks import rebuild, subterms

__all__ = ["WffTable", "WFF_NAME"]

WFF_NAME = re.compile(r"wff([1-9][0-9]*)\Z", re.IGNORECASE)
_MOLECULAR = (App, Not, AndOr, Thresh, Entail, All, NExists)


class WffTable:
    """The numbers of the wffs built so far, and the wff of each number."""

    __slots__ = ("number", "terms")

    def __init__(self) -> None:
        self.number: dict[Term, int] = {}
        self.terms: list[Term] = []

    def clear(self) -> None:
        """Forget every number given."""
        self.number.clear()
        self.terms.clear()

    def name(self, t: Term) -> str:
        """``wffN`` of ``t``.

        Numbered now if it had no number: a proposition that is an atomic symbol, which
        SNePS 2.8 does not have, is numbered when it is printed.
        """
        n = self.number.get(t)
        if n is None:
            self.build(t)
            n = self.number.get(t)
        if n is None:
            self.terms.append(t)
            n = self.number[t] = len(self.terms)
        return f"wff{n}"

    def build(self, t: Term) -> None:
        """Number ``t`` and its closed molecular parts not numbered yet, parts first."""
        if t in self.number:
            return
        # Iterative (a term may be nested thousands deep): the free variables of each part
        # are known before its whole is numbered.
        free: dict[Term, frozenset[Term]] = {}
        stack: list[tuple[Term, bool]] = [(t, False)]
        while stack:
            u, done = stack.pop()
            if u in free:
                continue
            if u in self.number:
                free[u] = frozenset()
                continue
            if done:
                if isinstance(u, Variable):
                    fv: frozenset[Term] = frozenset({u})
                else:
                    fv = frozenset().union(*(free.get(p, frozenset()) for p in _parts_in_order(u)))
                    if isinstance(u, App) and u.functor.startswith("?"):
                        fv = fv | {u}  # ?p(a): its function symbol a query variable (Mode 1)
                    if isinstance(u, (All, NExists)):
                        fv = fv - frozenset(u.vars)
                free[u] = fv
                if isinstance(u, _MOLECULAR) and not fv:
                    self.terms.append(u)
                    self.number[u] = len(self.terms)
                continue
            stack.append((u, True))
            stack.extend((p, False) for p in reversed(_parts_in_order(u)))

    def build_in_order(self, t: Term, written: Iterable[Term] = (), resolve: bool = False) -> None:
        """Number ``t`` as SNePS 2.8 does when a command builds it.

        Its parts in the order they were written (``written``, the parser's, which keeps the
        order of a set's members), then whatever :meth:`build` finds left. ``resolve``: the
        parts name wffs (``wffN``) to be replaced first. Only the parts that are in ``t``
        count.
        """
        if t in self.number:
            return
        inside = set(subterms([t]))
        for u in written:
            if resolve:
                u = self.resolve(u)
            if u in inside:
                self.build(u)
        self.build(t)

    def resolve(self, t: Term) -> Term:
        """``t`` with each ``wffN`` constant that names a wff replaced by that wff."""
        if not self.terms or not self._names_some(t):
            return t
        return _replace(t, self._named)

    def _names_some(self, t: Term) -> bool:
        """Whether a ``wffN`` naming a wff occurs in ``t`` (an iterative walk)."""
        seen: set[Term] = set()
        stack = [t]
        while stack:
            u = stack.pop()
            if u in seen:
                continue
            seen.add(u)
            if isinstance(u, Constant):
                if self._named(u) is not None:
                    return True
                continue
            stack.extend(_parts_in_order(u))
        return False

    def _named(self, c: Constant) -> Term | None:
        if c.kind != "symbol":
            return None
        m = WFF_NAME.match(c.name)
        if m is None:
            return None
        n = int(m.group(1))
        return self.terms[n - 1] if n <= len(self.terms) else None


def _parts_in_order(u: Term) -> list[Term]:
    if isinstance(u, App):
        return list(u.args)
    if isinstance(u, TermSet):
        return sorted(u.items, key=str)
    if isinstance(u, Not):
        return [u.arg]
    if isinstance(u, (AndOr, Thresh)):
        return sorted(u.args, key=str)
    if isinstance(u, Entail):
        return [*sorted(u.ants, key=str), *sorted(u.cqs, key=str)]
    if isinstance(u, All):
        return [u.body]
    if isinstance(u, NExists):
        return [*sorted(u.ants, key=str), *sorted(u.cqs, key=str)]
    return []


def _replace(t: Term, f: Callable[[Constant], Term | None]) -> Term:
    """``t`` with each constant ``c`` for which ``f(c)`` is a term replaced by it."""
    if isinstance(t, Constant):
        got = f(t)
        return got if got is not None else t
    return rebuild(t, lambda u: _replace(u, f))
