"""The agent runner and the SimPy body base class.

A small agent in a few dozen lines, and the timing rules a SimPy body must keep (a stop in
the instant of its start, a percept from inside the sensing process, a stopped act resumed
with its progress).
"""

from __future__ import annotations

import io
import json
from typing import Any

import pytest
import simpy

from sneps.agent import Agent, load_knowledge, timed, transcript
from sneps.errors import SnepsError
from sneps.inference import Reasoner
from sneps.simbody import Act, ActFailed, ActProcess, SimBody
from sneps.snepslog import parse_term
from sneps.terms import Term

# ---------------------------------------------------------------- a lamp robot, whole

LAMP_KB = """
all(r)(Room(r) => Goal(Walk-to(r), In(r))).
all(r)(Room(r) => GoalPlan(In(r), Walk-to(r))).
all(r)(Room(r) => Goal(Switch-on(r), Lit(r))).
all(r)(Room(r) => Precondition(Switch-on(r), In(r))).
all(r)(Room(r) => ActPlan(Light(r), Switch-on(r))).
all(r)(Room(r) => Goal(Light(r), Lit(r))).
"""

LAMP_LEXICON = """
[individuals.hall]
kind = "room"
say = "the hall"
[individuals.kitchen]
kind = "room"
say = "the kitchen"
[acts.Walk-to]
args = ["room"]
verb = "walk"
rest = "to {0}"
[acts.Switch-on]
args = ["room"]
verb = "switch"
rest = "on the light in {0}"
[acts.Light]
args = ["room"]
verb = "light"
rest = "{0}"
report = false
[states.In]
args = ["room"]
say = "I am in {0}"
unique = true
[states.Lit]
args = ["room"]
say = "the light in {0} is on"
[questions]
where = "In"
"""


class LampBody(SimBody):
    acts = {"Walk-to": Act("legs"), "Switch-on": Act("hand", also_uses=("legs",))}

    def __init__(self, env: simpy.Environment) -> None:
        super().__init__(env)
        self.room = "hall"

    def initial_beliefs(self) -> list[Term | str]:
        return ["Room(hall)", "Room(kitchen)", "In(hall)"]

    def do_walk_to(self, act: Term, room: str) -> ActProcess:
        if room == "attic":
            raise ActFailed("the attic door is locked")
        self.sense("left", retract=[f"In({self.room})"])
        yield from self.work(act, 5.0)
        self.room = room
        self.sense("arrived", believe=[f"In({room})"])

    def do_switch_on(self, act: Term, room: str) -> ActProcess:
        if room != self.room:
            raise ActFailed(f"the switch of {room} is out of reach")
        yield self.env.timeout(1.0)
        self.sense("light", believe=[f"Lit({room})"])


def lamp(**kw: Any) -> tuple[Agent, io.StringIO, list[dict[str, Any]]]:
    from sneps.english import Lexicon

    out, records = io.StringIO(), []
    body = LampBody(simpy.Environment())
    agent = Agent([("lamp.snepslog", LAMP_KB)], Lexicon.loads(LAMP_LEXICON), body,
                  line=transcript(out), events=records.append, **kw)
    return agent, out, records


def test_a_lamp_robot_built_with_the_runner_lights_the_kitchen_when_told_in_english() -> None:
    agent, out, records = lamp()
    assert agent.run(["Light the kitchen."]) == "done"
    assert out.getvalue().splitlines() == [
        ": Light the kitchen.",
        "I am walking to the kitchen.",
        "I walked to the kitchen.",
        "I am in the kitchen.",
        "I am switching on the light in the kitchen.",
        "I switched on the light in the kitchen.",
        "The light in the kitchen is on.",
    ]
    assert [t.status for t in agent.tasks] == ["done"]
    assert records[0] == {"t": 0.0, "type": "input", "text": "Light the kitchen."}
    assert records[-1] == {"t": 6.0, "type": "end", "status": "done"}
    kinds = {r["type"] for r in records}
    assert {"input", "say", "act", "percept", "belief", "end"} <= kinds
    assert all("_term" not in r for r in records)


def test_the_lamp_robot_answers_questions_and_says_a_needless_command_is_needless() -> None:
    agent, _out, _ = lamp()
    assert agent.tell("Where are you?") == "I am in the hall."
    agent.run(["Light the kitchen."])
    assert agent.tell("Is the light in the kitchen on?") == "Yes, the light in the kitchen is on."
    assert (
        agent.tell("Light the kitchen.")
        == "I need not light the kitchen: the light in the kitchen is on."
    )


