"""The records the world hands out: its percepts and its snapshot, typed, made here.

A percept is a :class:`PerceptKind` and its data, a :class:`typing.TypedDict` made by one
of the functions below (the one place where the data's layout is decided: the fields in
their order, points as lists), so the sink of the world's percepts receives
``(t, kind, data)`` with ``data`` a plain JSON-able dict. The snapshot
(:meth:`uxo.world.World.snapshot`) is a :class:`Snapshot`.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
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


class ZoneAt(TypedDict):
    """``in-zone``, ``left-zone``: the zone, its role, and where the robot is."""

    zone: str
    role: str
    at: list[float]


class ZoneRole(TypedDict):
    """``facing``, ``zone-clear``: the zone and its role."""

    zone: str
    role: str


class ObjectSeen(TypedDict):
    """``near-object``: an object examined, its kind (uxo|clutter), id and place."""

    kind: str
    id: int
    at: list[float]


class Held(TypedDict):
    """``holding``: the object now in the gripper."""

    kind: str
    id: int


class EmptyHanded(TypedDict):
    """``empty-handed``: where the object went (drop-off|ground|charge|destroyed), the zone."""

    where: str
    zone: str | None


class ChargePlaced(TypedDict):
    """``charge-placed``: where, the charges left, and when it explodes."""

    at: list[float]
    charges: int
    explodes: float


class Explosion(TypedDict):
    """``explosion``: where, and how many UXOs it destroyed."""

    at: list[float]
    destroyed: int


class At(TypedDict):
    """``dud-charge``, ``caught-in-blast``, ``safe``, ``obstacle``: where it happened."""

    at: list[float]


class Level(TypedDict):
    """``battery-low``, ``battery-flat``, ``battery-full``, ``battery-used``: the level."""

    level: float


class MisreadLevel(TypedDict):
    """``battery-low`` from a faulty sensor: the level it reads, and that it is a glitch."""

    level: float
    sensor_glitch: bool


class MotorFault(TypedDict):
    """``motor-fault``: why the motors need service."""

    reason: str


class Nothing(TypedDict):
    """``motor-ok``: no data."""


Percept = (ZoneAt | ZoneRole | ObjectSeen | Held | EmptyHanded | ChargePlaced | Explosion
           | At | Level | MisreadLevel | MotorFault | Nothing)
"""The data of a percept."""

LineSink = Callable[[float, str], None]
PerceptSink = Callable[[float, str, dict[str, Any]], None]


# -- the percepts' data, made here only: points become lists (JSON-able, and copies) --


def zone_at(zone: str, role: str, at: Point) -> ZoneAt:
    """The data of ``in-zone`` and ``left-zone``."""
    return {"zone": zone, "role": role, "at": list(at)}


def zone_role(zone: str, role: str) -> ZoneRole:
    """The data of ``facing`` and ``zone-clear``."""
    return {"zone": zone, "role": role}


def object_seen(kind: str, oid: int, at: Point) -> ObjectSeen:
    """The data of ``near-object``."""
    return {"kind": kind, "id": oid, "at": list(at)}


def held(kind: str, oid: int) -> Held:
    """The data of ``holding``."""
    return {"kind": kind, "id": oid}


def empty_handed(where: str, zone: str | None) -> EmptyHanded:
    """The data of ``empty-handed``."""
    return {"where": where, "zone": zone}


def charge_placed(at: Point, charges: int, explodes: float) -> ChargePlaced:
    """The data of ``charge-placed``."""
    return {"at": list(at), "charges": charges, "explodes": explodes}


def explosion(at: Point, destroyed: int) -> Explosion:
    """The data of ``explosion``."""
    return {"at": list(at), "destroyed": destroyed}


def at(p: Point) -> At:
    """The data of ``dud-charge``, ``caught-in-blast``, ``safe`` and ``obstacle``."""
    return {"at": list(p)}


def level(value: float) -> Level:
    """The data of ``battery-low``, ``battery-flat``, ``battery-full`` and ``battery-used``."""
    return {"level": value}


def misread_level(value: float) -> MisreadLevel:
    """The data of a ``battery-low`` read by a faulty sensor."""
    return {"level": value, "sensor_glitch": True}


def motor_fault(reason: str) -> MotorFault:
    """The data of ``motor-fault``."""
    return {"reason": reason}


def nothing() -> Nothing:
    """The data of ``motor-ok``."""
    return {}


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
