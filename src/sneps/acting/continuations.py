"""Continuations: what waits for an act to be over, and the trampoline that calls them.

Each act is performed with a continuation ``k`` called once with whether the act
succeeded. Continuations call continuations (an act done is its plan done, which is its
caller's step done...): :func:`call` runs them one after the other from a queue, so that
a deep recursion of plans never overflows Python's stack.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

from ..terms import Term

__all__ = [
    "CascadeEnd", "Completing", "K", "Item", "Join", "Once", "PlanLedger", "Planned", "Running",
    "call", "join_all", "loop_frames", "through",
]

K = Callable[[bool], None]
"""A continuation: told once whether the act succeeded."""


class _Trampoline(threading.local):
    queue: deque[tuple[K, bool]] | None = None


_TRAMPOLINE = _Trampoline()


def call(k: K, ok: bool) -> None:
    """Call a continuation, after the ones already being called (see the module)."""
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
class Item:
    """An act scheduled on Σ with the continuations waiting for it."""

    act: Term
    ks: list[K]

    def done(self, ok: bool) -> None:
        """Tell every waiting continuation."""
        for k in self.ks:
            call(k, ok)


@dataclass(eq=False)
class Running(Item):
    """An on-going primitive act in a modality register, with its continuations."""

    modality: str = ""
    stopping: bool = False


@dataclass(eq=False)
class Join:
    """Calls ``then`` once ``expected`` acts have arrived (successfully or not)."""

    expected: int
    then: Callable[[list[bool]], None]
    results: list[bool] = field(default_factory=list)

    def arrive(self, ok: bool) -> None:
        """One more act is over."""
        self.results.append(ok)
        if len(self.results) == self.expected:
            self.then(self.results)


@dataclass(eq=False)
class Once:
    """``k``, told only the first time: the one outcome of an act that two paths may tell.

    A cascade whose first act a decision promoted is over when its first act fails, or when
    its tail, waiting in the rest, is over (done, failed, or given up while the first act
    still runs: "Stop."). Both tell the cascade's continuation through one :class:`Once`,
    so that what waits for the cascade hears of it once.
    """

    k: K
    told: bool = False

    def __call__(self, ok: bool) -> None:
        """Pass the first outcome on to ``k``; later calls do nothing."""
        if not self.told:
            self.told = True
            self.k(ok)


def join_all(n: int, k: K) -> Join:
    """A join telling ``k`` whether all ``n`` acts succeeded."""
    return Join(n, lambda results: k(all(results)))


@dataclass(eq=False)
class PlanLedger:
    """How many continuations of each act done by its plan (:class:`Planned`) still wait.

    A :class:`Planned` made with the ledger counts itself in when made and out when first
    called. An act with none waiting has no continuation a walk of :func:`loop_frames` could
    find, so the walk is not made (counting by subgoals walked 64 frames a goal for nothing).
    ``sure`` turns false, for good, if a continuation is ever called twice: its count is
    then no proof, and every walk is made.
    """

    waiting: dict[Term, int] = field(default_factory=dict)
    sure: bool = True

    def none_waiting(self, act: Term) -> bool:
        """Is no continuation of ``act`` done by its plan waiting (so none can be found)?"""
        return self.sure and act not in self.waiting

    def opened(self, act: Term) -> None:
        """One more continuation of ``act`` waits."""
        self.waiting[act] = self.waiting.get(act, 0) + 1

    def closed(self, act: Term) -> None:
        """One continuation of ``act`` was called."""
        n = self.waiting.get(act, 0) - 1
        if n > 0:
            self.waiting[act] = n
        else:
            self.waiting.pop(act, None)


@dataclass(eq=False)
class Planned:
    """The continuation of an act performed by its plan.

    Once the plan is done, the act is finished (``finish``: its effects believed, its goal
    checked) and ``k`` is told; an act whose plan adopted policies still in force is over
    only once they are done with (``awaits``).
    """

    finish: Callable[[Term], bool]
    act: Term
    k: K
    awaits: Callable[[Term, K], bool] | None = None
    """Whether the act goes on after its plan, through the policies the plan adopted:
    ``awaits(act, k)`` then tells ``k`` once they are done with (issue 18)."""
    ledger: PlanLedger | None = None
    """Where it is counted while it waits (:class:`PlanLedger`)."""
    told: bool = False

    def __post_init__(self) -> None:
        if self.ledger is not None:
            self.ledger.opened(self.act)

    def __call__(self, ok: bool) -> None:
        """Finish ``act`` when it succeeded, then pass the outcome on to ``k``."""
        if self.ledger is not None:
            if self.told:
                self.ledger.sure = False
            else:
                self.ledger.closed(self.act)
        self.told = True
        if ok:
            ok = self.finish(self.act)
            if self.awaits is not None and self.awaits(self.act, self.k):
                return
        self.k(ok)


def through(k: K) -> K:
    """``k`` seen through the continuations that only pass their result on.

    Those are the acts of Σ with one continuation waiting for them.
    """
    while getattr(k, "__func__", None) is Item.done:
        item = k.__self__  # type: ignore[attr-defined]
        if len(item.ks) != 1:
            break
        k = item.ks[0]
    return k


@dataclass(eq=False)
class Completing:
    """``k``, after the mental act ``believe(complete(cascade))`` when the cascade succeeded.

    ``complete`` queues that mental act, with ``k`` to follow it.
    """

    complete: Callable[[Term, K], None]
    cascade: Term
    k: K

    def __call__(self, ok: bool) -> None:
        """Believe the cascade complete when it succeeded, then pass the outcome on."""
        if ok:
            self.complete(self.cascade, self.k)
        else:
            self.k(False)


@dataclass(eq=False)
class CascadeEnd:
    """The continuation of the last act of a cascade: the cascade is over with it.

    ``over(cascade, last, k, ok)`` ends it.
    """

    over: Callable[[Term, Term, K, bool], None]
    cascade: Term
    last: Term
    k: K

    def __call__(self, ok: bool) -> None:
        """End the cascade with the outcome of its last act."""
        self.over(self.cascade, self.last, self.k, ok)


LOOP_WALK = 64
"""Continuations looked through, at most, for the plan of an act already under way."""

Frame = Planned | Completing | CascadeEnd


def loop_frames(k: K, act: Term) -> tuple[Planned | None, list[Frame]]:
    """The continuation of ``act`` done by its plan that ``k`` leads to, and the frames between.

    It is looked for through the continuations that only pass their result on or whose
    work is the same however many times it is done (a cascade's end, ``complete(c)``
    believed, another act's plan done): that continuation and those frames, nearest first;
    (None, frames) when there is none.
    """
    frames: list[Frame] = []
    for _ in range(LOOP_WALK):
        k = through(k)
        if isinstance(k, Planned) and k.act is act:
            return k, frames
        if not isinstance(k, (Planned, Completing, CascadeEnd)):
            break
        frames.append(k)
        k = k.k
    return None, frames


def frame_key(f: Frame) -> tuple[type, Term]:
    """What a frame does, to compare two rounds of a loop."""
    return (type(f), f.cascade if not isinstance(f, Planned) else f.act)
