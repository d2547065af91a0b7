"""Scenario files (TOML) for the ASCII world, loaded into frozen dataclasses.

A scenario says where the zones are, what lies in the field, what the robot is like and
which faults to inject. Only ``[robot] start`` and at least one ``[[zones]]`` are required;
every other key has the default written below. Unknown keys are refused (with a "did you
mean" when one is close), so a misspelt key never silently falls back to its default.

Top level
    ``name`` (string, default: the file's stem), ``seed`` (integer, default 0),
    ``knowledge`` (a string of SNePSLOG, default empty: more knowledge for the agent, told
    after its own ``agent.snepslog``; it is parsed when the scenario is loaded, and an error
    in it is reported at its line in the file),
    ``commands`` (array of English strings, default empty: each is given to the agent when
    the previous task ends; one written ``"@T text"`` is given at simulated time T instead,
    and T must be a finite number of seconds, not negative, at most 10,000,000; one timed
    after the run's limit of 500,000 s is warned of, since the run is cut short before it).

``[robot]``
    ===================  =========  =============================================================
    key                  default    meaning
    ===================  =========  =============================================================
    ``start``            required   ``[x, y]`` in metres
    ``heading``          90.0       degrees counter-clockwise from east (90 = north)
    ``speed``            1.0        metres per second of simulated time
    ``turn_rate``        90.0       degrees per second
    ``battery``          100.0      capacity; the robot starts full unless ``battery_start``
    ``battery_start``    capacity   the level at the start
    ``battery_low``      25.0       at or under this the robot senses "battery low"
    ``drain_per_metre``  0.05       battery used per metre driven
    ``drain_per_second`` 0.01       battery used per second of work in place (turning,
                                    examining, picking up, dropping, placing, talking;
                                    not waiting, not recharging)
    ``recharge_rate``    1.0        battery gained per second at a recharging station
    ``charges``          3          explosive charges carried
    ``near``             5.0        metres: searching stops this far short of an object, and an
                                    object this close is "near" (can be picked up or charged)
    ``examine_time``     2.0        seconds to examine an object
    ``pick_time``        3.0        seconds to pick an object up
    ``drop_time``        2.0        seconds to drop it
    ``place_time``       5.0        seconds to place a charge
    ``talk_time``        5.0        seconds one ``Talk-to`` lasts
    ``blast_radius``     100.0      metres: a charge destroys every UXO on the ground this close,
                                    and damages the robot's motor if it is this close
    ``charge_delay``     60.0       seconds from placing a charge to its explosion ("!!BANG!!")
    ``bang_count``       7          "BANG!" lines after the "!!BANG!!" ...
    ``bang_interval``    2.0        ... one every this many seconds; the explosion is sensed
                                    (percept ``explosion``) after the last one ...
    ``explosion_sense_delay`` 0.0   ... and this many seconds later (the robot's recognising
                                    what it heard)
    ``search_order``     "nearest"  ``"nearest"``: search goes to the nearest unexamined object;
                                    ``"sweep"``: to the one with the smallest ``y`` (then ``x``),
                                    sweeping the field from its south edge as in Appendix A
    ===================  =========  =============================================================

    A robot that cannot get ``blast_radius`` away from a charge in ``charge_delay`` seconds
    (the defaults: 100 m in 60 s at 1 m/s) is caught in its own blast whenever it blows a UXO
    up; the scenario is loaded all the same, and :meth:`Scenario.warnings` says so when its
    commands (or ``--say``) ask for a blow-up. It says so too when a UXO of a field lies where
    no point of the world (the smallest rectangle holding every zone, object and the start)
    is more than ``blast_radius`` from it: the robot has nowhere to hide from that charge.

Bounds
    What a scenario may ask is bounded; a value past its bound is refused at its line (an
    integer of more digits than Python reads, 4300, or an array nested too deeply for the
    TOML reader, too):

    - every coordinate (``start``, ``area``, ``at``): between -1,000,000 and 1,000,000 metres;
    - ``heading``: between -3600 and 3600 degrees; ``speed``: from 1e-6 to 1000 m/s;
      ``turn_rate``: from 1e-6 to 1e6 degrees/s; ``near``: from 1e-6 to 1e6 m;
      ``blast_radius``: from 1e-6 to 4e6 m;
    - ``battery``, ``recharge_rate``: from 1e-6 to 1e9; ``battery_start``, ``battery_low``,
      ``drain_per_metre``, ``drain_per_second``: from 0 to 1e9;
    - every duration (``examine_time``, ``pick_time``, ``drop_time``, ``place_time``,
      ``talk_time``, ``charge_delay``, ``bang_interval``, ``explosion_sense_delay``), a
      fault's ``at`` and ``after``, a command's ``@T``: from 0 to 10,000,000 seconds;
    - ``charges`` and ``bang_count``: at most 1000; a fault's ``nth``: at most 1,000,000;
    - ``seed``: any integer (of at most 4300 digits: it only seeds the random numbers);
    - at most 1,000 zones, 100,000 objects, 1,000 faults, 1,000 commands of at most 10,000
      characters each; a zone name of at most 100 characters.

    A run itself is cut short at 500,000 s of simulated time (``RUN_TIME_LIMIT``): it ends
    ``incomplete``, and its ``end`` record says ``"reason": "time limit"``.

``[[zones]]``
    ``name`` (an identifier such as ``Z1``: the agent says "Goto(Z1)"), ``role`` (one of
    ``field``, ``parking``, ``recharge``, ``drop-off``, ``safe``: the agent reasons with roles,
    never with names) and ``area = [x0, y0, x1, y1]`` with ``x0 < x1`` and ``y0 < y1``.
    A zone may not be named exactly like a role (``field``, ``drop-off``...): the agent
    believes ``Role(Z, role)`` of each zone, and SNePS never binds two variables of one rule
    (``Role(z, r)``) to the same term, so it could not reason about such a zone. Nor may it
    be named by anything SNePSLOG does not read back as the same name. A word SNePSLOG
    reserves (``and``, ``all``, ``perform``...) may name a zone: its acts print quoted
    (``Goto(|and|)``), and a fault's ``on`` may name them plainly (``"end:Goto(and)"``).

``[[objects]]``
    ``kind`` (``uxo`` or ``clutter``) and ``at = [x, y]``, which must lie in some zone.

``[[faults]]``
    ``kind`` (below), and either ``at`` (a simulated time, seconds) or ``on`` (``"start:TEXT"``
    or ``"end:TEXT"``: the fault happens at the ``nth`` (default 1) start, or end, of an act
    that TEXT names; every start or end counts, restarts included), and, with ``on`` only,
    ``after`` (seconds, default 0: how long after that start or end). TEXT, read as a
    SNePSLOG term or a bare name, names an act when it is the act's term or a sub-term of it
    (the name of a function counts), case-insensitively (:mod:`uxo.world.act_match`):
    ``Goto`` names ``Goto(Z4)``, and so do ``Goto(Z4)`` and ``Z4``; ``Hide`` names ``Hide``,
    not ``Goto(Hide-out)``; ``to(Z4)``, a piece of the text only, names nothing. TEXT must
    be part of an act term such as ``Goto(Z4)``, ``Drop`` or ``Talk-to(you)``, and a fault
    whose TEXT can name no act of the scenario is warned of (:meth:`Scenario.warnings`).
    A run does not end while a fault is due: one set for a time after the last task ended
    still happens (a motor repaired after the task was given up).

    Fault kinds:

    ``battery-low``
        the battery is drained to the ``battery_low`` mark (really: it is not only a percept),
        and the robot senses "battery low"; nothing happens if it is already at or under it.
    ``false-battery-low``
        a sensor glitch: the robot senses "battery low" but the battery is untouched.
    ``motor-fault``
        the motors need service: an on-going locomotion act (``Goto``, ``Turn-to``, ``Search``,
        ``Hide``) fails at once, where the robot got to, and every later one fails, until a
        ``motor-repair``.
    ``motor-repair``
        the motors are serviced: locomotion works again.
    ``obstacle``
        something blocks the way: the on-going locomotion act fails where the robot got to;
        if none is going on, the next one to start fails at once. Only that one.
    ``dud-charge``
        the next charge to explode (the earliest armed one, or else the next placed) does not
        go off: no BANG, its UXO stays on the ground and is unexamined again.
"""

