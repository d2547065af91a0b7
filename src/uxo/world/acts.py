"""The act processes: goto, turn, search, pick-up, drop, place, hide, recharge, talk, wait.

:func:`run` is how every act runs: it refuses an act that cannot start (motors, battery,
an obstacle owed, the robot moving already), keeps a :class:`Ctx` of it while it runs, turns
an interrupt into :attr:`Outcome.STOPPED` (or :class:`ActFailed` when the world itself made
it fail), and senses the zones left and entered when a locomotion act ends. The act bodies
take the world and the act's context; :func:`travel`, :func:`rotate`, :func:`work` and
:func:`idle` are the ways they spend simulated time (and battery).
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from simpy import Interrupt

from uxo.world import records as rec
from uxo.world.charges import Charge, explode, safe_point
from uxo.world.errors import ActFailed
from uxo.world.geometry import (
    EPS,
    Point,
    along,
    distance,
    fmt_point,
    heading_to,
    short_of,
    turn_between,
)
from uxo.world.records import PerceptKind
from uxo.world.spec import Zone
from uxo.world.things import DROP_OFF, FIELD, GRIPPER, TOL, Outcome

if TYPE_CHECKING:
    from uxo.world.world import World

ActProcess = Generator[Any, Any, Outcome]


@dataclass(slots=True)
class Motion:
    """The robot driving from ``p0`` (at ``t0``) to ``p1`` (at ``t1``)."""

    t0: float
    p0: Point
    p1: Point
    t1: float

    def at(self, t: float) -> Point:
        """Where the robot is at ``t``."""
        if t >= self.t1:
            return self.p1
        return along(self.p0, self.p1, (t - self.t0) / (self.t1 - self.t0))


@dataclass(slots=True)
class Turn:
    """The robot turning by ``dh`` degrees from ``h0`` (at ``t0``) till ``t1``."""

    t0: float
    h0: float
    dh: float
    t1: float

    def at(self, t: float) -> float:
        """The robot's heading at ``t``."""
        frac = 1.0 if t >= self.t1 else (t - self.t0) / (self.t1 - self.t0)
        return (self.h0 + self.dh * frac) % 360.0


@dataclass(slots=True, eq=False)
class Ctx:
    """A running act: its name, process, and what it changed."""

    id: int
    name: str
    proc: Any
    locomotion: bool
    zones_before: frozenset[str]
    arrival: Zone | None = None


class Failure:
    """The cause of an interrupt the world itself sends to make an act fail."""

    __slots__ = ("act_id", "reason")

    def __init__(self, reason: str, act_id: int) -> None:
        """The failure of the act ``act_id``, for ``reason``."""
        self.reason = reason
        self.act_id = act_id


# -- running an act -----------------------------------------------------------------


def run(
    w: World,
    name: str,
    body: Callable[[Ctx], ActProcess],
    *,
    locomotion: bool = False,
    power: bool = True,
) -> ActProcess:
    """Run the act ``name`` whose body is ``body``; see the module's documentation."""
    w._catch_up()
    r = w._robot
    if locomotion:
        _check_can_move(w, name)
    if power and w._battery.level <= 0:
        raise ActFailed("the battery is flat", name)
    w._next_id += 1
    ctx = Ctx(w._next_id, name, w.env.active_process, locomotion,
              frozenset(z.name for z in w._zones_containing(r.at)))
    w._ctxs[ctx.id] = ctx
    if locomotion:
        w._loco = ctx
    try:
        result = yield from body(ctx)
    except Interrupt as stop:
        _end(w, ctx, stopped=True)
        if isinstance(stop.cause, Failure):
            raise ActFailed(stop.cause.reason, name) from None
        return Outcome.STOPPED
    except BaseException:
        _end(w, ctx, stopped=True)
        raise
    _end(w, ctx, stopped=False)
    return result


def _check_can_move(w: World, name: str) -> None:
    """Refuse a locomotion act: motors needing service, moving already, an obstacle owed."""
    r = w._robot
    if not r.motor_ok:
        raise ActFailed("the motors need service", name)
    if w._loco is not None:
        raise ActFailed(f"the robot is already moving ({w._loco.name})", name)
    if w._obstacle_owed:
        w._obstacle_owed = False
        w._line(f"The robot is blocked by an obstacle at: {fmt_point(r.at)}.")
        w._percept(PerceptKind.OBSTACLE, rec.at(r.at))
        raise ActFailed("an obstacle blocks the way", name)


