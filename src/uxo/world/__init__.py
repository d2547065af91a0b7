"""The ASCII world: the sensori-actuator level of the UXO agent, simulated on SimPy.

- :mod:`uxo.world.scenario`: scenario files (TOML) -> frozen dataclasses, with validation;
- :mod:`uxo.world.world`: :class:`World`, its state and its primitive acts as processes;
- :mod:`uxo.world.map`: a live picture of the world (rich);
- :mod:`uxo.world.scripted`: a controller with no reasoning, for tests and the benchmark;
- :mod:`uxo.world.generate`: random scenarios (a field of many objects).
"""

from uxo.world.errors import ActFailed, ScenarioError
from uxo.world.scenario import (
    ACT_NAMES,
    FAULT_KINDS,
    ROLES,
    Fault,
    ObjectSpec,
    RobotSpec,
    Scenario,
    Zone,
    builtin_scenario,
    builtin_scenario_path,
    load_scenario,
    parse_scenario,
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