from __future__ import annotations

import difflib
import math
import re
import sys
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from sneps.errors import SnepsError
from sneps.terms import App
from uxo.world.act_match import pattern_key, read_term, sub_terms
from uxo.world.errors import ScenarioError
from uxo.world.geometry import Point, Rect

ROLES = ("field", "parking", "recharge", "drop-off", "safe")
KINDS = ("uxo", "clutter")
FAULT_KINDS = (
    "battery-low",
    "false-battery-low",
    "motor-fault",
    "motor-repair",
    "obstacle",
    "dud-charge",
)
ACT_NAMES = (
    "Goto",
    "Turn-to",
    "Search",
    "Pick-up",
    "Drop",
    "Place-charge",
    "Hide",
    "Recharge-battery",
    "Talk-to",
    "Wait",
    "Put-down",
)
SEARCH_ORDERS = ("nearest", "sweep")
_ZONE_ACTS = ("Goto", "Turn-to", "Search")
_FREE_ARG_ACTS = ("Talk-to", "Wait")
_NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_-]*\Z")

# Metres beyond the blast radius where hiding ends (``uxo.world.world.SAFE_MARGIN``), and
# the longest turn (degrees) before the robot drives away from its charge.
_HIDE_MARGIN = 0.5
_HIDE_TURN = 180.0
# English commands and knowledge that mean blowing something up.
_BLOWUP_RE = re.compile(r"\bblow\b|\b(?:place|set)\s+a\s+charge\b", re.IGNORECASE)
_BLOWUP_ACTS = ("blow-up", "place-charge", "hide")
_GATHER_RE = re.compile(r"\b(?:clear|gather|collect|pick|drop)\b", re.IGNORECASE)


def timed_command_error(command: str) -> str | None:
    """Why ``command`` is not a well-formed English command: one starting with ``@`` must be
    ``"@T text"`` with T a finite number of simulated seconds, not negative, and some text.
    ``None`` when it is well formed (or not timed at all)."""
    text = command.strip()
    if not text.startswith("@"):
        return None
    head, _, rest = text[1:].partition(" ")
    try:
        when = float(head)
    except ValueError:
        return (f"{command!r}: after '@' comes the time to say it, in simulated seconds "
                f"(\"@530 Why are you going to Z3?\"), not {head!r}")
    if not math.isfinite(when) or when < 0:
        return f"{command!r}: the time after '@' must be a finite number of seconds, not negative, not {head!r}"
    if when > TIME_LIMIT:
        return f"{command!r}: the time after '@' must be at most {TIME_LIMIT:g} seconds, not {head!r}"
    if not rest.strip():
        return f"{command!r}: there is nothing to say after the time"
    return None


def _unreadable_name(name: str) -> str | None:
    """Why the zone name ``name`` cannot be a plain SNePSLOG identifier in the agent's acts
    (``Goto(NAME)``), or ``None``. The test is SNePSLOG's own: the act printed must read
    back as the same term. A reserved word such as ``and`` prints quoted (``Goto(|and|)``)
    and reads back, so it may name a zone; a fault's ``on`` may write it plainly."""
    from sneps.terms import app, sym

    act = app("Goto", sym(name))
    printed = str(act)
    if read_term(printed) is not act:
        return (f"cannot be read back by SNePSLOG as a plain name: {printed} does not read as "
                f"the act of going to a zone named {name!r}")
    return None


@dataclass(frozen=True, slots=True)
class RobotSpec:
    """The robot of a scenario; see the module's table for each field's meaning."""

    start: Point
    heading: float = 90.0
    speed: float = 1.0
    turn_rate: float = 90.0
    battery: float = 100.0
    battery_start: float | None = None
    battery_low: float = 25.0
    drain_per_metre: float = 0.05
    drain_per_second: float = 0.01
    recharge_rate: float = 1.0
    charges: int = 3
    near: float = 5.0
    examine_time: float = 2.0
    pick_time: float = 3.0
    drop_time: float = 2.0
    place_time: float = 5.0
    talk_time: float = 5.0
    blast_radius: float = 100.0
    charge_delay: float = 60.0
    bang_count: int = 7
    bang_interval: float = 2.0
    explosion_sense_delay: float = 0.0
    search_order: str = "nearest"

    @property
    def initial_battery(self) -> float:
        """``battery_start`` when given, else the capacity."""
        return self.battery if self.battery_start is None else self.battery_start


@dataclass(frozen=True, slots=True)
class Zone:
    """A named rectangular area with a role (``field``, ``parking``, ``recharge``...)."""

    name: str
    role: str
    area: Rect

    def contains(self, p: Point) -> bool:
        """Whether ``p`` lies in the zone (its border included)."""
        return self.area.contains(p)

    def nearest(self, p: Point) -> Point:
        """The zone's point nearest to ``p``: where going to the zone from ``p`` ends."""
        return self.area.nearest(p)


@dataclass(frozen=True, slots=True)
class ObjectSpec:
    """An object lying in the world at the start: a UXO or a piece of clutter."""

    kind: str
    at: Point


