"""A scripted body in simulated time, for testing knowledge bases and the executive.

Each primitive act takes a fixed duration of SimPy time on its modality; when it ends, the
body asserts what the script says it perceives (and withdraws what no longer holds) before
it reports the end, as a real body does. Percepts can also be scheduled at given times, and
an act can be made to fail. Every start, stop and end is recorded in :attr:`ScriptedBody.log`
as ``(time, phase, act)``.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import simpy

from ..snepslog import parse_term
from ..terms import Term, act_name
from .executive import Executive

__all__ = ["ActScript", "ScriptedBody"]


@functools.lru_cache(maxsize=1024)
def _parsed(text: str) -> Term:
    return parse_term(text)


@dataclass
class ActScript:
    """What one primitive act (by functor) does.

    Its modality, its duration, what the body perceives when it ends (``then``) and what
    stops holding (``unless``), and on which of its starts (1-based) it fails instead.
    """

    modality: str = "locomotion"
    duration: float = 1.0
    then: list[str] = field(default_factory=list)
    unless: list[str] = field(default_factory=list)
    fails_on: set[int] = field(default_factory=set)


class ScriptedBody:
    """A body whose acts are scripted (see :class:`ActScript`), on a SimPy clock."""

    def __init__(self, env: simpy.Environment, acts: dict[str, ActScript]) -> None:
        self.env = env
        self.acts = acts
        self.executive: Executive | None = None
        self.log: list[tuple[float, str, str]] = []
        self.starts: dict[str, int] = {}
        self._procs: dict[Term, Any] = {}

    # the Body protocol -------------------------------------------------------

    def modality_of(self, act: Term) -> str | None:
        """The modality of ``act``'s script, or None when the body has no such act."""
        script = self.acts.get(act_name(act))
        return script.modality if script is not None else None

    def start(self, act: Term) -> None:
        """Begin ``act`` as its script says, counting its starts."""
        f = act_name(act)
        self.starts[f] = self.starts.get(f, 0) + 1
        self.log.append((self.env.now, "start", str(act)))
        self._procs[act] = self.env.process(self._run(act, self.acts[f], self.starts[f]))

    def stop(self, act: Term) -> None:
        """Interrupt ``act`` if it is still running."""
        proc = self._procs.get(act)
        if proc is not None and proc.is_alive:
            proc.interrupt("stop")

    # scripting ---------------------------------------------------------------

    def at(self, time: float, beliefs: Iterable[str] = (), retractions: Iterable[str] = ()) -> None:
        """Perceive ``beliefs`` (and stop believing ``retractions``) at ``time``."""
        b = [parse_term(x) for x in beliefs]
        r = [parse_term(x) for x in retractions]

        def percept() -> Any:
            yield self.env.timeout(time - self.env.now)
            self.log.append((self.env.now, "percept", ", ".join(map(str, b))))
            assert self.executive is not None
            self.executive.perceive(b, r)

        self.env.process(percept())

    def run(self, until: float | None = None) -> None:
        """Run the simulation (until nothing is left to happen, or ``until``)."""
        self.env.run(until=until)

    def _run(self, act: Term, script: ActScript, nth: int) -> Any:
        ex = self.executive
        assert ex is not None
        try:
            yield self.env.timeout(script.duration)
        except simpy.Interrupt:
            self._procs.pop(act, None)
            self.log.append((self.env.now, "stop", str(act)))
            ex.ended(act, "stop")
            return
        self._procs.pop(act, None)
        if nth in script.fails_on:
            self.log.append((self.env.now, "fail", str(act)))
            ex.ended(act, "fail", "scripted failure")
            return
        self.log.append((self.env.now, "end", str(act)))
        ex.perceive(
            [_parsed(x) for x in script.then], [_parsed(x) for x in script.unless], settle=False
        )
        ex.ended(act, "end")

