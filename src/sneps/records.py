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

__all__ = ["Heard", "JsonLines", "Line", "Sink", "heard", "silent", "transcript", "voiced"]

Line = Callable[[str, str], None]
"""Receives ``(kind, text)`` of the transcript: kind ``input``, ``agent``, ``world`` or
``warning``."""

Sink = Callable[[dict[str, Any]], None]
"""Receives each record of the event log (a dict with ``t`` and ``type`` first)."""


class Heard:
    """A record callable that also says which records would be heard now.

    A body is bound with one (``bind(executive, record)``): before it builds a record of
    type ``t`` (a ``percept`` record: a dict and a rendered proposition, for each percept)
    it may ask ``record.hears(t)``, and build none when it is not heard. Asked at each
    record: a sink set after the body was bound hears the rest of the run.
    """

    __slots__ = ("hears", "record")

    def __init__(self, record: Callable[[dict[str, Any]], None],
                 hears: Callable[[str], bool]) -> None:
        self.record = record
        self.hears = hears

    def __call__(self, r: dict[str, Any]) -> None:
        """Pass the record on."""
        self.record(r)


def heard(record: Callable[[dict[str, Any]], None] | None, kind: str) -> bool:
    """Would a record of type ``kind`` given to ``record`` be heard?

    True unless ``record`` is a :class:`Heard` that says no (or there is no ``record``).
    """
    if record is None:
        return False
    hears = getattr(record, "hears", None)
    return hears is None or bool(hears(kind))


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
