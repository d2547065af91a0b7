"""The acting executive: SNeRE, with the paper's prioritized acting and interrupts.

The executive holds, as in Sections 3 to 5 of the paper:

- ``Σ`` (:attr:`Executive.stack`): the acts scheduled to be performed;
- ``Q`` (:attr:`Executive.queue`): the mental acts (``believe``, ``disbelieve``, ``adopt``,
  ``unadopt``), always emptied before anything on Σ is touched, and never prioritized;
- ``Π`` (:attr:`Executive.registers`): the on-going primitive acts, one in each modality
  register of the body.

It never blocks and never owns the clock. It reacts to events (an act performed from
outside, a percept, an act of the body ended, failed or was stopped) and answers with
requests to the body (start this act, stop that one). After every event it *settles*:
it performs the mental acts of Q, then, while Σ is not empty, replaces Σ by
``p-do-all(Σ ∪ Π)`` (prioritized forward inference, PFI) and carries that out:

1. expand the set (Definition 4.4) and deduce the priorities holding at ``NOW`` with one
   query, ``Holds(p-higher(?a, ?b), NOW)``;
2. split it into the top acts and the rest (Definitions 4.1 to 4.3);
3. stop the on-going acts that fell in the rest, start the top acts that are not already
   on-going, and when every top act (those left running included) is over, schedule the
   rest on Σ again: so a stopped act is performed again later (it *resumes*).

There is no ``interrupt`` act: interrupts are this decision, made whenever something new
is scheduled while something else is going on.

**Completion.** Each act is performed with a continuation that is called once with
whether the act succeeded. An act whose goal is known (``Goal(a, p)`` is believed or
derivable) succeeds when ``p`` is believed when it ends, and is skipped in a cascade when
``p`` already holds; an act with no known goal succeeds when it ends. ``cascade(a1, ...)``
schedules its tail on Σ only once it believes ``a1`` succeeded; at its end the mental act
``believe(complete(c))`` goes to Q. A failed primitive act makes ``Failed(a)`` believed
(with forward inference, so policies and priorities can react to it) and fails the acts
that contain it.
"""

from __future__ import annotations

import functools
import random
import threading
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, Protocol

from ..errors import ActingError
from ..inference import Reasoner, match
from ..kb import literal_key as _key
from ..terms import (
    All,
    App,
    Constant,
    Not,
    Term,
    TermSet,
    Variable,
    app,
    complement,
    is_rule,
    members,
    neg,
    substitute,
    sym,
    tset,
    var,
    variables,
)
from .priority import ANYTHING, Decision, decide, expand, first, heads_of, is_cascade, tail

__all__ = ["Body", "Executive", "MENTAL", "CONTROL", "K", "Why"]

K = Callable[[bool], None]
Emit = Callable[[dict[str, Any]], None]

MENTAL = frozenset({"believe", "disbelieve", "adopt", "unadopt"})
CONTROL = frozenset(
    {
        "cascade", "snsequence", "do-all", "do-one", "p-do-all", "snif", "sniterate",
        "withall", "withsome", "achieve", "say",
    }
)
POLICIES = frozenset({"whendo", "wheneverdo", "ifdo"})
NOW = sym("NOW")
STAR_NOW = sym("*NOW")
MAX_PRECONDITION_TRIES = 3
MAX_RETRIES = 3
MAX_STEPS = 100_000
"""The default bound on the acts performed in one instant (see :class:`Executive`)."""
EVERYTHING = sym("everything")
_X = var("?x")
_ABANDONED = app("Holds", app("abandon", var("?a")), NOW)  # the question of abandonment
_KEPT = app("Holds", app("keep", var("?a")), NOW)  # acts no giving up may take


class Body(Protocol):
    """The perceptuo-motor level, as the executive sees it.

    ``modality_of`` says whether an act is one of the body's primitive acts, and on which
    modality it runs (None: not the body's). ``start`` begins it; ``stop`` asks for it to be
    stopped. The body later calls :meth:`Executive.ended` exactly once for each start, with
    ``"end"``, ``"fail"`` or ``"stop"``, after asserting what it perceived meanwhile.

    A body may also have ``also_uses(act) -> tuple[str, ...]``: the other modalities an act
    needs to be free (an arm that works only while the base stands still)."""

    def modality_of(self, act: Term) -> str | None: ...

    def start(self, act: Term) -> None: ...

    def stop(self, act: Term) -> None: ...


class _Trampoline(threading.local):
    queue: deque[tuple[K, bool]] | None = None


_TRAMPOLINE = _Trampoline()


def _call(k: K, ok: bool) -> None:
    """Call a continuation. Continuations call continuations (an act done is its plan done,
    which is its caller's step done...): they are run one after the other from a queue, so
    that a deep recursion of plans never overflows Python's stack."""
    queue = _TRAMPOLINE.queue
    if queue is not None:
        queue.append((k, ok))
        return
    queue = _TRAMPOLINE.queue = deque([(k, ok)])
    try:
        while queue:
            f, value = queue.popleft()
            f(value)
    finally:
        _TRAMPOLINE.queue = None


@dataclass(eq=False)
class _Item:
    """An act scheduled on Σ with the continuations waiting for it."""

    act: Term
    ks: list[K]

    def done(self, ok: bool) -> None:
        for k in self.ks:
            _call(k, ok)


@dataclass(eq=False)
class _Running(_Item):
    """An on-going primitive act in a modality register (with the continuations waiting for
    it, as an :class:`_Item`)."""

    modality: str = ""
    stopping: bool = False


@dataclass(eq=False)
class _Join:
    """Calls ``then`` once ``expected`` acts have arrived (successfully or not)."""

    expected: int
    then: Callable[[list[bool]], None]
    results: list[bool] = field(default_factory=list)

    def arrive(self, ok: bool) -> None:
        self.results.append(ok)
        if len(self.results) == self.expected:
            self.then(self.results)


@dataclass(eq=False)
class _Policy:
    term: Term
    kind: str  # whendo | wheneverdo | ifdo
    condition: Term
    act: Term
    vars: tuple[Variable, ...] = ()


@dataclass(frozen=True)
class Why:
    """Why an act is done (see :meth:`Executive.why`)."""

    act: Term
    purpose: Term | None
    how: str  # command | policy | plan | precondition
    trigger: Term | None
    priorities: tuple[Term, ...]
    situation: tuple[Term, ...]


@dataclass(eq=False)
class _Planned:
    """The continuation of an act performed by its plan: once the plan is done, the act is
    finished (its effects believed, its goal checked) and ``k`` is told."""

    executive: Executive
    act: Term
    k: K

    def __call__(self, ok: bool) -> None:
        if ok:
            ok = self.executive._finished(self.act)
        self.k(ok)


def _through(k: K) -> K:
    """``k`` seen through the continuations that only pass their result on (an act of Σ
    with one continuation waiting for it)."""
    while getattr(k, "__func__", None) is _Item.done:
        item = k.__self__  # type: ignore[attr-defined]
        if len(item.ks) != 1:
            break
        k = item.ks[0]
    return k


def _join_all(n: int, k: K) -> _Join:
    return _Join(n, lambda results: k(all(results)))


