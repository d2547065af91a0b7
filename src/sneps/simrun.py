"""SNePSLOG on a simulated body: ``sneps run FILE --acts MODULE.py``, where MODULE gives a body.

An acts module (the user's own Python file, named on the command line) may define, beside
``ACTS`` (instantaneous primitive acts, attached with ``attach-primaction``), ``BODY``: a
:class:`~sneps.simbody.SimBody` subclass, or any function of a SimPy environment that
returns one. ``sneps run`` then runs the file's commands on that body in simulated time:

- the body's primitive acts are durative SimPy processes, on the body's modalities (one
  act at a time on each; ``also_uses`` for an act that needs another one still);
- after each command (a ``perform``, a belief told that fires a policy...), the world runs
  until nothing is left to do: every act started has ended, been stopped or failed, and
  every percept has been delivered. What the body senses meanwhile is believed, with
  forward inference, so a ``wheneverdo`` fires in the middle of an act, and the
  priorities (``Holds(p-higher(a, b), NOW)``) decide whether the act going on is stopped
  (it is started again later, and goes on from the progress the world kept);
- the body's ``initial_beliefs`` are told before the file's first command;
- what the body says in the world's voice (:meth:`~sneps.simbody.SimBody.world`) is
  printed between asterisks (a ``world`` record with its time ``t`` with ``--jsonl``);
  with ``--trace``, its percepts too, with their time;
- a world still busy after :data:`MAX_TIME` simulated seconds is cut short with a warning.

Nothing in a SNePSLOG file is evaluated: the module is code the user names on the command
line, as ``ACTS`` is.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import simpy

from .errors import SnepsError
from .records import Heard
from .session import PrimitiveAct, Record, Session
from .session.acts import _acts_of, import_acts_module  # the same rules as ``load_acts``
from .simbody import SimBody

__all__ = ["MAX_TIME", "ActsModule", "SimulatedWorld", "load_acts_module", "simulate"]

MAX_TIME = 100_000.0
"""Simulated seconds after which a world still busy is cut short (with a warning)."""

BodyFactory = Callable[[simpy.Environment], SimBody]
"""What ``BODY`` is: a SimBody subclass, or a function of the environment making one."""


@dataclass
class ActsModule:
    """What an acts module gives: its primitive acts by name, and its body, if any."""

    acts: dict[str, PrimitiveAct] = field(default_factory=dict)
    body: BodyFactory | None = None


def load_acts_module(path: str) -> ActsModule:
    """The ``ACTS`` (or ``register()``) and ``BODY`` of the Python module file ``path``.

    A module with a ``BODY`` needs no ``ACTS``; one with neither is refused
    (:class:`~sneps.errors.SnepsError`).
    """
    module = import_acts_module(path)
    body = getattr(module, "BODY", None)
    if body is not None and not callable(body):
        raise SnepsError(f"--acts {path}: BODY must be a SimBody subclass or a function of a "
                         "SimPy environment returning a body")
    has_acts = getattr(module, "ACTS", None) is not None or callable(
        getattr(module, "register", None)
    )
    if not has_acts and body is None:
        raise SnepsError(f"--acts {path}: the module must define ACTS (a dict of name to "
                         "function) or BODY (a SimBody)")
    if not has_acts:
        return ActsModule({}, body)
    return ActsModule(_acts_of(module, path), body)


class SimulatedWorld:
    """A body in a SimPy environment serving a session's executive (see the module's text).

    Called after each command of the session, it runs the world until it is quiet.
    """

    def __init__(self, session: Session, make_body: BodyFactory, limit: float = MAX_TIME) -> None:
        self.session = session
        self.env = simpy.Environment()
        body = make_body(self.env)
        if not isinstance(body, SimBody):
            raise SnepsError("--acts: BODY did not make a SimBody (sneps.simbody.SimBody)")
        self.body = body
        self.limit = limit
        self.cut = False
        executive = session.executive
        executive.body = body
        body.bind(executive, Heard(self._record, self._hears))
        for p in body.initial_beliefs():
            from .simbody import as_term

            session.reasoner.tell(as_term(p), forward=True)
        executive.settle()

    def __call__(self) -> None:
        """Run the world until every act is over and every percept delivered."""
        ex, env = self.session.executive, self.env
        while not (ex.idle() and not self.body.busy()):
            when = env.peek()
            if when == float("inf"):
                return
            if when > self.limit:
                if not self.cut:
                    self.cut = True
                    self.session.warn(f"the world was cut short at {self.limit:g} s of simulated "
                                       f"time, with {', '.join(map(str, ex.ongoing())) or 'acts'} "
                                       "still under way")
                return
            env.step()

    def _hears(self, kind: str) -> bool:
        """Would a body's record of type ``kind`` be heard (a percept: only when tracing)?"""
        return kind != "percept" or self.session.trace_acting

    def _record(self, r: dict[str, Any]) -> None:
        s = self.session
        t = round(float(self.env.now), 6)
        if r.get("type") == "world":
            s.emit(Record("world", s.line, s.file, text=str(r.get("text", "")), extra={"t": t}))
        elif r.get("type") == "percept" and s.trace_acting:
            s.emit(Record("trace", s.line, s.file,
                          text=f"t={t:g} percept {r.get('percept')}: {r.get('prop')}"))


def simulate(session: Session, make_body: BodyFactory, limit: float = MAX_TIME) -> SimulatedWorld:
    """Give ``session`` the body ``make_body`` makes, in simulated time.

    The world runs after each of its commands (``session.after_command``).
    """
    world = SimulatedWorld(session, make_body, limit)
    session.after_command = world
    return world
