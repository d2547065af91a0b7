"""Act processes begun during an agent's step, started right after it without an event.

A SimPy process begins with an ``Initialize`` event, scheduled urgent in the instant it is
made: one more event, one more step of the simulation, for every act a body starts. When
the act is started in the middle of a step of the :class:`~sneps.agent.Agent` (the
executive deciding on what an event made it believe), the process's first run can be done
right after that step instead, by the agent (:meth:`Starts.run_due`), when its
``Initialize`` event would have been the very next event: what SimPy would have done in
that next step is done, in the same order, with no event. When anything else comes first,
the event is put in SimPy's queue as it would have been (with the same place in it), and
SimPy starts the process in its turn.

:class:`Starts` reads SimPy's private ``Environment._queue`` and ``_eid``; on an
environment without them (or a real-time one) processes are made as usual.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Generator
from typing import Any

import simpy
from simpy.events import URGENT

__all__ = ["Starts"]


class Starts:
    """The act processes of a body whose start waits for the end of the agent's step.

    A body makes its act processes with :meth:`process`. The agent sets :attr:`open` to
    :attr:`usable` for the time of its step of SimPy; then, while :attr:`waiting` has any,
    it calls :meth:`run_due` until it returns False.
    """

    def __init__(self, env: simpy.Environment) -> None:
        self.env = env
        self.usable = type(env) is simpy.Environment and isinstance(
            getattr(env, "_queue", None), list) and hasattr(env, "_eid")
        self.open = False
        self.waiting: list[tuple[int, simpy.Event]] = []  # (its place in the queue, Initialize)

    def process(self, gen: Generator[Any, Any, Any]) -> simpy.Process:
        """A process of ``gen``, started after the step when it is open, else as SimPy does."""
        env = self.env
        if not self.open:
            return env.process(gen)
        kept: dict[simpy.Event, Any] = {}  # Initialize's schedule(event, URGENT), kept
        env.schedule = kept.__setitem__  # type: ignore[method-assign,assignment]
        try:
            proc = env.process(gen)
        finally:
            del env.schedule
        (init,) = kept
        self.waiting.append((next(env._eid), init))  # the place SimPy would have given it
        return proc

    def run_due(self, go_on: Callable[[], bool]) -> bool:
        """Start the first waiting process if its ``Initialize`` would be the next event.

        There must be one (:attr:`waiting`). ``go_on`` says whether the agent would step on
        now (it is not quiet). When it would not, or another event comes first, every
        waiting process is put back in SimPy's queue (:meth:`requeue`) and False is
        returned.
        """
        env = self.env
        eid, init = self.waiting[0]
        queue: list[tuple[Any, ...]] = env._queue  # (time, priority, eid, event): eids differ
        if (queue and queue[0] < (env._now, URGENT, eid)) or not go_on():
            self.requeue()
            return False
        del self.waiting[0]
        callbacks, init.callbacks = init.callbacks, None  # type: ignore[assignment]  # as SimPy
        for callback in callbacks or ():
            callback(init)
        return True

    def requeue(self) -> None:
        """Put the waiting processes' ``Initialize`` events in SimPy's queue, in their places."""
        env = self.env
        for eid, init in self.waiting:
            heapq.heappush(env._queue, (env.now, URGENT, eid, init))
        self.waiting.clear()
