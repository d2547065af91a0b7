"""Running SNePSLOG commands: the engine behind ``sneps run`` and the ``: `` prompt.

A :class:`Session` owns a knowledge base and its reasoner and carries out parsed
:class:`~sneps.snepslog.Command` objects one by one. Everything it has to say (answers,
what ``say`` prints, warnings, listings, trace lines) goes out as :class:`Record` objects
through one callback, so that the command line can print them as text or as JSON Lines and
tests can collect them.
"""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from importlib import metadata
from typing import Any

from .acting.executive import Executive
from .errors import SnepsError, read_source
from .inference import Reasoner
from .kb import KnowledgeBase
from .snebr import BR_MODES, TIE_MODES, BeliefRevision, Choice, Revision
from .snepslog import Command, parse
from .terms import App, Term, TermSet
from .wffnames import WffTable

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
    lines: list[str] | None = None  # issue 15: as printed (wff names, supports); not JSON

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

    def __init__(
        self, emit: Emit, trace: bool = False, revision: bool = True,
        acts: dict[str, PrimitiveAct] | None = None, max_steps: int | None = None,
    ) -> None:
        self.emit = emit
        self.trace = trace
        self.kb = KnowledgeBase()
        self.reasoner = Reasoner(self.kb, on_warning=self._warn)
        self.arities: dict[str, int] = {}
        self.file: str | None = None
        self.line: int | None = None
        self.executive = Executive(self.reasoner, emit=self._acting_record, trace=trace)
        if max_steps is not None:
            self.executive.max_steps = max_steps
        # ---- begin: issue 15 (sneps-commands) ----
        self.print_mode = "normal"  # normal | expert | unlabeled (SNePS 2.8's printing modes)
        self.trace_inference = trace
        self.trace_acting = trace
        self.wff_table = WffTable()
        self.glosses: dict[str, tuple[tuple[str, ...], str]] = {}  # define-frame glosses
        self.acts: dict[str, PrimitiveAct] = dict(acts or {})  # primitive functions by name
        self.loading: list[str] = []  # the files being loaded, outermost first
        self._new: list[Term] | None = None  # what the command in progress came to believe
        self.kb.on_believe(self._believed)
        # ---- end: issue 15 ----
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
        self.after_command: Callable[[], None] | None = None  # issue 16: see sneps.simrun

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
                self._dispatch(command)
                if self.after_command is not None:  # issue 16: a simulated world runs (simrun)
                    self.after_command()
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
            self._told(c, c.term)
            self.executive.settle()  # a policy whose condition now holds acts at once
        elif kind == "assert-forward":
            assert c.term is not None
            r.tell(c.term, forward=True)
            self._told(c, c.term)
            self.executive.settle()
        elif kind in ("ask", "ask-noinfer"):
            assert c.term is not None
            answers = r.ask(c.term, infer=(kind == "ask"))
            if self._settle():  # a contradiction met on the way: answer what holds after it
                answers = [a for a in answers if self.kb.believes(a)]
            self._answer(c, answers)
            self.executive.settle()  # what the question derived may trigger a policy
        elif kind == "perform":
            assert c.term is not None
            self.perform(c.term)
        elif kind == "clearkb":
            r.clearkb()
            self.wff_table.clear()
            self._message("Knowledge Base Cleared")
        elif kind == "clear-infer":
            r.clear_infer()
        elif kind in ("list-asserted-wffs", "list-wffs"):
            beliefs = list(self.kb.beliefs())
            self._listing(c, beliefs)
        elif kind == "define-frame":
            if c.name is not None and c.arg is not None:
                self.glosses[c.name] = (c.slots, c.arg)
        elif kind == "set-mode":
            self._reset_net(c)
        elif not self._execute_sneps28(c):  # pragma: no cover - the parser makes no other kind
            raise SnepsError(f"unknown command {kind}")

    # ---- begin: SNePS 2.8 commands of issue 15 (sneps-commands) ----

    def _dispatch(self, c: Command) -> None:
        """Carry out one command, its ``wffN`` names resolved, noting what it built."""
        if c.term is not None:
            term = self.wff_table.resolve(c.term)
            if term is not c.term:
                c = Command(c.kind, term, c.line, c.column, c.text, c.name, c.slots, c.arg)
            self.wff_table.build(term)
        self._new = []
        try:
            self.execute(c)
        finally:
            self._new = None

    def _execute_sneps28(self, c: Command) -> bool:
        kind = c.kind
        r = self.reasoner
        if kind in ("expert", "normal", "unlabeled"):
            self.print_mode = kind
        elif kind == "lisp":
            what = {"^^": "a Lisp read-eval-print loop (^^ ... ^^)", "^": "a Lisp form (^)",
                    "%": "a SNePSUL command (%)"}.get(c.name or "^", "a Lisp escape")
            self._warn(f"{what} skipped: sneps has no Lisp (primitive acts come from Python)")
            self._attach_pairs(c.slots)
        elif kind == "attach-primaction":
            self._attach_pairs(c.slots)
        elif kind in ("trace", "untrace"):
            on = kind == "trace"
            words = c.slots or ("inference", "acting")
            for w in words:
                if w.lower() == "inference":
                    self.trace_inference = on
                elif w.lower() == "acting":
                    self.trace_acting = on
                    self.executive.trace = on
                else:
                    self._warn(f"{kind} {w}: only inference and acting can be traced")
        elif kind == "copyright":
            self._message(COPYRIGHT)
        elif kind == "resetnet":
            r.clearkb()
            self.wff_table.clear()
            self._message("Net reset")
        elif kind in ("list-terms", "describe-terms", "beliefs-about"):
            self._terms_command(c)
        elif kind == "undefine-frame":
            self.glosses.pop(c.name or "", None)
            self.arities.pop(c.name or "", None)
        elif kind in ("ask-pos", "askifnot", "askwh", "askwhnot"):
            assert c.term is not None
            self._ask_kind(c, c.term)
        elif kind in ("activate", "activate!"):
            assert c.term is not None
            if kind == "activate!":
                r.tell(c.term, forward=True)
            else:
                self._activate(c.term)
            self._told(c, c.term)
            self.executive.settle()
        elif kind in ("load", "demo"):
            if c.arg is None:
                self._warn("demo without a file: sneps has no menu of demonstrations; give the file")
            else:
                self._load(c, c.arg, echo=(kind == "demo"))
        else:
            return False
        return True

    def _reset_net(self, c: Command) -> None:
        """set-mode-N: SNePS 2.8 clears the network ("Net reset") and its wff names."""
        self.reasoner.clearkb()
        self.wff_table.clear()
        mode = (c.name or "set-mode-1")[-1]
        text = f"Net reset\nIn SNePSLOG Mode {mode}."
        if mode == "3":
            text += "\nUse define-frame <pred> <list-of-arc-labels>."
        self._message(text)

    def _activate(self, p: Term) -> None:
        """Forward inference from ``p`` and from the believed propositions that dominate it."""
        r = self.reasoner
        if self.kb.believes(p):
            r.tell(p, forward=True)
        for q in list(self.kb.beliefs()):
            if q is not p and _dominates(q, p):
                r.tell(q, forward=True)

    def _ask_kind(self, c: Command, term: Term) -> None:
        from .matching import match
        from .walks import variables

        answers = self.reasoner.ask(term)
        positive = [a for a in answers if not _is_negation_of(a, term)]
        negative = [a for a in answers if _is_negation_of(a, term)]
        if c.kind == "ask-pos":
            self._answer(c, positive)
        elif c.kind == "askifnot":
            self._answer(c, negative)
        else:
            chosen = positive if c.kind == "askwh" else negative
            qvars = list(variables(term))
            subs: list[str] = []
            for a in chosen:
                target = a.arg if c.kind == "askwhnot" and hasattr(a, "arg") else a
                s = match(term, target, {})
                if s is not None:
                    subs.append("{" + ", ".join(f"{v}/{s.get(v, v)}" for v in qvars) + "}")
            self.emit(Record("answer", c.line, self.file, query=c.text, answers=subs, lines=subs))
        self.executive.settle()

    def _terms_command(self, c: Command) -> None:
        from .matching import match

        terms = list(self.wff_table.terms)
        if c.term is not None:
            patterns = list(c.term.items) if hasattr(c.term, "items") else [c.term]
            terms = [t for t in terms if any(p is t or match(p, t, {}) is not None for p in patterns)]
        if c.kind == "beliefs-about":
            about = set(terms)
            terms = [b for b in self.kb.beliefs() if any(b is t or _dominates(b, t) for t in about)]
            self._listing(c, terms)
        elif c.kind == "list-terms":
            self._listing(c, terms)
        else:
            lines = [self.describe(t) for t in terms]
            self.emit(Record("listing", c.line, self.file, query=c.text, wffs=[str(t) for t in terms], lines=lines))

    def describe(self, t: Term) -> str:
        """The gloss of ``t`` from its frame's description (describe-terms)."""
        return _capital(self._gloss(t)) + "."

    def _gloss(self, t: Term) -> str:
        if isinstance(t, App) and t.functor in self.glosses:
            slots, text = self.glosses[t.functor]
            out = text.replace(f"[{slots[0]}]", t.functor) if slots else text
            for rel, a in zip(slots[1:], t.args, strict=False):
                out = out.replace(f"[{rel}]", self._gloss(a))
            return out
        if hasattr(t, "kind") and getattr(t, "kind", None) == "string":
            return str(getattr(t, "name", t))
        return str(t)

    def _attach_pairs(self, slots: tuple[str, ...]) -> None:
        for name, fn_name in zip(slots[0::2], slots[1::2], strict=True):
            fn = self.acts.get(fn_name)
            if fn is not None:
                self.executive.attach(name, fn)
            elif fn_name in BUILTIN_ACTS and name == fn_name:
                pass  # the engine's own primitive act, attached already
            elif fn_name in BUILTIN_ACTS:
                self._warn(f"attach-primaction {name} {fn_name}: another name for a built-in act is not supported")
            else:
                self._warn(f"attach-primaction {name} {fn_name}: no primitive act {fn_name} is registered "
                           "(give its module with --acts MODULE.py)")

    def _load(self, c: Command, path: str, echo: bool) -> None:
        here = self.file if self.file and not self.file.startswith("<") else None
        base = os.path.dirname(os.path.abspath(here)) if here else os.getcwd()
        full = os.path.normpath(os.path.join(base, os.path.expanduser(path)))
        if full in self.loading or (here and os.path.abspath(here) == full):
            raise SnepsError(f"{c.kind} {path}: {full} is already being loaded (a cycle of loads)")
        text = read_source(full)
        commands = self.parse(text, full)
        outer_file, outer_line = self.file, self.line
        self.loading.append(os.path.abspath(here) if here else "")
        self.loading.append(full)
        try:
            self.run(commands, full)
        finally:
            self.loading.pop()
            self.loading.pop()
            self.file, self.line = outer_file, outer_line

    # ------------------------------------------------------------ printing as SNePS 2.8

    def wff_line(self, p: Term) -> str:
        """``p`` as SNePS 2.8 prints it in the current mode: ``wffN!:  P`` (normal),
        with its support (expert), or the term alone (unlabeled)."""
        if self.print_mode == "unlabeled":
            return str(p)
        name = self.wff_table.name(p)
        bang = "!" if self.kb.believes(p) else ""
        line = f"{name}{bang}:  {p}"
        if self.print_mode == "expert" and self.kb.believes(p):
            line += "  " + self.support_text(p)
        return line

    def support_text(self, p: Term) -> str:
        """The support of ``p`` as SNePS prints it: ``{<hyp,{wff1}>}``."""
        parts = []
        for tag, hyps in origin_sets(self.kb, p):
            names = ",".join(sorted((self.wff_table.name(h) for h in hyps), key=_wff_key))
            parts.append(f"<{tag},{{{names}}}>")
        return "{" + ",".join(parts) + "}"

    def _told(self, c: Command, p: Term) -> None:
        new = [q for q in (self._new or []) if q is not p]
        if c.kind in ("assert", "activate") or self.kb.believes(p):
            self.emit(Record("asserted", c.line, self.file, text=str(p), lines=[self.wff_line(p)],
                             extra={"wff": self.wff_table.name(p)}))
        if c.kind in ("assert-forward", "activate", "activate!"):
            for q in new:
                if self.kb.believes(q):
                    self.emit(Record("derived", c.line, self.file, text=str(q), lines=[self.wff_line(q)],
                                     extra={"wff": self.wff_table.name(q)}))

    def _answer(self, c: Command, answers: list[Term]) -> None:
        limit = [int(n) for n in c.slots] if c.kind == "ask" and c.slots else None
        if limit is not None:
            pos_max = limit[0]
            neg_max = limit[1] if len(limit) > 1 else limit[0]
            pos = [a for a in answers if not _is_negation_of(a, c.term)][:pos_max] if c.term else []
            negs = [a for a in answers if c.term is not None and _is_negation_of(a, c.term)][:neg_max]
            answers = [a for a in answers if a in pos or a in negs]
        for a in answers:
            self.wff_table.build(a)
        self.emit(Record("answer", c.line, self.file, query=c.text, answers=[str(a) for a in answers],
                         lines=[self.wff_line(a) for a in answers]))

    def _listing(self, c: Command, terms: list[Term]) -> None:
        for t in terms:
            self.wff_table.build(t)
        self.emit(Record("listing", c.line, self.file, query=c.text, wffs=[str(t) for t in terms],
                         lines=[self.wff_line(t) for t in terms]))

    def _believed(self, p: Term) -> None:
        self.wff_table.build(p)
        if self._new is not None:
            self._new.append(p)

    # ---- end: issue 15 ----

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
        elif self.trace_acting:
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
        if not self.trace_inference:
            return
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
    session.wff_table.build(p)
    return f"{session.wff_table.name(p)}!:  {p}  {session.support_text(p)}"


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


