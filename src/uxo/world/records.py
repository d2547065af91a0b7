"""The records the world hands out: its percepts and its snapshot, typed, serialised here.

A percept is a :class:`PerceptKind` and one of the frozen records below; the sink of the
world's percepts receives ``(t, kind, data)`` with ``data`` the record as a plain JSON-able
dict (:func:`percept_data`: the record's fields in their order, points as lists). The
snapshot (:meth:`uxo.world.World.snapshot`) is a :class:`Snapshot`.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Any, TypedDict

from uxo.world.geometry import Point


class PerceptKind(enum.StrEnum):
    """What the robot senses, as the world names it (see ``docs/world.md``)."""

    IN_ZONE = "in-zone"
    LEFT_ZONE = "left-zone"
    FACING = "facing"
    NEAR_OBJECT = "near-object"
    ZONE_CLEAR = "zone-clear"
    HOLDING = "holding"
    EMPTY_HANDED = "empty-handed"
    CHARGE_PLACED = "charge-placed"
    EXPLOSION = "explosion"
    DUD_CHARGE = "dud-charge"
    CAUGHT_IN_BLAST = "caught-in-blast"
    SAFE = "safe"
    BATTERY_LOW = "battery-low"
    BATTERY_FLAT = "battery-flat"
    BATTERY_FULL = "battery-full"
    BATTERY_USED = "battery-used"
    MOTOR_FAULT = "motor-fault"
    MOTOR_OK = "motor-ok"
    OBSTACLE = "obstacle"


@dataclass(frozen=True, slots=True)
class ZoneAt:
    """``in-zone``, ``left-zone``: the zone, its role, and where the robot is."""

    zone: str
    role: str
    at: Point


@dataclass(frozen=True, slots=True)
class ZoneRole:
    """``facing``, ``zone-clear``: the zone and its role."""

    zone: str
    role: str


@dataclass(frozen=True, slots=True)
class ObjectSeen:
    """``near-object``: an object examined, its kind (uxo|clutter), id and place."""

    kind: str
    id: int
    at: Point


@dataclass(frozen=True, slots=True)
class Held:
    """``holding``: the object now in the gripper."""

    kind: str
    id: int


@dataclass(frozen=True, slots=True)
class EmptyHanded:
    """``empty-handed``: where the object went (drop-off|ground|charge|destroyed), the zone."""

    where: str
    zone: str | None


@dataclass(frozen=True, slots=True)
class ChargePlaced:
    """``charge-placed``: where, the charges left, and when it explodes."""

    at: Point
    charges: int
    explodes: float


@dataclass(frozen=True, slots=True)
class Explosion:
    """``explosion``: where, and how many UXOs it destroyed."""

    at: Point
    destroyed: int


@dataclass(frozen=True, slots=True)
class At:
    """``dud-charge``, ``caught-in-blast``, ``safe``, ``obstacle``: where it happened."""

    at: Point


@dataclass(frozen=True, slots=True)
class Level:
    """``battery-low``, ``battery-flat``, ``battery-full``, ``battery-used``: the level."""

    level: float


@dataclass(frozen=True, slots=True)
class MisreadLevel:
    """``battery-low`` from a faulty sensor: the level it reads, and that it is a glitch."""

    level: float
    sensor_glitch: bool = True


@dataclass(frozen=True, slots=True)
class MotorFault:
    """``motor-fault``: why the motors need service."""

    reason: str


@dataclass(frozen=True, slots=True)
class Nothing:
    """``motor-ok``: no data."""


Percept = (ZoneAt | ZoneRole | ObjectSeen | Held | EmptyHanded | ChargePlaced | Explosion
           | At | Level | MisreadLevel | MotorFault | Nothing)
"""The data of a percept, before it is serialised."""

LineSink = Callable[[float, str], None]
PerceptSink = Callable[[float, str, dict[str, Any]], None]

_FIELDS: dict[type, tuple[str, ...]] = {}


def percept_data(p: Percept) -> dict[str, Any]:
    """The percept's data as the sink receives it: a plain dict, points as lists."""
    names = _FIELDS.get(type(p))
    if names is None:
        names = _FIELDS[type(p)] = tuple(f.name for f in fields(p))
    out: dict[str, Any] = {}
    for name in names:
        v = getattr(p, name)
        out[name] = list(v) if isinstance(v, (tuple, list)) else v
    return out


class UxoCount(TypedDict):
    """Where the UXOs are: how many in all, disposed of, destroyed, on the ground, held."""

    total: int
    in_dropoff: int
    destroyed: int
    in_field: int
    held: int


class RobotState(TypedDict):
    """The robot in a snapshot."""

    at: list[float]
    heading: float
    holding: str | None
    charges: int
    motor_ok: bool
    zones: list[str]


class ObjectState(TypedDict):
    """An object in a snapshot."""

    id: int
    kind: str
    at: list[float]
    where: str
    examined: bool


class ArmedState(TypedDict):
    """An armed charge in a snapshot."""

    at: list[float]
    explodes: float


class Snapshot(TypedDict):
    """The world at one moment (the event log's ``end`` record takes its UXO count)."""

    t: float
    uxo: UxoCount
    battery: float
    battery_min: float
    battery_dead: bool
    robot: RobotState
    objects: list[ObjectState]
    armed: list[ArmedState]
