"""A controller with no reasoning: clear the field the obvious way.

It is what the agent's knowledge does, written as a plain SimPy process: used by the tests
and by ``bench/world.py`` as the floor against which the agent's reasoning is measured.

For each field zone: go there; repeatedly search it; when a UXO is found, pick it up, take
it to the drop-off zone and drop it there; recharge when the battery is low (a search is
stopped, with ``process.interrupt()``, when the battery goes low during it; a UXO in hand is
dropped off first, as in Appendix A); until the search says the zone is clear.
"""

from __future__ import annotations

from collections.abc import Generator, Sequence
from dataclasses import dataclass, field
from typing import Any

from uxo.world.world import Outcome, World


@dataclass
class ClearReport:
    """What :func:`clear_field` did."""

    zones: list[str] = field(default_factory=list)
    uxo_delivered: int = 0
    searches: int = 0
    recharges: int = 0


def clear_field(
    world: World, zones: Sequence[str] | None = None
) -> Generator[Any, Any, ClearReport]:
    """A process generator that clears the field zones (by default every zone of role field).

    Needs a drop-off zone; recharges only if there is a recharge zone. An act that fails
    raises :class:`~uxo.world.errors.ActFailed` out of this process.
    """
    env = world.env
    fields = ([world.zone(z) for z in zones] if zones is not None
              else [z for z in world.zones if z.role == "field"])
    dropoff = next((z for z in world.zones if z.role == "drop-off"), None)
    if dropoff is None:
        raise ValueError("clear_field needs a drop-off zone")
    station = next((z for z in world.zones if z.role == "recharge"), None)
    report = ClearReport()

    def recharge_if_low() -> Generator[Any, Any, None]:
        if station is not None and world.is_battery_low:
            yield from world.goto(station.name)
            yield from world.recharge()
            report.recharges += 1

    low = world.when_battery_low()
    for zone in fields:
        yield from recharge_if_low()
        yield from world.goto(zone.name)
        while True:
            yield from recharge_if_low()
            report.searches += 1
            search = env.process(world.search(zone.name))
            if station is not None and not world.is_battery_low:
                yield search | low
                if low.triggered:
                    low = world.when_battery_low()
                    if search.is_alive:
                        search.interrupt("battery low")
            outcome = yield search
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
