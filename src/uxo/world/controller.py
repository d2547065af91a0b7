"""Controllers with no reasoning: clear the field, or blow up its UXOs, the obvious way.

It is what the agent's knowledge does, written as a plain SimPy process: used by the tests
and by ``bench/world.py`` as the floor against which the agent's reasoning is measured.

For each field zone: go there; repeatedly search it; when a UXO is found, pick it up, take
it to the drop-off zone and drop it there; recharge when the battery is low (a search is
stopped, with ``process.interrupt()``, when the battery goes low during it; a UXO in hand is
dropped off first, as in Appendix A); until the search says the zone is clear.
:func:`blow_up` does the same with charges: search, place a charge, hide, wait for the
explosion.
"""

from __future__ import annotations

from collections.abc import Generator, Sequence
from dataclasses import dataclass, field
from typing import Any

from uxo.world.spec import Zone
from uxo.world.world import Outcome, World

__all__ = ["ClearReport", "blow_up", "clear_field"]


@dataclass
class ClearReport:
    """What :func:`clear_field` did."""

    zones: list[str] = field(default_factory=list)
    uxo_delivered: int = 0
    searches: int = 0
    recharges: int = 0


def _recharge_if_low(world: World, station: Zone | None) -> Generator[Any, Any, bool]:
    """Go and recharge when the battery is low (and there is a station); whether it did."""
    if station is not None and world.is_battery_low:
        yield from world.goto(station.name)
        yield from world.recharge()
        return True
    return False


def _search(
    world: World, zone: Zone, station: Zone | None, low: Any
) -> Generator[Any, Any, tuple[Outcome, Any]]:
    """One search of ``zone``, stopped when the battery goes low meanwhile.

    It is stopped with ``process.interrupt()``. Returns its outcome and the event waiting
    for the next low battery.
    """
    search = world.env.process(world.search(zone.name))
    if station is not None and not world.is_battery_low:
        yield search | low
        if low.triggered:
            low = world.when_battery_low()
            if search.is_alive:
                search.interrupt("battery low")
    outcome = yield search
    return outcome, low


def clear_field(
    world: World, zones: Sequence[str] | None = None
) -> Generator[Any, Any, ClearReport]:
    """A process generator that clears the field zones (by default every zone of role field).

    Needs a drop-off zone; recharges only if there is a recharge zone. An act that fails
    raises :class:`~uxo.world.errors.ActFailed` out of this process.
    """
    fields = ([world.zone(z) for z in zones] if zones is not None
              else [z for z in world.zones if z.role == "field"])
    dropoff = next((z for z in world.zones if z.role == "drop-off"), None)
    if dropoff is None:
        raise ValueError("clear_field needs a drop-off zone")
    station = next((z for z in world.zones if z.role == "recharge"), None)
    report = ClearReport()
    low = world.when_battery_low()
    for zone in fields:
        report.recharges += yield from _recharge_if_low(world, station)
        yield from world.goto(zone.name)
        while True:
            report.recharges += yield from _recharge_if_low(world, station)
            report.searches += 1
            outcome, low = yield from _search(world, zone, station, low)
            if outcome is Outcome.STOPPED:
                continue
            if outcome is Outcome.ZONE_CLEAR:
                break
            yield from world.pick_up()
            yield from world.goto(dropoff.name)
            yield from world.drop()
            report.uxo_delivered += 1
        report.zones.append(zone.name)
    return report


def blow_up(world: World, explosions: list[Any]) -> Generator[Any, Any, int]:
    """The blow-up mission with no reasoning.

    Search, place a charge, hide, recharge when low, wait for the explosion, again until the
    field is clear; then park. ``explosions`` is where it leaves an event for the next
    ``explosion`` percept (the caller's ``on_percept`` succeeds them). Returns the number of
    charges placed.
    """
    env = world.env
    fields = [z for z in world.zones if z.role == "field"]
    station = next((z for z in world.zones if z.role == "recharge"), None)
    parking = next((z for z in world.zones if z.role == "parking"), None)
    placed = 0
    low = world.when_battery_low()
    for zone in fields:
        yield from _recharge_if_low(world, station)
        yield from world.goto(zone.name)
        while True:
            yield from _recharge_if_low(world, station)
            outcome, low = yield from _search(world, zone, station, low)
            if outcome is Outcome.STOPPED:
                continue
            if outcome is Outcome.ZONE_CLEAR:
                break
            boom = env.event()
            explosions.append(boom)
            yield from world.place_charge()
            placed += 1
            yield from world.hide()
            yield from _recharge_if_low(world, station)
            if not boom.triggered:
                yield boom
            if world.spec.charges and placed >= world.spec.charges:
                break
    if parking is not None:
        yield from world.goto(parking.name)
    return placed
