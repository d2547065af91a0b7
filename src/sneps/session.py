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
from .snebr import BR_MODES, TIE_MODES, BeliefRevision, Choice, Revision
from .snepslog import Command, parse
from .terms import Term, TermSet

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

    def __init__(self, emit: Emit, trace: bool = False, revision: bool = True) -> None:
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
        # ---- contexts and belief revision (SNeBR): begin
        # SNePS 2.8's defaults for modes 1 and 2 (mode 1 is the default): manual revision,
        # manual tie-breaking, null-order. ``ask_user`` (set by an interactive prompt) asks
        # the user; in a file, the lines that follow answer; with neither, revision is auto.
        self.revision = BeliefRevision(
            self.kb, holds=self.reasoner.holds, ask=self.reasoner.ask, choose=self._choose,
            mode="manual", tie_mode="manual", order="null-order",
        )
        self.revising = revision  # False: contradictions are warnings, both stay (the agent's way)
        self.ask_user: Callable[[str], str | None] | None = None
        self._upcoming: list[Command] = []
        self._at = 0
        # ---- contexts and belief revision (SNeBR): end

    # ------------------------------------------------------------------ running

    def parse(self, text: str, file: str | None = None) -> list[Command]:
        """Parse a whole text (raises :class:`~sneps.errors.SnepslogSyntaxError`)."""
        return parse(text, file=file, arities=self.arities)

    def run_text(self, text: str, file: str | None = None) -> None:
        """Parse then run a whole text; nothing runs if it does not parse."""
        self.run(self.parse(text, file), file)

    def run(self, commands: Iterable[Command], file: str | None = None) -> None:
        """Carry out parsed commands in order."""
        outer = (self._upcoming, self._at)
        self._upcoming, self._at = list(commands), 0
        try:
            self._run_upcoming(file)
        finally:
            self._upcoming, self._at = outer

    def _run_upcoming(self, file: str | None) -> None:
        while self._at < len(self._upcoming):
            command = self._upcoming[self._at]
            self._at += 1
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
            self._settle()

    def execute(self, c: Command) -> None:
        """Carry out one command."""
        r = self.reasoner
        kind = c.kind
        if kind in _SNEBR_KINDS:
            self._snebr_command(c)
            return
        if kind == "set-mode":  # ---- SNeBR: each mode's defaults (mode 3: auto, fluent)
            three = c.name == "set-mode-3"
            self.revision.mode = self.revision.tie_mode = "auto" if three else "manual"
            self.revision.order = "fluent" if three else "null-order"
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
            if self._settle():  # a contradiction met on the way: answer what holds after it
                answers = [a for a in answers if self.kb.believes(a)]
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
        if self.revising and message.startswith("contradiction: both "):
            return  # SNeBR reports and revises it (see _settle)
        self.emit(Record("warning", self.line, self.file, message=message))

    # ---- contexts and belief revision (SNeBR): begin

    def _message(self, text: str) -> None:
        self.emit(Record("message", self.line, self.file, text=text))

    def _snebr_command(self, c: Command) -> None:
        """``br-mode``, ``br-tie-mode``, ``set-order`` and the context commands."""
        br, kb, kind, name = self.revision, self.kb, c.kind, c.name
        if kind == "br-mode":
            if name is None:
                self._message(f"Belief revision mode currently set to '{br.mode}'")
            elif name.lower() in BR_MODES:
                br.mode = name.lower()
                self._message(f"Belief revision mode will now be set to '{br.mode}'.")
        elif kind == "br-tie-mode":
            if name is None:
                self._message(f"Entrenchment tie mode currently set to '{br.tie_mode}'")
            elif name.lower() in TIE_MODES:
                br.tie_mode = name.lower()
                self._message(_TIE_TEXT[br.tie_mode])
        elif kind == "set-order":
            order = (name or "").lower()
            if order not in br.orders:
                raise SnepsError(f"set-order: no epistemic ordering named {name} "
                                 f"(known: {', '.join(br.orders)})")
            br.order = order
            self._message(_ORDER_TEXT.get(order, f"The epistemic ordering is now {order}."))
        elif kind == "set-context":
            assert name is not None
            kb.define_context(name, _members(c.term))
        elif kind == "set-default-context":
            assert name is not None
            if name not in kb.contexts:
                raise SnepsError(f"set-default-context: no context named {name}")
            kb.set_context(name)
        elif kind == "add-to-context":
            assert name is not None
            kb.add_to_context(name, _members(c.term))
        elif kind == "remove-from-context":
            assert name is not None
            kb.remove_from_context(name, _members(c.term))
        elif kind == "list-contexts":
            for ctx in kb.contexts:
                self._message(ctx)
        elif kind == "describe-context":
            ctx = name or kb.current_context
            if ctx not in kb.contexts:
                raise SnepsError(f"describe-context: no context named {ctx}")
            hyps = ", ".join(str(h) for h in kb.contexts[ctx])
            self._message(f"(({'assertions'} ({hyps}))\n (restriction nil)\n (named ({ctx})))")
        elif kind == "reply":
            self._warn(f"{name}: an answer, but SNeBR asked no question")

    def _settle(self) -> list[Revision]:
        if not self.revising:
            return []
        done = self.revision.settle()
        for rev in done:
            self._report(rev)
        return done

    def _report(self, rev: Revision) -> None:
        c = rev.contradiction
        fields: dict[str, Any] = {
            "context": self.kb.current_context, "proposition": str(c.proposition),
            "against": str(c.against),
            "supports": [_support(s) for s in c.supports],
            "against_supports": [_support(s) for s in c.against_supports],
            "nogoods": [[str(h) for h in ng] for ng in c.nogoods],
        }
        self.emit(Record("contradiction", self.line, self.file, extra=fields,
                         message=f"contradiction: {c.proposition} and {c.against} in context "
                                 f"{self.kb.current_context}"))
        culprits = ", ".join(str(p) for p in rev.culprits) or "none"
        self.emit(Record("culprit", self.line, self.file, extra={
            "how": rev.how, "culprits": [str(p) for p in rev.culprits],
            "withdrawn": [str(p) for p in rev.withdrawn],
            "extended": [str(p) for p in rev.extended],
        }, message=f"belief revision ({rev.how}): culprit {culprits}; "
                   f"{len(rev.withdrawn)} belief{'' if len(rev.withdrawn) == 1 else 's'} withdrawn"))

    def _choose(self, choice: Choice) -> str | None:
        """SNeBR's question: the user's answer at the prompt, else a reply line that follows
        the command in the file, else None (automatic revision)."""
        text = _dialogue(self, choice)
        if self.ask_user is not None:
            return self.ask_user(text)
        if self._at < len(self._upcoming) and self._upcoming[self._at].kind == "reply":
            answer = self._upcoming[self._at].name
            self._at += 1
            self.emit(Record("message", self.line, self.file, text=text))
            return answer
        return None

    # ---- contexts and belief revision (SNeBR): end

    def _trace_belief(self, p: Term) -> None:
        how = "told" if self.kb.is_hypothesis(p) else "derived"
        self.emit(Record("trace", self.line, self.file, text=f"{how}: {p}"))