# ---- begin: issue 15 (sneps-commands) ----

PrimitiveAct = Callable[[Term, Executive], None]
"""A primitive act implemented in Python: called with the act and the executive."""

BUILTIN_ACTS = frozenset(
    """believe disbelieve adopt unadopt achieve do-one do-all snsequence snif sniterate
    withsome withall say cascade p-do-all""".split()
)

COPYRIGHT = """sneps: a Python implementation of SNePS 2.8's SNePSLOG, SNIP and SNeRE.
SNePS 2.8 is Copyright (C) 1984--2013 by Research Foundation of State University of
New York, distributed under the University at Buffalo Public License (UBPL)."""


def origin_sets(kb: KnowledgeBase, p: Term) -> list[tuple[str, frozenset[Term]]]:
    """The supports of ``p`` as ``(tag, hypotheses)`` pairs, ``tag`` ``hyp``, ``der`` or
    ``ext``: the knowledge base's own origin sets when it keeps them (``kb.origin_sets``),
    else one origin set computed from its justifications."""
    own = getattr(kb, "origin_sets", None)
    if callable(own):
        return [(str(tag).lower(), frozenset(hyps)) for tag, hyps in own(p)]
    out: list[tuple[str, frozenset[Term]]] = []
    if kb.is_hypothesis(p):
        out.append(("hyp", frozenset({p})))
    if kb.justifications(p):
        out.append(("der", kb.support(p) - ({p} if kb.is_hypothesis(p) else set())))
    return out


