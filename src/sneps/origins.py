"""Supports and origin sets: the hypotheses each belief rests on, as bit masks.

As SNePS 2.8 does, every belief keeps its *supports*: an origin tag (``hyp`` told, ``der``
derived, ``ext`` extended by belief revision) and an *origin set*, the hypotheses it rests
on. A derivation's origin sets are the unions of its premises' (one per combination, the
minimal ones kept, at most :data:`MAX_ORIGIN_SETS`), computed when the justification is
added and passed on to what depends on it when a belief gains a support. Origin sets are bit
masks over the hypotheses (each gets a bit when first used in one, so that the masks are only
as wide as the hypotheses derivations used), so a union is one ``|`` and "holds in this
context" one ``&``. :class:`OriginSets` is the part of
:class:`~sneps.kb.KnowledgeBase` that keeps them.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from .terms import Term

if TYPE_CHECKING:
    from .kb import Justification

__all__ = ["MAX_ORIGIN_SETS", "OriginSets", "Support"]

Support = tuple[str, frozenset[Term]]

MAX_ORIGIN_SETS = 16  # origin sets kept per belief (the first minimal ones found)


class OriginSets:
    """The origin sets of the beliefs of a knowledge base.

    A part of :class:`~sneps.kb.KnowledgeBase`, which holds the beliefs themselves.
    """

    hypotheses: dict[Term, None]  # the current context's, in the order told
    derived: dict[Term, list[Justification]]
    _dependents: dict[Term, dict[Term, None]]
    _mask: int  # the current context's hypotheses, as a mask

    def _init_origins(self) -> None:
        # Each hypothesis (of any context) has a bit; a derived belief's origin sets are
        # masks of those bits, with their tags, in the order found.
        # A hypothesis gets its bit when first needed (in an origin set, a context's mask),
        # so that the masks are as narrow as the hypotheses actually used; ``_rank`` is the
        # order hypotheses were first told (or put in a context), for ties.
        self._bit: dict[Term, int] = {}
        self._own: dict[Term, int] = {}  # 1 << its bit, for each hypothesis with one
        self._by_bit: list[Term] = []
        self._rank: dict[Term, int] = {}
        self._origins: dict[Term, list[tuple[str, int]]] = {}
        # Origin sets not computed yet (see _defer): p -> (tag, rule, premise, whether the
        # premise counts as a hypothesis), in the order derived.
        self._lazy: dict[Term, tuple[str, Term, Term, bool]] = {}

    def _clear_origins(self) -> None:
        self._bit.clear()
        self._own.clear()
        self._by_bit.clear()
        self._rank.clear()
        self._origins.clear()
        self._lazy.clear()

    def origin_sets(self, p: Term) -> list[Support]:
        """The supports of ``p``.

        ``("hyp", {p})`` when it is a hypothesis of the current context, then each ``("der"
        | "ext", origin set)`` of its derivations, in the order found (SNePS 2.8's support
        set, printed ``{<hyp,{wff1}>}`` in expert mode).
        """
        if self._lazy:
            self._force()
        out: list[Support] = []
        if p in self.hypotheses:
            out.append(("hyp", frozenset((p,))))
        for tag, m in self._origins.get(p, ()):
            out.append((tag, self.hypotheses_of(m)))
        return out

    def hypotheses_of(self, mask: int) -> frozenset[Term]:
        """The hypotheses whose bits are in ``mask``."""
        out: list[Term] = []
        while mask:
            low = mask & -mask
            out.append(self._by_bit[low.bit_length() - 1])
            mask ^= low
        return frozenset(out)

    def supported_by(self, h: Term) -> list[Term]:
        """What the hypothesis ``h`` supports in the current context.

        ``h`` itself, then each derived belief with an origin set that holds here and has
        ``h`` in it, in the order derived. (Removing ``h`` removes them too, but those with
        another origin set; SNeBR's manual revision lists them with each possible culprit.)
        """
        if h not in self.hypotheses:
            return []
        if self._lazy:
            self._force()
        bit = self._own.get(h, 0)  # (none: nothing was derived from it)
        ctx = self._mask
        out = [h]
        for p, sets in self._origins.items():
            if p in self.derived and p is not h and any(m & bit and m & ctx == m for _, m in sets):
                out.append(p)
        return out

    def origin_masks(self, p: Term) -> list[int]:
        """The origin sets of ``p`` that hold in the current context, as masks.

        ``p``'s own bit first when it is a hypothesis here.
        """
        if self._lazy:
            self._force()
        out = [self._own_mask(p)] if p in self.hypotheses else []
        ctx = self._mask
        out.extend(m for _, m in self._origins.get(p, ()) if m & ctx == m)
        return out

    def order_told(self, p: Term) -> int:
        """The rank of ``p`` among the hypotheses, in the order first told (for sorting)."""
        rank = self._rank.get(p)
        if rank is None:
            rank = self._rank[p] = len(self._rank)
        return rank

    def mask_of(self, ps: Iterable[Term]) -> int:
        """The mask of hypotheses ``ps`` (each given a bit if it has none yet)."""
        m = 0
        for q in ps:
            m |= 1 << self._bit_of(q)
        return m

    def _bit_of(self, p: Term) -> int:
        bit = self._bit.get(p)
        if bit is None:
            bit = self._bit[p] = len(self._by_bit)
            own = self._own[p] = 1 << bit
            self._by_bit.append(p)
            if p in self.hypotheses:
                self._mask |= own  # (the current context's mask gains it)
        return bit

    def _own_mask(self, p: Term) -> int:
        """``1 << p``'s bit (given one if it has none yet)."""
        own = self._own.get(p)
        if own is None:
            self._bit_of(p)
            own = self._own[p]
        return own

    def _masks(self, t: Term) -> list[int]:
        """Every origin set of ``t`` as a mask, its own bit first if it is a hypothesis here."""
        if t in self._lazy:
            self._force()
        own = [self._own_mask(t)] if t in self.hypotheses else []
        found = self._origins.get(t)
        if found:
            own.extend(m for _, m in found)
        return own

    def _combine(self, terms: tuple[Term, ...], fixed: Term | None, fixed_masks: int) -> list[int]:
        """The origin sets of a derivation from ``terms``.

        One union per combination of their origin sets, the minimal ones, at most
        :data:`MAX_ORIGIN_SETS` (``fixed``, when given, contributes only ``fixed_masks``: a
        new support passed on).
        """
        lazy = self._lazy
        if lazy and any(t in lazy for t in terms):
            self._force()
        if fixed is None:  # the common case: every term has one origin set
            one = 0
            hyps, origins, own = self.hypotheses, self._origins, self._own
            for t in terms:
                found = origins.get(t)
                if t in hyps:
                    if found:
                        break
                    bit = own.get(t)
                    one |= bit if bit is not None else self._own_mask(t)
                elif found is not None and len(found) == 1:
                    one |= found[0][1]
                else:
                    break
            else:
                return [one]
        acc = [0]
        for t in terms:
            ms = [fixed_masks] if t is fixed else self._masks(t)
            if not ms:
                return []
            if len(ms) == 1 and len(acc) == 1:
                acc[0] |= ms[0]
                continue
            nxt: list[int] = []
            for a in acc:
                for m in ms:
                    _keep_minimal(nxt, a | m)
            acc = nxt[:MAX_ORIGIN_SETS]
        return acc

    def _defer(self, p: Term, tag: str, rule: Term, premise: Term) -> bool:
        """Defer the origin set of a first derivation of ``p`` from a rule and one premise.

        Both with one origin set: its one origin set is their union, computed when first needed
        (:meth:`_force`), not now. In a chain of N rules each step's set holds every rule before it:
        O(N^2) bits built at every step for nothing, unless belief revision or a listing asks.
        Returns whether it was deferred (else the caller computes it).
        """
        hyps, origins, lazy = self.hypotheses, self._origins, self._lazy
        if rule not in hyps or rule in origins or rule in lazy:
            return False
        if premise in hyps:
            if premise in origins or premise in lazy:
                return False
            lazy[p] = (tag, rule, premise, True)
            return True
        if premise in lazy:
            lazy[p] = (tag, rule, premise, False)
            return True
        found = origins.get(premise)
        if found is None or len(found) != 1:
            return False
        lazy[p] = (tag, rule, premise, False)
        return True

    def _force(self) -> None:
        """Compute every deferred origin set.

        In the order derived, so each premise's is known before what rests on it. Called before
        anything reads or changes origin sets or the context's mask.
        """
        lazy = self._lazy
        origins = self._origins
        own = self._own_mask
        for p, (tag, rule, premise, as_hyp) in lazy.items():
            m = own(rule) | (own(premise) if as_hyp else origins[premise][0][1])
            origins[p] = [(tag, m)]
        lazy.clear()

    def _add_origins(self, p: Term, tag: str, masks: list[int]) -> list[int]:
        """Add origin sets to ``p``'s supports.

        Returns those that were new (not a superset of one it had).
        """
        if self._lazy:
            self._force()
        if not masks:
            return []
        have = self._origins.get(p)
        if have is None:
            self._origins[p] = [(tag, m) for m in masks]
            return masks
        gained: list[int] = []
        for m in masks:
            if any(h & m == h for _, h in have):
                continue
            have[:] = [(t, h) for t, h in have if m & h != m]
            if len(have) < MAX_ORIGIN_SETS:
                have.append((tag, m))
                gained.append(m)
        return gained

    def _propagate(self, p: Term, gained: list[int]) -> None:
        """``p`` gained origin sets: pass them on to what was derived from it."""
        if self._lazy:
            self._force()
        work = [(p, gained)]
        while work:
            q, masks = work.pop()
            for d in list(self._dependents.get(q, ())):
                for j in self.derived.get(d, ()):
                    terms = j.terms()
                    if q not in terms:
                        continue
                    new: list[int] = []
                    for m in masks:
                        new.extend(self._combine(terms, q, m))
                    more = self._add_origins(d, j.tag, new)
                    if more:
                        work.append((d, more))


def _keep_minimal(masks: list[int], m: int) -> None:
    """Add ``m`` to ``masks`` unless it has a subset there; drop its supersets."""
    for h in masks:
        if h & m == h:
            return
    masks[:] = [h for h in masks if m & h != m]
    masks.append(m)
