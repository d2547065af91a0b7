"""The spec of a sweep: the ranges each generated world is drawn from (TOML).

A value of the spec is either fixed (``speed = 2.0``), a range written as an array of two
numbers, both ends included (``objects = [0, 12]``: integers when both ends are integers,
else floats rounded to a millimetre or a millisecond), or a choice: an array of anything
else (``layout = ["south", "two-fields"]``), or ``{choice = [...]}`` to choose among
numbers (``charges = {choice = [1, 3]}``). Every key and its default is in
``docs/sweeps.md`` (and :data:`DEFAULT_TEXT` is the default spec, as a file). A spec is
read with every error located (``FILE:LINE:COL: error: ...``, :class:`SpecError`).
"""

from __future__ import annotations

import difflib
import math
import random
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from uxo.world.errors import ScenarioError
from uxo.world.load import ROBOT_INTS, is_number, type_name
from uxo.world.locate import Locator
from uxo.world.spec import FAULT_KINDS, SEARCH_ORDERS, KeyPath, RobotSpec

__all__ = ["DEFAULT_TEXT", "LAYOUTS", "Draw", "SpecError", "SweepSpec", "default_spec",
           "load_spec", "parse_spec"]

LAYOUTS = ("south", "north-recharge", "two-fields", "corners")
"""The zone layouts a world may have (:func:`uxo.sweep.worlds.generate_world` draws them)."""

MAX_WORLDS = 10_000_000
MAX_OBJECTS_PER_WORLD = 2_000
MAX_FAULTS_PER_WORLD = 50


class SpecError(ScenarioError):
    """A sweep spec that cannot be used: bad TOML, an unknown key, a bad range."""


@dataclass(frozen=True, slots=True)
class Draw:
    """A value drawn for each world.

    ``fixed`` (one value), ``range`` (``lo``..``hi``, both included) or ``choice`` (one of
    ``values``).
    """

    how: str
    values: tuple[Any, ...]

    def draw(self, rng: random.Random) -> Any:
        """The value for one world, from ``rng`` (the same draws for the same ``rng``)."""
        if self.how == "fixed":
            return self.values[0]
        if self.how == "choice":
            return self.values[rng.randrange(len(self.values))]
        lo, hi = self.values
        if isinstance(lo, int) and isinstance(hi, int):
            return rng.randint(lo, hi)
        return round(rng.uniform(float(lo), float(hi)), 3)

    def as_toml(self) -> Any:
        """The value as the spec file writes it."""
        if self.how == "fixed":
            return self.values[0]
        if self.how == "range":
            return list(self.values)
        if all(isinstance(v, str | list) for v in self.values):
            return list(self.values)
        return {"choice": list(self.values)}


@dataclass(frozen=True, slots=True)
class SweepSpec:
    """What the worlds of a sweep are drawn from; see ``docs/sweeps.md``."""

    worlds: int
    seed: int
    commands: Draw
    world: Mapping[str, Draw]
    robot: Mapping[str, Draw]
    faults: Mapping[str, Draw]
    file: str = "<default spec>"

    def as_dict(self) -> dict[str, Any]:
        """The spec as plain data (what ``sweep.json`` records, to check a ``--resume``)."""
        return {
            "commands": self.commands.as_toml(),
            "world": {k: d.as_toml() for k, d in sorted(self.world.items())},
            "robot": {k: d.as_toml() for k, d in sorted(self.robot.items())},
            "faults": {k: d.as_toml() for k, d in sorted(self.faults.items())},
        }


DEFAULT_TEXT = '''\
# The default spec of `uxo sweep` (docs/sweeps.md says what each key means).
worlds = 100
seed = 1
commands = [["Clear the field."], ["Blow up the UXOs."]]

[world]
layout = ["south", "north-recharge", "two-fields", "corners"]
size = [150.0, 400.0]         # the field's side, metres
objects = [1, 10]
uxo_fraction = [0.2, 0.7]

[robot]
speed = [1.8, 3.0]
turn_rate = 180.0
battery = [60.0, 150.0]
battery_low = [20.0, 35.0]
drain_per_metre = [0.01, 0.06]
drain_per_second = 0.005
recharge_rate = [2.0, 5.0]
charges = [3, 8]
search_order = ["nearest", "sweep"]

[faults]
count = [0, 2]
kinds = ["battery-low", "false-battery-low", "motor-fault", "obstacle", "dud-charge"]
at = [0.0, 1500.0]            # seconds, for a fault at a time
on = 0.5                      # the chance that a fault is tied to an act instead
acts = ["start:Goto", "end:Search", "start:Pick-up", "start:Drop",
        "start:Recharge-battery", "start:Place-charge", "start:Hide"]
nth = [1, 2]
after = [0.0, 20.0]
repair = 0.5                  # the chance that a motor-fault is repaired later
repair_after = [30.0, 300.0]
'''

