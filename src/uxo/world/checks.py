"""The checks of a scenario's values: its bounds, zones, objects in zones, faults, commands.

The same for a file (:mod:`uxo.world.load` calls each as it reads) and for a
:class:`~uxo.world.spec.Scenario` built in code (:func:`check_scenario`). Each check raises
the error its ``fail`` makes, located at the key it is about. The bounds are documented in
``docs/scenarios.md``; what the agent's side checks too comes in as a :class:`Vetting`.

Beside the errors, the warnings of a world that loads but where a mission cannot succeed
whatever the agent does (:func:`charges_warning`, :func:`time_warning`): the agent's side
(:func:`uxo.scenario.warnings`) says which missions the commands give and adds them to its
own warnings, each ``FILE:LINE: warning: ...`` at the key it is about.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import fields
from typing import Any, Protocol

from uxo.world.errors import ScenarioError
from uxo.world.geometry import Point, Rect
from uxo.world.locate import Locator, line_of
from uxo.world.spec import (
    ACT_NAMES,
    FAULT_KINDS,
    KINDS,
    ROLES,
    SEARCH_ORDERS,
    Fault,
    KeyPath,
    RobotSpec,
    Scenario,
    Zone,
)

_ZONE_ACTS = ("Goto", "Turn-to", "Search")
_FREE_ARG_ACTS = ("Talk-to", "Wait")
_NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_-]*\Z")

Fail = Callable[[str, KeyPath], ScenarioError]
"""Makes the error of a message at a key of the scenario (located as well as can be)."""


class Vetting(Protocol):
    """What the agent's side checks as a scenario is read: each says why not, or ``None``."""

    def zone_name(self, name: str) -> str | None:
        """Why ``name`` cannot name a zone in the agent's acts."""

    def command(self, command: str) -> str | None:
        """Why ``command`` is not a well-formed command (a bad ``@T``)."""

    def knowledge(self, knowledge: str, file: str, loc: Locator | None) -> ScenarioError | None:
        """The error of the scenario's SNePSLOG knowledge, at its line in the file if ``loc``."""


def short(x: float) -> str:
    """A number as a message shows it: ``1e+308``, ``10000000``; never thousands of digits."""
    if isinstance(x, int) and abs(x) >= 10**15:
        return f"an integer of {len(str(abs(x)))} digits"
    return f"{x:g}" if isinstance(x, float) else str(x)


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

# The bounds of what a scenario may ask (documented in ``docs/scenarios.md``): past them a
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





# --------------------------------------------------------------------------------------
# The checks of values, for a file and for a scenario built in code


def check_range(x: float, least: float, most: float, what: str, path: KeyPath,
                fail: Fail) -> None:
    """Refuse ``x`` outside ``[least, most]``, the documented bounds of ``what``."""
    if x < least:
        raise fail(f"{what} must be at least {least:g}, not {short(x)}", path)
    if x > most:
        raise fail(f"{what} must be at most {most:g}, not {short(x)} (the bound of what "
                   f"a scenario may ask)", path)


def check_coordinate(x: float, what: str, path: KeyPath, fail: Fail) -> None:
    """Refuse a coordinate farther than ``COORD_LIMIT`` from the origin."""
    if abs(x) > COORD_LIMIT:
        raise fail(f"{what}: the coordinate {short(x)} is out of the world's range: "
                   f"coordinates lie between {-COORD_LIMIT:,.0f} and {COORD_LIMIT:,.0f} "
                   f"metres", path)


def check_count(n: int, most: int, what: str, path: KeyPath, fail: Fail) -> None:
    """Refuse more than ``most`` of ``what``."""
    if n > most:
        raise fail(f"the scenario has {n} {what}: at most {most:,} are allowed", path)


def check_robot_value(key: str, x: Any, fail: Fail) -> None:
    """Refuse a value of the robot's ``key`` out of its bounds."""
    path, what = ("robot", key), f"robot.{key}"
    if key == "search_order":
        if x not in SEARCH_ORDERS:
            raise fail(f"{what} must be one of {', '.join(SEARCH_ORDERS)}, not {x!r}", path)
        return
    if key == "start":
        for c in x:
            check_coordinate(c, what, path, fail)
        return
    lo = _ROBOT_MIN.get(key)
    if lo is not None:
        low, inclusive = lo
        if x < low or (x == low and not inclusive):
            cmp = "at least" if inclusive else "more than"
            raise fail(f"{what} must be {cmp} {low:g}, not {x!r}", path)
    bounds = _ROBOT_RANGE.get(key)
    if bounds is not None:
        check_range(x, bounds[0], bounds[1], what, path, fail)


