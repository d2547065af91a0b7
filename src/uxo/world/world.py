"""The ASCII world of Appendix A on SimPy: the sensori-actuator level, with no knowledge.

A :class:`World` holds the zones, the objects, the robot (position, heading, battery,
charges, gripper, motors) and the armed charges. Each primitive act is a SimPy process
generator that takes simulated time::

    env = simpy.Environment()
    world = World(scenario, env, on_line, on_percept)
    proc = env.process(world.goto("Z1"))
    ...
    proc.interrupt()          # stop it: the robot stays where it got to

Acts and what they return (the value of the process):

==========================  ============================================================
act (the paper's name)      what it does
==========================  ============================================================
``goto(zone)``              ``Goto``: turn, then drive to the zone's point nearest the robot
``turn_to(zone)``           ``Turn-to``: face the zone's nearest point (time by turn rate)
``search(zone=None)``       ``Search``: repeatedly go near the next unexamined object in the
                            zone (``search_order``) and examine it; returns
                            ``Outcome.FOUND_UXO`` (robot near it) or ``Outcome.ZONE_CLEAR``
``pick_up()``               ``Pick-up``: the object near the robot goes into the gripper
``drop()``                  ``Drop``: in a drop-off zone the object is disposed of there;
                            elsewhere it lies on the ground, in the field, unexamined again
``place_charge()``          ``Place-charge``: on the UXO near the robot; it explodes after
                            ``charge_delay`` in a process of its own
``hide()``                  ``Hide``: go to the nearest point out of every armed charge's
                            blast radius (and inside the world)
``recharge()``              ``Recharge-battery``: in a recharge zone, charge to full
``talk(to)``                ``Talk-to``: speak for ``talk_time`` seconds (no world line)
``wait(seconds)``           ``Wait``: do nothing for that long (no drain)
==========================  ============================================================

Every act returns ``Outcome.DONE`` (or a search outcome) when it completes, and
``Outcome.STOPPED`` when its process is interrupted by ``process.interrupt()``: the world is
then left consistent (a stopped goto leaves the robot where it got to, with the battery
drained for the distance done; a stopped pick-up or drop leaves the object where it was; a
stopped recharge keeps the charge reached so far). An act that cannot be done raises
:class:`ActFailed` out of its process: whoever waits on the process gets the exception (a
callback on the process must set ``event.defused = True`` to keep SimPy from re-raising it).
Interrupt a process only once it has started (not in the same instant as ``env.process``).

World lines (``on_line(t, text)``), exactly as in Appendix A without the asterisks:

- ``The robot is going to WORLD:Z1.`` / ``The robot is in WORLD:Z1 at the point: (150.00, 5.00).``
- ``The robot is looking towards WORLD:Z4.`` (at the end of a turn)
- ``The robot is searching for a UXO . . .`` / ``Object found at: (204.06, 22.04).`` /
  ``The robot is going near the object (WORLD::ORANGE 204.0638 22.035358) . . .`` /
  ``The robot is looking at the object (...).`` / ``The robot is near the object (...).`` /
  ``The robot is going to examine object.`` / ``OBJECT FOUND IS A UXO.`` or
  ``OBJECT FOUND IS NOT A UXO.`` (ORANGE for a UXO, WHITE for clutter; coordinates as stored)
- ``The robot is picking up the UXO.`` / ``The robot is dropping the UXO.`` ("the object" for
  clutter)
- ``The robot has a charge.`` / ``The robot is placing a charge on the UXO (...).``
- ``The robot is looking for a safe place. . .`` / ``The robot is going to the point: (x, y). . .``
  / ``The robot is at a safe place.``
- ``The robot is recharging the battery.``
- ``!!BANG!!`` then ``bang_count`` lines ``BANG!``, ``bang_interval`` apart
- alarms: ``<<<THE BATTERY IS LOW>>>.``, ``<<<THE BATTERY IS FLAT>>>.``,
  ``<<<A MOTOR NEEDS SERVICE>>>.``, ``<<<THE MOTORS ARE SERVICED>>>.``,
  ``The robot is blocked by an obstacle at: (x, y).``, ``The charge did not go off.``

Percepts (``on_percept(t, kind, data)``; ``data`` is a plain JSON-able dict):

=================  ==================================================================
kind               when, and its data
=================  ==================================================================
``in-zone``        arriving at a goto's zone, or entering any zone: zone, role, at
``left-zone``      a locomotion act took the robot out of a zone: zone, role, at
``facing``         a turn towards a zone ended: zone, role
``near-object``    an object was examined by a search: kind (uxo|clutter), id, at
``zone-clear``     a search found no unexamined object left: zone, role
``holding``        an object is in the gripper: kind, id
``empty-handed``   the gripper emptied (a drop, a placed charge, a held UXO blown up):
                   where (drop-off|ground|charge|destroyed), zone
``charge-placed``  a charge is armed on a UXO: at, charges (left), explodes (time)
``explosion``      after the last BANG!: at, destroyed (UXOs destroyed)
``dud-charge``     a charge did not go off: at
``caught-in-blast`` the robot was inside the blast radius (its motor is damaged): at
``safe``           a hide ended out of every blast radius: at
``battery-low``    the level came down to ``battery_low`` (once per crossing), or a
                   fault said so: level (and sensor_glitch for a false-battery-low)
``battery-flat``   the level reached 0: every act using power fails
``battery-full``   a recharge reached the capacity: level
``battery-used``   the first draw on a full battery (it is full no more): level
``motor-fault``    the motors need service: reason
``motor-ok``       the motors were serviced
``obstacle``       an obstacle stopped (or refused) a locomotion act: at
=================  ==================================================================

The battery drains ``drain_per_metre`` for each metre driven and ``drain_per_second`` for
each second of work in place (turning, examining, picking up, dropping, placing, talking;
not waiting, not recharging); it never goes below zero, and when it reaches zero every act
that uses power fails. Faults from the scenario fire at their time, or through
:meth:`World.notify_act`, which the body calls at every start and end of an act.

The world knows nothing of SNePS: zone roles are data. It is deterministic: the same
scenario gives the same lines and percepts at the same times (``rng``, seeded with the
scenario's seed, is the only source of chance any extension may use).
"""

