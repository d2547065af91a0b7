"""The knowledge base: what the agent believes, why, and indexes to find it fast.

Beliefs are of two sorts, kept apart as SNePS keeps them:

- *hypotheses*: propositions the agent was told (``WFF.`` or ``believe``);
- *derived* beliefs: conclusions of inference, each with one or more
  :class:`Justification` (the rule and the beliefs it used).

A proposition is believed when it is a hypothesis or has a justification whose premises are
all believed. Each belief also keeps its *supports*, as SNePS 2.8 does: an origin tag
(``hyp`` told, ``der`` derived, ``ext`` extended by belief revision) and its *origin set*, the
hypotheses it rests on; a derivation's origin sets are the unions of its premises' (one per
combination, the minimal ones kept), computed when the justification is added and passed on
to what depends on it when a belief gains a support. Origin sets are bit masks over the
hypotheses (each hypothesis gets a bit, in the order told), so a union is one ``|``.

Hypotheses live in named *contexts* (:meth:`KnowledgeBase.set_context`); ``hypotheses`` is
the current context's. A derived belief holds in a context when one of its origin sets is a
subset of the context's hypotheses: switching context, or removing hypotheses from the
current one (:meth:`KnowledgeBase.remove_from_context`), filters the beliefs by their origin
sets and keeps those that no longer hold aside (dormant), to hold again without re-deriving
when the context comes back. Withdrawing a hypothesis (:meth:`KnowledgeBase.unassert`) withdraws every belief
that has no other well-founded support, and nothing else: the knowledge base keeps, for each
belief, the derived beliefs whose justifications use it, and re-examines only those
(a justification-based truth maintenance system).

Literals (atoms and negated atoms) are indexed by predicate and by each ground argument, so
a ground question is one dictionary look-up and a pattern with a constant in it looks only at
the propositions with that constant in that place.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import TypeVar

from .terms import App, Constant, Not, Term, TermSet, Variable, app

__all__ = [
    "DEFAULT_CONTEXT", "ChangeKey", "Justification", "Support", "KnowledgeBase", "Key", "change_keys", "dependency_key",
    "distribution", "literal_key",
]

Key = tuple[bool, str, int]
ChangeKey = tuple[str, ...]
Support = tuple[str, frozenset[Term]]

DEFAULT_CONTEXT = "default-defaultct"  # SNePS 2.8's name for the default context
MAX_ORIGIN_SETS = 16  # origin sets kept per belief (the first minimal ones found)


V = TypeVar("V")
_MEMO_LIMIT = 1_000_000  # terms whose keys are remembered (terms are interned and immutable)
_LITERAL_KEYS: dict[Term, Key | None] = {}
_CHANGE_KEYS: dict[Term, tuple[ChangeKey, ...]] = {}


def _remember(table: dict[Term, V], compute: Callable[[Term], V], t: Term) -> V:
    """``compute(t)``, kept in ``table`` (while it is not too big)."""
    value = compute(t)
    if len(table) < _MEMO_LIMIT:
        table[t] = value
    return value


def literal_key(t: Term) -> Key | None:
    """``(negated, functor, arity)`` of a literal, or None for anything else."""
    try:
        return _LITERAL_KEYS[t]
    except KeyError:
        return _remember(_LITERAL_KEYS, _literal_key, t)


def _literal_key(t: Term) -> Key | None:
    negated = False
    if isinstance(t, Not):
        negated = True
        t = t.arg
    if isinstance(t, App):
        return (negated, t.functor, len(t.args))
    if isinstance(t, Constant):
        return (negated, t.name, 0)
    return None


def _head(t: Term) -> str | None:
    if isinstance(t, App):
        return t.functor
    if isinstance(t, Constant):
        return t.name
    return None


def change_keys(t: Term) -> tuple[ChangeKey, ...]:
    """The keys under which a change of the literal ``t`` is counted: its predicate
    ``(functor, arity)`` and, when it has arguments, the predicate with the head of its first
    argument (``("Holds", "2", "abandon")`` for ``Holds(abandon(a), NOW)``), so that a cached
    answer about ``Holds(abandon(?x), NOW)`` outlives a change of ``Holds(p-higher(a, b), NOW)``.
    A set in first place counts under each of its members' heads. Nothing for a non-literal."""
    try:
        return _CHANGE_KEYS[t]
    except KeyError:
        return _remember(_CHANGE_KEYS, _change_keys, t)


