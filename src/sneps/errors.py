"""The one exception root of the engine, and its kinds.

Every error the user can cause carries a location (file, line, column) where one is known,
and formats itself as ``FILE:LINE:COL: error: MESSAGE`` followed by the offending line and
a caret, as compilers do.
"""

from __future__ import annotations

import os


class SnepsError(Exception):
    """The root of every error raised by :mod:`sneps`."""

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        line: int | None = None,
        column: int | None = None,
        source_line: str | None = None,
    ) -> None:
        """An error ``message``, at ``file``, ``line`` and ``column`` when known."""
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        self.source_line = source_line

    def located(self, file: str) -> SnepsError:
        """Set the file name (when the parser did not know it) and return ``self``."""
        if self.file is None:
            self.file = file
        return self

    def format(self) -> str:
        """``FILE:LINE:COL: error: MESSAGE``, then the line and a caret under the column."""
        where = self.file or "<input>"
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        text = f"{where}: error: {self.message}"
        if self.source_line is not None:
            shown, caret = window(self.source_line.rstrip("\n"), self.column)
            text += "\n    " + shown
            if caret is not None:
                text += "\n    " + " " * caret + "^"
        return text

    def __str__(self) -> str:
        """The error as :meth:`format` writes it."""
        return self.format()


WINDOW = 80  # columns of a long source line shown under an error message


def window(line: str, column: int | None, width: int = WINDOW) -> tuple[str, int | None]:
    """The part of ``line`` shown under an error, and the caret's offset in it.

    A line of at most ``width`` characters is shown whole; a longer one as the ``width``
    characters around ``column`` (1-based), with ``...`` where it is cut.
    """
    caret = None if column is None else max(column - 1, 0)
    if len(line) <= width:
        return line, caret
    at = min(caret if caret is not None else 0, len(line))
    start = max(0, min(at - width // 2, len(line) - width))
    end = start + width
    head = "..." if start > 0 else ""
    tail = "..." if end < len(line) else ""
    shown = head + line[start:end] + tail
    return shown, None if caret is None else len(head) + at - start


class SnepslogSyntaxError(SnepsError):
    """A SNePSLOG text that does not parse, or that uses a construct wrongly."""


class InferenceError(SnepsError):
    """A problem met while reasoning (never raised for a contradiction, which is a warning)."""


class ActingError(SnepsError):
    """A problem met while acting: an act with no plan, a primitive act with no body."""


def read_source(path: str | os.PathLike[str]) -> str:
    """The text of a file of knowledge (UTF-8), or a located error saying why it cannot be.

    A directory, a missing or unreadable file and bytes that are not UTF-8 are each said
    as ``FILE: error: ...`` (with ``LINE:COL`` of the first bad byte); a device such as
    ``/dev/null`` is read like any file; a byte-order mark at its start is left out.
    """
    name = os.fspath(path)
    if os.path.isdir(name):
        raise SnepsError("cannot read: is a directory", file=name)
    try:
        with open(name, "rb") as f:
            data = f.read()
    except OSError as exc:
        raise SnepsError(f"cannot read: {(exc.strerror or str(exc)).lower()}", file=name) from None
    try:
        text = data.decode("utf-8")
        # a byte-order mark (what some editors begin a UTF-8 file with) is not text
        return text[1:] if text.startswith("\ufeff") else text
    except UnicodeDecodeError as exc:
        before = data[: exc.start]
        line = before.count(b"\n") + 1
        start = before.rfind(b"\n") + 1
        column = len(data[start : exc.start].decode("utf-8", errors="replace")) + 1
        end = data.find(b"\n", exc.start)
        shown = data[start : end if end >= 0 else len(data)].decode("utf-8", errors="replace")
        raise SnepsError(
            f"not UTF-8 text (byte 0x{data[exc.start]:02x})", file=name, line=line,
            column=column, source_line=shown,
        ) from None


def internal_error(program: str, exc: Exception) -> int:
    """A bug of ``program`` itself (not the user's input), said on stderr in one line.

    With exit status 1, instead of a Python traceback; ``PROGRAM_DEBUG=1`` in the environment raises
    it again, for the traceback.
    """
    import sys

    if os.environ.get(f"{program.upper()}_DEBUG"):
        raise exc
    sys.stderr.write(f"{program}: internal error: {type(exc).__name__}: {exc} "
                     f"(a bug in {program}; {program.upper()}_DEBUG=1 shows where)\n")
    return 1
