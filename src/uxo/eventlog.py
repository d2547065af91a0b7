"""The event log of a ``uxo`` run.

Written to a temporary file renamed into place at the end, its partial records kept as
``FILE.partial`` when the run is cut short, ``-`` for standard output, and never a path that
is an input of the same run.
"""

from __future__ import annotations

import contextlib
import os
import sys
from typing import IO

from uxo.world.errors import printable

__all__ = ["EventLog", "open_log", "same_file"]


def _stderr(text: str) -> None:
    """Write a line (or lines) to standard error, control characters escaped."""
    sys.stderr.write(printable(text, keep="\n\t") + "\n")


class EventLog:
    """The event log file.

    A failed write (the disk is full...) must not disturb the run (an exception raised in the
    world's processes would be taken for an act's failure): it is remembered in ``error``, later
    records are dropped, and the command reports it at the end.
    """

    def __init__(self, name: str, stream: IO[str], temp: str | None = None,
                 target: str | None = None) -> None:
        self.name = name
        self.stream = stream
        self.temp = temp  # the file written, renamed to ``target`` at the end (None: ``name``)
        self.target = name if target is None else target  # ``name``, its links followed
        self.error: str | None = None

    def _failed(self, err: OSError) -> None:
        if self.error is None:
            self.error = f"{self.name}: error: cannot write: {err.strerror or err}"

    def write(self, text: str) -> int:
        """Write ``text``, unless writing failed before; returns its length."""
        if self.error is None:
            try:
                self.stream.write(text)
            except OSError as err:
                self._failed(err)
        return len(text)

    def flush(self) -> None:
        """Flush the stream, unless writing failed before."""
        if self.error is None:
            try:
                self.stream.flush()
            except OSError as err:
                self._failed(err)

    def close(self) -> None:
        """Close the stream (only flush it when it is standard output)."""
        try:
            if self.stream is sys.stdout:
                self.stream.flush()
            else:
                self.stream.close()
        except OSError as err:
            self._failed(err)

    def commit(self) -> None:
        """The run is over: the whole log takes the place of the target."""
        self.close()
        if self.temp is not None and self.error is None:
            try:
                os.replace(self.temp, self.target)
            except OSError as err:
                self._failed(err)
            else:
                self.temp = None
        if self.error is not None:
            self.keep_partial("the log could not be written whole")

    def discard(self) -> None:
        """Nothing was run (the knowledge was refused): the target is left as it was."""
        self.close()
        if self.temp is not None:
            with contextlib.suppress(OSError):
                os.unlink(self.temp)
            self.temp = None

    def keep_partial(self, why: str) -> None:
        """The run was cut short: keep the log so far as ``NAME.partial`` beside the target.

        The target is left as it was; this is said on standard error.
        """
        self.close()
        if self.temp is None:
            return
        partial = f"{self.name}.partial"
        try:
            os.replace(self.temp, partial)
        except OSError:
            partial = self.temp
        self.temp = None
        _stderr(f"uxo: {why}: the event log so far is kept in {partial}; {self.name} is left as "
                f"it was")


def same_file(a: str, b: str) -> bool:
    """Whether the paths ``a`` and ``b`` name the same file.

    The same resolved path, or the same file through a hard or symbolic link.
    """
    try:
        if os.path.samefile(a, b):
            return True
    except OSError:
        pass
    return os.path.realpath(a) == os.path.realpath(b)


def open_log(name: str) -> EventLog:
    """The event log of ``--events NAME``.

    Standard output for ``-``; a file that is not a regular one (``/dev/null``, a pipe) written in
    place; else a temporary file beside NAME, renamed to NAME when the run ends
    (:meth:`EventLog.commit`).
    """
    if name == "-":
        return EventLog("<stdout>", sys.stdout)
    if os.path.isdir(name):
        raise OSError(21, "is a directory")
    if os.path.exists(name) and not os.path.isfile(name):
        return EventLog(name, open(name, "w", encoding="utf-8"))
    target = os.path.realpath(name)  # a symbolic link stays one: the file it names is replaced
    folder = os.path.dirname(target) or "."
    base = os.path.basename(target)
    try:
        mode = os.stat(name).st_mode & 0o777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    for n in range(1000):
        temp = os.path.join(folder, f".{base}.{os.getpid()}.{n}.tmp")
        try:
            fd = os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, mode)
        except FileExistsError:
            continue
        return EventLog(name, os.fdopen(fd, "w", encoding="utf-8"), temp=temp, target=target)
    raise OSError(17, "cannot make a temporary file beside it")
