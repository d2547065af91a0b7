"""Bodies on SimPy: a base class that gets the timing of a body right.

A body is the perceptuo-motor level between the acting executive and a world: it turns the
primitive acts the executive starts into processes of the world, and what the world lets
the agent sense into beliefs. :class:`SimBody` does the parts every SimPy body must get
right, so that a body is a table of acts and a few generators::

    class LampBody(SimBody):
        acts = {"Switch-on": Act("hand"), "Walk-to": Act("legs")}

        def __init__(self, env, house):
            super().__init__(env)
            self.house = house

        def initial_beliefs(self):
            return ["Dark"]

        def do_switch_on(self, act):
            yield from self.work(act, 2.0)          # resumable: progress is kept
            self.house.lit = True
            self.sense("light", believe=["Lit"], retract=["Dark"])

        def do_walk_to(self, act, room):            # arguments: the names of act's args
            ...

The contract of a body (the ``Body`` protocol of :mod:`sneps.acting.executive`)
-------------------------------------------------------------------------------

``modality_of(act)``
    The modality (``"locomotion"``, ``"speech"``, ...) an act of the body runs on, or None
    when the act is not one of the body's primitive acts. The executive runs at most one
    act on each modality at a time; an act waits for its modality (and for the others it
    ``also_uses``) to be free.
``start(act)``
    Begin the act. It must not block, and it must not call back into the executive before
    it returns: the executive is in the middle of a decision. (Here: the act's generator
    becomes a SimPy process, which first runs when SimPy gets to it in this instant.)
``stop(act)``
    Ask for the act to be stopped: a higher priority has come (Section 4.2 of the paper).
    A stopped act is *not* given up: it is in the rest of the decision and will be started
    again later, with ``start(act)`` once more. The world keeps its progress (a robot
    stopped half-way stays half-way; a half-done job is half done): see :meth:`work`.
    ``stop`` may come in the very instant the act started, and may come for an act that has
    just finished but whose end is not reported yet (then the end is reported, not a stop).
``executive.ended(act, phase, reason=None)``
    The body calls it **exactly once for each start**, with ``"end"`` (the act's process
    returned), ``"fail"`` (it could not be done: :class:`ActFailed`, with its reason) or
    ``"stop"`` (it was stopped); never from inside ``start`` or ``stop``. What the body
    perceived during the act is delivered *before* its end (the executive checks the
    act's goal when it ends: ``Goal(Go(hall), In(hall))`` needs ``In(hall)`` believed).
``executive.perceive(beliefs, retractions, settle)``
    Percepts. Everything sensed in one instant is delivered together, once, after the
    process that sensed it has yielded: if it were delivered from inside that process, a
    priority it raises could make the executive stop that very act, SimPy would refuse to
    interrupt the running process (``RuntimeError``), and the act would fail.

The SimPy pitfalls this class handles
-------------------------------------

- **A stop in the same instant as its start** is deferred to the next event of that
  instant: interrupting a process that has not run yet throws the interrupt before its
  first ``yield``, outside any ``try``, and the act fails instead of stopping. A stop asked
  from inside the act's own process is deferred the same way.
- **Percepts are queued** by :meth:`sense` and delivered by a zero-delay event, after the
  sensing process yields, all the percepts of the instant in one ``perceive`` (one
  situation, one decision: "I am in Z4 and the battery is low"); those sensed by an act
  that has just finished go with its end.
- **A start that cannot begin** (no such act, a modality taken, bad arguments) is reported
  as a failure in the next event, not from inside ``start``.
- **Resumable durative acts**: :meth:`work` waits for what is left of a job and keeps how
  much was done when the act is stopped, so the act started again goes on from there.
- **Events** (a doorbell ring, an explosion) can be believed for the instant they happen
  only (``sense(..., event=True)``): withdrawn just after everything of that instant.

An act's generator is the method named by its :class:`Act` (``do_`` and the act's name in
lower case with ``-`` as ``_`` by default: ``Switch-on`` is ``do_switch_on``); it is called
with the act term and the names of its arguments. It returns to end the act, raises
:class:`ActFailed` to fail it, and lets ``simpy.Interrupt`` through when stopped (use
``try``/``finally`` to leave the world consistent; :meth:`work` keeps the progress). A
generator that catches the interrupt and returns has ended its act: that is an ``end``.
"""

from __future__ import annotations

import functools
import heapq
from collections.abc import Callable, Generator, Hashable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, cast

import simpy

