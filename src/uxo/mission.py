"""A mission: the agent, its body and its world, run from English commands.

:class:`Mission` is the UXO agent on the general runner :class:`sneps.agent.Agent`: its
knowledge (``agent.snepslog``, the scenario's, any ``--kb`` files), its lexicon with the
zones of the map, its body in the ASCII world of a scenario. What is UXO's is here: the
world and the scenario, the UXO counts and the battery of the ``end`` record, a charge
armed or going off keeping the run going, the faults still due, the words of the map's
zones (a role's phrase naming the zone nearest now). The rest (English in, reports out,
task status, the transcript and the event log of CONTRACT section 3) is the Agent's.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import IO, Any

import simpy
import simpy.rt

from sneps.acting.base import EVERYTHING, NOW
from sneps.acting.priority import heads_of
from sneps.agent import Agent, Line, Sink, timed
from sneps.english import Lexicon, sentence
from sneps.english.refusals import cycle_refusal
from sneps.errors import read_source
from sneps.terms import App, Term, app, var
from uxo.body import MODALITIES, Body
from uxo.world import Scenario, World
from uxo.world.scenario import RUN_TIME_LIMIT

__all__ = ["Line", "Mission", "agent_knowledge", "knowledge_sources", "load_lexicon",
           "scenario_knowledge_name", "timed"]

MAX_TIME = RUN_TIME_LIMIT  # simulated seconds after which a run is cut short ("incomplete")


def agent_knowledge() -> str:
    """The text of the shipped ``agent.snepslog``."""
    return resources.files("uxo").joinpath("agent.snepslog").read_text(encoding="utf-8")


def knowledge_sources(scenario: Scenario) -> list[tuple[str, str]]:
    """The agent's own knowledge and the scenario's, ``(name, text)``, as a mission tells them.

    Named alike wherever they are read, so that their parse (:func:`sneps.knowledge.parsed`,
    once per text and name) is shared: the scenario's warnings read them before the mission.
    """
    knowledge = [("agent.snepslog", agent_knowledge())]
    if scenario.knowledge:
        knowledge.append((scenario_knowledge_name(scenario), scenario.knowledge))
    return knowledge


def scenario_knowledge_name(scenario: Scenario) -> str:
    """The name the scenario's knowledge is told (and parsed) under."""
    return f"{scenario.file or scenario.name} (knowledge)"


@functools.lru_cache(maxsize=1)
def load_lexicon() -> Lexicon:
    """The shipped lexicon of the domain (``lexicon.toml``), read once."""
    path = resources.files("uxo").joinpath("lexicon.toml")
    with resources.as_file(path) as p:
        return Lexicon.load(p)


@functools.lru_cache(maxsize=32)
def _lexicon_for(roles: tuple[tuple[str, str], ...], names: tuple[str, ...]) -> Lexicon:
    """The lexicon with a map's zone names and roles.

    Its English parser is built once per map, not once per mission.
    """
    return load_lexicon().with_names(dict(roles), names=list(names))


