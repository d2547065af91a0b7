"""The executive's shared state: Σ, Q, Π, its records, and what it asks the knowledge base.

The executive is built in layers, one concern to a module, each a class over this one
(:mod:`.policies`, :mod:`.abandon`, :mod:`.preconditions`, :mod:`.decision`,
:mod:`.performing`, :mod:`.control`, then :class:`~sneps.acting.executive.Executive`).
They share the state declared here; a layer calls the layers below it, and the few acts
of a higher layer it needs are declared here.
"""

from __future__ import annotations

import random
from collections import deque
from collections.abc import Callable
from enum import StrEnum
from typing import Any, Protocol

from ..inference import Reasoner
from ..kb import KnowledgeBase, literal_key
from ..terms import App, Constant, Term, app, complement, sym, var
from .compiled import MAX_COMPILED as MAX_SEEN
from .compiled import CompiledFrames
from .continuations import Completing, Item, K, PlanLedger, Running
from .priority import is_cascade
from .provenance import Provenance

__all__ = ["CONTROL", "MENTAL", "Body", "Emit", "Phase"]

Emit = Callable[[dict[str, Any]], None]

MENTAL = frozenset({"believe", "disbelieve", "adopt", "unadopt"})
CONTROL = frozenset(
    {
        "cascade", "snsequence", "do-all", "do-one", "p-do-all", "snif", "sniterate",
        "withall", "withsome", "achieve", "say",
    }
)
NOW = sym("NOW")
STAR_NOW = sym("*NOW")
MAX_PRECONDITION_TRIES = 3
MAX_RETRIES = 3
MAX_STEPS = 100_000
MAX_DESCRIPTORS = 4_096
"""Acts' descriptors (their goals, preconditions, effects, plans) kept at most; beyond,
the executive starts again."""
"""The default bound on the acts performed in one instant (see :class:`Executive`)."""
EVERYTHING = sym("everything")
_X = var("?x")


class Phase(StrEnum):
    """The phases of an act in the ``act`` records (their values go into the event log)."""

    START = "start"
    END = "end"
    FAIL = "fail"
    STOP = "stop"
    """Stopped by a decision: it will be performed again."""
    ABORT = "abort"
    """Given up: it will not resume."""


class Body(Protocol):
    """The perceptuo-motor level, as the executive sees it.

    ``modality_of`` says whether an act is one of the body's primitive acts, and on which
    modality it runs (None: not the body's). ``start`` begins it; ``stop`` asks for it to be
    stopped. The body later calls :meth:`Executive.ended` exactly once for each start, with
    ``"end"``, ``"fail"`` or ``"stop"``, after asserting what it perceived meanwhile.

    A body may also have ``also_uses(act) -> tuple[str, ...]``: the other modalities an act
    needs to be free (an arm that works only while the base stands still).
    """

    def modality_of(self, act: Term) -> str | None:
        """The modality ``act`` runs on, or None when it is not one of the body's acts."""

    def start(self, act: Term) -> None:
        """Begin the primitive act ``act``."""

    def stop(self, act: Term) -> None:
        """Ask for ``act`` to be stopped; the body reports its end later."""


