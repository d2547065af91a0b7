"""Running SNePSLOG commands: the engine behind ``sneps run`` and the ``: `` prompt.

A :class:`Session` owns a knowledge base and its reasoner and carries out parsed
:class:`~sneps.snepslog.Command` objects one by one. Everything it has to say (answers,
what ``say`` prints, warnings, listings, trace lines) goes out as :class:`Record` objects
through one callback, so that the command line can print them as text or as JSON Lines and
tests can collect them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from .acting.executive import Executive
from .errors import SnepsError
from .inference import Reasoner
from .kb import KnowledgeBase
from .snepslog import Command, parse
from .terms import Term

__all__ = ["Record", "Session"]


@dataclass
class Record:
    """One thing the session reports. ``type`` is ``answer``, ``say``, ``warning``,
    ``listing`` or ``trace``; the other fields are filled as the type needs."""

    type: str
    line: int | None = None
    file: str | None = None
    query: str | None = None
    answers: list[str] | None = None
    text: str | None = None
    message: str | None = None
    wffs: list[str] | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def to_json(self, with_file: bool) -> dict[str, Any]:
        """The JSON object of CONTRACT section 2 (``file`` only when asked for)."""
        out: dict[str, Any] = {"type": self.type}
        if self.line is not None:
            out["line"] = self.line
        if with_file and self.file is not None:
            out["file"] = self.file
        keys: tuple[str, ...] = () if self.type == "decision" else ("query", "answers", "text", "message", "wffs")
        for key in keys:
            value = getattr(self, key)
            if value is not None:
                out[key] = value
        out.update(self.extra)
        return out


Emit = Callable[[Record], None]


class Session:
    """A knowledge base, its reasoner, and the SNePSLOG commands run against them."""

    def __init__(self, emit: Emit, trace: bool = False) -> None:
        self.emit = emit
        self.trace = trace
        self.kb = KnowledgeBase()
        self.reasoner = Reasoner(self.kb, on_warning=self._warn)
        self.arities: dict[str, int] = {}
        self.file: str | None = None
        self.line: int | None = None
        self.executive = Executive(self.reasoner, emit=self._acting_record, trace=trace)
        if trace:
            self.kb.on_believe(self._trace_belief)

    # ------------------------------------------------------------------ running

    def parse(self, text: str, file: str | None = None) -> list[Command]:
        """Parse a whole text (raises :class:`~sneps.errors.SnepslogSyntaxError`)."""
        return parse(text, file=file, arities=self.arities)

    def run_text(self, text: str, file: str | None = None) -> None:
        """Parse then run a whole text; nothing runs if it does not parse."""
        self.run(self.parse(text, file), file)

    def run(self, commands: Iterable[Command], file: str | None = None) -> None:
        """Carry out parsed commands in order."""
        for command in commands:
            self.file, self.line = file, command.line
            try:
                self.execute(command)
            except SnepsError as err:
                self._warn(err.message)
            except RecursionError:
                # One command too deep for Python's stack is given up on its own line; the
                # script (or the prompt) goes on with the next. A question still gets its
                # answer record (with nothing in it).
                self._warn("this command's term, rule or plan is nested too deeply to be carried out")
                if command.kind in ("ask", "ask-noinfer"):
                    self.emit(Record("answer", command.line, self.file, query=command.text, answers=[]))

    def execute(self, c: Command) -> None:
        """Carry out one command."""
        r = self.reasoner
        kind = c.kind
        if kind == "assert":
            assert c.term is not None
            r.tell(c.term)
            self.executive.settle()  # a policy whose condition now holds acts at once
        elif kind == "assert-forward":
            assert c.term is not None
            r.tell(c.term, forward=True)
            self.executive.settle()
        elif kind in ("ask", "ask-noinfer"):
            assert c.term is not None
            answers = r.ask(c.term, infer=(kind == "ask"))
            self.emit(Record("answer", c.line, self.file, query=c.text, answers=[str(a) for a in answers]))
            self.executive.settle()  # what the question derived may trigger a policy
        elif kind == "perform":
            assert c.term is not None
            self.perform(c.term)
        elif kind == "clearkb":
            r.clearkb()
        elif kind == "clear-infer":
            r.clear_infer()
        elif kind in ("list-asserted-wffs", "list-wffs"):
            wffs = [str(p) for p in self.kb.beliefs()]
            self.emit(Record("listing", c.line, self.file, query=c.text, wffs=wffs))
        elif kind in ("set-mode", "define-frame"):
            pass  # accepted; the parser has recorded a frame's arity
        else:  # pragma: no cover - the parser makes no other kind
            raise SnepsError(f"unknown command {kind}")

    def perform(self, act: Term) -> None:
        """Perform an act with the acting executive, until nothing more is to be done
        (without a body, every primitive act is instantaneous)."""
        self.executive.perform(act)

    def _acting_record(self, r: dict[str, Any]) -> None:
        kind = r["type"]
        if kind == "say":
            self.emit(Record("say", self.line, self.file, text=r["text"]))
        elif kind == "warning":
            self._warn(r["message"])
        elif self.trace:
            if kind == "trace":
                self.emit(Record("trace", self.line, self.file, text=r["text"]))
            elif kind == "decision":
                fields = {k: r.get(k, []) for k in ("acts", "priorities", "top", "stopped")}
                text = "decision: " + "; ".join(
                    f"{k} {{{', '.join(v)}}}" if k != "priorities" else f"{k} {', '.join(v) or '(none)'}"
                    for k, v in fields.items()
                )
                self.emit(Record("decision", self.line, self.file, text=text, extra=fields))
            elif kind == "act":
                text = f"act {r['phase']}: {r['act']}"
                self.emit(Record("trace", self.line, self.file, text=text))

    # ------------------------------------------------------------------ reports

    def _warn(self, message: str) -> None:
        self.emit(Record("warning", self.line, self.file, message=message))

    def _trace_belief(self, p: Term) -> None:
        how = "told" if self.kb.is_hypothesis(p) else "derived"
        self.emit(Record("trace", self.line, self.file, text=f"{how}: {p}"))