class Mission(Agent):
    """One run of the agent in the world of ``scenario``.

    The knowledge added to the agent's own (the scenario's, ``kb_files``) is refused for
    mistakes seen before anything runs: an act nothing can perform, priorities told in a
    cycle, a told contradiction. ``speed`` paces the world in real time (simulated seconds
    a real second); ``seed`` replaces the scenario's.
    """

    def __init__(
        self,
        scenario: Scenario,
        *,
        line: Line | None = None,
        events: IO[str] | Sink | None = None,
        kb_files: Iterable[Path] = (),
        speed: float | None = None,
        seed: int | None = None,
        trace: bool = False,
    ) -> None:
        if seed is not None:
            scenario = replace(scenario, seed=seed)
        self.scenario = scenario
        env: simpy.Environment = (
            simpy.Environment()
            if speed is None
            else simpy.rt.RealtimeEnvironment(factor=1.0 / speed, strict=False)
        )
        # The world speaks, and senses, only from its processes, once the agent is set up.
        self.world = World(scenario, env, on_line=lambda t, text: self.world_line(text),
                           on_percept=lambda t, kind, data: self._robot.percept(t, kind, data))
        self._robot = Body(self.world, env)
        knowledge = knowledge_sources(scenario)
        knowledge.extend((str(path), read_source(path)) for path in kb_files)
        self._roles = {z.role: z.name for z in reversed(scenario.zones)}
        self._names = tuple(z.name for z in scenario.zones)
        super().__init__(
            knowledge,
            _lexicon_for(tuple(sorted(self._roles.items())), self._names),
            self._robot,
            env=env,
            line=line,
            events=events,
            seed=scenario.seed,
            trace=trace,
            checked=lambda name: name != "agent.snepslog",
            primitive=lambda name: name in MODALITIES,
            quiet=lambda: not self.world.armed and not self.world.exploding,
            due=lambda: bool(self.world.faults_due),
            end_fields=self._end_counts,
            lexicon_now=self._words_now,
            limit=MAX_TIME,
        )

    def _contradicted_priority(self, terms: Iterable[Term]) -> str | None:
        """The refusal of a priority told in English.

        One the knowledge contradicts now, one of an act over itself, or one that would
        close a cycle of priorities in a situation its conditions can make
        (:func:`~sneps.english.refusals.cycle_refusal`); None when all can be taken.
        """
        told = list(terms)
        kb = self.reasoner.kb
        return super()._contradicted_priority(told) or cycle_refusal(
            told, [p for p in kb.beliefs() if kb.is_hypothesis(p)], self.lexicon)

    def _needless(self, act: Term) -> str | None:
        """The reply to a command that is not begun.

        Its goal holds already, or the agent has given up, and would give up at once,
        everything it is told (or this act) for a reason it believes ("I cannot go to Z3: a
        motor needs service.").
        """
        return super()._needless(act) or self._cannot_begin(act)

    def _cannot_begin(self, act: Term) -> str | None:
        acts = set(heads_of(act))
        for held in self.reasoner.ask(app("Holds", app("abandon", var("?a")), NOW)):
            if not (isinstance(held, App) and isinstance(held.args[0], App)):
                continue
            target = held.args[0].args[0]
            if target is not EVERYTHING and target not in acts:
                continue
            kb = self.reasoner.kb
            why = [said for p in sorted(kb.support(held), key=str)
                   if p is not held and (said := self.lexicon.describe_state(p)) is not None]
            doing = self.lexicon.describe_command(act, "base") or str(act)
            self.executive.aborted_task = True  # the command is given up as it is given
            return sentence(f"I cannot {doing}" + (f": {' and '.join(why)}" if why else " now"))
        return None

    def _words_now(self, lexicon: Lexicon) -> Lexicon:
        """The words as the user means them now.

        A role's phrase ("the recharging station") names the zone of that role the body
        senses nearest (``Nearest(role, z)``), the one the knowledge's plans to be at that
        role go to; a role with no zone nearest (its fields all cleared) names the first of
        the map.
        """
        roles = {**self._roles, **self._robot.nearest_zones()}
        if roles == self._roles:
            return lexicon
        return _lexicon_for(tuple(sorted(roles.items())), self._names)

    def _end_counts(self) -> dict[str, Any]:
        """The UXO's keys of the ``end`` record.

        Where the UXO are, the battery's lowest level, whether it was ever flat.
        """
        snap = self.world.snapshot()
        return {"uxo": snap["uxo"], "battery_min": snap["battery_min"],
                "battery_dead": snap["battery_dead"]}

    def run(self, commands: Iterable[str] | None = None) -> str:
        """Give each command (default: the scenario's) when the previous task has ended.

        Returns the status (``done``, ``aborted`` or ``incomplete``) and writes the ``end``
        record. A command written ``@T text`` is given instead at simulated time T, whatever
        the agent is doing then (a question, or an order, in the middle of a task). The
        faults of the scenario due later happen too, as the user wrote them (a motor
        repaired after the task was given up).
        """
        return super().run(self.scenario.commands if commands is None else commands)
