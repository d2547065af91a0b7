"""The ASCII world: the sensori-actuator level of the UXO agent, simulated on SimPy.

- :mod:`uxo.world.spec`: the scenario's frozen dataclasses; :mod:`uxo.world.load` reads a
  scenario file into them, :mod:`uxo.world.checks` checks them (:mod:`uxo.scenario` adds what
  the agent's side checks: ``load_scenario`` and the others are re-exported from there);
- :mod:`uxo.world.world`: :class:`World`, its state and its primitive acts as processes;
- :mod:`uxo.world.map`: a live picture of the world (rich);
- :mod:`uxo.world.scripted`: a controller with no reasoning, for tests and the benchmark;
- :mod:`uxo.world.generate`: random scenarios (a field of many objects).
"""

from typing import TYPE_CHECKING, Any

from uxo.world.errors import ActFailed, ScenarioError
from uxo.world.load import builtin_scenario_path
from uxo.world.spec import (
    ACT_NAMES,
    FAULT_KINDS,
    ROLES,
    Fault,
    ObjectSpec,
    RobotSpec,
    Scenario,
    Zone,
)
from uxo.world.world import (
    DESTROYED,
    DROP_OFF,
    FIELD,
    GRIPPER,
    PLACES,
    Charge,
    Outcome,
    Robot,
    RobotView,
    World,
    WorldObject,
)

__all__ = [
    "ACT_NAMES",
    "DESTROYED",
    "DROP_OFF",
    "FAULT_KINDS",
    "FIELD",
    "GRIPPER",
    "PLACES",
    "ROLES",
    "ActFailed",
    "Charge",
    "Fault",
    "ObjectSpec",
    "Outcome",
    "Robot",
    "RobotSpec",
    "RobotView",
    "Scenario",
    "ScenarioError",
    "World",
    "WorldObject",
    "Zone",
    "builtin_scenario",
    "builtin_scenario_path",
    "load_scenario",
    "parse_scenario",
]

if TYPE_CHECKING:
    from uxo.scenario import builtin_scenario, load_scenario, parse_scenario

_LOADERS = ("builtin_scenario", "load_scenario", "parse_scenario")


def __getattr__(name: str) -> Any:
    """The loaders, which check what the agent needs too, come from :mod:`uxo.scenario`.

    Imported when first asked for: it imports this package.
    """
    if name in _LOADERS:
        import uxo.scenario

        return getattr(uxo.scenario, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
