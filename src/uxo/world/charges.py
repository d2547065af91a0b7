"""Charges: an armed charge, its explosion and blast, and where the robot is safe from it.

A charge placed on a UXO (:func:`uxo.world.acts.place_charge`) explodes ``charge_delay``
later in a process of its own (:func:`explode`): a dud only says so; a live one destroys
every UXO on the ground within ``blast_radius`` (and one held by a robot caught in it,
whose motors it damages), then BANGs. :func:`safe_point` is where a hide goes;
:func:`endangered` whether a trip would be within a blast radius when the charge goes off.
"""

from __future__ import annotations

import math
from collections.abc import Generator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from uxo.world import records as rec
from uxo.world.geometry import EPS, Point, Rect, along, distance, segment_distance
from uxo.world.records import PerceptKind
from uxo.world.things import DESTROYED, FIELD, WorldObject

if TYPE_CHECKING:
    from uxo.world.world import World

SAFE_MARGIN = 0.5
"""Metres beyond the blast radius where hiding ends."""


@dataclass(slots=True, eq=False)
class Charge:
    """An armed charge: placed on a UXO at ``at``, exploding at ``explodes``."""

    at: Point
    uxo: WorldObject
    placed: float
    explodes: float
    dud: bool = False


def explode(w: World, c: Charge) -> Generator[Any, Any, None]:
    """The process of an armed charge: it goes off (or not) after the robot's charge delay."""
    spec = w.spec
    yield w.env.timeout(spec.charge_delay)
    w.armed.remove(c)
    w._catch_up()
    if c.dud:
        w._line("The charge did not go off.")
        if c.uxo.where == FIELD and c.uxo.examined:
            c.uxo.examined = False
            w._pending[c.uxo.id] = c.uxo
        w._percept(PerceptKind.DUD_CHARGE, rec.at(c.at))
        blast_over(w)
        return
    w.exploding += 1
    w._line("!!BANG!!")
    destroyed = _blast(w, c)
    blast_over(w)
    for _ in range(spec.bang_count):
        yield w.env.timeout(spec.bang_interval)
        w._line("BANG!")
    if spec.explosion_sense_delay > 0:
        yield w.env.timeout(spec.explosion_sense_delay)
    w.exploding -= 1
    w._percept(PerceptKind.EXPLOSION, rec.explosion(c.at, destroyed))


def _blast(w: World, c: Charge) -> int:
    """Destroy what the blast of ``c`` reaches; how many UXOs it destroyed."""
    radius = w.spec.blast_radius
    destroyed = 0
    # by increasing id, as the scan of w.objects did (though no line or percept comes out
    # of this loop: its order is not seen)
    for o in w._on_ground.around(c.at, radius):
        if o.kind == "uxo" and o.where == FIELD and distance(o.at, c.at) <= radius:
            o.where = DESTROYED
            w._pending.pop(o.id, None)
            w._on_ground.pop(o.id, None)
            destroyed += 1
    r = w._robot
    if distance(r.at, c.at) <= radius:
        held = r.holding
        if held is not None and held.kind == "uxo":
            held.where = DESTROYED
            r.holding = None
            destroyed += 1
            w._percept(PerceptKind.EMPTY_HANDED, rec.empty_handed("destroyed", None))
        w._percept(PerceptKind.CAUGHT_IN_BLAST, rec.at(r.at))
        w._motor_fault("the robot was caught in the blast")
    return destroyed


def blast_over(w: World) -> None:
    """No charge is armed any more: what stayed clear of the blast may go on."""
    if not w.armed:
        waiters, w._clear_waiters = w._clear_waiters, []
        for ev in waiters:
            if not ev.triggered:
                ev.succeed()


def safe_point(here: Point, charges: Sequence[Point], radius: float, bounds: Rect) -> Point | None:
    """The nearest point of ``bounds`` to ``here`` out of the blast radius of every charge."""
    if all(distance(here, c) > radius for c in charges):
        return here
    best: Point | None = None
    bd = math.inf
    for p in _candidates(here, charges, radius + SAFE_MARGIN, bounds):
        if not bounds.contains(p):
            continue
        p = bounds.clamp(p)
        if all(distance(p, c) > radius for c in charges):
            d = distance(here, p)
            if d < bd:
                best, bd = p, d
    return best


def _candidates(here: Point, charges: Sequence[Point], ring: float, b: Rect) -> list[Point]:
    """Where a safe point may be.

    On each charge's ring: towards ``here``, every 5 degrees, and where it meets the world's
    edges; and the world's corners.
    """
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
    return candidates


def endangered(
    here: Point, target: Point, armed: Sequence[Charge], now: float, *,
    radius: float, speed: float, turn_rate: float,
) -> bool:
    """Would a trip from ``here`` to ``target`` be within a blast radius when a charge goes off?

    The robot knows when its charges go off (not whether one is a dud); where it will be
    then lies between where it would be with a half turn first and with none. False when it
    is within a blast radius already: moving cannot make that worse.
    """
    if any(distance(here, c.at) <= radius for c in armed):
        return False
    length = distance(here, target)
    lag = 180.0 / turn_rate if turn_rate > 0 else 0.0
    for c in armed:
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
