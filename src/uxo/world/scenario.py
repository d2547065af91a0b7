"""The old home of scenarios, kept so that its imports still work: import from the new ones.

The dataclasses are in :mod:`uxo.world.spec`, reading a file in :mod:`uxo.world.load`, the
checks and bounds in :mod:`uxo.world.checks`, and what a scenario says to the agent (timed
commands, knowledge, warnings, the loader with all of it checked) in :mod:`uxo.scenario`.
"""

from uxo.scenario import (
    builtin_scenario,
    load_scenario,
    parse_scenario,
    timed,
    timed_command_error,
    validate,
)
from uxo.world.checks import (
    COORD_LIMIT,
    MAX_COMMAND_LENGTH,
    MAX_COMMANDS,
    MAX_FAULTS,
    MAX_NAME_LENGTH,
    MAX_NTH,
    MAX_OBJECTS,
    MAX_ZONES,
    RUN_TIME_LIMIT,
    TIME_LIMIT,
)
from uxo.world.load import builtin_scenario_path
from uxo.world.spec import (
    ACT_NAMES,
    FAULT_KINDS,
    KINDS,
    ROLES,
    SEARCH_ORDERS,
    Fault,
    KeyPath,
    ObjectSpec,
    RobotSpec,
    Scenario,
    Zone,
)

__all__ = [
    "ACT_NAMES",
    "COORD_LIMIT",
    "FAULT_KINDS",
    "KINDS",
    "MAX_COMMANDS",
    "MAX_COMMAND_LENGTH",
    "MAX_FAULTS",
    "MAX_NAME_LENGTH",
    "MAX_NTH",
    "MAX_OBJECTS",
    "MAX_ZONES",
    "ROLES",
    "RUN_TIME_LIMIT",
    "SEARCH_ORDERS",
    "TIME_LIMIT",
    "Fault",
    "KeyPath",
    "ObjectSpec",
    "RobotSpec",
    "Scenario",
    "Zone",
    "builtin_scenario",
    "builtin_scenario_path",
    "load_scenario",
    "parse_scenario",
    "timed",
    "timed_command_error",
    "validate",
]
