"""Performing one act: primitive (on a modality of the body), attached, planned, or control.

Also what happens when a primitive act starts and when an act is over (its effects, its
goal), and the modalities' queues.
"""

from __future__ import annotations

from collections import deque

from ..errors import ActingError
from ..terms import App, Constant, Term, TermSet, app, members
from .base import CONTROL, Phase
from .continuations import CascadeEnd, Item, K, Planned, Running, frame_key, loop_frames
from .decision import Deciding
from .provenance import How, Reason

__all__ = ["Performing"]


class Performing(Deciding):
    """Performing the act chosen."""

    def _perform(self, act: Term, k: K) -> None:
        """Perform one act now (it has been chosen)."""
        self._steps += 1
        if self._steps > self.max_steps:
            self._steps = 0
            self._warn(
                f"gave up {act}: {self.max_steps} acts were performed in one instant, with no "
                "time passing (a plan that performs itself without end?)", "no-progress", act
            )
            k(False)
            return
        if self._is_mental(act):
            self.queue.append((act, k))
            return
        if self._stale_step(act):
            # A step planned to achieve a precondition by a plan that no longer achieves it
            # (it rested on a belief since withdrawn: the station that was nearest then):
            # it is passed over, and the act it served plans its preconditions again.
            self._trace(f"skipping {act}: it no longer achieves the preconditions it was for")
            k(True)
            return
        if isinstance(act, TermSet):
            self._perform(app("do-all", act), k)
            return
        if self._given_up_now(act, k):
            return
        f = (
            act.functor
            if isinstance(act, App)
            else (act.name if isinstance(act, Constant) else None)
        )
        if f is None:
            self._warn(f"cannot perform {act}: not an act")
            k(False)
            return
        args = act.args if isinstance(act, App) else ()
        if self.aliases:
            f = self.aliases.get(f, f)
        if f in CONTROL and not self._primitive_modality(act):
            # A control act (say included) has preconditions and effects like any act.
            if not self._preconditions_met(act, k):
                return
            effects = self._about("Effect", act)
            if effects:
                k = self._believing(effects, k)
            self._perform_control(f, act, args, k)
            return
        if not self._preconditions_met(act, k):
            return
        modality = self._primitive_modality(act)
        if modality is not None:
            self._start(act, modality, k)
            return
        if f in self.attached:
            self._move_now()
            self._log_act(act, Phase.START, None)
            try:
                self.attached[f](act, self)
            except ActingError as err:
                self._warn(err.message)
                self._log_act(act, Phase.FAIL, None, err.message)
                k(False)
                return
            self._log_act(act, Phase.END, None)
            k(self._finished(act))
            return
        self._perform_by_plan(act, k)

    def _perform_by_plan(self, act: Term, k: K) -> None:
        """Perform ``act`` by one of its plans (chosen when there are several)."""
        plans = self._about("ActPlan", act)
        if not plans:
            self._warn(f"cannot perform {act}: it is not a primitive act and has no ActPlan",
                       "no-plan", act)
            k(False)
            return
        if self._planning.get(act) == self._instant() and self._done_for_itself(act):
            # Its plan performs it again with nothing changed: the same plan would be
            # chosen again and again (ActPlan(A, snsequence(A, A))).
            self._no_progress(act, "its plan performs it again")
            k(False)
            return
        self._planning[act] = self._instant()
        plan = self._choose(plans)
        if self.trace:  # (no text rendered for no one)
            self._trace(f"plan for {act}: {plan}")
        # An act performed as the last act of its own plan (a loop: ActPlan(A,
        # snsequence(say(x), A)) or ActPlan(A, cascade(say(x), A))) is finished when its
        # plan is: the one continuation serves every round, so the loop runs in constant
        # memory.
        planned = self._loop_continuation(act, k) or Planned(
            self._finished, act, k, self._awaits_policies, self._ledger
        )
        self.prov.set_purpose(plan, Reason(How.PLAN, act))
        self._schedule(plan, planned)

    def _loop_continuation(self, act: Term, k: K) -> Planned | None:
        """The continuation of ``act`` done by its plan, at the end of ``k``, if it can serve.

        That continuation is already waiting; None when there is none or it cannot serve
        this round too. Reached through continuations that only pass their result on, it
        serves at once. Reached through the ends of cascades, ``complete(c)`` believed and
        other plans done, it serves when the round before ended the same way: doing those
        a second time, after the same work, changes nothing, so this round's are dropped
        (the cascades they end are no longer held by them).
        """
        if self._ledger is not None and self._ledger.none_waiting(act):
            return None  # (no such continuation waits anywhere: the walk would find none)
        first, frames = loop_frames(k, act)
        if first is None:
            return None
        if frames:
            second, before = loop_frames(first.k, act)
            if second is None or [frame_key(f) for f in frames] != [frame_key(f) for f in before]:
                return None
            for f in frames:
                if isinstance(f, CascadeEnd):
                    self._release(f.cascade)
        return first

    def _believing(self, effects: list[Term], k: K) -> K:
        """``k``, once the ``effects`` are believed when the act succeeded."""

        def done(ok: bool) -> None:
            if ok:
                for e in effects:
                    for m in members(e):
                        self._believe(m)
            k(ok)

        return done

    def _start(self, act: Term, modality: str, k: K) -> None:
        busy = self.registers.get(modality)
        if busy is not None and busy.act is act and not busy.stopping:
            busy.ks.append(k)
            return
        assert self.body is not None
        # An act may also need other modalities to be still (an arm works only while the
        # base does not move): it waits for the first one that is busy.
        needed = self._modalities_needed(act, modality)
        taken = next((m for m in needed if m in self.registers), None)
        if taken is not None:
            self.waiting.setdefault(taken, deque()).append(Item(act, [k]))
            return
        self._untell(app("Failed", act))
        self._untell(app("complete", act))
        running = Running(act, [k], modality)
        self.starts += 1
        for m in needed:
            self.registers[m] = running
        self._move_now()
        self._log_act(act, Phase.START, modality)
        self.body.start(act)

    def _free(self, modality: str) -> None:
        """A modality is free again.

        What waited for it is scheduled on Σ, so that it is prioritized against what is
        going on now before it starts.
        """
        queue = self.waiting.pop(modality, None)
        while queue:
            self.stack.append(queue.popleft())

    def _finished(self, act: Term) -> bool:
        """The act has ended: believe its effects, then say whether its goal holds."""
        for e in self._about("Effect", act):
            for m in members(e):
                self._believe(m)
        goal = self.goal_of(act)
        if goal is None:
            self.queue.append((app("believe", app("complete", act)), None))
            return True
        ok = self._holds(goal)
        if not ok and self.trace:
            self._trace(f"{act} ended without its goal {goal}")
        return ok
