"""Where an agent's records and transcript go: JSON Lines, and the transcript's two voices.

An :class:`~sneps.agent.Agent` sends every record of its event log (``docs/records.md``)
to one :data:`Sink`, and every line of its transcript to one :data:`Line`.
:class:`JsonLines` writes the records one JSON object a line; :func:`transcript` prints
the lines as the paper does (:func:`voiced`).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import IO, Any

__all__ = ["JsonLines", "Line", "Sink", "silent", "transcript", "voiced"]

Line = Callable[[str, str], None]
"""Receives ``(kind, text)`` of the transcript: kind ``input``, ``agent``, ``world`` or
``warning``."""

Sink = Callable[[dict[str, Any]], None]
"""Receives each record of the event log (a dict with ``t`` and ``type`` first)."""


def silent(kind: str, text: str) -> None:
    """The :data:`Line` of an agent with no transcript: it prints nothing.

    An agent whose line is this one does not call it at all.
    """


class JsonLines:
    """A :data:`Sink` writing each record as one line of JSON to ``stream``."""

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream

    def __call__(self, record: dict[str, Any]) -> None:
        """Write ``record`` as one JSON object on a line."""
        self.stream.write(json.dumps(record) + "\n")


def voiced(kind: str, text: str) -> str:
    """A line of the transcript as it is printed, in the paper's two voices.

    The agent's reports (``agent``) plain, the world's lines between asterisks
    (``**...**``), the user's input after the prompt (``: ...``), warnings as ``warning:
    ...``.
    """
    if kind == "world":
        return f"**{text}**"
    if kind == "input":
        return f": {text}"
    if kind == "warning":
        return f"warning: {text}"
    return text


def transcript(out: IO[str]) -> Line:
    """A :data:`Line` printing the transcript to ``out``, each line :func:`voiced`."""

    def line(kind: str, text: str) -> None:
        out.write(voiced(kind, text) + "\n")

    return line
