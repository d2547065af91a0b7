"""The whole agent against a scripted controller: the price of reasoning.

The same scenario is run twice in simulated time (no pacing): by the agent
(:class:`uxo.mission.Mission`: English command, knowledge base, executive, body, world,
English reports) and by a controller with no reasoning that does the same mission as a
plain SimPy process on the same :class:`~uxo.world.World`:

- gathering (``Clear the field.``): :func:`uxo.world.controller.clear_field`, then going to
  the parking zone (the agent parks at the end too);
- blowing up (``Blow up the UXOs.``): :func:`uxo.world.controller.blow_up`: search, place a
  charge, hide, recharge when low, wait for the explosion, again until the field is clear;
  then park.

Both are timed in CPU seconds. The agent's figure is split into ``setup`` (building the
mission: loading ``agent.snepslog``, the body, the lexicon), ``english`` (building the
mission's English parser, which the lexicon then keeps, and understanding the command: the
parser remembers what it understood, and the benchmark makes each mission parse its command
once) and
``run`` (from the command to the end: reasoning, acting, the world, the English reports);
``whole`` is all three, and is what "missions per second" counts.
"""

from __future__ import annotations

import time
from collections.abc import Generator
from typing import Any

import simpy

from uxo.world import Scenario, World
from uxo.world.controller import blow_up, clear_field

__all__ = ["APPENDIX_A", "agent_mission", "blow_up", "field", "scripted_mission"]

APPENDIX_A = {"appendix-a-gather": "gather", "appendix-a-blowup": "blowup"}
"""The builtin scenarios measured, and the mission each is."""

COMMANDS = {"gather": "Clear the field.", "blowup": "Blow up the UXOs."}


def field(n: int, seed: int = 1) -> Scenario:
    """A generated field of ``n`` objects (``uxo.world.generate.generate_field``)."""
    from uxo.world.generate import generate_field

    return generate_field(n, seed=seed)


def _gather(world: World) -> Generator[Any, Any, int]:
    report = yield from clear_field(world)
    parking = next((z for z in world.zones if z.role == "parking"), None)
    if parking is not None:
        yield from world.goto(parking.name)
    return report.uxo_delivered


def scripted_mission(scenario: Scenario, mission: str = "gather") -> dict[str, Any]:
    """Run the scripted controller on ``scenario``; CPU seconds, simulated seconds, events."""
    explosions: list[simpy.Event] = []

    def on_percept(t: float, kind: str, data: dict[str, Any]) -> None:
        if kind == "explosion":
            while explosions:
                ev = explosions.pop()
                if not ev.triggered:
                    ev.succeed()

    t0 = time.process_time()
    env = simpy.Environment()
    world = World(scenario, env, None, on_percept)
    proc = env.process(blow_up(world, explosions) if mission == "blowup" else _gather(world))
    events = 0
    while env.peek() != float("inf"):
        env.step()
        events += 1
    cpu = time.process_time() - t0
    snap = world.snapshot()
    assert proc.triggered and proc.ok, "the scripted controller did not finish"
    assert snap["uxo"]["in_field"] == 0 and snap["uxo"]["held"] == 0, snap["uxo"]
    return {"cpu": cpu, "sim": float(env.now), "events": events, "uxo": snap["uxo"]}


def agent_mission(scenario: Scenario, mission: str = "gather") -> dict[str, Any]:
    """Run the whole agent on ``scenario`` with the mission's English command."""
    from sneps.english import understand
    from uxo.mission import Mission

    commands = list(scenario.commands) or [COMMANDS[mission]]
    t0 = time.process_time()
    m = Mission(scenario)
    parser = m.lexicon.parser_cache
    if parser is not None:
        parser.understood.clear()  # each mission pays for understanding its command once
    t1 = time.process_time()
    understand(commands[0], m.lexicon)  # builds the mission's English parser (kept by its lexicon)
    t2 = time.process_time()
    status = m.run(commands)
    t3 = time.process_time()
    snap = m.world.snapshot()
    assert status == "done", status
    assert snap["uxo"]["in_field"] == 0 and snap["uxo"]["held"] == 0, snap["uxo"]
    return {
        "setup": t1 - t0, "english": t2 - t1, "run": t3 - t2, "whole": t3 - t0,
        "sim": float(m.env.now), "decisions": m.executive.decisions, "uxo": snap["uxo"],
    }


def best(fn: Any, *args: Any, repeat: int = 3, key: str = "cpu") -> dict[str, Any]:
    """The run of least ``key`` among ``repeat`` runs of ``fn(*args)``."""
    runs = [fn(*args) for _ in range(repeat)]
    return min(runs, key=lambda r: r[key])