# ---- contexts and belief revision (SNeBR): begin

_SNEBR_KINDS = frozenset({
    "br-mode", "br-tie-mode", "set-order", "set-context", "set-default-context",
    "add-to-context", "remove-from-context", "list-contexts", "describe-context", "reply",
})

_TIE_TEXT = {
    "manual": "The user will be consulted when an entrenchment tie occurs.",
    "auto": "Entrenchment ties will be broken automatically.",
}

_ORDER_TEXT = {
    "null-order": "All propositions will be equally epistemically entrenched.",
    "explicit": "IsLessEntrenched(p1,p2) will mean that p1 is strictly less entrenched than p2.",
    "fluent": "Fluents will be less epistemically entrenched than other propositions.",
    "source": "HasSource(p,s) and IsBetterSource(s1,s2) will order propositions by their sources.",
}


def _members(t: Term | None) -> list[Term]:
    if t is None:
        return []
    return sorted(t.items, key=str) if isinstance(t, TermSet) else [t]


def _support(s: tuple[str, frozenset[Term]]) -> str:
    return f"<{s[0]},{{{','.join(sorted(str(h) for h in s[1]))}}}>"


def _with_supports(session: Session, p: Term) -> str:
    return f"{p}  {{{','.join(_support(s) for s in session.kb.origin_sets(p))}}}"


def _dialogue(session: Session, choice: Choice) -> str:
    """What SNePS 2.8 prints when it asks (SNeBR, Manual Culprit Choosing)."""
    c = choice.contradiction
    if choice.kind == "mode":
        return (
            f"A contradiction was detected within context {session.kb.current_context}.\n"
            f"The contradiction involves the proposition you want to assert:\n"
            f"    {_with_supports(session, c.proposition)}\n"
            f"and the previously existing proposition:\n"
            f"    {_with_supports(session, c.against)}\n"
            "You have the following options:\n"
            " 1. [a] to attempt to resolve the contradiction automatically\n"
            " 2. [c] to continue anyway, knowing that a contradiction is derivable;\n"
            " 3. [r] to revise the inconsistent part of the context manually\n"
            " 4. [d] to discard this contradictory new assertion from the context\n"
            "(please type a, c, r or d)"
        )
    lines = ["Please choose from the following hypotheses the one that you would",
             "least like to keep:"]
    for i, h in enumerate(choice.candidates, 1):
        lines.append(f"{i} : {_with_supports(session, h)}")
    return "\n".join(lines)

# ---- contexts and belief revision (SNeBR): end