def test_the_agent_takes_snepslog_commands_questions_and_performs_as_tasks() -> None:
    agent, _out, _ = lamp()
    assert agent.tell_snepslog("In(?r)?") == ["In(hall)"]
    agent.tell_snepslog("perform Light(kitchen)")
    agent.run_until_quiet()
    assert [t.status for t in agent.tasks] == ["done"]
    assert [str(a) for a in agent.ask("Lit(?r)")] == ["Lit(kitchen)"]


def test_a_command_that_fails_makes_the_run_incomplete_and_its_task_failed() -> None:
    agent, _out, records = lamp()
    agent.tell_snepslog("Room(attic).")
    task = agent.perform("Light(attic)")  # its door is locked: the walk there fails
    agent.run_until_quiet()
    assert ("act", "Walk-to(attic)", "fail") in [
        (r["type"], r.get("act"), r.get("phase")) for r in records
    ]
    assert task.status == "failed"
    assert agent.finish()["status"] == "incomplete"


def test_stop_gives_up_the_task_and_the_run_is_aborted() -> None:
    agent, _out, _ = lamp()
    agent.tell("Light the kitchen.")
    agent.advance(2.0)
    assert agent.tell("Stop.") == "I stopped."
    agent.run_until_quiet()
    assert [t.status for t in agent.tasks] == ["aborted"]
    assert agent.finish()["status"] == "aborted"


def test_the_end_record_carries_the_domains_keys_and_the_log_is_json_lines() -> None:
    from sneps.english import Lexicon

    stream = io.StringIO()
    body = LampBody(simpy.Environment())
    agent = Agent([("lamp.snepslog", LAMP_KB)], Lexicon.loads(LAMP_LEXICON), body,
                  events=stream, end_fields=lambda: {"room": body.room})
    agent.run(["Light the kitchen."])
    lines = [json.loads(x) for x in stream.getvalue().splitlines()]
    assert lines[-1] == {"t": 6.0, "type": "end", "status": "done", "room": "kitchen"}
    assert all(list(r)[:2] == ["t", "type"] for r in lines)


def test_a_run_reaching_the_agents_time_limit_is_cut_short_with_a_warning_and_its_reason() -> None:
    agent, out, records = lamp(limit=3.0)  # the walk to the kitchen ends at 5 s
    assert agent.run(["Light the kitchen."]) == "incomplete"
    assert records[-1] == {"t": 0.0, "type": "end", "status": "incomplete", "reason": "time limit"}
    assert out.getvalue().splitlines()[-1] == (
        "warning: the run was cut short at the time limit of 3 s of simulated time: "
        "what was still to happen (next at 5 s) did not")


def test_a_timed_command_after_the_time_limit_is_never_given() -> None:
    agent, _out, records = lamp(limit=10.0)
    assert agent.run(["Light the kitchen.", "@20 Where are you?"]) == "incomplete"
    assert [r["text"] for r in records if r["type"] == "input"] == ["Light the kitchen."]
    assert records[-1]["reason"] == "time limit"


def test_an_agent_reads_its_timed_commands_with_the_timed_hook_it_is_given() -> None:
    agent, _out, records = lamp(
        timed=lambda text: (2.0, text) if text == "Where?" else (None, text)
    )
    agent.run(["Light the kitchen.", "Where?"])
    assert [(r["t"], r["text"]) for r in records if r["type"] == "input"] == [
        (0.0, "Light the kitchen."), (2.0, "Where?")]


def test_knowledge_that_names_an_act_nothing_can_do_is_refused_with_its_line() -> None:
    from sneps.english import Lexicon

    with pytest.raises(SnepsError) as err:
        Agent([("lamp.snepslog", LAMP_KB), ("extra.snepslog", "\nwheneverdo(Dark, Fly).")],
              Lexicon.loads(LAMP_LEXICON), LampBody(simpy.Environment()))
    assert str(err.value).startswith("extra.snepslog:2:1: error: Fly cannot be performed")


def test_load_knowledge_tells_a_text_and_warns_of_what_is_not_knowledge() -> None:
    warnings: list[str] = []
    r = Reasoner(on_warning=warnings.append)
    load_knowledge(
        r, ("k.snepslog", "Man(socrates).\nall(x)(Man(x) => Mortal(x)).\nMortal(socrates)?")
    )
    assert r.holds(parse_term("Mortal(socrates)"))
    assert warnings == ["k.snepslog:3: only knowledge is taken from it; ignored: Mortal(socrates)?"]


