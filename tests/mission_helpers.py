"""Running a whole mission in a test: its transcript, its event log, and shared worlds.

The transcript's lines and the event log's records; the worlds tests build from the shipped
scenarios instead of retyping their maps.
"""

from __future__ import annotations

import io
import json
from collections.abc import Iterable
from dataclasses import replace
from functools import cache
from typing import Any

from uxo.cli import Transcript
from uxo.mission import Mission
from uxo.world import Fault, ObjectSpec, RobotSpec, Scenario, Zone, builtin_scenario
from uxo.world.geometry import Rect

Events = list[dict[str, Any]]

#: Where the robot of Appendix A starts: parked in Z2, south of the field.
APPENDIX_A_START = (150.0, -20.0)


def run(scenario: Scenario | str) -> tuple[list[str], Events]:
    """Run ``scenario`` (or the builtin scenario of that name) to its end."""
    sc = builtin_scenario(scenario) if isinstance(scenario, str) else scenario
    out, events = io.StringIO(), io.StringIO()
    Mission(sc, line=Transcript(out), events=events).run()
    return out.getvalue().splitlines(), [json.loads(x) for x in events.getvalue().splitlines()]


def uxo(x: float, y: float) -> ObjectSpec:
    """A UXO lying at (x, y)."""
    return ObjectSpec("uxo", (x, y))


def clutter(x: float, y: float) -> ObjectSpec:
    """A piece of clutter lying at (x, y)."""
    return ObjectSpec("clutter", (x, y))


def zone(name: str, role: str, x0: float, y0: float, x1: float, y1: float) -> Zone:
    """A zone of ``role`` over the rectangle from (x0, y0) to (x1, y1)."""
    return Zone(name, role, Rect(x0, y0, x1, y1))


@cache
def shipped(name: str) -> Scenario:
    """The builtin scenario ``name``, loaded once (a scenario is frozen: sharing it is safe)."""
    return builtin_scenario(name)


def started(events: Events) -> list[str]:
    """The acts started, in the order of the event log."""
    return [e["act"] for e in events if e["type"] == "act" and e["phase"] == "start"]


def appendix_a_zones(field: str = "Z1", *, dropoff: bool = True) -> tuple[Zone, ...]:
    """The zones of Appendix A's map, the field called ``field``, without Z4 if not ``dropoff``."""
    zones = shipped("appendix-a-gather").zones
    return tuple(replace(z, name=field) if z.role == "field" else z
                 for z in zones if dropoff or z.role != "drop-off")


def appendix_a(
    *commands: str,
    objects: Iterable[ObjectSpec] = (),
    faults: Iterable[Fault] = (),
    zones: Iterable[Zone] | None = None,
    seed: int = 1,
    name: str = "appendix-a",
    **robot: Any,
) -> Scenario:
    """The map of Appendix A with these objects, faults and commands, and a robot.

    Z1 the field, Z2 parking, Z3 the recharging station, Z4 the drop-off zone:
    ``builtin_scenario("appendix-a-gather")``'s zones, or ``zones``. The robot has the default
    figures of :class:`RobotSpec` but for ``robot`` (it starts parked in Z2 at (150, -20)).
    """
    base = shipped("appendix-a-gather")
    return replace(
        base, name=name, seed=seed, commands=tuple(commands),
        robot=RobotSpec(**{"start": APPENDIX_A_START, **robot}),
        zones=base.zones if zones is None else tuple(zones),
        objects=tuple(objects), faults=tuple(faults), file=None,
    )


#: The two UXOs of Appendix A's gathering demonstration, without its clutter.
TWO_UXOS = (uxo(204.0638, 22.035358), uxo(84.7668, 125.843216))


def three_objects(*commands: str, faults: Iterable[Fault] = (), zones: Iterable[Zone] | None = None,
                  seed: int = 1, **robot: Any) -> Scenario:
    """Appendix A's map with the first three objects of its gathering demonstration.

    Those are a UXO, a piece of clutter and a UXO; the robot is told ``commands`` (default: "Clear
    the field."); see :func:`appendix_a` for the robot.
    """
    return appendix_a(*(commands or ("Clear the field.",)),
                      objects=shipped("appendix-a-gather").objects[:3], faults=faults,
                      zones=zones, seed=seed, **robot)


def with_robot(sc: Scenario, **robot: Any) -> Scenario:
    """``sc`` with these figures of its robot changed."""
    return replace(sc, robot=replace(sc.robot, **robot))


def explorers_map(
    *more: ObjectSpec,
    faults: Iterable[Fault] = (),
    commands: Iterable[str] | None = None,
    **robot: Any,
) -> Scenario:
    """An exploratory tester's map, with two UXOs and a piece of clutter in its field.

    A field Fld, a drop-off zone Dz west of it, a recharging station Chg north of that, a parking
    zone Park south of the field; in the field, two UXOs, a piece of clutter and ``more``; the robot
    starts at (10, -10), in Park.
    """
    return Scenario(
        name="base",
        seed=1,
        commands=("Clear the field.",) if commands is None else tuple(commands),
        robot=RobotSpec(**{"start": (10.0, -10.0), **robot}),
        zones=(
            zone("Fld", "field", 0.0, 0.0, 100.0, 100.0),
            zone("Dz", "drop-off", -30.0, 0.0, -10.0, 20.0),
            zone("Chg", "recharge", -30.0, 30.0, -10.0, 50.0),
            zone("Park", "parking", 0.0, -30.0, 20.0, -5.0),
        ),
        objects=(uxo(50.0, 50.0), clutter(20.0, 20.0), uxo(80.0, 10.0), *more),
        faults=tuple(faults),
    )


def overlap_map() -> Scenario:
    """A map whose drop-off zone (Hole) and parking zone (Home) lie inside the field (Big).

    The robot starts in both, its battery just above the low mark.
    """
    return Scenario(
        name="scenario",
        seed=3,
        commands=("Clear the field.",),
        robot=RobotSpec(start=(50.0, 50.0), battery_start=26.0),
        zones=(
            zone("Big", "field", 0.0, 0.0, 100.0, 100.0),
            zone("Hole", "drop-off", 40.0, 40.0, 60.0, 60.0),
            zone("Plug", "recharge", 90.0, 90.0, 110.0, 110.0),
            zone("Home", "parking", 45.0, 45.0, 55.0, 55.0),
        ),
        objects=(uxo(10.0, 10.0), uxo(95.0, 95.0), uxo(50.0, 50.0), clutter(52.0, 52.0)),
    )