# key -> (kind of value, lowest, highest); kinds: "int", "float", "prob", "layout",
# "kind", "act", "order", "commands"
_WORLD_KEYS: dict[str, tuple[str, float, float]] = {
    "layout": ("layout", 0, 0),
    "size": ("float", 100.0, 100_000.0),
    "objects": ("int", 0, MAX_OBJECTS_PER_WORLD),
    "uxo_fraction": ("prob", 0.0, 1.0),
}
_FAULT_KEYS: dict[str, tuple[str, float, float]] = {
    "count": ("int", 0, MAX_FAULTS_PER_WORLD),
    "kinds": ("kind", 0, 0),
    "at": ("float", 0.0, 1e7),
    "on": ("prob", 0.0, 1.0),
    "acts": ("act", 0, 0),
    "nth": ("int", 1, 1_000_000),
    "after": ("float", 0.0, 1e7),
    "repair": ("prob", 0.0, 1.0),
    "repair_after": ("float", 0.0, 1e7),
}
_ROBOT_KEYS: dict[str, tuple[str, float, float]] = {
    f.name: ("order", 0, 0) if f.name == "search_order"
    else ("int" if f.name in ROBOT_INTS else "float", 0.0, 1e9)
    for f in fields(RobotSpec) if f.name != "start"
}
_ROBOT_KEYS["heading"] = ("float", -3600.0, 3600.0)


class _Reader:
    def __init__(self, data: dict[str, Any], text: str, file: str) -> None:
        self.data = data
        self.loc = Locator(text)
        self.file = file

    def fail(self, message: str, path: KeyPath, key: bool = False) -> SpecError:
        line, col, src = self.loc.find(path, value=not key)
        return SpecError(message, file=self.file, line=line or 1, column=col, source_line=src)

    def keys(self, table: Mapping[str, Any], known: Sequence[str], what: str,
             path: KeyPath) -> None:
        for k in table:
            if k not in known:
                close = difflib.get_close_matches(k, known, n=1)
                hint = (f"; did you mean {close[0]!r}?" if close
                        else f" (known keys: {', '.join(known)})")
                raise self.fail(f"unknown key {k!r} in {what}{hint}", (*path, k), key=True)

    def table(self, name: str) -> dict[str, Any]:
        v = self.data.get(name, {})
        if not isinstance(v, dict):
            raise self.fail(f"[{name}] must be a table, not {type_name(v)}", (name,))
        return v

    def value(self, kind: str, lo: float, hi: float, v: Any, path: KeyPath) -> None:
        """Check one value (fixed, an end of a range or a choice) of a key of ``kind``."""
        what = ".".join(str(p) for p in path)
        if kind in ("int", "float", "prob"):
            if not is_number(v) or (kind == "int" and not isinstance(v, int)):
                want = "an integer" if kind == "int" else "a number"
                raise self.fail(f"{what} must be {want} (or a range [lo, hi] of them), not "
                                f"{type_name(v)}", path)
            if not math.isfinite(float(v)) or not lo <= v <= hi:
                raise self.fail(f"{what} must be from {lo:g} to {hi:g}, not {v!r}", path)
            return
        if kind == "commands":
            ok = isinstance(v, str) or (isinstance(v, list) and all(isinstance(c, str) for c in v))
            if not ok:
                raise self.fail(f"{what}: each choice must be an English command or an array of "
                                f"them, not {type_name(v)}", path)
            from uxo.scenario import timed_command_error

            for c in [v] if isinstance(v, str) else v:
                problem = timed_command_error(c) if c.strip() else "a command is empty"
                if problem is not None:
                    raise self.fail(f"{what}: {problem}", path)
            return
        choices = {"layout": LAYOUTS, "kind": FAULT_KINDS, "order": SEARCH_ORDERS}.get(kind)
        if not isinstance(v, str):
            raise self.fail(f"{what} must be a string (or an array of them), not "
                            f"{type_name(v)}", path)
        if choices is not None and v not in choices:
            raise self.fail(f"{what}: {v!r} is none of {', '.join(choices)}", path)
        if kind == "act":
            phase, sep, rest = v.partition(":")
            if not sep or phase.strip().lower() not in ("start", "end") or not rest.strip():
                raise self.fail(f"{what}: {v!r} must be \"start:ACT\" or \"end:ACT\" (an act's "
                                f"name or term, as a fault's 'on' is written)", path)

    def draw(self, kind: str, lo: float, hi: float, v: Any, path: KeyPath) -> Draw:
        """The :class:`Draw` of the value ``v`` of a key."""
        what = ".".join(str(p) for p in path)
        explicit = isinstance(v, dict)
        if explicit:
            if set(v) != {"choice"} or not isinstance(v["choice"], list):
                raise self.fail(f"{what}: a table here must be {{choice = [...]}}", path)
            v = v["choice"]
        if not isinstance(v, list):
            self.value(kind, lo, hi, v, path)
            if kind == "commands":
                return Draw("fixed", ((v,),))
            return Draw("fixed", (float(v) if kind in ("float", "prob") else v,))
        if not v:
            raise self.fail(f"{what}: an empty array: give a value, a range or choices", path)
        for x in v:
            self.value(kind, lo, hi, x, path)
        if kind == "commands":
            return Draw("choice", tuple((x,) if isinstance(x, str) else tuple(x) for x in v))
        numeric = kind in ("int", "float", "prob")
        if numeric and not explicit and len(v) == 2:
            a, b = v
            if a > b:
                raise self.fail(f"{what}: the range [{a!r}, {b!r}] goes down: write it "
                                f"[{b!r}, {a!r}]", path)
            if kind == "int":
                return Draw("range", (int(a), int(b)))
            return Draw("range", (float(a), float(b)))
        if numeric and kind != "int":
            v = [float(x) for x in v]
        return Draw("choice", tuple(v))

    def section(self, name: str, known: Mapping[str, tuple[str, float, float]],
                defaults: Mapping[str, Draw]) -> dict[str, Draw]:
        table = self.table(name)
        self.keys(table, list(known), f"[{name}]", (name,))
        out = dict(defaults)
        for k, v in table.items():
            kind, lo, hi = known[k]
            out[k] = self.draw(kind, lo, hi, v, (name, k))
        return out

    def spec(self, defaults: SweepSpec | None) -> SweepSpec:
        self.keys(self.data, ["worlds", "seed", "commands", "world", "robot", "faults"],
                  "the spec", ())
        worlds = self.data.get("worlds", defaults.worlds if defaults else 100)
        if not isinstance(worlds, int) or isinstance(worlds, bool) or not 1 <= worlds <= MAX_WORLDS:
            raise self.fail(f"worlds must be an integer from 1 to {MAX_WORLDS}, not {worlds!r}",
                            ("worlds",))
        seed = self.data.get("seed", defaults.seed if defaults else 1)
        if not isinstance(seed, int) or isinstance(seed, bool):
            raise self.fail(f"seed must be an integer, not {type_name(seed)}", ("seed",))
        if "commands" in self.data:
            v = self.data["commands"]
            if isinstance(v, list) and v and all(isinstance(c, str) for c in v):
                v = [v]  # an array of strings is one list of commands, given in turn
            commands = self.draw("commands", 0, 0, v, ("commands",))
        elif defaults is not None:
            commands = defaults.commands
        else:
            commands = Draw("fixed", (("Clear the field.",),))
        return SweepSpec(
            worlds, seed, commands,
            self.section("world", _WORLD_KEYS, defaults.world if defaults else {}),
            self.section("robot", _ROBOT_KEYS, defaults.robot if defaults else {}),
            self.section("faults", _FAULT_KEYS, defaults.faults if defaults else {}),
            file=self.file,
        )


