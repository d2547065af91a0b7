"""Answers kept by the beliefs they rest on: an inference replayed in a situation seen before.

A cached answer (:meth:`sneps.inference.Reasoner.ask`) stands while no literal under the
change keys it depends on changed. When one did (the robot moved, so ``In`` changed, and
the priorities rest on ``At``, which rests on ``In``), the question is asked again; but the
situation is often one seen before (back in the field with nothing armed): the very
literals under those keys, in the same order, as when the question was last answered by
inference. Backward inference reads nothing else (its goals' keys are those keys; the
rules are those of the same version), so it would do again exactly what it did then: the
same calls to :meth:`~sneps.kb.KnowledgeBase.add_derived`, in the same order.

A :class:`Situation` remembers them: what was believed under the keys before the
inference, the goals it wondered about, and each ``(p, why)`` it derived. Replaying it
makes those calls again, so every derived belief is derived and announced to every
listener (the English reporter, the event log, SNeBR) just as the inference would have
done, without the activation, the matching or the joins. An inference is remembered only
when nothing else happened during it: no hypothesis told or withdrawn, no rule or goal
coming, no warning, no tally of a connective (whose counts it would advance), and every
belief it derived or read counted under the keys.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, NamedTuple

from .connectives import TALLY_MIN
from .kb import ChangeKey, Justification, KnowledgeBase, change_keys
from .rules import Rule
from .terms import Term

if TYPE_CHECKING:
    from .backward import Query

__all__ = ["MAX_SITUATIONS", "Situation", "Watch", "matching", "watched_matches"]

MAX_SITUATIONS = 4
"""Situations remembered per question (the latest)."""
MAX_QUESTIONS = 100_000
"""Questions whose situations are remembered; beyond, they start again."""
MAX_LITERALS = 256
"""An inference reading a predicate with more believed literals than this is not watched:
comparing situations would cost more than it saves, and they seldom come back."""


class Situation(NamedTuple):
    """What one backward inference for a question read and did."""

    rules_version: int
    keys: tuple[ChangeKey, ...]
    before: tuple[tuple[Term, ...], ...]
    """The believed literals under each of ``keys`` when the inference began."""
    wondered: tuple[Term, ...]
    derived: tuple[tuple[Term, Justification], ...]
    relevant: frozenset[ChangeKey]


_PURE = frozenset({"entail", "generic"})
_TALLIED = frozenset({"andor", "thresh"})


def _pure(rule: Rule) -> bool:
    """Does firing ``rule`` read the knowledge base and nothing else?

    (A tally of a connective of many arguments keeps counts that firing advances.)
    """
    kind = rule.kind
    return kind in _PURE or (kind in _TALLIED and len(rule.args) < TALLY_MIN)


class Watch:
    """Watching one backward inference (for ``goal``) of the knowledge base ``kb``.

    Begun once its goals are activated (``relevant``: their keys), before anything is
    wondered or derived.
    """

    def __init__(self, kb: KnowledgeBase, relevant: frozenset[ChangeKey], rules_version: int,
                 warned: int) -> None:
        self.kb = kb
        self.relevant = relevant
        self.rules_version = rules_version
        self.warned = warned
        self.keys = tuple(sorted(relevant))
        self.version = kb.version
        before = kb.contents(self.keys, MAX_LITERALS)
        self.before = () if before is None else before
        self.log: list[tuple[Term, Justification] | None] = [] if before is not None else [None]
        kb.watched = self.log

    def check(self) -> None:
        """Spoil the watch if the situation changed since it began (a listener did it)."""
        kb = self.kb
        if self.log or (kb.version != self.version
                        and kb.contents(self.keys, MAX_LITERALS) != self.before):
            self.log.append(None)

    def stop(self) -> None:
        """Stop watching."""
        self.kb.watched = None

    def keep(self, kept: dict[Term, list[Situation]], goal: Term, q: Query, warned: int) -> None:
        """Remember in ``kept`` the situation of the inference for ``goal``, if replayable.

        ``warned``: the warnings given so far (none may have come during it).
        """
        if warned != self.warned or None in self.log:
            return
        for r in q.activations:
            if r.kind not in _PURE and not _pure(r):
                return
        keyset = set(self.keys) if self.log else set()
        for entry in self.log:
            assert entry is not None
            for t in (entry[0], *entry[1].premises):
                if keyset.isdisjoint(change_keys(t)):
                    return  # (read or derived outside what the situation says)
        derived: tuple[tuple[Term, Justification], ...] = tuple(self.log)  # type: ignore[arg-type]
        goals: list[Term] = []
        for some in q.goals_by_key.values():
            goals.extend(some)
        if goal not in kept and len(kept) >= MAX_QUESTIONS:
            kept.clear()
        sits = kept.setdefault(goal, [])
        sits.append(Situation(self.rules_version, self.keys, self.before, tuple(goals),
                              derived, self.relevant))
        if len(sits) > MAX_SITUATIONS:
            del sits[0]


def watched_matches(kb: KnowledgeBase, sit: Situation, rules_version: int) -> bool:
    """Is the knowledge base now in ``sit`` (same rules, same literals under its keys)?"""
    return (sit.rules_version == rules_version
            and kb.contents(sit.keys, MAX_LITERALS) == sit.before)


def matching(kb: KnowledgeBase, sits: list[Situation] | None,
             rules_version: int) -> Iterator[Situation]:
    """The situations of ``sits`` the knowledge base is in now, the latest first.

    What :func:`watched_matches` says of each, with what is believed under their keys read
    once for all (a question's situations have the keys of its activation), and read again
    only when the knowledge base changed (a replay's listeners changed it).
    """
    if not sits:
        return
    keys: tuple[ChangeKey, ...] | None = None
    now: tuple[tuple[Term, ...], ...] | None = None
    version = -1
    for sit in reversed(sits):
        if sit.rules_version != rules_version:
            continue
        if sit.keys != keys or kb.version != version:
            keys, version = sit.keys, kb.version
            now = kb.contents(keys, MAX_LITERALS)
        if now == sit.before:
            yield sit
