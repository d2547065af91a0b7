"""A command's task and its time: what the agent was told to do, and how it went.

:class:`Task` is a command given to an :class:`~sneps.agent.Agent` and its status;
:func:`timed` splits a command of a run into its ``@T`` time and its text; :data:`MAX_TIME`
is the simulated time after which a run is cut short. Importable from :mod:`sneps.agent`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .terms import Term

__all__ = ["MAX_TIME", "Task", "timed"]

MAX_TIME = 500_000.0
"""Simulated seconds after which a run is cut short (``incomplete``)."""


def timed(command: str) -> tuple[float | None, str]:
    """``"@530 Why are you going to Z3?"`` is ``(530.0, "Why are you going to Z3?")``.

    A command with no ``@T`` prefix is ``(None, command)``.
    """
    text = command.strip()
    if text.startswith("@"):
        head, _, rest = text[1:].partition(" ")
        try:
            return float(head), rest.strip()
        except ValueError:
            pass
    return None, text


@dataclass
class Task:
    """A command given to the agent, and how its task went.

    ``status``: ``open`` (under way), ``done`` (its act succeeded), ``failed`` (its act
    failed: the run is ``incomplete``), ``aborted`` (given up: by "Stop.", or by reasoning,
    ``Holds(abandon(...), NOW)``).
    """

    number: int
    act: Term
    text: str
    status: str = "open"
