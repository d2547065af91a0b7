"""The knowledge base: what the agent believes, why, and indexes to find it fast.

Beliefs are of two sorts, kept apart as SNePS keeps them:

- *hypotheses*: propositions the agent was told (``WFF.`` or ``believe``);
- *derived* beliefs: conclusions of inference, each with one or more
  :class:`Justification` (the rule and the beliefs it used).

A proposition is believed when it is a hypothesis or has a justification whose premises are
all believed. Withdrawing a hypothesis (:meth:`KnowledgeBase.unassert`) withdraws every
belief that has no other well-founded support, and nothing else: the knowledge base keeps,
for each belief, the derived beliefs whose justifications use it, and re-examines only those
(a justification-based truth maintenance system). Each belief's supports (origin sets) are
kept by :mod:`sneps.origins`, contexts by :mod:`sneps.contexts`, index keys by :mod:`sneps.keys`.

Literals (atoms and negated atoms) are indexed by predicate and by each ground argument, so
a ground question is one dictionary look-up and a pattern with a constant in it looks only at
the propositions with that constant in that place.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import NamedTuple

from .contexts import DEFAULT_CONTEXT, Contexts
from .keys import (
    _CHANGE_KEYS,
    ChangeKey,
    Key,
    change_keys,
    count_new_change,
    dependency_key,
    distribution,
    literal_key,
)
from .matching import match as _match
from .origins import MAX_ORIGIN_SETS, Support
from .terms import App, Constant, Not, Term, TermSet, Variable

__all__ = [
    "DEFAULT_CONTEXT", "MAX_ORIGIN_SETS", "ChangeKey", "Justification", "Key", "KnowledgeBase",
    "Support", "change_keys", "dependency_key", "distribution", "literal_key",
]


class Justification(NamedTuple):
    """Why a derived belief is believed.

    ``rule`` (the rule's proposition, or None for the distribution of a set argument)
    applied to ``premises``. Immutable, compared by its fields; a named tuple, which costs a
    fraction of a frozen dataclass to make.
    """

    rule: Term | None
    premises: tuple[Term, ...]
    tag: str = "der"  # the origin tag of the supports it gives: "der", or "ext" (revision)

    def terms(self) -> tuple[Term, ...]:
        """Every belief this justification rests on, the rule included."""
        return self.premises if self.rule is None else (self.rule, *self.premises)


# The named tuple's generated constructor keeps its annotations as text, read in a namespace
# where ``Term`` is unknown: give it the types themselves (for the API reference, and more).
setattr(  # noqa: B010 - mypy does not know a function's __annotations__ here
    Justification.__new__, "__annotations__",
    {"rule": Term | None, "premises": tuple[Term, ...], "tag": str},
)

Listener = Callable[[Term], None]


class KnowledgeBase(Contexts):
    """Asserted propositions, with their support and indexes.

    Listeners registered with :meth:`on_believe` and :meth:`on_disbelieve` hear of every
    proposition that becomes believed or stops being believed (the inference engine keeps
    its rules up to date that way; the acting executive hears of percepts).
    """

    def __init__(self) -> None:
        self.hypotheses: dict[Term, None] = {}  # ordered set: the order they were told
        self.derived: dict[Term, Justification | list[Justification]] = {}  # (see _whys)
        # The indexes are ordered sets (dicts with None values): iterating them goes in the
        # order beliefs came, not in the order of the terms' hashes (their addresses), so that
        # inference, and the policies it fires, take the same course in every process.
        self._dependents: dict[Term, Term | dict[Term, None]] = {}  # (see _dependents_of)
        self._by_key: dict[Key, dict[Term, None]] = {}
        # how many believed literals of each key have a set argument (most keys: none),
        # and the believed atoms with one, by key (what reduction inference reads)
        self.with_sets: dict[Key, int] = {}
        self._set_atoms: dict[Key, dict[Term, None]] = {}
        # Change counters, so that answers can be cached: ``version`` counts every change;
        # ``changed[k]``, for each key :func:`change_keys` gives a literal, the version at
        # which a literal with that key (either sign) was last believed or withdrawn.
        self.version = 0
        self.changed: dict[ChangeKey, int] = {}
        # The believed literals of each key by the argument in a place (``_places``: by key,
        # the places so indexed): every place of a key a literal of which was told, and of
        # other keys the places a question with a ground argument asked about, made when
        # first asked (:meth:`_place`), kept up to date from then on.
        self._by_arg: dict[tuple[Key, int, Term], dict[Term, None]] = {}
        self._places: dict[Key, list[int]] = {}
        self._believe_listeners: list[Listener] = []
        self._disbelieve_listeners: list[Listener] = []
        # What a derivation does, while the reasoner watches one (a list): each (p, why) given
        # to add_derived, in order; None for any other change (the trace is then spoiled).
        self.watched: list[tuple[Term, Justification] | None] | None = None
        self._contents: dict[ChangeKey, tuple[int, tuple[Term, ...]]] = {}
        self._init_origins()  # supports (sneps.origins)
        self._init_contexts()  # contexts (sneps.contexts)

    # ------------------------------------------------------------------ listeners

    def on_believe(self, listener: Listener) -> None:
        """Call ``listener(p)`` whenever ``p`` becomes believed."""
        self._believe_listeners.append(listener)

    def on_disbelieve(self, listener: Listener) -> None:
        """Call ``listener(p)`` whenever ``p`` stops being believed."""
        self._disbelieve_listeners.append(listener)

    # ------------------------------------------------------------------ questions

    def believes(self, p: Term) -> bool:
        """Is ``p`` believed (told, or derived)?

        A member of a believed set argument (``P(a)`` where ``P({a, b})`` is believed) is derived
        when first asked about (reduction inference, :meth:`reduce`), and is then believed.
        """
        if p in self.hypotheses or p in self.derived:
            return True
        return bool(self._set_atoms) and type(p) is App and self._reduce_ground(p)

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
        return list(self._whys(p))

    def support(self, p: Term) -> frozenset[Term]:
        """The hypotheses ``p`` rests on, through its first well-founded justification chain.

        ``{p}`` for a hypothesis: its origin set, in SNePS's terms.
        """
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
            for j in self._whys(q):
                if all(self.believes(t) for t in j.terms()):
                    stack.extend(j.terms())
                    break
        return frozenset(out)

    def reduce(self, pattern: Term, within: Term | None = None) -> None:
        """Reduction inference for the atom ``pattern`` (possibly with variables).

        Each member of a believed set argument that it matches (``P(a, c)`` and ``P(b, c)`` for
        ``P(?x, c)`` where ``P({a, b}, c)`` is believed) is derived, resting on the belief
        with the set. SNePS 2.8 keeps ``P({a, b}, c)`` as one wff and derives its members
        only when they are asked for; the inference engine calls this where it looks for
        the instances of a pattern (``within``: of that belief only).
        """
        if type(pattern) is not App or not self._set_atoms:
            return
        atoms = self._set_atoms.get((False, pattern.functor, len(pattern.args)))
        if not atoms:
            return
        for atom in [within] if within is not None else list(atoms):
            if atom not in atoms:
                continue
            for member in distribution(atom):
                if (member not in self.hypotheses and member not in self.derived
                        and _match(pattern, member, {}) is not None):
                    self.add_derived(member, Justification(None, (atom,)))

    def _reduce_ground(self, p: App) -> bool:
        """:meth:`reduce` for the ground atom ``p``: is it a member of a believed set argument?

        If it is, it is derived.
        """
        atoms = self._set_atoms.get((False, p.functor, len(p.args)))
        if not atoms:
            return False
        for atom in list(atoms):
            assert type(atom) is App
            if all(b is a or (type(a) is TermSet and b in a.items)
                   for a, b in zip(atom.args, p.args, strict=True)):
                self.add_derived(p, Justification(None, (atom,)))
                return p in self.derived
        return False

    def candidates(self, pattern: Term) -> Iterable[Term]:
        """The believed literals that might match ``pattern`` (a literal, possibly with variables).

        Those sharing its predicate and, where the pattern has ground arguments, the
        smallest set of those with the same argument in that place.
        """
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
        places = self._places.get(key)
        for i, a in enumerate(atom.args):
            if isinstance(a, Variable) or not a.is_ground:
                continue
            if places is None or i not in places:
                places = self._place(key, i)
            found = self._by_arg.get((key, i, a))
            if not found:
                return ()
            if len(found) < len(best):
                best = found
                if len(best) == 1:
                    break
        return best

    def _place(self, key: Key, i: int) -> list[int]:
        """Index the believed literals of ``key`` by their argument in place ``i``, from now on.

        Returns the places of ``key`` so indexed. Each goes in the order they came.
        """
        by_arg = self._by_arg
        for p in self._by_key.get(key, ()):
            atom = p.arg if type(p) is Not else p
            place = (key, i, atom.args[i])  # type: ignore[attr-defined]
            found = by_arg.get(place)
            if found is None:
                by_arg[place] = {p: None}
            else:
                found[p] = None
        places = self._places.setdefault(key, [])
        places.append(i)
        return places

    def _told_places(self, p: Term) -> None:
        """Index the key of the told literal ``p`` by every place, from now on (``F(a, ?x)``)."""
        atom = p.arg if type(p) is Not else p
        if type(atom) is not App:
            return
        key = literal_key(p)
        assert key is not None
        places = self._places.get(key)
        n = len(atom.args)
        if places is None or len(places) < n:
            for i in range(n):
                if places is None or i not in places:
                    places = self._place(key, i)

    def contents(
        self, keys: Iterable[ChangeKey], limit: int | None = None
    ) -> tuple[tuple[Term, ...], ...] | None:
        """The believed literals counted under each of ``keys`` (:func:`change_keys`).

        For each key, those of either sign, each sign in the order they came: what an
        inference that reads only literals under these keys sees of the knowledge base.
        (Each key's are remembered until a literal under it changes.) None when a key's
        predicate has more than ``limit`` believed literals.
        """
        out = []
        memo, changed, version = self._contents, self.changed, self.version
        for k in keys:
            known = memo.get(k)
            if known is None or changed.get(k, 0) > known[0]:
                if limit is not None and self._many(k, limit):
                    return None
                known = memo[k] = (version, self._under(k))
            out.append(known[1])  # (remembered: no more than the limit, when it was made)
        return tuple(out)

    def _many(self, k: ChangeKey, limit: int) -> bool:
        n = int(k[1])
        by = self._by_key
        return len(by.get((False, k[0], n), ())) + len(by.get((True, k[0], n), ())) > limit

    def _under(self, k: ChangeKey) -> tuple[Term, ...]:
        n = int(k[1])
        found: list[Term] = []
        for negated in (False, True):
            bucket = self._by_key.get((negated, k[0], n))
            if bucket:
                found.extend(bucket if len(k) == 2 else (p for p in bucket if k in change_keys(p)))
        return tuple(found)

    # ------------------------------------------------------------------ changes

    def assert_hypothesis(self, p: Term) -> bool:
        """Tell the knowledge base ``p`` (a hypothesis of the current context).

        Returns True when ``p`` was not believed before.
        """
        if self.watched is not None:
            self.watched.append(None)
        if p in self.hypotheses:
            return False
        was = self.believes(p)
        self.hypotheses[p] = None
        self.order_told(p)
        self._context_gained(p)  # (the context's mask gains p's bit, if it has one)
        if not was:
            self._told_places(p)
            self._became_believed(p)
        if p in self._dependents:
            self._propagate(p, [self._own_set(p)])  # what rests on p now rests on p itself too
        if self._dormant:
            if self._lazy:
                self._force()
            self._revive()
        return not was

    def add_derived(self, p: Term, why: Justification) -> bool:
        """Record that ``p`` follows by ``why``. Returns True when ``p`` is newly believed."""
        if self.watched is not None:
            self.watched.append((p, why))
        derived = self.derived
        js = derived.get(p)
        if js is None:
            was = p in self.hypotheses
            derived[p] = why  # (one justification: no list of its own)
        elif not self._another(p, js, why):
            return False
        else:
            was = True
        rule, premises, tag = why
        dependents = self._dependents
        if rule is not None:
            ds = dependents.get(rule)
            if ds is None:
                dependents[rule] = p
            elif type(ds) is dict:  # (a rule's, most often)
                ds[p] = None
            else:
                self._depend(rule, ds, p)
        for t in premises:
            ds = dependents.get(t)
            if ds is None:  # (a premise's, most often: one dependent, no set of its own)
                dependents[t] = p
            else:
                self._depend(t, ds, p)
        if p in self._origins or p in self._lazy:
            terms = premises if rule is None else (rule, *premises)  # (why.terms())
            gained = self._add_origins(p, tag, self._combine(terms, None, 0))
        elif (rule is not None and len(premises) == 1 and p not in dependents
              and self._defer(p, why, rule, premises[0])):
            gained = []  # (its origin set is computed when first needed)
        else:  # (a first derivation)
            terms = premises if rule is None else (rule, *premises)
            masks = self._combine(terms, None, 0)
            gained = masks
            if masks:
                self._origins[p] = [(tag, m) for m in masks]
        if not was:
            self._index(p)  # (what _became_believed does, without its call)
            for listener in self._believe_listeners:
                listener(p)
        if gained and p in self._dependents:
            self._propagate(p, gained)
        return not was

    def unassert(self, p: Term) -> list[Term]:
        """Withdraw the hypothesis ``p``.

        Returns every proposition that stopped being believed because of it (``p`` first),
        in the order they were withdrawn.
        """
        if self.watched is not None:
            self.watched.append(None)
        if p not in self.hypotheses:
            return []
        if self._lazy:
            self._force()
        del self.hypotheses[p]
        self._context_lost(p)
        if self._well_founded({p}, p):
            return []
        return self._withdraw({p})

    def clear_inferences(self) -> list[Term]:
        """Forget every derived belief (hypotheses stay).

        Returns the forgotten ones (the members of told set arguments among them: they are
        derived again when asked).
        """
        if self.watched is not None:
            self.watched.append(None)
        gone = [p for p in self.derived if p not in self.hypotheses]
        self.derived.clear()
        self._dependents.clear()
        self._origins.clear()
        self._lazy.clear()
        self._lazy_hyp.clear()
        self._early.clear()
        self._dormant.clear()
        for p in gone:
            self._unindex(p)
        for p in gone:
            for listener in self._disbelieve_listeners:
                listener(p)
        return gone

    def clear(self) -> None:
        """Forget everything (``clearkb``)."""
        if self.watched is not None:
            self.watched.append(None)
        everything = list(self.beliefs())
        self.hypotheses.clear()
        self._clear_contexts()
        self._clear_origins()
        self.derived.clear()
        self._dependents.clear()
        self._by_key.clear()
        self.with_sets.clear()
        self._set_atoms.clear()
        self._by_arg.clear()
        self._places.clear()
        self.version += 1
        self.changed.clear()
        self._contents.clear()
        for p in everything:
            for listener in self._disbelieve_listeners:
                listener(p)

    # ------------------------------------------------------------------ contexts
    # (what reads the contexts' beliefs' origin sets sees them all: deferred ones computed)

    def define_context(self, name: str, hypotheses: Iterable[Term] = ()) -> None:
        """Define the context ``name`` (deferred origin sets computed first)."""
        self._spoil()
        self._force()
        super().define_context(name, hypotheses)

    def set_context(self, name: str) -> None:
        """Make ``name`` the current context (deferred origin sets computed first)."""
        self._spoil()
        self._force()
        super().set_context(name)

    def remove_from_context(self, name: str, ps: Iterable[Term]) -> list[Term]:
        """Remove ``ps`` from the context ``name`` (what is watched cannot be replayed)."""
        self._spoil()
        return super().remove_from_context(name, ps)

    def holds_in(self, p: Term, hypotheses: Iterable[Term]) -> bool:
        """Does ``p`` hold given ``hypotheses`` (deferred origin sets computed first)?"""
        self._force()
        return super().holds_in(p, hypotheses)

    # ------------------------------------------------------------------ internals

    def _spoil(self) -> None:
        """A change other than a derivation: what is watched cannot be replayed."""
        if self.watched is not None:
            self.watched.append(None)

    def _became_believed(self, p: Term) -> None:
        self._index(p)
        for listener in self._believe_listeners:
            listener(p)

    def _touch(self, p: Term) -> None:
        self.version += 1
        for k in change_keys(p):
            self.changed[k] = self.version

    def _index(self, p: Term) -> None:
        if type(p) is App:  # (what literal_key gives, at once)
            key: Key | None = (False, p.functor, len(p.args))
        else:
            key = literal_key(p)
        version = self.version = self.version + 1  # (what _touch does)
        changed, ckeys = self.changed, _CHANGE_KEYS.get(p)
        if ckeys is None:
            count_new_change(changed, p, version)
        else:  # (kept: a literal asked about or changed before, counted without a call)
            for k in ckeys:
                changed[k] = version
        if key is None:
            return
        bucket = self._by_key.get(key)
        if bucket is None:
            bucket = self._by_key[key] = {}
        elif p in bucket:
            return
        bucket[p] = None
        atom = p.arg if type(p) is Not else p
        if type(atom) is App:
            args = atom.args
            places = self._places.get(key)
            if places is not None:
                by_arg = self._by_arg
                for i in places:
                    place = (key, i, args[i])
                    found = by_arg.get(place)
                    if found is None:
                        by_arg[place] = {p: None}
                    else:
                        found[p] = None
            n = len(args)  # (a set among two arguments found without a map to search)
            if TermSet in ((type(args[0]), type(args[-1])) if 0 < n < 3 else map(type, args)):
                self.with_sets[key] = self.with_sets.get(key, 0) + 1
                if p is atom:
                    self._set_atoms.setdefault(key, {})[p] = None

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
            if TermSet in map(type, atom.args):
                self.with_sets[key] -= 1
                atoms = self._set_atoms.get(key)
                if atoms is not None:
                    atoms.pop(p, None)
                    if not atoms:
                        del self._set_atoms[key]
            for i in self._places.get(key, ()):
                place = (key, i, atom.args[i])
                b = self._by_arg.get(place)
                if b is not None:
                    b.pop(p, None)
                    if not b:
                        del self._by_arg[place]

    def _well_founded(self, out: set[Term], p: Term) -> bool:
        """Is ``p`` still believed once the beliefs in ``out`` are withdrawn?"""
        if p in self.hypotheses:
            return True
        return any(
            all(t not in out and self.believes(t) for t in j.terms())
            for j in self._whys(p)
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
            for d in self._dependents_of(q):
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
            self._drop_origins(d)
            self._unindex(d)
            self._dependents.pop(d, None)
        for d in gone:
            for listener in self._disbelieve_listeners:
                listener(d)
        return gone
