"""The :class:`Session`: a knowledge base, its reasoner and executive, running commands in order."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import replace
from typing import Any

from ..acting.executive import Executive
from ..errors import SnepsError
from ..inference import Reasoner
from ..kb import KnowledgeBase
from ..snebr import BeliefRevision, Choice, Revision
from ..snepslog import Command, parse
from ..snepslog.common import spelled
from ..terms import All, Term
from ..wffnames import WffTable
from . import commands_snebr  # noqa: F401 - registers the SNeBR and context commands
from .acts import PrimitiveAct, builtin_symbols
from .commands import COMMANDS, is_negation_of
from .functors import frameless, unsupported_functors
from .printing import describe, dialogue, support_record, support_text, wff_line
from .record import Emit, Record
from .reduction import Reductions
from .schemas import Schemas

__all__ = ["Session"]


class Session:
    """A knowledge base, its reasoner, and the SNePSLOG commands run against them.

    Everything it has to say (answers, what ``say`` prints, warnings, listings, trace
    lines) goes out as :class:`Record` objects through one callback, so that the command
    line can print them as text or as JSON Lines and tests can collect them.

    ``fold_case`` (the default, SNePS 2.8's way, as ``sneps run`` and the prompt use it):
    symbols are read without regard to case (``socrates`` is ``Socrates``), each printed as
    first written. ``False`` keeps names case-sensitive, as the engine as a library does
    (``sneps.snepslog.parse``, ``sneps.Agent``, the UXO agent's knowledge).
    """

    def __init__(
        self, emit: Emit, trace: bool = False, revision: bool = True,
        acts: dict[str, PrimitiveAct] | None = None, max_steps: int | None = None,
        fold_case: bool = True,
    ) -> None:
        self._sink = emit
        self.trace = trace
        self.kb = KnowledgeBase()
        self.reasoner = Reasoner(self.kb, on_warning=self.warn)
        self.arities: dict[str, int] = {}  # the frames' arities (snepslog.common.set_mode_frames)
        self.frames_quiet = False  # set-mode-3 t: no feedback of define-frame
        self.frameless_told: set[str] = set()  # Mode 3's symbols with no frame, warned of
        self.file: str | None = None
        self.line: int | None = None
        self.executive = Executive(self.reasoner, emit=self._acting_record, trace=trace)
        if max_steps is not None:
            self.executive.max_steps = max_steps
        self.print_mode = "normal"  # normal | expert | unlabeled (SNePS 2.8's printing modes)
        self.snepslog_mode = 1  # set-mode-1, -2, -3
        self.quiet = 0  # > 0 while a file is loaded with ``load`` (which prints nothing)
        self.trace_inference = trace
        self.trace_acting = trace
        self.wff_table = WffTable()
        # when each term was made, as SNePS 2.8 makes nodes (it prints a set newest first)
        self.made: dict[Term, int] = {}
        self._made = 0
        # what the session derives of its own, with no wff name, not listed until it answers
        # a question: the instances of schemas, the atoms reduction derives
        self.hidden: set[Term] = set()
        self.schemas = Schemas(self)  # rules with variables as function symbols (Mode 1)
        self.reductions = Reductions(self)  # p(a, b, c) implies p(a, b) (Modes 1 and 2)
        self.glosses: dict[str, tuple[tuple[str, ...], str]] = {}  # define-frame glosses
        self.acts: dict[str, PrimitiveAct] = dict(acts or {})  # primitive functions by name
        # SNePS 2.8 reads symbols with the Lisp reader: ``socrates`` is ``Socrates``. Each
        # symbol is printed as first written; the engine's own names (ActPlan, snsequence,
        # the acts of --acts...) are written first. None: names are case-sensitive.
        self.symbols: dict[str, str] | None = (
            builtin_symbols(self.acts) if fold_case else None
        )
        self.loading: list[str] = []  # the files being loaded, outermost first
        self._new: list[Term] | None = None  # what the command in progress came to believe
        self.acts_started = 0  # acts the executive began, counted (did a command act?)
        self.kb.on_believe(self._believed)
        self.kb.on_believe(self._trace_belief)
        # SNePS 2.8's defaults for modes 1 and 2 (mode 1 is the default): manual revision,
        # manual tie-breaking, null-order. ``ask_user`` (set by an interactive prompt) asks
        # the user; in a file, the lines that follow answer; with neither, revision is auto.
        self.revision = BeliefRevision(
            self.kb, holds=self.reasoner.holds, ask=self.reasoner.ask, choose=self._choose,
            mode="manual", tie_mode="manual", order="null-order",
        )
        self.revising = revision  # False: contradictions are warnings, both stay (the agent's way)
        self.executive.believing = (self._believing,)
        self.ask_user: Callable[[str], str | None] | None = None
        self._upcoming: list[Command] = []
        self._at = 0
        self.after_command: Callable[[], None] | None = None  # a simulated world runs (simrun)

    def emit(self, r: Record) -> None:
        """Send a record out.

        While ``load`` runs a file, SNePS 2.8 prints nothing of its commands: the records
        still go out (JSON Lines has them all), printing no line.
        """
        if self.quiet and r.type in _PRINTED_BY_COMMANDS:
            r.lines = []
        self._sink(r)

    # ------------------------------------------------------------------ running

    def parse(self, text: str, file: str | None = None) -> list[Command]:
        """Parse a whole text (raises :class:`~sneps.errors.SnepslogSyntaxError`)."""
        # the frames as they are now: the commands' own define-frame, undefine-frame and
        # set-mode-N change self.arities as they run (a file loaded on the way reads those)
        return parse(text, file=file, arities=dict(self.arities), symbols=self.symbols)

    def inconsistent(self) -> bool:
        """Whether the current context holds a contradiction the user chose to keep (``c``).

        SNePS 2.8 then prompts ``*:`` instead of ``:`` (SNeBR, Manual Culprit Choosing).
        """
        believes = self.kb.believes
        return any(all(believes(p) for p in pair) for pair in self.revision.inconsistent)

    def spelled(self, name: str) -> str:
        """The symbol ``name`` as this session reads it (its first spelling, if case folds)."""
        return name if self.symbols is None else spelled(self.symbols, name)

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
                self._dispatch(command)
                if self.after_command is not None:  # a simulated world runs (sneps.simrun)
                    self.after_command()
            except SnepsError as err:
                self.warn(err.message)
            except RecursionError:
                # One command too deep for Python's stack is given up on its own line; the
                # script (or the prompt) goes on with the next. A question still gets its
                # answer record (with nothing in it).
                self.warn(
                    "this command's term, rule or plan is nested too deeply to be carried out"
                )
                if command.kind in ("ask", "ask-noinfer"):
                    self.emit(
                        Record("answer", command.line, self.file, query=command.text, answers=[])
                    )
            self.settle()

    def _dispatch(self, c: Command) -> None:
        """Carry out one command, its ``wffN`` names resolved, noting what it built."""
        if c.term is not None:
            term = self.wff_table.resolve(c.term)
            renamed = term is not c.term
            if renamed:
                c = replace(c, term=term)
            self.wff_table.build_in_order(term, c.built, resolve=renamed)
            # A closed term is one node, made once; a term with variables is made anew by
            # each command that writes it (each rule has variables of its own).
            made, used = self.made, self.reductions.used
            for u in (self.wff_table.resolve(b) for b in c.built) if renamed else c.built:
                if u not in made or not u.is_ground:
                    self._made += 1
                    made[u] = self._made
                used(u)
            for message in unsupported_functors(term, self.snepslog_mode):
                self.warn(message)
            if self.snepslog_mode == 3:
                for message in frameless(term, self.arities, self.frameless_told):
                    self.warn(message)
            if self.schemas.schemas:
                self.schemas.noticed(term)
        self._new = []
        try:
            self.execute(c)
        finally:
            self._new = None

    def execute(self, c: Command) -> None:
        """Carry out one command by the handler of its kind."""
        handler = COMMANDS.get(c.kind)
        if handler is None:  # pragma: no cover - the parser makes no other kind
            raise SnepsError(f"unknown command {c.kind}")
        handler(self, c)

    def perform(self, act: Term) -> None:
        """Perform an act with the acting executive, until nothing more is to be done.

        Without a body, every primitive act is instantaneous.
        """
        self.executive.perform(act)

    # ------------------------------------------------------------ printing as SNePS 2.8

    def wff_line(self, p: Term) -> str:
        """``p`` as SNePS 2.8 prints it in the current mode (see :func:`printing.wff_line`)."""
        return wff_line(self, p)

    def support_text(self, p: Term) -> str:
        """The support of ``p`` as SNePS prints it: ``{<hyp,{wff1}>}``."""
        return support_text(self, p)

    def describe(self, t: Term) -> str:
        """The gloss of ``t`` from its frame's description (describe-terms)."""
        return describe(self, t)

    # ------------------------------------------------------------------ reports

    def told(self, c: Command, p: Term, acted: bool = False) -> None:
        """Report an assertion and, for forward inference, what it derived.

        ``asserted`` is reported, then what it derived, newest first as SNePS 2.8 prints
        them (``P!`` prints P and every wff it derived). ``acted``: acts ran during the
        forward inference (a policy it reached fired). Then, as SNePS 2.8 does, what the acts
        said is all the command prints: the records still go out (JSON Lines has them),
        printing no line.
        """
        shown: list[tuple[str, Term]] = []
        if c.kind in ("assert", "activate") or self.kb.believes(p):
            shown.append(("asserted", p))
        if c.kind in ("assert-forward", "activate", "activate!"):
            shown += [
                ("derived", q) for q in (self._new or []) if q is not p and self.kb.believes(q)
            ]
        if len(shown) > 1:
            shown.sort(key=lambda kq: self.newest_first(kq[1]))
        for kind, q in shown:
            self.emit(Record(kind, c.line, self.file, text=str(q),
                             lines=[] if acted else [self.wff_line(q)],
                             extra={"wff": self.wff_table.name(q)}))

    def newest_first(self, p: Term) -> int:
        """The key that orders wffs as SNePS 2.8 prints a set of them.

        Newest (highest ``wffN``) first.
        """
        return -int(self.wff_table.name(p)[3:])

    def answer(self, c: Command, answers: list[Term]) -> None:
        """Report the answers to a question.

        The record's ``answers`` in the reasoner's (canonical) order, its printed ``lines``
        newest first as SNePS 2.8 prints them (``?(i j)`` keeps the first i positive and j
        negative ones).
        """
        limit = [int(n) for n in c.slots] if c.kind == "ask" and c.slots else None
        if limit is not None:
            pos_max = limit[0]
            neg_max = limit[1] if len(limit) > 1 else limit[0]
            pos = [a for a in answers if not is_negation_of(a, c.term)][:pos_max] if c.term else []
            negs = [a for a in answers if c.term is not None and is_negation_of(a, c.term)][
                :neg_max
            ]
            answers = [a for a in answers if a in pos or a in negs]
        for a in answers:
            if self.hidden and a in self.hidden and a not in self.schemas.instances:
                self.hidden.discard(a)  # (derived by reduction: shown once it answers)
                if a not in self.made:
                    self._made += 1
                    self.made[a] = self._made
            self.wff_table.build(a)
        printed = sorted(answers, key=self.newest_first)
        self.emit(
            Record(
                "answer",
                c.line,
                self.file,
                query=c.text,
                answers=[str(a) for a in answers],
                lines=[self.wff_line(a) for a in printed],
            )
        )

    def listing(self, c: Command, terms: list[Term], newest_first: bool = True) -> None:
        """Report a listing of terms (``wffs`` in the order given), each printed as SNePS prints it.

        Newest first (as SNePS 2.8 lists wffs), or, with ``newest_first`` false, oldest
        first (``list-terms``).
        """
        for t in terms:
            self.wff_table.build(t)
        printed = sorted(terms, key=self.newest_first, reverse=not newest_first)
        self.emit(Record("listing", c.line, self.file, query=c.text, wffs=[str(t) for t in terms],
                         lines=[self.wff_line(t) for t in printed]))

    def warn(self, message: str) -> None:
        """Report a warning on the current line."""
        if self.revising and message.startswith("contradiction: both "):
            return  # SNeBR reports and revises it (see settle)
        self.emit(Record("warning", self.line, self.file, message=message))

    def message(self, text: str) -> None:
        """Report what SNePS 2.8 prints for a command (``Net reset``...)."""
        self.emit(Record("message", self.line, self.file, text=text))

    def _believed(self, p: Term) -> None:
        if self.hidden and p in self.hidden:
            return  # (the session's own, with no wff name)
        self.wff_table.build(p)
        if p not in self.made:
            self._made += 1
            self.made[p] = self._made
        if self._new is not None:
            self._new.append(p)
        if self.schemas.schemas or type(p) is All:
            self.schemas.believed(p)
        reductions = self.reductions
        reductions.used(p)
        if reductions.many:
            reductions.believed(p)

    def beliefs(self, terms: Iterable[Term] | None = None) -> list[Term]:
        """What the current context believes (or ``terms``), as SNePS 2.8 lists it.

        Without what the session derives of its own (:attr:`hidden`) and was not told.
        """
        found = self.kb.beliefs() if terms is None else terms
        hidden, hyps = self.hidden, self.kb.hypotheses
        if not hidden:
            return list(found)
        return [p for p in found if p not in hidden or p in hyps]

    def _trace_belief(self, p: Term) -> None:
        if not self.trace_inference:
            return
        how = "told" if self.kb.is_hypothesis(p) else "derived"
        self.emit(Record("trace", self.line, self.file, text=f"{how}: {p}"))

    def _acting_record(self, r: dict[str, Any]) -> None:
        kind = r["type"]
        if kind == "act" and r.get("phase") == "start":
            self.acts_started += 1
        if kind == "say":
            self.emit(Record("say", self.line, self.file, text=r["text"]))
        elif kind == "warning":
            self.warn(r["message"])
        elif self.trace_acting:
            if kind == "trace":
                self.emit(Record("trace", self.line, self.file, text=r["text"]))
            elif kind == "decision":
                fields = {k: r.get(k, []) for k in ("acts", "priorities", "top", "stopped")}
                text = "decision: " + "; ".join(
                    f"{k} {{{', '.join(v)}}}"
                    if k != "priorities"
                    else f"{k} {', '.join(v) or '(none)'}"
                    for k, v in fields.items()
                )
                self.emit(Record("decision", self.line, self.file, text=text, extra=fields))
            elif kind == "act":
                text = f"act {r['phase']}: {r['act']}"
                self.emit(Record("trace", self.line, self.file, text=text))

    # ------------------------------------------------------------ belief revision (SNeBR)

    def settle(self) -> list[Revision]:
        """Revise the contradictions met so far, reporting each; the revisions made."""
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
            "supports": [support_record(s) for s in c.supports],
            "against_supports": [support_record(s) for s in c.against_supports],
            "nogoods": [[str(h) for h in ng] for ng in c.nogoods],
        }
        self.emit(Record("contradiction", self.line, self.file, extra=fields,
                         message=f"contradiction: {c.proposition} and {c.against} in context "
                                 f"{self.kb.current_context}"))
        culprits = ", ".join(str(p) for p in rev.culprits) or "none"
        self.emit(
            Record(
                "culprit",
                self.line,
                self.file,
                extra={
                    "how": rev.how,
                    "culprits": [str(p) for p in rev.culprits],
                    "withdrawn": [str(p) for p in rev.withdrawn],
                    "extended": [str(p) for p in rev.extended],
                },
                message=f"belief revision ({rev.how}): culprit {culprits}; "
                f"{len(rev.withdrawn)} belief{'' if len(rev.withdrawn) == 1 else 's'} withdrawn",
            )
        )

    def _believing(self, p: Term) -> None:
        """The ``believe`` act: a contradiction it brings is revised giving ``p`` priority.

        That is the manual's prioritized belief revision: ``p`` is more entrenched than any other
        possible culprit, and is not offered as one).
        """
        if self.revising:
            self.revision.prioritize(p)

    def _choose(self, choice: Choice) -> str | None:
        """SNeBR's question.

        The user's answer at the prompt, else a reply line that follows the command in the
        file, else None (automatic revision).
        """
        text = dialogue(self, choice)
        if self.ask_user is not None:
            answer = self.ask_user(text)
            while answer is not None and not _fits(choice, answer):
                # SNePS 2.8 asks again
                answer = self.ask_user(f"{answer}: not an answer ({_answers(choice)})")
            return answer
        asked = False
        while self._at < len(self._upcoming) and self._upcoming[self._at].kind == "reply":
            reply = self._upcoming[self._at]
            self._at += 1
            if not asked:
                self.emit(Record("message", self.line, self.file, text=text))
                asked = True
            answer = reply.name or ""
            if _fits(choice, answer):
                return answer
            # SNePS 2.8 asks again: the next line answers
            self.emit(Record("warning", reply.line, self.file,
                             message=f"{answer}: not an answer to this question "
                             f"({_answers(choice)}); the next line is read"))
        return None


def _answers(choice: Choice) -> str:
    """The answers SNeBR's question ``choice`` takes, in words."""
    if choice.kind == "mode":
        return "a, c, r or d"
    return f"a number from 1 to {len(choice.candidates)}"


def _fits(choice: Choice, answer: str) -> bool:
    """Whether ``answer`` (a reply line of the file) answers SNeBR's question ``choice``."""
    word = answer.strip().lower()
    if choice.kind == "mode":
        return word[:1] in ("a", "c", "r", "d")
    return word.isdigit() and 1 <= int(word) <= len(choice.candidates)


_PRINTED_BY_COMMANDS = frozenset({"answer", "asserted", "derived", "listing", "message"})
"""What a command prints (not what acts say, warnings, SNeBR's reports, traces)."""
