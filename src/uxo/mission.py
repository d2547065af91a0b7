"""A mission: the agent, its body and its world, run from English commands.

:class:`Mission` puts the layers together: the agent's knowledge (``agent.snepslog`` and any
``--kb`` files) in a reasoner, the acting executive, the body, the ASCII world of a scenario,
and the language layer (English commands in, reports out). It writes the transcript (the
agent's reports, the world's lines, the user's input) through one callback and, when asked,
the event log of CONTRACT section 3 (JSON Lines).
"""

from __future__ import annotations

import functools
import json
from collections.abc import Callable, Generator, Iterable
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import IO, Any

import simpy
import simpy.rt

from sneps.acting.checks import check_knowledge
from sneps.acting.executive import Executive
from sneps.english import (
    Ask,
    Lexicon,
    NotUnderstood,
    Perform,
    Reporter,
    StopCommand,
    Tell,
    answer,
    sentence,
    understand,
)
from sneps.errors import read_source
from sneps.inference import Reasoner
from sneps.snepslog import Command, parse
from sneps.terms import App, Term, app, is_rule
from uxo.body import MODALITIES, Body
from uxo.world import Scenario, World
from uxo.world.scenario import RUN_TIME_LIMIT

__all__ = ["Mission", "Line", "agent_knowledge", "load_lexicon", "timed"]

Line = Callable[[str, str], None]
"""Receives ``(kind, text)``: kind is ``input``, ``agent``, ``world`` or ``warning``."""

MAX_TIME = RUN_TIME_LIMIT  # simulated seconds after which a run is cut short ("incomplete")


def timed(command: str) -> tuple[float | None, str]:
    """``"@530 Why are you going to Z3?"`` is ``(530.0, "Why are you going to Z3?")``; a
    command with no ``@T`` prefix is ``(None, command)``."""
    text = command.strip()
    if text.startswith("@"):
        head, _, rest = text[1:].partition(" ")
        try:
            return float(head), rest.strip()
        except ValueError:
            pass
    return None, text


def agent_knowledge() -> str:
    """The text of the shipped ``agent.snepslog``."""
    return resources.files("uxo").joinpath("agent.snepslog").read_text(encoding="utf-8")


@functools.lru_cache(maxsize=1)
def load_lexicon() -> Lexicon:
    """The shipped lexicon of the domain (``lexicon.toml``), read once."""
    path = resources.files("uxo").joinpath("lexicon.toml")
    with resources.as_file(path) as p:
        return Lexicon.load(p)


@functools.lru_cache(maxsize=16)
def _parsed_knowledge(text: str, name: str) -> tuple[Command, ...]:
    """The commands of a knowledge file (parsed once per text: terms are interned)."""
    return tuple(parse(text, file=name))


@functools.lru_cache(maxsize=32)
def _lexicon_for(roles: tuple[tuple[str, str], ...], names: tuple[str, ...]) -> Lexicon:
    """The lexicon with a map's zone names and roles (its English parser is built once per
    map, not once per mission)."""
    return load_lexicon().with_names(dict(roles), names=list(names))


