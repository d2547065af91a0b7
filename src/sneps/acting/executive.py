"""The acting executive: SNeRE, with the paper's prioritized acting and interrupts.

The executive holds, as in Sections 3 to 5 of the paper:

- ``Σ`` (:attr:`Executive.stack`): the acts scheduled to be performed;
- ``Q`` (:attr:`Executive.queue`): the mental acts (``believe``, ``disbelieve``, ``adopt``,
  ``unadopt``), always emptied before anything on Σ is touched, and never prioritized;
- ``Π`` (:attr:`Executive.registers`): the on-going primitive acts, one in each modality
  register of the body.

It never blocks and never owns the clock. It reacts to events (an act performed from
outside, a percept, an act of the body ended, failed or was stopped) and answers with
requests to the body (start this act, stop that one). After every event it *drains* Q and
Σ (:meth:`Executive.drain`): it performs the mental acts of Q, then, while Σ is not empty,
replaces Σ by ``p-do-all(Σ ∪ Π)`` (prioritized forward inference, PFI) and carries that out.
There is no ``interrupt`` act: interrupts are this decision.

This module is the front: the events from outside. The rest is one concern to a module:
:mod:`.decision` (p-do-all and carrying it out), :mod:`.priority` (Definitions 4.1 to 4.4,
pure functions), :mod:`.control` (the control acts, cascade among them),
:mod:`.performing` (one act), :mod:`.preconditions` (goals, preconditions, resuming),
:mod:`.abandon` (abort and keep), :mod:`.policies` (and the mental acts),
:mod:`.provenance` (why each act is done), :mod:`.continuations`, :mod:`.compiled`
(compiled plans: answers kept until what they rest on changes), :mod:`.base` (the shared
state). ``docs/acting.md`` tells how they work together.
"""

from __future__ import annotations

import random
from collections import deque
from collections.abc import Callable, Iterable

from ..inference import Reasoner
from ..terms import App, Term, TermSet, app
from .abandon import _ABANDONED, _KEPT
from .ahead import Foresight, prepare
from .base import CONTROL, MAX_RETRIES, MAX_STEPS, MENTAL, NOW, Body, Emit, Phase
from .compiled import CompiledFrames, compiled_plans
from .continuations import Item, K, PlanLedger, Running
from .control import Control
from .decision import _PRIORITY_QUESTIONS, Decided
from .policies import Policy
from .preconditions import _ALL_PRECONDITIONS
from .provenance import COMMAND, Provenance, Why

PRUNE_SLACK = 64
"""Records of acts kept beyond twice those under way before they are pruned."""

__all__ = ["CONTROL", "K", "MAX_STEPS", "MENTAL", "Body", "Decided", "Executive", "Phase", "Why"]