def _change_keys(t: Term) -> tuple[ChangeKey, ...]:
    if isinstance(t, Not):
        t = t.arg
    if isinstance(t, Constant):
        return ((t.name, "0"),)
    if not isinstance(t, App):
        return ()
    pred = (t.functor, str(len(t.args)))
    first = t.args[0] if t.args else None
    if isinstance(first, TermSet):
        heads = {h for m in first.items if (h := _head(m)) is not None}
        return (pred, *((*pred, h) for h in sorted(heads)))
    h = None if first is None else _head(first)
    return (pred,) if h is None else (pred, (*pred, h))


def dependency_key(pattern: Term) -> ChangeKey | None:
    """The change key an answer about the literal ``pattern`` depends on: the predicate with
    the head of its first argument when that is known (a constant, or a function term even
    with variables inside), else the predicate alone. None for a non-literal."""
    atom = pattern.arg if isinstance(pattern, Not) else pattern
    keys = change_keys(atom)
    if not keys:
        return None
    if isinstance(atom, App) and atom.args and isinstance(atom.args[0], TermSet):
        return keys[0]
    return keys[-1]


@dataclass(frozen=True)
class Justification:
    """Why a derived belief is believed: ``rule`` (the rule's proposition, or None for the
    distribution of a set argument) applied to ``premises``."""

    rule: Term | None
    premises: tuple[Term, ...]
    tag: str = "der"  # the origin tag of the supports it gives: "der", or "ext" (revision)

    def terms(self) -> tuple[Term, ...]:
        """Every belief this justification rests on, the rule included."""
        return self.premises if self.rule is None else (self.rule, *self.premises)


Listener = Callable[[Term], None]


