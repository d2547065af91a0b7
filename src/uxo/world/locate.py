"""Where things are in a scenario's TOML text: the line and column of each key.

``tomllib`` gives positions only for its syntax errors; :class:`Locator` scans the text for
the rest, so that every error and warning of a scenario can be shown at its line.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Mapping

from uxo.world.spec import KeyPath


def position(text: str, index: int) -> tuple[int, int]:
    """The line and column (from 1) of ``text[index]``."""
    bol = text.rfind("\n", 0, index) + 1
    return text.count("\n", 0, index) + 1, index - bol + 1


def int_digits() -> int:
    """Python's limit on the digits of an integer read from text (4300 by default)."""
    return sys.get_int_max_str_digits() or 4300


def long_integer(text: str) -> tuple[int, int]:
    """Where the first run of more digits than Python reads as an integer is.

    Strings and comments are not told apart: such a run is rare anywhere. Line 1, column 1
    if none.
    """
    m = re.search(rf"(?<![\w.])[+-]?\d(?:_?\d){{{int_digits()},}}", text)
    return position(text, m.start()) if m else (1, 1)


def deepest(text: str) -> tuple[int, int]:
    """Where brackets (``[`` and ``{``, outside strings and comments) are nested deepest."""
    depth = best = 0
    where = 0
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == "#":
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith(('"""', "'''"), i):
            j = text.find(text[i : i + 3], i + 3)
            i = n if j < 0 else j + 3
        elif c == '"':
            i += 1
            while i < n and text[i] not in '"\n':
                i += 2 if text[i] == "\\" else 1
            i += 1
        elif c == "'":
            j = text.find("'", i + 1)
            i = n if j < 0 else j + 1
        else:
            if c in "[{":
                depth += 1
                if depth > best:
                    best, where = depth, i
            elif c in "]}":
                depth = max(depth - 1, 0)
            i += 1
    return position(text, where)


class Locator:
    """Maps key paths such as ``("zones", 2, "area")`` to the (line, column) where they are.

    A small scanner of the TOML text: it follows table headers (counting ``[[array]]``
    tables), strings (multi-line ones too) and brackets, and records each ``key =`` that
    starts a line. Keys inside inline tables fall back to the line of the enclosing key.
    """

    def __init__(self, text: str) -> None:
        self.lines = text.splitlines()
        self.where: dict[KeyPath, tuple[int, int]] = {}
        self.value_col: dict[KeyPath, int] = {}
        counts: dict[tuple[str, ...], int] = {}
        table: KeyPath = ()
        depth = 0
        in_ml: str | None = None
        for lineno, raw in enumerate(self.lines, start=1):
            if in_ml is None and depth == 0:
                stripped = raw.lstrip()
                col = len(raw) - len(stripped) + 1
                if stripped.startswith("[["):
                    names = _split_key(stripped[2:].split("]]", 1)[0])
                    key = tuple(names)
                    counts[key] = counts.get(key, -1) + 1
                    table = (*key, counts[key])
                    self.where.setdefault(table, (lineno, col))
                    self.where.setdefault(key, (lineno, col))
                    continue
                if stripped.startswith("["):
                    names = _split_key(stripped[1:].split("]", 1)[0])
                    table = tuple(names)
                    self.where.setdefault(table, (lineno, col))
                    continue
                m = re.match(
                    r"((?:[A-Za-z0-9_-]+|\"[^\"]*\"|'[^']*')(?:\s*\.\s*(?:[A-Za-z0-9_-]+|\"[^\"]*\"|'[^']*'))*)\s*=",
                    stripped,
                )
                if m:
                    path = (*table, *_split_key(m.group(1)))
                    self.where.setdefault(path, (lineno, col))
                    rest = stripped[m.end():]
                    self.value_col.setdefault(path, col + m.end() + len(rest) - len(rest.lstrip()))
                    depth, in_ml = _scan(rest, depth, in_ml)
                    continue
            depth, in_ml = _scan(raw, depth, in_ml)

    @property
    def lines_by_key(self) -> dict[KeyPath, int]:
        """The line of each key and table header found."""
        return {path: line for path, (line, _col) in self.where.items()}

    def find(self, path: KeyPath, value: bool = False
             ) -> tuple[int | None, int | None, str | None]:
        """The line, column and text of ``path``, or of its nearest enclosing key or table.

        The column of its value if ``value``.
        """
        for k in range(len(path), 0, -1):
            hit = self.where.get(path[:k])
            if hit is not None:
                line, col = hit
                if value and k == len(path):
                    col = self.value_col.get(path, col)
                return line, col, self.lines[line - 1]
        # ``robot.start = ...`` at the top level: the first key under ``path``
        under = [
            hit for p, hit in self.where.items() if len(p) > len(path) and p[: len(path)] == path
        ]
        if path and under:
            line, col = min(under)
            return line, col, self.lines[line - 1]
        return None, None, None


def _split_key(text: str) -> list[str]:
    parts = []
    for m in re.finditer(r"\"([^\"]*)\"|'([^']*)'|([^.\s\"']+)", text):
        parts.append(next(g for g in m.groups() if g is not None))
    return parts


def _scan(text: str, depth: int, in_ml: str | None) -> tuple[int, str | None]:
    """Follow brackets and multi-line strings through ``text``; comments end the line."""
    i, n = 0, len(text)
    while i < n:
        if in_ml is not None:
            j = text.find(in_ml, i)
            if j < 0:
                return depth, in_ml
            i, in_ml = j + 3, None
            continue
        c = text[i]
        if c == "#":
            break
        if text.startswith('"""', i) or text.startswith("'''", i):
            in_ml = text[i : i + 3]
            i += 3
            continue
        if c == '"':
            i += 1
            while i < n and text[i] != '"':
                i += 2 if text[i] == "\\" else 1
            i += 1
            continue
        if c == "'":
            j = text.find("'", i + 1)
            i = n if j < 0 else j + 1
            continue
        if c in "[{":
            depth += 1
        elif c in "]}":
            depth = max(depth - 1, 0)
        i += 1
    return depth, in_ml


def line_of(lines: Mapping[KeyPath, int], path: KeyPath) -> int | None:
    """The line of ``path`` in a map made by :attr:`Locator.lines_by_key`.

    Or the line of its nearest enclosing key, or of the first key under it (as
    :meth:`Locator.find`).
    """
    for k in range(len(path), 0, -1):
        hit = lines.get(path[:k])
        if hit is not None:
            return hit
    under = [line for p, line in lines.items() if len(p) > len(path) and p[: len(path)] == path]
    return min(under) if path and under else None
