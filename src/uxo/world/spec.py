"""The scenario's frozen dataclasses: the robot, the zones, the objects and the faults.

What each field means, its default and its bounds are in ``docs/scenarios.md``; reading a
scenario file into these is :mod:`uxo.world.load`, and what a scenario says to the agent
(its commands, its knowledge, its warnings) is :mod:`uxo.scenario`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from uxo.world.geometry import Point, Rect

KeyPath = tuple[str | int, ...]
"""A key of a scenario file, as a path: ``("zones", 2, "area")``."""

ROLES = ("field", "parking", "recharge", "drop-off", "safe")
KINDS = ("uxo", "clutter")
FAULT_KINDS = (
    "battery-low",
    "false-battery-low",
    "motor-fault",
    "motor-repair",
    "obstacle",
    "dud-charge",
)
ACT_NAMES = (
    "Goto",
    "Turn-to",
    "Search",
    "Pick-up",
    "Drop",
    "Place-charge",
    "Hide",
    "Recharge-battery",
    "Talk-to",
    "Wait",
    "Put-down",
)
SEARCH_ORDERS = ("nearest", "sweep", "random")


@dataclass(frozen=True, slots=True)
class RobotSpec:
    """The robot of a scenario; each field is described in ``docs/scenarios.md``."""

    start: Point
    heading: float = 90.0
    speed: float = 1.0
    turn_rate: float = 90.0
    battery: float = 100.0
    battery_start: float | None = None
    battery_low: float = 25.0
    drain_per_metre: float = 0.05
    drain_per_second: float = 0.01
    recharge_rate: float = 1.0
    charges: int = 3
    near: float = 5.0
    examine_time: float = 2.0
    pick_time: float = 3.0
    drop_time: float = 2.0
    place_time: float = 5.0
    talk_time: float = 5.0
    blast_radius: float = 100.0
    charge_delay: float = 60.0
    bang_count: int = 7
    bang_interval: float = 2.0
    explosion_sense_delay: float = 0.0
    search_order: str = "nearest"

    @property
    def initial_battery(self) -> float:
        """``battery_start`` when given, else the capacity."""
        return self.battery if self.battery_start is None else self.battery_start


@dataclass(frozen=True, slots=True)
class Zone:
    """A named rectangular area with a role (``field``, ``parking``, ``recharge``...)."""

    name: str
    role: str
    area: Rect

    def contains(self, p: Point) -> bool:
        """Whether ``p`` lies in the zone (its border included)."""
        return self.area.contains(p)

    def nearest(self, p: Point) -> Point:
        """The zone's point nearest to ``p``: where going to the zone from ``p`` ends."""
        return self.area.nearest(p)


@dataclass(frozen=True, slots=True)
class ObjectSpec:
    """An object lying in the world at the start: a UXO or a piece of clutter."""

    kind: str
    at: Point


@dataclass(frozen=True, slots=True)
class Fault:
    """An injected event: at a simulated time (``at``) or at an act's nth start or end (``on``)."""

    kind: str
    at: float | None = None
    on: str | None = None
    nth: int = 1
    after: float = 0.0
    line: int | None = None

    @property
    def phase(self) -> str | None:
        """``"start"`` or ``"end"`` for an ``on`` fault, else ``None``."""
        return None if self.on is None else self.on.split(":", 1)[0].strip().lower()

    @property
    def text(self) -> str | None:
        """The lower-cased TEXT of an ``on`` fault (the pattern, lower-cased)."""
        return None if self.on is None else self.on.split(":", 1)[1].strip().lower()

    @property
    def pattern(self) -> str | None:
        """The TEXT of an ``on`` fault as written.

        A SNePSLOG term or a bare name, matched against the term of each act and its
        sub-terms (:mod:`uxo.world.act_match`).
        """
        return None if self.on is None else self.on.split(":", 1)[1].strip()


@dataclass(frozen=True, slots=True)
class Scenario:
    """A whole scenario: the robot, the zones, the objects, the faults and what to say."""

    name: str
    robot: RobotSpec
    zones: tuple[Zone, ...]
    objects: tuple[ObjectSpec, ...] = ()
    faults: tuple[Fault, ...] = ()
    seed: int = 0
    commands: tuple[str, ...] = ()
    knowledge: str = ""
    file: str | None = field(default=None, compare=False)
    lines: Mapping[KeyPath, int] = field(default_factory=dict, compare=False, repr=False)
    """Where each key of the scenario's file is (its line), for warnings at their line: a
    scenario built in code has none."""

    def zone(self, name: str) -> Zone:
        """The zone called ``name``; ``KeyError`` if there is none."""
        for z in self.zones:
            if z.name == name:
                return z
        raise KeyError(name)

    def zones_with_role(self, role: str) -> tuple[Zone, ...]:
        """Every zone with this role, in file order."""
        return tuple(z for z in self.zones if z.role == role)

    def involves_blowing_up(self, commands: Sequence[str] | None = None) -> bool:
        """Whether the scenario speaks of blowing UXOs up.

        See :func:`uxo.scenario.involves_blowing_up`.
        """
        from uxo.scenario import involves_blowing_up

        return involves_blowing_up(self, commands)

    def warnings(self, commands: Sequence[str] | None = None) -> list[str]:
        """What is wrong with the scenario for ``commands`` (:func:`uxo.scenario.warnings`)."""
        from uxo.scenario import warnings

        return warnings(self, commands)

    @property
    def bounds(self) -> Rect:
        """The world: the smallest rectangle holding every zone, object and the start."""
        r = Rect.around([self.robot.start, *(o.at for o in self.objects)])
        for z in self.zones:
            r = r.union(z.area)
        return r


# --------------------------------------------------------------------------------------
