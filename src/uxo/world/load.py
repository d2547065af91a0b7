"""Reading a scenario file: TOML to the frozen dataclasses, checked, errors at their line.

:func:`read_scenario` reads the text and :class:`_Reader` its keys and types; the values
are checked by :mod:`uxo.world.checks` as they are read, in the order of the format. The
file format and its bounds are in ``docs/scenarios.md``; the public loader, which adds the
agent's checks (:mod:`uxo.scenario`), is :func:`uxo.scenario.load_scenario`.
"""

from __future__ import annotations

import math
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import fields
from pathlib import Path
from typing import Any

from uxo.world.checks import (
    MAX_COMMANDS,
    MAX_FAULTS,
    MAX_OBJECTS,
    MAX_ZONES,
    Vetting,
    check_after,
    check_area,
    check_commands,
    check_coordinate,
    check_count,
    check_fault_kind,
    check_fault_time,
    check_nth,
    check_object_kind,
    check_object_place,
    check_on,
    check_robot,
    check_robot_value,
    check_role,
    check_zone_name,
    short,
)
from uxo.world.errors import ScenarioError
from uxo.world.geometry import Point, Rect
from uxo.world.locate import Locator, deepest, int_digits, long_integer
from uxo.world.spec import Fault, KeyPath, ObjectSpec, RobotSpec, Scenario, Zone

_ROBOT_FIELDS = {f.name: f for f in fields(RobotSpec)}
ROBOT_INTS = {"charges", "bang_count"}


def type_name(v: object) -> str:
    """How a TOML value's type is named in an error: "an integer", "a table", ..."""
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, int):
        return "an integer"
    if isinstance(v, float):
        return "a float"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "an array"
    if isinstance(v, dict):
        return "a table"
    return "a date or time"


def is_number(v: object) -> bool:
    """Whether a TOML value is a number (an integer or a float, not a boolean)."""
    return isinstance(v, int | float) and not isinstance(v, bool)


# --------------------------------------------------------------------------------------
# Reading a file


