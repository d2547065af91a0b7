"""The two ways the world says no: a scenario it refuses, and an act that fails.

- :class:`ScenarioError` is a user's mistake in a scenario file. It is a
  :class:`sneps.errors.SnepsError`, so it carries the file, line and column, and
  ``format()`` gives ``FILE:LINE:COL: error: MESSAGE`` (then the line and a caret).
- :class:`ActFailed` is not a mistake but an event of the simulation: a primitive act could
  not be done (the motor needs service, no charge is left, nothing is near to pick up, the
  battery is flat...). It is raised out of the act's SimPy process, so whoever waits on the
  process (``yield proc``, or a callback on it) gets it.
"""

from __future__ import annotations

from sneps.errors import SnepsError


class ScenarioError(SnepsError):
    """A scenario file that cannot be loaded: bad TOML, a missing or unknown key, a bad value."""


class ActFailed(Exception):
    """A primitive act of the robot could not be done; ``reason`` says why, in English.

    ``act`` is the act's name as the paper writes it (``Goto(Z4)``, ``Pick-up``...).
    """

    def __init__(self, reason: str, act: str | None = None) -> None:
        super().__init__(reason if act is None else f"{act}: {reason}")
        self.reason = reason
        self.act = act
