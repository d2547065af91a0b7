"""SNeBR, the SNePS belief revision system: contradictions, their culprits, their removal.

As SNePS 2.8's manual describes it (chapter "SNeBR"):

- a *contradiction* is a proposition and its complement (or a ``nor{...}`` of which it is an
  argument) both holding in the current context, told or derived, in either order;
  :class:`BeliefRevision` hears of every belief the knowledge base comes to hold and notes
  each contradiction at once;
- its *possible culprits* are the nogoods ``σ ∪ σ'``, one origin set of each side: at least
  one hypothesis of each must go for the context not to be known to be contradictory;
- in ``auto`` mode a culprit is chosen in each nogood by the epistemic entrenchment ordering
  (``set-order``: ``null-order``, ``fluent``, ``source``, ``explicit``, or a function
  registered in :attr:`BeliefRevision.orders`), ties broken by ``br-tie-mode`` (``auto``:
  the first told; ``manual``: the user is asked); in ``manual`` mode the user is asked what to
  do (SNePS's options ``a``, ``c``, ``r``, ``d``);
- the culprits are removed from the current context with what rests on them (disbelief
  propagation, :meth:`KnowledgeBase.remove_from_context`), and the negation of each culprit
  is believed with an ``ext`` support, the rest of its nogood (as SNePS 2.8 does).

Revision is done by :meth:`BeliefRevision.settle`, between commands (never in the middle of
an inference, which would change the beliefs the inference is walking). Its cost is in the
size of the nogoods, not of the knowledge base: only the hypotheses of the nogoods are
ordered.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from .kb import Justification, KnowledgeBase, Support
from .origins import Origin
from .terms import AndOr, App, Constant, Not, Term, app, built_complement, neg, var

__all__ = [
    "BR_MODES", "ORDERS", "TIE_MODES", "BeliefRevision", "Choice", "Contradiction", "Ele",
    "Revision",
]

Ele = Callable[[Term, Term], bool]  # "epistemically less than or equal to"
Holds = Callable[[Term], bool]
Ask = Callable[[Term], list[Term]]

BR_MODES = ("auto", "manual")
TIE_MODES = ("auto", "manual")
ORDERS = ("null-order", "fluent", "source", "explicit")


@dataclass(frozen=True)
class Contradiction:
    """``proposition`` came to hold while ``against`` did.

    ``against`` is its complement, or a ``nor`` of which it is an argument; each comes with
    its supports, and the minimal sets of hypotheses known to be inconsistent (nogoods).
    """

    proposition: Term
    against: Term
    supports: tuple[Support, ...]
    against_supports: tuple[Support, ...]
    nogoods: tuple[tuple[Term, ...], ...]


@dataclass(frozen=True)
class Choice:
    """What the user is asked.

    ``kind`` is ``"mode"`` (the options ``a c r d``) or ``"culprit"`` (choose one of
    ``candidates`` by number, 1 first).
    """

    kind: str
    contradiction: Contradiction
    candidates: tuple[Term, ...] = ()


Chooser = Callable[[Choice], str | None]  # None: no answer (automatic revision is done)


@dataclass
class Revision:
    """What was done about one contradiction.

    ``how`` is ``auto``, ``manual``, ``continue`` (both stay, the context is known to be
    inconsistent) or ``discard`` (the new hypothesis taken back).
    """

    contradiction: Contradiction
    how: str
    culprits: list[Term] = field(default_factory=list)
    withdrawn: list[Term] = field(default_factory=list)
    extended: list[Term] = field(default_factory=list)


class BeliefRevision:
    """SNeBR over a knowledge base.

    ``holds`` answers a ground question with inference (the ``explicit`` and ``source``
    orderings ask ``IsLessEntrenched``, ``HasSource``, ``IsBetterSource``); ``ask`` lists
    the believed instances of a pattern; ``choose`` asks the user (None: nobody to ask, so
    automatic revision); ``name`` names a proposition for ties broken in ``auto`` tie mode
    (SNePS: the lexicographic order of wff names; by default the order told).
    """

    def __init__(
        self, kb: KnowledgeBase, holds: Holds | None = None, ask: Ask | None = None,
        choose: Chooser | None = None, name: Callable[[Term], str] | None = None,
        mode: str = "manual", tie_mode: str = "manual", order: str = "null-order",
    ) -> None:
        self.kb = kb
        self.holds: Holds = holds if holds is not None else kb.believes
        self.ask: Ask = ask if ask is not None else (lambda p: [])
        self.choose = choose
        self.name = name
        self.mode = mode
        self.tie_mode = tie_mode
        self.order = order
        self.fluents: set[str] = set()
        self.orders: dict[str, Ele] = {
            "null-order": lambda p1, p2: True,
            "fluent": self._fluent,
            "source": self._source,
            "explicit": self._explicit,
        }
        self.inconsistent: set[frozenset[Term]] = set()  # pairs the user chose to keep
        self.nogoods: list[frozenset[Term]] = []  # every minimal nogood known
        self._pending: list[tuple[Term, Term]] = []
        self._less: set[tuple[Term, Term]] = set()  # ties the user broke: (less, more)
        self._nors: dict[Term, list[Term]] = {}  # each argument of a nor{...} told or derived
        self.prioritized: set[Term] = set()  # believed by the believe act (see prioritize)
        kb.on_believe(self._believed)

    # ------------------------------------------------------------------ detection

    def _believed(self, p: Term) -> None:
        kb = self.kb
        comp = built_complement(p)  # (a ~P never built is not believed: none is built here)
        if comp is not None and kb.believes(comp) and frozenset((p, comp)) not in self.inconsistent:
            self._pending.append((p, comp))
        # "p and nor{p, ...} both asserted" (the manual's definition): a nor of several
        # arguments against each believed argument, and each such nor against p.
        if isinstance(p, AndOr) and p.lo == p.hi == 0 and len(p.args) > 1:
            for a in sorted(p.args, key=str):
                self._nors.setdefault(a, []).append(p)
                if kb.believes(a) and frozenset((p, a)) not in self.inconsistent:
                    self._pending.append((p, a))
        for n in self._nors.get(p, ()):
            if kb.believes(n) and frozenset((p, n)) not in self.inconsistent:
                self._pending.append((p, n))

    def contradictions(self) -> list[Contradiction]:
        """The contradictions noted and not yet revised that still hold."""
        out = []
        for p, comp in self._pending:
            if self.kb.believes(p) and self.kb.believes(comp):
                out.append(self.contradiction(p, comp))
        return out

    def contradiction(self, p: Term, against: Term) -> Contradiction:
        """The contradiction between ``p`` and ``against``, both holding, with its nogoods."""
        kb = self.kb
        within = kb.within
        sets: list[Origin] = []
        for a in kb.holding_origin_sets(p):
            for b in kb.holding_origin_sets(against):
                m = kb.union(a, b)
                if any(within(h, m) for h in sets):
                    continue
                sets = [h for h in sets if not within(m, h)]
                sets.append(m)
        nogoods = tuple(tuple(sorted(kb.hypotheses_of(m), key=kb.order_told)) for m in sets)
        return Contradiction(
            p, against, tuple(kb.origin_sets(p)), tuple(kb.origin_sets(against)), nogoods
        )

    def known_nogoods(self, hypotheses: Iterable[Term] | None = None) -> list[frozenset[Term]]:
        """The minimal nogoods met so far that are within ``hypotheses``.

        ``hypotheses`` are by default the current context's. A context with a nogood is
        already known to be contradictory, and the manual has SNeBR warn whoever makes it.
        """
        hs = set(self.kb.hypotheses if hypotheses is None else hypotheses)
        return [ng for ng in self.nogoods if ng <= hs]

    def prioritize(self, p: Term) -> None:
        """Prioritized belief revision (the manual: the SNeRE ``believe`` act).

        ``p`` is more entrenched than any other possible culprit in the revision of the
        contradictions noted until the next :meth:`settle`, and is not offered to the user
        as a culprit; it is a culprit only of a nogood of prioritized propositions alone.
        """
        self.prioritized.add(p)

    def is_prioritized(self, c: Contradiction) -> bool:
        """Is a hypothesis of ``c``'s nogoods prioritized (:meth:`prioritize`)?

        Then the manual's dialogue offers no discarding of the new assertion.
        """
        return bool(self.prioritized) and any(h in self.prioritized for ng in c.nogoods for h in ng)

    # ------------------------------------------------------------------ revision

    def settle(self) -> list[Revision]:
        """Revise every contradiction noted since the last time; returns what was done, in order.

        Those that inference during revision brings are revised too.
        """
        done: list[Revision] = []
        while self._pending:
            p, comp = self._pending.pop(0)
            if not (self.kb.believes(p) and self.kb.believes(comp)):
                continue
            if frozenset((p, comp)) in self.inconsistent:
                continue
            done.append(self.revise(self.contradiction(p, comp)))
        self.prioritized.clear()
        return done

    def revise(self, c: Contradiction) -> Revision:
        """Do what the mode says about the contradiction ``c``."""
        how = "auto"
        if self.mode == "manual" and self.choose is not None:
            answer = (self.choose(Choice("mode", c)) or "a").strip().lower()
            if answer.startswith("c"):
                self.inconsistent.add(frozenset((c.proposition, c.against)))
                self._learn(c)
                return Revision(c, "continue")
            if answer.startswith("d") and not self.is_prioritized(c):
                return self._discard(c)
            how = "manual" if answer.startswith("r") else "auto"
        self._learn(c)
        if self.order == "explicit":
            self._ask_entrenchment(c)
        culprits: list[Term] = []
        chosen: list[tuple[Term, tuple[Term, ...]]] = []
        for ng in c.nogoods:
            if any(x in culprits for x in ng):
                continue
            culprit = self._by_user(c, ng) if how == "manual" else self._least(c, ng)
            culprits.append(culprit)
            chosen.append((culprit, ng))
        return self._remove(c, how, culprits, chosen)

    def _learn(self, c: Contradiction) -> None:
        for ng in c.nogoods:
            s = frozenset(ng)
            if s not in self.nogoods:
                self.nogoods.append(s)

    def _discard(self, c: Contradiction) -> Revision:
        """Take back the input that led to the contradiction.

        The newest hypothesis of the new proposition's origin sets (the proposition itself
        when it was told).
        """
        kb = self.kb
        told = [h for ng in c.nogoods for h in ng if h in kb.hypotheses]
        newest = c.proposition if c.proposition in kb.hypotheses else max(told, key=kb.order_told)
        withdrawn = kb.remove_from_context(kb.current_context, [newest])
        return Revision(c, "discard", [newest], withdrawn)

    def _remove(
        self, c: Contradiction, how: str, culprits: list[Term],
        chosen: list[tuple[Term, tuple[Term, ...]]],
    ) -> Revision:
        kb = self.kb
        withdrawn = kb.remove_from_context(kb.current_context, culprits)
        extended: list[Term] = []
        for culprit, ng in chosen:
            rest = tuple(h for h in ng if h is not culprit)
            if rest and all(h in kb.hypotheses for h in rest):
                n = neg(culprit)
                if n in kb.hypotheses and n in rest:
                    continue  # its own origin set {~H} is within the rest: nothing to add
                kb.add_derived(n, Justification(None, rest, tag="ext"))
                if n not in extended:
                    extended.append(n)
        return Revision(c, how, culprits, withdrawn, extended)

    # ------------------------------------------------------------------ choosing

    def _least(self, c: Contradiction, ng: tuple[Term, ...]) -> Term:
        """The least entrenched hypothesis of the nogood ``ng``.

        Those no other is strictly below, ties broken by the tie mode.
        """
        ele = self.orders.get(self.order, self.orders["null-order"])
        ng = tuple(a for a in ng if a not in self.prioritized) or ng

        def le(a: Term, b: Term) -> bool:
            if (b, a) in self._less:
                return False
            if (a, b) in self._less:
                return True
            return ele(a, b)

        least = [a for a in ng if all(le(a, b) for b in ng if b is not a)]
        if not least:  # an ordering that is not total: every hypothesis is a candidate
            least = list(ng)
        if len(least) == 1:
            return least[0]
        if self.tie_mode == "manual" and self.choose is not None:
            picked = self._pick(c, tuple(least))
            if picked is not None:
                self._less.update((picked, b) for b in least if b is not picked)
                return picked
        return self._first(least)

    def _by_user(self, c: Contradiction, ng: tuple[Term, ...]) -> Term:
        picked = self._pick(c, tuple(a for a in ng if a not in self.prioritized) or ng)
        return picked if picked is not None else self._least(c, ng)

    def _pick(self, c: Contradiction, candidates: tuple[Term, ...]) -> Term | None:
        assert self.choose is not None
        answer = self.choose(Choice("culprit", c, candidates))
        if answer is None:
            return None
        try:
            i = int(answer.strip())
        except ValueError:
            return None
        return candidates[i - 1] if 1 <= i <= len(candidates) else None

    def _first(self, ps: list[Term]) -> Term:
        if self.name is not None:
            namer = self.name
            return min(ps, key=lambda p: (namer(p), self.kb.order_told(p)))
        return min(ps, key=self.kb.order_told)

    # ------------------------------------------------------------------ orderings

    def _ask_entrenchment(self, c: Contradiction) -> None:
        """Ask of each possible culprit ``h`` what it is less entrenched than, by inference.

        The culprits are asked in the order told (``IsLessEntrenched(h, ?x)``), as SNePS
        2.8's ``explicit`` ordering does: what that derives (the transitive closure of a
        rule such as ``{IsLessEntrenched(x, y), IsLessEntrenched(y, z)} &=>
        IsLessEntrenched(x, z)``) stays believed, and the pairwise questions of
        :meth:`_explicit` find it.
        """
        seen: set[Term] = set()
        for ng in c.nogoods:
            for h in ng:
                if h not in seen:
                    seen.add(h)
                    self.ask(app("IsLessEntrenched", h, var("?x")))

    def _explicit(self, p1: Term, p2: Term) -> bool:
        """``p1 <= p2`` unless ``IsLessEntrenched(p2, p1)`` holds."""
        return not self.holds(app("IsLessEntrenched", p2, p1))

    def _fluent(self, p1: Term, p2: Term) -> bool:
        return self._is_fluent(p1) or not self._is_fluent(p2)

    def _is_fluent(self, p: Term) -> bool:
        atom = p.arg if isinstance(p, Not) else p
        if isinstance(atom, App):
            return atom.functor in self.fluents
        return isinstance(atom, Constant) and atom.name in self.fluents

    def _sources(self, p: Term) -> list[Term]:
        out = []
        for a in self.ask(app("HasSource", p, var("?x"))):
            if isinstance(a, App) and a.functor == "HasSource" and a.args[0] is p:
                out.append(a.args[1])
        return out

    def _source(self, p1: Term, p2: Term) -> bool:
        """SNePS 2.8's ``source``: ``HasSource(p, s)``, ``IsBetterSource(s1, s2)``."""
        if p1 is p2:
            return True
        s1, s2 = self._sources(p1), self._sources(p2)
        if s1 and s2:
            return not all(
                any(a is not b and self.holds(app("IsBetterSource", a, b)) for a in s1) for b in s2
            )
        return not s2