def read_scenario_file(path: str | Path, vet: Vetting | None = None) -> Scenario:
    """Read and validate a scenario file; raise :class:`ScenarioError` if it is malformed."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise ScenarioError(f"cannot read the scenario: {e.strerror or e}", file=str(p)) from e
    except UnicodeDecodeError as e:
        raise _not_utf8(p, e) from e
    return read_scenario(text, file=str(p), default_name=p.stem, vet=vet)


def builtin_scenario_path(name: str) -> Path:
    """The path of a scenario shipped in :mod:`uxo.scenarios` (``"appendix-a-gather"``...)."""
    return Path(__file__).resolve().parent.parent / "scenarios" / f"{name}.toml"


_TOML_WHERE = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")


def read_scenario(text: str, file: str = "<scenario>", default_name: str = "scenario",
                  vet: Vetting | None = None) -> Scenario:
    """Validate TOML text as a scenario; raise :class:`ScenarioError` with file and line."""
    lines = text.splitlines()
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        message = str(e)
        m = _TOML_WHERE.search(message)
        line = col = None
        if m:
            line, col = int(m.group(1)), int(m.group(2))
            message = message[: m.start()]
        message = re.sub(r"\s*\(at end of document\)\s*$", "", message)
        if line is None:
            line = max(len(lines), 1)
        src = lines[line - 1] if 0 < line <= len(lines) else None
        raise ScenarioError(
            f"not valid TOML: {message}", file=file, line=line, column=col, source_line=src
        ) from None
    except RecursionError:
        line, col = deepest(text)
        raise ScenarioError(
            "an array or inline table is nested too deeply for the TOML reader (this is where "
            "it is deepest)", file=file, line=line, column=col,
            source_line=lines[line - 1] if 0 < line <= len(lines) else None,
        ) from None
    except ValueError:  # Python's limit on the digits of an integer (4300)
        line, col = long_integer(text)
        raise ScenarioError(
            f"an integer of more than {int_digits()} digits: no number of a scenario needs so "
            f"many", file=file, line=line, column=col,
            source_line=lines[line - 1] if 0 < line <= len(lines) else None,
        ) from None
    return _Reader(data, Locator(text), file, default_name, vet).scenario()


class _Reader:
    """Reads the TOML data of one scenario: its keys and types, located at their line."""

    def __init__(self, data: dict[str, Any], loc: Locator, file: str, default_name: str,
                 vet: Vetting | None) -> None:
        self.data = data
        self.loc = loc
        self.file = file
        self.default_name = default_name
        self.vet = vet

    # -- errors ---------------------------------------------------------------------
    def fail(self, message: str, path: KeyPath, key: bool = False) -> ScenarioError:
        """An error located at ``path``'s value (at the key itself if ``key``)."""
        line, col, src = self.loc.find(path, value=not key)
        if line is None:  # a key missing from the top level (or from an empty file)
            line = 1
        return ScenarioError(message, file=self.file, line=line, column=col, source_line=src)

    def check_keys(self, table: Mapping[str, Any], known: Sequence[str], what: str,
                   path: KeyPath, required: Sequence[str] = ()) -> None:
        """Refuse an unknown key (with a "did you mean") or a missing required one."""
        for key in table:
            if key not in known:
                from difflib import get_close_matches  # an error's hint: imported only then

                close = get_close_matches(key, known, n=1)
                hint = (f"; did you mean {close[0]!r}?" if close
                        else f" (known keys: {', '.join(known)})")
                raise self.fail(f"unknown key {key!r} in {what}{hint}", (*path, key), key=True)
        for key in required:
            if key not in table:
                raise self.fail(f"{what} is missing the key {key!r}", path)

    # -- values ---------------------------------------------------------------------
    def number(self, v: object, what: str, path: KeyPath) -> float:
        """A finite number (an integer too big for a float is refused, not overflowed)."""
        if not is_number(v):
            raise self.fail(f"{what} must be a number, not {type_name(v)}", path)
        try:
            f = float(v)  # type: ignore[arg-type]
        except OverflowError:
            raise self.fail(f"{what} is too large: {short(v)}", path) from None  # type: ignore[arg-type]
        if not math.isfinite(f):
            raise self.fail(f"{what} must be a finite number, not {v!r}", path)
        return f

    def integer(self, v: object, what: str, path: KeyPath) -> int:
        """An integer (not a boolean)."""
        if not isinstance(v, int) or isinstance(v, bool):
            raise self.fail(f"{what} must be an integer, not {type_name(v)}", path)
        return v

    def coordinate(self, v: object, what: str, path: KeyPath) -> float:
        """A number of metres within ``COORD_LIMIT`` of the origin."""
        x = self.number(v, what, path)
        check_coordinate(x, what, path, self.fail)
        return x

    def string(self, v: object, what: str, path: KeyPath) -> str:
        """A string."""
        if not isinstance(v, str):
            raise self.fail(f"{what} must be a string, not {type_name(v)}", path)
        return v

    def table(self, v: object, what: str, path: KeyPath) -> dict[str, Any]:
        """A table."""
        if not isinstance(v, dict):
            raise self.fail(f"{what} must be a table, not {type_name(v)}", path)
        return v

    def array_of_tables(self, key: str) -> list[dict[str, Any]]:
        """The top-level array of tables ``key`` (``[[zones]]``...), empty if absent."""
        v = self.data.get(key, [])
        if not isinstance(v, list) or not all(isinstance(t, dict) for t in v):
            raise self.fail(f"{key!r} must be an array of tables ([[{key}]])", (key,))
        return v

    def point(self, v: object, what: str, path: KeyPath) -> Point:
        """``[x, y]``, two coordinates."""
        if not isinstance(v, list) or len(v) != 2:
            raise self.fail(f"{what} must be a point [x, y], not {type_name(v)} {v!r}", path)
        return (self.coordinate(v[0], what, path), self.coordinate(v[1], what, path))

    # -- the whole ------------------------------------------------------------------
    def scenario(self) -> Scenario:
        """The scenario, read and checked part by part, in the order of the format."""
        d = self.data
        self.check_keys(d, ("name", "seed", "commands", "knowledge", "robot", "zones", "objects",
                            "faults"), "the scenario", (), required=("robot", "zones"))
        name = self.string(d.get("name", self.default_name), "name", ("name",))
        seed = self.integer(d.get("seed", 0), "seed", ("seed",))
        commands = self.commands()
        knowledge = self.string(d.get("knowledge", ""), "knowledge", ("knowledge",))
        if knowledge and self.vet is not None:
            err = self.vet.knowledge(knowledge, self.file, self.loc)
            if err is not None:
                raise err
        robot = self.robot(self.table(d["robot"], "robot", ("robot",)))
        zones = self.zones()
        return Scenario(name=name, robot=robot, zones=zones, objects=self.objects(zones),
                        faults=self.faults(zones), seed=seed, commands=commands,
                        knowledge=knowledge, file=self.file, lines=self.loc.lines_by_key)

    def commands(self) -> tuple[str, ...]:
        """The English commands, each a string."""
        commands_v = self.data.get("commands", [])
        if not isinstance(commands_v, list):
            raise self.fail(f"commands must be an array of strings, not {type_name(commands_v)}",
                            ("commands",))
        check_count(len(commands_v), MAX_COMMANDS, "commands", ("commands",), self.fail)
        commands = tuple(self.string(c, "each of commands", ("commands",)) for c in commands_v)
        check_commands(commands, self.fail, self.vet)
        return commands

    def robot(self, t: dict[str, Any]) -> RobotSpec:
        """``[robot]``: each key of its type and in its bounds."""
        self.check_keys(t, list(_ROBOT_FIELDS), "[robot]", ("robot",), required=("start",))
        values: dict[str, Any] = {}
        for key, v in t.items():
            path = ("robot", key)
            what = f"robot.{key}"
            if key == "start":
                values[key] = self.point(v, what, path)
            elif key == "search_order":
                values[key] = self.string(v, what, path)
            elif key in ROBOT_INTS:
                values[key] = self.integer(v, what, path)
            else:
                values[key] = self.number(v, what, path)
            check_robot_value(key, values[key], self.fail)
        spec = RobotSpec(**values)
        check_robot(spec, self.fail)
        return spec

    def zones(self) -> tuple[Zone, ...]:
        """``[[zones]]``: at least one, each named, with a role and an area."""
        tables = self.array_of_tables("zones")
        if not tables:
            raise self.fail("the scenario has no [[zones]]", ("zones",))
        check_count(len(tables), MAX_ZONES, "zones", ("zones",), self.fail)
        out: list[Zone] = []
        seen: set[str] = set()
        for i, t in enumerate(tables):
            path: KeyPath = ("zones", i)
            self.check_keys(t, ("name", "role", "area"), f"zone #{i + 1}", path,
                            required=("name", "role", "area"))
            name = self.string(t["name"], f"zone #{i + 1}'s name", (*path, "name"))
            check_zone_name(name, t.get("role"), seen, (*path, "name"), self.fail, self.vet)
            role = self.string(t["role"], f"zone {name}'s role", (*path, "role"))
            check_role(name, role, (*path, "role"), self.fail)
            a = t["area"]
            what = f"zone {name}'s area"
            if not isinstance(a, list) or len(a) != 4:
                raise self.fail(f"{what} must be [x0, y0, x1, y1], not {type_name(a)} {a!r}",
                                (*path, "area"))
            x0, y0, x1, y1 = (self.coordinate(v, what, (*path, "area")) for v in a)
            area = Rect(x0, y0, x1, y1)
            check_area(name, area, a, (*path, "area"), self.fail)
            out.append(Zone(name, role, area))
        return tuple(out)

    def objects(self, zones: Sequence[Zone]) -> tuple[ObjectSpec, ...]:
        """``[[objects]]``: each of a kind, in some zone."""
        out: list[ObjectSpec] = []
        tables = self.array_of_tables("objects")
        check_count(len(tables), MAX_OBJECTS, "objects", ("objects",), self.fail)
        for i, t in enumerate(tables):
            path: KeyPath = ("objects", i)
            what = f"object #{i + 1}"
            self.check_keys(t, ("kind", "at"), what, path, required=("kind", "at"))
            kind = self.string(t["kind"], f"{what}'s kind", (*path, "kind"))
            check_object_kind(what, kind, (*path, "kind"), self.fail)
            at = self.point(t["at"], f"{what}'s position", (*path, "at"))
            check_object_place(what, at, zones, (*path, "at"), self.fail)
            out.append(ObjectSpec(kind, at))
        return tuple(out)

    def faults(self, zones: Sequence[Zone]) -> tuple[Fault, ...]:
        """``[[faults]]``: each of a kind, at a time or on an act."""
        tables = self.array_of_tables("faults")
        check_count(len(tables), MAX_FAULTS, "faults", ("faults",), self.fail)
        return tuple(self.fault(i, t, zones) for i, t in enumerate(tables))

    def fault(self, i: int, t: dict[str, Any], zones: Sequence[Zone]) -> Fault:
        """One fault: ``at`` a time, or ``on`` an act's phase (with ``nth`` and ``after``)."""
        path: KeyPath = ("faults", i)
        what = f"fault #{i + 1}"
        self.check_keys(t, ("kind", "at", "on", "nth", "after"), what, path, required=("kind",))
        kind = self.string(t["kind"], f"{what}'s kind", (*path, "kind"))
        check_fault_kind(what, kind, (*path, "kind"), self.fail)
        has_at, has_on = "at" in t, "on" in t
        if has_at == has_on:
            raise self.fail(f"{what} ({kind}) needs exactly one of 'at' (a time) and 'on' "
                            f"(an act's start or end), not {'both' if has_at else 'neither'}",
                            path)
        line = self.loc.find(path)[0]
        if has_at:
            for extra in ("nth", "after"):
                if extra in t:
                    raise self.fail(f"{what}: {extra!r} goes with 'on', not with 'at'",
                                    (*path, extra))
            at = self.number(t["at"], f"{what}'s time", (*path, "at"))
            check_fault_time(what, at, (*path, "at"), self.fail)
            return Fault(kind, at=at, line=line)
        on = self.string(t["on"], f"{what}'s 'on'", (*path, "on"))
        check_on(on, what, zones, (*path, "on"), self.fail)
        nth = self.integer(t.get("nth", 1), f"{what}'s nth", (*path, "nth"))
        check_nth(what, nth, (*path, "nth"), self.fail)
        after = self.number(t.get("after", 0.0), f"{what}'s after", (*path, "after"))
        check_after(what, after, (*path, "after"), self.fail)
        return Fault(kind, on=on, nth=nth, after=after, line=line)


def _not_utf8(p: Path, err: UnicodeDecodeError) -> ScenarioError:
    """The error for a file that is not UTF-8, at the line and column of its first bad byte.

    The file is read again as bytes, to count the lines before it.
    """
    try:
        data = p.read_bytes()
        data.decode("utf-8")
    except OSError:
        return ScenarioError(f"the scenario is not UTF-8 text: {err.reason}", file=str(p))
    except UnicodeDecodeError as e:
        err = e
    else:  # pragma: no cover - it decoded the first time: only a changed file gets here
        return ScenarioError(f"the scenario is not UTF-8 text: {err.reason}", file=str(p), line=1)
    start = err.start
    bol = data.rfind(b"\n", 0, start) + 1
    eol = data.find(b"\n", start)
    source = data[bol : len(data) if eol < 0 else eol].decode("utf-8", errors="replace")
    return ScenarioError(
        f"the scenario is not UTF-8 text: {err.reason} (byte 0x{data[start]:02x})", file=str(p),
        line=data.count(b"\n", 0, start) + 1, column=len(data[bol:start].decode("utf-8")) + 1,
        source_line=source.rstrip("\r"),
    )