class KnowledgeBase:
    """Asserted propositions, with their support and indexes.

    Listeners registered with :meth:`on_believe` and :meth:`on_disbelieve` hear of every
    proposition that becomes believed or stops being believed (the inference engine keeps
    its rules up to date that way; the acting executive hears of percepts)."""

    def __init__(self) -> None:
        self.hypotheses: dict[Term, None] = {}  # ordered set: the order they were told
        self.derived: dict[Term, list[Justification]] = {}
        # The indexes are ordered sets (dicts with None values): iterating them goes in the
        # order beliefs came, not in the order of the terms' hashes (their addresses), so that
        # inference, and the policies it fires, take the same course in every process.
        self._dependents: dict[Term, dict[Term, None]] = {}
        self._by_key: dict[Key, dict[Term, None]] = {}
        # how many believed literals of each key have a set argument (most keys: none)
        self.with_sets: dict[Key, int] = {}
        # Change counters, so that answers can be cached: ``version`` counts every change;
        # ``changed[k]``, for each of the keys :func:`change_keys` gives a literal, is the
        # version at which a literal with that key (either sign) was last believed or
        # withdrawn.
        self.version = 0
        self.changed: dict[ChangeKey, int] = {}
        self._by_arg: dict[tuple[Key, int, Term], dict[Term, None]] = {}
        self._believe_listeners: list[Listener] = []
        self._disbelieve_listeners: list[Listener] = []
        # Supports: each hypothesis (of any context) has a bit; a derived belief's origin
        # sets are masks of those bits, with their tags, in the order found.
        self._bit: dict[Term, int] = {}
        self._own: dict[Term, int] = {}  # 1 << its bit, for each hypothesis
        self._by_bit: list[Term] = []
        self._origins: dict[Term, list[tuple[str, int]]] = {}
        # Contexts: name -> ordered set of hypotheses; ``hypotheses`` is the current one's.
        self.contexts: dict[str, dict[Term, None]] = {DEFAULT_CONTEXT: self.hypotheses}
        self.current_context = DEFAULT_CONTEXT
        self._mask = 0  # the current context's hypotheses, as a mask
        self._dormant: dict[Term, list[Justification]] = {}  # derived, not holding here

    # ------------------------------------------------------------------ listeners

    def on_believe(self, listener: Listener) -> None:
        """Call ``listener(p)`` whenever ``p`` becomes believed."""
        self._believe_listeners.append(listener)

    def on_disbelieve(self, listener: Listener) -> None:
        """Call ``listener(p)`` whenever ``p`` stops being believed."""
        self._disbelieve_listeners.append(listener)

    # ------------------------------------------------------------------ questions

    def believes(self, p: Term) -> bool:
        """Is ``p`` believed (told, or derived)?"""
        return p in self.hypotheses or p in self.derived

    __contains__ = believes

    def is_hypothesis(self, p: Term) -> bool:
        """Was ``p`` told (rather than only derived)?"""
        return p in self.hypotheses

    def beliefs(self) -> Iterator[Term]:
        """Every believed proposition: the hypotheses in the order told, then derived ones."""
        yield from self.hypotheses
        for p in self.derived:
            if p not in self.hypotheses:
                yield p

    def __len__(self) -> int:
        return len(self.hypotheses) + sum(1 for p in self.derived if p not in self.hypotheses)

    def justifications(self, p: Term) -> list[Justification]:
        """The recorded justifications of a derived belief (empty for a pure hypothesis)."""
        return list(self.derived.get(p, ()))

    def support(self, p: Term) -> frozenset[Term]:
        """The hypotheses ``p`` rests on, through its first well-founded justification chain
        (``{p}`` for a hypothesis): its origin set, in SNePS's terms."""
        out: set[Term] = set()
        seen: set[Term] = set()
        stack = [p]
        while stack:
            q = stack.pop()
            if q in seen:
                continue
            seen.add(q)
            if q in self.hypotheses:
                out.add(q)
                continue
            for j in self.derived.get(q, ()):
                if all(self.believes(t) for t in j.terms()):
                    stack.extend(j.terms())
                    break
        return frozenset(out)

    def origin_sets(self, p: Term) -> list[Support]:
        """The supports of ``p``: ``("hyp", {p})`` when it is a hypothesis of the current
        context, then each ``("der" | "ext", origin set)`` of its derivations, in the order
        found (SNePS 2.8's support set, printed ``{<hyp,{wff1}>}`` in expert mode)."""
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

    def origin_masks(self, p: Term) -> list[int]:
        """The origin sets of ``p`` that hold in the current context, as masks (``p``'s own
        bit first when it is a hypothesis here)."""
        out = [self._own[p]] if p in self.hypotheses else []
        ctx = self._mask
        out.extend(m for _, m in self._origins.get(p, ()) if m & ctx == m)
        return out

    def order_told(self, p: Term) -> int:
        """The rank of ``p`` among the hypotheses, in the order first told (for sorting)."""
        return self._bit_of(p)

    def mask_of(self, ps: Iterable[Term]) -> int:
        """The mask of hypotheses ``ps`` (each given a bit if it has none yet)."""
        m = 0
        for q in ps:
            m |= 1 << self._bit_of(q)
        return m

    def candidates(self, pattern: Term) -> Iterable[Term]:
        """The believed literals that might match ``pattern`` (a literal, possibly with
        variables): those sharing its predicate and, where the pattern has ground
        arguments, the smallest set of those with the same argument in that place."""
        key = literal_key(pattern)
        if key is None:
            return (pattern,) if self.believes(pattern) else ()
        atom = pattern.arg if isinstance(pattern, Not) else pattern
        if isinstance(atom, Constant):
            return self._by_key.get(key, ())
        assert isinstance(atom, App)
        best: dict[Term, None] | None = self._by_key.get(key)
        if not best:
            return ()
        for i, a in enumerate(atom.args):
            if isinstance(a, Variable) or not a.is_ground:
                continue
            found = self._by_arg.get((key, i, a))
            if not found:
                return ()
            if len(found) < len(best):
                best = found
                if len(best) == 1:
                    break
        return best

    # ------------------------------------------------------------------ changes

    def assert_hypothesis(self, p: Term) -> bool:
        """Tell the knowledge base ``p`` (a hypothesis of the current context). Returns True
        when ``p`` was not believed before."""
        if p in self.hypotheses:
            return False
        was = self.believes(p)
        self.hypotheses[p] = None
        self._bit_of(p)
        bit = self._own[p]
        self._mask |= bit
        if not was:
            self._became_believed(p)
        if self._dependents.get(p):
            self._propagate(p, [bit])  # what rests on p now rests on p itself too
        if self._dormant:
            self._revive()
        return not was

    def add_derived(self, p: Term, why: Justification) -> bool:
        """Record that ``p`` follows by ``why``. Returns True when ``p`` is newly believed."""
        was = self.believes(p)
        js = self.derived.get(p)
        if js is None:
            self.derived[p] = [why]
        elif why in js:
            return False
        else:
            js.append(why)
        for t in why.terms():
            self._dependents.setdefault(t, {})[p] = None
        gained = self._add_origins(p, why.tag, self._combine(why.terms(), None, 0))
        if not was:
            self._became_believed(p)
        if gained and self._dependents.get(p):
            self._propagate(p, gained)
        return not was

    def unassert(self, p: Term) -> list[Term]:
        """Withdraw the hypothesis ``p``. Returns every proposition that stopped being
        believed because of it (``p`` first), in the order they were withdrawn."""
        if p not in self.hypotheses:
            return []
        del self.hypotheses[p]
        self._mask &= ~self._own[p]
        if self._well_founded({p}, p):
            return []
        return self._withdraw({p})

    def clear_inferences(self) -> list[Term]:
        """Forget every derived belief (hypotheses stay); returns the forgotten ones. The
        distribution of told set arguments (``P({a, b})`` gives ``P(a)``) is kept."""
        gone = [p for p in self.derived if p not in self.hypotheses]
        self.derived.clear()
        self._dependents.clear()
        self._origins.clear()
        self._dormant.clear()
        for p in gone:
            self._unindex(p)
        for p in gone:
            for listener in self._disbelieve_listeners:
                listener(p)
        for h in list(self.hypotheses):
            self._distribute_sets(h)
        return gone

    def clear(self) -> None:
        """Forget everything (``clearkb``)."""
        everything = list(self.beliefs())
        self.hypotheses.clear()
        self.contexts = {DEFAULT_CONTEXT: self.hypotheses}
        self.current_context = DEFAULT_CONTEXT
        self._mask = 0
        self._bit.clear()
        self._own.clear()
        self._by_bit.clear()
        self._origins.clear()
        self._dormant.clear()
        self.derived.clear()
        self._dependents.clear()
        self._by_key.clear()
        self.with_sets.clear()
        self._by_arg.clear()
        self.version += 1
        self.changed.clear()
        for p in everything:
            for listener in self._disbelieve_listeners:
                listener(p)

    # ------------------------------------------------------------------ contexts

    def define_context(self, name: str, hypotheses: Iterable[Term] = ()) -> None:
        """Define (or redefine) the context ``name`` with these hypotheses
        (``set-context``). Redefining the current context filters the beliefs."""
        hs: dict[Term, None] = dict.fromkeys(hypotheses)
        for h in hs:
            self._bit_of(h)
        if name == self.current_context:
            self._switch(name, hs)
        else:
            self.contexts[name] = hs

    def set_context(self, name: str) -> None:
        """Make ``name`` the current context (``set-default-context``): the beliefs are
        filtered by their origin sets; nothing is derived again."""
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
            self._bit_of(p)
        return new

    def remove_from_context(self, name: str, ps: Iterable[Term]) -> list[Term]:
        """Remove hypotheses from the context ``name``. In the current context, returns
        every belief that stops holding (the hypotheses, then what rested on them); what
        was derived is kept aside, to hold again if they come back."""
        if name != self.current_context:
            hs = self.contexts.get(name, {})
            for p in ps:
                hs.pop(p, None)
            return []
        seeds = [p for p in ps if p in self.hypotheses]
        for p in seeds:
            del self.hypotheses[p]
            self._mask &= ~self._own[p]
        return self._filter(seeds)

    def holds_in(self, p: Term, hypotheses: Iterable[Term]) -> bool:
        """Would ``p`` hold in a context of these hypotheses (one of its origin sets a
        subset of them)?"""
        ctx = self.mask_of(hypotheses)
        if p in self._bit and ctx >> self._bit[p] & 1:
            return True
        return any(m & ctx == m for _, m in self._origins.get(p, ()))

    def _switch(self, name: str, hs: dict[Term, None]) -> None:
        old = self.hypotheses
        self.contexts[name] = hs
        self.current_context = name
        self.hypotheses = hs
        self._mask = self.mask_of(hs)
        self._filter([h for h in old if h not in hs])
        for h in hs:
            if h not in old and h not in self.derived:
                self._became_believed(h)
        self._revive()

    def _filter(self, seeds: list[Term]) -> list[Term]:
        """After the hypotheses ``seeds`` left the current context: withdraw what no longer
        holds (downstream of them, no origin set within the context), keeping it dormant."""
        ctx = self._mask
        order: list[Term] = []
        seen: set[Term] = set()
        stack = list(seeds)
        while stack:
            q = stack.pop()
            if q in seen:
                continue
            seen.add(q)
            order.append(q)
            stack.extend(self._dependents.get(q, ()))
        gone: list[Term] = []
        for d in order:
            if d in self.hypotheses:
                continue
            if d in self.derived:
                if any(m & ctx == m for _, m in self._origins.get(d, ())):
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
        ctx = self._mask
        back = [d for d in self._dormant if any(m & ctx == m for _, m in self._origins.get(d, ()))]
        for d in back:
            self.derived[d] = self._dormant.pop(d)
        for d in back:
            if d not in self.hypotheses:
                self._became_believed(d)

    # ------------------------------------------------------------------ supports

    def _bit_of(self, p: Term) -> int:
        bit = self._bit.get(p)
        if bit is None:
            bit = self._bit[p] = len(self._by_bit)
            self._own[p] = 1 << bit
            self._by_bit.append(p)
        return bit

    def _masks(self, t: Term) -> list[int]:
        """Every origin set of ``t`` as a mask, its own bit first if it is a hypothesis here."""
        own = [self._own[t]] if t in self.hypotheses else []
        found = self._origins.get(t)
        if found:
            own.extend(m for _, m in found)
        return own

    def _combine(self, terms: Iterable[Term], fixed: Term | None, fixed_masks: int) -> list[int]:
        """The origin sets of a derivation from ``terms``: one union per combination of
        their origin sets, the minimal ones, at most :data:`MAX_ORIGIN_SETS` (``fixed``,
        when given, contributes only ``fixed_masks``: a new support passed on)."""
        if fixed is None:  # the common case: every term has one origin set
            one = 0
            hyps, origins, own = self.hypotheses, self._origins, self._own
            for t in terms:
                found = origins.get(t)
                if t in hyps:
                    if found:
                        break
                    one |= own[t]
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

    def _add_origins(self, p: Term, tag: str, masks: list[int]) -> list[int]:
        """Add origin sets to ``p``'s supports; returns those that were new (not a superset
        of one it had)."""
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

    # ------------------------------------------------------------------ internals

    def _became_believed(self, p: Term) -> None:
        self._index(p)
        for listener in self._believe_listeners:
            listener(p)
        self._distribute_sets(p)

    def _distribute_sets(self, p: Term) -> None:
        """``P({a, b}, c)`` holds of each member: believe ``P(a, c)`` and ``P(b, c)``."""
        for member in distribution(p):
            self.add_derived(member, Justification(None, (p,)))


    def _touch(self, p: Term) -> None:
        self.version += 1
        for k in change_keys(p):
            self.changed[k] = self.version

    def _index(self, p: Term) -> None:
        key = literal_key(p)
        self._touch(p)
        if key is None:
            return
        bucket = self._by_key.setdefault(key, {})
        if p in bucket:
            return
        bucket[p] = None
        atom = p.arg if isinstance(p, Not) else p
        if isinstance(atom, App):
            for i, a in enumerate(atom.args):
                self._by_arg.setdefault((key, i, a), {})[p] = None
            if any(type(a) is TermSet for a in atom.args):
                self.with_sets[key] = self.with_sets.get(key, 0) + 1

    def _unindex(self, p: Term) -> None:
        key = literal_key(p)
        self._touch(p)
        if key is None:
            return
        bucket = self._by_key.get(key)
        if bucket is None or p not in bucket:
            return
        bucket.pop(p)
        atom = p.arg if isinstance(p, Not) else p
        if isinstance(atom, App):
            if any(type(a) is TermSet for a in atom.args):
                self.with_sets[key] -= 1
            for i, a in enumerate(atom.args):
                b = self._by_arg.get((key, i, a))
                if b is not None:
                    b.pop(p, None)
                    if not b:
                        del self._by_arg[(key, i, a)]

    def _well_founded(self, out: set[Term], p: Term) -> bool:
        """Is ``p`` still believed once the beliefs in ``out`` are withdrawn?"""
        if p in self.hypotheses:
            return True
        return any(
            all(t not in out and self.believes(t) for t in j.terms())
            for j in self.derived.get(p, ())
        )

    def _withdraw(self, seeds: set[Term]) -> list[Term]:
        # Everything downstream of the seeds is suspect; then re-admit, until nothing
        # changes, the suspects that keep a justification resting only on beliefs that are
        # not suspect (well-founded support).
        order: list[Term] = list(seeds)
        suspect: set[Term] = set(seeds)
        stack = list(seeds)
        while stack:
            q = stack.pop()
            for d in self._dependents.get(q, ()):
                if d not in suspect and d in self.derived and d not in self.hypotheses:
                    suspect.add(d)
                    order.append(d)
                    stack.append(d)
        changed = True
        while changed:
            changed = False
            for d in order:
                if d in suspect and d not in seeds and self._well_founded(suspect, d):
                    suspect.discard(d)
                    changed = True
        gone = [d for d in order if d in suspect]
        for d in gone:
            self.derived.pop(d, None)
            self._origins.pop(d, None)
            self._unindex(d)
            self._dependents.pop(d, None)
        for d in gone:
            for listener in self._disbelieve_listeners:
                listener(d)
        return gone


def _keep_minimal(masks: list[int], m: int) -> None:
    """Add ``m`` to ``masks`` unless it has a subset there; drop its supersets."""
    for h in masks:
        if h & m == h:
            return
    masks[:] = [h for h in masks if m & h != m]
    masks.append(m)


def distribution(p: Term) -> list[Term]:
    """The atoms a set argument distributes to: ``P({a, b}, c)`` gives ``P(a, c)`` and
    ``P(b, c)``; an atom with no set argument gives nothing."""
    if type(p) is not App or not any(type(a) is TermSet for a in p.args):
        return []
    choices = [sorted(a.items, key=str) if isinstance(a, TermSet) else [a] for a in p.args]
    return [app(p.functor, *combo) for combo in itertools.product(*choices)]
