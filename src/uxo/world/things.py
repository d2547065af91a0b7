"""The things of the world: where objects can be, the objects, the robot, and act outcomes."""

from __future__ import annotations

import enum
from dataclasses import dataclass

from uxo.world.geometry import Point

FIELD = "field"
GRIPPER = "gripper"
DROP_OFF = "drop-off"
DESTROYED = "destroyed"
PLACES = (FIELD, GRIPPER, DROP_OFF, DESTROYED)
"""Where an object can be: on the ground and not disposed of (``field``, whatever zone it
lies in: a UXO left in the parking zone is still to be dealt with), in the gripper, disposed
of in a drop-off zone (dropped there, or lying there from the start outside every field),
or destroyed by a charge."""

TOL = 1e-6
"""The tolerance of the world's comparisons of levels and distances."""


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