@dataclass(frozen=True, slots=True)
class Fault:
    """An injected event: at a simulated time (``at``) or at an act's nth start or end (``on``)."""

    kind: str
    at: float | None = None
    on: str | None = None
    nth: int = 1
    after: float = 0.0
    line: int | None = None

    @property
    def phase(self) -> str | None:
        """``"start"`` or ``"end"`` for an ``on`` fault, else ``None``."""
        return None if self.on is None else self.on.split(":", 1)[0].strip().lower()

    @property
    def text(self) -> str | None:
        """The lower-cased TEXT of an ``on`` fault (the pattern, lower-cased)."""
        return None if self.on is None else self.on.split(":", 1)[1].strip().lower()

    @property
    def pattern(self) -> str | None:
        """The TEXT of an ``on`` fault as written: a SNePSLOG term or a bare name, matched
        against the term of each act and its sub-terms (:mod:`uxo.world.act_match`)."""
        return None if self.on is None else self.on.split(":", 1)[1].strip()


@dataclass(frozen=True, slots=True)
class Scenario:
    """A whole scenario: the robot, the zones, the objects, the faults and what to say."""

    name: str
    robot: RobotSpec
    zones: tuple[Zone, ...]
    objects: tuple[ObjectSpec, ...] = ()
    faults: tuple[Fault, ...] = ()
    seed: int = 0
    commands: tuple[str, ...] = ()
    knowledge: str = ""
    file: str | None = field(default=None, compare=False)
    hide_warning: str | None = field(default=None, compare=False)
    """``FILE:LINE: warning: ...`` when the robot cannot hide from its own blast in time."""
    room_warning: str | None = field(default=None, compare=False)
    """``FILE:LINE: warning: ...`` when the world has no point out of the blast of a charge
    placed on some UXO of a field, so that the robot has nowhere to hide from it."""

    reach_warning: str | None = field(default=None, compare=False)
    """``FILE:LINE: warning: ...`` when an object of a field is too far from every
    recharging station for the battery: from full to the low mark, or from the mark to flat."""
    carry_warning: str | None = field(default=None, compare=False)
    """``FILE:LINE: warning: ...`` when, clearing a field, the trip from a UXO by way of the
    drop-off zone (where it is carried first) to a recharging station is longer than the
    battery takes the robot from its low mark, though the station itself is near enough."""
    fault_warnings: tuple[str, ...] = field(default=(), compare=False)
    """``FILE:LINE: warning: ...`` for each fault whose ``on`` no act of the robot can match."""

    def zone(self, name: str) -> Zone:
        """The zone called ``name``; ``KeyError`` if there is none."""
        for z in self.zones:
            if z.name == name:
                return z
        raise KeyError(name)

    def zones_with_role(self, role: str) -> tuple[Zone, ...]:
        """Every zone with this role, in file order."""
        return tuple(z for z in self.zones if z.role == role)

    def involves_blowing_up(self, commands: Sequence[str] | None = None) -> bool:
        """Whether ``commands`` (default: the scenario's own), the scenario's knowledge or the
        acts its faults are tied to speak of blowing UXOs up (placing charges, hiding)."""
        said = self.commands if commands is None else commands
        if any(_BLOWUP_RE.search(c) for c in said):
            return True
        if any(f.text and any(a in f.text for a in _BLOWUP_ACTS) for f in self.faults):
            return True
        return any(a in self.knowledge.lower() for a in _BLOWUP_ACTS[:2])

    def warnings(self, commands: Sequence[str] | None = None) -> list[str]:
        """What is wrong with the scenario without making it unloadable, for ``commands``
        (default: the scenario's own): ``FILE:LINE: warning: MESSAGE`` lines."""
        out: list[str] = []
        said = self.commands if commands is None else commands
        if self.robot.charges > 0 and self.involves_blowing_up(commands):
            out.extend(w for w in (self.room_warning, self.hide_warning) if w)
        if self.reach_warning and (self.involves_blowing_up(commands)
                                   or any(_GATHER_RE.search(c) for c in said)):
            out.append(self.reach_warning)
        if self.carry_warning and any(_GATHER_RE.search(c) for c in said):
            out.append(self.carry_warning)
        out.extend(self.fault_warnings)
        for c in said:
            head = c.strip()[1:].partition(" ")[0] if c.strip().startswith("@") else ""
            try:
                when = float(head) if head else None
            except ValueError:
                when = None
            if when is not None and when > RUN_TIME_LIMIT:
                out.append(f"{self.file or self.name}: warning: the command {c!r} is "
                           f"timed after the run's limit of {RUN_TIME_LIMIT:g} s of simulated "
                           f"time: the run is cut short before it is given")
        if not self.zones_with_role("field") and (
                self.involves_blowing_up(commands) or any(_GATHER_RE.search(c) for c in said)):
            out.append(f"{self.file or self.name}: warning: no zone has the role field: there is "
                       f"nothing to clear or blow up, so the robot only parks")
        missing = {
            "drop-off": "a UXO picked up cannot be dropped, so clearing the field cannot finish",
            "recharge": "the robot cannot recharge when its battery goes low",
            "parking": "the robot cannot park when its task is done: it stays where it is",
        }
        for role, consequence in missing.items():
            if role == "drop-off" and self.involves_blowing_up(commands) and not any(
                    _GATHER_RE.search(c) for c in (self.commands if commands is None else commands)):
                continue  # blowing UXOs up drops nothing
            if not self.zones_with_role(role):
                out.append(f"{self.file or self.name}: warning: no zone has the role {role}: {consequence}")
        return out

    @property
    def bounds(self) -> Rect:
        """The world: the smallest rectangle holding every zone, object and the start."""
        r = Rect.around([self.robot.start, *(o.at for o in self.objects)])
        for z in self.zones:
            r = r.union(z.area)
        return r


# --------------------------------------------------------------------------------------
# Loading


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raise :class:`ScenarioError` if it is malformed."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise ScenarioError(f"cannot read the scenario: {e.strerror or e}", file=str(p)) from e
    except UnicodeDecodeError as e:
        raise _not_utf8(p, e) from e
    return parse_scenario(text, file=str(p), default_name=p.stem)


def _possible_sub_terms(sc: Scenario) -> frozenset[str]:
    """The sub-terms (canonical, lower-cased) of every act the robot of ``sc`` may do: each
    primitive act, on each zone for those that take one, ``Talk-to(you)``, and the primitive
    acts the scenario's knowledge names (its ``Talk-to(Bill)``...)."""
    acts = [*ACT_NAMES, "Talk-to(you)"]
    acts += [f"{a}({z.name})" for a in _ZONE_ACTS for z in sc.zones]
    if sc.knowledge:
        acts += _named_acts(sc.knowledge)
    out: set[str] = set()
    for a in acts:
        out |= sub_terms(a)
    return frozenset(out)


