"""Reduction by number of arguments: ``p(a, b, c)`` implies ``p(a, b)`` (Modes 1 and 2).

The manual (SNePSLOG, semantics): "Function symbols do not have fixed arity in SNePSLOG. In
fact ``p(a,b,c)`` implies ``p(a,b)`` by reduction inference." In Modes 1 and 2 the arguments
of ``p(x1, ..., xn)`` are at arcs of their own, one per place (``a1``... or ``rel-arg#p1``...),
and a node with fewer arcs follows from one with more. ``sneps`` derives the shorter atoms
of a believed one, each resting on it, as soon as the function symbol is used with a
shorter number of arguments (told, asked, or in a rule), so that questions and rules of
either arity find them. Only what drops the last places is a term of SNePSLOG; at least one
argument is kept (``p()`` is not derived). A negation implies nothing of the kind. In Mode 3
a frame has its arity, and nothing is reduced.

The atoms so derived are the session's: they take no ``wffN`` name and are not listed until
a question answers with one (SNePS 2.8 derives them when asked).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..kb import Justification
from ..terms import App, Term, app

if TYPE_CHECKING:
    from .core import Session

__all__ = ["Reductions"]


class Reductions:
    """The arities each function symbol is used with; the shorter atoms of believed ones."""

    def __init__(self, session: Session) -> None:
        self._s = session
        self._arities: dict[str, int | set[int]] = {}  # one arity, or the several
        self.many: dict[str, set[int]] = {}  # the function symbols used with several

    def clear(self) -> None:
        """Forget everything (the knowledge base was cleared)."""
        self._arities.clear()
        self.many.clear()

    def renew(self) -> None:
        """Derive again the shorter atoms (derived beliefs were cleared)."""
        if self._s.snepslog_mode != 3:
            for f in list(self.many):
                self._reduce_all(f)

    def used(self, t: Term) -> None:
        """``t`` (a functional term) was written, asked or believed: note its arity."""
        if type(t) is not App:
            return
        f, n = t.functor, len(t.args)
        known = self._arities.get(f)
        if known is None:
            self._arities[f] = n
            return
        if known == n or (type(known) is set and n in known):
            return
        if type(known) is int:
            known = self._arities[f] = {known}
        assert isinstance(known, set)
        known.add(n)
        self.many[f] = known
        if self._s.snepslog_mode != 3:
            self._reduce_all(f)

    def believed(self, p: Term) -> None:
        """``p`` became believed: its shorter atoms of the arities in use are derived."""
        if type(p) is App and p.functor in self.many and self._s.snepslog_mode != 3:
            self._reduce(p)

    def _reduce_all(self, functor: str) -> None:
        kb = self._s.kb
        for p in [q for q in kb.beliefs() if type(q) is App and q.functor == functor]:
            self._reduce(p)

    def _reduce(self, p: App) -> None:
        kb, hidden = self._s.kb, self._s.hidden
        n = len(p.args)
        for m in sorted(self.many.get(p.functor, ()), reverse=True):
            if 1 <= m < n:
                shorter = app(p.functor, *p.args[:m])
                if not kb.believes(shorter):
                    hidden.add(shorter)
                    kb.add_derived(shorter, Justification(None, (p,)))