def check_robot(spec: RobotSpec, fail: Fail) -> None:
    """Refuse a battery whose low mark or start is not under its capacity."""
    if spec.battery_low >= spec.battery:
        raise fail(f"robot.battery_low ({spec.battery_low:g}) must be under the battery's "
                   f"capacity ({spec.battery:g})", ("robot", "battery_low"))
    if spec.battery_start is not None and spec.battery_start > spec.battery:
        raise fail(f"robot.battery_start ({spec.battery_start:g}) is more than the "
                   f"battery's capacity ({spec.battery:g})", ("robot", "battery_start"))


def check_zone_name(name: str, role: object, seen: set[str], path: KeyPath, fail: Fail,
                    vet: Vetting | None) -> None:
    """Refuse a zone name that is no identifier, too long, a role's, or taken (and add it)."""
    if not _NAME_RE.match(name):
        raise fail(f"zone name {name!r} must be an identifier (a letter, then "
                   "letters, digits, '-' or '_')", path)
    if len(name) > MAX_NAME_LENGTH:
        raise fail(f"zone name {name[:20]!r}... is {len(name)} characters long: at "
                   f"most {MAX_NAME_LENGTH} are allowed", path)
    unreadable = None if vet is None else vet.zone_name(name)
    if unreadable is not None:
        raise fail(f"zone name {name!r} {unreadable}; rename it (e.g. "
                   f"{name.capitalize()!r} or 'Z1')", path)
    if name in ROLES:
        if role == name:
            why = (f"the agent would believe Role({name}, {name}), and SNePS never binds "
                   "two variables of one rule (Role(z, r)) to the same term, so it could "
                   "not reason about this zone")
        else:
            why = (f"the agent's knowledge uses {name!r} as the term for that role "
                   f"(At({name})), so this zone would be taken for it")
        raise fail(f"zone name {name!r} is a role name: {why}; rename it (e.g. "
                   f"{name.capitalize()!r} or 'Z1')", path)
    if name in seen:
        raise fail(f"two zones are named {name!r}", path)
    seen.add(name)