from .acting.executive import Executive
from .snepslog import parse_term
from .terms import App, Constant, Term, act_name

__all__ = ["Act", "ActFailed", "ActProcess", "SimBody", "EVENT_LASTS", "ends_alone", "park"]

ActProcess = Generator[simpy.Event, Any, Any]
"""What an act's generator is: a SimPy process body."""

Record = Callable[[dict[str, Any]], None]

EVENT_LASTS = 1e-6
"""How long an event percept stays believed (simulated seconds): the instant it happens."""


@dataclass(frozen=True)
class Act:
    """One primitive act of a body.

    The modality it runs on, the name of the generator method that does it (default
    ``do_<name>``), and the other modalities it needs free (``also_uses``: an arm that works
    only while the base stands still).
    """

    modality: str
    run: str | None = None
    also_uses: tuple[str, ...] = ()


class ActFailed(Exception):
    """Raised from an act's generator: the act cannot be done (``reason`` is logged)."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


@functools.lru_cache(maxsize=1024)
def _parsed(text: str) -> Term:
    return parse_term(text)


def as_term(p: Term | str) -> Term:
    """A proposition given as a term or as SNePSLOG text (parsed once per text)."""
    return _parsed(p) if isinstance(p, str) else p


def _arg_name(t: Term) -> str:
    return t.name if isinstance(t, Constant) else str(t)


class SimBody:
    """A body whose primitive acts are SimPy processes (see the module's text).

    Subclasses set :attr:`acts` (functor -> :class:`Act`) and write one generator per act;
    they call :meth:`sense` for percepts and may override :meth:`initial_beliefs`. The
    executive is bound with :meth:`bind` (the :class:`~sneps.agent.Agent` does it).
    """

    acts: ClassVar[Mapping[str, Act]] = {}

    def __init__(self, env: simpy.Environment) -> None:
        self.env = env
        self.executive: Executive | None = None
        self.record: Record = lambda r: None
        self._hears: Callable[[str], bool] | None = None  # (sneps.records.Heard)
        self._procs: dict[Term, simpy.Process] = {}
        self._started_at: dict[Term, float] = {}
        self._stopping: set[Term] = set()
        self._modalities: dict[str, Term] = {}
        self._progress: dict[Hashable, float] = {}
        self._beliefs: list[Term] = []
        self._retractions: list[Term] = []
        self._settle_due = False
        self._settle_event: simpy.Event | None = None
        self._parked = env.event()  # never triggered: what processes over for the body wait on
        self._events: list[Term] = []
        self._events_due = False

    def bind(self, executive: Executive, record: Record | None = None) -> None:
        """Serve ``executive``; ``record`` receives the body's ``percept`` records.

        A :class:`~sneps.records.Heard` ``record`` gets only the records it hears.
        """
        self.executive = executive
        if record is not None:
            self.record = record
            self._hears = getattr(record, "hears", None)

    # ------------------------------------------------------------------ what it knows

    def initial_beliefs(self) -> list[Term | str]:
        """What the agent senses of itself and its world at the start.

        Told before the agent's first decision. None by default.
        """
        return []

    def has_act(self, name: str) -> bool:
        """Is ``name`` one of the body's primitive acts (for knowledge checks)?"""
        return name in self.acts

    def busy(self) -> bool:
        """Are percepts of this instant still to be delivered (or events withdrawn)?"""
        return self._settle_due or self._events_due

    def ongoing(self) -> list[Term]:
        """The acts whose processes are running, in the order they started."""
        return list(self._procs)

    # ------------------------------------------------------------------ the Body protocol

    def modality_of(self, act: Term) -> str | None:
        """The modality of ``act``, or None when it is not one of the body's acts."""
        spec = self.acts.get(act_name(act))
        return spec.modality if spec is not None else None

    def also_uses(self, act: Term) -> tuple[str, ...]:
        """The other modalities ``act`` needs to be still."""
        spec = self.acts.get(act_name(act))
        return spec.also_uses if spec is not None else ()

    def start(self, act: Term) -> None:
        """Begin ``act`` as a SimPy process (failing soon when the body has no such act)."""
        spec = self.acts.get(act_name(act))
        if spec is None:
            self._fail_soon(act, f"{act} is not an act of this body")
            return
        busy = self._modalities.get(spec.modality)
        if busy is not None:
            self._fail_soon(act, f"the {spec.modality} modality is busy with {busy}")
            return
        method = getattr(self, spec.run or _method_name(act_name(act)), None)
        if method is None:
            self._fail_soon(act, f"the body has no generator for {act}")
            return
        args = [_arg_name(a) for a in act.args] if isinstance(act, App) else []
        try:
            gen = method(act, *args)
        except (TypeError, ValueError, KeyError, ActFailed) as err:
            reason = err.reason if isinstance(err, ActFailed) else f"{act} cannot be done: {err}"
            self._fail_soon(act, reason)
            return
        self._modalities[spec.modality] = act
        self.on_start(act)
        proc = self.env.process(self._process(act, gen, spec.modality))
        self._procs[act] = proc
        self._started_at[act] = self.env.now
        proc.callbacks.append(functools.partial(self._finished, act, spec.modality))

    def stop(self, act: Term) -> None:
        """Interrupt ``act``'s process, unless it is over or being stopped already."""
        proc = self._procs.get(act)
        if proc is None or not proc.is_alive or act in self._stopping:
            return  # over already (its end will be reported), or being stopped
        self._stopping.add(act)
        if self._started_at.get(act) == self.env.now or self.env.active_process is proc:
            self._later(lambda: proc.interrupt("stop")
                        if proc.is_alive and self._procs.get(act) is proc else None)
        else:
            proc.interrupt("stop")

    # ------------------------------------------------------------------ hooks

    def on_start(self, act: Term) -> None:
        """Called as ``act`` starts, before its process first runs.

        Beliefs an act ends when it starts can be withdrawn here with :meth:`sense`.
        """

    def on_end(self, act: Term, phase: str) -> None:
        """Called as ``act`` is over, before its percepts are delivered and its end reported.

        ``end``, ``fail`` or ``stop``. What the body senses after every act.
        """

    # ------------------------------------------------------------------ for the acts

    def sense(
        self,
        kind: str,
        believe: Iterable[Term | str] = (),
        retract: Iterable[Term | str] = (),
        *,
        event: bool = False,
    ) -> None:
        """A percept of kind ``kind``.

        ``believe`` now holds, ``retract`` no longer does. Delivered with the other percepts
        of the instant, after the current process yields (or with the end of the act that
        sensed it). A later percept of the instant wins: its retraction cancels an earlier
        pending belief. ``event``: believed for the instant only.
        """
        beliefs = [as_term(b) for b in believe]
        retractions = [as_term(r) for r in retract]
        if retractions:
            self._beliefs = [b for b in self._beliefs if b not in retractions]
        if self._hears is None or self._hears("percept"):  # (no record built for no one)
            for b in beliefs:
                self.record({"type": "percept", "percept": kind, "prop": str(b)})
            if not beliefs:
                self.record({"type": "percept", "percept": kind,
                             "prop": ", ".join(f"~{r}" for r in retractions)})
        self._retractions.extend(retractions)
        self._beliefs.extend(beliefs)
        if event:
            self._events.extend(beliefs)
        if not self._settle_due:
            self._settle_due = True
            self._settle_event = self._later(self._settle)

    def world(self, text: str) -> None:
        """A line in the world's own voice (``The robot stops in the corridor.``).

        A ``world`` record. An :class:`~sneps.agent.Agent` puts it in its transcript too
        (``**...**``); ``sneps run --acts`` prints it (:mod:`sneps.simrun`).
        """
        self.record({"type": "world", "text": text})

    def work(self, key: Hashable, seconds: float) -> ActProcess:
        """Wait until ``seconds`` of work on ``key`` are done, counting the work done before a stop.

        Usually the act. ``yield from self.work(act, 5.0)`` stopped after 2 s waits 3 s when
        the act is started again. The progress is forgotten once the work is done.
        """
        done = self._progress.get(key, 0.0)
        began = self.env.now
        try:
            if seconds - done > 0:
                yield self.env.timeout(seconds - done)
        except simpy.Interrupt:
            self._progress[key] = done + (self.env.now - began)
            raise
        self._progress.pop(key, None)

    def progress(self, key: Hashable) -> float:
        """The seconds of work done on ``key`` so far (0 when none is kept)."""
        return self._progress.get(key, 0.0)

    # ------------------------------------------------------------------ the machinery

    def _later(self, f: Callable[[], Any], delay: float = 0.0) -> simpy.Event:
        """Call ``f`` from an event of its own (after the current process yields)."""
        ev = self.env.timeout(delay)
        ev.callbacks.append(lambda _: f())
        return ev

    def _process(self, act: Term, gen: ActProcess, modality: str) -> ActProcess:
        try:
            yield from gen
        except simpy.Interrupt:
            outcome: tuple[str, str | None] = ("stop", None)
        except ActFailed as err:
            outcome = ("fail", err.reason)
        else:
            # Returned: the act is done, even when a stop was asked in this instant (the
            # deferred interrupt finds the act over and does nothing).
            outcome = ("end", None)
        if not self._ends_alone():
            return outcome  # the process's end event reports it, in its turn
        # Nothing else is due in this instant: the end is reported at once, as the end event
        # would have next, and the process waits for nothing (it is over for the body).
        self._report_end(act, modality, outcome)
        yield park(self._parked)

    def _ends_alone(self) -> bool:
        if not ends_alone(self.env, self._settle_event):
            return False
        if self._settle_event is not None:
            # Taken out of the queue: it would have found the act over and done nothing
            # (the percepts go with the end).
            self._settle_due = False
            self._settle_event = None
        return True

    def _finished(self, act: Term, modality: str, event: simpy.Event) -> None:
        if self._procs.get(act) is not event:
            return  # reported as the act ended (see _process)
        if not event.ok:
            self._forget(act, modality)
            return  # a bug in the act's generator: SimPy raises it from env.step()
        self._report_end(act, modality, cast(tuple[str, 'str | None'], event.value))

    def _forget(self, act: Term, modality: str) -> None:
        self._procs.pop(act, None)
        self._started_at.pop(act, None)
        self._stopping.discard(act)
        if self._modalities.get(modality) is act:
            del self._modalities[modality]

    def _report_end(self, act: Term, modality: str, outcome: tuple[str, str | None]) -> None:
        self._forget(act, modality)
        phase, reason = outcome
        self.on_end(act, phase)
        self._deliver(settle=False)
        ex = self.executive
        assert ex is not None, "a SimBody must be bound to its executive (bind)"
        ex.ended(act, phase, reason)
        self._end_events()

    def _fail_soon(self, act: Term, reason: str) -> None:
        def fail() -> None:
            assert self.executive is not None
            self._deliver(settle=False)
            self.executive.ended(act, "fail", reason)
        self._later(fail)

    def _deliver(self, settle: bool) -> None:
        beliefs, retractions = self._beliefs, self._retractions
        self._beliefs, self._retractions = [], []
        if (beliefs or retractions) and self.executive is not None:
            self.executive.perceive(beliefs, retractions, settle=settle)

    def _settle(self) -> None:
        self._settle_due = False
        self._settle_event = None
        # An act whose process has just returned reports its end later in this instant
        # (its end event is scheduled already): the percepts go with that end.
        if any(not proc.is_alive for proc in self._procs.values()):
            return
        self._deliver(settle=True)
        self._end_events()

    def _end_events(self) -> None:
        if not self._events or self._events_due:
            return
        self._events_due = True

        def withdraw() -> None:
            self._events_due = False
            events, self._events = self._events, []
            assert self.executive is not None
            self.executive.perceive((), events, settle=True)

        self._later(withdraw, EVENT_LASTS)


def ends_alone(env: simpy.Environment, pending: simpy.Event | None = None) -> bool:
    """Is nothing due in this instant of ``env`` but ``pending`` (if given)?

    Called by a process about to end: then its end event would be the very next event, and
    what it would do can be done at once, in the same order. ``pending`` is an event of the
    body's own that would do nothing once the process is over (a delivery of percepts that
    go with the end): when it is the one event due, it is taken out of SimPy's queue.
    """
    now = env.now
    if env.peek() > now:
        return True
    queue = getattr(env, "_queue", None)  # SimPy's event heap: (time, priority, id, event)
    if pending is None or not queue or queue[0][3] is not pending:
        return False
    n = len(queue)
    if (n > 1 and queue[1][0] <= now) or (n > 2 and queue[2][0] <= now):
        return False  # another event in this instant (the heap's second is one of these)
    heapq.heappop(queue)
    return True


def park(never: simpy.Event) -> simpy.Event:
    """The event a process whose act is over for the body waits on for ever: ``never``.

    ``never`` is never triggered; the process parked on it before is let go of (its
    callback taken off), so that nothing refers to it any more and it is freed at once,
    not left to the garbage collector. Nothing may interrupt a parked process.
    """
    never.callbacks.clear()
    return never


def _method_name(functor: str) -> str:
    return "do_" + functor.lower().replace("-", "_")
