"""Supports and origin sets: the hypotheses each belief rests on.

As SNePS 2.8 does, every belief keeps its *supports*: an origin tag (``hyp`` told, ``der``
derived, ``ext`` extended by belief revision) and an *origin set*, the hypotheses it rests
on. A derivation's origin sets are the unions of its premises' (one per combination, the
minimal ones kept, at most :data:`MAX_ORIGIN_SETS`), computed when the justification is
added and passed on to what depends on it when a belief gains a support.
:class:`OriginSets` is the part of :class:`~sneps.kb.KnowledgeBase` that keeps them.

An origin set (:data:`Origin`) is kept in the cheaper of two forms, chosen by its contents
and its members' bits, which never change (so that equal sets have the same form):

- a frozenset of the hypotheses themselves, when it has at most :data:`SMALL` of them, or
  when they are sparse among the hypotheses that have bits;
- a bit mask, when it is larger and its members' bits are dense (its width at most
  :data:`DENSE` bits per member): a chain of N rules has sets of 1, 2, ... N rules, N^2/2
  members in all, which masks hold in N^2/16 bytes where frozensets would take some 30
  bytes a member.

A hypothesis gets a bit only when it first enters a mask, so a set's cost (memory, and the
time of a union or of "holds in this context") is in proportion to its own size, never to
the number of hypotheses told before its members. (With a mask for every set, one bit per
hypothesis, the memory of N premises with a rule grew as N^2: 2 GB for 100,000.)
"""

from __future__ import annotations

import gc
from collections.abc import Iterable
from typing import TYPE_CHECKING

from .terms import Term

if TYPE_CHECKING:
    from .kb import Justification

__all__ = ["DENSE", "MAX_ORIGIN_SETS", "SMALL", "Origin", "OriginSets", "Support"]

Support = tuple[str, frozenset[Term]]
Origin = int | frozenset[Term]  # an origin set: a frozenset of hypotheses, or a bit mask

MAX_ORIGIN_SETS = 16  # origin sets kept per belief (the first minimal ones found)
SMALL = 8  # an origin set of at most this many hypotheses is a frozenset
DENSE = 64  # a larger one is a mask when it is at most this many bits wide per member