from __future__ import annotations

import enum
import math
import random
from collections.abc import Callable, Generator
from dataclasses import dataclass
from typing import Any

import simpy
from simpy import Interrupt

from uxo.world.act_match import act_matches
from uxo.world.errors import ActFailed
from uxo.world.geometry import (
    EPS,
    Point,
    Rect,
    along,
    distance,
    fmt_point,
    heading_to,
    segment_distance,
    short_of,
    turn_between,
)
from uxo.world.scenario import Fault, Scenario, Zone
from uxo.world.spatial import PointIndex

FIELD = "field"
GRIPPER = "gripper"
DROP_OFF = "drop-off"
DESTROYED = "destroyed"
PLACES = (FIELD, GRIPPER, DROP_OFF, DESTROYED)
"""Where an object can be: on the ground and not disposed of (``field``, whatever zone it
lies in: a UXO left in the parking zone is still to be dealt with), in the gripper, disposed
of in a drop-off zone (dropped there, or lying there from the start outside every field),
or destroyed by a charge."""

SAFE_MARGIN = 0.5
"""Metres beyond the blast radius where hiding ends."""

_TOL = 1e-6

LineSink = Callable[[float, str], None]
PerceptSink = Callable[[float, str, dict[str, Any]], None]
ActProcess = Generator[Any, Any, "Outcome"]


class Outcome(enum.Enum):
    """What an act's process returns."""

    DONE = "done"
    """The act completed."""
    STOPPED = "stopped"
    """The process was interrupted; the world is consistent, the act may be done again."""
    FOUND_UXO = "found-uxo"
    """A search found a UXO; the robot is near it."""
    ZONE_CLEAR = "zone-clear"
    """A search found no unexamined object left in the zone."""


@dataclass(slots=True, eq=False)
class WorldObject:
    """A UXO or a piece of clutter, wherever it is."""

    id: int
    kind: str
    at: Point
    where: str = FIELD
    examined: bool = False

    @property
    def colour(self) -> str:
        """ORANGE for a UXO, WHITE for clutter, as the ASCII world of Appendix A paints them."""
        return "ORANGE" if self.kind == "uxo" else "WHITE"

    @property
    def term(self) -> str:
        """``(WORLD::ORANGE 204.0638 22.035358)``: the object as the world names it."""
        return f"(WORLD::{self.colour} {self.at[0]!r} {self.at[1]!r})"

    @property
    def noun(self) -> str:
        """"UXO" or "object"."""
        return "UXO" if self.kind == "uxo" else "object"


@dataclass(slots=True)
class Robot:
    """The robot's body: read it through :attr:`World.robot`, which brings it up to date."""

    at: Point
    heading: float
    charges: int
    holding: WorldObject | None = None
    motor_ok: bool = True


@dataclass(frozen=True, slots=True)
class RobotView:
    """A read-only picture of the robot at one moment (see :meth:`World.peek`)."""

    at: Point
    heading: float
    battery: float
    charges: int
    holding: str | None
    motor_ok: bool


@dataclass(slots=True, eq=False)
class Charge:
    """An armed charge: placed on a UXO at ``at``, exploding at ``explodes``."""

    at: Point
    uxo: WorldObject
    placed: float
    explodes: float
    dud: bool = False


@dataclass(slots=True)
class _Motion:
    t0: float
    p0: Point
    p1: Point
    t1: float

    def at(self, t: float) -> Point:
        if t >= self.t1:
            return self.p1
        return along(self.p0, self.p1, (t - self.t0) / (self.t1 - self.t0))


@dataclass(slots=True)
class _Turn:
    t0: float
    h0: float
    dh: float
    t1: float

    def at(self, t: float) -> float:
        frac = 1.0 if t >= self.t1 else (t - self.t0) / (self.t1 - self.t0)
        return (self.h0 + self.dh * frac) % 360.0


@dataclass(slots=True, eq=False)
class _Ctx:
    """A running act: its name, process, and what it changed."""

    id: int
    name: str
    proc: Any
    locomotion: bool
    zones_before: frozenset[str]
    arrival: Zone | None = None


class _Failure:
    """The cause of an interrupt the world itself sends to make an act fail."""

    __slots__ = ("reason", "act_id")

    def __init__(self, reason: str, act_id: int) -> None:
        self.reason = reason
        self.act_id = act_id