def _named_acts(knowledge: str) -> list[str]:
    """Every ground primitive act term (``Talk-to(Bill)``, ``Wait(5)``) in the knowledge."""
    from sneps.snepslog import parse
    from sneps.terms import App, Constant, parts

    names = {a.lower() for a in ACT_NAMES}
    try:
        commands = parse(knowledge, file="<knowledge>")
    except (SnepsError, RecursionError, ValueError):
        return []
    found: list[str] = []
    todo = [c.term for c in commands if c.term is not None]
    while todo:
        t = todo.pop()
        if isinstance(t, App | Constant) and str(t).split("(", 1)[0].lower() in names:
            found.append(str(t))
        todo.extend(parts(t))
    return found


def _free_arg_act(key: str) -> bool:
    """Whether the pattern ``key`` is ``Talk-to(X)`` or ``Wait(X)``: acts on anything said."""
    term = read_term(key)
    return (isinstance(term, App) and term.functor.lower() in (a.lower() for a in _FREE_ARG_ACTS)
            and len(term.args) == 1)


def _not_utf8(p: Path, err: UnicodeDecodeError) -> ScenarioError:
    """The error for a file that is not UTF-8, at the line and column of its first bad byte
    (the file is read again as bytes, to count the lines before it)."""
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


def builtin_scenario_path(name: str) -> Path:
    """The path of a scenario shipped in :mod:`uxo.scenarios` (``"appendix-a-gather"``...)."""
    return Path(__file__).resolve().parent.parent / "scenarios" / f"{name}.toml"


def builtin_scenario(name: str) -> Scenario:
    """Load a shipped scenario by name, e.g. ``builtin_scenario("appendix-a-blowup")``."""
    return load_scenario(builtin_scenario_path(name))


_TOML_WHERE = re.compile(r"\s*\(at line (\d+), column (\d+)\)\s*$")


def parse_scenario(text: str, file: str = "<scenario>", default_name: str = "scenario") -> Scenario:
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
        line, col = _deepest(text)
        raise ScenarioError(
            "an array or inline table is nested too deeply for the TOML reader (this is where "
            "it is deepest)", file=file, line=line, column=col,
            source_line=lines[line - 1] if 0 < line <= len(lines) else None,
        ) from None
    except ValueError:  # Python's limit on the digits of an integer (4300)
        line, col = _long_integer(text)
        raise ScenarioError(
            f"an integer of more than {_int_digits()} digits: no number of a scenario needs so "
            f"many", file=file, line=line, column=col,
            source_line=lines[line - 1] if 0 < line <= len(lines) else None,
        ) from None
    return _Validator(data, _Locator(text), file, default_name).scenario()


def _position(text: str, index: int) -> tuple[int, int]:
    """The line and column (from 1) of ``text[index]``."""
    bol = text.rfind("\n", 0, index) + 1
    return text.count("\n", 0, index) + 1, index - bol + 1


def _int_digits() -> int:
    """Python's limit on the digits of an integer read from text (4300 by default)."""
    return sys.get_int_max_str_digits() or 4300


def _long_integer(text: str) -> tuple[int, int]:
    """Where the first run of more digits than Python reads as an integer is (strings and
    comments are not told apart: such a run is rare anywhere): line 1, column 1 if none."""
    m = re.search(rf"(?<![\w.])[+-]?\d(?:_?\d){{{_int_digits()},}}", text)
    return _position(text, m.start()) if m else (1, 1)


def _deepest(text: str) -> tuple[int, int]:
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
    return _position(text, where)


# --------------------------------------------------------------------------------------
# Finding the line of a key: tomllib gives positions only for syntax errors.

KeyPath = tuple[str | int, ...]


class _Locator:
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
                m = re.match(r"((?:[A-Za-z0-9_-]+|\"[^\"]*\"|'[^']*')(?:\s*\.\s*(?:[A-Za-z0-9_-]+|\"[^\"]*\"|'[^']*'))*)\s*=", stripped)
                if m:
                    path = (*table, *_split_key(m.group(1)))
                    self.where.setdefault(path, (lineno, col))
                    rest = stripped[m.end():]
                    self.value_col.setdefault(path, col + m.end() + len(rest) - len(rest.lstrip()))
                    depth, in_ml = _scan(rest, depth, in_ml)
                    continue
            depth, in_ml = _scan(raw, depth, in_ml)

    def find(self, path: KeyPath, value: bool = False
             ) -> tuple[int | None, int | None, str | None]:
        """The line, column and text of ``path`` (the column of its value if ``value``), or of
        its nearest enclosing key or table."""
        for k in range(len(path), 0, -1):
            hit = self.where.get(path[:k])
            if hit is not None:
                line, col = hit
                if value and k == len(path):
                    col = self.value_col.get(path, col)
                return line, col, self.lines[line - 1]
        # ``robot.start = ...`` at the top level: the first key under ``path``
        under = [hit for p, hit in self.where.items() if len(p) > len(path) and p[: len(path)] == path]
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


# --------------------------------------------------------------------------------------
# Validation


def _type_name(v: object) -> str:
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


def _is_number(v: object) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _short(x: float) -> str:
    """A number as a message shows it: ``1e+308``, ``10000000``; never thousands of digits."""
    if isinstance(x, int) and abs(x) >= 10**15:
        return f"an integer of {len(str(abs(x)))} digits"
    return f"{x:g}" if isinstance(x, float) else str(x)


_ROBOT_FIELDS = {f.name: f for f in fields(RobotSpec)}
_ROBOT_INTS = {"charges", "bang_count"}
# key -> (lowest allowed, whether the lowest itself is allowed)
_ROBOT_MIN: dict[str, tuple[float, bool]] = {
    "speed": (0.0, False),
    "turn_rate": (0.0, False),
    "battery": (0.0, False),
    "battery_start": (0.0, True),
    "battery_low": (0.0, True),
    "drain_per_metre": (0.0, True),
    "drain_per_second": (0.0, True),
    "recharge_rate": (0.0, False),
    "charges": (0.0, True),
    "near": (0.0, False),
    "examine_time": (0.0, True),
    "pick_time": (0.0, True),
    "drop_time": (0.0, True),
    "place_time": (0.0, True),
    "talk_time": (0.0, True),
    "blast_radius": (0.0, False),
    "charge_delay": (0.0, True),
    "bang_count": (0.0, True),
    "bang_interval": (0.0, True),
    "explosion_sense_delay": (0.0, True),
}