class Executive(Control):
    """SNeRE's acting executive over a reasoner and (optionally) a body.

    ``emit`` receives the executive's records (dicts with ``type`` ``act``, ``decision``,
    ``say``, ``warning``, ``trace``); ``seed`` fixes every nondeterministic choice;
    ``max_steps`` bounds the acts performed in reaction to one event (one instant: no time
    passes), past which the act about to be performed is given up with a warning.
    ``compiled`` turns the executive's compiled shortcuts (:mod:`.compiled`) on or off; by
    default they are on unless the environment sets ``SNEPS_COMPILED=0``. They change
    nothing it does or records, only how fast.
    """

    def __init__(
        self,
        reasoner: Reasoner,
        body: Body | None = None,
        *,
        emit: Emit | None = None,
        seed: int = 0,
        trace: bool = False,
        max_steps: int = MAX_STEPS,
        compiled: bool | None = None,
    ) -> None:
        self.reasoner = reasoner
        self.kb = reasoner.kb
        self.body = body
        self.emit = emit if emit is not None else (lambda r: None)
        self.trace = trace
        self.rng = random.Random(seed)
        self.stack = []
        self.queue = deque()
        self.registers = {}
        self.waiting = {}
        self.attached = {}
        self.aliases = {}
        self.decisions = 0
        self.now = 0  # how many times *NOW has moved
        self.starts = 0  # primitive acts started so far
        self.aborted_task = False  # the agent has given up everything it was told to do
        self.max_steps = max_steps
        self.prov = Provenance()
        self._policies: dict[Term, Policy] = {}
        self._by_condition = {}
        self._fired = {}  # the instances of each quantified whendo fired, while adopted
        self._adopter = {}  # policy -> the adopt act that adopted it
        self._deferred = deque()
        self._draining = False
        self._pre_tries = {}  # act -> (preemptions, attempts then)
        self._preemptions = 0  # acts stopped or put off by a decision so far
        self._ifdo_tried = set()
        self._tails = set()  # cascade tails created as continuations
        self._aborting = set()
        self._resumes = {}  # act -> (starts, rounds then)
        self._pending = {}  # acts of a rest, waiting for their blockers
        self._retries = {}
        self._gone = set()  # acts given up because their situation is gone
        self._abandon_checked = -1
        self._abandon_now = (-1, set(), None)  # kb version -> abandoned acts (and from what)
        self._steps = 0  # acts performed since the executive began reacting to an event
        self._drains = 0  # the events reacted to so far (the instants)
        self._planning = {}  # acts whose plans began in this instant -> the instant then
        self._open = {}  # acts under way with a continuation to come
        self._prune_at = PRUNE_SLACK  # records past which the executive prunes them
        self._observers = []  # called with each decision (observe_decisions)
        self._descriptors = {}  # (frame, act) -> its question, the answers' token, the answers
        self._asked = {}  # question -> the reasoner's token, its answers
        self._held = {}  # proposition -> the reasoner's token, whether it holds
        self._awaiting = []  # acts whose plans are done, going on through their policies
        self._decisions = {}  # decide()'s arguments -> its decision (Deciding._decided)
        self.compiled = compiled_plans() if compiled is None else compiled
        self._policy_changes = 0
        self._ahead = (-1, -1)  # the rules' and policies' changes when last prepared (.ahead)
        self._ahead_done: set[Term] = set()  # the acts prepared for this version of the rules
        self._ledger = PlanLedger() if self.compiled else None
        # (.ahead: the questions foreseen between events)
        self._foresight = Foresight(reasoner) if self.compiled else None
        self._frames = CompiledFrames(reasoner) if self.compiled else None
        if self._frames is not None:
            # (Before the executive's own listeners: what they do may ask about acts.)
            self.kb.on_believe(self._frames.changed)
            self.kb.on_disbelieve(self._frames.changed)
        self.kb.on_believe(self._believed)
        self.kb.on_disbelieve(self._disbelieved)
        reasoner.on_wonder(self._wondered)  # ifdo when the agent wonders (issue 15)
        for p in list(self.kb.beliefs()):
            self._believed(p)

    # ------------------------------------------------------------------ the outside

    def perform(self, act: Term, k: K | None = None, settle: bool = True) -> None:
        """Schedule ``act`` (as ``perform`` does) and, unless told not to, drain Q and Σ."""
        if self.idle():
            self._pre_tries.clear()  # a new performance: its precondition tries start afresh
        self._abandon_checked = -1  # is it given up at once (a motor needs service)?
        self.prov.set_purpose(act, COMMAND)
        self._schedule(act, k if k is not None else (lambda ok: None))
        if settle:
            self.drain()

    def observe_decisions(self, observe: Callable[[Decided], None]) -> None:
        """Call ``observe`` with each decision among acts, as it is made (before it is carried out).

        What it decided over, its top acts and the acts it stops, with the priorities and
        the provenance that went into it (:class:`Decided`). For tests and tools; it changes
        nothing the executive does or records.
        """
        self._observers.append(observe)

    def attach(self, name: str, fn: Callable[[Term, Executive], None]) -> None:
        """Attach an instantaneous primitive act implemented in Python (no body needed)."""
        self.attached[name] = fn

    def ended(self, act: Term, phase: str, reason: str | None = None) -> None:
        """The body reports that an act it started ended, failed or was stopped.

        ``phase`` is ``end``, ``fail`` or ``stop``. Percepts should have been asserted
        before.
        """
        running = None
        for r in self.registers.values():  # (the first, as in _runnings: no list made)
            if r.act is act:
                running = r
                break
        if running is None:
            self._warn(f"the body reported {phase} of {act}, which is not on-going")
            return
        for m in [m for m, r in self.registers.items() if r is running]:
            del self.registers[m]
            if m != running.modality:
                self._free(m)
        self._move_now()
        if phase == Phase.STOP:
            if act in self._aborting:
                self._aborting.discard(act)
                self._log_act(act, Phase.ABORT, running.modality)
                self._believe(app("Aborted", act))
                running.done(False)
            else:
                self._log_act(act, Phase.STOP, running.modality)
        elif phase == Phase.FAIL:
            self._failed(running, reason)
        else:
            self._retries.pop(act, None)
            ok = self._finished(act)
            self._log_act(act, Phase.END, running.modality, achieved=ok)
            running.done(ok)
        self._free(running.modality)
        self.drain()

    def _failed(self, running: Running, reason: str | None) -> None:
        """A primitive act failed: believe it, then give it up, try it again, or fail."""
        act = running.act
        self.reasoner.tell(app("Failed", act), forward=True)
        targets = self._abandoned_now()
        if self._doomed(act, targets):
            # It failed as the agent gives it up (a motor that needs service): that is the
            # end of it, not a failure to react to.
            self._gave_up_commanded(act, targets)
            self._log_act(act, Phase.ABORT, running.modality, reason)
            self._believe(app("Aborted", act))
            running.done(False)
            return
        self._log_act(act, Phase.FAIL, running.modality, reason)
        tries = self._retries.get(act, 0)
        if tries < MAX_RETRIES and self._holds(app("Holds", app("retry", act), NOW)):
            # The knowledge says this failure is worth another try: the act is performed
            # again, after whatever its failure triggered (it is in Σ).
            self._retries[act] = tries + 1
            if self.trace:
                self._trace(f"{act} failed; trying it again ({tries + 1})")
            self.stack.append(Item(act, running.ks))
            return
        if tries >= MAX_RETRIES and self._holds(app("Holds", app("retry", act), NOW)):
            self._warn(f"{act} failed {tries + 1} times: giving it up", "failed-again", act)
        self._retries.pop(act, None)
        running.done(False)

    def perceive(
        self, beliefs: Iterable[Term] = (), retractions: Iterable[Term] = (), settle: bool = True
    ) -> None:
        """Percepts: withdraw what no longer holds, assert what now holds, then drain.

        Asserted with forward inference, so the policies they trigger schedule acts (PFI).
        """
        changed = False
        for p in retractions:
            if self.kb.is_hypothesis(p):
                self.reasoner.untell(p)
                changed = True
        for p in beliefs:
            if not self.kb.believes(p):
                changed = True
            self._believe(p)
        if changed:
            self._move_now()
        if settle:
            self.drain()

    def idle(self) -> bool:
        """Nothing scheduled, queued or on-going."""
        return (
            not self.stack
            and not self.queue
            and not self.registers
            and not any(self.waiting.values())
        )

    def ongoing(self) -> list[Term]:
        """Π: the acts in the modality registers."""
        return [r.act for r in self._runnings()]

    # ------------------------------------------------------------------ draining

    def drain(self) -> None:
        """Perform what Q holds, then decide and start what Σ holds, until both are empty.

        The executive's reaction to an event; then what is recorded of the acts that are
        over is forgotten. Called again while draining, it returns at once.
        """
        if self._draining:
            return
        self._draining = True
        self._steps = 0
        self._drains += 1
        self._planning.clear()
        try:
            while True:
                if self._deferred:
                    self._deferred.popleft()()
                    continue
                if self.queue:
                    act, k = self.queue.popleft()
                    self._mental(act)
                    if k is not None:
                        k(True)
                    continue
                if self.kb.version != self._abandon_checked:
                    self._abandon_checked = self.kb.version
                    self._abandon()
                    continue
                if self.stack:
                    self._decide()
                    continue
                if self._awaiting and self._awaited_over():
                    continue
                break
            self._prune()
            frames = self._frames
            if frames is not None and (frames.rule_changes, self._policy_changes) != self._ahead:
                self._prepare(frames)
            if self._foresight is not None:
                self._foresight.foresee()
        finally:
            self._draining = False

    def _prepare(self, frames: CompiledFrames) -> None:
        """Prepare the questions of the next decisions ahead of need (:mod:`.ahead`).

        When the rules or the policies changed since they were last prepared.
        """
        now = (frames.rule_changes, self._policy_changes)
        questions: tuple[Term, ...] = ()
        if now[0] != self._ahead[0]:
            self._ahead_done.clear()
            questions = (_ALL_PRECONDITIONS, *(q for _, q in _PRIORITY_QUESTIONS), _ABANDONED,
                         _KEPT)
        self._ahead = now
        prepare(self.reasoner, questions, [p.act for p in self._policies.values()],
                self._ahead_done, self._foresight)

    settle = drain
    _drain = drain
    """The old name of :meth:`drain` (``sneps.session`` and ``uxo`` call it)."""

    def _live(self) -> set[Term]:
        """The acts under way, what they are done for, and the acts they are made of.

        Under way: on-going, scheduled, waiting for their turn or their modality, with a
        continuation to come, or the adopters of the policies in force.
        """
        roots = [r.act for r in self._runnings()]
        roots.extend(it.act for it in self.stack)
        roots.extend(act for act, _ in self.queue)
        roots.extend(it.act for it in self._pending.values())
        roots.extend(it.act for queue in self.waiting.values() for it in queue)
        roots.extend(a for p, a in self._adopter.items() if p in self._policies)
        roots.extend(self._open)
        roots.extend(a for a, _ in self._awaiting)
        live: set[Term] = set()
        while roots:
            act = roots.pop()
            if act in live:
                continue
            live.add(act)
            roots.extend(self.prov.chain(act))
            if isinstance(act, App):
                roots.extend(act.args)
            elif isinstance(act, TermSet):
                roots.extend(act.items)
        return live

    def _prune(self) -> None:
        """Forget what is recorded of the acts that are over (all but :meth:`_live`).

        Done once the records have doubled since they were last pruned: memory stays
        within a constant factor of what the acts under way need, and the work of pruning
        within a constant factor of the work of recording.
        """
        if len(self.prov.purpose) + len(self._retries) <= self._prune_at:
            return
        live = self._live()
        self.prov.prune(live)
        self._adopter = {p: a for p, a in self._adopter.items() if p in self._policies}
        self._retries = {a: v for a, v in self._retries.items() if a in live}
        self._tails &= live
        self._gone &= live
        self._ifdo_tried &= live
        # Counts that a later round would start afresh anyway are dropped.
        self._resumes = {a: v for a, v in self._resumes.items() if v[0] == self.starts}
        self._pre_tries = {a: v for a, v in self._pre_tries.items() if v[0] == self._preemptions}
        self._prune_at = 2 * (len(self.prov.purpose) + len(self._retries)) + PRUNE_SLACK

    # ------------------------------------------------------------------ why

    def remembered(self) -> set[Term]:
        """The acts the executive keeps records of: those under way, and what they are for.

        The records of an act (what it is done for, the priorities that put it first...)
        are forgotten once it is over.
        """
        return {*self.prov.acts(), *self._retries, *self._tails, *self._gone, *self._ifdo_tried,
                *self._open}

    def why(self, act: Term) -> Why | None:
        """Why ``act`` is being done, or None when it is not (over, or not begun).

        What it is for (the act whose plan or precondition it serves, or the policy and
        belief that scheduled it, or a command), the priorities that put it first and still
        hold, and the beliefs those priorities rest on (:meth:`Provenance.why`).
        """
        if not self.prov.knows(act) or not self._underway(act):
            return None
        return self.prov.why(act, self._holds, self.kb)

    def _underway(self, act: Term) -> bool:
        """Is ``act`` being done?

        A primitive act of the body when it is on-going (going to the field to search is
        not searching yet); any other act when an act on-going or scheduled is done for it
        (clearing the field, while going to the field).
        """
        running = [r.act for r in self._runnings()]
        if self._primitive_modality(act) is not None:
            return act in running
        acts = running + [it.act for it in self.stack]
        acts.extend(it.act for it in self._pending.values())
        acts.extend(it.act for queue in self.waiting.values() for it in queue)
        return any(act in self.prov.chain(a) for a in acts)

    def done_for(self, act: Term) -> list[Term]:
        """``act`` and every act it is done for, up to the command it serves.

        The cascade, the plan, the policy's adopter...
        """
        return self.prov.chain(act)
