"""The body's acts in SimPy: how many events an act costs, and that its end keeps its turn.

An act's end is reported in the SimPy event it ends in when nothing else is to happen in
that instant (its process's own end event would have been the next one), with the percepts
it sensed as it ended; with another event due in that instant, it waits for its turn.
"""

from __future__ import annotations

from typing import Any

import simpy

from body_helpers import StepLog, run_steps
from mission_helpers import three_objects
from sneps.terms import Term, app, num, sym
from uxo.body import RobotBody
from uxo.world import World


def _body() -> tuple[simpy.Environment, RobotBody, list[tuple[Any, ...]], list[int]]:
    env = simpy.Environment()
    world = World(three_objects("Clear the field."), env,
                  on_percept=lambda t, kind, data: body.percept(t, kind, data))
    body = RobotBody(world, env)
    log: list[tuple[Any, ...]] = []
    steps = [0]
    body.bind(StepLog(log, steps))  # type: ignore[arg-type]
    return env, body, log, steps


def test_an_act_ending_alone_in_its_instant_is_reported_in_the_event_it_ends_in() -> None:
    env, body, log, steps = _body()
    body.start(app("Wait", num(5)))
    run_steps(env, steps)
    # its start, its 5 s: no event of its own for its end
    assert log == [("ended", "Wait(5)", "end", 2)] and env.now == 5.0


def test_the_percepts_of_an_act_ending_alone_go_with_its_end_in_the_same_event() -> None:
    env, body, log, steps = _body()
    body.start(app("Turn-to", sym("Z3")))  # a turn of 1 s, which draws on the full battery
    run_steps(env, steps)
    assert log == [
        ("perceive", ["~Battery-full", "~Battery-low"], True, 2),  # delivered as it yields
        ("perceive", ["Facing(Z3)"], False, 3),  # with the end, in the event the turn ends
        ("ended", "Turn-to(Z3)", "end", 3),
    ]
    assert steps[0] == 3 and not body.busy()


def test_an_act_ending_with_another_event_in_its_instant_is_reported_after_that_event() -> None:
    env, body, log, steps = _body()
    body.start(app("Wait", num(5)))

    def other() -> Any:  # its 5 s begin after the act's: its event comes after the act's end
        yield env.timeout(5)
        log.append(("other", env.now, steps[0]))

    env.process(other())
    run_steps(env, steps)
    assert log == [("other", 5.0, 4), ("ended", "Wait(5)", "end", 5)]


def test_the_zones_the_robot_is_in_follow_it_from_one_point_to_the_next() -> None:
    env, body, _log, steps = _body()
    w = body.world
    before = [z.name for z in w.zones_at()]
    body.start(app("Goto", sym("Z3")))
    run_steps(env, steps)
    assert [z.name for z in w.zones_at()] == [z.name for z in w.zones if z.contains(w.robot.at)]
    assert "Z3" in [z.name for z in w.zones_at()] and "Z3" not in before
    assert [z.name for z in w.zones_at((1e9, 1e9))] == []


def test_the_world_is_told_of_act_starts_and_ends_only_when_a_fault_waits_for_one() -> None:
    from uxo.world import Fault

    env = simpy.Environment()
    assert not World(three_objects("Clear the field."), env).watches_acts
    faults = [Fault("motor-fault", on="start:Goto")]
    assert World(three_objects("Clear the field.", faults=faults), env).watches_acts


def test_the_body_works_out_the_modality_of_an_act_once(monkeypatch: Any) -> None:
    import uxo.body as body_module

    asked: list[Term] = []
    real = body_module.act_name
    monkeypatch.setattr(body_module, "act_name", lambda t: asked.append(t) or real(t))
    env = simpy.Environment()
    body = RobotBody(World(three_objects(), env), env)
    goto, search = app("Goto", sym("Z1")), sym("Search")
    assert [body.modality_of(a) for a in (goto, search, goto, search, sym("Dance"))] == [
        "locomotion", "locomotion", "locomotion", "locomotion", None]
    assert asked.count(goto) == 1 and asked.count(search) == 1


def test_the_body_builds_a_percept_record_only_while_its_log_hears_percepts() -> None:
    from sneps.records import Heard

    env = simpy.Environment()
    world = World(three_objects("Clear the field."), env,
                  on_percept=lambda t, kind, data: body.percept(t, kind, data))
    body = RobotBody(world, env)
    records: list[dict[str, Any]] = []
    hearing = [False]
    body.bind(StepLog([], [0]), Heard(records.append,  # type: ignore[arg-type]
                                      lambda kind: hearing[0]))
    body.start(app("Turn-to", sym("Z3")))
    env.run(until=0.5)
    assert records == []  # the battery's readings as the turn began: heard by no one
    hearing[0] = True
    env.run()
    assert [r["prop"] for r in records] == ["Facing(Z3)"]