def _read(text: str, file: str, defaults: SweepSpec | None) -> SweepSpec:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        message = str(e)
        m = re.search(r"\s*\(at line (\d+), column (\d+)\)\s*$", message)
        line, col = (int(m.group(1)), int(m.group(2))) if m else (1, None)
        lines = text.splitlines()
        src = lines[line - 1] if 0 < line <= len(lines) else None
        raise SpecError(f"not valid TOML: {message[: m.start()] if m else message}", file=file,
                        line=line, column=col, source_line=src) from None
    except (RecursionError, ValueError):
        raise SpecError("not a TOML file this reader can take", file=file, line=1) from None
    return _Reader(data, text, file).spec(defaults)


_DEFAULT: SweepSpec | None = None


def default_spec() -> SweepSpec:
    """The spec of :data:`DEFAULT_TEXT`: every key a spec file leaves out has its value."""
    global _DEFAULT
    if _DEFAULT is None:
        _DEFAULT = _read(DEFAULT_TEXT, "<default spec>", None)
    return _DEFAULT


def parse_spec(text: str, file: str = "<spec>") -> SweepSpec:
    """Read a spec's TOML text.

    Each key left out is the default spec's (:data:`DEFAULT_TEXT`). Raises
    :class:`SpecError`, located at its line.
    """
    return _read(text, file, default_spec())


def load_spec(path: str | Path) -> SweepSpec:
    """Read a spec file (:func:`parse_spec`); a file that cannot be read is a :class:`SpecError`."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise SpecError(f"cannot read the spec: {e.strerror or e}", file=str(p)) from None
    except UnicodeDecodeError:
        raise SpecError("the spec is not UTF-8 text", file=str(p)) from None
    return parse_spec(text, file=str(p))
