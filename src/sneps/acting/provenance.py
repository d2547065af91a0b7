"""Provenance: why each act is done, recorded as typed reasons and forgotten when acts end.

Each act scheduled is recorded with a :class:`Reason`: how it came to be done (:class:`How`:
for a command, by a policy, as the plan of an act, to achieve a precondition of an act, as a
step of a cascade or another control act), the act it is done for (``parent``) and the belief
that set it off (``trigger``, for a policy). :meth:`Provenance.chain` follows the parents up
to the command or policy an act came from; :meth:`Provenance.why` explains an act with them
and with the priorities that put it first at its last decision. The records of acts that
are over are dropped by :meth:`Provenance.prune`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from enum import StrEnum

from ..kb import KnowledgeBase
from ..terms import Term, app, is_rule
from .priority import Decision, first, heads_of, is_cascade

__all__ = ["How", "Provenance", "Reason", "Why"]



class How(StrEnum):
    """How an act came to be done (the values are those of :attr:`Why.how`)."""

    COMMAND = "command"
    """Performed from outside: a command of the user."""
    POLICY = "policy"
    """Scheduled by a policy whose condition came to be believed."""
    PLAN = "plan"
    """The plan (``ActPlan``) of the act it is done for."""
    PRECONDITION = "precondition"
    """Done to achieve a precondition of the act it is done for."""
    CASCADE = "cascade"
    """A step of a cascade, a sequence or another control act."""


@dataclass(frozen=True, slots=True)
class Reason:
    """Why one act is done: how, for which act (``parent``), set off by which belief."""

    kind: How
    parent: Term | None = None
    trigger: Term | None = None


COMMAND = Reason(How.COMMAND)
"""The reason of an act performed from outside."""


@dataclass(frozen=True)
class Why:
    """Why an act is done (see :meth:`sneps.acting.executive.Executive.why`)."""

    act: Term
    purpose: Term | None
    how: How  # command | policy | plan | precondition
    trigger: Term | None
    priorities: tuple[Term, ...]
    situation: tuple[Term, ...]


class Provenance:
    """The records of the acts under way: their reasons and what stands behind them."""

    def __init__(self) -> None:
        self.purpose: dict[Term, Reason] = {}
        self.won: dict[Term, list[Term]] = {}  # the priorities that put an act on top
        self.aliases: dict[Term, Term] = {}  # act expanded for its preconditions -> the act
        self.root: dict[Term, Term] = {}  # a cascade's tail -> the cascade it is the rest of
        self.chosen_steps: dict[Term, None] = {}  # plans chosen to achieve a precondition

    def set_purpose(self, act: Term, reason: Reason) -> None:
        """Record what ``act`` is done for.

        Terms are shared (the rest of two cascades can be the same term): a reason that
        would make an act done for itself is not recorded.
        """
        if reason.parent is not act:
            self.purpose[act] = reason

    def part_of(self, part: Term, whole: Term) -> None:
        """Record that ``part`` is done as a step of ``whole``.

        Unless it was scheduled to achieve a precondition or as a plan, which says more.
        """
        reason = self.purpose.get(part)
        if reason is None or reason.kind not in (How.PRECONDITION, How.PLAN):
            self.set_purpose(part, Reason(How.CASCADE, whole))

    def expanded(self, new: Term, old: Term) -> None:
        """Record that ``new`` is what ``old`` will do (its preconditions achieved first).

        ``new`` stands for ``old`` (and for what ``old`` stood for), and is done for what
        ``old`` was done for. Kept in later decisions too, however it is rescheduled.
        """
        self.aliases[new] = self.aliases.get(old, old)
        reason = self.purpose.get(old)
        if reason is not None:
            self.set_purpose(new, reason)

    def reason_or_step(self, act: Term) -> Reason:
        """The reason of ``act``, or: a step of it (for the rest of a sequence or cascade)."""
        return self.purpose.get(act) or Reason(How.CASCADE, act)

    def chain(self, act: Term) -> list[Term]:
        """``act`` and every act it is done for, up to the command or policy it came from."""
        out: list[Term] = []
        cur: Term | None = act
        while cur is not None and cur not in out:
            out.append(cur)
            original = self.aliases.get(cur)
            if original is not None and original not in out:
                out.append(original)
            root = self.root.get(cur)
            if root is not None and root not in out:
                out.append(root)
            reason = self.purpose.get(cur)
            cur = None if reason is None else reason.parent
        return out

    def in_chain(self, act: Term, of: Term) -> bool:
        """Is ``act`` in the :meth:`chain` of ``of``? The same walk, with no list made."""
        aliases, root, purpose = self.aliases, self.root, self.purpose
        listed: set[Term] = set()
        cur: Term | None = of
        while cur is not None and cur not in listed:
            if cur == act:
                return True
            listed.add(cur)
            for more in (aliases.get(cur), root.get(cur)):
                if more is not None:
                    if more == act:
                        return True
                    listed.add(more)
            reason = purpose.get(cur)
            cur = None if reason is None else reason.parent
        return False

    def commanded(self, act: Term) -> bool:
        """Is ``act`` done, at the end of its chain, for a command?"""
        for a in self.chain(act):
            reason = self.purpose.get(a)
            if reason is not None and reason.kind is How.COMMAND:
                return True
        return False

    def serves_precondition(self, act: Term) -> bool:
        """Is ``act`` done to achieve a precondition of another act (up its cascades)?"""
        seen: set[Term] = set()
        cur: Term | None = act
        while cur is not None and cur not in seen:
            seen.add(cur)
            reason = self.purpose.get(cur)
            if reason is None or reason.kind in (How.COMMAND, How.POLICY, How.PLAN):
                return False
            if reason.kind is How.PRECONDITION:
                return True
            cur = reason.parent
        return False

    def stands_for(self, act: Term) -> tuple[Term, ...]:
        """The acts ``act`` is done for, which it is compared as too.

        The act it was expanded from to achieve its preconditions, and, up through the
        cascades it is in, the acts whose preconditions or plans it serves.
        """
        out: list[Term] = []
        seen: set[Term] = set()
        cur: Term | None = act
        while cur is not None and cur not in seen:
            seen.add(cur)
            original = self.aliases.get(cur)
            if original is not None and original not in out:
                out.append(original)
            reason = self.purpose.get(cur)
            if reason is None or reason.kind in (How.COMMAND, How.POLICY):
                break
            parent = reason.parent
            if (
                reason.kind in (How.PRECONDITION, How.PLAN)
                and parent is not None
                and parent not in out
            ):
                out.append(parent)
            cur = parent
        return tuple(out)

    def note_priorities(
        self, d: Decision, higher: list[tuple[Term, Term]], aliases: dict[Term, tuple[Term, ...]],
        now: Term,
    ) -> None:
        """Remember, for each act on top, the priorities that put it above the others."""
        owners: dict[Term, list[Term]] = {}  # an act of a chain -> the acts it heads
        for a in d.acts:
            chain = heads_of(a)
            for original in aliases.get(a, ()):
                chain += heads_of(original)
            for h in dict.fromkeys(chain):
                owners.setdefault(h, []).append(a)
        beaten: dict[Term, set[Term]] = {}
        for x, y in higher:
            for a in owners.get(x, ()):
                if any(b is not a for b in owners.get(y, ())):
                    beaten.setdefault(a, set()).add(app("Holds", app("p-higher", x, y), now))
        for a, props in beaten.items():
            keys = [a] + ([first(a)] if is_cascade(a) else []) + list(aliases.get(a, ()))
            for key in keys:
                self.won[key] = sorted(props, key=str)

    def knows(self, act: Term) -> bool:
        """Is anything recorded of ``act``?"""
        return act in self.purpose or act in self.won

    def _reasons(self, act: Term) -> tuple[How, Term | None, Term | None, list[Term]]:
        """How ``act`` is done, its purpose, its trigger, and the priorities up its chain."""
        how, purpose, trigger = How.COMMAND, None, None
        priorities: list[Term] = list(self.won.get(act, ()))
        seen: set[Term] = set()
        cur: Term | None = act
        while cur is not None and cur not in seen:
            seen.add(cur)
            reason = self.purpose.get(cur)
            priorities.extend(p for p in self.won.get(cur, ()) if p not in priorities)
            if reason is None or reason.kind is How.COMMAND:
                break
            if reason.kind is How.POLICY:
                if trigger is None:
                    trigger = reason.trigger
                    if purpose is None:
                        how = How.POLICY
            elif reason.kind in (How.PRECONDITION, How.PLAN) and purpose is None:
                how, purpose = reason.kind, reason.parent
            cur = reason.parent  # (for a policy: the act that adopted it, if any)
        if purpose is not None:
            priorities.extend(p for p in self.won.get(purpose, ()) if p not in priorities)
        return how, purpose, trigger, priorities

    def why(self, act: Term, holds: Callable[[Term], bool], kb: KnowledgeBase) -> Why:
        """Why ``act`` is done.

        Its purpose, the priorities that put it first and still hold, and the beliefs those
        rest on.

        The belief that set off the policy performing it is given even when it no longer
        holds (said in the past), unless the act is a step done for another (its purpose
        says why).
        """
        how, purpose, trigger, priorities = self._reasons(act)
        # A priority that put the act first once, and no longer holds, is no reason now.
        priorities = [p for p in priorities if holds(p)]
        situation: list[Term] = []
        for p in priorities:
            for h in sorted(kb.support(p), key=str):
                if h is not p and not is_rule(h) and h not in situation:
                    situation.append(h)
        if trigger is not None and purpose is not None and not kb.believes(trigger):
            trigger = None
        if trigger is not None and trigger not in situation:
            situation.insert(0, trigger)
        return Why(act, purpose, how, trigger, tuple(priorities), tuple(situation))

    def prune(self, live: set[Term]) -> None:
        """Forget the records of every act not in ``live``."""
        for a in list(self.purpose):
            if a not in live:
                del self.purpose[a]
        self.won = {a: v for a, v in self.won.items() if a in live}
        self.aliases = {a: v for a, v in self.aliases.items() if a in live}
        self.root = {a: v for a, v in self.root.items() if a in live}
        self.chosen_steps = {a: v for a, v in self.chosen_steps.items() if a in live}

    def acts(self) -> Iterable[Term]:
        """The acts something is recorded of."""
        return {*self.purpose, *self.won, *self.aliases, *self.root, *self.chosen_steps}
