"""The agent runner: knowledge, a lexicon and a body make an agent you talk to.

:class:`Agent` puts the layers of a SNePS agent together, so that an agent is its data
(SNePSLOG knowledge, a lexicon) and its body:

- a :class:`~sneps.inference.Reasoner` loaded with the knowledge (:func:`load_knowledge`;
  every file is parsed, and checked with :func:`~sneps.acting.checks.check_knowledge`,
  before any of it is told: a bad file is refused whole, with ``FILE:LINE:COL: error:``);
- the acting :class:`~sneps.acting.executive.Executive` over the body;
- the language layer: English in (:meth:`Agent.tell`: commands, knowledge, questions,
  "Stop."), reports out through a :class:`~sneps.english.Reporter`;
- SNePSLOG in too (:meth:`Agent.tell_snepslog`, :meth:`Agent.perform`, :meth:`Agent.ask`);
- the status of each command's task (:class:`Task`) and of the run (``done``,
  ``aborted``, ``incomplete``);
- the transcript, through one callback ``line(kind, text)`` (kind ``input``, ``agent``,
  ``world``, ``warning``), and the event log: every record of ``docs/records.md``
  (``input``, ``say``, ``world``, ``act``, ``percept``, ``belief``, ``decision``,
  ``warning``, ``end``) goes to one sink, with its time ``t``; :class:`JsonLines` writes
  them one JSON object a line.

Loading knowledge is :mod:`sneps.knowledge`, the record writers and the transcript's voices
:mod:`sneps.records` (their names are also importable from here), and how the agent's
records reach them :mod:`sneps.recording`.

What is the domain's is given as hooks: what else keeps the world from being quiet (a
charge still armed), what is still due in it (a fault scheduled later), the keys of the
``end`` record (UXO counts, the battery's lowest level), and the lexicon as the user means
it now (a role's phrase naming the zone nearest now).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Generator, Iterable, Mapping
from typing import IO, Any

import simpy

from .acting.checks import check_knowledge
from .acting.executive import Body, Executive
from .english import (
    Ask,
    Lexicon,
    NotUnderstood,
    Perform,
    Reporter,
    ResumeCommand,
    StopCommand,
    Tell,
    answer,
    join_and,
    sentence,
    understand,
)
from .english.sentences import sentences
from .inference import Reasoner
from .knowledge import (
    ACCEPTED_KINDS,
    KNOWLEDGE_KINDS,
    Source,
    knowledge_source,
    load_knowledge,
    parsed,
    tell_commands,
)
from .recording import Recording
from .records import Heard, JsonLines, Line, Sink, silent, transcript, voiced
from .simstarts import Starts
from .snepslog import parse, parse_term
from .stepping import Stepping
from .tasks import MAX_TIME, Task, timed
from .terms import App, Term, app, sym

__all__ = [
    "Agent",
    "JsonLines",
    "Line",
    "Sink",
    "Source",
    "Task",
    "knowledge_source",
    "load_knowledge",
    "timed",
    "transcript",
    "voiced",
]

# ---------------------------------------------------------------------- the agent


class Agent(Recording, Stepping):
    """An agent: knowledge in a reasoner, an executive over ``body``, English in and out.

    ``knowledge`` are :data:`Source` s (told in order; only those for which ``checked(name)``
    holds are blamed by the checks: an agent's own knowledge may be taken as it is, files
    added to it are checked). ``primitive(name)`` says whether the body can do an act of
    that name (default: the body's ``has_act``, or its ``modality_of``). ``env`` is the
    SimPy environment that runs the world (default: the body's ``env``); its ``now`` is the
    records' time.

    Hooks of the domain: ``quiet()`` (nothing under way in the world beside the agent's
    acts), ``due()`` (something is still to happen in the world, which a run waits for),
    ``end_fields()`` (the domain's keys of the ``end`` record), ``lexicon_now(lexicon)``
    (the words as the user means them now). ``attach`` maps names of instantaneous
    primitive acts done in Python to their functions (``Executive.attach``).

    ``limit`` is the simulated time after which a run is cut short (``incomplete``, with a
    warning and ``reason: "time limit"`` in the ``end`` record); ``timed`` splits a
    command of :meth:`run` into its ``@T`` time, if any, and its text (default
    :func:`timed`).
    """

    def __init__(
        self,
        knowledge: Iterable[Source],
        lexicon: Lexicon | str | os.PathLike[str],
        body: Body | None = None,
        *,
        env: simpy.Environment | None = None,
        line: Line | None = None,
        events: Sink | IO[str] | None = None,
        seed: int = 0,
        trace: bool = False,
        checked: Callable[[str], bool] = lambda name: True,
        primitive: Callable[[str], bool] | None = None,
        quiet: Callable[[], bool] | None = None,
        due: Callable[[], bool] | None = None,
        end_fields: Callable[[], dict[str, Any]] | None = None,
        lexicon_now: Callable[[Lexicon], Lexicon] | None = None,
        attach: Mapping[str, Callable[[Term, Executive], None]] | None = None,
        limit: float = MAX_TIME,
        timed: Callable[[str], tuple[float | None, str]] = timed,
    ) -> None:
        self.line: Line = line if line is not None else silent
        if events is None:
            self.sink: Sink | None = None
        elif callable(events):
            self.sink = events
        else:
            self.sink = JsonLines(events)
        self.body = body
        found = env if env is not None else getattr(body, "env", None)
        self.env: simpy.Environment = found if found is not None else simpy.Environment()
        self._quiet_hook = quiet
        busy = getattr(body, "busy", None)
        self._busy: Callable[[], bool] | None = busy if callable(busy) else None
        self._due_hook = due
        self._end_fields = end_fields
        self._lexicon_now = lexicon_now
        self._attach = dict(attach or {})
        self.limit = limit
        self._timed = timed
        self.reasoner = Reasoner(on_warning=self._warning)
        texts = [knowledge_source(s) for s in knowledge]
        batches = [parsed(text, name) for name, text in texts]  # a bad file is refused whole
        if primitive is None:
            primitive = self._body_can
        check_knowledge(list(zip([n for n, _ in texts], batches, strict=True)),
                        primitive=primitive, checked=checked)
        for (name, _), batch in zip(texts, batches, strict=True):
            tell_commands(self.reasoner, name, batch, self._warning)
        self.executive = Executive(self.reasoner, body, emit=self._executive_record, seed=seed,
                                   trace=trace)
        for name, fn in self._attach.items():
            self.executive.attach(name, fn)
        self._starts = s if isinstance(s := getattr(body, "starts", None), Starts) else None
        bind = getattr(body, "bind", None)
        if callable(bind):
            bind(self.executive, Heard(self._body_record, self._hears_body))
        elif body is not None and hasattr(body, "executive"):
            body.executive = self.executive  # e.g. sneps.acting.scripted.ScriptedBody
        self.lexicon = lexicon if isinstance(lexicon, Lexicon) else Lexicon.load(os.fspath(lexicon))
        self.reporter = Reporter(self.lexicon, self._say)
        self.tasks: list[Task] = []
        self.status = "done"
        self._failed_task = False
        self._begun: set[Term] = set()  # acts started and not over (for the reports)
        self._unbegun: set[Term] = set()  # commands given for which no act has started yet
        self._open: dict[int, Task] = {}  # the tasks not ended yet
        self._gave_up: set[int] = set()  # those open when a task was given up
        self._stopped: list[Task] = []  # the tasks the last "Stop." gave up ("Continue.")
        self._logged: set[Term] = set()
        self._timed_left = 0
        self._cut_at: float | None = None  # when the next event was, if the time limit cut the run
        self.on_step: Callable[[], None] | None = None  # called after each simulation step
        initial = getattr(body, "initial_beliefs", None)
        if callable(initial):
            for p in initial():
                self.reasoner.tell(parse_term(p) if isinstance(p, str) else p, forward=True)
        self.reasoner.kb.on_believe(self._believed)
        self.reasoner.kb.on_disbelieve(self._disbelieved)
        # What the knowledge does at once with the initial beliefs is reported like the rest.
        self.executive.settle()

    def _body_can(self, name: str) -> bool:
        if name in self._attach:
            return True
        has = getattr(self.body, "has_act", None)
        if callable(has):
            return bool(has(name))
        return self.body is not None and self.body.modality_of(sym(name)) is not None

    @property
    def now(self) -> float:
        """The simulated time."""
        return float(self.env.now)

    def words(self) -> Lexicon:
        """The lexicon as the user means it now (see ``lexicon_now``)."""
        return self._lexicon_now(self.lexicon) if self._lexicon_now is not None else self.lexicon

    # ------------------------------------------------------------------ telling

    def tell(self, text: str, echo: bool = True) -> str | None:
        """Give the agent one English sentence.

        Returns its reply, if any (an answer, "I understand.", what it did not understand).
        A command becomes a :class:`Task`. ``echo`` puts the sentence in the transcript. A
        line of several sentences ("Where are you? What are you doing?") is told a sentence
        at a time, each answered.
        """
        several = sentences(text)
        if len(several) > 1:
            if echo:
                self.line("input", text)
            replies = [self.tell(one, echo=False) for one in several]
            return " ".join(r for r in replies if r) or None
        self.record({"type": "input", "text": text})
        if echo:
            self.line("input", text)
        words = self.words()
        u = understand(text, words)
        reply: str | None = None
        if isinstance(u, Perform) and (needless := self._needless(u.act)) is not None:
            reply = needless
        elif isinstance(u, Perform):
            self._command(u.act, text, urgent=u.urgent)
            reply = self._unreported(u.act, words)
        elif isinstance(u, StopCommand):
            reply = self.stop()
        elif isinstance(u, ResumeCommand):
            self.resume()
        elif isinstance(u, Tell):
            refusal = self._contradicted_priority(u.terms)
            if refusal is not None:
                reply = refusal
            else:
                for t in u.terms:
                    self.reasoner.tell(t, forward=True)
                self.executive.settle()
                reply = "I understand."
        elif isinstance(u, Ask):
            reply = answer(u, reasoner=self.reasoner, ongoing=self.executive.ongoing(),
                           explain=self.executive.why, lexicon=words, read=self._reading)
        elif isinstance(u, NotUnderstood):
            reply = u.message
        if reply:
            self._say(reply)
        return reply

    def perform(self, act: Term | str, text: str | None = None) -> Task:
        """Give the agent a command as a SNePSLOG act (``"Deliver(parcel)"``).

        A :class:`Task`, as an English command is.
        """
        term = parse_term(act) if isinstance(act, str) else act
        return self._command(term, text if text is not None else str(term))

    def ask(self, query: Term | str) -> list[Term]:
        """The answers to a SNePSLOG question (backward inference): ``ask("In(?r)")``."""
        return self.reasoner.ask(parse_term(query) if isinstance(query, str) else query)

    def tell_snepslog(self, text: str, name: str = "<told>") -> list[str]:
        """Run SNePSLOG commands.

        ``WFF.`` and ``WFF!`` are told (then the agent settles: policies may fire), ``WFF?``
        is answered (its answers are returned, each as a SNePSLOG term), ``perform ACT``
        gives a command (a :class:`Task`). The text is parsed whole first (a syntax error
        raises, and nothing runs).
        """
        commands = parse(text, file=name)
        self.record({"type": "input", "text": text})
        out: list[str] = []
        for c in commands:
            if c.term is not None and c.kind in KNOWLEDGE_KINDS:
                self.reasoner.tell(c.term, forward=c.kind == "assert-forward")
                self.executive.settle()
            elif c.term is not None and c.kind in ("ask", "ask-noinfer"):
                out.extend(str(a) for a in self.reasoner.ask(c.term, infer=c.kind == "ask"))
            elif c.term is not None and c.kind == "perform":
                self._command(c.term, c.text)
            elif c.kind not in ACCEPTED_KINDS:
                self._warning(f"{name}:{c.line}: not taken by an agent; ignored: {c.text}")
        return out

    def stop(self) -> str:
        """"Stop.": give up every task under way. Returns the reply."""
        if self.executive.idle() and not self.executive.standing_policies():
            return "I am not doing anything."  # nothing to stop, nothing given up
        self._stopped = sorted(self._open.values(), key=lambda t: t.number)
        self.executive.stop_everything()
        return "I stopped."

    def resume(self) -> list[Task]:
        """"Continue.": command again the tasks the last "Stop." gave up, in their order.

        Each is a new :class:`Task` of the same act, planned afresh from what is believed
        now (what was done already is not done again: a cascade skips an act whose goal
        holds). The reply is said first (with nothing stopped, that there is nothing to
        continue). Returns the new tasks.
        """
        stopped, self._stopped = self._stopped, []
        if not stopped:
            busy = not self.executive.idle()
            self._say("Nothing was stopped: I am going on with what I am doing." if busy
                      else "Nothing was stopped, so there is nothing to continue.")
            return []
        said = [d for t in stopped if (d := self.words().describe_command(t.act)) is not None]
        self._say(sentence("I am going on: I will " + join_and(said)) if said
                  else "I am going on.")
        return [self._command(t.act, t.text) for t in stopped]

    def _reading(self, name: str) -> int | float | str | None:
        """The body's reading ``name`` (its optional ``reading(name)``), None if it has none.

        A question of the lexicon's ``reading = NAME`` is answered so ("What is the battery
        level?"): the body is asked, as a robot's PML is asked to sense; nothing is believed.
        """
        read = getattr(self.body, "reading", None)
        if not callable(read):
            return None
        value = read(name)
        return value if isinstance(value, (int, float, str)) else None

    def _unreported(self, act: Term, words: Lexicon) -> str | None:
        """Return the reply to a command of the body's that no report says; None for others.

        "Wait 10 seconds.": "I will wait 10 seconds." (no report says waiting).
        """
        name = act.functor if isinstance(act, App) else str(act)
        if words.is_reported(act) or not self._body_can(name):
            return None
        said = words.describe_act(act, "base")
        return None if said is None else sentence("I will " + said)

    def _command(self, act: Term, text: str, urgent: bool = False) -> Task:
        self._new_task()
        self._unbegun.add(act)
        task = Task(len(self.tasks) + 1, act, text)
        self.tasks.append(task)
        self._open[task.number] = task
        if urgent:
            # "... now": how urgent against what is going on is for the knowledge to say
            # (Urgent(a) => priorities).
            flag = app("Urgent", act)
            self.reasoner.tell(flag, forward=True)

            def done(ok: bool) -> None:
                self.reasoner.untell(flag)
                self._task_ended(task, ok)

            self.executive.perform(act, done)
        else:
            self.executive.perform(act, lambda ok: self._task_ended(task, ok))
        return task

    def _needless(self, act: Term) -> str | None:
        """The reply to a command whose act's goal already holds, or None.

        It is not performed, as a cascade skips such an act, and none of its preconditions
        is achieved.
        """
        goal = self.executive.goal_of(act)
        if goal is None or not self.reasoner.holds(goal):
            return None
        doing = self.lexicon.describe_act(act, "base") or str(act)
        state = self.lexicon.describe_state(goal) or f"{goal} holds"
        return sentence(f"I need not {doing}: {state}")

    def _new_task(self) -> None:
        """A command is given.

        A task given up before it is behind the agent (the run is ``aborted`` only when the
        giving up is the last word). The tasks still open then are given up: their ends,
        which may come later, are no failures.
        """
        if self.executive.aborted_task:
            self._gave_up.update(self._open)
            self.executive.aborted_task = False

    def _contradicted_priority(self, terms: Iterable[Term]) -> str | None:
        """The refusal of a priority told in English, or None when all can be taken.

        A priority is refused when the knowledge contradicts it now (the other way round
        holds), or when it ranks an act over itself.
        """
        for t in terms:
            pair = self.lexicon.priority_pair(t)
            if pair is None or not isinstance(t, App) or not isinstance(t.args[0], App):
                continue
            a, b = pair
            if a is b:
                doing = self.lexicon.describe_act(a, "gerund") or str(a)
                return sentence(f"I cannot take that: {doing} cannot have priority over itself")
            reverse = app(t.functor, app(t.args[0].functor, b, a), *t.args[1:])
            if self.reasoner.holds(reverse):
                said = self.lexicon.describe_priority(reverse) or str(reverse)
                return sentence(f"I cannot take that: I know that {said}")
        return None

    def _task_ended(self, task: Task, ok: bool) -> None:
        """The act of a command is over.

        One that failed, and was not given up on purpose, leaves the run ``incomplete`` (and
        the agent says it could not, when nothing was begun for it).
        """
        self._open.pop(task.number, None)
        if ok:
            task.status = "done"
            return
        if self.executive.aborted_task or task.number in self._gave_up:
            task.status = "aborted"
            return
        task.status = "failed"
        self._failed_task = True
        if task.act in self._unbegun:
            self._unbegun.discard(task.act)
            doing = self.lexicon.describe_act(task.act, "base")
            if doing is not None:
                self.reporter.flush()
                self._say(sentence(f"I could not {doing}"))

    def _given_up(self, act: Term) -> None:
        """``act`` was given up with the task.

        A command it was done for, for which nothing had begun, would pass without a word;
        the agent says it gave it up.
        """
        for command in self.executive.done_for(act):
            if command not in self._unbegun:
                continue
            self._unbegun.discard(command)
            doing = self.lexicon.describe_act(command, "gerund")
            if doing is not None:
                self.reporter.flush()
                self._say(sentence(f"I gave up {doing}"))

    # ------------------------------------------------------------------ running

    def run(self, commands: Iterable[str] = ()) -> str:
        """Run the commands, then :meth:`finish`; returns the run's status.

        Each English command is given when the previous task has ended (one written ``@T
        text`` at simulated time T instead, whatever the agent is doing then); the run goes
        on until nothing more is to happen (the ``due`` hook). A run reaching the time limit
        (:attr:`limit`) is cut short.
        """
        sequential: list[str] = []
        for text in commands:
            when, said = self._timed(text)
            if when is None:
                sequential.append(said)
            else:
                self._timed_left += 1
                self.env.process(self._say_at(when, said))
        for text in sequential:
            self.tell(text)
            if not self.run_until_quiet():
                self.status = "incomplete"
                break
        while self.status == "done" and self._timed_left and self.env.peek() < float("inf"):
            if self._past_limit():
                break
            self._step_between()
            if not self.run_until_quiet():
                self.status = "incomplete"
        if self._due_hook is not None and self._due_hook():
            # What the world still has due happens too; every command is over by then, so
            # what it gives up is no task of the user's.
            over = not self.executive.aborted_task and not self.executive.standing_policies()
            while self.status == "done" and self._due_hook() and self.env.peek() < float("inf"):
                if self._past_limit():
                    break
                self._step_between()
                if not self.run_until_quiet():
                    self.status = "incomplete"
            if over:
                self.executive.aborted_task = False
        self.finish()
        return self.status

    def _past_limit(self) -> bool:
        """Whether the next event comes after the time limit.

        The run is then cut short (``incomplete``, and the end record says why).
        """
        when = self.env.peek()
        if when <= self.limit:
            return False
        self._cut_at = when
        self.status = "incomplete"
        return True

    def _say_at(self, when: float, text: str) -> Generator[simpy.Event, Any, None]:
        yield self.env.timeout(max(when - self.env.now, 0.0))
        self._timed_left -= 1
        self.tell(text)

    def outcome(self) -> str:
        """The run's status as it stands.

        ``aborted`` (a task was given up, and nothing told since), ``incomplete`` (a task
        failed, or its policies still wait for what would end it), else what :attr:`status`
        says (``done``, or ``incomplete`` when cut short).
        """
        if self.status == "done" and self.executive.aborted_task:
            return "aborted"
        if self.status == "done" and (self._failed_task or self.executive.standing_policies()):
            return "incomplete"
        return self.status

    def finish(self) -> dict[str, Any]:
        """Settle the status and write the ``end`` record; returns the record.

        The record has the ``end_fields`` hook's keys, then ``reason: "time limit"`` when
        the time limit cut the run short.
        """
        self.status = self.outcome()
        cut: dict[str, Any] = {}
        if self._cut_at is not None and self.status != "aborted":
            self.status = "incomplete"  # the time limit came first (at the prompt too)
            self.reporter.flush()
            self._warning(
                f"the run was cut short at the time limit of {self.limit:g} s of simulated "
                f"time: what was still to happen (next at {self._cut_at:.0f} s) did not"
            )
            cut["reason"] = "time limit"
        record: dict[str, Any] = {"type": "end", "status": self.status}
        if self._end_fields is not None:
            record.update(self._end_fields())
        record.update(cut)
        self.record(record)
        return record