# The bounds of what a scenario may ask (documented in the module's docstring): past them a
# value is absurd (a world whose size overflows, hours of BANG lines) and refused at its line.
COORD_LIMIT = 1_000_000.0  # metres: every coordinate lies in [-COORD_LIMIT, COORD_LIMIT]
TIME_LIMIT = 10_000_000.0  # seconds: the longest duration, fault time or command time
RUN_TIME_LIMIT = 500_000.0  # simulated seconds after which a run is cut short ("incomplete")
MAX_ZONES = 1_000
MAX_OBJECTS = 100_000
MAX_FAULTS = 1_000
MAX_COMMANDS = 1_000
MAX_COMMAND_LENGTH = 10_000  # characters of one English command
MAX_NAME_LENGTH = 100  # characters of a zone's name
MAX_NTH = 1_000_000
_RATE = 1_000_000_000.0
# key -> (least, most) beyond the lowest above (``_ROBOT_MIN``)
_ROBOT_RANGE: dict[str, tuple[float, float]] = {
    "heading": (-3600.0, 3600.0),
    "speed": (1e-6, 1_000.0),
    "turn_rate": (1e-6, 1_000_000.0),
    "battery": (1e-6, _RATE),
    "battery_start": (0.0, _RATE),
    "battery_low": (0.0, _RATE),
    "drain_per_metre": (0.0, _RATE),
    "drain_per_second": (0.0, _RATE),
    "recharge_rate": (1e-6, _RATE),
    "charges": (0, 1_000),
    "near": (1e-6, COORD_LIMIT),
    "examine_time": (0.0, TIME_LIMIT),
    "pick_time": (0.0, TIME_LIMIT),
    "drop_time": (0.0, TIME_LIMIT),
    "place_time": (0.0, TIME_LIMIT),
    "talk_time": (0.0, TIME_LIMIT),
    "blast_radius": (1e-6, 4 * COORD_LIMIT),
    "charge_delay": (0.0, TIME_LIMIT),
    "bang_count": (0, 1_000),
    "bang_interval": (0.0, TIME_LIMIT),
    "explosion_sense_delay": (0.0, TIME_LIMIT),
}


