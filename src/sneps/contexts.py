"""Contexts: named sets of hypotheses, and the beliefs that hold in the current one.

As in SNePS 2.8 (manual: Contexts), hypotheses live in named contexts; ``hypotheses`` is
the current context's (:data:`DEFAULT_CONTEXT` until another is set). A derived belief holds
in a context when one of its origin sets is a subset of the context's hypotheses: switching
context, or removing hypotheses from the current one, filters the beliefs by their origin
sets and keeps those that no longer hold aside (dormant), to hold again without re-deriving
when the context comes back. :class:`Contexts` is that part of
:class:`~sneps.kb.KnowledgeBase`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING

from .origins import OriginSets
from .terms import Term

if TYPE_CHECKING:
    from .kb import Justification

__all__ = ["DEFAULT_CONTEXT", "Contexts"]

DEFAULT_CONTEXT = "default-defaultct"  # SNePS 2.8's name for the default context


class Contexts(OriginSets):
    """The contexts of a knowledge base and the filtering of beliefs by them."""

    _disbelieve_listeners: list[Callable[[Term], None]]

    if TYPE_CHECKING:
        def assert_hypothesis(self, p: Term) -> bool:
            """Make ``p`` a hypothesis of the current context (the knowledge base's)."""
        def _became_believed(self, p: Term) -> None: ...
        def _unindex(self, p: Term) -> None: ...
        def beliefs(self) -> Iterator[Term]:
            """Every proposition believed in the current context (the knowledge base's)."""

    def _init_contexts(self) -> None:
        # name -> ordered set of hypotheses; ``hypotheses`` is the current one's.
        self.contexts: dict[str, dict[Term, None]] = {DEFAULT_CONTEXT: self.hypotheses}
        self.current_context = DEFAULT_CONTEXT
        self._mask = 0
        self._gained = []
        self._dormant: dict[Term, Justification | list[Justification]] = {}  # not holding

    def _clear_contexts(self) -> None:
        self.contexts = {DEFAULT_CONTEXT: self.hypotheses}
        self.current_context = DEFAULT_CONTEXT
        self._mask = 0
        self._gained.clear()
        self._dormant.clear()

    def define_context(self, name: str, hypotheses: Iterable[Term] = ()) -> None:
        """Define (or redefine) the context ``name`` with these hypotheses (``set-context``).

        Redefining the current context filters the beliefs.
        """
        hs: dict[Term, None] = dict.fromkeys(hypotheses)
        for h in hs:
            self.order_told(h)
        if name == self.current_context:
            self._switch(name, hs)
        else:
            self.contexts[name] = hs

    def set_context(self, name: str) -> None:
        """Make ``name`` the current context (``set-default-context``).

        The beliefs are filtered by their origin sets; nothing is derived again.
        """
        if name not in self.contexts:
            raise KeyError(name)
        self._switch(name, self.contexts[name])

    def add_to_context(self, name: str, ps: Iterable[Term]) -> list[Term]:
        """Add hypotheses to the context ``name``; returns those that were not in it."""
        if name == self.current_context:
            new = [p for p in dict.fromkeys(ps) if p not in self.hypotheses]
            for p in new:
                self.assert_hypothesis(p)
            return new
        hs = self.contexts.setdefault(name, {})
        new = [p for p in ps if p not in hs]
        for p in new:
            hs[p] = None
            self.order_told(p)
        return new

    def remove_from_context(self, name: str, ps: Iterable[Term]) -> list[Term]:
        """Remove hypotheses from the context ``name``.

        In the current context, returns every belief that stops holding (the hypotheses,
        then what rested on them); what was derived is kept aside, to hold again if they
        come back.
        """
        if name != self.current_context:
            hs = self.contexts.get(name, {})
            for p in ps:
                hs.pop(p, None)
            return []
        seeds = [p for p in ps if p in self.hypotheses]
        for p in seeds:
            del self.hypotheses[p]
            self._context_lost(p)
        return self._filter(seeds)

    def holds_in(self, p: Term, hypotheses: Iterable[Term]) -> bool:
        """Would ``p`` hold in a context of these hypotheses?

        One of its origin sets a subset of them.
        """
        if self._lazy:
            self._force()
        hs = hypotheses if isinstance(hypotheses, dict) else dict.fromkeys(hypotheses)
        if p in hs:
            return True
        keys = hs.keys()
        mask = None
        for _, m in self._origins.get(p, ()):
            if type(m) is int:
                if mask is None:
                    mask = self._context_mask(hs)
                if m & mask == m:
                    return True
            elif keys >= m:  # type: ignore[operator]
                return True
        return False

    def beliefs_in(self, name: str) -> list[Term]:
        """The propositions asserted in the context ``name`` (``list-asserted-wffs NAME``).

        Its hypotheses in the order told, then each derived proposition (holding here or
        kept aside) one of whose origin sets is within them. ``KeyError`` for no such context.
        """
        if name == self.current_context:
            return list(self.beliefs())
        hs = self.contexts[name]
        out = dict.fromkeys(hs)
        for p in [*self.derived, *self._dormant]:
            if p not in out and self.holds_in(p, hs):
                out[p] = None
        return list(out)

    def beliefs_anywhere(self) -> list[Term]:
        """The propositions asserted in any context (``list-wffs``): the current one's first."""
        out = dict.fromkeys(self.beliefs())
        for name in self.contexts:
            if name != self.current_context:
                out.update(dict.fromkeys(self.beliefs_in(name)))
        return list(out)

    def _switch(self, name: str, hs: dict[Term, None]) -> None:
        old = self.hypotheses
        self.contexts[name] = hs
        self.current_context = name
        self.hypotheses = hs
        self._mask = self._context_mask(hs)
        self._gained.clear()
        self._filter([h for h in old if h not in hs])
        for h in hs:
            if h not in old and h not in self.derived:
                self._became_believed(h)
        self._revive()

    def _filter(self, seeds: list[Term]) -> list[Term]:
        """After the hypotheses ``seeds`` left the current context.

        Withdraw what no longer holds (downstream of them, no origin set within the
        context), keeping it dormant.
        """
        holding = self._holding
        walked: dict[Term, bool] = {}
        order: list[Term] = []
        seen: set[Term] = set()
        stack = list(seeds)
        while stack:
            q = stack.pop()
            if q in seen:
                continue
            seen.add(q)
            order.append(q)
            stack.extend(self._dependents_of(q))
        gone: list[Term] = []
        for d in order:
            if d in self.hypotheses:
                continue
            if d in self.derived:
                if holding(d, walked):
                    continue
                self._dormant[d] = self.derived.pop(d)
            elif d not in seeds:
                continue
            gone.append(d)
        for d in gone:
            self._unindex(d)
        for d in gone:
            for listener in self._disbelieve_listeners:
                listener(d)
        return gone

    def _revive(self) -> None:
        """Dormant beliefs with an origin set within the current context hold again."""
        holding = self._holding
        walked: dict[Term, bool] = {}
        back = [d for d in self._dormant if holding(d, walked)]
        for d in back:
            self.derived[d] = self._dormant.pop(d)
        for d in back:
            if d not in self.hypotheses:
                self._became_believed(d)