class World:
    """The simulated world; see the module's documentation for acts, lines and percepts."""

    def __init__(
        self,
        scenario: Scenario,
        env: simpy.Environment,
        on_line: LineSink | None = None,
        on_percept: PerceptSink | None = None,
    ) -> None:
        self.scenario = scenario
        self.spec = scenario.robot
        self.env = env
        self.rng = random.Random(scenario.seed)
        self.bounds: Rect = scenario.bounds
        self.zones: tuple[Zone, ...] = scenario.zones
        self._on_line = on_line or (lambda t, s: None)
        self._on_percept = on_percept or (lambda t, k, d: None)
        # An object lying in a drop-off zone, and in no field, is where a drop there would
        # have put it: disposed of from the start (no search finds it, no blast destroys it,
        # and the end record counts a UXO there as in_dropoff, not in_field).
        self.objects: list[WorldObject] = [
            WorldObject(i, o.kind, o.at, DROP_OFF if self._disposed_at(o.at) else FIELD)
            for i, o in enumerate(scenario.objects)
        ]
        # The objects on the ground not yet examined (what a search looks for), and all the
        # objects on the ground (what is near the robot, what a blast destroys), by id and
        # by where they lie: a search, a pick-up or a blast looks only at the cells around.
        ground = [o for o in self.objects if o.where == FIELD]
        self._pending: PointIndex[WorldObject] = PointIndex.over(self.bounds, ground)
        self._on_ground: PointIndex[WorldObject] = PointIndex.over(self.bounds, ground)
        self._robot = Robot(scenario.robot.start, scenario.robot.heading % 360.0,
                            scenario.robot.charges)
        self._target: WorldObject | None = None
        self.armed: list[Charge] = []
        self._clear_waiters: list[simpy.Event] = []  # Stay-clear acts waiting for the blast
        self.exploding = 0  # explosions going off (BANG!s) and not yet sensed
        self._duds_owed = 0
        self._obstacle_owed = False
        # battery: a piecewise linear function of time, settled lazily
        self._level = scenario.robot.initial_battery
        self._t_level = env.now
        self.battery_min = self._level
        self.battery_dead = self._level <= 0
        self._rates: dict[int, float] = {}
        self._ends: dict[int, float] = {}
        self._flat_handled = False
        self._rate = 0.0
        self._ctxs: dict[int, _Ctx] = {}
        self._gen = 0
        self._low_sensed = self._level <= self.spec.battery_low
        # Full: at the capacity and sensed so, not drawn on (the first draw is sensed) nor
        # read low since.
        self._full = self._level >= self.spec.battery - _TOL
        self._full_waiters: list[Any] = []
        self._low_waiters: list[Any] = []
        # motion
        self._motion: _Motion | None = None
        self._turn: _Turn | None = None
        self._loco: _Ctx | None = None
        self._next_id = 0
        # faults
        self._on_faults: list[Fault] = [f for f in scenario.faults if f.on is not None]
        self._counts = [0] * len(self._on_faults)
        self.faults_due = 0  # faults of the scenario set to fire at a later time
        for f in scenario.faults:
            if f.at is not None:
                self._fire_later(f.at - env.now, f)
        if self._low_sensed:
            self._later(0.0, self._start_low)

    # ----------------------------------------------------------------------------------
    # Reading the world

    @property
    def now(self) -> float:
        """The simulated time."""
        return float(self.env.now)

    @property
    def robot(self) -> Robot:
        """The robot, its position and heading brought up to the present."""
        self._settle()
        return self._robot

    @property
    def battery(self) -> float:
        """The battery's level now."""
        self._settle()
        return self._level

    def peek(self) -> RobotView:
        """The robot and its battery now, worked out without changing anything: safe to call
        from another thread (a live map's refresh)."""
        now = self.env.now
        r = self._robot
        motion, turn = self._motion, self._turn
        at = motion.at(now) if motion is not None else r.at
        heading = turn.at(now) if turn is not None else r.heading
        level = self._level - self._rate * max(now - self._t_level, 0.0)
        return RobotView(at, heading, min(max(level, 0.0), self.spec.battery), r.charges,
                         None if r.holding is None else r.holding.kind, r.motor_ok)

    @property
    def is_battery_full(self) -> bool:
        """Whether the battery is at its capacity, sensed so and not drawn on (nor read low)
        since."""
        self._settle()
        return self._full

    @property
    def is_battery_low(self) -> bool:
        """Whether the level is at or under the ``battery_low`` mark."""
        return self.battery <= self.spec.battery_low

    def zone(self, name: str) -> Zone:
        """The zone called ``name``; ``KeyError`` if none."""
        return self.scenario.zone(name)

    def zones_at(self, p: Point | None = None) -> list[Zone]:
        """The zones containing ``p`` (by default the robot's position)."""
        q = self.robot.at if p is None else p
        return [z for z in self.zones if z.contains(q)]

    def near_object(self, kind: str | None = None) -> WorldObject | None:
        """The object on the ground near the robot (the last one examined first), if any."""
        self._settle()
        return self._near(kind)

    def when_battery_low(self) -> Any:
        """A SimPy event that succeeds at the next ``battery-low`` percept."""
        ev = self.env.event()
        self._low_waiters.append(ev)
        return ev

    def snapshot(self) -> dict[str, Any]:
        """A plain dict of the world now (for the event log's ``end`` record, and tests)."""
        r = self.robot
        count = dict.fromkeys(PLACES, 0)
        for o in self.objects:
            if o.kind == "uxo":
                count[o.where] += 1
        return {
            "t": self.now,
            "uxo": {
                "total": sum(count.values()),
                "in_dropoff": count[DROP_OFF],
                "destroyed": count[DESTROYED],
                "in_field": count[FIELD],
                "held": count[GRIPPER],
            },
            "battery": self._level,
            "battery_min": self.battery_min,
            "battery_dead": self.battery_dead,
            "robot": {
                "at": [r.at[0], r.at[1]],
                "heading": r.heading,
                "holding": None if r.holding is None else r.holding.kind,
                "charges": r.charges,
                "motor_ok": r.motor_ok,
                "zones": [z.name for z in self.zones if z.contains(r.at)],
            },
            "objects": [
                {"id": o.id, "kind": o.kind, "at": [o.at[0], o.at[1]], "where": o.where,
                 "examined": o.examined}
                for o in self.objects
            ],
            "armed": [{"at": [c.at[0], c.at[1]], "explodes": c.explodes} for c in self.armed],
        }

    def check_invariants(self) -> list[str]:
        """What is wrong with the world's state, if anything (an empty list when all is well)."""
        problems: list[str] = []
        r = self.robot
        held = [o for o in self.objects if o.where == GRIPPER]
        if len(held) > 1:
            problems.append(f"{len(held)} objects in the gripper")
        if (r.holding is None) != (not held) or (held and held[0] is not r.holding):
            problems.append("the gripper and the objects disagree")
        for o in self.objects:
            if o.where not in PLACES:
                problems.append(f"object {o.id} is nowhere ({o.where!r})")
            if o.where == DROP_OFF and not any(
                z.role == "drop-off" and z.contains(o.at) for z in self.zones
            ):
                problems.append(f"object {o.id} counted as dropped off outside a drop-off zone")
            pending = o.where == FIELD and not o.examined
            if pending != (o.id in self._pending):
                problems.append(f"object {o.id}'s search state is inconsistent")
            if (o.where == FIELD) != (o.id in self._on_ground):
                problems.append(f"object {o.id}'s place on the ground is inconsistent")
        for oid in self._pending.misplaced() + self._on_ground.misplaced():
            problems.append(f"object {oid} moved but the index has it where it was")
        if not (-_TOL <= self._level <= self.spec.battery + _TOL):
            problems.append(f"battery level {self._level} out of [0, {self.spec.battery}]")
        if not self.bounds.contains(r.at, 1e-6):
            problems.append(f"robot at {r.at} outside the world {self.bounds}")
        if r.charges < 0:
            problems.append("negative charges")
        return problems

    # ----------------------------------------------------------------------------------
    # Faults and the body's notices

    def notify_act(self, phase: str, act_term: str) -> None:
        """The body tells the world an act started or ended (``phase`` "start" or "end"; other
        phases are ignored); faults ``on`` the nth such start or end fire now (or ``after``)."""
        p = phase.strip().lower()
        for i, f in enumerate(self._on_faults):
            if f.phase == p and f.pattern is not None and act_matches(f.pattern, act_term):
                self._counts[i] += 1
                if self._counts[i] == f.nth:
                    if f.after > 0:
                        self._fire_later(f.after, f)
                    else:
                        self._fire(f)

    def inject(self, kind: str) -> None:
        """Make a fault of this kind happen now (as a scenario's ``[[faults]]`` would)."""
        self._fire(Fault(kind, at=self.now))

    def service_motor(self) -> None:
        """The motors are serviced: locomotion works again (the ``motor-repair`` fault)."""
        self._fire(Fault("motor-repair", at=self.now))

    def _fire_later(self, delay: float, f: Fault) -> None:
        """Make the fault ``f`` happen ``delay`` seconds from now; till then it is due."""
        self.faults_due += 1

        def fire(fault: Fault) -> None:
            self.faults_due -= 1
            self._fire(fault)

        self._later(delay, fire, f)

    def _fire(self, f: Fault) -> None:
        self._settle()
        kind = f.kind
        if kind == "battery-low":
            if self._level > self.spec.battery_low:
                self._sense_used()
                self._level = self.spec.battery_low
                self.battery_min = min(self.battery_min, self._level)
                self._sense_low()
                self._reschedule()
        elif kind == "false-battery-low":
            self._full = False  # read low: full no more, until a recharge senses it full
            self._line("<<<THE BATTERY IS LOW>>>.")
            self._percept("battery-low", {"level": self.spec.battery_low, "sensor_glitch": True})
        elif kind == "motor-fault":
            self._motor_fault("a motor needs service")
        elif kind == "motor-repair":
            if not self._robot.motor_ok:
                self._robot.motor_ok = True
                self._line("<<<THE MOTORS ARE SERVICED>>>.")
                self._percept("motor-ok", {})
        elif kind == "obstacle":
            if self._loco is not None:
                self._line(f"The robot is blocked by an obstacle at: {fmt_point(self._robot.at)}.")
                self._percept("obstacle", {"at": list(self._robot.at)})
                self._interrupt(self._loco, "an obstacle blocks the way")
            else:
                self._obstacle_owed = True
        elif kind == "dud-charge":
            live = [c for c in self.armed if not c.dud]
            if live:
                min(live, key=lambda c: c.explodes).dud = True
            else:
                self._duds_owed += 1
        else:  # pragma: no cover - the scenario loader refuses other kinds
            raise ValueError(f"unknown fault kind {kind!r}")

    def _motor_fault(self, reason: str) -> None:
        if self._robot.motor_ok:
            self._robot.motor_ok = False
            self._line("<<<A MOTOR NEEDS SERVICE>>>.")
            self._percept("motor-fault", {"reason": reason})
        if self._loco is not None:
            self._interrupt(self._loco, "the motors need service")

    # ----------------------------------------------------------------------------------
    # The acts

    def act(self, name: str, *args: str) -> ActProcess:
        """The process generator of an act named as in the paper (``"Goto", "Z4"``...)."""
        key = name.strip().lower()
        if key == "goto":
            return self.goto(*args)
        if key == "turn-to":
            return self.turn_to(*args)
        if key == "search":
            return self.search(*args)
        if key == "pick-up":
            return self.pick_up()
        if key == "drop":
            return self.drop()
        if key == "place-charge":
            return self.place_charge()
        if key == "hide":
            return self.hide()
        if key == "recharge-battery":
            return self.recharge()
        if key == "talk-to":
            return self.talk(args[0] if args else "you")
        if key == "wait":
            return self.wait(float(args[0]) if args else 0.0)
        if key == "stay-clear":
            return self.stay_clear()
        raise ValueError(f"the world has no act named {name!r}")

    def goto(self, zone: str) -> ActProcess:
        """``Goto(zone)``: turn and drive to the zone's nearest point."""
        return self._run(f"Goto({zone})", lambda ctx: self._goto(ctx, zone), locomotion=True)

    def turn_to(self, zone: str) -> ActProcess:
        """``Turn-to(zone)``: face the zone's nearest point."""
        return self._run(f"Turn-to({zone})", lambda ctx: self._turn_to(ctx, zone),
                         locomotion=True)

    def search(self, zone: str | None = None) -> ActProcess:
        """``Search``: find the next UXO in the zone (by default the field the robot is in,
        or else the first field)."""
        name = "Search" if zone is None else f"Search({zone})"
        return self._run(name, lambda ctx: self._search(ctx, zone), locomotion=True)

    def pick_up(self) -> ActProcess:
        """``Pick-up``: put the object near the robot in the gripper."""
        return self._run("Pick-up", self._pick_up)

    def drop(self) -> ActProcess:
        """``Drop``: let go of what the gripper holds."""
        return self._run("Drop", self._drop)

    def place_charge(self) -> ActProcess:
        """``Place-charge``: arm a charge on the UXO near the robot."""
        return self._run("Place-charge", self._place_charge)

    def hide(self) -> ActProcess:
        """``Hide``: go out of the blast radius of every armed charge."""
        return self._run("Hide", self._hide, locomotion=True)

    def recharge(self) -> ActProcess:
        """``Recharge-battery``: in a recharge zone, charge to full."""
        return self._run("Recharge-battery", self._recharge, power=False)

    def talk(self, to: str = "you", seconds: float | None = None) -> ActProcess:
        """``Talk-to(to)``: speak for ``seconds`` (by default the robot's ``talk_time``)."""
        t = self.spec.talk_time if seconds is None else seconds
        return self._run(f"Talk-to({to})", lambda ctx: self._work(ctx, t))

    def wait(self, seconds: float) -> ActProcess:
        """``Wait``: let ``seconds`` of simulated time pass."""
        return self._run(f"Wait({seconds:g})", lambda ctx: self._idle(ctx, seconds), power=False)

    def stay_clear(self) -> ActProcess:
        """``Stay-clear``: keep still until no charge is armed any more (the last has gone
        off, or turned out a dud); at once when none is."""
        return self._run("Stay-clear", self._stay_clear, power=False)

    def endangered(self, target: Point) -> bool:
        """Would setting off now, straight from where the robot is to ``target``, put it
        within the blast radius of an armed charge when that charge goes off? The robot
        knows when its charges go off (not whether one is a dud); where it will be then lies
        between where it would be with a half turn first and with none. False when it is
        within a blast radius already: moving cannot make that worse."""
        here = self._robot.at
        radius = self.spec.blast_radius
        if any(distance(here, c.at) <= radius for c in self.armed):
            return False
        length = distance(here, target)
        speed = self.spec.speed
        lag = 180.0 / self.spec.turn_rate if self.spec.turn_rate > 0 else 0.0
        now = self.env.now
        for c in self.armed:
            left = c.explodes - now
            if left < 0:
                continue
            if length <= EPS:
                near = far = here
            else:
                far = along(here, target, min(1.0, speed * left / length))
                near = along(here, target, min(1.0, max(0.0, speed * (left - lag)) / length))
            if segment_distance(c.at, near, far) <= radius:
                return True
        return False

    def search_target(self, zone: str | None = None) -> Point | None:
        """Where a ``Search`` (of ``zone``, by default the field the robot is in) would go
        now: the object it would find first, or None when it would find none."""
        for z in self.zones:
            if z.name == zone or (zone is None and z.role == "field" and z.contains(self._robot.at)):
                obj = self._next_candidate(z)
                return None if obj is None else obj.at
        return None

    # -- the act bodies -------------------------------------------------------------

    def _goto(self, ctx: _Ctx, name: str) -> ActProcess:
        z = self._zone(name, ctx)
        self._line(f"The robot is going to WORLD:{z.name}.")
        yield from self._travel(ctx, z.nearest(self._robot.at))
        self._line(f"The robot is in WORLD:{z.name} at the point: {fmt_point(self._robot.at)}.")
        ctx.arrival = z
        return Outcome.DONE

    def _turn_to(self, ctx: _Ctx, name: str) -> ActProcess:
        z = self._zone(name, ctx)
        here = self._robot.at
        target = z.nearest(here)
        if distance(here, target) > EPS:
            yield from self._rotate(ctx, heading_to(here, target))
        self._line(f"The robot is looking towards WORLD:{z.name}.")
        self._percept("facing", {"zone": z.name, "role": z.role})
        return Outcome.DONE

    def _search(self, ctx: _Ctx, name: str | None) -> ActProcess:
        z = self._search_zone(ctx, name)
        near = self.spec.near
        # A UXO found earlier but left where it lies (the robot was called away before it
        # could take it) is to be found again: the robot does not remember where it was.
        t = self._target
        if (t is not None and t.kind == "uxo" and t.where == FIELD and t.examined
                and not any(c.uxo is t for c in self.armed)):
            t.examined = False
            self._pending[t.id] = t
        while True:
            self._line("The robot is searching for a UXO . . .")
            obj = self._next_candidate(z)
            if obj is None:
                self._percept("zone-clear", {"zone": z.name, "role": z.role})
                return Outcome.ZONE_CLEAR
            term = obj.term
            self._line(f"Object found at: {fmt_point(obj.at)}.")
            self._line(f"The robot is going near the object {term} . . .")
            yield from self._travel(ctx, short_of(self._robot.at, obj.at, near))
            if distance(self._robot.at, obj.at) > EPS:
                yield from self._rotate(ctx, heading_to(self._robot.at, obj.at))
            self._line(f"The robot is looking at the object {term}.")
            self._line(f"The robot is near the object {term}.")
            self._line("The robot is going to examine object.")
            yield from self._work(ctx, self.spec.examine_time)
            if obj.where != FIELD or obj.examined:
                continue  # blown up or taken meanwhile
            obj.examined = True
            self._pending.pop(obj.id, None)
            self._target = obj
            if obj.kind == "uxo":
                self._line("OBJECT FOUND IS A UXO.")
            else:
                self._line("OBJECT FOUND IS NOT A UXO.")
            self._percept("near-object", {"kind": obj.kind, "id": obj.id, "at": list(obj.at)})
            if obj.kind == "uxo":
                return Outcome.FOUND_UXO

    def _pick_up(self, ctx: _Ctx) -> ActProcess:
        r = self._robot
        if r.holding is not None:
            raise ActFailed("the gripper already holds an object", ctx.name)
        obj = self._near(None)
        if obj is None:
            raise ActFailed("there is nothing near to pick up", ctx.name)
        self._line(f"The robot is picking up the {obj.noun}.")
        yield from self._work(ctx, self.spec.pick_time)
        if obj.where != FIELD or distance(r.at, obj.at) > self.spec.near + _TOL:
            raise ActFailed("the object is no longer there", ctx.name)
        if r.holding is not None:
            raise ActFailed("the gripper already holds an object", ctx.name)
        obj.where = GRIPPER
        r.holding = obj
        self._pending.pop(obj.id, None)
        self._on_ground.pop(obj.id, None)
        self._percept("holding", {"kind": obj.kind, "id": obj.id})
        return Outcome.DONE

    def _drop(self, ctx: _Ctx) -> ActProcess:
        r = self._robot
        obj = r.holding
        if obj is None:
            raise ActFailed("the gripper holds nothing", ctx.name)
        self._line(f"The robot is dropping the {obj.noun}.")
        yield from self._work(ctx, self.spec.drop_time)
        if r.holding is not obj:
            raise ActFailed("the gripper holds nothing", ctx.name)
        r.holding = None
        # Where the robot is, unrounded: a robot on a zone's edge drops inside it.
        obj.at = r.at
        dropoff = next((z for z in self.zones if z.role == "drop-off" and z.contains(obj.at)),
                       None)
        if dropoff is not None:
            obj.where = DROP_OFF
        else:
            obj.where = FIELD
            obj.examined = False
            self._pending[obj.id] = obj
            self._on_ground[obj.id] = obj
        self._percept("empty-handed", {
            "where": "drop-off" if dropoff else "ground",
            "zone": None if dropoff is None else dropoff.name,
        })
        return Outcome.DONE

    def _place_charge(self, ctx: _Ctx) -> ActProcess:
        r = self._robot
        if r.charges <= 0:
            raise ActFailed("the robot has no charge left", ctx.name)
        uxo = self._near("uxo")
        if uxo is None:
            raise ActFailed("there is no UXO near the robot", ctx.name)
        self._line("The robot has a charge.")
        self._line(f"The robot is placing a charge on the UXO {uxo.term}.")
        yield from self._work(ctx, self.spec.place_time)
        if uxo.where != FIELD or distance(r.at, uxo.at) > self.spec.near + _TOL:
            raise ActFailed("the UXO is no longer there", ctx.name)
        if r.charges <= 0:
            raise ActFailed("the robot has no charge left", ctx.name)
        r.charges -= 1
        now = self.now
        charge = Charge(uxo.at, uxo, now, now + self.spec.charge_delay)
        if self._duds_owed:
            self._duds_owed -= 1
            charge.dud = True
        self.armed.append(charge)
        self.env.process(self._explode(charge))
        self._percept("charge-placed", {"at": list(charge.at), "charges": r.charges,
                                        "explodes": charge.explodes})
        if r.holding is None:
            self._percept("empty-handed", {"where": "charge", "zone": None})
        return Outcome.DONE

    def _hide(self, ctx: _Ctx) -> ActProcess:
        self._line("The robot is looking for a safe place. . .")
        target = self._safe_point()
        if target is None:
            raise ActFailed("there is no safe place in the world", ctx.name)
        if distance(target, self._robot.at) > EPS:
            self._line(f"The robot is going to the point: {fmt_point(target)}. . .")
            yield from self._travel(ctx, target)
        self._line("The robot is at a safe place.")
        self._percept("safe", {"at": list(self._robot.at)})
        return Outcome.DONE

    def _recharge(self, ctx: _Ctx) -> ActProcess:
        if not any(z.role == "recharge" and z.contains(self._robot.at) for z in self.zones):
            raise ActFailed("the robot is not at a recharging station", ctx.name)
        self._line("The robot is recharging the battery.")
        if self._level < self.spec.battery - _TOL:
            ev = self.env.event()
            self._full_waiters.append(ev)
            self._set_rate(ctx, -self.spec.recharge_rate)
            try:
                yield from self._wait(ctx, ev)
            finally:
                if ev in self._full_waiters:
                    self._full_waiters.remove(ev)
            self._set_rate(ctx, 0.0)
        self._full = True
        self._percept("battery-full", {"level": self._level})
        return Outcome.DONE

    def _explode(self, c: Charge) -> Generator[Any, Any, None]:
        yield self.env.timeout(self.spec.charge_delay)
        self.armed.remove(c)
        self._settle()
        if c.dud:
            self._line("The charge did not go off.")
            if c.uxo.where == FIELD and c.uxo.examined:
                c.uxo.examined = False
                self._pending[c.uxo.id] = c.uxo
            self._percept("dud-charge", {"at": list(c.at)})
            self._blast_over()
            return
        self.exploding += 1
        self._line("!!BANG!!")
        radius = self.spec.blast_radius
        destroyed = 0
        # by increasing id, as the scan of self.objects did (though no line or percept
        # comes out of this loop: its order is not seen)
        for o in self._on_ground.around(c.at, radius):
            if o.kind == "uxo" and o.where == FIELD and distance(o.at, c.at) <= radius:
                o.where = DESTROYED
                self._pending.pop(o.id, None)
                self._on_ground.pop(o.id, None)
                destroyed += 1
        r = self._robot
        if distance(r.at, c.at) <= radius:
            held = r.holding
            if held is not None and held.kind == "uxo":
                held.where = DESTROYED
                r.holding = None
                destroyed += 1
                self._percept("empty-handed", {"where": "destroyed", "zone": None})
            self._percept("caught-in-blast", {"at": list(r.at)})
            self._motor_fault("the robot was caught in the blast")
        self._blast_over()
        for _ in range(self.spec.bang_count):
            yield self.env.timeout(self.spec.bang_interval)
            self._line("BANG!")
        if self.spec.explosion_sense_delay > 0:
            yield self.env.timeout(self.spec.explosion_sense_delay)
        self.exploding -= 1
        self._percept("explosion", {"at": list(c.at), "destroyed": destroyed})

    # -- moving, turning, working ---------------------------------------------------

    def _travel(self, ctx: _Ctx, target: Point) -> Generator[Any, Any, None]:
        r = self._robot
        d = distance(r.at, target)
        if d <= EPS:
            return
        yield from self._rotate(ctx, heading_to(r.at, target))
        speed = self.spec.speed
        now = self.now
        duration = d / speed
        self._set_rate(ctx, self.spec.drain_per_metre * speed, now + duration)
        self._motion = _Motion(now, r.at, target, now + duration)
        yield from self._wait(ctx, self.env.timeout(duration))
        self._settle()
        self._motion = None
        r.at = target
        self._set_rate(ctx, 0.0)

    def _rotate(self, ctx: _Ctx, heading: float) -> Generator[Any, Any, None]:
        r = self._robot
        dh = turn_between(r.heading, heading)
        if abs(dh) < 1e-9:
            return
        now = self.now
        duration = abs(dh) / self.spec.turn_rate
        self._set_rate(ctx, self.spec.drain_per_second, now + duration)
        self._turn = _Turn(now, r.heading, dh, now + duration)
        yield from self._wait(ctx, self.env.timeout(duration))
        self._settle()
        self._turn = None
        r.heading = heading % 360.0
        self._set_rate(ctx, 0.0)

    def _work(self, ctx: _Ctx, seconds: float) -> ActProcess:
        if seconds > 0:
            self._set_rate(ctx, self.spec.drain_per_second, self.now + seconds)
            yield from self._wait(ctx, self.env.timeout(seconds))
            self._set_rate(ctx, 0.0)
        return Outcome.DONE

    def _stay_clear(self, ctx: _Ctx) -> ActProcess:
        self._line("The robot is keeping clear of the armed charge.")
        while self.armed:
            ev = self.env.event()
            self._clear_waiters.append(ev)
            yield from self._wait(ctx, ev)
        return Outcome.DONE

    def _blast_over(self) -> None:
        """No charge is armed any more: what stayed clear of the blast may go on."""
        if not self.armed:
            waiters, self._clear_waiters = self._clear_waiters, []
            for ev in waiters:
                if not ev.triggered:
                    ev.succeed()

    def _idle(self, ctx: _Ctx, seconds: float) -> ActProcess:
        if seconds > 0:
            yield from self._wait(ctx, self.env.timeout(seconds))
        return Outcome.DONE

    def _wait(self, ctx: _Ctx, ev: Any) -> Generator[Any, Any, Any]:
        """Yield ``ev``; an interrupt meant for an act that is over is ignored."""
        while True:
            try:
                return (yield ev)
            except Interrupt as stop:
                cause = stop.cause
                if isinstance(cause, _Failure) and cause.act_id != ctx.id:
                    continue
                raise

    # -- running an act -------------------------------------------------------------

    def _run(
        self,
        name: str,
        body: Callable[[_Ctx], ActProcess],
        *,
        locomotion: bool = False,
        power: bool = True,
    ) -> ActProcess:
        self._settle()
        r = self._robot
        if locomotion:
            if not r.motor_ok:
                raise ActFailed("the motors need service", name)
            if self._loco is not None:
                raise ActFailed(f"the robot is already moving ({self._loco.name})", name)
            if self._obstacle_owed:
                self._obstacle_owed = False
                self._line(f"The robot is blocked by an obstacle at: {fmt_point(r.at)}.")
                self._percept("obstacle", {"at": list(r.at)})
                raise ActFailed("an obstacle blocks the way", name)
        if power and self._level <= 0:
            raise ActFailed("the battery is flat", name)
        self._next_id += 1
        ctx = _Ctx(self._next_id, name, self.env.active_process, locomotion,
                   frozenset(z.name for z in self.zones if z.contains(r.at)))
        self._ctxs[ctx.id] = ctx
        if locomotion:
            self._loco = ctx
        try:
            result = yield from body(ctx)
        except Interrupt as stop:
            self._end(ctx, stopped=True)
            if isinstance(stop.cause, _Failure):
                raise ActFailed(stop.cause.reason, name) from None
            return Outcome.STOPPED
        except BaseException:
            self._end(ctx, stopped=True)
            raise
        self._end(ctx, stopped=False)
        return result

    def _end(self, ctx: _Ctx, stopped: bool) -> None:
        self._settle()
        if ctx.id in self._rates:
            self._set_rate(ctx, 0.0)
        self._ctxs.pop(ctx.id, None)
        if not ctx.locomotion:
            return
        if self._loco is ctx:
            self._loco = None
        if stopped:
            self._motion = None
            self._turn = None
        at = self._robot.at
        now_in = [z for z in self.zones if z.contains(at)]
        names = {z.name for z in now_in}
        for z in self.zones:
            if z.name in ctx.zones_before and z.name not in names:
                self._percept("left-zone", {"zone": z.name, "role": z.role, "at": list(at)})
        for z in now_in:
            if z is ctx.arrival or z.name not in ctx.zones_before:
                self._percept("in-zone", {"zone": z.name, "role": z.role, "at": list(at)})

    def _interrupt(self, ctx: _Ctx, reason: str) -> None:
        proc: Any = ctx.proc
        if proc is None or not proc.is_alive:
            return
        cause = _Failure(reason, ctx.id)
        if ctx.proc is self.env.active_process:
            def later(_: Any) -> None:
                if proc.is_alive and ctx.id in self._ctxs:
                    proc.interrupt(cause)
            self.env.timeout(0).callbacks.append(later)
        else:
            proc.interrupt(cause)

    # -- the battery ----------------------------------------------------------------

    def _settle(self) -> None:
        """Bring the battery, the position and the heading up to the present."""
        now = self.env.now
        if now > self._t_level:
            if self._rate:
                lvl = self._level - self._rate * (now - self._t_level)
                self._level = min(max(lvl, 0.0), self.spec.battery)
                if self._level < self.battery_min:
                    self.battery_min = self._level
                if self._level > self.spec.battery_low:
                    self._low_sensed = False
                if self._level > 0:
                    self._flat_handled = False
            self._t_level = now
        if self._motion is not None:
            self._robot.at = self._motion.at(now)
        if self._turn is not None:
            self._robot.heading = self._turn.at(now)

    def _set_rate(self, ctx: _Ctx, rate: float, until: float = math.inf) -> None:
        """Set what ``ctx`` draws from the battery (per second; negative when charging) for a
        segment of activity ending at ``until``."""
        self._settle()
        self._check_battery()
        if rate:
            self._rates[ctx.id] = rate
            self._ends[ctx.id] = until
        else:
            self._rates.pop(ctx.id, None)
            self._ends.pop(ctx.id, None)
        self._rate = sum(self._rates.values())
        if self._rate > 0:
            self._sense_used()
        self._reschedule()

    def _reschedule(self) -> None:
        """Set the next battery milestone (the low mark, empty, or full) if it comes before
        the current segments of activity end; at their end, :meth:`_set_rate` checks."""
        self._gen += 1
        r = self._rate
        lvl = self._level
        dt: float | None = None
        if r > 0:
            low = self.spec.battery_low
            if lvl > low + _TOL and not self._low_sensed:
                dt = (lvl - low) / r
            elif lvl > 0:
                dt = lvl / r
        elif r < 0 and lvl < self.spec.battery - _TOL:
            dt = (self.spec.battery - lvl) / -r
        if dt is not None:
            end = min(self._ends.values(), default=math.inf)
            if self.env.now + dt < end - 1e-9:
                self._later(dt, self._milestone, self._gen)

    def _milestone(self, gen: int) -> None:
        if gen != self._gen:
            return
        self._settle()
        self._check_battery()
        self._reschedule()

    def _check_battery(self) -> None:
        """Handle the low mark, empty and full if the (settled) level has reached them."""
        r = self._rate
        spec = self.spec
        if r > 0:
            if not self._low_sensed and self._level <= spec.battery_low + _TOL:
                self._level = min(self._level, spec.battery_low)
                self._sense_low()
            if self._level <= _TOL and not self._flat_handled:
                self._level = 0.0
                self.battery_min = 0.0
                self._flat()
        elif r < 0 and self._level >= spec.battery - _TOL and self._full_waiters:
            self._level = spec.battery
            waiters, self._full_waiters = self._full_waiters, []
            for ev in waiters:
                ev.succeed()

    def _sense_used(self) -> None:
        """The first draw on a full battery: it is full no more."""
        if self._full:
            self._full = False
            self._percept("battery-used", {"level": self._level})

    def _sense_low(self) -> None:
        self._low_sensed = True
        self._line("<<<THE BATTERY IS LOW>>>.")
        self._percept("battery-low", {"level": self._level})

    def _start_low(self) -> None:
        if self._low_sensed and self._level <= self.spec.battery_low:
            self._line("<<<THE BATTERY IS LOW>>>.")
            self._percept("battery-low", {"level": self._level})

    def _flat(self) -> None:
        self._flat_handled = True
        first = not self.battery_dead
        self.battery_dead = True
        if first:
            self._line("<<<THE BATTERY IS FLAT>>>.")
            self._percept("battery-flat", {"level": 0.0})
        for cid, rate in list(self._rates.items()):
            ctx = self._ctxs.get(cid)
            if rate > 0 and ctx is not None:
                self._interrupt(ctx, "the battery is flat")

    # -- helpers --------------------------------------------------------------------

    def _later(self, delay: float, fn: Callable[..., None], *args: Any) -> None:
        ev = self.env.timeout(max(delay, 0.0))
        ev.callbacks.append(lambda _e: fn(*args))

    def _line(self, text: str) -> None:
        self._on_line(self.now, text)

    def _percept(self, kind: str, data: dict[str, Any]) -> None:
        self._on_percept(self.now, kind, data)
        if kind == "battery-low" and self._low_waiters:
            waiters, self._low_waiters = self._low_waiters, []
            for ev in waiters:
                ev.succeed(data)

    def _disposed_at(self, p: Point) -> bool:
        """Whether an object lying at ``p`` at the start is disposed of already: in a
        drop-off zone, and in no field zone (a field's objects are to be searched for)."""
        return (any(z.role == "drop-off" and z.contains(p) for z in self.zones)
                and not any(z.role == "field" and z.contains(p) for z in self.zones))

    def _zone(self, name: str, ctx: _Ctx) -> Zone:
        for z in self.zones:
            if z.name == name:
                return z
        raise ActFailed(f"there is no zone named {name}", ctx.name)

    def _search_zone(self, ctx: _Ctx, name: str | None) -> Zone:
        if name is not None:
            return self._zone(name, ctx)
        fields = [z for z in self.zones if z.role == "field"]
        for z in fields:
            if z.contains(self._robot.at):
                return z
        if fields:
            return fields[0]
        raise ActFailed("there is no field to search", ctx.name)

    def _next_candidate(self, z: Zone) -> WorldObject | None:
        """The unexamined object in the zone to search next: by ``search_order``, the one
        nearest the robot (the least id among equals) or the southernmost (then westernmost,
        then least id); ``None`` when there is none."""
        if self.spec.search_order == "sweep":
            return self._pending.first_swept(z.area)
        return self._pending.nearest(self._robot.at, z.area)

    def _near(self, kind: str | None) -> WorldObject | None:
        at = self._robot.at
        reach = self.spec.near + _TOL
        t = self._target
        if (t is not None and t.where == FIELD and (kind is None or t.kind == kind)
                and distance(at, t.at) <= reach):
            return t
        best: WorldObject | None = None
        bd = math.inf
        for o in self._on_ground.around(at, reach):  # by increasing id, as self.objects
            if o.where == FIELD and (kind is None or o.kind == kind):
                d = distance(at, o.at)
                if d <= reach and d < bd:
                    best, bd = o, d
        return best

    def _safe_point(self) -> Point | None:
        """The nearest point of the world out of every armed charge's blast radius."""
        here = self._robot.at
        radius = self.spec.blast_radius
        charges = [c.at for c in self.armed]
        if all(distance(here, c) > radius for c in charges):
            return here
        ring = radius + SAFE_MARGIN
        b = self.bounds
        candidates: list[Point] = []
        for c in charges:
            d = distance(here, c)
            if d > EPS:
                candidates.append(along(c, here, ring / d))
            for k in range(72):
                a = math.radians(5 * k)
                candidates.append((c[0] + ring * math.cos(a), c[1] + ring * math.sin(a)))
            for x in (b.x0, b.x1):  # where the ring meets the world's edges
                dx = x - c[0]
                if abs(dx) <= ring:
                    dy = math.sqrt(ring * ring - dx * dx)
                    candidates += [(x, c[1] + dy), (x, c[1] - dy)]
            for y in (b.y0, b.y1):
                dy = y - c[1]
                if abs(dy) <= ring:
                    dx = math.sqrt(ring * ring - dy * dy)
                    candidates += [(c[0] + dx, y), (c[0] - dx, y)]
        candidates += [(b.x0, b.y0), (b.x0, b.y1), (b.x1, b.y0), (b.x1, b.y1)]
        best: Point | None = None
        bd = math.inf
        for p in candidates:
            if not b.contains(p):
                continue
            p = b.clamp(p)
            if all(distance(p, c) > radius for c in charges):
                d = distance(here, p)
                if d < bd:
                    best, bd = p, d
        return best


__all__ = [
    "DESTROYED",
    "DROP_OFF",
    "FIELD",
    "GRIPPER",
    "PLACES",
    "ActFailed",
    "ActProcess",
    "Charge",
    "Outcome",
    "Robot",
    "RobotView",
    "World",
    "WorldObject",
]