def load_acts(path: str) -> dict[str, PrimitiveAct]:
    """The primitive acts a Python module file registers: its ``ACTS`` dictionary (function
    name to function), or what its ``register()`` returns. The module is the user's own
    code, named on the command line."""
    name = "sneps_user_acts_" + os.path.splitext(os.path.basename(path))[0].replace("-", "_")
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise SnepsError(f"--acts {path}: not a Python module")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return _acts_of(module, path)


def entry_point_acts(group: str = "sneps.acts") -> dict[str, PrimitiveAct]:
    """The primitive acts registered by installed packages under the entry point group."""
    acts: dict[str, PrimitiveAct] = {}
    for ep in metadata.entry_points(group=group):
        obj = ep.load()
        if callable(obj) and not isinstance(obj, dict):
            try:
                got = obj()
            except TypeError:
                acts[ep.name] = obj
                continue
            acts.update(got if isinstance(got, dict) else {ep.name: obj})
        elif isinstance(obj, dict):
            acts.update(obj)
    return acts


def _acts_of(module: Any, where: str) -> dict[str, PrimitiveAct]:
    table = getattr(module, "ACTS", None)
    if table is None and callable(getattr(module, "register", None)):
        table = module.register()
    if not isinstance(table, dict) or not all(callable(f) for f in table.values()):
        raise SnepsError(f"--acts {where}: the module must define ACTS, a dict of name to function")
    return {str(k): v for k, v in table.items()}


def _is_negation_of(a: Term, query: Term | None) -> bool:
    from .terms import Not

    return isinstance(a, Not) and not isinstance(query, Not)


def _dominates(q: Term, p: Term) -> bool:
    from .terms import parts

    stack = list(parts(q))
    seen: set[Term] = set()
    while stack:
        u = stack.pop()
        if u is p:
            return True
        if u in seen:
            continue
        seen.add(u)
        stack.extend(parts(u))
    return False


def _wff_key(name: str) -> tuple[int, str]:
    digits = name[3:]
    return (int(digits), name) if name.startswith("wff") and digits.isdigit() else (1 << 30, name)


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]

# ---- end: issue 15 ----
