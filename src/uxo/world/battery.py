"""The robot's battery: its level over time, the acts drawing on it, low, flat and full.

The level is a piecewise linear function of time, worked out lazily (:meth:`Battery.catch_up`).
Each running act draws at a rate of its own (:meth:`Battery.set_rate`: per second, negative
while charging) for a segment of activity; the battery schedules its next milestone (the
low mark, empty, or full) when it comes before the current segments end, and senses it then:
``battery-low`` once per crossing of the low mark, ``battery-flat`` (the acts drawing on it
are made to fail), a waiting recharge woken at full, ``battery-used`` at the first draw on a
full battery. A milestone closer than the clock's resolution is reached at once, so the
world never waits in one instant for a level that cannot move. It also meters the charge the
acts have drawn since it was last full (:attr:`Battery.drawn`), as a robot's current meter
does: a level that falls without being drawn (the ``battery-low`` fault) is not counted.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import Any

import simpy

from uxo.world import records as rec
from uxo.world.records import Percept, PerceptKind
from uxo.world.spec import RobotSpec
from uxo.world.things import TOL


class Battery:
    """The battery of a robot of ``spec``; it speaks and senses through the world's sinks.

    ``catch_up`` brings the whole world (this level with it) up to the present, before a
    milestone is sensed; ``on_flat`` is told the ids of the acts drawing on a flat battery.
    """

    def __init__(
        self,
        spec: RobotSpec,
        env: simpy.Environment,
        line: Callable[[str], None],
        percept: Callable[[PerceptKind, Percept], None],
        catch_up: Callable[[], None],
        on_flat: Callable[[Iterable[int]], None],
    ) -> None:
        self.spec = spec
        self.env = env
        self._line = line
        self._percept = percept
        self._catch_up_world = catch_up
        self._on_flat = on_flat
        self.level = spec.initial_battery
        self.t_level = float(env.now)
        self.minimum = self.level
        self.dead = self.level <= 0
        self.rates: dict[int, float] = {}  # by act id
        self._ends: dict[int, float] = {}
        self.rate = 0.0
        self._flat_handled = False
        self._gen = 0
        self.low_sensed = self.level <= spec.battery_low
        # Full: at the capacity and sensed so, not drawn on (the first draw is sensed) nor
        # read low since.
        self.full = self.level >= spec.battery - TOL
        # The charge drawn by the acts since the battery was last full (or since the start).
        self.drawn = 0.0
        self._full_waiters: list[simpy.Event] = []

    def catch_up(self) -> None:
        """Bring the level up to the present."""
        now = self.env.now
        if now > self.t_level:
            if self.rate:
                lvl = self.level - self.rate * (now - self.t_level)
                lvl = min(max(lvl, 0.0), self.spec.battery)
                self.drawn += max(self.level - lvl, 0.0)
                self.level = lvl
                if self.level < self.minimum:
                    self.minimum = self.level
                if self.level > self.spec.battery_low:
                    self.low_sensed = False
                if self.level > 0:
                    self._flat_handled = False
            self.t_level = now

    def level_at(self, now: float) -> float:
        """The level at ``now``, worked out without changing anything."""
        level = self.level - self.rate * max(now - self.t_level, 0.0)
        return min(max(level, 0.0), self.spec.battery)

    def set_rate(self, act_id: int, rate: float, until: float = math.inf) -> None:
        """Set what act ``act_id`` draws, per second, till ``until``.

        Negative when charging; the segment of activity ends at ``until``. The level must be
        caught up.
        """
        self._check()
        if rate:
            self.rates[act_id] = rate
            self._ends[act_id] = until
        else:
            self.rates.pop(act_id, None)
            self._ends.pop(act_id, None)
        self.rate = sum(self.rates.values())
        if self.rate > 0:
            self.sense_used()
        self.reschedule()

    def reschedule(self) -> None:
        """Schedule the next milestone (the low mark, empty, or full).

        Only if it comes before the current segments of activity end; at their end,
        :meth:`set_rate` checks.
        """
        self._gen += 1
        milestone = self._next_milestone()
        if milestone is None:
            return
        target, dt = milestone
        now = self.env.now
        end = min(self._ends.values(), default=math.inf)
        if not now + dt < end - 1e-9:
            return
        if now + dt <= now:
            # Under the clock's resolution: waiting for it would wake at this same instant,
            # and the level would not have moved, for ever. The milestone is reached now.
            self.drawn += max(self.level - target, 0.0)
            self.level = target
            self.minimum = min(self.minimum, target)
            self._check()
            self.reschedule()
            return
        gen = self._gen
        ev = self.env.timeout(max(dt, 0.0))
        ev.callbacks.append(lambda _e: self._milestone(gen))

    def _next_milestone(self) -> tuple[float, float] | None:
        """The level of the next milestone at the current rate and the time to it, if any."""
        r = self.rate
        lvl = self.level
        if r > 0:
            low = self.spec.battery_low
            if lvl > low + TOL and not self.low_sensed:
                return low, (lvl - low) / r
            if lvl > 0:
                return 0.0, lvl / r
        elif r < 0 and lvl < self.spec.battery - TOL:
            return self.spec.battery, (self.spec.battery - lvl) / -r
        return None

    def _milestone(self, gen: int) -> None:
        if gen != self._gen:
            return
        self._catch_up_world()
        self._check()
        self.reschedule()

    def _check(self) -> None:
        """Handle the low mark, empty and full if the (caught up) level has reached them."""
        r = self.rate
        spec = self.spec
        if r > 0:
            if not self.low_sensed and self.level <= spec.battery_low + TOL:
                self.level = min(self.level, spec.battery_low)
                self.sense_low()
            if self.level <= TOL and not self._flat_handled:
                self.level = 0.0
                self.minimum = 0.0
                self._flat()
        elif r < 0 and self.level >= spec.battery - TOL and self._full_waiters:
            self.level = spec.battery
            self.drawn = 0.0
            waiters, self._full_waiters = self._full_waiters, []
            for ev in waiters:
                ev.succeed()

    def sense_used(self) -> None:
        """The first draw on a full battery: it is full no more."""
        if self.full:
            self.full = False
            self._percept(PerceptKind.BATTERY_USED, rec.level(self.level))

    def sense_low(self) -> None:
        """The level has come down to the low mark: say so."""
        self.low_sensed = True
        self._line("<<<THE BATTERY IS LOW>>>.")
        self._percept(PerceptKind.BATTERY_LOW, rec.level(self.level))

    def sense_low_at_start(self) -> None:
        """A battery low from the start is sensed so (in the first instant)."""
        if self.low_sensed and self.level <= self.spec.battery_low:
            self._line("<<<THE BATTERY IS LOW>>>.")
            self._percept(PerceptKind.BATTERY_LOW, rec.level(self.level))

    def drain_to_low(self) -> None:
        """The ``battery-low`` fault: a level above the low mark drops to it (caught up)."""
        if self.level > self.spec.battery_low:
            self.sense_used()
            self.level = self.spec.battery_low
            self.minimum = min(self.minimum, self.level)
            self.sense_low()
            self.reschedule()

    def when_full(self) -> simpy.Event:
        """An event that succeeds when a charging rate brings the level to the capacity."""
        ev = self.env.event()
        self._full_waiters.append(ev)
        return ev

    def forget_waiter(self, ev: Any) -> None:
        """A recharge stopped before full no longer waits for it."""
        if ev in self._full_waiters:
            self._full_waiters.remove(ev)

    def _flat(self) -> None:
        self._flat_handled = True
        first = not self.dead
        self.dead = True
        if first:
            self._line("<<<THE BATTERY IS FLAT>>>.")
            self._percept(PerceptKind.BATTERY_FLAT, rec.level(0.0))
        self._on_flat([aid for aid, rate in list(self.rates.items()) if rate > 0])