class Executive:
    """SNeRE's acting executive over a reasoner and (optionally) a body.

    ``emit`` receives the executive's records (dicts with ``type`` ``act``, ``decision``,
    ``say``, ``warning``, ``trace``); ``clock`` gives the simulated time for them;
    ``seed`` fixes every nondeterministic choice."""

    def __init__(
        self,
        reasoner: Reasoner,
        body: Body | None = None,
        *,
        emit: Emit | None = None,
        seed: int = 0,
        trace: bool = False,
        max_steps: int = MAX_STEPS,
    ) -> None:
        self.reasoner = reasoner
        self.kb = reasoner.kb
        self.body = body
        self.emit: Emit = emit if emit is not None else (lambda r: None)
        self.trace = trace
        self.rng = random.Random(seed)
        self.stack: list[_Item] = []
        self.queue: deque[tuple[Term, K | None]] = deque()
        self.registers: dict[str, _Running] = {}
        self.waiting: dict[str, deque[_Item]] = {}
        self.attached: dict[str, Callable[[Term, Executive], None]] = {}
        self.decisions = 0
        self.now = 0  # how many times *NOW has moved
        self._policies: dict[Term, _Policy] = {}
        self._by_condition: dict[tuple[bool, str, int], list[_Policy]] = {}
        self._deferred: deque[Callable[[], None]] = deque()
        self._settling = False
        self._pre_tries: dict[Term, tuple[int, int]] = {}  # act -> (preemptions, attempts then)
        self._preemptions = 0  # acts stopped by a higher priority so far
        self._ifdo_tried: set[Term] = set()
        self._tails: set[Term] = set()  # cascade tails created as continuations
        # For why(): what each act is for (how, the act it serves, the belief that triggered
        # it), and the priorities that put it on top of its last decision.
        self._purpose: dict[Term, tuple[str, Term | None, Term | None]] = {}
        self._won: dict[Term, list[Term]] = {}
        self._aborting: set[Term] = set()
        self._aliases: dict[Term, Term] = {}  # act expanded for its preconditions -> the act
        self._chosen_steps: dict[Term, None] = {}  # plans chosen to achieve a precondition
        self._adopter: dict[Term, Term] = {}  # policy -> the adopt act that adopted it
        self._root: dict[Term, Term] = {}  # a cascade's tail -> the cascade it is the rest of
        # The instances of each quantified whendo that have fired (while it is adopted).
        self._fired: dict[Term, set[frozenset[tuple[Variable, Term]]]] = {}
        self._resumes: dict[Term, tuple[int, int]] = {}  # act -> (starts, rounds then)
        self.starts = 0  # primitive acts started so far
        self._pending: dict[int, _Item] = {}  # acts of a rest, waiting for their blockers
        self._retries: dict[Term, int] = {}
        self._gone: set[Term] = set()  # acts given up because their situation is gone
        self._abandon_checked = -1
        self._abandon_now: tuple[int, set[Term]] = (-1, set())  # kb version -> abandoned acts
        self.aborted_task = False  # the agent has given up everything it was told to do
        self.max_steps = max_steps
        self._steps = 0  # acts performed since the executive began reacting to an event
        self._open: dict[Term, int] = {}  # acts under way with a continuation to come
        self.kb.on_believe(self._believed)
        self.kb.on_disbelieve(self._disbelieved)
        for p in list(self.kb.beliefs()):
            self._believed(p)

    # ------------------------------------------------------------------ the outside

    def perform(self, act: Term, k: K | None = None, settle: bool = True) -> None:
        """Schedule ``act`` (as ``perform`` does) and, unless told not to, settle."""
        if self.idle():
            self._pre_tries.clear()  # a new performance: its precondition tries start afresh
        self._abandon_checked = -1  # is it given up at once (a motor needs service)?
        self._set_purpose(act, ("command", None, None))
        self._schedule(act, k if k is not None else (lambda ok: None))
        if settle:
            self.settle()

    def attach(self, name: str, fn: Callable[[Term, Executive], None]) -> None:
        """Attach an instantaneous primitive act implemented in Python (no body needed)."""
        self.attached[name] = fn

    def ended(self, act: Term, phase: str, reason: str | None = None) -> None:
        """The body reports that an act it started ended (``end``), failed (``fail``) or
        was stopped (``stop``). Percepts should have been asserted before."""
        running = None
        for r in self._runnings():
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
        if phase == "stop":
            if act in self._aborting:
                self._aborting.discard(act)
                self._log_act(act, "abort", running.modality)
                self._believe(app("Aborted", act))
                running.done(False)
            else:
                self._log_act(act, "stop", running.modality)
        elif phase == "fail":
            self.reasoner.tell(app("Failed", act), forward=True)
            targets = self._abandoned_now()
            if self._doomed(act, targets):
                self._gave_up_commanded(act, targets)
                # It failed as the agent gives it up (a motor that needs service): that is
                # the end of it, not a failure to react to.
                self._log_act(act, "abort", running.modality, reason)
                self._believe(app("Aborted", act))
                running.done(False)
                self._free(running.modality)
                self.settle()
                return
            self._log_act(act, "fail", running.modality, reason)
            tries = self._retries.get(act, 0)
            if tries < MAX_RETRIES and self._holds(app("Holds", app("retry", act), NOW)):
                # The knowledge says this failure is worth another try: the act is
                # performed again, after whatever its failure triggered (it is in Σ).
                self._retries[act] = tries + 1
                self._trace(f"{act} failed; trying it again ({tries + 1})")
                self.stack.append(_Item(act, running.ks))
            else:
                if tries >= MAX_RETRIES and self._holds(app("Holds", app("retry", act), NOW)):
                    self._warn(f"{act} failed {tries + 1} times: giving it up")
                self._retries.pop(act, None)
                running.done(False)
        else:
            self._retries.pop(act, None)
            ok = self._finished(act)
            self._log_act(act, "end", running.modality, achieved=ok)
            running.done(ok)
        self._free(running.modality)
        self.settle()

    def perceive(
        self, beliefs: Iterable[Term] = (), retractions: Iterable[Term] = (), settle: bool = True
    ) -> None:
        """Percepts: withdraw what no longer holds, assert what now holds with forward
        inference (so the policies they trigger schedule acts), then settle (PFI)."""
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
            self.settle()

    def idle(self) -> bool:
        """Nothing scheduled, queued or on-going."""
        return not self.stack and not self.queue and not self.registers and not any(self.waiting.values())

    def ongoing(self) -> list[Term]:
        """Π: the acts in the modality registers."""
        return [r.act for r in self._runnings()]

    def _runnings(self) -> list[_Running]:
        """The on-going acts, each once (an act may hold several modalities)."""
        return list({id(r): r for r in self.registers.values()}.values())

    # ------------------------------------------------------------------ settling

    def settle(self) -> None:
        """Perform what Q holds, then decide and start what Σ holds, until both are empty."""
        if self._settling:
            return
        self._settling = True
        self._steps = 0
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
                break
            self._prune()
        finally:
            self._settling = False

    def _prune(self) -> None:
        """Forget what is recorded about acts that are over: the records of the acts under
        way (on-going, waiting for their turn or their modality), of the adopters of the
        policies in force, and of every act these are done for, are kept."""
        live: set[Term] = set()
        roots = [r.act for r in self._runnings()]
        roots.extend(it.act for it in self.stack)
        roots.extend(act for act, _ in self.queue)
        roots.extend(it.act for it in self._pending.values())
        roots.extend(it.act for queue in self.waiting.values() for it in queue)
        roots.extend(a for p, a in self._adopter.items() if p in self._policies)
        roots.extend(self._open)
        todo = list(roots)
        while todo:  # the acts done for them, and the acts they are made of
            act = todo.pop()
            if act in live:
                continue
            live.add(act)
            todo.extend(self._chain(act))
            if isinstance(act, App):
                todo.extend(act.args)
            elif isinstance(act, TermSet):
                todo.extend(act.items)
        for a in list(self._purpose):
            if a not in live:
                del self._purpose[a]
        self._won = {a: v for a, v in self._won.items() if a in live}
        self._aliases = {a: v for a, v in self._aliases.items() if a in live}
        self._root = {a: v for a, v in self._root.items() if a in live}
        self._chosen_steps = {a: v for a, v in self._chosen_steps.items() if a in live}
        self._adopter = {p: a for p, a in self._adopter.items() if p in self._policies}
        self._retries = {a: v for a, v in self._retries.items() if a in live}
        self._tails &= live
        self._gone &= live
        self._ifdo_tried &= live
        # Counts that a later round would start afresh anyway are dropped.
        self._resumes = {a: v for a, v in self._resumes.items() if v[0] == self.starts}
        self._pre_tries = {a: v for a, v in self._pre_tries.items() if v[0] == self._preemptions}

    def _schedule(self, act: Term, k: K) -> None:
        if self._is_mental(act):
            self.queue.append((act, k))
        else:
            self.stack.append(_Item(act, [k]))

    def _decide(self) -> None:
        items = self.stack
        self.stack = []
        merged: dict[Term, _Item] = {}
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

    def _p_do_all(self, items: list[_Item], ongoing: list[_Running]) -> None:
        """The revised p-do-all of Section 4.2 over ``items ∪ Π``."""
        pool: dict[Term, _Item] = {}

        def add(act: Term, k: K | None) -> None:
            it = pool.get(act)
            if it is None:
                it = pool[act] = _Item(act, [])
            if k is not None:
                it.ks.append(k)

        for it in items:
            acts = expand([it.act])
            if len(acts) == 1 and acts[0] is it.act:
                add(it.act, it.done)
                continue
            join = _join_all(len(acts), it.done)
            for a in acts:
                add(a, join.arrive)
        pool = self._achieving_preconditions(pool)
        self._give_up_first_acts(pool)
        running_by_act = {r.act: r for r in ongoing}
        for r in ongoing:
            add(r.act, None)
        aliases = {a: self._stands_for(a) for a in pool}
        aliases = {a: chain for a, chain in aliases.items() if chain}
        higher = self._priorities([*pool, *(o for chain in aliases.values() for o in chain)])
        higher = higher + self._ready_first(list(pool), aliases, higher)
        d = decide(expand(pool), higher, aliases)
        self.decisions += 1
        if d.cycles:
            for group in d.cycles:
                names = ", ".join(str(a) for a in group)
                self._warn(f"priority cycle among {names}: treated as equal for this decision")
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
        self._note_priorities(d, higher, aliases)
        self._carry_out(d, pool, running_by_act)

    def _ready_first(
        self, acts: list[Term], aliases: dict[Term, tuple[Term, ...]], higher: list[tuple[Term, Term]]
    ) -> list[tuple[Term, Term]]:
        """Among acts that no priority ranks, one that can be done here and now goes before
        one that must first go and achieve a precondition of another act with a modality
        the first one needs: otherwise each undoes what the other needs (the robot drives
        off to search before it drops the UXO it brought, then back to drop, and so on).
        Priorities of this decision only, beyond the paper."""
        if self.body is None:
            return []
        ready: list[tuple[Term, set[str]]] = []
        achieving: list[tuple[Term, str]] = []
        for a in acts:
            # The act it starts with, and whether that is done to achieve a precondition:
            # the head itself, or any cascade it is the first act of (a cascade just made
            # to achieve a precondition has not been begun: its steps know nothing yet).
            head = a
            serves = self._serves_precondition(head)
            while is_cascade(head):
                head = first(head)
                serves = serves or self._serves_precondition(head)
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
        if out:
            self._trace("ready first: " + ", ".join(f"{a} > {b}" for a, b in out))
        return out

    def _serves_precondition(self, act: Term) -> bool:
        """Is ``act`` done to achieve a precondition of another act (up its cascades)?"""
        seen: set[Term] = set()
        cur: Term | None = act
        while cur is not None and cur not in seen:
            seen.add(cur)
            reason = self._purpose.get(cur)
            if reason is None or reason[0] in ("command", "policy", "plan"):
                return False
            if reason[0] == "precondition":
                return True
            cur = reason[1]
        return False

    def _stands_for(self, act: Term) -> tuple[Term, ...]:
        """The acts ``act`` is done for, which it is compared as too: the act it was
        expanded from to achieve its preconditions, and, up through the cascades it is in,
        the acts whose preconditions or plans it serves."""
        out: list[Term] = []
        seen: set[Term] = set()
        cur: Term | None = act
        while cur is not None and cur not in seen:
            seen.add(cur)
            original = self._aliases.get(cur)
            if original is not None and original not in out:
                out.append(original)
            reason = self._purpose.get(cur)
            if reason is None or reason[0] in ("command", "policy"):
                break
            kind, parent, _ = reason
            if kind in ("precondition", "plan") and parent is not None and parent not in out:
                out.append(parent)
            cur = parent
        return tuple(out)

    def _achieving_preconditions(self, pool: dict[Term, _Item]) -> dict[Term, _Item]:
        """Each act (or first act of a cascade) whose preconditions do not hold is replaced
        by what it will do: ``cascade(plan for each precondition..., act)`` (the paper's c2
        of Section 5), and compared both as that and as the act it stands for (returned as
        aliases). One query finds every precondition of this decision."""
        pre: dict[Term, list[Term]] = {}
        for answer in self.reasoner.ask(app("Precondition", var("?a"), var("?c"))):
            if isinstance(answer, App):
                pre.setdefault(answer.args[0], []).extend(members(answer.args[1]))
        if not pre:
            return pool
        out: dict[Term, _Item] = {}
        for act, item in pool.items():
            restart = self._resume_level(act, pre)
            if restart is not act:
                if not self._may_resume(restart, act):
                    self._deferred.append(functools.partial(item.done, False))
                    continue
                item = _Item(restart, item.ks)
                act = restart
            new = self._expand_preconditions(act, pre)
            if new is not act:
                self._trace(f"preconditions of {act} first: {new}")
                item = _Item(new, item.ks)
                # It keeps standing for what it was expanded from (also in later decisions).
                self._aliases[new] = self._aliases.get(act, act)
                if act in self._purpose:
                    self._set_purpose(new, self._purpose[act])
            if new in out:
                out[new].ks.extend(item.ks)
            else:
                out[new] = item
        return out

    def _note_priorities(
        self, d: Decision, higher: list[tuple[Term, Term]], aliases: dict[Term, tuple[Term, ...]]
    ) -> None:
        """Remember, for each act that came out on top, the priorities that put it above
        the others of the decision (for :meth:`why`)."""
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
                    beaten.setdefault(a, set()).add(app("Holds", app("p-higher", x, y), NOW))
        for a, props in beaten.items():
            keys = [a] + ([first(a)] if is_cascade(a) else []) + list(aliases.get(a, ()))
            for key in keys:
                self._won[key] = sorted(props, key=str)

    def why(self, act: Term) -> Why | None:
        """Why ``act`` is being done: what it is for (the act whose plan or precondition it
        serves, or the policy and belief that scheduled it, or a command), the priorities
        that put it first and still hold, and the beliefs those priorities rest on. The
        belief that set off the policy performing it is given even when it no longer holds,
        unless the act is done for another. None when the act is not known to the
        executive."""
        if act not in self._purpose and act not in self._won:
            return None
        if not self._underway(act):
            return None  # over, or not begun: it is not being done
        how, purpose, trigger = "command", None, None
        priorities: list[Term] = list(self._won.get(act, ()))
        seen: set[Term] = set()
        cur: Term | None = act
        while cur is not None and cur not in seen:
            seen.add(cur)
            reason = self._purpose.get(cur)
            priorities.extend(p for p in self._won.get(cur, ()) if p not in priorities)
            if reason is None:
                break
            kind, parent, trig = reason
            if kind == "command":
                break
            if kind == "policy":
                if trigger is None:
                    trigger = trig
                    if purpose is None:
                        how = "policy"
                cur = parent  # the act that adopted the policy, if any
                continue
            if kind in ("precondition", "plan") and purpose is None:
                how, purpose = kind, parent
            cur = parent
        if purpose is not None:
            priorities.extend(p for p in self._won.get(purpose, ()) if p not in priorities)
        # A priority that put the act first once, and no longer holds (dropping comes before
        # recharging only at the drop-off zone), is no reason now.
        priorities = [p for p in priorities if self._holds(p)]
        situation: list[Term] = []
        for p in priorities:
            for h in sorted(self.kb.support(p), key=str):
                if h is not p and not is_rule(h) and h not in situation:
                    situation.append(h)
        # What set off the policy that performs it is given even when it no longer holds
        # (the battery was low: said in the past), unless the act is a step done for
        # another (its purpose says why; that the cycle began empty-handed is no reason to
        # go to the drop-off zone).
        if trigger is not None and purpose is not None and not self.kb.believes(trigger):
            trigger = None
        if trigger is not None and trigger not in situation:
            situation.insert(0, trigger)
        return Why(act, purpose, how, trigger, tuple(priorities), tuple(situation))

    def remembered(self) -> set[Term]:
        """The acts the executive keeps records of (what each is done for, the priorities
        that put it first...): those under way and what they are done for; the records of
        an act are forgotten once it is over."""
        return {*self._purpose, *self._won, *self._aliases, *self._root, *self._chosen_steps,
                *self._retries, *self._tails, *self._gone, *self._ifdo_tried, *self._open}

    def stop_everything(self) -> None:
        """The user said "Stop.": every act under way or waiting is abandoned (phase
        ``abort``: it will not resume; ``Aborted(a)`` is believed), and nothing is left to do
        but what new percepts bring."""
        self.aborted_task = True
        kept = self._kept()
        self._abort_where(lambda act: not self._spared(act, kept))
        self._drop_standing_policies()
        self.settle()

    def standing_policies(self) -> list[Term]:
        """The policies adopted for a command of the user that are still in force (a task
        such as "Clear the field." goes on through them until it unadopts them)."""
        return [p for p, a in self._adopter.items() if p in self._policies and self._commanded(a)]

    def _drop_standing_policies(self) -> None:
        """Giving up a command's task gives up its policies too: they would start it again."""
        for p in self.standing_policies():
            self._trace(f"unadopting {p}: its task is given up")
            self._adopter.pop(p, None)
            if self.kb.is_hypothesis(p):
                self.reasoner.untell(p)

    def _underway(self, act: Term) -> bool:
        """Is ``act`` being done? A primitive act of the body when it is on-going (going to
        the field to search is not searching yet); any other act when an act on-going or
        scheduled is done for it (clearing the field, while going to the field)."""
        running = [r.act for r in self._runnings()]
        if self._primitive_modality(act) is not None:
            return act in running
        acts = running + [it.act for it in self.stack]
        acts.extend(it.act for it in self._pending.values())
        acts.extend(it.act for queue in self.waiting.values() for it in queue)
        return any(act in self._chain(a) for a in acts)

    def _abort_where(self, doomed: Callable[[Term], bool]) -> None:
        """Abandon every act (on-going, scheduled, waiting for its turn or its modality) for
        which ``doomed`` holds: on-going ones are stopped, the others dropped; the acts that
        contain them fail, and what waited for them goes on."""
        items: list[_Item] = []
        keep: list[_Item] = []
        for it in self.stack:
            (items if doomed(it.act) else keep).append(it)
        self.stack = keep
        for key, it in list(self._pending.items()):
            if doomed(it.act):
                del self._pending[key]
                items.append(it)
        for modality, queue in list(self.waiting.items()):
            remaining = deque(it for it in queue if not doomed(it.act))
            items.extend(it for it in queue if doomed(it.act))
            self.waiting[modality] = remaining
        for r in self._runnings():
            # (An act already being stopped by a decision is in a rest, dropped above.)
            if doomed(r.act) and not r.stopping and r.act not in self._aborting:
                r.stopping = True
                self._aborting.add(r.act)
                if self.body is not None:
                    self.body.stop(r.act)
        for it in items:
            self._log_act(it.act, "abort", self._primitive_modality(it.act))
            self._believe(app("Aborted", it.act))
            it.done(False)

    def _abandon(self) -> None:
        """Abort instead of resume, by reasoning: the acts ``a`` for which
        ``Holds(abandon(a), NOW)`` is deduced are abandoned, with every act done for them;
        ``abandon(everything)`` abandons every act done for a command of the user (but not
        the agent's own reactions to what it senses). One query a change of beliefs."""
        targets = self._abandoned_now()
        if targets:
            kept = self._kept()

            def doomed(act: Term) -> bool:
                if self._doomed(act, targets) and not self._spared(act, kept):
                    self._gave_up_commanded(act, targets)
                    return True
                return False

            self._abort_where(doomed)
            if EVERYTHING in targets and self.standing_policies():
                self.aborted_task = True  # the policies that carry a command's task on
                self._drop_standing_policies()

    def _given_up_now(self, act: Term, k: K) -> bool:
        """An act about to be performed while ``Holds(abandon(a), NOW)`` holds of it (or of
        an act it is done for) is given up instead (phase ``abort``, ``Aborted(act)``), like
        one under way when the abandon came to hold: a search scheduled after the battery
        went low is not begun when the battery being low means giving up searching."""
        targets = self._abandoned_now()
        if not self._doomed(act, targets) or self._spared(act, self._kept()):
            return False
        self._gave_up_commanded(act, targets)
        self._log_act(act, "abort", self._primitive_modality(act))
        self._believe(app("Aborted", act))
        k(False)
        return True

    def _abandoned_now(self) -> set[Term]:
        """The acts ``a`` with ``Holds(abandon(a), NOW)``, asked again only when a belief
        has changed since."""
        version = self.kb.version
        if self._abandon_now[0] != version:
            self._abandon_now = (version, self._acts_held(_ABANDONED))
        return self._abandon_now[1]

    def _give_up_first_acts(self, pool: dict[Term, _Item]) -> None:
        """Σ's acts whose first act (down their cascades, or the act it is done for) is to be
        given up now are given up, not put off: a search cycle scheduled while searching is
        to be given up does not wait in the rest of a decision, to resume later."""
        targets = self._abandoned_now()
        if not targets:
            return
        kept = self._kept()
        for a in list(pool):
            heads = heads_of(a)
            if not any(self._doomed(h, targets) for h in heads) or any(self._spared(h, kept) for h in heads):
                continue
            it = pool.pop(a)
            self._gave_up_commanded(a, targets)
            self._log_act(a, "abort", self._primitive_modality(a))
            self._believe(app("Aborted", a))
            it.done(False)

    def _gave_up_commanded(self, act: Term, targets: set[Term]) -> None:
        """Giving up by reasoning an act done for a command of the user gives up the task:
        the run is ``aborted``, not left ``incomplete``."""
        if EVERYTHING in targets or self._commanded(act):
            self.aborted_task = True

    def _kept(self) -> set[Term]:
        """The acts ``a`` for which ``Holds(keep(a), NOW)`` is deduced now: giving up
        everything, by reasoning or by "Stop.", does not give them up (hiding from an armed
        charge). Beyond the paper."""
        return self._acts_held(_KEPT)

    def _acts_held(self, query: Term) -> set[Term]:
        """The acts ``a`` of the answers to ``Holds(f(?a), NOW)``."""
        return {answer.args[0].args[0] for answer in self.reasoner.ask(query)
                if isinstance(answer, App) and isinstance(answer.args[0], App)}

    def _spared(self, act: Term, kept: set[Term]) -> bool:
        """Is ``act`` one of the ``kept`` acts, or done for one?"""
        return bool(kept) and any(a in kept for a in self._chain(act))

    def _doomed(self, act: Term, targets: set[Term]) -> bool:
        """Is ``act`` to be given up (it, or an act it is done for, is among the abandoned
        ``targets``)?"""
        if not targets:
            return False
        if any(a in targets for a in self._chain(act)):
            return True
        return EVERYTHING in targets and self._commanded(act)

    def done_for(self, act: Term) -> list[Term]:
        """``act`` and every act it is done for (the cascade, the plan, the policy's adopter,
        up to the command it serves)."""
        return self._chain(act)

    def _chain(self, act: Term) -> list[Term]:
        """``act`` and every act it is done for, up to the command or policy it came from."""
        out: list[Term] = []
        cur: Term | None = act
        while cur is not None and cur not in out:
            out.append(cur)
            original = self._aliases.get(cur)
            if original is not None and original not in out:
                out.append(original)
            root = self._root.get(cur)
            if root is not None and root not in out:
                out.append(root)
            reason = self._purpose.get(cur)
            cur = None if reason is None else reason[1]
        return out

    def _commanded(self, act: Term) -> bool:
        for a in self._chain(act):
            reason = self._purpose.get(a)
            if reason is not None and reason[0] == "command":
                return True
        return False

    def _expand_preconditions(self, act: Term, pre: dict[Term, list[Term]]) -> Term:
        if is_cascade(act):
            assert isinstance(act, App)
            head = self._expand_preconditions(act.args[0], pre)
            if head is act.args[0]:
                return act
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
            self._set_purpose(step, ("precondition", act, None))
            self._chosen_steps[step] = None
        return app("cascade", *steps, act)

    def _stale_step(self, act: Term) -> bool:
        """Is ``act`` one of the steps chosen to achieve the unmet preconditions of an act (the
        steps themselves, their first act, or their rest), when those steps are no GoalPlan
        of any of its unmet preconditions now?"""
        cur = act
        for _ in range(3):
            reason = self._purpose.get(cur)
            if reason is None:
                return False
            kind, parent, _ = reason
            if parent is None:
                return False
            if kind == "precondition":
                root = self._root.get(cur, cur)  # a rest of the steps stands for them
                steps = self._aliases.get(root, root)
                if steps not in self._chosen_steps:
                    return False  # (a rest of an snsequence of steps, say: not the steps)
                conditions = [m for c in self._about("Precondition", parent) for m in members(c)]
                unmet = [c for c in conditions if not self._holds(c)]
                if not unmet:
                    return False  # achieved by now: the cascade skips what is left itself
                fit = {p for c in unmet for p in self._about("GoalPlan", c)}
                return steps not in fit and all(steps != app("achieve", c) for c in unmet)
            if kind != "cascade":
                return False
            cur = parent
        return False

    def _try_preconditions(self, act: Term) -> bool:
        """One more attempt at achieving the preconditions of ``act``: refused after a few
        attempts (an achieving plan that does not achieve them)."""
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
        """The preconditions of ``act`` (of its first act, for a cascade) that do not hold
        and that no ``GoalPlan`` can achieve."""
        while is_cascade(act):
            act = first(act)
        if pre is None:
            conditions = [m for c in self._about("Precondition", act) for m in members(c)]
        else:
            conditions = pre.get(act, [])
        return [
            c for c in sorted(set(conditions), key=str)
            if not self._holds(c) and not self._about("GoalPlan", c)
        ]

    def _resume_level(self, act: Term, pre: dict[Term, list[Term]] | None = None) -> Term:
        """Section 6, point 2: an act whose situation no longer holds (a precondition that
        cannot be achieved again, such as being near *that* UXO) is resumed at the nearest
        enclosing act whose preconditions can be achieved: the cascade it is the rest of, or
        the act whose plan or precondition it serves. The act itself when it can go on."""
        impossible = self._impossible(act, pre)
        if not impossible:
            return act
        candidate = self._resumable(act, act, pre)
        if candidate is None:
            return act
        head = act
        while is_cascade(head):
            head = first(head)
        self._trace(
            f"{head} cannot go on ({', '.join(map(str, impossible))} cannot be achieved): "
            f"resuming {candidate} instead"
        )
        self._log_act(head, "abort", self._primitive_modality(head), "resumed at " + str(candidate))
        return candidate

    def _resumable(
        self, given_up: Term, start: Term, pre: dict[Term, list[Term]] | None = None
    ) -> Term | None:
        """The nearest act enclosing ``start`` (``start`` itself excluded when it is
        ``given_up``) that can be resumed: a cascade or an act with a plan, whose
        preconditions can be achieved."""
        for candidate in self._chain(start):
            if candidate is given_up or self._impossible(candidate, pre):
                continue
            if is_cascade(candidate) or self._about("ActPlan", candidate):
                self._tails.discard(candidate)
                return candidate
        return None

    def _resume_higher(self, head: Term, cascade: Term, k: K) -> bool:
        """``head`` was given up because its situation is gone: schedule, with the
        continuation ``k`` of ``cascade``, the nearest enclosing act that can be resumed."""
        if head not in self._gone:
            return False
        self._gone.discard(head)
        candidate = self._resumable(head, cascade)
        if candidate is None:
            return False
        if not self._may_resume(candidate, head):
            return False
        self.stack.append(_Item(candidate, [k]))
        return True

    def _may_resume(self, candidate: Term, head: Term) -> bool:
        """May ``candidate`` be resumed as ``head`` cannot go on? Resuming comes back to the
        same act when nothing was done in between (the acts before it are skipped, their
        goals holding, or the same act cannot go on again): after a few rounds without a
        primitive act started, it is given up."""
        starts, rounds = self._resumes.get(candidate, (-1, 0))
        rounds = rounds + 1 if starts == self.starts else 1
        self._resumes[candidate] = (self.starts, rounds)
        if rounds > MAX_RETRIES:
            self._warn(f"cannot go on with {candidate}: {head} cannot be performed")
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

    def _carry_out(self, d: Decision, pool: dict[Term, _Item], running_by_act: dict[Term, _Running]) -> None:
        rest: list[_Item] = []
        cancelled: set[int] = set()
        tails: dict[Term, _Item] = {}
        for cascade, t in d.promoted.items():
            owner = pool[cascade]
            self._part_of(first(cascade), cascade)
            if t is not None:
                self._set_purpose(t, self._purpose.get(cascade, ("cascade", cascade, None)))
                self._root[t] = self._root.get(cascade, cascade)
            if cascade in self._tails:
                self._tails.discard(cascade)
            else:
                self._untell(app("complete", cascade))
                before = _Item(cascade, owner.ks)
                owner.ks = [self._completing(cascade, before.done)]
            if t is not None:
                self._tails.add(t)
                tails[cascade] = _Item(t, owner.ks)
        tail_of = {item.act: item for item in tails.values()}
        for a in d.rest:
            if a in tail_of:
                rest.append(tail_of[a])
            elif a in running_by_act:
                r = running_by_act[a]
                r.stopping = True
                rest.append(_Item(a, r.ks))
                if self.body is not None:
                    self.body.stop(a)
            else:
                rest.append(pool[a])

        # Each act of the rest waits for the top acts that have priority over it (and the
        # tail of a promoted cascade for its first act); then it goes back on Σ.
        waiters: dict[Term, list[K]] = {}
        for it in rest:
            tops = d.blockers.get(it.act) or d.top

            def release(results: list[bool], it: _Item = it) -> None:
                if self._pending.pop(id(it), None) is not None and id(it) not in cancelled:
                    self.stack.append(it)

            self._pending[id(it)] = it
            join = _Join(len(tops), release)
            for t in tops:
                waiters.setdefault(t, []).append(join.arrive)
        heads: dict[Term, list[Term]] = {}
        for c in d.promoted:
            heads.setdefault(first(c), []).append(c)

        def head_k(owner: _Item, tail_item: _Item | None, head: Term) -> K:
            # The first act of a promoted cascade: on failure the cascade fails and its
            # tail is dropped from the rest (or, when the head's situation is gone, the
            # cascade resumes at a higher level); a cascade with no tail is done with it.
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

        for a in d.top:
            ks: list[K] = list(pool[a].ks) if a in pool else []
            for c in heads.get(a, ()):
                ks.insert(0, head_k(pool[c], tails.get(c), a))
            ks.extend(waiters.get(a, ()))
            if a in running_by_act:
                running_by_act[a].ks.extend(ks)
            else:
                self._perform(a, _Item(a, ks).done)

    # ------------------------------------------------------------------ performing

    def _perform(self, act: Term, k: K) -> None:
        """Perform one act now (it has been chosen)."""
        self._steps += 1
        if self._steps > self.max_steps:
            self._steps = 0
            self._warn(
                f"gave up {act}: {self.max_steps} acts were performed in one instant, with no "
                "time passing (a plan that performs itself without end?)"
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
        f = act.functor if isinstance(act, App) else (act.name if isinstance(act, Constant) else None)
        if f is None:
            self._warn(f"cannot perform {act}: not an act")
            k(False)
            return
        args = act.args if isinstance(act, App) else ()
        if f in CONTROL and not self._primitive_modality(act):
            # A control act (say included) has preconditions and effects like any act.
            if not self._preconditions_met(act, k):
                return
            effects = self._about("Effect", act)
            if effects:
                k = self._believing(effects, k)
            getattr(self, "_act_" + f.replace("-", "_"))(act, args, k)
            return
        if not self._preconditions_met(act, k):
            return
        modality = self._primitive_modality(act)
        if modality is not None:
            self._start(act, modality, k)
            return
        if f in self.attached:
            self._move_now()
            self._log_act(act, "start", None)
            try:
                self.attached[f](act, self)
            except ActingError as err:
                self._warn(err.message)
                self._log_act(act, "fail", None, err.message)
                k(False)
                return
            self._log_act(act, "end", None)
            k(self._finished(act))
            return
        plans = self._about("ActPlan", act)
        if not plans:
            self._warn(f"cannot perform {act}: it is not a primitive act and has no ActPlan")
            k(False)
            return
        plan = self._choose(plans)
        self._trace(f"plan for {act}: {plan}")
        outer = _through(k)
        # An act performed as the last act of its own plan (a loop: ActPlan(A,
        # snsequence(say(x), A))) is finished when its plan is: the one continuation serves
        # every round, so the loop runs in constant memory.
        planned = outer if isinstance(outer, _Planned) and outer.act is act else _Planned(self, act, k)
        self._set_purpose(plan, ("plan", act, None))
        self._schedule(plan, planned)

    def _believing(self, effects: list[Term], k: K) -> K:
        """``k``, once the ``effects`` are believed when the act succeeded."""

        def done(ok: bool) -> None:
            if ok:
                for e in effects:
                    for m in members(e):
                        self._believe(m)
            k(ok)

        return done

    def _completing(self, cascade: Term, k: K) -> K:
        """``k``, after the mental act ``believe(complete(cascade))`` when it succeeded."""

        def done(ok: bool) -> None:
            if ok:
                self.queue.append((app("believe", app("complete", cascade)), k))
            else:
                k(False)

        return done

    def _act_cascade(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        if act in self._tails:
            self._tails.discard(act)  # the rest of a cascade already under way
        else:
            self._untell(app("complete", act))
            k = self._completing(act, k)
        if not args:
            k(True)
            return
        a1 = args[0]
        # A cascade's own goal, complete(c), may be left over from an earlier performance:
        # only an act's known goal (a state) lets the act be skipped.
        goal = None if is_cascade(a1) else self.goal_of(a1)
        rest = tail(act)

        self._hold(act)

        def go_on(ok: bool) -> None:
            self._release(act)
            if not ok:
                if not self._resume_higher(a1, act, k):
                    k(False)
            elif rest is not None:
                self._tails.add(rest)
                self._set_purpose(rest, self._purpose.get(act, ("cascade", act, None)))
                self._root[rest] = self._root.get(act, act)
                self.stack.append(_Item(rest, [k]))
            else:
                k(True)

        if goal is not None and self._holds(goal):
            self._trace(f"skipping {a1}: its goal {goal} holds")
            go_on(True)
            return
        for step in (act, a1):
            reason = self._purpose.get(step)
            if reason is not None and reason[0] == "precondition" and reason[1] is not None \
                    and self._preconditions_hold(reason[1]):
                # Steps to achieve a precondition that holds by now (another act brought
                # the robot there): nothing to achieve.
                self._trace(f"skipping {a1}: the preconditions of {reason[1]} hold")
                if step is act:
                    self._release(act)
                    k(True)
                else:
                    go_on(True)
                return
        self._part_of(a1, act)
        self._perform(a1, go_on)

    def _set_purpose(self, act: Term, reason: tuple[str, Term | None, Term | None]) -> None:
        """Record what ``act`` is done for. Terms are shared (the rest of two cascades can be
        the same term): a reason that would make an act done for itself is not recorded."""
        if reason[1] is not act:
            self._purpose[act] = reason

    def _part_of(self, part: Term, whole: Term) -> None:
        """Record that ``part`` is done as a step of ``whole`` (for :meth:`why`), unless it
        was scheduled to achieve a precondition or as a plan, which says more."""
        if self._purpose.get(part, ("",))[0] not in ("precondition", "plan"):
            self._set_purpose(part, ("cascade", whole, None))

    def _perform_part(self, part: Term, whole: Term, k: K) -> None:
        """Perform ``part`` as the act that the control act ``whole`` does now (an act of
        a do-all, the chosen act of a snif, a withsome's instance...): it is done for
        ``whole``, and so for what ``whole`` is done for (a "Stop." gives it up too)."""
        self._part_of(part, whole)
        self._perform(part, k)

    def _act_snsequence(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        if not args:
            k(True)
            return
        rest = app("snsequence", *args[1:]) if len(args) > 1 else None
        self._part_of(args[0], act)
        reason = self._purpose.get(act, ("cascade", act, None))
        if rest is not None:
            self._set_purpose(rest, reason)

        def go_on(ok: bool) -> None:
            if not ok or rest is None:
                k(ok)
            else:
                if rest not in self._purpose:  # forgotten while the first act went on
                    self._set_purpose(rest, reason)
                self.stack.append(_Item(rest, [k]))

        # The last act is done with the sequence's own continuation (nothing is left to do).
        self._perform(args[0], k if rest is None else go_on)

    def _act_do_all(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        acts = sorted({m for a in args for m in members(a)}, key=str)
        if not acts:
            k(True)
            return
        self.rng.shuffle(acts)
        join = _join_all(len(acts), k)
        for a in acts:
            self._perform_part(a, act, join.arrive)

    def _act_do_one(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        acts = sorted({m for a in args for m in members(a)}, key=str)
        if not acts:
            k(True)
            return
        self._perform_part(self._choose(acts), act, k)

    def _act_p_do_all(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        self.stack.append(_Item(act, [k]))

    def _act_say(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        words = []
        for a in args:
            for m in (sorted(a.items, key=str) if isinstance(a, TermSet) else [a]):
                words.append(m.name if isinstance(m, Constant) and m.kind == "string" else str(m))
        self._move_now()
        self._log_act(act, "start", None)
        self.emit({"type": "say", "text": " ".join(words)})
        self._log_act(act, "end", None)
        k(True)

    def _clauses(self, args: tuple[Term, ...]) -> tuple[list[tuple[Term, Term]], Term | None]:
        ifs: list[tuple[Term, Term]] = []
        default: Term | None = None
        for a in args:
            for m in members(a):
                if isinstance(m, App) and m.functor == "if" and len(m.args) == 2:
                    ifs.append((m.args[0], m.args[1]))
                elif isinstance(m, App) and m.functor == "else" and len(m.args) == 1:
                    default = m.args[0]
                else:
                    raise ActingError(f"{m} is neither if(condition, act) nor else(act)")
        return ifs, default

    def _choose_clause(self, act: Term, ifs: list[tuple[Term, Term]], k: K) -> Term | None | bool:
        """The act of a clause whose condition holds (seeded choice), None when none
        does, or False when an ``ifdo`` act has been scheduled to find out first."""
        true = [a for c, a in ifs if self._holds(c)]
        if true:
            self._ifdo_tried.discard(act)
            return self._choose(sorted(set(true), key=str))
        if act not in self._ifdo_tried:
            finders = [
                p.act for c, _ in ifs for p in self._policies.values()
                if p.kind == "ifdo" and p.condition is c and not self._known(c)
            ]
            if finders:
                self._ifdo_tried.add(act)
                self.stack.append(_Item(app("snsequence", *sorted(set(finders), key=str), act), [k]))
                return False
        self._ifdo_tried.discard(act)
        return None

    def _act_snif(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        ifs, default = self._clauses(args)
        chosen = self._choose_clause(act, ifs, k)
        if chosen is False:
            return
        if isinstance(chosen, Term):
            self._perform_part(chosen, act, k)
        elif default is not None:
            self._perform_part(default, act, k)
        else:
            k(True)

    def _act_sniterate(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        ifs, default = self._clauses(args)
        chosen = self._choose_clause(act, ifs, k)
        if chosen is False:
            return
        if isinstance(chosen, Term):
            self._hold(act)

            def again(ok: bool) -> None:
                self._release(act)
                if ok:
                    self.stack.append(_Item(act, [k]))
                else:
                    k(False)

            self._perform_part(chosen, act, again)
        elif default is not None:
            self._perform_part(default, act, k)
        else:
            k(True)

    def _condition(
        self, args: tuple[Term, ...], name: str
    ) -> tuple[Term, Term, list[Variable], Term | None]:
        """A withall's or withsome's condition and act, with their variables as query
        variables, and its default act."""
        if len(args) not in (3, 4):
            raise ActingError(f"{name} needs (variable, condition, act) and an optional default act")
        default = args[3] if len(args) == 4 else None
        # The variables: one, or a set of them ({?x, ?y}); a bare name x stands for ?x.
        cond, body = args[1], args[2]
        qvs: list[Variable] = []
        for v in sorted(members(args[0]), key=str):
            qv = v if isinstance(v, Variable) else var("?" + str(v).lstrip("?"))
            cond, body = _replace(cond, v, qv), _replace(body, v, qv)
            qvs.append(qv)
        return cond, body, qvs, default

    def _binding(self, cond: Term, answer: Term, qvs: list[Variable]) -> dict[Variable, Term] | None:
        # Every instance of the condition as written (a negated condition is matched by
        # negated answers); the other variables of the condition are bound too.
        s = match(cond, answer, {})
        return s if s is not None and all(qv in s for qv in qvs) else None

    def _act_withall(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        cond, body, qvs, default = self._condition(args, "withall")
        found = {substitute(body, s) for answer in self.reasoner.ask(cond)
                 if (s := self._binding(cond, answer, qvs)) is not None}
        acts = sorted(found, key=str)
        if acts:
            self._perform_part(app("do-all", tset(acts)) if len(acts) > 1 else acts[0], act, k)
        elif default is not None:
            self._perform_part(default, act, k)
        else:
            k(True)

    def _act_withsome(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        # One instance is chosen (seeded) among the answers before anything is built from
        # it: a work-list loop taking one item at a time stays linear in the items.
        cond, body, qvs, default = self._condition(args, "withsome")
        answers = list(self.reasoner.ask(cond))
        while answers:
            i = 0 if len(answers) == 1 else self.rng.randrange(len(answers))
            s = self._binding(cond, answers[i], qvs)
            if s is not None:
                self._perform_part(substitute(body, s), act, k)
                return
            answers.pop(i)
        if default is not None:
            self._perform_part(default, act, k)
        else:
            k(True)

    def _act_achieve(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        if len(args) != 1:
            raise ActingError("achieve takes one proposition")
        goal = args[0]
        if self._holds(goal):
            k(True)
            return
        plans = self._about("GoalPlan", goal)
        if not plans:
            self._warn(f"cannot achieve {goal}: no GoalPlan for it")
            k(False)
            return
        self._schedule(self._choose(plans), lambda ok: k(self._holds(goal)))

    def _modalities_needed(self, act: Term, modality: str) -> list[str]:
        """``modality`` and the other modalities the body says the act needs to be still
        (``also_uses``: the arm works only while the base does not move)."""
        also = getattr(self.body, "also_uses", None)
        return [modality, *(also(act) if also is not None else ())]

    def _preconditions_hold(self, act: Term) -> bool:
        return all(self._holds(c) for p in self._about("Precondition", act) for c in members(p))

    def _preconditions_met(self, act: Term, k: K) -> bool:
        conditions = [m for c in self._about("Precondition", act) for m in members(c)]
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
            self._warn(f"cannot perform {act}: its preconditions {', '.join(map(str, unmet))} were not achieved")
            k(False)
            return False
        steps = self._precondition_steps(act, unmet)
        self._trace(f"preconditions of {act} first: {', '.join(map(str, unmet))}")
        for step in steps:
            self._set_purpose(step, ("precondition", act, None))
            self._chosen_steps[step] = None
        whole = app("cascade", *steps, act)
        self._set_purpose(whole, self._purpose.get(act, ("cascade", act, None)))
        self.stack.append(_Item(whole, [k]))
        return False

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
            self.waiting.setdefault(taken, deque()).append(_Item(act, [k]))
            return
        self._untell(app("Failed", act))
        self._untell(app("complete", act))
        running = _Running(act, [k], modality)
        self.starts += 1
        for m in needed:
            self.registers[m] = running
        self._move_now()
        self._log_act(act, "start", modality)
        self.body.start(act)

    def _hold(self, act: Term) -> None:
        """``act`` is under way until :meth:`_release`: what is recorded of it is kept."""
        self._open[act] = self._open.get(act, 0) + 1

    def _release(self, act: Term) -> None:
        n = self._open.get(act, 0) - 1
        if n > 0:
            self._open[act] = n
        else:
            self._open.pop(act, None)

    def _free(self, modality: str) -> None:
        """A modality is free again: what waited for it is scheduled on Σ, so that it is
        prioritized against what is going on now before it starts."""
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
        if not ok:
            self._trace(f"{act} ended without its goal {goal}")
        return ok

    # ------------------------------------------------------------------ mental acts

    def _is_mental(self, act: Term) -> bool:
        return isinstance(act, App) and act.functor in MENTAL

    def _mental(self, act: Term) -> None:
        assert isinstance(act, App)
        self._trace(f"mental act {act}")
        for p in (m for a in act.args for m in members(a)):
            if isinstance(p, Variable):
                self._warn(f"cannot {act.functor} {p}: it is an unbound variable, not a proposition")
                continue
            if isinstance(p, Constant) and p.kind != "symbol":
                self._warn(f"cannot {act.functor} {p}: a {p.kind} is not a proposition")
                continue
            if not p.is_ground:
                free = ", ".join(sorted(str(v) for v in variables(p)))
                self._warn(f"cannot {act.functor} {p}: its variable {free} is bound to nothing")
                continue
            if act.functor in ("adopt", "unadopt") and _policy(p) is None:
                self._warn(f"cannot {act.functor} {p}: it is not a policy (whendo, wheneverdo or ifdo)")
                continue
            if act.functor == "adopt":
                self._adopter[p] = act  # the policy's acts are done for what adopted it
            if act.functor in ("believe", "adopt"):
                self._believe(p)
            elif self.kb.is_hypothesis(p):
                self.reasoner.untell(p)
            elif self.kb.believes(p):
                self._warn(f"{act.functor} {p}: it was derived, not told, and is still derivable;"
                           " only what was told can be withdrawn")

    def _untell(self, p: Term) -> None:
        if self.kb.is_hypothesis(p):
            self.reasoner.untell(p)

    def _believe(self, p: Term) -> None:
        """``believe``: the negation, if told, is withdrawn first (as in SNePS 2.8)."""
        comp = complement(p)
        if self.kb.is_hypothesis(comp):
            self.reasoner.untell(comp)
        self.reasoner.tell(p, forward=True)

    # ------------------------------------------------------------------ policies

    def _believed(self, p: Term) -> None:
        policy = _policy(p)
        if policy is not None:
            self._policies[p] = policy
            key = _key(policy.condition)
            if key is not None:
                self._by_condition.setdefault(key, []).append(policy)
            if policy.kind != "ifdo" and not policy.vars and self.kb.believes(policy.condition):
                self._deferred.append(_Firing(self, policy, policy.condition, {}))
            elif policy.kind != "ifdo" and policy.vars:
                # A quantified policy acts at once for each instance already believed.
                for q in self.reasoner.ask(policy.condition, infer=False):
                    s = _match(policy.condition, q, policy.vars)
                    if s is not None:
                        self._deferred.append(_Firing(self, policy, q, s))
            return
        key = _key(p)
        if key is None:
            return
        for pol in list(self._by_condition.get(key, ())):
            if pol.kind == "ifdo":
                continue
            s = _match(pol.condition, p, pol.vars)
            if s is not None:
                self._deferred.append(_Firing(self, pol, p, s))

    def _disbelieved(self, p: Term) -> None:
        policy = self._policies.pop(p, None)
        self._fired.pop(p, None)  # adopted again, its instances fire again
        if policy is not None:
            key = _key(policy.condition)
            if key is not None and key in self._by_condition:
                self._by_condition[key] = [q for q in self._by_condition[key] if q is not policy]

    def _fire(self, policy: _Policy, p: Term, s: dict[Variable, Term]) -> None:
        if policy.term not in self._policies or not self.kb.believes(p):
            return
        if policy.kind == "whendo" and policy.vars:
            # all(x)(whendo(P(x), a(x))): each instance fires once; the rule stays.
            instance = frozenset(s.items())
            fired = self._fired.setdefault(policy.term, set())
            if instance in fired:
                return
            fired.add(instance)
        act = substitute(policy.act, s)
        self._trace(f"{policy.kind} fires on {p}: {act}")
        if policy.kind == "whendo" and not policy.vars:
            self._disbelieved(policy.term)
            self.reasoner.untell(policy.term)
        self._set_purpose(act, ("policy", self._adopter.get(policy.term), p))
        self._schedule(act, lambda ok: None)

    # ------------------------------------------------------------------ knowledge

    def prioritize(self, acts: Iterable[Term]) -> Decision:
        """The decision ``p-do-all(acts)`` would make now (Definitions 4.1 to 4.4, with the
        priorities deduced at NOW by one query); nothing is performed."""
        acts = expand(acts)
        return decide(acts, self._priorities(acts))

    def goal_of(self, act: Term) -> Term | None:
        """The goal of an act: ``p`` where ``Goal(act, p)`` is believed or derivable;
        ``complete(c)`` for a cascade ``c``; None when no goal is known."""
        if is_cascade(act):
            return app("complete", act)
        goals = self._about("Goal", act)
        return goals[0] if goals else None

    def _priorities(self, acts: Iterable[Term] = ()) -> list[tuple[Term, Term]]:
        """The pairs ``(a, b)`` for which ``Holds(p-higher(a, b), NOW)`` is deduced, by one
        query. A rule that ranks an act over (or under) *every* act, with a variable nothing
        binds (``all(x)(Emergency => Holds(p-higher(fight-fire, x), NOW))``), cannot answer an
        open question: then the question is also asked about each act of the decision
        (``acts`` and the acts on their chains), on either side."""
        pairs: dict[tuple[Term, Term], None] = {}
        chains = list(dict.fromkeys(h for a in acts for h in heads_of(a)))
        for now in (NOW, STAR_NOW):
            query = app("Holds", app("p-higher", var("?a"), var("?b")), now)
            questions = [query]
            if chains and self.reasoner.open_conclusions(query):
                for h in chains:
                    questions.append(app("Holds", app("p-higher", h, var("?b")), now))
                    questions.append(app("Holds", app("p-higher", var("?a"), h), now))
            for q in questions:
                for answer in self.reasoner.ask(q):
                    if isinstance(answer, App):
                        ph = answer.args[0]
                        # (an act over every act is not over itself)
                        if isinstance(ph, App) and len(ph.args) == 2 and (
                                q is query or ph.args[0] is not ph.args[1]):
                            pairs[(ph.args[0], ph.args[1])] = None
        return list(pairs)

    def _about(self, frame: str, act: Term) -> list[Term]:
        """The ``x`` for which ``frame(act, x)`` is believed or derivable (``Goal``,
        ``Precondition``, ``Effect``, ``ActPlan``, ``GoalPlan``), sorted. (Remembering the
        question's term per act would cost more: the garbage collector scans every entry.)
        A question nothing could answer (no such belief was ever held, no rule concludes
        one: the preconditions of a cascade, usually) is not asked."""
        head = act.functor if isinstance(act, App) else act.name if isinstance(act, Constant) else None
        if head is not None and self.reasoner.never_about(frame, 2, head):
            return []
        return self._answers(app(frame, act, _X), 1)

    def _answers(self, query: Term, position: int) -> list[Term]:
        out = [a.args[position] for a in self.reasoner.ask(query) if isinstance(a, App)]
        return out if len(out) <= 1 else sorted(set(out), key=str)

    def _holds(self, p: Term) -> bool:
        return self.reasoner.holds(p)

    def _known(self, p: Term) -> bool:
        return bool(self.reasoner.ask(p))

    def _choose(self, options: list[Term]) -> Term:
        return options[0] if len(options) == 1 else self.rng.choice(options)

    def _primitive_modality(self, act: Term) -> str | None:
        if self.body is None:
            return None
        return self.body.modality_of(act)

    # ------------------------------------------------------------------ records

    def _move_now(self) -> None:
        self.now += 1

    def _log_act(
        self, act: Term, phase: str, modality: str | None, reason: str | None = None,
        achieved: bool = True,
    ) -> None:
        record: dict[str, Any] = {"type": "act", "act": str(act), "phase": phase, "_term": act}
        if modality is not None:
            record["modality"] = modality
        if not achieved:
            record["goal"] = "not achieved"
        if reason:
            record["reason"] = reason
        self.emit(record)

    def _warn(self, message: str) -> None:
        self.emit({"type": "warning", "message": message})

    def _trace(self, text: str) -> None:
        if self.trace:
            self.emit({"type": "trace", "text": text})


# --------------------------------------------------------------------------- helpers


@dataclass
class _Firing:
    """A policy to fire once the inference that triggered it is over."""

    executive: Executive
    policy: _Policy
    prop: Term
    binding: dict[Variable, Term]

    def __call__(self) -> None:
        self.executive._fire(self.policy, self.prop, self.binding)


def _policy(p: Term) -> _Policy | None:
    vs: tuple[Variable, ...] = ()
    body = p
    while isinstance(body, All):
        vs += body.vars
        body = body.body
    if isinstance(body, App) and body.functor in POLICIES and len(body.args) == 2:
        return _Policy(p, body.functor, body.args[0], body.args[1], vs)
    return None


def _match(pattern: Term, t: Term, vs: tuple[Variable, ...]) -> dict[Variable, Term] | None:
    if not vs:
        return {} if pattern is t else None
    return match(pattern, t, {})


def _replace(t: Term, old: Term, new: Term) -> Term:
    """``t`` with every occurrence of the term ``old`` replaced by ``new``."""
    if t is old:
        return new
    if isinstance(t, App):
        return app(t.functor, *(_replace(a, old, new) for a in t.args))
    if isinstance(t, TermSet):
        return tset(_replace(a, old, new) for a in t.items)
    if isinstance(t, Not):
        return neg(_replace(t.arg, old, new))
    return t
