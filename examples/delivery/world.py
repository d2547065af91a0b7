"""The house: a small SimPy world of rooms along a corridor, parcels, a charging dock and a
front door where couriers ring.

The world knows nothing of the agent: it moves the robot, drains and charges its battery,
keeps where each parcel is, and rings the doorbell when a courier comes. It speaks in its
own voice (``on_line``: "The robot is going to the office.") and tells the robot's body
what can be sensed (``on_percept(kind, data)``: ``battery-low``, ``doorbell``, ...).
Everything it does can be stopped half-way and leaves the house consistent: a robot stopped
between two rooms stays there, a battery stopped charging keeps its charge.
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from dataclasses import dataclass, field
from typing import Any

import simpy

__all__ = ["Courier", "House", "HouseSpec", "Parcel", "WorldError"]

Process = Generator[simpy.Event, Any, Any]


class WorldError(Exception):
    """The world cannot do what it is asked (the reason is said)."""


@dataclass(frozen=True)
class Parcel:
    name: str
    room: str       # where it lies
    to: str         # the room it is addressed to


@dataclass(frozen=True)
class Courier:
    """A courier who rings with a parcel: at time ``at``, or ``delay`` seconds after the
    robot starts an act whose text is ``after`` (``"Go(bedroom)"``)."""

    parcel: Parcel
    at: float | None = None
    after: str | None = None
    delay: float = 0.0


@dataclass(frozen=True)
class HouseSpec:
    rooms: dict[str, float] = field(default_factory=lambda: {
        "dock": 0.0, "kitchen": 6.0, "hall": 12.0, "office": 20.0, "bedroom": 30.0})
    start: str = "dock"
    speed: float = 1.0             # metres per second
    battery: float = 100.0         # charge at the start (capacity 100)
    battery_low: float = 32.0      # at or under it the robot senses "battery low"
    drain_per_metre: float = 0.5
    charge_per_second: float = 4.0
    handling_time: float = 2.0     # picking up, handing over
    door_time: float = 3.0         # answering the door
    parcels: tuple[Parcel, ...] = ()
    couriers: tuple[Courier, ...] = ()


CAPACITY = 100.0


class House:
    """The world of a :class:`HouseSpec` on a SimPy environment."""

    def __init__(
        self,
        spec: HouseSpec,
        env: simpy.Environment,
        on_line: Callable[[str], None] | None = None,
        on_percept: Callable[[str, dict[str, Any]], None] | None = None,
    ) -> None:
        self.spec = spec
        self.env = env
        self.on_line = on_line or (lambda text: None)
        self.on_percept = on_percept or (lambda kind, data: None)
        self.at = spec.rooms[spec.start]
        self.battery = spec.battery
        self.battery_min = spec.battery
        self.holding: str | None = None
        self.parcels: dict[str, str] = {p.name: p.room for p in spec.parcels}  # or "robot"
        self.addressed: dict[str, str] = {p.name: p.to for p in spec.parcels}
        self.delivered: list[str] = []
        self.waiting: list[Courier] = []  # couriers at the door
        self._low = self.battery <= spec.battery_low
        self._due = list(spec.couriers)
        for c in spec.couriers:
            if c.at is not None:
                env.process(self._ring_at(c, c.at))

    # ------------------------------------------------------------------ what there is

    def room(self) -> str | None:
        """The room the robot is in (None between rooms)."""
        for name, x in self.spec.rooms.items():
            if abs(self.at - x) < 1e-9:
                return name
        return None

    @property
    def is_low(self) -> bool:
        return self.battery <= self.spec.battery_low

    def due(self) -> bool:
        """Is a courier still to come, or waiting at the door?"""
        return bool(self._due) or bool(self.waiting)

    def snapshot(self) -> dict[str, Any]:
        return {"delivered": sorted(self.delivered),
                "undelivered": sorted(set(self.parcels) - set(self.delivered)),
                "battery_min": round(self.battery_min, 2)}

    # ------------------------------------------------------------------ couriers

    def notify_start(self, act: str) -> None:
        """The robot starts ``act``: a courier who comes after it is on the way."""
        for c in list(self._due):
            if c.after is not None and c.after == act:
                self._due.remove(c)
                self.env.process(self._ring_at(c, self.env.now + c.delay, counted=False))

    def _ring_at(self, c: Courier, when: float, counted: bool = True) -> Process:
        yield self.env.timeout(max(when - self.env.now, 0.0))
        if counted and c in self._due:
            self._due.remove(c)
        self.waiting.append(c)
        self.on_line("DING DONG! Someone is at the front door.")
        self.on_percept("doorbell", {})

    # ------------------------------------------------------------------ acts

    def go(self, room: str) -> Process:
        """Drive along the corridor to ``room``; stopped, the robot stays where it got to."""
        if room not in self.spec.rooms:
            raise WorldError(f"there is no room {room!r}")
        target = self.spec.rooms[room]
        if self.battery <= 0:
            raise WorldError("the battery is flat")
        self.on_line(f"The robot is going to the {room}.")
        while abs(self.at - target) > 1e-9:
            left = abs(target - self.at)
            step = left
            if not self.is_low:  # go as far as the low mark first, to sense it there
                step = min(step, (self.battery - self.spec.battery_low) / self.spec.drain_per_metre)
            step = min(step, self.battery / self.spec.drain_per_metre)
            began = self.env.now
            try:
                yield self.env.timeout(step / self.spec.speed)
            finally:
                self._moved(target, (self.env.now - began) * self.spec.speed)
            if self.battery <= 1e-9 and abs(self.at - target) > 1e-9:
                self.on_line("<<<THE BATTERY IS FLAT>>>.")
                raise WorldError("the battery went flat")
        self.on_line(f"The robot reaches the {room} ({self.at:.1f} m along the corridor).")

    def _moved(self, target: float, metres: float) -> None:
        direction = 1.0 if target > self.at else -1.0
        self.at += direction * min(metres, abs(target - self.at))
        self.battery = max(0.0, self.battery - metres * self.spec.drain_per_metre)
        self.battery_min = min(self.battery_min, self.battery)
        if self.is_low and not self._low:
            self._low = True
            self.on_line("<<<THE BATTERY IS LOW>>>.")
            self.on_percept("battery-low", {"level": round(self.battery, 2)})

    def pick_up(self, parcel: str) -> Process:
        where = self.parcels.get(parcel)
        if where is None or where == "robot" or self.spec.rooms[where] != self.at:
            raise WorldError(f"the {parcel} is not here")
        if self.holding is not None:
            raise WorldError(f"the robot is holding the {self.holding}")
        self.on_line(f"The robot is picking up the {parcel}.")
        yield self.env.timeout(self.spec.handling_time)
        self.parcels[parcel] = "robot"
        self.holding = parcel

    def hand_over(self, parcel: str) -> Process:
        if self.holding != parcel:
            raise WorldError(f"the robot is not holding the {parcel}")
        to = self.addressed[parcel]
        if self.spec.rooms[to] != self.at:
            raise WorldError(f"the {parcel} is for the {to}")
        self.on_line(f"The robot is handing over the {parcel}.")
        yield self.env.timeout(self.spec.handling_time)
        self.holding = None
        self.parcels[parcel] = to
        self.delivered.append(parcel)

    def charge(self) -> Process:
        """Charge at the dock up to the capacity; stopped, the charge reached is kept."""
        if self.spec.rooms.get("dock") != self.at:
            raise WorldError("the robot is not at the dock")
        self.on_line(f"The robot is charging ({self.battery:.0f}%).")
        while self.battery < CAPACITY - 1e-9:
            step = CAPACITY - self.battery
            if self.is_low:
                step = min(step, self.spec.battery_low - self.battery + 1e-6)
            began = self.env.now
            try:
                yield self.env.timeout(step / self.spec.charge_per_second)
            finally:
                self.battery = min(CAPACITY, self.battery
                                   + (self.env.now - began) * self.spec.charge_per_second)
                if self._low and not self.is_low:
                    self._low = False
                    self.on_percept("battery-ok", {"level": round(self.battery, 2)})
        self.on_line("The robot is fully charged (100%).")

    def answer_door(self) -> Process:
        if self.spec.rooms.get("hall") != self.at:
            raise WorldError("the front door is in the hall")
        if not self.waiting:
            raise WorldError("nobody is at the door")
        self.on_line("The robot opens the front door.")
        yield self.env.timeout(self.spec.door_time)
        courier = self.waiting.pop(0)
        p = courier.parcel
        self.parcels[p.name] = p.room
        self.addressed[p.name] = p.to
        self.on_line(f"A courier leaves the {p.name} for the {p.to} in the {p.room}.")