def test_load_knowledge_reads_a_path(tmp_path: Any) -> None:
    path = tmp_path / "k.snepslog"
    path.write_text("Lit(hall).\n")
    r = Reasoner()
    load_knowledge(r, path)
    load_knowledge(r, str(path))
    assert r.holds(parse_term("Lit(hall)"))


def test_a_timed_command_is_its_time_and_its_text() -> None:
    assert timed("@12.5 Where are you?") == (12.5, "Where are you?")
    assert timed("Stop.") == (None, "Stop.")


# ---------------------------------------------------------------- the body's timing rules


class FakeExecutive:
    """Records what a body reports, as the executive would receive it."""

    def __init__(self) -> None:
        self.ended_calls: list[tuple[float, str, str]] = []
        self.percepts: list[tuple[float, list[str], list[str]]] = []
        self.env: simpy.Environment | None = None

    def ended(self, act: Term, phase: str, reason: str | None = None) -> None:
        assert self.env is not None
        self.ended_calls.append((self.env.now, phase, str(act)))

    def perceive(self, beliefs: Any = (), retractions: Any = (), settle: bool = True) -> None:
        assert self.env is not None
        self.percepts.append(
            (self.env.now, [str(b) for b in beliefs], [str(r) for r in retractions])
        )


class Worker(SimBody):
    acts = {"Job": Act("hands"), "Sense": Act("eyes")}

    def do_job(self, act: Term) -> ActProcess:
        yield from self.work(act, 10.0)

    def do_sense(self, act: Term) -> ActProcess:
        yield self.env.timeout(1.0)
        self.sense("seen", believe=["Seen"])
        yield self.env.timeout(1.0)


def worker() -> tuple[Worker, FakeExecutive, simpy.Environment]:
    env = simpy.Environment()
    body, ex = Worker(env), FakeExecutive()
    ex.env = env
    body.bind(ex)  # type: ignore[arg-type]
    return body, ex, env


def test_a_stop_in_the_same_instant_as_its_start_is_a_stop_not_a_failure() -> None:
    body, ex, env = worker()
    job = parse_term("Job")
    body.start(job)
    body.stop(job)
    env.run()
    assert ex.ended_calls == [(0, "stop", "Job")]


def test_a_stopped_act_started_again_goes_on_from_the_progress_the_world_kept() -> None:
    body, ex, env = worker()
    job = parse_term("Job")
    body.start(job)
    env.run(until=4)
    body.stop(job)
    env.run(until=5)
    assert body.progress(job) == 4.0
    body.start(job)
    env.run()
    assert ex.ended_calls == [(4, "stop", "Job"), (11, "end", "Job")]
    assert body.progress(job) == 0.0


def test_percepts_sensed_during_an_act_are_delivered_after_the_process_yields_and_before_its_end(
) -> None:
    body, ex, env = worker()
    body.start(parse_term("Sense"))
    env.run()
    assert ex.percepts == [(1, ["Seen"], [])]
    assert ex.ended_calls == [(2, "end", "Sense")]


def test_an_act_that_cannot_begin_fails_after_start_returns() -> None:
    body, ex, env = worker()
    body.start(parse_term("Fly"))
    assert ex.ended_calls == []
    env.run()
    assert ex.ended_calls == [(0, "fail", "Fly")]


class Guard(SimBody):
    """Walks its round.

    Sensing an intruder from inside the walk makes the executive stop the walk (fleeing is
    higher) in the very process that sensed it.
    """

    acts = {"Walk": Act("legs"), "Flee": Act("legs")}

    seen = False

    def do_walk(self, act: Term) -> ActProcess:
        if not self.seen:
            yield from self.work(act, 3.0)
            self.seen = True
            self.sense("intruder", believe=["Intruder"])
        yield from self.work(("rest of", act), 3.0)

    def do_flee(self, act: Term) -> ActProcess:
        yield self.env.timeout(2.0)
        self.sense("safe", retract=["Intruder"])