class _Validator:
    def __init__(self, data: dict[str, Any], loc: _Locator, file: str, default_name: str):
        self.data = data
        self.loc = loc
        self.file = file
        self.default_name = default_name

    # -- errors ---------------------------------------------------------------------
    def fail(self, message: str, path: KeyPath, key: bool = False) -> ScenarioError:
        """An error located at ``path``'s value (at the key itself if ``key``)."""
        line, col, src = self.loc.find(path, value=not key)
        if line is None:  # a key missing from the top level (or from an empty file)
            line = 1
        return ScenarioError(message, file=self.file, line=line, column=col, source_line=src)

    def check_keys(self, table: Mapping[str, Any], known: Sequence[str], what: str,
                   path: KeyPath, required: Sequence[str] = ()) -> None:
        for key in table:
            if key not in known:
                close = difflib.get_close_matches(key, known, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else f" (known keys: {', '.join(known)})"
                raise self.fail(f"unknown key {key!r} in {what}{hint}", (*path, key), key=True)
        for key in required:
            if key not in table:
                raise self.fail(f"{what} is missing the key {key!r}", path)

    # -- values ---------------------------------------------------------------------
    def number(self, v: object, what: str, path: KeyPath) -> float:
        if not _is_number(v):
            raise self.fail(f"{what} must be a number, not {_type_name(v)}", path)
        try:
            f = float(v)  # type: ignore[arg-type]
        except OverflowError:
            raise self.fail(f"{what} is too large: {_short(v)}", path) from None  # type: ignore[arg-type]
        if not math.isfinite(f):
            raise self.fail(f"{what} must be a finite number, not {v!r}", path)
        return f

    def integer(self, v: object, what: str, path: KeyPath) -> int:
        if not isinstance(v, int) or isinstance(v, bool):
            raise self.fail(f"{what} must be an integer, not {_type_name(v)}", path)
        return v

    def check_range(self, x: float, least: float, most: float, what: str, path: KeyPath) -> None:
        """Refuse ``x`` outside ``[least, most]``, the documented bounds of ``what``."""
        if x < least:
            raise self.fail(f"{what} must be at least {least:g}, not {_short(x)}", path)
        if x > most:
            raise self.fail(f"{what} must be at most {most:g}, not {_short(x)} (the bound of what "
                            f"a scenario may ask)", path)

    def coordinate(self, v: object, what: str, path: KeyPath) -> float:
        """A number of metres within ``COORD_LIMIT`` of the origin."""
        x = self.number(v, what, path)
        if abs(x) > COORD_LIMIT:
            raise self.fail(f"{what}: the coordinate {_short(x)} is out of the world's range: "
                            f"coordinates lie between {-COORD_LIMIT:,.0f} and {COORD_LIMIT:,.0f} "
                            f"metres", path)
        return x

    def count(self, n: int, most: int, what: str, path: KeyPath) -> None:
        """Refuse more than ``most`` of ``what``."""
        if n > most:
            raise self.fail(f"the scenario has {n} {what}: at most {most:,} are allowed", path)

    def string(self, v: object, what: str, path: KeyPath) -> str:
        if not isinstance(v, str):
            raise self.fail(f"{what} must be a string, not {_type_name(v)}", path)
        return v

    def table(self, v: object, what: str, path: KeyPath) -> dict[str, Any]:
        if not isinstance(v, dict):
            raise self.fail(f"{what} must be a table, not {_type_name(v)}", path)
        return v

    def array_of_tables(self, key: str) -> list[dict[str, Any]]:
        v = self.data.get(key, [])
        if not isinstance(v, list) or not all(isinstance(t, dict) for t in v):
            raise self.fail(f"{key!r} must be an array of tables ([[{key}]])", (key,))
        return v

    def point(self, v: object, what: str, path: KeyPath) -> Point:
        if not isinstance(v, list) or len(v) != 2:
            raise self.fail(f"{what} must be a point [x, y], not {_type_name(v)} {v!r}", path)
        return (self.coordinate(v[0], what, path), self.coordinate(v[1], what, path))

    # -- the whole ------------------------------------------------------------------
    def scenario(self) -> Scenario:
        d = self.data
        self.check_keys(d, ("name", "seed", "commands", "knowledge", "robot", "zones", "objects",
                            "faults"), "the scenario", (), required=("robot", "zones"))
        name = self.string(d.get("name", self.default_name), "name", ("name",))
        seed = self.integer(d.get("seed", 0), "seed", ("seed",))
        commands_v = d.get("commands", [])
        if not isinstance(commands_v, list):
            raise self.fail(f"commands must be an array of strings, not {_type_name(commands_v)}",
                            ("commands",))
        self.count(len(commands_v), MAX_COMMANDS, "commands", ("commands",))
        commands = tuple(self.string(c, "each of commands", ("commands",)) for c in commands_v)
        for c in commands:
            if len(c) > MAX_COMMAND_LENGTH:
                raise self.fail(f"commands: a command of {len(c):,} characters: at most "
                                f"{MAX_COMMAND_LENGTH:,} are allowed", ("commands",))
            problem = timed_command_error(c)
            if problem is not None:
                raise self.fail(f"commands: {problem}", ("commands",))
        knowledge = self.string(d.get("knowledge", ""), "knowledge", ("knowledge",))
        if knowledge:
            self.check_knowledge(knowledge)
        robot = self.robot(self.table(d["robot"], "robot", ("robot",)))
        zones = self.zones()
        objects = self.objects(zones)
        faults = self.faults(zones)
        sc = Scenario(name=name, robot=robot, zones=zones, objects=objects, faults=faults,
                      seed=seed, commands=commands, knowledge=knowledge, file=self.file,
                      hide_warning=self.hide_warning(robot))
        return replace(sc, room_warning=self.room_warning(sc), reach_warning=self.reach_warning(sc),
                       carry_warning=self.carry_warning(sc),
                       fault_warnings=self.fault_warnings(sc))

    def fault_warnings(self, sc: Scenario) -> tuple[str, ...]:
        """A warning for each fault whose ``on`` can match no act the robot may do: the
        primitive acts, on each zone for those that take one (``Goto(Z1)``), on anything for
        ``Talk-to`` and ``Wait``, and every primitive act the scenario's knowledge names."""
        possible = _possible_sub_terms(sc)
        out: list[str] = []
        for i, f in enumerate(sc.faults):
            if f.pattern is None:
                continue
            key = pattern_key(f.pattern)
            if key is not None and (key in possible or _free_arg_act(key)):
                continue
            line = self.loc.find(("faults", i, "on"))[0] or f.line or 1
            why = ("it is not a SNePSLOG term" if key is None
                   else "it is neither the term of an act the robot can do nor a part of one")
            out.append(f"{self.file}:{line}: warning: fault #{i + 1} ({f.kind}) can never happen: "
                       f"its 'on' {f.on!r} matches no act: {why} (an act matches when its whole "
                       f"term, or a sub-term or function name of it, is the text after the "
                       f"phase, such as Goto(Z1), Goto, Drop or Talk-to(you); not a piece of "
                       f"the term's text)")
        return tuple(out)

    def check_knowledge(self, knowledge: str) -> None:
        """Parse the SNePSLOG of ``knowledge``; an error is reported at its line in the file."""
        from sneps.snepslog import parse

        try:
            parse(knowledge, file=f"{self.file} (knowledge)")
        except SnepsError as err:
            raise self.knowledge_error(err, knowledge) from None

    def knowledge_error(self, err: SnepsError, knowledge: str) -> ScenarioError:
        """``err``, at a line of the knowledge string, moved to its line in the file, when the
        file's text there is the string's text (no escapes or line continuations in between);
        else left at its line in the string (``FILE (knowledge):LINE``)."""
        moved = self.knowledge_error_in_file(err, knowledge)
        if moved is not None:
            return moved
        return ScenarioError(err.message, file=err.file, line=err.line, column=err.column,
                             source_line=err.source_line)

    def knowledge_error_in_file(self, err: SnepsError, knowledge: str) -> ScenarioError | None:
        """``err`` at its line (and column) in the file, or ``None`` if that cannot be told."""
        start = self.loc.where.get(("knowledge",))
        vcol = self.loc.value_col.get(("knowledge",))
        if start is None or vcol is None or err.line is None:
            return None
        first = self.loc.lines[start[0] - 1]
        value = first[vcol - 1 :]
        quote = 3 if value.startswith(('"""', "'''")) else 1
        if quote == 3 and not value[3:]:
            line0, col0 = start[0] + 1, 1  # the newline right after """ is not in the string
        else:
            line0, col0 = start[0], vcol + quote
        line = line0 + err.line - 1
        col_shift = col0 - 1 if err.line == 1 else 0
        inner = knowledge.splitlines()
        if not (0 < err.line <= len(inner) and 0 < line <= len(self.loc.lines)):
            return None
        src = self.loc.lines[line - 1]
        if src[col_shift : col_shift + len(inner[err.line - 1])] != inner[err.line - 1]:
            return None
        column = None if err.column is None else err.column + col_shift
        return ScenarioError(err.message, file=self.file, line=line, column=column, source_line=src)

    def hide_warning(self, robot: RobotSpec) -> str | None:
        """The warning that the robot cannot get out of its own blast before the bang."""
        need = (robot.blast_radius + _HIDE_MARGIN) / robot.speed + _HIDE_TURN / robot.turn_rate
        if robot.charge_delay >= need:
            return None
        given = [k for k in ("charge_delay", "blast_radius", "speed") if k in self.data.get("robot", {})]
        line = self.loc.find(("robot", given[0]) if given else ("robot",))[0]
        where = self.file if line is None else f"{self.file}:{line}"
        return (f"{where}: warning: robot.charge_delay ({robot.charge_delay:g} s) is too short for "
                f"the robot to hide: at robot.speed {robot.speed:g} m/s it needs some {need:.0f} s "
                f"to get robot.blast_radius ({robot.blast_radius:g} m) away from a charge it has "
                f"placed, so every blow-up catches it in its own blast (make charge_delay longer, "
                f"speed higher or blast_radius smaller)")

    def room_warning(self, sc: Scenario) -> str | None:
        """The warning that a UXO of a field lies where the world (the smallest rectangle
        holding every zone, object and the start) has no point farther than the blast radius
        from it: the robot cannot hide from a charge placed on it (the farthest point of the
        world from the UXO is one of the world's corners)."""
        b, radius = sc.bounds, sc.robot.blast_radius
        corners = ((b.x0, b.y0), (b.x0, b.y1), (b.x1, b.y0), (b.x1, b.y1))
        fields = sc.zones_with_role("field")
        trapped = [i for i, o in enumerate(sc.objects)
                   if o.kind == "uxo" and any(z.contains(o.at) for z in fields)
                   and max(math.dist(o.at, c) for c in corners) <= radius]
        if not trapped:
            return None
        first = trapped[0]
        at = sc.objects[first].at
        line = self.loc.find(("objects", first, "at"))[0] or 1
        others = f" (and {len(trapped) - 1} more UXOs)" if len(trapped) > 1 else ""
        return (f"{self.file}:{line}: warning: no point of the world is more than "
                f"robot.blast_radius ({radius:g} m) from the UXO at ({at[0]:g}, {at[1]:g}) "
                f"(object #{first + 1}){others}: the world spans only [{b.x0:g}, {b.y0:g}, "
                f"{b.x1:g}, {b.y1:g}], so the robot has nowhere to hide from a charge it "
                f"places on it and is caught in its own blast (make a zone reach farther, or "
                f"blast_radius smaller)")

    def reach_warning(self, sc: Scenario) -> str | None:
        """The warning that an object of a field lies farther from every recharging station
        than the battery takes the robot: from full to the low mark (it goes low on every
        run out before it gets there, and gives its task up), or from the mark to flat (a
        low reading there leaves too little to get back)."""
        r = sc.robot
        stations = sc.zones_with_role("recharge")
        fields = sc.zones_with_role("field")
        if not stations or r.drain_per_metre <= 0:
            return None
        out_range = (r.battery - r.battery_low) / r.drain_per_metre
        back_range = r.battery_low / r.drain_per_metre
        far: list[tuple[int, float]] = []
        for i, o in enumerate(sc.objects):
            if any(z.contains(o.at) for z in fields):
                d = min(math.dist(o.at, z.nearest(o.at)) for z in stations)
                if d > min(out_range, back_range):
                    far.append((i, d))
        if not far:
            return None
        first, d = far[0]
        at = sc.objects[first].at
        line = self.loc.find(("objects", first, "at"))[0] or 1
        others = f" (and {len(far) - 1} more objects)" if len(far) > 1 else ""
        if d > out_range:
            why = (f"the battery takes the robot only {out_range:.0f} m from full to its low mark, "
                   f"so it goes low on the way there each time and gives its task up")
        else:
            why = (f"at the low mark the battery has only {back_range:.0f} m of driving left, so "
                   f"a low reading near it leaves too little to get back, and the battery goes flat")
        return (f"{self.file}:{line}: warning: the object at ({at[0]:g}, {at[1]:g}) (object "
                f"#{first + 1}){others} is {d:.0f} m from the nearest recharging station: {why} "
                f"(make robot.battery larger, battery_low or drain_per_metre smaller)")

    def carry_warning(self, sc: Scenario) -> str | None:
        """The warning that a UXO of a field, carried to the nearest drop-off zone when the
        field is cleared, leaves the robot farther from every recharging station than the
        battery takes it from its low mark: a low reading at the UXO (or on the way to the
        drop-off) leaves too little to get back, and the battery goes flat. Only UXOs the
        plain reach warning (:meth:`reach_warning`) says nothing of are counted."""
        r = sc.robot
        stations = sc.zones_with_role("recharge")
        drop_offs = sc.zones_with_role("drop-off")
        fields = sc.zones_with_role("field")
        if not stations or not drop_offs or r.drain_per_metre <= 0:
            return None
        out_range = (r.battery - r.battery_low) / r.drain_per_metre
        back_range = r.battery_low / r.drain_per_metre
        far: list[tuple[int, float, Zone]] = []
        for i, o in enumerate(sc.objects):
            if o.kind != "uxo" or not any(z.contains(o.at) for z in fields):
                continue
            direct = min(math.dist(o.at, z.nearest(o.at)) for z in stations)
            if direct > min(out_range, back_range):
                continue  # the reach warning speaks of it
            drop = min(drop_offs, key=lambda z: math.dist(o.at, z.nearest(o.at)))
            there = drop.nearest(o.at)
            trip = math.dist(o.at, there) + min(math.dist(there, z.nearest(there)) for z in stations)
            if trip > back_range:
                far.append((i, trip, drop))
        if not far:
            return None
        first, trip, drop = far[0]
        at = sc.objects[first].at
        line = self.loc.find(("objects", first, "at"))[0] or 1
        others = f" (and {len(far) - 1} more UXOs)" if len(far) > 1 else ""
        return (f"{self.file}:{line}: warning: the UXO at ({at[0]:g}, {at[1]:g}) (object "
                f"#{first + 1}){others} is {trip:.0f} m from the nearest recharging station by "
                f"way of the drop-off zone {drop.name}, where the robot carries it first: at the "
                f"low mark the battery has only {back_range:.0f} m of driving left, so a low "
                f"reading on that trip leaves too little to get back, and the battery goes flat "
                f"(make robot.battery_low larger, or drain_per_metre smaller)")

    def robot(self, t: dict[str, Any]) -> RobotSpec:
        self.check_keys(t, list(_ROBOT_FIELDS), "[robot]", ("robot",), required=("start",))
        values: dict[str, Any] = {}
        for key, v in t.items():
            path = ("robot", key)
            what = f"robot.{key}"
            if key == "start":
                values[key] = self.point(v, what, path)
            elif key == "search_order":
                s = self.string(v, what, path)
                if s not in SEARCH_ORDERS:
                    raise self.fail(f"{what} must be one of {', '.join(SEARCH_ORDERS)}, not {s!r}",
                                    path)
                values[key] = s
            elif key in _ROBOT_INTS:
                values[key] = self.integer(v, what, path)
            else:
                values[key] = self.number(v, what, path)
            lo = _ROBOT_MIN.get(key)
            if lo is not None:
                low, inclusive = lo
                x = values[key]
                if x < low or (x == low and not inclusive):
                    cmp = "at least" if inclusive else "more than"
                    raise self.fail(f"{what} must be {cmp} {low:g}, not {x!r}", path)
            bounds = _ROBOT_RANGE.get(key)
            if bounds is not None:
                self.check_range(values[key], bounds[0], bounds[1], what, path)
        spec = RobotSpec(**values)
        if spec.battery_low >= spec.battery:
            raise self.fail(f"robot.battery_low ({spec.battery_low:g}) must be under the battery's "
                            f"capacity ({spec.battery:g})", ("robot", "battery_low"))
        if spec.battery_start is not None and spec.battery_start > spec.battery:
            raise self.fail(f"robot.battery_start ({spec.battery_start:g}) is more than the "
                            f"battery's capacity ({spec.battery:g})", ("robot", "battery_start"))
        return spec

    def zones(self) -> tuple[Zone, ...]:
        tables = self.array_of_tables("zones")
        if not tables:
            raise self.fail("the scenario has no [[zones]]", ("zones",))
        self.count(len(tables), MAX_ZONES, "zones", ("zones",))
        out: list[Zone] = []
        seen: set[str] = set()
        for i, t in enumerate(tables):
            path: KeyPath = ("zones", i)
            self.check_keys(t, ("name", "role", "area"), f"zone #{i + 1}", path,
                            required=("name", "role", "area"))
            name = self.string(t["name"], f"zone #{i + 1}'s name", (*path, "name"))
            if not _NAME_RE.match(name):
                raise self.fail(f"zone name {name!r} must be an identifier (a letter, then "
                                "letters, digits, '-' or '_')", (*path, "name"))
            if len(name) > MAX_NAME_LENGTH:
                raise self.fail(f"zone name {name[:20]!r}... is {len(name)} characters long: at "
                                f"most {MAX_NAME_LENGTH} are allowed", (*path, "name"))
            unreadable = _unreadable_name(name)
            if unreadable is not None:
                raise self.fail(f"zone name {name!r} {unreadable}; rename it (e.g. "
                                f"{name.capitalize()!r} or 'Z1')", (*path, "name"))
            if name in ROLES:
                if t.get("role") == name:
                    why = (f"the agent would believe Role({name}, {name}), and SNePS never binds "
                           "two variables of one rule (Role(z, r)) to the same term, so it could "
                           "not reason about this zone")
                else:
                    why = (f"the agent's knowledge uses {name!r} as the term for that role "
                           f"(At({name})), so this zone would be taken for it")
                raise self.fail(f"zone name {name!r} is a role name: {why}; rename it (e.g. "
                                f"{name.capitalize()!r} or 'Z1')", (*path, "name"))
            if name in seen:
                raise self.fail(f"two zones are named {name!r}", (*path, "name"))
            seen.add(name)
            role = self.string(t["role"], f"zone {name}'s role", (*path, "role"))
            if role not in ROLES:
                close = difflib.get_close_matches(role, ROLES, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise self.fail(f"zone {name} has the unknown role {role!r} (roles: "
                                f"{', '.join(ROLES)}){hint}", (*path, "role"))
            a = t["area"]
            what = f"zone {name}'s area"
            if not isinstance(a, list) or len(a) != 4:
                raise self.fail(f"{what} must be [x0, y0, x1, y1], not {_type_name(a)} {a!r}",
                                (*path, "area"))
            x0, y0, x1, y1 = (self.coordinate(v, what, (*path, "area")) for v in a)
            if x1 <= x0 or y1 <= y0:
                raise self.fail(f"zone {name} has zero or negative size: {what} [x0, y0, x1, y1] "
                                f"needs x0 < x1 and y0 < y1, got {a!r}", (*path, "area"))
            out.append(Zone(name, role, Rect(x0, y0, x1, y1)))
        return tuple(out)

    def objects(self, zones: Sequence[Zone]) -> tuple[ObjectSpec, ...]:
        out: list[ObjectSpec] = []
        tables = self.array_of_tables("objects")
        self.count(len(tables), MAX_OBJECTS, "objects", ("objects",))
        for i, t in enumerate(tables):
            path: KeyPath = ("objects", i)
            what = f"object #{i + 1}"
            self.check_keys(t, ("kind", "at"), what, path, required=("kind", "at"))
            kind = self.string(t["kind"], f"{what}'s kind", (*path, "kind"))
            if kind not in KINDS:
                raise self.fail(f"{what} has the unknown kind {kind!r} (kinds: uxo, clutter)",
                                (*path, "kind"))
            at = self.point(t["at"], f"{what}'s position", (*path, "at"))
            if not any(z.contains(at) for z in zones):
                raise self.fail(f"{what} at ({at[0]:g}, {at[1]:g}) lies outside every zone",
                                (*path, "at"))
            out.append(ObjectSpec(kind, at))
        return tuple(out)

    def faults(self, zones: Sequence[Zone]) -> tuple[Fault, ...]:
        out: list[Fault] = []
        tables = self.array_of_tables("faults")
        self.count(len(tables), MAX_FAULTS, "faults", ("faults",))
        for i, t in enumerate(tables):
            path: KeyPath = ("faults", i)
            what = f"fault #{i + 1}"
            self.check_keys(t, ("kind", "at", "on", "nth", "after"), what, path,
                            required=("kind",))
            kind = self.string(t["kind"], f"{what}'s kind", (*path, "kind"))
            if kind not in FAULT_KINDS:
                close = difflib.get_close_matches(kind, FAULT_KINDS, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise self.fail(f"{what} has the unknown kind {kind!r} (kinds: "
                                f"{', '.join(FAULT_KINDS)}){hint}", (*path, "kind"))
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
                if at < 0:
                    raise self.fail(f"{what}'s time must not be negative, got {at:g}",
                                    (*path, "at"))
                self.check_range(at, 0.0, TIME_LIMIT, f"{what}'s time", (*path, "at"))
                out.append(Fault(kind, at=at, line=line))
                continue
            on = self.string(t["on"], f"{what}'s 'on'", (*path, "on"))
            self.check_on(on, what, zones, (*path, "on"))
            nth = self.integer(t.get("nth", 1), f"{what}'s nth", (*path, "nth"))
            if nth < 1:
                raise self.fail(f"{what}'s nth must be 1 or more, got {_short(nth)}", (*path, "nth"))
            self.check_range(nth, 1, MAX_NTH, f"{what}'s nth", (*path, "nth"))
            after = self.number(t.get("after", 0.0), f"{what}'s after", (*path, "after"))
            if after < 0:
                raise self.fail(f"{what}'s after must not be negative, got {after:g}",
                                (*path, "after"))
            self.check_range(after, 0.0, TIME_LIMIT, f"{what}'s after", (*path, "after"))
            out.append(Fault(kind, on=on, nth=nth, after=after, line=line))
        return tuple(out)

    def check_on(self, on: str, what: str, zones: Sequence[Zone], path: KeyPath) -> None:
        phase, sep, text = on.partition(":")
        if not sep or phase.strip().lower() not in ("start", "end") or not text.strip():
            raise self.fail(f"{what}'s 'on' must be \"start:ACT\" or \"end:ACT\", not {on!r}", path)
        t = text.strip().lower()
        terms = [a.lower() for a in ACT_NAMES]
        terms += [f"{a}({z.name})".lower() for a in _ZONE_ACTS for z in zones]
        if any(t in term for term in terms):
            return
        if any(t.startswith(f"{a.lower()}(") for a in _FREE_ARG_ACTS):
            return
        m = re.match(r"([a-z-]+)\(([^)]*)\)?", t)
        if m and m.group(1) in (a.lower() for a in _ZONE_ACTS):
            raise self.fail(f"{what}'s 'on' names no act: no zone is named "
                            f"{text.strip()[m.start(2):m.end(2)]!r} "
                            f"(zones: {', '.join(z.name for z in zones)})", path)
        raise self.fail(f"{what}'s 'on' names no act: {text.strip()!r} is part of no act term "
                        f"(acts: {', '.join(ACT_NAMES)})", path)