def _end(w: World, ctx: Ctx, stopped: bool) -> None:
    w._catch_up()
    if ctx.id in w._battery.rates:
        w._set_rate(ctx, 0.0)
    w._ctxs.pop(ctx.id, None)
    if not ctx.locomotion:
        return
    if w._loco is ctx:
        w._loco = None
    if stopped:
        w._motion = None
        w._turn = None
    at = w._robot.at
    now_in = w._zones_containing(at)
    names = {z.name for z in now_in}
    for z in w.zones:
        if z.name in ctx.zones_before and z.name not in names:
            w._percept(PerceptKind.LEFT_ZONE, rec.zone_at(z.name, z.role, at))
    for z in now_in:
        if z is ctx.arrival or z.name not in ctx.zones_before:
            w._percept(PerceptKind.IN_ZONE, rec.zone_at(z.name, z.role, at))


def interrupt(w: World, ctx: Ctx, reason: str) -> None:
    """Make the running act ``ctx`` fail for ``reason``.

    In the next instant when it is the process running now.
    """
    proc: Any = ctx.proc
    if proc is None or not proc.is_alive:
        return
    cause = Failure(reason, ctx.id)
    if ctx.proc is w.env.active_process:
        def later(_: Any) -> None:
            if proc.is_alive and ctx.id in w._ctxs:
                proc.interrupt(cause)
        w.env.timeout(0).callbacks.append(later)
    else:
        proc.interrupt(cause)


# -- moving, turning, working -------------------------------------------------------


def travel(w: World, ctx: Ctx, target: Point) -> Generator[Any, Any, None]:
    """Turn towards ``target`` and drive there."""
    r = w._robot
    d = distance(r.at, target)
    if d <= EPS:
        return
    yield from rotate(w, ctx, heading_to(r.at, target))
    speed = w.spec.speed
    now = w.now
    duration = d / speed
    w._set_rate(ctx, w.spec.drain_per_metre * speed, now + duration)
    w._motion = Motion(now, r.at, target, now + duration)
    yield from wait_for(ctx, w.env.timeout(duration))
    w._catch_up()
    w._motion = None
    r.at = target
    w._set_rate(ctx, 0.0)


def rotate(w: World, ctx: Ctx, heading: float) -> Generator[Any, Any, None]:
    """Turn to ``heading`` at the robot's turn rate."""
    r = w._robot
    dh = turn_between(r.heading, heading)
    if abs(dh) < 1e-9:
        return
    now = w.now
    duration = abs(dh) / w.spec.turn_rate
    w._set_rate(ctx, w.spec.drain_per_second, now + duration)
    w._turn = Turn(now, r.heading, dh, now + duration)
    yield from wait_for(ctx, w.env.timeout(duration))
    w._catch_up()
    w._turn = None
    r.heading = heading % 360.0
    w._set_rate(ctx, 0.0)


def work(w: World, ctx: Ctx, seconds: float) -> ActProcess:
    """Work in place for ``seconds`` (drawing ``drain_per_second``)."""
    if seconds > 0:
        w._set_rate(ctx, w.spec.drain_per_second, w.now + seconds)
        yield from wait_for(ctx, w.env.timeout(seconds))
        w._set_rate(ctx, 0.0)
    return Outcome.DONE


def idle(w: World, ctx: Ctx, seconds: float) -> ActProcess:
    """Do nothing for ``seconds`` (no drain)."""
    if seconds > 0:
        yield from wait_for(ctx, w.env.timeout(seconds))
    return Outcome.DONE


def wait_for(ctx: Ctx, ev: Any) -> Generator[Any, Any, Any]:
    """Yield ``ev``; an interrupt meant for an act that is over is ignored."""
    while True:
        try:
            return (yield ev)
        except Interrupt as stop:
            cause = stop.cause
            if isinstance(cause, Failure) and cause.act_id != ctx.id:
                continue
            raise


# -- the act bodies -----------------------------------------------------------------


