"""How an agent runs its world: a step of the simulation at a time, until it is quiet.

:class:`Stepping` is the part of :class:`~sneps.agent.Agent` that steps SimPy: the
reports of an instant are said once it is over, and the act processes the body began in
a step (``body.starts``, :class:`~sneps.simstarts.Starts`) are started right after it, as
SimPy's next step would have (with no ``Initialize`` event of their own).
"""

from __future__ import annotations

from collections.abc import Callable

import simpy

from .acting.executive import Executive
from .english import Reporter
from .simstarts import Starts

__all__ = ["Stepping"]


class Stepping:
    """The stepping of an agent's world (a part of :class:`~sneps.agent.Agent`)."""

    env: simpy.Environment
    executive: Executive
    reporter: Reporter
    limit: float
    on_step: Callable[[], None] | None
    _starts: Starts | None
    _busy: Callable[[], bool] | None
    _quiet_hook: Callable[[], bool] | None
    _cut_at: float | None

    def quiet(self) -> bool:
        """Nothing is left to do.

        The executive is idle, the body has no percept of this instant left to deliver, and
        the world's ``quiet`` hook agrees.
        """
        busy = self._busy
        return (self.executive.idle() and not (busy is not None and busy())
                and (self._quiet_hook is None or self._quiet_hook()))

    def step(self) -> None:
        """One event of the simulation (the reports of an instant are said once it is over).

        The act processes begun in it start right after it when theirs would be the next
        step (:attr:`on_step` is called after each, as after a step).
        """
        env = self.env
        if self.reporter._pending and env.peek() > env.now:  # (flush has something to say)
            self.reporter.flush()
        starts = self._starts
        if starts is None:
            env.step()
        else:
            starts.open = starts.usable
            try:
                env.step()
            except BaseException:
                starts.requeue()
                raise
            finally:
                starts.open = False
        if self.on_step is not None:
            self.on_step()
        while starts is not None and starts.waiting and starts.run_due(self._steps_on):
            if self.on_step is not None:
                self.on_step()

    def _step_between(self) -> None:
        """A step of SimPy between the agent's runs (no :attr:`on_step`, as SimPy's own)."""
        starts = self._starts
        if starts is None:
            self.env.step()
            return
        starts.open = starts.usable
        try:
            self.env.step()
        except BaseException:
            starts.requeue()
            raise
        finally:
            starts.open = False
        while starts.waiting and starts.run_due(self._steps_on):
            if self.on_step is not None:
                self.on_step()

    def _steps_on(self) -> bool:
        """Would the agent step on in this instant (not quiet, within the time limit)?"""
        return self.env.now <= self.limit and not self.quiet()

    def run_until_quiet(self, limit: float | None = None) -> bool:
        """Run the world until :meth:`quiet`.

        False when the time limit (default :attr:`limit`) came first, or the world ran out
        of events with the agent not idle.
        """
        if limit is None:
            limit = self.limit
        while not self.quiet():
            when = self.env.peek()
            if when == float("inf"):
                self.reporter.flush()
                return self.executive.idle()
            if when > limit:
                self.reporter.flush()
                self._cut_at = when
                return False
            self.step()
        self.reporter.flush()
        return True

    def advance(self, until: float) -> None:
        """Run the world up to simulated time ``until`` (or until it is quiet)."""
        while not self.quiet() and self.env.peek() <= until:
            self.step()
        self.reporter.flush()
