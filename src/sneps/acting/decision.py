"""The decision: PFI's p-do-all over Σ ∪ Π, and carrying it out.

The acts are expanded (Definition 4.4), compared as what they will do first and as what
they stand for, ranked with the priorities deduced at ``NOW`` by one query, split into the
top acts and the rest (:mod:`.priority`, Definitions 4.1 to 4.3); the on-going acts of the
rest are stopped, the top acts started, and each act of the rest goes back on Σ when the top
acts above it are over.

Acts whose priorities meet in a cycle are equal for the decision; of those that need one
modality, the one chosen in the first such tie keeps it in the decisions that follow, as
long as the tie lasts (until something believed ranks them again): the robot does not go
back and forth between what each of them needs.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ..terms import App, Term, app, var
from .base import NOW, STAR_NOW
from .continuations import Item, Join, K, Once, Running, join_all
from .preconditions import Preconditions
from .priority import ANYTHING, Decision, decide, expand, first, heads_of

__all__ = ["Decided", "Deciding"]


@dataclass(frozen=True)
class Decided:
    """One decision as an observer sees it (:meth:`Executive.observe_decisions`).

    What the ``decision`` record says (``decision.acts``, ``decision.top``, ``stopped``),
    and what went into it: the on-going acts (Π), the priority pairs deduced at NOW, the
    pairs the executive added as "ready first" (beyond the paper), and for each act of the
    decision the acts it is done for (``done_for``: :meth:`Provenance.chain`) and the acts it
    is compared as (``stands_for``).
    """

    decision: Decision
    stopped: tuple[Term, ...]
    ongoing: tuple[Term, ...]
    deduced: tuple[tuple[Term, Term], ...]
    ready_first: tuple[tuple[Term, Term], ...]
    done_for: dict[Term, tuple[Term, ...]]
    stands_for: dict[Term, tuple[Term, ...]]


_PRIORITY_QUESTIONS = tuple(
    (now, app("Holds", app("p-higher", var("?a"), var("?b")), now)) for now in (NOW, STAR_NOW)
)
"""The questions of every decision: what is p-higher than what, at NOW and at *NOW."""

MAX_DECISIONS = 256
"""Decisions remembered (:meth:`Deciding._decided`) before they are forgotten."""


class Deciding(Preconditions):
    """Deciding what Σ ∪ Π does now, and doing it."""

    _decisions: dict[tuple[object, ...], Decision]

    _tie_kept: frozenset[Term] = frozenset()
    """What the act chosen in a tie stands for (:meth:`_tie`), while the tie lasts."""

    def prioritize(self, acts: Iterable[Term]) -> Decision:
        """The decision ``p-do-all(acts)`` would make now.

        Definitions 4.1 to 4.4, with the priorities deduced at NOW by one query. Nothing is
        performed.
        """
        acts = expand(acts)
        return decide(acts, self._priorities(acts))

    def _decide(self) -> None:
        items = self.stack
        self.stack = []
        merged: dict[Term, Item] = {}
        for it in items:
            if it.act in merged:
                merged[it.act].ks.extend(it.ks)
            else:
                merged[it.act] = it
        ongoing = [r for r in self._runnings() if not r.stopping]
        if not ongoing and len(merged) == 1:
            (only,) = merged.values()
            if not (isinstance(only.act, App) and only.act.functor == "p-do-all"):
                self._perform(only.act, only.done)
                return
        self._p_do_all(list(merged.values()), ongoing)

    def _p_do_all(self, items: list[Item], ongoing: list[Running]) -> None:
        """The revised p-do-all of Section 4.2 over ``items ∪ Π``."""
        pool: dict[Term, Item] = {}

        def add(act: Term, k: K | None) -> None:
            it = pool.get(act)
            if it is None:
                it = pool[act] = Item(act, [])
            if k is not None:
                it.ks.append(k)

        for it in items:
            acts = expand([it.act])
            if len(acts) == 1 and acts[0] is it.act:
                add(it.act, it.done)
                continue
            join = join_all(len(acts), it.done)
            for a in acts:
                add(a, join.arrive)
        pool = self._achieving_preconditions(pool)
        self._give_up_first_acts(pool)
        running_by_act = {r.act: r for r in ongoing}
        for r in ongoing:
            add(r.act, None)
        aliases = {a: self._compared_as(a) for a in pool}
        aliases = {a: chain for a, chain in aliases.items() if chain}
        higher = self._priorities([*pool, *(o for chain in aliases.values() for o in chain)])
        deduced = higher
        ready = self._ready_first(list(pool), aliases, higher)
        higher = higher + ready
        d = self._tie(self._decided(expand(pool), higher, aliases), higher, aliases,
                      set(running_by_act))
        self.decisions += 1
        if d.cycles:
            for group in d.cycles:
                names = ", ".join(str(a) for a in group)
                self._warn(f"priority cycle among {names}: treated as equal for this decision",
                           "priority-cycle", *group)
        stopped = [a for a in d.rest if a in running_by_act]
        if d.rest:
            self._preemptions += 1  # acts stopped or put off: their tries start again
        self.emit(
            {
                "type": "decision",
                "acts": [str(a) for a in d.acts],
                "top": [str(a) for a in d.top],
                "stopped": [str(a) for a in stopped],
                **({"priorities": sorted(f"{a} > {b}" for a, b in higher)} if self.trace else {}),
            }
        )
        if self._observers:
            seen = Decided(
                d, tuple(stopped), tuple(running_by_act), tuple(deduced), tuple(ready),
                {a: tuple(self.prov.chain(a)) for a in d.acts}, aliases,
            )
            for observe in list(self._observers):
                observe(seen)
        # The acts the decision stops are stopped at once: how soon the robot stops is the
        # interrupt's latency. What is recorded of the decision comes after.
        self._stop_rest(d, running_by_act)
        # (What ``why`` says is given by what each act itself stands for.)
        own = {a: chain for a in pool if (chain := self.prov.stands_for(a))}
        self.prov.note_priorities(d, higher, own, NOW)
        self._carry_out(d, pool, running_by_act)

    def _decided(
        self,
        acts: list[Term] | tuple[Term, ...],
        higher: list[tuple[Term, Term]],
        aliases: dict[Term, tuple[Term, ...]],
        contend: list[tuple[Term, Term]] | None = None,
        kept: frozenset[Term] = frozenset(),
    ) -> Decision:
        """:func:`decide` on these arguments, remembered.

        It is a pure function of them, and the same decision comes back again and again (each
        battery-low stops the same search for the same recharge): given the same acts and
        priorities in the same order, it is not made again. (Decisions are read, never changed.)
        """
        key = (tuple(acts), tuple(higher), frozenset(aliases.items()),
               None if contend is None else tuple(contend), kept)
        found = self._decisions.get(key)
        if found is None:
            if len(self._decisions) >= MAX_DECISIONS:
                self._decisions.clear()
            found = self._decisions[key] = (
                decide(key[0], higher, aliases) if contend is None
                else decide(key[0], higher, aliases, contend, kept)
            )
        return found

    def _tie(
        self, d: Decision, higher: list[tuple[Term, Term]], aliases: dict[Term, tuple[Term, ...]],
        ongoing: set[Term],
    ) -> Decision:
        """The decision ``d`` once its ties are broken for the modalities.

        Of the acts of a cycle that need one modality, the one standing for what was chosen
        in the last tie goes first, or the first of them; the others wait for it. The choice
        is kept while the tie lasts: a decision where the chosen act is in no cycle forgets
        it. An act on-going has its modality already: it is not stopped for a tie (what
        contends with it waits for the modality).
        """
        if not d.cycles:
            if self._tie_kept and any(
                self._tie_kept & self._standing_for(a, aliases) for a in d.acts
            ):
                self._tie_kept = frozenset()
            return d
        tied = [a for group in d.cycles for a in group if a not in ongoing]
        needs = {a: m for a in tied if (m := self._needs(a))}
        contend = [(a, b) for i, a in enumerate(tied) for b in tied[i + 1:]
                   if a in needs and b in needs and needs[a] & needs[b]]
        if not contend:
            return d
        tied_d = self._decided(d.acts, higher, aliases, contend, self._tie_kept)
        if tied_d.chosen:
            self._tie_kept = frozenset(
                h for a in tied_d.chosen for h in self._standing_for(a, aliases)
            )
            if self.trace:
                self._trace("tie kept by " + ", ".join(str(a) for a in tied_d.chosen))
        return tied_d

    def _standing_for(self, act: Term, aliases: dict[Term, tuple[Term, ...]]) -> frozenset[Term]:
        """``act``, the acts on its chain of first elements and those of what it stands for."""
        return frozenset({*heads_of(act), *(h for o in aliases.get(act, ()) for h in heads_of(o))})

    def _needs(self, act: Term) -> frozenset[str]:
        """The modalities the act it begins with needs (none for an act not of the body)."""
        head = heads_of(act)[-1]
        m = self._primitive_modality(head)
        return frozenset(self._modalities_needed(head, m)) if m is not None else frozenset()

    def _compared_as(self, act: Term) -> tuple[Term, ...]:
        """The acts ``act`` stands for in a decision.

        Those that it, or an act on its chain of first elements, is done for
        (:meth:`Provenance.stands_for`). A cascade is compared as its first act (Definition
        4.1), and its first act as what that is done for: ``cascade(Goto(Z4), Drop)`` as
        dropping, however the cascade was made.
        """
        stands_for = self.prov.stands_for
        if type(act) is not App or act.functor != "cascade":
            return stands_for(act)  # (its own chain: what it stands for, without repeats)
        out: dict[Term, None] = {}
        for h in heads_of(act):
            out.update(dict.fromkeys(stands_for(h)))
        return tuple(out)

    def _priorities(self, acts: Iterable[Term] = ()) -> list[tuple[Term, Term]]:
        """The pairs ``(a, b)`` for which ``Holds(p-higher(a, b), NOW)`` is deduced, by one query.

        A rule that ranks an act over (or under) *every* act, with a variable nothing binds
        (``all(x)(Emergency => Holds(p-higher(fight-fire, x), NOW))``), cannot answer an
        open question: then the question is also asked about each act of the decision
        (``acts`` and the acts on their chains), on either side.
        """
        pairs: dict[tuple[Term, Term], None] = {}
        acts = list(acts)
        chains: list[Term] | None = None  # (made when a rule needs them)
        for now, query in _PRIORITY_QUESTIONS:
            questions = [query]
            if acts and self.reasoner.open_conclusions(query):
                if chains is None:
                    chains = list(dict.fromkeys(h for a in acts for h in heads_of(a)))
                for h in chains:
                    questions.append(app("Holds", app("p-higher", h, var("?b")), now))
                    questions.append(app("Holds", app("p-higher", var("?a"), h), now))
            for q in questions:
                # (each answer is an instance of the question, or of its negation: the
                # arguments of its p-higher term are the pair)
                found = [a.args[0].args for a in self._ask(q) if type(a) is App]  # type: ignore[attr-defined]
                if q is query:
                    pairs.update(dict.fromkeys(found))
                else:  # (an act over every act is not over itself)
                    pairs.update(dict.fromkeys(pair for pair in found if pair[0] is not pair[1]))
        return list(pairs)

    def _ready_first(
        self,
        acts: list[Term],
        aliases: dict[Term, tuple[Term, ...]],
        higher: list[tuple[Term, Term]],
    ) -> list[tuple[Term, Term]]:
        """Among acts no priority ranks, one that can be done here and now goes first.

        It goes before one that must first go and achieve a precondition of another act with
        a modality the first one needs: otherwise each undoes what the other needs (the
        robot drives off to search before it drops the UXO it brought, then back to drop,
        and so on). Priorities of this decision only, beyond the paper.
        """
        if self.body is None:
            return []
        ready: list[tuple[Term, set[str]]] = []
        achieving: list[tuple[Term, str]] = []
        for a in acts:
            # The act it starts with, and whether that is done to achieve a precondition:
            # the head itself, or any cascade it is the first act of (a cascade just made
            # to achieve a precondition has not been begun: its steps know nothing yet).
            head = a
            serves = self.prov.serves_precondition(head)
            while type(head) is App and head.functor == "cascade":  # (is_cascade, first)
                head = head.args[0]
                serves = serves or self.prov.serves_precondition(head)
            m = self._primitive_modality(head)
            if m is None:
                continue
            if serves:
                achieving.append((a, m))
            elif self._preconditions_hold(head):
                ready.append((a, set(self._modalities_needed(head, m))))
        if not ready or not achieving:
            return []
        out: list[tuple[Term, Term]] = []
        for r, needs in ready:
            for y, m in achieving:
                if r is y or m not in needs:
                    continue
                mine = {*heads_of(r), *(h for a in aliases.get(r, ()) for h in heads_of(a))}
                theirs = {*heads_of(y), *(h for a in aliases.get(y, ()) for h in heads_of(a))}
                if any((a in mine and (b in theirs or b is ANYTHING))
                       or (a in theirs and (b in mine or b is ANYTHING)) for a, b in higher):
                    continue  # the knowledge ranks them: it decides
                out.append((r, y))
        if out and self.trace:
            self._trace("ready first: " + ", ".join(f"{a} > {b}" for a, b in out))
        return out

    def _carry_out(
        self, d: Decision, pool: dict[Term, Item], running_by_act: dict[Term, Running]
    ) -> None:
        """Stop the on-going acts of the rest, start the top acts, and put the rest off."""
        cancelled: set[int] = set()
        tails = self._promote(d, pool)
        rest = self._rest_items(d, pool, tails, running_by_act)
        waiters = self._wait_for_tops(d, rest, cancelled)
        heads: dict[Term, list[Term]] = {}
        for c in d.promoted:
            heads.setdefault(first(c), []).append(c)
        for a in d.top:
            ks: list[K] = list(pool[a].ks) if a in pool else []
            for c in heads.get(a, ()):
                ks.insert(0, self._head_k(pool[c], tails.get(c), a, cancelled))
            ks.extend(waiters.get(a, ()))
            if a in running_by_act:
                running_by_act[a].ks.extend(ks)
            else:
                self._perform(a, Item(a, ks).done)

    def _promote(self, d: Decision, pool: dict[Term, Item]) -> dict[Term, Item]:
        """The cascades whose first act is on top: each is begun, and its tail made."""
        tails: dict[Term, Item] = {}
        for cascade, t in d.promoted.items():
            owner = pool[cascade]
            self.prov.part_of(first(cascade), cascade)
            if t is not None:
                self.prov.set_purpose(t, self.prov.reason_or_step(cascade))
                self.prov.root[t] = self.prov.root.get(cascade, cascade)
            # The cascade is over once, whether its first act or its tail ends it.
            before = Item(cascade, owner.ks)
            if cascade in self._tails:
                self._tails.discard(cascade)
                owner.ks = [Once(before.done)]
            else:
                self._untell(app("complete", cascade))
                owner.ks = [Once(self._completing(cascade, before.done))]
            if t is not None:
                self._tails.add(t)
                tails[cascade] = Item(t, owner.ks)
        return tails

    def _stop_rest(self, d: Decision, running_by_act: dict[Term, Running]) -> None:
        """Ask the body to stop the on-going acts of the rest (but the tails of cascades begun).

        The body reports their ends later (:class:`~.base.Body`), once the decision is
        carried out.
        """
        tails = {t for t in d.promoted.values() if t is not None}
        for a in d.rest:
            if a not in tails and a in running_by_act:
                running_by_act[a].stopping = True
                if self.body is not None:
                    self.body.stop(a)

    def _rest_items(
        self,
        d: Decision,
        pool: dict[Term, Item],
        tails: dict[Term, Item],
        running_by_act: dict[Term, Running],
    ) -> list[Item]:
        """The acts of the rest, the on-going ones among them already asked to stop."""
        rest: list[Item] = []
        tail_of = {item.act: item for item in tails.values()}
        for a in d.rest:
            if a in tail_of:
                rest.append(tail_of[a])
            elif a in running_by_act:
                rest.append(Item(a, running_by_act[a].ks))
            else:
                rest.append(pool[a])
        return rest

    def _wait_for_tops(
        self, d: Decision, rest: list[Item], cancelled: set[int]
    ) -> dict[Term, list[K]]:
        """Each act of the rest waits for the top acts above it, then goes back on Σ.

        (The tail of a promoted cascade waits for its first act.) Returns what each top act
        is to tell when it is over.
        """
        waiters: dict[Term, list[K]] = {}
        for it in rest:
            tops = d.blockers.get(it.act) or d.top

            def release(results: list[bool], it: Item = it) -> None:
                if self._pending.pop(id(it), None) is not None and id(it) not in cancelled:
                    self.stack.append(it)

            self._pending[id(it)] = it
            join = Join(len(tops), release)
            for t in tops:
                waiters.setdefault(t, []).append(join.arrive)
        return waiters

    def _head_k(self, owner: Item, tail_item: Item | None, head: Term, cancelled: set[int]) -> K:
        """The continuation of the first act of a promoted cascade.

        On failure the cascade fails and its tail is dropped from the rest (or, when the
        head's situation is gone, the cascade resumes at a higher level); a cascade with no
        tail is done with it.
        """
        self._hold(owner.act)

        def done(ok: bool) -> None:
            self._release(owner.act)
            if not ok:
                if tail_item is not None:
                    cancelled.add(id(tail_item))
                    self._pending.pop(id(tail_item), None)
                if not self._resume_higher(head, owner.act, owner.done):
                    owner.done(False)
            elif tail_item is None:
                owner.done(True)

        return done