class OriginSets:
    """The origin sets of the beliefs of a knowledge base.

    A part of :class:`~sneps.kb.KnowledgeBase`, which holds the beliefs themselves.
    """

    hypotheses: dict[Term, None]  # the current context's, in the order told
    # a derived belief's justifications: its one, or from a second on a list of them (a
    # belief with one justification, most, keeps no list of its own); read by _whys
    derived: dict[Term, Justification | list[Justification]]
    # the derived beliefs a justification of which uses a belief: its one, or an ordered set
    _dependents: dict[Term, Term | dict[Term, None]]
    _mask: int  # the current context's hypotheses that have bits, as a mask
    _gained: list[int]  # bits of the current context's not folded into _mask yet

    def _init_origins(self) -> None:
        # The hypotheses that are in some mask have a bit (``_bit``; ``_by_bit`` the other
        # way), given in the order they first entered one; ``_rank`` is the order hypotheses
        # were first told (or put in a context), for ties. A derived belief's origin sets are
        # kept with their tags, in the order found.
        self._bit: dict[Term, int] = {}
        self._by_bit: list[Term] = []
        self._rank: dict[Term, int] = {}
        self._origins: dict[Term, list[tuple[str, Origin]]] = {}
        # Origin sets not computed yet (see _defer): p -> the justification (a rule and one
        # premise) it is computed from, in the order derived; ``_lazy_hyp``, those whose
        # premise counts as a hypothesis (no record of its own made for either).
        self._lazy: dict[Term, Justification] = {}
        self._lazy_hyp: dict[Term, None] = {}
        # Deferred origin sets already read (see _force_one): p -> (its entry in _lazy, set).
        self._early: dict[Term, tuple[Justification, Origin]] = {}

    def _clear_origins(self) -> None:
        self._bit.clear()
        self._by_bit.clear()
        self._rank.clear()
        self._origins.clear()
        self._lazy.clear()
        self._lazy_hyp.clear()
        self._early.clear()

    def _drop_origins(self, p: Term) -> None:
        """Forget the origin sets of ``p`` (computed or deferred): it is no longer derived."""
        self._origins.pop(p, None)
        if self._lazy.pop(p, None) is not None:
            self._lazy_hyp.pop(p, None)
            self._early.pop(p, None)

    # ------------------------------------------------------------------ reading

    def _whys(self, p: Term) -> list[Justification] | tuple[Justification, ...]:
        """The justifications of ``p`` (none for a belief that is not derived), in order."""
        js = self.derived.get(p)
        if js is None:
            return ()
        return js if type(js) is list else (js,)  # type: ignore[return-value]

    def _dependents_of(self, q: Term) -> Iterable[Term]:
        """The derived beliefs a justification of which uses ``q``, in the order derived."""
        ds = self._dependents.get(q)
        if ds is None:
            return ()
        return ds if type(ds) is dict else (ds,)  # type: ignore[return-value]

    def _depend(self, t: Term, ds: Term | dict[Term, None] | None, p: Term) -> None:
        """Record that ``p`` is derived from ``t``, whose dependents were ``ds``."""
        if ds is None:
            self._dependents[t] = p
        elif type(ds) is dict:
            ds[p] = None
        elif ds is not p:
            self._dependents[t] = {ds: None, p: None}  # type: ignore[dict-item]

    def _another(
        self, p: Term, js: Justification | list[Justification], why: Justification
    ) -> bool:
        """Add ``why`` to the justifications ``js`` of ``p``: False when it is one of them."""
        if type(js) is list:
            if why in js:
                return False
            js.append(why)
        elif js == why:
            return False
        else:
            self.derived[p] = [js, why]  # type: ignore[list-item]
        return True

    def origin_sets(self, p: Term) -> list[Support]:
        """The supports of ``p``.

        ``("hyp", {p})`` when it is a hypothesis of the current context, then each ``("der"
        | "ext", origin set)`` of its derivations, in the order found (SNePS 2.8's support
        set, printed ``{<hyp,{wff1}>}`` in expert mode).
        """
        out: list[Support] = []
        if p in self.hypotheses:
            out.append(("hyp", frozenset((p,))))
        for tag, m in self._read(p):
            out.append((tag, self.hypotheses_of(m)))
        return out

    def hypotheses_of(self, m: Origin) -> frozenset[Term]:
        """The hypotheses of the origin set ``m``."""
        if type(m) is not int:
            return m  # type: ignore[return-value]
        by_bit = self._by_bit
        return frozenset(by_bit[b] for b in _bits(m))

    def holding_origin_sets(self, p: Term) -> list[Origin]:
        """The origin sets of ``p`` that hold in the current context.

        ``{p}`` first when it is a hypothesis here.
        """
        out: list[Origin] = [frozenset((p,))] if p in self.hypotheses else []
        found = self._read(p)
        if found:
            holds = self._holds
            out.extend(m for _, m in found if holds(m))
        return out

    def _read(self, p: Term) -> list[tuple[str, Origin]]:
        """The origin sets of ``p`` with their tags (a deferred one computed, kept deferred)."""
        entry = self._lazy.get(p)
        if entry is not None:
            return [(entry.tag, self._force_one(p))]
        return self._origins.get(p, [])

    def _holding(self, p: Term, seen: dict[Term, bool]) -> bool:
        """Does one of the origin sets of ``p`` (a derived one) hold in the current context?

        A deferred one is its rule with its premise's set: it holds when each rule down its
        chain is a hypothesis here and so is the chain's base, which is asked without building
        any set. ``seen`` keeps the answers for the deferred beliefs walked (a walk's answer is
        the same for every belief on it), so that asking of every belief of a chain of N rules
        walks it once, not N^2/2 steps.
        """
        lazy = self._lazy
        if p not in lazy:
            holds = self._holds
            return any(holds(m) for _, m in self._origins.get(p, ()))
        hyps, early, lazy_hyp = self.hypotheses, self._early, self._lazy_hyp
        walked: list[Term] = []
        q = p
        while True:
            answer = seen.get(q)
            if answer is not None:
                break
            entry = lazy.get(q)
            if entry is None:  # (the base: a premise whose one origin set is computed)
                answer = self._holds(self._origins[q][0][1])
                break
            known = early.get(q)
            if known is not None and known[0] is entry:
                answer = self._holds(known[1])
                break
            walked.append(q)
            premise = entry.premises[0]
            if entry.rule not in hyps:
                answer = False
                break
            if q in lazy_hyp:
                answer = premise in hyps
                break
            q = premise
        for w in walked:
            seen[w] = answer
        return answer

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
        has, holds = self._has, self._holds
        out = [h]
        for p, sets in self._origins.items():
            if p in self.derived and p is not h and any(has(m, h) and holds(m) for _, m in sets):
                out.append(p)
        return out

    def _has(self, m: Origin, h: Term) -> bool:
        """Is the hypothesis ``h`` in the origin set ``m``?"""
        if type(m) is int:
            bit = self._bit.get(h)
            return bit is not None and bool(m >> bit & 1)
        return h in m  # type: ignore[operator]

    def order_told(self, p: Term) -> int:
        """The rank of ``p`` among the hypotheses, in the order first told (for sorting)."""
        rank = self._rank.get(p)
        if rank is None:
            rank = self._rank[p] = len(self._rank)
        return rank

    def union(self, a: Origin, b: Origin) -> Origin:
        """The union of two origin sets."""
        if type(a) is int:
            if type(b) is int:
                return self._check(a | b)
            return self._widen(a, b)  # type: ignore[arg-type]
        if type(b) is int:
            return self._widen(b, a)  # type: ignore[arg-type]
        s: frozenset[Term] = a | b  # type: ignore[operator,assignment]
        return s if len(s) <= SMALL else self._pack(s)

    def within(self, a: Origin, b: Origin) -> bool:
        """Is the origin set ``a`` a subset of ``b``?"""
        if type(a) is int:
            if type(b) is int:
                return a & b == a
            return self.hypotheses_of(a) <= b  # type: ignore[operator]
        if type(b) is int:
            bits = self._bit
            for t in a:  # type: ignore[union-attr]
                x = bits.get(t)
                if x is None or not b >> x & 1:
                    return False
            return True
        return a <= b  # type: ignore[operator]

    def origin_set_bytes(self) -> int:
        """The memory the origin sets take: their objects' sizes, in bytes (for benchmarks)."""
        from sys import getsizeof

        if self._lazy:
            self._force()
        return sum(getsizeof(m) for sets in self._origins.values() for _, m in sets)

    # ------------------------------------------------------------------ the context

    def _holds(self, m: Origin) -> bool:
        """Does the origin set ``m`` hold in the current context (a subset of it)?"""
        if type(m) is int:
            return m & self._ctx_mask() == m
        return self.hypotheses.keys() >= m  # type: ignore[operator]

    def _ctx_mask(self) -> int:
        """The current context's hypotheses that have bits, as a mask."""
        if self._gained:
            self._mask |= _mask_from(self._gained)
            self._gained.clear()
        return self._mask

    def _context_gained(self, p: Term) -> None:
        """``p`` became a hypothesis of the current context."""
        bit = self._bit.get(p)
        if bit is not None:
            self._gained.append(bit)

    def _context_lost(self, p: Term) -> None:
        """``p`` is no longer a hypothesis of the current context."""
        bit = self._bit.get(p)
        if bit is not None and self._ctx_mask() >> bit & 1:
            self._mask ^= 1 << bit

    def _context_mask(self, hs: Iterable[Term]) -> int:
        """The mask of the hypotheses ``hs`` that have bits."""
        bits = self._bit
        return _mask_from([bits[h] for h in hs if h in bits])

    # ------------------------------------------------------------------ building

    def _own_set(self, p: Term) -> Origin:
        """The origin set of a hypothesis on its own: ``{p}``."""
        return frozenset((p,))

    def _bit_of(self, p: Term) -> int:
        bit = self._bit.get(p)
        if bit is None:
            bit = self._bit[p] = len(self._by_bit)
            self._by_bit.append(p)
            if p in self.hypotheses:
                self._gained.append(bit)  # (the current context's mask gains it)
        return bit

    def _pack(self, s: frozenset[Term]) -> Origin:
        """The set ``s`` of more than :data:`SMALL` hypotheses as kept: a mask if dense."""
        bits = self._bit
        new = [t for t in s if t not in bits]
        if new:
            new.sort(key=self.order_told)
            for t in new:
                self._bit_of(t)
        found = [bits[t] for t in s]
        if max(found) >= DENSE * len(found):
            return s
        return _mask_from(found)

    def _check(self, m: int) -> Origin:
        """The mask ``m`` as kept: itself if dense and large enough, else a frozenset."""
        n = m.bit_count()
        if n > SMALL and m.bit_length() <= DENSE * n:
            return m
        by_bit = self._by_bit
        return frozenset(by_bit[b] for b in _bits(m))

    def _widen(self, m: int, s: frozenset[Term]) -> Origin:
        """The union of the mask ``m`` and the frozenset ``s``."""
        if len(s) > SMALL:
            return self._pack(self.hypotheses_of(m) | s)
        bit_of = self._bit_of
        for t in s:
            m |= 1 << bit_of(t)
        return self._check(m)

    def _plus(self, m: Origin, t: Term) -> Origin:
        """The origin set ``m`` with the hypothesis ``t``."""
        if type(m) is int:
            return self._check(m | 1 << self._bit_of(t))
        if t in m:  # type: ignore[operator]
            return m
        s = m.union((t,))  # type: ignore[union-attr]
        return s if len(s) <= SMALL else self._pack(s)

    def _masks(self, t: Term) -> list[Origin]:
        """Every origin set of ``t``, ``{t}`` first if it is a hypothesis here."""
        if t in self._lazy:
            self._force()
        own: list[Origin] = [frozenset((t,))] if t in self.hypotheses else []
        found = self._origins.get(t)
        if found:
            own.extend(m for _, m in found)
        return own

    def _combine(
        self, terms: tuple[Term, ...], fixed: Term | None, fixed_masks: Origin
    ) -> list[Origin]:
        """The origin sets of a derivation from ``terms``.

        One union per combination of their origin sets, the minimal ones, at most
        :data:`MAX_ORIGIN_SETS` (``fixed``, when given, contributes only ``fixed_masks``: a
        new support passed on).
        """
        lazy = self._lazy
        if lazy and any(t in lazy for t in terms):
            self._force()
        if fixed is None:  # the common case: every term has one origin set
            singles: list[Term] = []
            sets: list[Origin] = []
            hyps, origins = self.hypotheses, self._origins
            for t in terms:
                found = origins.get(t)
                if t in hyps:
                    if found:
                        break
                    singles.append(t)
                elif found is not None and len(found) == 1:
                    sets.append(found[0][1])
                else:
                    break
            else:
                first = frozenset(singles)
                one: Origin = first if len(first) <= SMALL else self._pack(first)
                for m in sets:
                    one = self.union(one, m)
                return [one]
        acc: list[Origin] = [frozenset()]
        for t in terms:
            ms = [fixed_masks] if t is fixed else self._masks(t)
            if not ms:
                return []
            if len(ms) == 1 and len(acc) == 1:
                acc[0] = self.union(acc[0], ms[0])
                continue
            nxt: list[Origin] = []
            for a in acc:
                for m in ms:
                    self._keep_minimal(nxt, self.union(a, m))
            acc = nxt[:MAX_ORIGIN_SETS]
        return acc

    def _keep_minimal(self, sets: list[Origin], m: Origin) -> None:
        """Add ``m`` to ``sets`` unless it has a subset there; drop its supersets."""
        within = self.within
        for h in sets:
            if within(h, m):
                return
        sets[:] = [h for h in sets if not within(m, h)]
        sets.append(m)

    def _defer(self, p: Term, why: Justification, rule: Term, premise: Term) -> bool:
        """Defer the origin set of ``p``'s first derivation ``why`` from ``rule`` and ``premise``.

        Both with one origin set: its one origin set is their union, computed when first needed
        (:meth:`_force`), not now. In a chain of N rules each step's set holds every rule before it:
        O(N^2) members built at every step for nothing, unless belief revision or a listing asks.
        Returns whether it was deferred (else the caller computes it).
        """
        hyps, origins, lazy = self.hypotheses, self._origins, self._lazy
        if rule not in hyps or rule in origins or rule in lazy:
            return False
        if premise in hyps:
            if premise in origins or premise in lazy:
                return False
            lazy[p] = why
            self._lazy_hyp[p] = None
            return True
        if premise in lazy:
            lazy[p] = why
            return True
        found = origins.get(premise)
        if found is None or len(found) != 1:
            return False
        lazy[p] = why
        return True

    def _force(self) -> None:
        """Compute every deferred origin set.

        In the order derived, so each premise's is known before what rests on it. Called before
        anything reads or changes origin sets or the context's mask.
        """
        lazy, early, lazy_hyp = self._lazy, self._early, self._lazy_hyp
        if not lazy:
            return
        origins = self._origins
        plus = self._plus
        # Origin sets are acyclic: the cyclic collector waits until they are all made (as
        # for activation and the agenda), instead of rescanning the heap while they grow.
        collecting = gc.isenabled()
        gc.disable()
        try:
            for p, entry in lazy.items():
                rule, premises, tag = entry
                known = early.get(p)
                if known is not None and known[0] is entry:
                    m: Origin = known[1]  # (read before: see _force_one)
                elif p in lazy_hyp:
                    m = frozenset((rule, premises[0]))  # type: ignore[arg-type]
                else:
                    m = plus(origins[premises[0]][0][1], rule)  # type: ignore[arg-type]
                origins[p] = [(tag, m)]
        finally:
            if collecting:
                gc.enable()
        lazy.clear()
        lazy_hyp.clear()
        early.clear()

    def _force_one(self, p: Term) -> Origin:
        """The deferred origin set of ``p``, computed with those of the premises it rests on.

        For a reading: one belief's origin set costs the chain it rests on, not every deferred
        one. They stay deferred (kept in ``_early``), so that :meth:`_force` adds every one to
        ``_origins`` in the order derived, as if none had been read; what changes origin sets
        forces them all first, so the premises' sets are the same then as now.
        """
        lazy, early, lazy_hyp = self._lazy, self._early, self._lazy_hyp
        chain: list[Term] = []
        q = p
        while q in lazy and not (q in early and early[q][0] is lazy[q]):
            chain.append(q)
            if q in lazy_hyp:
                break
            q = lazy[q].premises[0]
        origins = self._origins
        for q in reversed(chain):
            entry = lazy[q]
            rule, premise = entry.rule, entry.premises[0]
            assert rule is not None
            if q in lazy_hyp:
                m: Origin = frozenset((rule, premise))
            else:
                known = early.get(premise)
                if known is not None and known[0] is lazy.get(premise):
                    base = known[1]
                else:
                    base = origins[premise][0][1]
                m = self._plus(base, rule)
            early[q] = (entry, m)
        return early[p][1]

    def _add_origins(self, p: Term, tag: str, masks: list[Origin]) -> list[Origin]:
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
        within = self.within
        gained: list[Origin] = []
        for m in masks:
            if any(within(h, m) for _, h in have):
                continue
            have[:] = [(t, h) for t, h in have if not within(m, h)]
            if len(have) < MAX_ORIGIN_SETS:
                have.append((tag, m))
                gained.append(m)
        return gained

    def _propagate(self, p: Term, gained: list[Origin]) -> None:
        """``p`` gained origin sets: pass them on to what was derived from it."""
        if self._lazy:
            self._force()
        work = [(p, gained)]
        while work:
            q, masks = work.pop()
            for d in list(self._dependents_of(q)):
                for j in self._whys(d):
                    terms = j.terms()
                    if q not in terms:
                        continue
                    new: list[Origin] = []
                    for m in masks:
                        new.extend(self._combine(terms, q, m))
                    more = self._add_origins(d, j.tag, new)
                    if more:
                        work.append((d, more))


def _bits(m: int) -> list[int]:
    """The bits of the mask ``m``, lowest first (in time linear in its width)."""
    s = bin(m)[:1:-1]  # (least significant first)
    out: list[int] = []
    i = s.find("1")
    while i >= 0:
        out.append(i)
        i = s.find("1", i + 1)
    return out


def _mask_from(bits: Iterable[int]) -> int:
    """The mask of these bits (in time linear in its width, not in bits times width)."""
    bits = list(bits)
    if not bits:
        return 0
    buf = bytearray((max(bits) >> 3) + 1)
    for b in bits:
        buf[b >> 3] |= 1 << (b & 7)
    return int.from_bytes(buf, "little")