def test_a_percept_from_inside_the_process_that_sensed_it_stops_that_act_and_it_resumes() -> None:
    from sneps.english import Lexicon

    records: list[dict[str, Any]] = []
    body = Guard(simpy.Environment())
    agent = Agent([("guard.snepslog", "wheneverdo(Intruder, Flee).\n"
                   "Holds(p-higher(Flee, Walk), NOW).\n")],
                  Lexicon.loads(""), body, events=records.append)
    agent.perform("Walk")
    agent.run_until_quiet()
    acts = [(r["t"], r["act"], r["phase"]) for r in records if r["type"] == "act"]
    assert acts == [(0.0, "Walk", "start"), (3.0, "Walk", "stop"), (3.0, "Flee", "start"),
                    (5.0, "Flee", "end"), (5.0, "Walk", "start"), (8.0, "Walk", "end")]
    assert [t.status for t in agent.tasks] == ["done"]


class Bell(SimBody):
    acts = {"Listen": Act("ears")}

    def do_listen(self, act: Term) -> ActProcess:
        yield self.env.timeout(1.0)
        self.sense("ring", believe=["Ring"], event=True)
        yield self.env.timeout(1.0)


def test_an_event_percept_is_believed_for_its_instant_and_withdrawn_just_after() -> None:
    env = simpy.Environment()
    body, ex = Bell(env), FakeExecutive()
    ex.env = env
    body.bind(ex)  # type: ignore[arg-type]
    body.start(parse_term("Listen"))
    env.run()
    (t1, believed, _), (t2, _, withdrawn) = ex.percepts
    assert (t1, believed) == (1.0, ["Ring"])
    assert withdrawn == ["Ring"] and 1.0 < t2 < 1.001


def test_an_agent_with_no_log_and_no_transcript_builds_no_record_of_what_it_says(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sneps.english import Lexicon

    built: list[dict[str, Any]] = []
    monkeypatch.setattr(Agent, "record", lambda self, r: built.append(r))
    agent = Agent([("lamp.snepslog", LAMP_KB)], Lexicon.loads(LAMP_LEXICON),
                  LampBody(simpy.Environment()))
    assert agent.run(["Light the kitchen."]) == "done"
    assert not [r for r in built if r["type"] in ("say", "world", "warning")]


def test_a_transcript_given_to_an_agent_in_the_middle_of_its_run_hears_the_rest() -> None:
    from sneps.english import Lexicon

    agent = Agent([("lamp.snepslog", LAMP_KB)], Lexicon.loads(LAMP_LEXICON),
                  LampBody(simpy.Environment()))
    agent.tell("Light the kitchen.")
    agent.advance(4.0)
    out = io.StringIO()
    agent.line = transcript(out)
    agent.run_until_quiet()
    assert out.getvalue().splitlines() == [
        "I walked to the kitchen.",
        "I am in the kitchen.",
        "I am switching on the light in the kitchen.",
        "I switched on the light in the kitchen.",
        "The light in the kitchen is on.",
    ]


def test_an_agent_with_no_log_passes_none_of_its_executives_or_bodys_records_on(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sneps.english import Lexicon

    built: list[str] = []
    monkeypatch.setattr(Agent, "record", lambda self, r: built.append(r["type"]))
    agent = Agent([("lamp.snepslog", LAMP_KB)], Lexicon.loads(LAMP_LEXICON),
                  LampBody(simpy.Environment()))
    assert agent.run(["Light the kitchen."]) == "done"
    assert built == ["input", "end"]


def test_an_agent_with_no_log_is_given_no_percept_record_by_its_body(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sneps.english import Lexicon

    given: list[str] = []
    real = Agent._body_record
    monkeypatch.setattr(Agent, "_body_record", lambda self, r: (given.append(r["type"]),
                                                                real(self, r)))
    agent = Agent([("lamp.snepslog", LAMP_KB)], Lexicon.loads(LAMP_LEXICON),
                  LampBody(simpy.Environment()))
    assert agent.run(["Light the kitchen."]) == "done"
    assert "percept" not in given


def test_a_log_given_to_an_agent_in_the_middle_of_its_run_hears_the_rest_of_its_percepts() -> None:
    from sneps.english import Lexicon

    agent = Agent([("lamp.snepslog", LAMP_KB)], Lexicon.loads(LAMP_LEXICON),
                  LampBody(simpy.Environment()))
    agent.tell("Light the kitchen.")
    agent.advance(4.0)
    records: list[dict[str, Any]] = []
    agent.sink = records.append
    agent.run_until_quiet()
    assert [(r["t"], r["prop"]) for r in records if r["type"] == "percept"] == [
        (5.0, "In(kitchen)"), (6.0, "Lit(kitchen)"),
    ]
