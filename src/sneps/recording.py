"""How an agent's records reach its event log and its transcript.

:class:`Recording` is the part of :class:`~sneps.agent.Agent` that sends each record (of
the executive, of the body, of its own) to the event log's sink with its time, says the
agent's and the world's lines in the transcript, and turns the executive's warnings a user
can meet into the agent's words (:func:`~sneps.english.troubles.say_trouble`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import simpy

from .acting.executive import Executive
from .english import Lexicon, Reporter
from .english.troubles import say_trouble
from .inference import Reasoner
from .records import Line, Sink, silent
from .terms import Term, is_rule

__all__ = ["Recording"]


class Recording:
    """The records and transcript lines of an agent (a part of :class:`~sneps.agent.Agent`)."""

    sink: Sink | None
    env: simpy.Environment
    line: Line
    reporter: Reporter
    executive: Executive
    reasoner: Reasoner
    _begun: set[Term]
    _unbegun: set[Term]
    _logged: set[Term]
    _given_up: Callable[[Term], None]
    words: Callable[[], Lexicon]

    def record(self, r: dict[str, Any]) -> None:
        """Send a record to the event log, with the time.

        Keys beginning with ``_``, the executive's terms, are left out.
        """
        if self.sink is not None:
            fields = {k: v for k, v in r.items() if not k.startswith("_")}
            self.sink({"t": round(float(self.env.now), 6), **fields})

    def world_line(self, text: str) -> None:
        """A line of the world's own voice (``**The robot is ...**``).

        In the transcript, after what the agent had yet to say, and in the log (``world``).
        """
        reporter = getattr(self, "reporter", None)  # the world may speak while we set up
        if reporter is not None and reporter._pending:  # (what flush would say: none, often)
            reporter.flush()
        if self.sink is not None:
            self.record({"type": "world", "text": text})
        if self.line is not silent:
            self.line("world", text)

    def _hears_body(self, kind: str) -> bool:
        """Would a record of the body of type ``kind`` be heard now (the world's lines are)?"""
        return kind == "world" or self.sink is not None

    def _body_record(self, r: dict[str, Any]) -> None:
        """A record of the body: a line in the world's voice goes to the transcript too."""
        if r.get("type") == "world":
            self.world_line(str(r.get("text", "")))
        elif self.sink is not None:
            self.record(r)

    def _say(self, text: str) -> None:
        if self.sink is not None:
            self.record({"type": "say", "text": text})
        if self.line is not silent:
            self.line("agent", text)

    def _warning(self, message: str) -> None:
        if self.sink is not None:
            self.record({"type": "warning", "message": message})
        if self.line is not silent:
            self.line("warning", message)

    def _executive_record(self, r: dict[str, Any]) -> None:
        kind = r["type"]
        if kind == "act":
            if self.sink is not None:
                self.record(r)
            term, phase = r["_term"], r["phase"]
            if phase == "start":
                self._begun.add(term)
                if self._unbegun:
                    self._unbegun.difference_update(self.executive.done_for(term))
            elif phase in ("end", "fail", "abort"):
                begun = term in self._begun
                self._begun.discard(term)
                if phase == "abort" and self._unbegun and self.executive.aborted_task:
                    self._given_up(term)
                if phase == "abort" and not begun:
                    return  # "I gave up ..." only of an act it had begun
            if "goal" not in r:  # an act that ended without its goal is not reported done
                self.reporter.act(phase, term)
        elif kind == "warning":
            self._trouble(r)
        elif kind == "say":
            self._say(r["text"])
        elif self.sink is not None:
            self.record(r)

    def _trouble(self, r: dict[str, Any]) -> None:
        """A warning of the executive, said in the agent's words where a user can meet it.

        One a user can meet by a command is said in the agent's words
        (:func:`~sneps.english.troubles.say_trouble`), the engine's words kept in the event log (and
        in the transcript with ``trace``); any other is a warning.
        """
        said = say_trouble(r.get("_cause"), self.words())
        if said is None:
            self._warning(r["message"])
            return
        self.reporter.flush()
        self.record({"type": "warning", "message": r["message"]})
        if self.executive.trace:
            self.line("warning", r["message"])
        self._say(said)

    def _believed(self, p: Term) -> None:
        if self.sink is not None and self.reasoner.kb.is_hypothesis(p) and not is_rule(p):
            self._logged.add(p)
            self.record({"type": "belief", "op": "assert", "prop": str(p)})
        self.reporter.believed(p)

    def _disbelieved(self, p: Term) -> None:
        if self._logged and p in self._logged:
            self._logged.discard(p)
            self.record({"type": "belief", "op": "retract", "prop": str(p)})