class Base:
    """The state every layer of the executive shares, and the questions they ask."""

    reasoner: Reasoner
    kb: KnowledgeBase
    body: Body | None
    emit: Emit
    trace: bool
    rng: random.Random
    stack: list[Item]
    queue: deque[tuple[Term, K | None]]
    registers: dict[str, Running]
    waiting: dict[str, deque[Item]]
    attached: dict[str, Callable[[Term, Any], None]]
    aliases: dict[str, str]  # attach-primaction NAME CONTROL-ACT: NAME performs as it
    decisions: int
    now: int
    starts: int
    aborted_task: bool
    max_steps: int
    prov: Provenance
    _deferred: deque[Callable[[], None]]
    _pre_tries: dict[Term, tuple[int, int]]
    _preemptions: int
    _ifdo_tried: set[Term]
    _tails: set[Term]
    _aborting: set[Term]
    _adopter: dict[Term, Term]
    _resumes: dict[Term, tuple[int, int]]
    _pending: dict[int, Item]
    _retries: dict[Term, int]
    _gone: set[Term]
    _abandon_checked: int
    _abandon_now: tuple[int, set[Term], object]
    _steps: int
    _drains: int
    _planning: dict[Term, tuple[int, int]]
    _open: dict[Term, int]
    _prune_at: int
    _observers: list[Callable[[Any], None]]
    _draining: bool
    _by_condition: dict[tuple[bool, str, int], list[Any]]
    _asked: dict[Term, tuple[object, tuple[Term, ...]]]
    _held: dict[Term, tuple[object, bool]]
    _descriptors: dict[tuple[str, Term], tuple[Term, object, tuple[Term, ...]]]
    _ledger: PlanLedger | None  # None when compiled plans are off (:mod:`.compiled`)
    _frames: CompiledFrames | None  # the same
    believing: tuple[Callable[[Term], None], ...] = ()
    """Called with ``p`` when the ``believe`` act is performed on it, before it is told.

    A session's belief revision gives ``p`` priority: SNeBR's prioritized revision.
    """

    def _perform(self, act: Term, k: K) -> None:
        """Perform one act now (defined by :mod:`.performing`)."""
        raise NotImplementedError

    def _drain(self) -> None:
        """Drain Q and Σ (defined by :class:`~sneps.acting.executive.Executive`)."""
        raise NotImplementedError

    def _perform_control(self, f: str, act: Term, args: tuple[Term, ...], k: K) -> None:
        """Perform a control act (defined by :mod:`.control`)."""
        raise NotImplementedError

    def _instant(self) -> tuple[int, int]:
        """Where the executive is.

        The reaction to which event (one instant: no time passes within it) and the version
        of the knowledge base. Two acts begun with the same instant had nothing changed
        between them.
        """
        return self._drains, self.kb.version

    def _done_for_itself(self, act: Term) -> bool:
        """Is ``act`` done, through the acts it is done for, for ``act`` itself?

        Its plan performs it again.
        """
        reason = self.prov.purpose.get(act)
        seen: set[Term] = set()
        cur = reason.parent if reason is not None else None
        while cur is not None and cur not in seen:
            if cur is act:
                return True
            seen.add(cur)
            reason = self.prov.purpose.get(cur)
            cur = reason.parent if reason is not None else None
        return False

    def _no_progress(self, act: Term, why: str) -> None:
        """Warn that ``act`` is given up.

        Performing it again would change nothing, for ever, in this instant (``why`` says
        what it did).
        """
        self._warn(f"gave up {act}: {why}, in the same instant, with no belief changed since: "
                   "it would go on for ever", "no-progress", act)

    def _runnings(self) -> list[Running]:
        """The on-going acts, each once (an act may hold several modalities)."""
        registers = self.registers
        if len(registers) < 2:
            return list(registers.values())
        return list({id(r): r for r in registers.values()}.values())

    def _schedule(self, act: Term, k: K) -> None:
        if self._is_mental(act):
            self.queue.append((act, k))
        else:
            self.stack.append(Item(act, [k]))

    def _modalities_needed(self, act: Term, modality: str) -> list[str]:
        """``modality`` and the other modalities the body says the act needs to be still.

        ``also_uses``: the arm works only while the base does not move.
        """
        also = getattr(self.body, "also_uses", None)
        return [modality, *(also(act) if also is not None else ())]

    def _completing(self, cascade: Term, k: K) -> K:
        """``k``, after the mental act ``believe(complete(cascade))`` when it succeeded."""
        return Completing(self._complete, cascade, k)

    def _complete(self, cascade: Term, k: K) -> None:
        self.queue.append((app("believe", app("complete", cascade)), k))

    def _hold(self, act: Term) -> None:
        """``act`` is under way until :meth:`_release`: what is recorded of it is kept."""
        self._open[act] = self._open.get(act, 0) + 1

    def _release(self, act: Term) -> None:
        n = self._open.get(act, 0) - 1
        if n > 0:
            self._open[act] = n
        else:
            self._open.pop(act, None)

    def goal_of(self, act: Term) -> Term | None:
        """The goal of an act.

        ``p`` where ``Goal(act, p)`` is believed or derivable; ``complete(c)`` for a cascade
        ``c``; None when no goal is known.
        """
        if is_cascade(act):
            return app("complete", act)
        goals = self._about("Goal", act)
        return goals[0] if goals else None

    def _about(self, frame: str, act: Term) -> list[Term]:
        """The ``x`` for which ``frame(act, x)`` is believed or derivable, sorted.

        ``Goal``, ``Precondition``, ``Effect``, ``ActPlan``, ``GoalPlan``. A question nothing
        could answer (no such belief was ever held, no rule concludes one: the
        preconditions of a cascade, usually) is not asked. The act's descriptor (each
        frame's answers, with its question) serves again as long as the reasoner's answers
        it was made of stand: the knowledge base's change keys say when they no longer do
        (issue 17). A question an adopted ``ifdo`` could wonder about is asked again,
        unless the executive is reacting to an event (it wonders about nothing then).
        While it reacts to an event, a question asked before is answered by its compiled
        answer, kept until a belief it rests on changes (:mod:`.compiled`).
        """
        key = (frame, act)
        frames = self._frames
        since = -1  # the compiled answers' count of changes when this began (-1: not compiled)
        if frames is not None and not self._draining and not self._ifdo_keyed((False, frame, 2)):
            # (Between reactions, as an act's end is reported: no ifdo could wonder about
            # it, so its compiled answer serves as it does while reacting.)
            compiled = frames.answers.get(key)
            if compiled is not None:
                return list(compiled)
        elif frames is not None and self._draining:
            compiled = frames.answers.get(key)
            if compiled is not None:
                return list(compiled)
            seen = frames.seen
            if key in seen:
                since = frames.changes
            elif len(seen) < MAX_SEEN:
                seen.add(key)  # compiled the second time it is asked (CompiledFrames.first)
            else:
                frames.first(key)
        known = self._descriptors.get(key)
        if known is not None and (self._draining or not self._ifdo_on(known[0])):
            # (Looked up first: a descriptor stands only while the rules and the beliefs it
            # was made of are the same, so a question it answers cannot be one of none.)
            query, token, kept = known
            if self.reasoner.stands(query, token):
                if since >= 0:
                    frames.put(key, (frame, "2"), kept, since)  # type: ignore[union-attr]
                return list(kept)
        head = (
            act.functor if isinstance(act, App) else act.name if isinstance(act, Constant) else None
        )
        if head is not None and (self.reasoner.never_about(frame, 2, head) or (
                frames is not None and (frame, "2", head) not in self.kb.changed
                and frames.never_concluded((frame, "2"), head))):
            # (No such belief was ever held, and no rule concludes one about such an act.)
            if since >= 0:
                frames.put(key, (frame, "2"), (), since)  # type: ignore[union-attr]
            return []
        query = known[0] if known is not None else app(frame, act, _X)
        answers = self._answers(query, 1)
        token = self.reasoner.remembered(query)
        if token is not None:
            if len(self._descriptors) >= MAX_DESCRIPTORS:
                self._descriptors.clear()
            self._descriptors[key] = (query, token, tuple(answers))
        if since >= 0:
            frames.put(key, (frame, "2"), tuple(answers), since)  # type: ignore[union-attr]
        return answers

    def _ifdo_on(self, query: Term) -> bool:
        """Is an ``ifdo`` policy adopted whose condition is like ``query``?

        The executive must then hear of the question (:meth:`~.policies.Policies._wondered`).
        """
        key = literal_key(query)
        return key is not None and self._ifdo_keyed(key)

    def _ifdo_keyed(self, key: tuple[bool, str, int]) -> bool:
        """Is an ``ifdo`` policy adopted whose condition has the literal key ``key``?"""
        by = self._by_condition
        return bool(by) and any(p.kind == "ifdo" for p in by.get(key, ()))

    def _ask(self, query: Term) -> list[Term]:
        """The reasoner's answers to ``query``.

        What it answered serves again while it stands, as an act's descriptor does
        (:meth:`_about`); while the executive reacts to an event, a question asked before is
        answered by its compiled answer, as a descriptor's question is (the questions of
        abandoning and keeping acts, asked again at every change of belief).
        """
        frames = self._frames
        since = -1  # as in _about: the compiled answers' count of changes, when compiled
        key = ("?", query)
        if frames is not None and self._draining:
            compiled = frames.answers.get(key)
            if compiled is not None:
                return list(compiled)
            seen = frames.seen
            if key in seen:
                since = frames.changes
            elif len(seen) < MAX_SEEN:
                seen.add(key)  # (compiled the second time, once its answer stood)
            else:
                frames.first(key)
        known = self._asked.get(query)
        if known is not None and (self._draining or not self._ifdo_on(query)) \
                and self.reasoner.stands(query, known[0]):
            if since >= 0:
                frames.put(key, query, known[1], since)  # type: ignore[union-attr]
            return list(known[1])
        answers = self.reasoner.ask(query)
        token = self.reasoner.remembered(query)
        if token is not None:
            if len(self._asked) >= MAX_DESCRIPTORS:
                self._asked.clear()
            self._asked[query] = (token, tuple(answers))
        return answers

    def _answers(self, query: Term, position: int) -> list[Term]:
        out = [a.args[position] for a in self.reasoner.ask(query) if isinstance(a, App)]
        return out if len(out) <= 1 else sorted(set(out), key=str)

    def _holds(self, p: Term) -> bool:
        """Is ``p`` believed or derivable?

        What the reasoner answered serves again while it stands, as an act's descriptor
        does (:meth:`_about`); while the executive reacts to an event, a proposition asked
        about before is answered by its compiled answer, as a descriptor's question is.

        A ground atom that no rule concludes (nor its negation) and that no ``ifdo`` hears
        is answered by the knowledge base at once (:meth:`_told_only`).
        """
        kb = self.kb
        if p in kb.hypotheses or p in kb.derived:
            return True
        frames = self._frames
        if frames is not None and self._told_only(p):
            return kb.believes(p)
        since = -1  # as in _about: the compiled answers' count of changes, when compiled
        if frames is not None and not self._draining and not self._ifdo_on(p):
            compiled = frames.answers.get(p)  # (between reactions: as in _about)
            if compiled is not None:
                return compiled  # type: ignore[no-any-return]
        elif frames is not None and self._draining:
            compiled = frames.answers.get(p)
            if compiled is not None:
                return compiled  # type: ignore[no-any-return]
            seen = frames.seen
            if p in seen:
                since = frames.changes
            elif len(seen) < MAX_SEEN:
                seen.add(p)  # (compiled the second time, once its answer stood)
            else:
                frames.first(p)
        known = self._held.get(p)
        if known is not None and (self._draining or not self._ifdo_on(p)) \
                and self.reasoner.stands(p, known[0]):
            if since >= 0:  # (compiled once its answer stood: one that changes is not worth it)
                frames.put(p, p, known[1], since)  # type: ignore[union-attr]
            return known[1]
        held = self.reasoner.holds(p)
        token = self.reasoner.remembered(p)
        if token is not None:
            if len(self._held) >= MAX_DESCRIPTORS:
                self._held.clear()
            self._held[p] = (token, held)
        return held

    def _told_only(self, p: Term) -> bool:
        """Is ``p`` a ground atom that only a belief can make hold, and no ``ifdo`` hears of?

        No rule concludes it or its negation: the reasoner would answer it from the
        knowledge base's index (a member of a believed set argument included,
        :meth:`~sneps.kb.KnowledgeBase.believes`), deriving nothing; asked while no
        ``ifdo`` could wonder about it, nothing else hears of the question. ``In(F)``,
        ``Facing(D)``, the goals of acts that change at every move.
        """
        k = type(p)
        if k is App:
            key = (False, p.functor, len(p.args))  # type: ignore[attr-defined]
        elif k is Constant and p.kind == "symbol":  # type: ignore[attr-defined]
            key = (False, p.name, 0)  # type: ignore[attr-defined]
        else:
            return False
        by = self.reasoner._by_conclusion  # (what ask looks at first, the same way)
        if by.get(key) or by.get((True, key[1], key[2])) or not p.is_ground:
            return False
        return self._draining or not self._ifdo_keyed(key)

    def _known(self, p: Term) -> bool:
        return bool(self.reasoner.ask(p))

    def _choose(self, options: list[Term]) -> Term:
        return options[0] if len(options) == 1 else self.rng.choice(options)

    def _primitive_modality(self, act: Term) -> str | None:
        if self.body is None:
            return None
        return self.body.modality_of(act)

    def _is_mental(self, act: Term) -> bool:
        return isinstance(act, App) and act.functor in MENTAL

    def _untell(self, p: Term) -> None:
        if self.kb.is_hypothesis(p):
            self.reasoner.untell(p)

    def _believe(self, p: Term) -> None:
        """``believe``: the negation, if told, is withdrawn first (as in SNePS 2.8)."""
        comp = complement(p)
        if self.kb.is_hypothesis(comp):
            self.reasoner.untell(comp)
        self.reasoner.tell(p, forward=True)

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

    def _warn(self, message: str, *cause: Any) -> None:
        """Emit a warning, with its cause for a language layer.

        ``cause`` (a kind and its terms, ``("no-goal-plan", goal)``) lets a language layer say it in
        the agent's words: it goes in the record's ``_cause``, which no log keeps (issue 18).
        """
        self.emit({"type": "warning", "message": message, **({"_cause": cause} if cause else {})})

    def _trace(self, text: str) -> None:
        """A trace record, when tracing (callers test :attr:`trace` first: no text made)."""
        if self.trace:
            self.emit({"type": "trace", "text": text})
