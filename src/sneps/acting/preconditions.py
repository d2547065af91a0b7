"""Goals and preconditions: achieving them first, and resuming at the goal's level.

An act whose preconditions do not hold is done as ``cascade(plan for each precondition...,
act)``; an act whose situation is gone (a precondition nothing can achieve again) resumes at
the nearest enclosing act that can go on (Section 6, point 2).
"""

from __future__ import annotations

import functools

from ..keys import literal_key
from ..terms import App, Term, app, members, var
from .abandon import Abandon
from .base import MAX_PRECONDITION_TRIES, MAX_RETRIES, Phase
from .continuations import Item, K
from .priority import first, is_cascade
from .provenance import How, Reason

__all__ = ["Preconditions"]

_ALL_PRECONDITIONS = app("Precondition", var("?a"), var("?c"))
_PRECONDITIONS = (False, "Precondition", 2)  # the literal keys of the questions of _steps_stale
_GOALPLANS = (False, "GoalPlan", 2)


class Preconditions(Abandon):
    """Achieving preconditions, and resuming higher up when an act cannot go on."""

    def _achieving_preconditions(self, pool: dict[Term, Item]) -> dict[Term, Item]:
        """Each act whose preconditions do not hold is replaced by what it will do.

        The act, or the first act of a cascade, becomes
        ``cascade(plan for each precondition..., act)`` (the
        paper's c2 of Section 5), and compared both as that and as the act it stands for
        (returned as aliases). One query finds every precondition of this decision.
        """
        pre: dict[Term, list[Term]] = {}
        for answer in self._ask(_ALL_PRECONDITIONS):
            if isinstance(answer, App):
                pre.setdefault(answer.args[0], []).extend(members(answer.args[1]))
        if not pre:
            return pool
        out: dict[Term, Item] = {}
        for act, item in pool.items():
            restart = self._resume_level(act, pre)
            if restart is not act:
                if not self._may_resume(restart, act):
                    self._deferred.append(functools.partial(item.done, False))
                    continue
                item = Item(restart, item.ks)
                act = restart
            new = self._expand_preconditions(act, pre)
            if new is not act:
                if self.trace:
                    self._trace(f"preconditions of {act} first: {new}")
                item = Item(new, item.ks)
                # It keeps standing for what it was expanded from (also in later decisions).
                self.prov.expanded(new, act)
            if new in out:
                out[new].ks.extend(item.ks)
            else:
                out[new] = item
        return out

    def _expand_preconditions(self, act: Term, pre: dict[Term, list[Term]]) -> Term:
        if is_cascade(act):
            assert isinstance(act, App)
            original = act.args[0]
            head = self._expand_preconditions(original, pre)
            if head is original:
                return act
            # What the first act will do stands for it, and it is a step of the cascade,
            # as when the cascade is performed and its first act expanded then: so the acts
            # done to achieve its preconditions are done for what the cascade is done for.
            self.prov.part_of(original, act)
            self.prov.expanded(head, original)
            self._tails.discard(act)
            return app("cascade", head, *act.args[1:])
        conditions = pre.get(act)
        if not conditions:
            return act
        steps = self._precondition_steps(act, conditions)
        if not steps:
            return act
        if not self._try_preconditions(act):
            return act  # performing it will report that its preconditions were not achieved
        for step in steps:
            self.prov.set_purpose(step, Reason(How.PRECONDITION, act))
            self.prov.chosen_steps[step] = None
        return app("cascade", *steps, act)

    def _stale_step(self, act: Term) -> bool:
        """Is ``act`` one of the steps chosen to achieve the unmet preconditions of an act?

        The steps themselves, their first act, or their rest; only while those steps are no
        GoalPlan of any of its unmet preconditions now.
        """
        cur = act
        for _ in range(3):
            reason = self.prov.purpose.get(cur)
            if reason is None:
                return False
            parent = reason.parent
            if parent is None:
                return False
            if reason.kind is How.PRECONDITION:
                root = self.prov.root.get(cur, cur)  # a rest of the steps stands for them
                steps = self.prov.aliases.get(root, root)
                if steps not in self.prov.chosen_steps:
                    return False  # (a rest of an snsequence of steps, say: not the steps)
                return self._steps_stale(steps, parent)
            if reason.kind is not How.CASCADE:
                return False
            cur = parent
        return False

    def _steps_stale(self, steps: Term, act: Term) -> bool:
        """Do the ``steps`` chosen for the unmet preconditions of ``act`` no longer fit them?

        The answer False is kept (compiled, :mod:`.compiled`) until a belief it rests on
        changes: one of the predicates of ``Precondition``, ``GoalPlan`` or of the
        conditions, or any rule. While it is kept, the questions it was made of are not
        asked again, unless an ``ifdo`` could wonder about one of them (it would hear of
        them only between reactions).
        """
        frames = self._frames
        key = ("stale", steps, act)
        since = -1  # the compiled answers' count of changes when this began (-1: not kept)
        if frames is not None:
            heard = frames.answers.get(key)
            if heard is not None and (
                self._draining or not any(map(self._ifdo_keyed, heard))
            ):
                return False
            since = frames.changes
        conditions = [m for c in self._about("Precondition", act) for m in members(c)]
        unmet = [c for c in conditions if not self._holds(c)]
        stale = bool(unmet)  # (all achieved by now: the cascade skips what is left itself)
        if unmet:
            fit = {p for c in unmet for p in self._about("GoalPlan", c)}
            stale = steps not in fit and all(steps != app("achieve", c) for c in unmet)
        if not stale and frames is not None:
            asked = [_PRECONDITIONS, _GOALPLANS, *(literal_key(c) for c in conditions)]
            if None not in asked:
                frames.put_resting(
                    key, [(k[1], str(k[2])) for k in asked if k is not None],
                    tuple(k for k in asked if k is not None), since,
                )
        return stale

    def _try_preconditions(self, act: Term) -> bool:
        """One more attempt at achieving the preconditions of ``act``.

        Refused after a few attempts (an achieving plan that does not achieve them).
        """
        # A try is over when its achieving plan ran and the act came back with its
        # preconditions still unmet. Tries are counted until they are met (whatever time
        # the plans took), except that a preemption in between starts the count again:
        # a plan stopped by a higher priority was not a plan that did not achieve them.
        when, tries = self._pre_tries.get(act, (-1, 0))
        if when != self._preemptions:
            tries = 0
        if tries >= MAX_PRECONDITION_TRIES:
            return False
        self._pre_tries[act] = (self._preemptions, tries + 1)
        return True

    def _impossible(self, act: Term, pre: dict[Term, list[Term]] | None = None) -> list[Term]:
        """The preconditions of ``act`` that do not hold and that no ``GoalPlan`` can achieve.

        Of its first act, for a cascade.
        """
        while type(act) is App and act.functor == "cascade":  # (is_cascade, first: inline)
            act = act.args[0]
        if pre is None:
            conditions = [m for c in self._about("Precondition", act) for m in members(c)]
        else:
            conditions = pre.get(act, [])
        if not conditions:
            return []
        return [
            c for c in (conditions if len(conditions) == 1 else sorted(set(conditions), key=str))
            if not self._holds(c) and not self._about("GoalPlan", c)
        ]

    def _resume_level(self, act: Term, pre: dict[Term, list[Term]] | None = None) -> Term:
        """The act to resume at when ``act``'s situation is gone (Section 6, point 2).

        An act whose situation no longer holds (a precondition that cannot be achieved
        again, such as being near *that* UXO) is resumed at the nearest enclosing act whose
        preconditions can be achieved: the cascade it is the rest of, or the act whose plan
        or precondition it serves. The act itself when it can go on.
        """
        impossible = self._impossible(act, pre)
        if not impossible:
            return act
        candidate = self._resumable(act, act, pre)
        if candidate is None:
            return act
        head = act
        while is_cascade(head):
            head = first(head)
        if self.trace:
            self._trace(
                f"{head} cannot go on ({', '.join(map(str, impossible))} cannot be achieved): "
                f"resuming {candidate} instead"
            )
        self._log_act(
            head, Phase.ABORT, self._primitive_modality(head), "resumed at " + str(candidate)
        )
        return candidate

    def _resumable(
        self, given_up: Term, start: Term, pre: dict[Term, list[Term]] | None = None
    ) -> Term | None:
        """The nearest act enclosing ``start`` that can be resumed.

        ``start`` itself excluded when it is ``given_up``: a cascade or an act with a plan,
        whose preconditions can be achieved.
        """
        for candidate in self.prov.chain(start):
            if candidate is given_up or self._impossible(candidate, pre):
                continue
            if is_cascade(candidate) or self._about("ActPlan", candidate):
                self._tails.discard(candidate)
                return candidate
        return None

    def _resume_higher(self, head: Term, cascade: Term, k: K) -> bool:
        """``head`` was given up because its situation is gone.

        Schedule, with the continuation ``k`` of ``cascade``, the nearest enclosing act that
        can be resumed.
        """
        if head not in self._gone:
            return False
        self._gone.discard(head)
        candidate = self._resumable(head, cascade)
        if candidate is None:
            return False
        if not self._may_resume(candidate, head):
            return False
        self.stack.append(Item(candidate, [k]))
        return True

    def _may_resume(self, candidate: Term, head: Term) -> bool:
        """May ``candidate`` be resumed as ``head`` cannot go on?

        Resuming comes back to the same act when nothing was done in between (the acts
        before it are skipped, their goals holding, or the same act cannot go on again):
        after a few rounds without a primitive act started, it is given up.
        """
        starts, rounds = self._resumes.get(candidate, (-1, 0))
        rounds = rounds + 1 if starts == self.starts else 1
        self._resumes[candidate] = (self.starts, rounds)
        if rounds > MAX_RETRIES:
            self._warn(f"cannot go on with {candidate}: {head} cannot be performed",
                       "cannot-go-on", candidate, head)
            return False
        return True

    def _precondition_steps(self, act: Term, conditions: list[Term]) -> list[Term]:
        steps = []
        for c in sorted(set(conditions), key=str):
            if self._holds(c):
                continue
            plans = self._about("GoalPlan", c)
            step = self._choose(plans) if plans else app("achieve", c)
            if step not in steps:  # two preconditions that one plan achieves need it once
                steps.append(step)
        return steps

    def _preconditions_hold(self, act: Term) -> bool:
        return all(self._holds(c) for p in self._about("Precondition", act) for c in members(p))

    def _preconditions_met(self, act: Term, k: K) -> bool:
        found = self._about("Precondition", act)
        if not found:  # (most acts: none to check, nothing to sort)
            if self._pre_tries:
                self._pre_tries.pop(act, None)
            return True
        conditions = [m for c in found for m in members(c)]
        unmet = [c for c in sorted(set(conditions), key=str) if not self._holds(c)]
        if not unmet:
            self._pre_tries.pop(act, None)
            return True
        if self._impossible(act) and self._resume_level(act) is not act:
            # Its situation is gone: the cascade it is in resumes at a higher level.
            self._gone.add(act)
            k(False)
            return False
        if not self._try_preconditions(act):
            self._pre_tries.pop(act, None)
            self._warn(
                f"cannot perform {act}: its preconditions {', '.join(map(str, unmet))} "
                "were not achieved",
                "preconditions", act, *unmet,
            )
            k(False)
            return False
        steps = self._precondition_steps(act, unmet)
        if self.trace:
            self._trace(f"preconditions of {act} first: {', '.join(map(str, unmet))}")
        for step in steps:
            self.prov.set_purpose(step, Reason(How.PRECONDITION, act))
            self.prov.chosen_steps[step] = None
        whole = app("cascade", *steps, act)
        self.prov.set_purpose(whole, self.prov.reason_or_step(act))
        self.stack.append(Item(whole, [k]))
        return False
