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

import unicodedata

from sneps.errors import SnepsError


class ScenarioError(SnepsError):
    """A scenario file that cannot be loaded: bad TOML, a missing or unknown key, a bad value."""


class ActFailed(Exception):
    """A primitive act of the robot could not be done; ``reason`` says why, in English.

    ``act`` is the act's name as the paper writes it (``Goto(Z4)``, ``Pick-up``...).
    """

    def __init__(self, reason: str, act: str | None = None) -> None:
        """The act ``act`` (if any) failed for ``reason``; the message names both."""
        super().__init__(reason if act is None else f"{act}: {reason}")
        self.reason = reason
        self.act = act


# The invisible characters that reorder the text after them on a terminal.
_BIDI = frozenset("\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069")


def printable(text: str, keep: str = "") -> str:
    r"""``text`` with its control characters written as escapes (``\x1b``, ``\x07``...).

    Text from a user or a scenario echoed to a terminal (the transcript, warnings, errors) then
    cannot clear the screen, set the title or reorder what follows (``\u202e``...); characters
    in ``keep`` (say ``"\n\t"``) are left as they are. Normal text is returned unchanged.
    """
    if text.isprintable() and not keep:
        return text
    out: list[str] = []
    for c in text:
        if c in keep or c.isprintable() or c == " ":
            out.append(c)
        elif unicodedata.category(c) in ("Cc", "Zl", "Zp") or c in _BIDI:
            code = ord(c)
            out.append(f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000
                       else f"\\U{code:08x}")
        else:
            out.append(c)
    return "".join(out)