class Mission:
    """One run of the agent in the world of ``scenario``."""

    def __init__(
        self,
        scenario: Scenario,
        *,
        line: Line | None = None,
        events: IO[str] | None = None,
        kb_files: Iterable[Path] = (),
        speed: float | None = None,
        seed: int | None = None,
        trace: bool = False,
    ) -> None:
        if seed is not None:
            scenario = replace(scenario, seed=seed)
        self.scenario = scenario
        self.line: Line = line if line is not None else (lambda kind, text: None)
        self.events = events
        self.env: simpy.Environment = (
            simpy.Environment() if speed is None else simpy.rt.RealtimeEnvironment(factor=1.0 / speed, strict=False)
        )
        self.world = World(scenario, self.env, on_line=self._world_line, on_percept=self._percept)
        self.reasoner = Reasoner(on_warning=self._warning)
        texts = [("agent.snepslog", agent_knowledge())]
        if scenario.knowledge:
            texts.append((f"{scenario.file or scenario.name} (knowledge)", scenario.knowledge))
        for path in kb_files:
            texts.append((str(path), read_source(path)))
        commands = []
        for name, text in texts:  # parse everything first: a bad file is refused whole
            commands.append(_parsed_knowledge(text, name))
        # Knowledge added to the agent's is refused for mistakes seen before anything runs:
        # an act nothing can perform, priorities told in a cycle, a told contradiction.
        check_knowledge(list(zip([n for n, _ in texts], commands, strict=True)),
                        primitive=lambda name: name in MODALITIES,
                        checked=lambda name: name != "agent.snepslog")
        for (name, _), batch in zip(texts, commands, strict=True):
            for c in batch:
                if c.term is not None and c.kind in ("assert", "assert-forward"):
                    self.reasoner.tell(c.term, forward=c.kind == "assert-forward")
                elif c.kind not in ("define-frame", "set-mode"):
                    self._warning(f"{name}:{c.line}: only knowledge is taken from it; ignored: {c.text}")
        self.body = Body(self.world, self.env, log=self._record)
        self.executive = Executive(self.reasoner, self.body, emit=self._executive_record, seed=scenario.seed, trace=trace)
        self.body.executive = self.executive
        self._roles = {z.role: z.name for z in reversed(scenario.zones)}
        self._names = tuple(z.name for z in scenario.zones)
        self.lexicon = _lexicon_for(tuple(sorted(self._roles.items())), self._names)
        self.reporter = Reporter(self.lexicon, self._say)
        self.status = "done"
        self._failed_task = False
        self._begun: set[Term] = set()  # acts started and not over (for the reports)
        self._unbegun: set[Term] = set()  # commands given for which no act has started yet
        self._given = 0  # commands given so far (each performance is numbered)
        self._open: set[int] = set()  # the commands given whose task has not ended yet
        self._gave_up: set[int] = set()  # those whose task was given up before a new command
        self._logged: set[Term] = set()
        self._cut_at: float | None = None  # when the next event was, if the time limit cut the run
        self.on_step: Callable[[], None] | None = None  # called after each simulation step
        for p in self.body.initial_beliefs():
            self.reasoner.tell(p, forward=True)
        self.reasoner.kb.on_believe(self._believed)
        self.reasoner.kb.on_disbelieve(self._disbelieved)
        # What the knowledge does at once with the initial beliefs (a robot that starts with
        # a low battery goes to recharge) is reported like everything after.
        self.executive.settle()

    # ------------------------------------------------------------------ driving

    def tell(self, text: str, echo: bool = True) -> str | None:
        """Give the agent one English sentence; returns its reply, if any (answers,
        acknowledgements, what it did not understand). ``echo`` puts the sentence in the
        transcript (not needed when the user has just typed it)."""
        self._record({"type": "input", "text": text})
        if echo:
            self.line("input", text)
        u = understand(text, self._lexicon_now())
        reply: str | None = None
        if isinstance(u, Perform) and (needless := self._needless(u.act)) is not None:
            reply = needless
        elif isinstance(u, Perform):
            act = u.act
            self._new_task()
            self._unbegun.add(act)
            self._given += 1
            n = self._given
            self._open.add(n)
            if u.urgent:
                # "... now": the command is urgent; how urgent against what is going on is
                # for the knowledge to say (Urgent(a) => priorities).
                urgent = app("Urgent", act)
                self.reasoner.tell(urgent, forward=True)

                def done(ok: bool) -> None:
                    self._untell(urgent)
                    self._task_ended(act, ok, n)

                self.executive.perform(act, done)
            else:
                self.executive.perform(act, lambda ok: self._task_ended(act, ok, n))
        elif isinstance(u, StopCommand):
            if self.executive.idle() and not self.executive.standing_policies():
                reply = "I am not doing anything."  # nothing to stop, nothing given up
            else:
                self.executive.stop_everything()
                reply = "I stopped."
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
            reply = answer(
                u, reasoner=self.reasoner, ongoing=self.executive.ongoing(),
                explain=self.executive.why, lexicon=self._lexicon_now(),
            )
        elif isinstance(u, NotUnderstood):
            reply = u.message
        if reply:
            self._say(reply)
        return reply

    def _lexicon_now(self) -> Lexicon:
        """The words as the user means them now: a role's phrase ("the recharging station")
        names the zone of that role the body senses nearest (``Nearest(role, z)``), the one
        the knowledge's plans to be at that role go to; a role with no zone nearest (its
        fields all cleared) names the first of the map."""
        roles = {**self._roles, **self.body.nearest_zones()}
        if roles == self._roles:
            return self.lexicon
        return _lexicon_for(tuple(sorted(roles.items())), self._names)

    def _needless(self, act: Term) -> str | None:
        """The reply to a command whose act's goal already holds, or None. Such an act is not
        performed, as a cascade skips an act whose goal holds, and not even its
        preconditions are achieved: "Drop the UXO." with empty hands does not drive to the
        drop-off zone first, "Recharge the battery." with a full one not to the station."""
        goal = self.executive.goal_of(act)
        if goal is None or not self.reasoner.holds(goal):
            return None
        doing = self.lexicon.describe_act(act, "base") or str(act)
        state = self.lexicon.describe_state(goal) or f"{goal} holds"
        return sentence(f"I need not {doing}: {state}")

    def _new_task(self) -> None:
        """A command is given: a task given up before it is behind the agent (the end record
        says ``aborted`` only when the task given up is the last word). The commands still
        open when it was given up are remembered as given up: their ends, which may come
        later (an act being stopped), are no failures."""
        if self.executive.aborted_task:
            self._gave_up.update(self._open)
            self.executive.aborted_task = False

    def _contradicted_priority(self, terms: Iterable[Term]) -> str | None:
        """The reply refusing a priority told in English that the agent's knowledge
        contradicts now (the other way round holds), or of an act over itself; None when
        every priority told can be taken. (Priorities told both ways only make the agent go
        back and forth until its battery is flat.)"""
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

    def _untell(self, p: Term) -> None:
        self.reasoner.untell(p)

    def quiet(self) -> bool:
        """The agent has nothing left to do, and no charge is armed or going off."""
        return (self.executive.idle() and not self.world.armed and not self.world.exploding
                and not self.body.busy())

    def run_until_quiet(self, limit: float = MAX_TIME) -> bool:
        """Run the world until :meth:`quiet`. Returns False when the time limit came first."""
        env = self.env
        while not self.quiet():
            when = env.peek()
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
        """Run the world up to simulated time ``until`` (or until it is quiet), so that the
        prompt can take the user's next sentence in the middle of a task."""
        while not self.quiet() and self.env.peek() <= until:
            self.step()
        self.reporter.flush()

    def step(self) -> None:
        """One event of the simulation."""
        if self.env.peek() > self.env.now:
            self.reporter.flush()  # what became believed in the instant just over
        self.env.step()
        if self.on_step is not None:
            self.on_step()

    def run(self, commands: Iterable[str] | None = None) -> str:
        """Give each command when the previous task has ended; returns the status
        (``done``, ``aborted`` or ``incomplete``) and writes the ``end`` record. A command written
        ``@T text`` is given instead at simulated time T, whatever the agent is doing then
        (a question, or an order, in the middle of a task)."""
        sequential: list[str] = []
        self._timed_left = 0
        for text in self.scenario.commands if commands is None else commands:
            when, said = timed(text)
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
            self.env.step()
            if not self.run_until_quiet():
                self.status = "incomplete"
        # The run ends when nothing more is to happen: the faults of the scenario due later
        # happen too (a motor repaired after the task was given up, a battery low after it
        # was done), as the user wrote them. Every command is over by then: a motor fault
        # gives up none of them.
        if self.world.faults_due:
            over = not self.executive.aborted_task and not self.executive.standing_policies()
            while self.status == "done" and self.world.faults_due and self.env.peek() < float("inf"):
                if self._past_limit():
                    break
                self.env.step()
                if not self.run_until_quiet():
                    self.status = "incomplete"
            if over:
                self.executive.aborted_task = False
        self.finish()
        return self.status

    def _past_limit(self, limit: float = MAX_TIME) -> bool:
        """Whether the next event comes after the time limit: the run is then cut short
        (``incomplete``, and the end record says why)."""
        when = self.env.peek()
        if when <= limit:
            return False
        self._cut_at = when
        self.status = "incomplete"
        return True

    def _task_ended(self, act: Term, ok: bool, n: int) -> None:
        """The act of the ``n``-th command is over: one that failed (and was not given up on
        purpose) leaves the run ``incomplete``."""
        self._open.discard(n)
        if not ok and not self.executive.aborted_task and n not in self._gave_up:
            self._failed_task = True
            if act in self._unbegun:
                # Nothing was begun for it (picking up a UXO the robot is not near, parking
                # with no parking zone): the engine's warning says why; the agent says that
                # it could not.
                self._unbegun.discard(act)
                doing = self.lexicon.describe_act(act, "base")
                if doing is not None:
                    self.reporter.flush()
                    self._say(sentence(f"I could not {doing}"))

    def _given_up(self, act: Term) -> None:
        """``act`` was given up with the task (a motor needs service, the battery is flat,
        "Stop."): a command it was done for, for which nothing had begun, would pass without
        a word; the agent says it gave it up ("I gave up clearing the field.")."""
        for command in self.executive.done_for(act):
            if command not in self._unbegun:
                continue
            self._unbegun.discard(command)
            doing = self.lexicon.describe_act(command, "gerund")  # said even of a command
            if doing is not None:  # the reports leave out ("I am clearing the field")
                self.reporter.flush()
                self._say(sentence(f"I gave up {doing}"))

    def _say_at(self, when: float, text: str) -> Generator[Any, Any, None]:
        yield self.env.timeout(max(when - self.env.now, 0.0))
        self._timed_left -= 1
        self.tell(text)

    def finish(self) -> None:
        """Write the ``end`` record."""
        if self.status == "done" and self.executive.aborted_task:
            self.status = "aborted"
        elif self.status == "done" and (self._failed_task or self.executive.standing_policies()):
            # A command's task failed, or its policies are still waiting for what would end
            # it (the field was never cleared): it did not finish.
            self.status = "incomplete"
        end: dict[str, Any] = {}
        if self._cut_at is not None and self.status != "aborted":
            self.status = "incomplete"  # the time limit came first (at the prompt too)
            self.reporter.flush()
            self._warning(f"the run was cut short at the time limit of {MAX_TIME:g} s of simulated "
                          f"time: what was still to happen (next at {self._cut_at:.0f} s) did not")
            end["reason"] = "time limit"
        snap = self.world.snapshot()
        self._record(
            {
                "type": "end",
                "status": self.status,
                "uxo": snap["uxo"],
                "battery_min": snap["battery_min"],
                "battery_dead": snap["battery_dead"],
                **end,
            }
        )

    # ------------------------------------------------------------------ records

    def _record(self, r: dict[str, Any]) -> None:
        if self.events is not None:
            fields = {k: v for k, v in r.items() if not k.startswith("_")}
            self.events.write(json.dumps({"t": round(float(self.env.now), 6), **fields}) + "\n")

    def _world_line(self, t: float, text: str) -> None:
        reporter = getattr(self, "reporter", None)  # the world may speak while we set up
        if reporter is not None:
            reporter.flush()
        self._record({"type": "world", "text": text})
        self.line("world", text)

    def _percept(self, t: float, kind: str, data: dict[str, Any]) -> None:
        self.body.percept(t, kind, data)

    def _say(self, text: str) -> None:
        self._record({"type": "say", "text": text})
        self.line("agent", text)

    def _warning(self, message: str) -> None:
        self._record({"type": "warning", "message": message})
        self.line("warning", message)

    def _executive_record(self, r: dict[str, Any]) -> None:
        kind = r["type"]
        if kind == "act":
            self._record(r)
            term, phase = r["_term"], r["phase"]
            if phase == "start":
                self._begun.add(term)
                if self._unbegun:  # commands for which nothing was begun yet
                    self._unbegun.difference_update(self.executive.done_for(term))
            elif phase in ("end", "fail", "abort"):
                begun = term in self._begun
                self._begun.discard(term)
                if phase == "abort" and self._unbegun and self.executive.aborted_task:
                    self._given_up(term)
                if phase == "abort" and not begun:
                    return  # "I gave up picking up the UXO." only of an act it had begun
            if "goal" not in r:  # an act that ended without its goal is not reported done
                self.reporter.act(phase, term)
        elif kind == "warning":
            self._warning(r["message"])
        elif kind == "say":
            self._say(r["text"])
        else:
            self._record(r)

    def _believed(self, p: Term) -> None:
        if self.events is not None and self.reasoner.kb.is_hypothesis(p) and not is_rule(p):
            self._logged.add(p)
            self._record({"type": "belief", "op": "assert", "prop": str(p)})
        self.reporter.believed(p)

    def _disbelieved(self, p: Term) -> None:
        if self._logged and p in self._logged:
            self._logged.discard(p)
            self._record({"type": "belief", "op": "retract", "prop": str(p)})
