"""What a session reports: the :class:`Record` of CONTRACT section 2, and its sink."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Emit", "Record"]


@dataclass
class Record:
    """One thing the session reports.

    ``type`` is ``answer``, ``say``, ``warning``, ``listing``, ``trace``, ``asserted``,
    ``derived``, ``message``, ``contradiction`` or ``culprit`` (docs/records.md); the other
    fields are filled as the type needs.
    """

    type: str
    line: int | None = None
    file: str | None = None
    query: str | None = None
    answers: list[str] | None = None
    text: str | None = None
    message: str | None = None
    wffs: list[str] | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    lines: list[str] | None = None  # issue 15: as printed (wff names, supports); not JSON

    def to_json(self, with_file: bool) -> dict[str, Any]:
        """The JSON object of CONTRACT section 2 (``file`` only when asked for)."""
        out: dict[str, Any] = {"type": self.type}
        if self.line is not None:
            out["line"] = self.line
        if with_file and self.file is not None:
            out["file"] = self.file
        keys: tuple[str, ...] = (
            () if self.type == "decision" else ("query", "answers", "text", "message", "wffs")
        )
        for key in keys:
            value = getattr(self, key)
            if value is not None:
                out[key] = value
        out.update(self.extra)
        return out


Emit = Callable[[Record], None]