def goto(w: World, ctx: Ctx, name: str) -> ActProcess:
    """``Goto``: turn, then drive to the zone's point nearest the robot."""
    z = w._zone(name, ctx)
    w._line(f"The robot is going to WORLD:{z.name}.")
    yield from travel(w, ctx, z.nearest(w._robot.at))
    w._line(f"The robot is in WORLD:{z.name} at the point: {fmt_point(w._robot.at)}.")
    ctx.arrival = z
    return Outcome.DONE


def turn_to(w: World, ctx: Ctx, name: str) -> ActProcess:
    """``Turn-to``: face the zone's nearest point."""
    z = w._zone(name, ctx)
    here = w._robot.at
    target = z.nearest(here)
    if distance(here, target) > EPS:
        yield from rotate(w, ctx, heading_to(here, target))
    w._line(f"The robot is looking towards WORLD:{z.name}.")
    w._percept(PerceptKind.FACING, rec.zone_role(z.name, z.role))
    return Outcome.DONE


def search(w: World, ctx: Ctx, name: str | None) -> ActProcess:
    """``Search``: examine the zone's next unexamined objects till a UXO is found.

    The robot goes near each and examines it; it stops near the first UXO (``FOUND_UXO``),
    or when none is left (``ZONE_CLEAR``).
    """
    z = w._search_zone(ctx, name)
    near = w.spec.near
    # A UXO found earlier but left where it lies (the robot was called away before it
    # could take it) is to be found again: the robot does not remember where it was.
    t = w._target
    if (t is not None and t.kind == "uxo" and t.where == FIELD and t.examined
            and not any(c.uxo is t for c in w.armed)):
        t.examined = False
        w._pending[t.id] = t
    while True:
        w._line("The robot is searching for a UXO . . .")
        obj = w._next_candidate(z)
        if obj is None:
            w._percept(PerceptKind.ZONE_CLEAR, rec.zone_role(z.name, z.role))
            return Outcome.ZONE_CLEAR
        term = obj.term
        w._line(f"Object found at: {fmt_point(obj.at)}.")
        w._line(f"The robot is going near the object {term} . . .")
        yield from travel(w, ctx, short_of(w._robot.at, obj.at, near))
        if distance(w._robot.at, obj.at) > EPS:
            yield from rotate(w, ctx, heading_to(w._robot.at, obj.at))
        w._line(f"The robot is looking at the object {term}.")
        w._line(f"The robot is near the object {term}.")
        w._line("The robot is going to examine object.")
        yield from work(w, ctx, w.spec.examine_time)
        if obj.where != FIELD or obj.examined:
            continue  # blown up or taken meanwhile
        obj.examined = True
        w._pending.pop(obj.id, None)
        w._target = obj
        if obj.kind == "uxo":
            w._line("OBJECT FOUND IS A UXO.")
        else:
            w._line("OBJECT FOUND IS NOT A UXO.")
        w._percept(PerceptKind.NEAR_OBJECT, rec.object_seen(obj.kind, obj.id, obj.at))
        if obj.kind == "uxo":
            return Outcome.FOUND_UXO


def pick_up(w: World, ctx: Ctx) -> ActProcess:
    """``Pick-up``: the object near the robot goes into the gripper."""
    r = w._robot
    if r.holding is not None:
        raise ActFailed("the gripper already holds an object", ctx.name)
    obj = w._near(None)
    if obj is None:
        raise ActFailed("there is nothing near to pick up", ctx.name)
    w._line(f"The robot is picking up the {obj.noun}.")
    yield from work(w, ctx, w.spec.pick_time)
    if obj.where != FIELD or distance(r.at, obj.at) > w.spec.near + TOL:
        raise ActFailed("the object is no longer there", ctx.name)
    if r.holding is not None:
        raise ActFailed("the gripper already holds an object", ctx.name)
    obj.where = GRIPPER
    r.holding = obj
    w._pending.pop(obj.id, None)
    w._on_ground.pop(obj.id, None)
    w._percept(PerceptKind.HOLDING, rec.held(obj.kind, obj.id))
    return Outcome.DONE