def check_role(name: str, role: str, path: KeyPath, fail: Fail) -> None:
    """Refuse a role that is none of :data:`ROLES`."""
    if role not in ROLES:
        from difflib import get_close_matches  # an error's hint: imported only then

        close = get_close_matches(role, ROLES, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise fail(f"zone {name} has the unknown role {role!r} (roles: "
                   f"{', '.join(ROLES)}){hint}", path)


def check_area(name: str, area: Rect, written: object, path: KeyPath, fail: Fail) -> None:
    """Refuse an area out of the world's range or of zero or negative size."""
    for c in (area.x0, area.y0, area.x1, area.y1):
        check_coordinate(c, f"zone {name}'s area", path, fail)
    if area.x1 <= area.x0 or area.y1 <= area.y0:
        raise fail(f"zone {name} has zero or negative size: zone {name}'s area [x0, y0, x1, y1] "
                   f"needs x0 < x1 and y0 < y1, got {written!r}", path)


def check_object_kind(what: str, kind: str, path: KeyPath, fail: Fail) -> None:
    """Refuse a kind of object that is none of :data:`KINDS`."""
    if kind not in KINDS:
        raise fail(f"{what} has the unknown kind {kind!r} (kinds: uxo, clutter)", path)


def check_object_place(what: str, at: Point, zones: Sequence[Zone], path: KeyPath,
                       fail: Fail) -> None:
    """Refuse an object out of the world's range or outside every zone."""
    for c in at:
        check_coordinate(c, f"{what}'s position", path, fail)
    if not any(z.contains(at) for z in zones):
        raise fail(f"{what} at ({at[0]:g}, {at[1]:g}) lies outside every zone", path)


def check_fault_kind(what: str, kind: str, path: KeyPath, fail: Fail) -> None:
    """Refuse a kind of fault that is none of :data:`FAULT_KINDS`."""
    if kind not in FAULT_KINDS:
        from difflib import get_close_matches  # an error's hint: imported only then

        close = get_close_matches(kind, FAULT_KINDS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise fail(f"{what} has the unknown kind {kind!r} (kinds: "
                   f"{', '.join(FAULT_KINDS)}){hint}", path)


def check_fault_time(what: str, at: float, path: KeyPath, fail: Fail) -> None:
    """Refuse a fault's time (``at``) out of its bounds."""
    if at < 0:
        raise fail(f"{what}'s time must not be negative, got {at:g}", path)
    check_range(at, 0.0, TIME_LIMIT, f"{what}'s time", path, fail)


def check_nth(what: str, nth: int, path: KeyPath, fail: Fail) -> None:
    """Refuse a fault's ``nth`` out of its bounds."""
    if nth < 1:
        raise fail(f"{what}'s nth must be 1 or more, got {short(nth)}", path)
    check_range(nth, 1, MAX_NTH, f"{what}'s nth", path, fail)


def check_after(what: str, after: float, path: KeyPath, fail: Fail) -> None:
    """Refuse a fault's ``after`` out of its bounds."""
    if after < 0:
        raise fail(f"{what}'s after must not be negative, got {after:g}", path)
    check_range(after, 0.0, TIME_LIMIT, f"{what}'s after", path, fail)


def check_on(on: str, what: str, zones: Sequence[Zone], path: KeyPath, fail: Fail) -> None:
    """Refuse a fault's ``on`` that is not ``PHASE:ACT`` with ACT part of an act's term."""
    phase, sep, text = on.partition(":")
    if not sep or phase.strip().lower() not in ("start", "end") or not text.strip():
        raise fail(f"{what}'s 'on' must be \"start:ACT\" or \"end:ACT\", not {on!r}", path)
    t = text.strip().lower()
    terms = [a.lower() for a in ACT_NAMES]
    terms += [f"{a}({z.name})".lower() for a in _ZONE_ACTS for z in zones]
    if any(t in term for term in terms):
        return
    if any(t.startswith(f"{a.lower()}(") for a in _FREE_ARG_ACTS):
        return
    m = re.match(r"([a-z-]+)\(([^)]*)\)?", t)
    if m and m.group(1) in (a.lower() for a in _ZONE_ACTS):
        raise fail(f"{what}'s 'on' names no act: no zone is named "
                   f"{text.strip()[m.start(2):m.end(2)]!r} "
                   f"(zones: {', '.join(z.name for z in zones)})", path)
    raise fail(f"{what}'s 'on' names no act: {text.strip()!r} is part of no act term "
               f"(acts: {', '.join(ACT_NAMES)})", path)


def check_commands(commands: Sequence[str], fail: Fail, vet: Vetting | None) -> None:
    """Refuse too many commands, one too long, or a bad ``@T`` (by ``vet``)."""
    check_count(len(commands), MAX_COMMANDS, "commands", ("commands",), fail)
    for c in commands:
        if len(c) > MAX_COMMAND_LENGTH:
            raise fail(f"commands: a command of {len(c):,} characters: at most "
                       f"{MAX_COMMAND_LENGTH:,} are allowed", ("commands",))
        problem = None if vet is None else vet.command(c)
        if problem is not None:
            raise fail(f"commands: {problem}", ("commands",))


def _check_fault(i: int, f: Fault, zones: Sequence[Zone], fail: Fail) -> None:
    path: KeyPath = ("faults", i)
    what = f"fault #{i + 1}"
    check_fault_kind(what, f.kind, (*path, "kind"), fail)
    if (f.at is None) == (f.on is None):
        raise fail(f"{what} ({f.kind}) needs exactly one of 'at' (a time) and 'on' "
                   f"(an act's start or end), not {'neither' if f.at is None else 'both'}", path)
    if f.at is not None:
        check_fault_time(what, f.at, (*path, "at"), fail)
    elif f.on is not None:
        check_on(f.on, what, zones, (*path, "on"), fail)
        check_nth(what, f.nth, (*path, "nth"), fail)
        check_after(what, f.after, (*path, "after"), fail)


def check_scenario(sc: Scenario, vet: Vetting | None = None) -> Scenario:
    """Check a scenario built in code (or changed with ``dataclasses.replace``) as a file is.

    Bounds, zone names and roles, objects in zones, faults, commands (errors at the lines of
    ``sc.lines`` when it has them). Returns ``sc``; the knowledge is ``vet``'s.
    """
    file = sc.file or sc.name

    def fail(message: str, path: KeyPath) -> ScenarioError:
        return ScenarioError(message, file=file, line=line_of(sc.lines, path))

    check_commands(sc.commands, fail, vet)
    if sc.knowledge and vet is not None:
        err = vet.knowledge(sc.knowledge, file, None)
        if err is not None:
            raise err
    for spec_field in fields(RobotSpec):
        value = getattr(sc.robot, spec_field.name)
        if value is not None:
            check_robot_value(spec_field.name, value, fail)
    check_robot(sc.robot, fail)
    if not sc.zones:
        raise fail("the scenario has no [[zones]]", ("zones",))
    check_count(len(sc.zones), MAX_ZONES, "zones", ("zones",), fail)
    seen: set[str] = set()
    for i, z in enumerate(sc.zones):
        check_zone_name(z.name, z.role, seen, ("zones", i, "name"), fail, vet)
        check_role(z.name, z.role, ("zones", i, "role"), fail)
        area = z.area
        check_area(z.name, area, [area.x0, area.y0, area.x1, area.y1], ("zones", i, "area"), fail)
    check_count(len(sc.objects), MAX_OBJECTS, "objects", ("objects",), fail)
    for i, o in enumerate(sc.objects):
        check_object_kind(f"object #{i + 1}", o.kind, ("objects", i, "kind"), fail)
        check_object_place(f"object #{i + 1}", o.at, sc.zones, ("objects", i, "at"), fail)
    check_count(len(sc.faults), MAX_FAULTS, "faults", ("faults",), fail)
    for i, f in enumerate(sc.faults):
        _check_fault(i, f, sc.zones, fail)
    return sc


# --------------------------------------------------------------------------------------
# Warnings: worlds where a mission cannot succeed, whatever the agent does


def _where(sc: Scenario, path: KeyPath) -> str:
    """``FILE:LINE`` of ``path``, or the scenario's name for one built in code.

    The line is that of the nearest key above ``path`` that the file has; line 1 if none.
    """
    if sc.file is None:
        return sc.name
    while path and line_of(sc.lines, path) is None:
        path = path[:-1]
    return f"{sc.file}:{line_of(sc.lines, path) or 1}"


def _uxos_in_fields(sc: Scenario) -> list[int]:
    """The indexes of the UXOs that lie in a field (the ones a mission has to deal with)."""
    fields_ = sc.zones_with_role("field")
    return [i for i, o in enumerate(sc.objects)
            if o.kind == "uxo" and any(z.contains(o.at) for z in fields_)]


def _apart(sc: Scenario, uxos: list[int]) -> int:
    """How many of ``uxos`` lie more than twice the blast radius from each other.

    Chosen in file order: no one charge, set on a UXO, can destroy two of them, so each needs
    its own.
    """
    reach = 2 * sc.robot.blast_radius
    chosen: list[Point] = []
    for i in uxos:
        at = sc.objects[i].at
        if all(math.dist(at, c) > reach for c in chosen):
            chosen.append(at)
    return len(chosen)


def charges_warning(sc: Scenario) -> str | None:
    """The warning that the robot has fewer charges than its fields have UXOs, if it has.

    The UXOs count with the ``dud-charge`` faults, each of which wastes one when it happens, so that
    blowing them all up can succeed only if blasts destroy UXOs near the ones they are set on, and
    cannot at all when more of them lie twice the blast radius apart than there are charges.
    """
    uxos = _uxos_in_fields(sc)
    charges = sc.robot.charges
    duds = sum(1 for f in sc.faults if f.kind == "dud-charge")
    if charges >= len(uxos) + duds:
        return None
    apart = _apart(sc, uxos)
    radius = sc.robot.blast_radius
    n = len(uxos)
    with_duds = (f" and {duds} dud-charge fault{'s' if duds > 1 else ''}, each wasting a "
                 f"charge when it happens" if duds else "")
    if charges < apart:
        why = (f"blowing them up cannot succeed: {apart} of them lie more than twice "
               f"robot.blast_radius ({radius:g} m) from each other, so each needs a charge of "
               f"its own, and the robot runs out with UXOs left")
    else:
        why = (f"blowing them all up can succeed only if blasts destroy UXOs within "
               f"robot.blast_radius ({radius:g} m) of the ones the charges are set on; else "
               f"the robot runs out of charges with UXOs left")
    return (f"{_where(sc, ('robot', 'charges'))}: warning: robot.charges is {charges}, for "
            f"{n} UXO{'' if n == 1 else 's'} in the fields{with_duds}: {why} (give "
            f"robot.charges at least {n + duds})")


def time_warning(sc: Scenario, limit: float, *, gathering: bool) -> str | None:
    """The warning that the mission cannot be done within ``limit`` simulated seconds.

    ``limit`` is the run's limit, when it is cut short. Clearing the fields takes at least, for each
    UXO, picking it up, carrying it to the nearest drop-off zone (the robot carries one at a time)
    and dropping it; any mission takes at least driving to the farthest UXO.
    """
    uxos = _uxos_in_fields(sc)
    r = sc.robot
    if not uxos:
        return None
    drop_offs = sc.zones_with_role("drop-off")
    start = r.start
    farthest = max(uxos, key=lambda i: math.dist(start, sc.objects[i].at))
    least = math.dist(start, sc.objects[farthest].at) / r.speed
    what = f"driving to the UXO at object #{farthest + 1}"
    if gathering and drop_offs:
        carry = sum(min(math.dist(sc.objects[i].at, z.nearest(sc.objects[i].at))
                        for z in drop_offs) for i in uxos)
        gather = carry / r.speed + len(uxos) * (r.pick_time + r.drop_time)
        if gather > least:
            least = gather
            what = (f"picking up each of the {len(uxos)} UXOs, carrying it to the nearest "
                    f"drop-off zone at robot.speed {r.speed:g} m/s and dropping it")
    if least <= limit:
        return None
    return (f"{_where(sc, ('robot', 'speed'))}: warning: the mission cannot be done within "
            f"the run's limit of {limit:g} s of simulated time: {what} alone takes at least "
            f"{least:.0f} s, so the run is cut short before it ends (make the world smaller, "
            f"or robot.speed higher)")
