"""Act processes begun in an agent's step, started after it with no ``Initialize`` event.

What happens, and in what order, is what SimPy alone would do: the process starts right
after the step when its ``Initialize`` would have been the next event, and otherwise takes
its turn in SimPy's queue, in the very place SimPy would have given it.
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from typing import Any

import simpy

from sneps.simstarts import Starts
from uxo.mission import Mission
from uxo.world import builtin_scenario


def _story(deferred: bool, before: Callable[[simpy.Environment, list[str]], None]) -> list[str]:
    """What happens when a process is begun in a step, after ``before`` queued its events."""
    env = simpy.Environment()
    starts = Starts(env)
    log: list[str] = []

    def act(name: str) -> Generator[simpy.Event, Any, None]:
        log.append(f"{name} starts at {env.now:g}")
        yield env.timeout(1)
        log.append(f"{name} ends at {env.now:g}")

    def begin(_: simpy.Event) -> None:
        before(env, log)
        if deferred:
            starts.open = starts.usable
        starts.process(act("act"))
        starts.open = False

    env.timeout(2).callbacks.append(begin)
    env.timeout(2).callbacks.append(lambda _: log.append("a later event at 2"))
    while env.peek() < float("inf"):
        env.step()
        while starts.waiting and starts.run_due(lambda: True):
            log.append("started after the step")
    return log


def _nothing(env: simpy.Environment, log: list[str]) -> None:
    pass


def _an_urgent_start_first(env: simpy.Environment, log: list[str]) -> None:
    def other() -> Generator[simpy.Event, Any, None]:
        log.append(f"other starts at {env.now:g}")
        yield env.timeout(0)

    env.process(other())


def test_a_process_begun_in_a_step_starts_right_after_it_as_its_initialize_would_have() -> None:
    story = _story(True, _nothing)
    assert [s for s in story if s != "started after the step"] == _story(False, _nothing)
    assert story[:2] == ["act starts at 2", "started after the step"]


def test_a_process_whose_initialize_comes_after_another_event_waits_for_its_turn() -> None:
    story = _story(True, _an_urgent_start_first)
    assert story == _story(False, _an_urgent_start_first)
    assert story[:2] == ["other starts at 2", "act starts at 2"]


def test_a_process_begun_outside_an_open_step_is_made_as_simpy_makes_it() -> None:
    env = simpy.Environment()

    def gen() -> Generator[simpy.Event, Any, None]:
        yield env.timeout(1)

    Starts(env).process(gen())
    assert type(env._queue[0][3]).__name__ == "Initialize"


def _act_initializations(name: str) -> tuple[int, int]:
    """The SimPy steps of a mission, and those that only began an act's process."""
    m = Mission(builtin_scenario(name))
    steps = inits = 0
    step = m.env.step

    def counted() -> None:
        nonlocal steps, inits
        ev = m.env._queue[0][3]
        steps += 1
        if type(ev).__name__ == "Initialize":
            inits += ev.callbacks[0].__self__._generator.__name__ == "_run"
        step()

    m.env.step = counted  # type: ignore[method-assign]
    assert m.run() == "done"
    return steps, inits


def test_the_acts_the_agent_starts_as_it_reacts_take_no_simpy_step_of_their_own() -> None:
    steps, inits = _act_initializations("appendix-a-gather")
    assert inits <= 4  # the first act, begun as the command is told, and those whose turn waits
    assert steps <= 45
