"""Random scenarios: a square field strewn with objects, for the benchmark and for tests.

The map is the Appendix A one, scaled: the field ``F`` is ``size`` metres square north of
``y = 5``; south of it lie the drop-off zone ``D`` (west), the parking ``P`` (middle) and
the recharging station ``R`` (east). Objects are placed uniformly in the field with
``random.Random(seed)``: the same arguments give the same scenario.
"""

from __future__ import annotations

import random

from uxo.world.checks import COORD_LIMIT, MAX_OBJECTS
from uxo.world.geometry import Rect
from uxo.world.spec import ObjectSpec, RobotSpec, Scenario, Zone


def generate_field(
    n_objects: int,
    seed: int = 1,
    uxo_fraction: float = 0.3,
    size: float = 500.0,
    robot: RobotSpec | None = None,
) -> Scenario:
    """A scenario with ``n_objects`` objects, within the bounds a scenario file may ask.

    About ``uxo_fraction`` of them UXOs. ``ValueError`` past them.
    """
    if not 0 <= n_objects <= MAX_OBJECTS:
        raise ValueError(f"n_objects must be from 0 to {MAX_OBJECTS}, not {n_objects}")
    if not 100.0 <= size <= COORD_LIMIT - 5.0:
        raise ValueError(f"size must be from 100 to {COORD_LIMIT - 5.0:g} metres, not {size!r}")
    rng = random.Random(seed)
    field = Rect(0.0, 5.0, size, size + 5.0)
    zones = (
        Zone("F", "field", field),
        Zone("D", "drop-off", Rect(0.0, -25.0, 25.0, 0.0)),
        Zone("P", "parking", Rect(40.0, -25.0, size - 40.0, 0.0)),
        Zone("R", "recharge", Rect(size - 25.0, -25.0, size, 0.0)),
    )
    objects = tuple(
        ObjectSpec(
            "uxo" if rng.random() < uxo_fraction else "clutter",
            (round(rng.uniform(field.x0, field.x1), 4), round(rng.uniform(field.y0, field.y1), 4)),
        )
        for _ in range(n_objects)
    )
    if robot is None:
        robot = RobotSpec(
            start=(size / 2, -12.5),
            speed=2.0,
            turn_rate=180.0,
            battery=100.0,
            battery_low=30.0,
            drain_per_metre=0.01,
            drain_per_second=0.005,
            recharge_rate=5.0,
        )
    return Scenario(f"generated-{n_objects}-{seed}", robot, zones, objects, seed=seed)
