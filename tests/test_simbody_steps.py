"""A SimBody's acts in SimPy: an act ending alone in its instant costs no end event of its own.

Its end (and what it sensed as it ended) is reported in the event it ends in when nothing
else is due in that instant; with another event due then, after that event, as before.
"""

from __future__ import annotations

from typing import Any

import simpy

from body_helpers import StepLog, run_steps
from sneps.simbody import Act, ActProcess, SimBody
from sneps.terms import Term, app, sym


class _Legs(SimBody):
    acts = {"Walk-to": Act("legs")}

    def do_walk_to(self, act: Term, room: str) -> ActProcess:
        yield from self.work(act, 5.0)
        self.sense("room", believe=[app("In", sym(room))])


def _body() -> tuple[simpy.Environment, _Legs, list[tuple[Any, ...]], list[int]]:
    env = simpy.Environment()
    body = _Legs(env)
    log: list[tuple[Any, ...]] = []
    steps = [0]
    body.bind(StepLog(log, steps))  # type: ignore[arg-type]
    return env, body, log, steps


def test_a_simbody_act_ending_alone_is_reported_with_its_percepts_in_the_event_it_ends_in() -> None:
    env, body, log, steps = _body()
    body.start(app("Walk-to", sym("hall")))
    run_steps(env, steps)
    assert log == [("perceive", ["In(hall)"], False, 2), ("ended", "Walk-to(hall)", "end", 2)]
    assert steps[0] == 2 and not body.busy() and body.ongoing() == []


def test_a_simbody_act_ending_with_another_event_in_its_instant_is_reported_after_it() -> None:
    env, body, log, steps = _body()
    body.start(app("Walk-to", sym("hall")))

    def other() -> Any:
        yield env.timeout(5)
        log.append(("other", env.now))

    env.process(other())
    run_steps(env, steps)
    assert [entry[0] for entry in log] == ["other", "perceive", "ended"]
    assert log[1][2] is False  # the percepts still go with the end


def test_a_stop_asked_in_the_instant_a_simbody_act_started_stops_it_and_only_it() -> None:
    env, body, log, steps = _body()
    act = app("Walk-to", sym("hall"))
    body.start(act)
    body.stop(act)
    run_steps(env, steps)
    assert [entry[:3] for entry in log] == [("ended", "Walk-to(hall)", "stop")]
    assert env.now == 5.0  # (the stopped walk's timeout has passed, with nothing waiting on it)
    body.start(act)  # started again: none of it was done
    run_steps(env, steps)
    assert log[-1][:3] == ("ended", "Walk-to(hall)", "end") and env.now == 10.0


def test_a_process_over_for_the_body_is_freed_once_the_next_act_ends() -> None:
    import gc
    import weakref

    env, body, log, steps = _body()
    gc.disable()  # freed by their counts of references, not by the collector
    try:
        body.start(app("Walk-to", sym("hall")))
        first = weakref.ref(body._procs[app("Walk-to", sym("hall"))])
        run_steps(env, steps)
        body.start(app("Walk-to", sym("kitchen")))
        run_steps(env, steps)
        assert first() is None and log[-1][:3] == ("ended", "Walk-to(kitchen)", "end")
    finally:
        gc.enable()
