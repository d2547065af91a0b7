"""The World: the ASCII world of Appendix A on SimPy, the robot's world with no knowledge.

A :class:`World` holds the zones, the objects, the robot and the armed charges; each of its
primitive acts (:meth:`World.goto`, :meth:`World.search`... or :meth:`World.act` by the
paper's name) is a SimPy process generator that takes simulated time, returns an
:class:`Outcome`, or raises :class:`ActFailed`; it says what happens as world lines
(``on_line(t, text)``) and what the robot senses as percepts (``on_percept(t, kind, data)``)::

    env = simpy.Environment()
    world = World(scenario, env, on_line, on_percept)
    proc = env.process(world.goto("Z1"))
    ...
    proc.interrupt()          # stop it: the robot stays where it got to

The acts, the lines and the percepts are specified in ``docs/world.md``. This module is the
front: the world's state, what can be read of it, and the act entry points; the parts, which
reach into that state, are :mod:`~uxo.world.battery` (the level over time),
:mod:`~uxo.world.acts` (the act processes and how they run), :mod:`~uxo.world.charges`
(explosions and hiding), :mod:`~uxo.world.faults` (injected faults), with the records in
:mod:`~uxo.world.things` and :mod:`~uxo.world.records`.

The world knows nothing of SNePS: zone roles are data, and what a scenario says to the
agent is :mod:`uxo.scenario`'s. The one exception is :mod:`~uxo.world.act_match`: the body
tells the world of each act by its SNePSLOG term, and a fault's ``on`` is matched against
that term's sub-terms, which takes reading it (and its errors are SNePS's located errors).
It is deterministic: the same
scenario gives the same lines and percepts at the same times (``rng``, seeded with the
scenario's seed, is the only source of chance any extension may use).
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Iterable
from typing import Any, cast

import simpy

from uxo.world import acts, charges, faults
from uxo.world import records as rec
from uxo.world.acts import ActProcess, Ctx, Motion, Turn
from uxo.world.battery import Battery
from uxo.world.charges import SAFE_MARGIN, Charge
from uxo.world.errors import ActFailed
from uxo.world.faults import ActPhase, FaultSchedule
from uxo.world.geometry import Point, Rect, distance
from uxo.world.records import (
    LineSink,
    Percept,
    PerceptKind,
    PerceptSink,
    Snapshot,
)
from uxo.world.spatial import PointIndex
from uxo.world.spec import Fault, Scenario, Zone
from uxo.world.things import (
    DESTROYED,
    DROP_OFF,
    FIELD,
    GRIPPER,
    PLACES,
    TOL,
    Outcome,
    Robot,
    RobotView,
    WorldObject,
)


class World:
    """The simulated world; ``docs/world.md`` specifies its acts, lines and percepts."""

    def __init__(
        self,
        scenario: Scenario,
        env: simpy.Environment,
        on_line: LineSink | None = None,
        on_percept: PerceptSink | None = None,
    ) -> None:
        """The world of ``scenario`` in ``env``, saying its lines and percepts to the sinks."""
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
        self._target: WorldObject | None = None  # the object last examined
        # charges
        self.armed: list[Charge] = []
        self._clear_waiters: list[simpy.Event] = []  # Stay-clear acts waiting for the blast
        self.exploding = 0  # explosions going off (BANG!s) and not yet sensed
        self._duds_owed = 0
        self._obstacle_owed = False
        # the battery, and the acts running (by id), drawing on it
        self._battery = Battery(self.spec, env, self._line, self._percept, self._catch_up,
                                self._battery_flat)
        self._ctxs: dict[int, Ctx] = {}
        self._next_id = 0
        self._low_waiters: list[simpy.Event] = []
        # motion
        self._motion: Motion | None = None
        self._turn: Turn | None = None
        self._loco: Ctx | None = None
        self._zones_of: tuple[Point, tuple[Zone, ...]] = ((math.nan, math.nan), ())  # NaN: none
        # faults
        self._faults = FaultSchedule(scenario.faults, env, self._fire)
        if self._battery.low_sensed:
            self._later(0.0, self._battery.sense_low_at_start)

    # ----------------------------------------------------------------------------------
    # Reading the world

    @property
    def now(self) -> float:
        """The simulated time."""
        return float(self.env.now)

    @property
    def robot(self) -> Robot:
        """The robot, its position and heading brought up to the present."""
        self._catch_up()
        return self._robot

    @property
    def battery(self) -> float:
        """The battery's level now."""
        self._catch_up()
        return self._battery.level

    def battery_now(self) -> float:
        """The battery's level now, worked out without changing anything (a reading)."""
        return self._battery.level_at(self.now)

    @property
    def battery_min(self) -> float:
        """The lowest level the battery has come down to."""
        return self._battery.minimum

    @property
    def battery_drawn(self) -> float:
        """The charge the acts have drawn since the battery was last full (its current meter)."""
        self._catch_up()
        return self._battery.drawn

    @property
    def battery_dead(self) -> bool:
        """Whether the battery has ever been flat."""
        return self._battery.dead

    @property
    def faults_due(self) -> int:
        """How many faults of the scenario are set to fire at a later time."""
        return self._faults.due

    @property
    def _level(self) -> float:
        """The battery's level when it was last caught up."""
        return self._battery.level

    @property
    def _t_level(self) -> float:
        """When the battery's level was last caught up."""
        return self._battery.t_level

    def peek(self) -> RobotView:
        """The robot and its battery now, worked out without changing anything.

        Safe to call from another thread (a live map's refresh).
        """
        now = self.env.now
        r = self._robot
        motion, turn = self._motion, self._turn
        at = motion.at(now) if motion is not None else r.at
        heading = turn.at(now) if turn is not None else r.heading
        return RobotView(at, heading, self._battery.level_at(now), r.charges,
                         None if r.holding is None else r.holding.kind, r.motor_ok)

    @property
    def motion(self) -> Motion | None:
        """The drive under way (from where and when, to where and when), or None.

        A new drive is a new :class:`Motion`, never this one changed. For observers: read it
        only.
        """
        return self._motion

    @property
    def turn(self) -> Turn | None:
        """The turn under way (from which heading, by how much, till when), or None.

        A new turn is a new :class:`Turn`. For observers: read it only.
        """
        return self._turn

    @property
    def held(self) -> WorldObject | None:
        """The object the robot holds, or None (read without bringing anything up to now)."""
        return self._robot.holding

    def ground_counts(self) -> tuple[int, int]:
        """How many objects lie on the ground not yet examined, and how many on the ground.

        One of them changes whenever an object is examined, picked up, dropped or destroyed.
        """
        return len(self._pending), len(self._on_ground)

    @property
    def is_battery_full(self) -> bool:
        """Whether the battery is full: at its capacity and sensed so.

        Not drawn on, nor read low, since.
        """
        self._catch_up()
        return self._battery.full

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
        return list(self._zones_containing(q))

    def _zones_containing(self, p: Point) -> tuple[Zone, ...]:
        """The zones containing ``p``, in the map's order (those of the last point are kept)."""
        if p != self._zones_of[0]:
            self._zones_of = (p, tuple(z for z in self.zones if z.contains(p)))
        return self._zones_of[1]

    @property
    def watches_acts(self) -> bool:
        """Does a fault wait for an act's start or end (``on``)? Else :meth:`notify_act` idles."""
        return self._faults.watches_acts

    def near_object(self, kind: str | None = None) -> WorldObject | None:
        """The object on the ground near the robot (the last one examined first), if any."""
        self._catch_up()
        return self._near(kind)

    def when_battery_low(self) -> Any:
        """A SimPy event that succeeds at the next ``battery-low`` percept."""
        ev = self.env.event()
        self._low_waiters.append(ev)
        return ev

    def endangered(self, target: Point) -> bool:
        """Would a trip straight to ``target`` be within a blast radius when a charge goes off?

        See :func:`uxo.world.charges.endangered`.
        """
        s = self.spec
        return charges.endangered(self._robot.at, target, self.armed, self.env.now,
                                  radius=s.blast_radius, speed=s.speed, turn_rate=s.turn_rate)

    def search_target(self, zone: str | None = None) -> Point | None:
        """Where a ``Search`` would go now: the object it would find first.

        Of ``zone``, by default the field the robot is in; None when it would find none.
        """
        for z in self.zones:
            if z.name == zone or (
                zone is None and z.role == "field" and z.contains(self._robot.at)
            ):
                obj = self._next_candidate(z)
                return None if obj is None else obj.at
        return None

    def snapshot(self) -> Snapshot:
        """The world now (for the event log's ``end`` record, and tests)."""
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
            "battery": self._battery.level,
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
            problems += self._object_problems(o)
        for oid in self._pending.misplaced() + self._on_ground.misplaced():
            problems.append(f"object {oid} moved but the index has it where it was")
        level = self._battery.level
        if not (-TOL <= level <= self.spec.battery + TOL):
            problems.append(f"battery level {level} out of [0, {self.spec.battery}]")
        if not self.bounds.contains(r.at, 1e-6):
            problems.append(f"robot at {r.at} outside the world {self.bounds}")
        if r.charges < 0:
            problems.append("negative charges")
        return problems

    def _object_problems(self, o: WorldObject) -> list[str]:
        """What is wrong with where the object ``o`` is, and with the indexes of it."""
        problems: list[str] = []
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
        return problems

    # ----------------------------------------------------------------------------------
    # Faults and the body's notices

    def notify_act(self, phase: str, act_term: str) -> None:
        """The body tells the world an act started or ended.

        ``phase`` is "start" or "end" (other phases are ignored); faults ``on`` the nth such
        start or end fire now (or ``after``).
        """
        self._faults.notify(phase, act_term)

    def inject(self, kind: str) -> None:
        """Make a fault of this kind happen now (as a scenario's ``[[faults]]`` would)."""
        self._fire(Fault(kind, at=self.now))

    def service_motor(self) -> None:
        """The motors are serviced: locomotion works again (the ``motor-repair`` fault)."""
        self._fire(Fault("motor-repair", at=self.now))

    def _fire(self, f: Fault) -> None:
        faults.fire(self, f)

    def _motor_fault(self, reason: str) -> None:
        """The motors need service: locomotion fails, and the act moving the robot with it."""
        if self._robot.motor_ok:
            self._robot.motor_ok = False
            self._line("<<<A MOTOR NEEDS SERVICE>>>.")
            self._percept(PerceptKind.MOTOR_FAULT, rec.motor_fault(reason))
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
        return acts.run(self, f"Goto({zone})", lambda ctx: acts.goto(self, ctx, zone),
                        locomotion=True)

    def turn_to(self, zone: str) -> ActProcess:
        """``Turn-to(zone)``: face the zone's nearest point."""
        return acts.run(self, f"Turn-to({zone})", lambda ctx: acts.turn_to(self, ctx, zone),
                        locomotion=True)

    def search(self, zone: str | None = None) -> ActProcess:
        """``Search``: find the next UXO in the zone.

        By default the field the robot is in, or else the first field.
        """
        name = "Search" if zone is None else f"Search({zone})"
        return acts.run(self, name, lambda ctx: acts.search(self, ctx, zone), locomotion=True)

    def pick_up(self) -> ActProcess:
        """``Pick-up``: put the object near the robot in the gripper."""
        return acts.run(self, "Pick-up", lambda ctx: acts.pick_up(self, ctx))

    def drop(self) -> ActProcess:
        """``Drop``: let go of what the gripper holds."""
        return acts.run(self, "Drop", lambda ctx: acts.drop(self, ctx))

    def place_charge(self) -> ActProcess:
        """``Place-charge``: arm a charge on the UXO near the robot."""
        return acts.run(self, "Place-charge", lambda ctx: acts.place_charge(self, ctx))

    def hide(self) -> ActProcess:
        """``Hide``: go out of the blast radius of every armed charge."""
        return acts.run(self, "Hide", lambda ctx: acts.hide(self, ctx), locomotion=True)

    def recharge(self) -> ActProcess:
        """``Recharge-battery``: in a recharge zone, charge to full."""
        return acts.run(self, "Recharge-battery", lambda ctx: acts.recharge(self, ctx),
                        power=False)

    def talk(self, to: str = "you", seconds: float | None = None) -> ActProcess:
        """``Talk-to(to)``: speak for ``seconds`` (by default the robot's ``talk_time``)."""
        t = self.spec.talk_time if seconds is None else seconds
        return acts.run(self, f"Talk-to({to})", lambda ctx: acts.work(self, ctx, t))

    def wait(self, seconds: float) -> ActProcess:
        """``Wait``: let ``seconds`` of simulated time pass."""
        return acts.run(self, f"Wait({seconds:g})", lambda ctx: acts.idle(self, ctx, seconds),
                        power=False)

    def stay_clear(self) -> ActProcess:
        """``Stay-clear``: keep still until no charge is armed any more.

        The last has gone off, or turned out a dud; at once when none is.
        """
        return acts.run(self, "Stay-clear", lambda ctx: acts.stay_clear(self, ctx), power=False)

    # ----------------------------------------------------------------------------------
    # For the parts: time, the battery, percepts, the objects near

    def _catch_up(self) -> None:
        """Bring the battery, the position and the heading up to the present."""
        now = self.env.now
        if now > self._battery.t_level:  # (the test saves a call: this is called often)
            self._battery.catch_up()
        if self._motion is not None:
            self._robot.at = self._motion.at(now)
        if self._turn is not None:
            self._robot.heading = self._turn.at(now)

    def _set_rate(self, ctx: Ctx, rate: float, until: float = math.inf) -> None:
        """Set what ``ctx`` draws from the battery (see :meth:`Battery.set_rate`)."""
        self._catch_up()
        self._battery.set_rate(ctx.id, rate, until)

    def _battery_flat(self, act_ids: Iterable[int]) -> None:
        """The battery is flat: the acts drawing on it fail."""
        for aid in act_ids:
            ctx = self._ctxs.get(aid)
            if ctx is not None:
                self._interrupt(ctx, "the battery is flat")

    def _interrupt(self, ctx: Ctx, reason: str) -> None:
        acts.interrupt(self, ctx, reason)

    def _later(self, delay: float, fn: Callable[..., None], *args: Any) -> None:
        ev = self.env.timeout(max(delay, 0.0))
        ev.callbacks.append(lambda _e: fn(*args))

    def _line(self, text: str) -> None:
        self._on_line(self.now, text)

    def _percept(self, kind: PerceptKind, data: Percept) -> None:
        plain = cast("dict[str, Any]", data)  # a TypedDict is a plain dict: no copy
        self._on_percept(self.now, kind.value, plain)
        if kind is PerceptKind.BATTERY_LOW and self._low_waiters:
            waiters, self._low_waiters = self._low_waiters, []
            for ev in waiters:
                ev.succeed(plain)

    def _disposed_at(self, p: Point) -> bool:
        """Whether an object lying at ``p`` at the start is disposed of already.

        It is in a drop-off zone, and in no field zone (a field's objects are to be searched
        for).
        """
        return (any(z.role == "drop-off" and z.contains(p) for z in self.zones)
                and not any(z.role == "field" and z.contains(p) for z in self.zones))

    def _zone(self, name: str, ctx: Ctx) -> Zone:
        for z in self.zones:
            if z.name == name:
                return z
        raise ActFailed(f"there is no zone named {name}", ctx.name)

    def _search_zone(self, ctx: Ctx, name: str | None) -> Zone:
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
        """The unexamined object in the zone to search next, ``None`` when there is none.

        By ``search_order``: the one nearest the robot (the least id among equals), the
        southernmost (then westernmost, then least id), or one drawn by :attr:`rng` (the
        scenario's seed) among those of the zone, by id.
        """
        if self.spec.search_order == "sweep":
            return self._pending.first_swept(z.area)
        if self.spec.search_order == "random":
            left = sorted((o for o in self._pending.values() if z.area.contains(o.at)),
                          key=lambda o: o.id)
            return self.rng.choice(left) if left else None
        return self._pending.nearest(self._robot.at, z.area)

    def _near(self, kind: str | None) -> WorldObject | None:
        at = self._robot.at
        reach = self.spec.near + TOL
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


__all__ = [
    "DESTROYED",
    "DROP_OFF",
    "FIELD",
    "GRIPPER",
    "PLACES",
    "SAFE_MARGIN",
    "ActFailed",
    "ActPhase",
    "ActProcess",
    "Charge",
    "Outcome",
    "Robot",
    "RobotView",
    "World",
    "WorldObject",
]