def drop(w: World, ctx: Ctx) -> ActProcess:
    """``Drop``: let go of the object held, disposing of it in a drop-off zone.

    Elsewhere it lies on the ground, in the field, unexamined again.
    """
    r = w._robot
    obj = r.holding
    if obj is None:
        raise ActFailed("the gripper holds nothing", ctx.name)
    w._line(f"The robot is dropping the {obj.noun}.")
    yield from work(w, ctx, w.spec.drop_time)
    if r.holding is not obj:
        raise ActFailed("the gripper holds nothing", ctx.name)
    r.holding = None
    # Where the robot is, unrounded: a robot on a zone's edge drops inside it.
    obj.at = r.at
    dropoff = next((z for z in w.zones if z.role == "drop-off" and z.contains(obj.at)), None)
    if dropoff is not None:
        obj.where = DROP_OFF
    else:
        obj.where = FIELD
        obj.examined = False
        w._pending[obj.id] = obj
        w._on_ground[obj.id] = obj
    w._percept(PerceptKind.EMPTY_HANDED, rec.empty_handed(
        "drop-off" if dropoff else "ground", None if dropoff is None else dropoff.name))
    return Outcome.DONE


def place_charge(w: World, ctx: Ctx) -> ActProcess:
    """``Place-charge``: on the UXO near the robot; it explodes ``charge_delay`` later."""
    r = w._robot
    if r.charges <= 0:
        raise ActFailed("the robot has no charge left", ctx.name)
    uxo = w._near("uxo")
    if uxo is None:
        raise ActFailed("there is no UXO near the robot", ctx.name)
    w._line("The robot has a charge.")
    w._line(f"The robot is placing a charge on the UXO {uxo.term}.")
    yield from work(w, ctx, w.spec.place_time)
    if uxo.where != FIELD or distance(r.at, uxo.at) > w.spec.near + TOL:
        raise ActFailed("the UXO is no longer there", ctx.name)
    if r.charges <= 0:
        raise ActFailed("the robot has no charge left", ctx.name)
    r.charges -= 1
    now = w.now
    charge = Charge(uxo.at, uxo, now, now + w.spec.charge_delay)
    if w._duds_owed:
        w._duds_owed -= 1
        charge.dud = True
    w.armed.append(charge)
    w.env.process(explode(w, charge))
    w._percept(PerceptKind.CHARGE_PLACED, rec.charge_placed(charge.at, r.charges, charge.explodes))
    if r.holding is None:
        w._percept(PerceptKind.EMPTY_HANDED, rec.empty_handed("charge", None))
    return Outcome.DONE


def hide(w: World, ctx: Ctx) -> ActProcess:
    """``Hide``: go to the nearest point out of every armed charge's blast radius."""
    w._line("The robot is looking for a safe place. . .")
    target = safe_point(w._robot.at, [c.at for c in w.armed], w.spec.blast_radius, w.bounds)
    if target is None:
        raise ActFailed("there is no safe place in the world", ctx.name)
    if distance(target, w._robot.at) > EPS:
        w._line(f"The robot is going to the point: {fmt_point(target)}. . .")
        yield from travel(w, ctx, target)
    w._line("The robot is at a safe place.")
    w._percept(PerceptKind.SAFE, rec.at(w._robot.at))
    return Outcome.DONE


def recharge(w: World, ctx: Ctx) -> ActProcess:
    """``Recharge-battery``: in a recharge zone, charge to full."""
    if not any(z.role == "recharge" and z.contains(w._robot.at) for z in w.zones):
        raise ActFailed("the robot is not at a recharging station", ctx.name)
    w._line("The robot is recharging the battery.")
    battery = w._battery
    if battery.level < w.spec.battery - TOL:
        ev = battery.when_full()
        w._set_rate(ctx, -w.spec.recharge_rate)
        try:
            yield from wait_for(ctx, ev)
        finally:
            battery.forget_waiter(ev)
        w._set_rate(ctx, 0.0)
    battery.full = True
    battery.drawn = 0.0
    w._percept(PerceptKind.BATTERY_FULL, rec.level(battery.level))
    return Outcome.DONE


def stay_clear(w: World, ctx: Ctx) -> ActProcess:
    """``Stay-clear``: keep still until no charge is armed any more."""
    w._line("The robot is keeping clear of the armed charge.")
    while w.armed:
        ev = w.env.event()
        w._clear_waiters.append(ev)
        yield from wait_for(ctx, ev)
    return Outcome.DONE


__all__ = ["ActProcess", "Ctx", "Failure", "Motion", "Turn", "interrupt", "run"]
