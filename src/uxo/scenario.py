"""What a scenario says to the agent: its commands, its knowledge, and the warnings of both.

The world (:mod:`uxo.world`) knows the zones, the objects, the robot and the faults; this
module knows the rest, which is the agent's: the ``@T`` prefix of timed commands
(:func:`timed`, parsed here only), the scenario's SNePSLOG knowledge and the zone names
SNePSLOG must read back (:data:`AGENT_VETTING`), and the English warnings of a scenario for
the commands it is given (:func:`warnings`). :func:`load_scenario`, :func:`parse_scenario`
and :func:`builtin_scenario` read a scenario with all of it checked; :func:`validate`
checks a scenario built in code the same way.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Sequence
from pathlib import Path

from sneps.errors import SnepsError
from sneps.terms import App, Term
from uxo.world.act_match import pattern_key, read_term, sub_terms
from uxo.world.checks import (
    RUN_TIME_LIMIT,
    TIME_LIMIT,
    charges_warning,
    check_scenario,
    time_warning,
)
from uxo.world.errors import ScenarioError
from uxo.world.load import builtin_scenario_path, read_scenario, read_scenario_file
from uxo.world.locate import Locator, line_of
from uxo.world.spec import ACT_NAMES, KeyPath, RobotSpec, Scenario, Zone

__all__ = [
    "AGENT_VETTING",
    "builtin_scenario",
    "builtin_scenario_path",
    "involves_blowing_up",
    "load_scenario",
    "parse_scenario",
    "timed",
    "timed_command_error",
    "validate",
    "warnings",
]

_ZONE_ACTS = ("Goto", "Turn-to", "Search")
_FREE_ARG_ACTS = ("Talk-to", "Wait")
# Metres beyond the blast radius where hiding ends (``uxo.world.world.SAFE_MARGIN``), and
# the longest turn (degrees) before the robot drives away from its charge.
_HIDE_MARGIN = 0.5
_HIDE_TURN = 180.0
# English commands and knowledge that mean blowing something up, or gathering.
_BLOWUP_RE = re.compile(r"\bblow\b|\b(?:place|set)\s+a\s+charge\b", re.IGNORECASE)
_BLOWUP_ACTS = ("blow-up", "place-charge", "hide")
_GATHER_RE = re.compile(r"\b(?:clear|gather|collect|pick|drop)\b", re.IGNORECASE)


# --------------------------------------------------------------------------------------
# Timed commands: "@T text"


def _timed_parts(command: str) -> tuple[str, float | None, str] | None:
    """Split a command written ``"@T text"``; the one parser of ``@T``.

    Returns ``(T as written, T or None if it is no number, the rest)``, or ``None`` when the
    command does not start with ``@``.
    """
    text = command.strip()
    if not text.startswith("@"):
        return None
    head, _, rest = text[1:].partition(" ")
    try:
        when: float | None = float(head)
    except ValueError:
        when = None
    return head, when, rest


def timed(command: str) -> tuple[float | None, str]:
    """``"@530 Why are you going to Z3?"`` is ``(530.0, "Why are you going to Z3?")``.

    A command with no ``@T`` prefix is ``(None, command)``.
    """
    parts = _timed_parts(command)
    if parts is None or parts[1] is None:
        return None, command.strip()
    return parts[1], parts[2].strip()


def timed_command_error(command: str) -> str | None:
    """Why ``command`` is not a well-formed English command, or ``None``.

    One starting with ``@`` must be ``"@T text"`` with T a finite number of simulated
    seconds, not negative, at most ``TIME_LIMIT``, and some text.
    """
    parts = _timed_parts(command)
    if parts is None:
        return None
    head, when, rest = parts
    if when is None:
        return (f"{command!r}: after '@' comes the time to say it, in simulated seconds "
                f"(\"@530 Why are you going to Z3?\"), not {head!r}")
    if not math.isfinite(when) or when < 0:
        return (f"{command!r}: the time after '@' must be a finite number of seconds, not "
                f"negative, not {head!r}")
    if when > TIME_LIMIT:
        return (f"{command!r}: the time after '@' must be at most {TIME_LIMIT:g} seconds, "
                f"not {head!r}")
    if not rest.strip():
        return f"{command!r}: there is nothing to say after the time"
    return None


# --------------------------------------------------------------------------------------
# The agent's checks of a scenario as it is read


class _AgentVetting:
    """The checks of :class:`uxo.world.checks.Vetting` that need SNePSLOG."""

    def zone_name(self, name: str) -> str | None:
        """Why ``name`` cannot be a plain SNePSLOG identifier in the agent's acts.

        The test is SNePSLOG's own: the act printed (``Goto(NAME)``) must read back as the
        same term. A reserved word such as ``and`` prints quoted (``Goto(|and|)``) and
        reads back, so it may name a zone.
        """
        from sneps.terms import app, sym

        act = app("Goto", sym(name))
        printed = str(act)
        if read_term(printed) is not act:
            return (f"cannot be read back by SNePSLOG as a plain name: {printed} does not read "
                    f"as the act of going to a zone named {name!r}")
        return None

    def command(self, command: str) -> str | None:
        """Why ``command`` is not well formed (:func:`timed_command_error`)."""
        return timed_command_error(command)

    def knowledge(self, knowledge: str, file: str, loc: Locator | None) -> ScenarioError | None:
        """The error of parsing the knowledge, at its line in the file when that can be told."""
        from sneps.knowledge import parsed

        try:
            parsed(knowledge, f"{file} (knowledge)")  # the parse the mission takes, when it runs
        except SnepsError as err:
            moved = None if loc is None else _knowledge_error_in_file(err, knowledge, file, loc)
            if moved is not None:
                return moved
            return ScenarioError(err.message, file=err.file, line=err.line, column=err.column,
                                 source_line=err.source_line)
        return None


AGENT_VETTING = _AgentVetting()
"""The agent's checks, given to the world's loader by :func:`parse_scenario`."""


def _knowledge_error_in_file(err: SnepsError, knowledge: str, file: str,
                             loc: Locator) -> ScenarioError | None:
    """``err`` at its line (and column) in the file, or ``None``.

    The place is known when the file's text there is the string's text (no escapes or line
    continuations in between).
    """
    start = loc.where.get(("knowledge",))
    vcol = loc.value_col.get(("knowledge",))
    if start is None or vcol is None or err.line is None:
        return None
    value = loc.lines[start[0] - 1][vcol - 1 :]
    quote = 3 if value.startswith(('"""', "'''")) else 1
    if quote == 3 and not value[3:]:
        line0, col0 = start[0] + 1, 1  # the newline right after """ is not in the string
    else:
        line0, col0 = start[0], vcol + quote
    line = line0 + err.line - 1
    col_shift = col0 - 1 if err.line == 1 else 0
    inner = knowledge.splitlines()
    if not (0 < err.line <= len(inner) and 0 < line <= len(loc.lines)):
        return None
    src = loc.lines[line - 1]
    if src[col_shift : col_shift + len(inner[err.line - 1])] != inner[err.line - 1]:
        return None
    column = None if err.column is None else err.column + col_shift
    return ScenarioError(err.message, file=file, line=line, column=column, source_line=src)


# --------------------------------------------------------------------------------------
# Loading


def parse_scenario(text: str, file: str = "<scenario>", default_name: str = "scenario") -> Scenario:
    """Validate TOML text as a scenario; raise :class:`ScenarioError` with file and line."""
    return read_scenario(text, file=file, default_name=default_name, vet=AGENT_VETTING)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raise :class:`ScenarioError` if it is malformed."""
    return read_scenario_file(path, vet=AGENT_VETTING)


def builtin_scenario(name: str) -> Scenario:
    """Load a shipped scenario by name, e.g. ``builtin_scenario("appendix-a-blowup")``."""
    return load_scenario(builtin_scenario_path(name))


def validate(sc: Scenario) -> Scenario:
    """Check a scenario built in code as a file is checked.

    A scenario such as ``dataclasses.replace(builtin_scenario(...), ...)``: raise
    :class:`ScenarioError`, else return it. Its warnings are worked out from it whenever
    asked (:func:`warnings`), so they are never stale.
    """
    return check_scenario(sc, AGENT_VETTING)


# --------------------------------------------------------------------------------------
# Warnings: what is wrong with a scenario without making it unloadable


def involves_blowing_up(sc: Scenario, commands: Sequence[str] | None = None) -> bool:
    """Whether the scenario speaks of blowing UXOs up (placing charges, hiding).

    It does when ``commands`` (default: the scenario's own), the scenario's knowledge or the
    acts its faults are tied to do.
    """
    said = sc.commands if commands is None else commands
    if any(_BLOWUP_RE.search(c) for c in said) or _commands_place_charges(sc, said):
        return True
    if any(f.text and any(a in f.text for a in _BLOWUP_ACTS) for f in sc.faults):
        return True
    return any(a in sc.knowledge.lower() for a in _BLOWUP_ACTS[:2])


def _commands_place_charges(sc: Scenario, said: Sequence[str]) -> bool:
    """Whether a command is an act whose plans come to placing a charge.

    The command is taken as the agent understands it ("Explode the UXOs."); its plans are
    those in the agent's knowledge and the scenario's.
    """
    from sneps.english import Perform, understand
    from sneps.walks import act_name
    from uxo.mission import _lexicon_for, knowledge_sources, timed

    acts = [u.act for c in said
            if isinstance(u := understand(timed(c)[1], _lexicon_for(
                tuple(sorted({z.role: z.name for z in reversed(sc.zones)}.items())),
                tuple(z.name for z in sc.zones))), Perform)]
    if not acts:
        return False
    placing = _placing_acts(*knowledge_sources(sc))
    return any(act_name(h) in placing for a in acts for h in _heads_and_steps(a))


@functools.lru_cache(maxsize=8)
def _placing_acts(*sources: tuple[str, str]) -> frozenset[str]:
    """The names of the acts whose plans, in the SNePSLOG ``sources``, come to placing a charge.

    ``sources``: ``(name, text)``, named as the mission names them, so that the mission
    takes their parse from here (:func:`sneps.knowledge.parsed`). Read once for the same
    sources: a sweep asks it of every world it draws.
    """
    from sneps.knowledge import parsed
    from sneps.terms import Constant, parts
    from sneps.walks import act_name

    uses: dict[str, set[str]] = {}
    for name, text in sources:
        try:
            commands = parsed(text, name)
        except SnepsError:
            continue
        for cmd in commands:
            todo = [cmd.term] if cmd.term is not None else []
            while todo:
                t = todo.pop()
                if isinstance(t, App) and t.functor == "ActPlan" and len(t.args) == 2:
                    named = uses.setdefault(act_name(t.args[0]), set())
                    inner = [t.args[1]]
                    while inner:
                        step = inner.pop()
                        if isinstance(step, App | Constant):
                            named.add(act_name(step))
                        inner.extend(parts(step))
                todo.extend(parts(t))
    placing = {"Place-charge"}
    grew = True
    while grew:
        grew = False
        for name, used in uses.items():
            if name not in placing and used & placing:
                placing.add(name)
                grew = True
    return frozenset(placing)


def _heads_and_steps(a: Term) -> list[Term]:
    """The act and the acts of a cascade or sequence it is ("X and then Y")."""
    out = [a]
    if isinstance(a, App) and a.functor in ("cascade", "snsequence"):
        for b in a.args:
            out.extend(_heads_and_steps(b))
    return out


def warnings(sc: Scenario, commands: Sequence[str] | None = None) -> list[str]:
    """What is wrong with the scenario without making it unloadable, for ``commands``.

    Default: the scenario's own. ``FILE:LINE: warning: MESSAGE`` lines.
    """
    said = sc.commands if commands is None else commands
    blowing_up = involves_blowing_up(sc, commands)
    gathering = any(_GATHER_RE.search(c) for c in said)
    out: list[str] = []
    if sc.robot.charges > 0 and blowing_up:
        out.extend(w for w in (room_warning(sc), hide_warning(sc)) if w)
    if blowing_up or gathering:
        out.extend(w for w in (reach_warning(sc),) if w)
    if gathering:
        out.extend(w for w in (carry_warning(sc),) if w)
    if blowing_up and not gathering:
        out.extend(w for w in (charges_warning(sc),) if w)
    if blowing_up or gathering:
        out.extend(w for w in (time_warning(sc, RUN_TIME_LIMIT, gathering=gathering),) if w)
    out.extend(fault_warnings(sc))
    out.extend(_late_command_warnings(sc, said))
    out.extend(_missing_role_warnings(sc, blowing_up, gathering))
    return out


def _where(sc: Scenario, path: KeyPath) -> str:
    """``FILE:LINE`` of ``path`` in the scenario's file, or the name of a scenario built in code.

    Line 1 if the line cannot be told.
    """
    if sc.file is None:
        return sc.name
    return f"{sc.file}:{line_of(sc.lines, path) or 1}"


def _late_command_warnings(sc: Scenario, said: Sequence[str]) -> list[str]:
    """A warning for each command timed after the run's limit."""
    return [f"{sc.file or sc.name}: warning: the command {c!r} is timed after the run's limit "
            f"of {RUN_TIME_LIMIT:g} s of simulated time: the run is cut short before it is given"
            for c in said if (when := timed(c)[0]) is not None and when > RUN_TIME_LIMIT]


def _missing_role_warnings(sc: Scenario, blowing_up: bool, gathering: bool) -> list[str]:
    """Warnings for the roles no zone has that the commands need."""
    out: list[str] = []
    if not sc.zones_with_role("field") and (blowing_up or gathering):
        out.append(f"{sc.file or sc.name}: warning: no zone has the role field: there is "
                   f"nothing to clear or blow up, so the robot only parks")
    missing = {
        "drop-off": "a UXO picked up cannot be dropped, so clearing the field cannot finish",
        "recharge": "the robot cannot recharge when its battery goes low",
        "parking": "the robot cannot park when its task is done: it stays where it is",
    }
    for role, consequence in missing.items():
        if role == "drop-off" and blowing_up and not gathering:
            continue  # blowing UXOs up drops nothing
        if not sc.zones_with_role(role):
            out.append(f"{sc.file or sc.name}: warning: no zone has the role {role}: "
                       f"{consequence}")
    return out


def hide_warning(sc: Scenario) -> str | None:
    """The warning that the robot cannot get out of its own blast before the bang."""
    robot: RobotSpec = sc.robot
    need = (robot.blast_radius + _HIDE_MARGIN) / robot.speed + _HIDE_TURN / robot.turn_rate
    if robot.charge_delay >= need:
        return None
    given = [k for k in ("charge_delay", "blast_radius", "speed") if ("robot", k) in sc.lines]
    line = line_of(sc.lines, ("robot", given[0]) if given else ("robot",))
    file = sc.file or sc.name
    where = file if line is None else f"{file}:{line}"
    return (f"{where}: warning: robot.charge_delay ({robot.charge_delay:g} s) is too short for "
            f"the robot to hide: at robot.speed {robot.speed:g} m/s it needs some {need:.0f} s "
            f"to get robot.blast_radius ({robot.blast_radius:g} m) away from a charge it has "
            f"placed, so every blow-up catches it in its own blast (make charge_delay longer, "
            f"speed higher or blast_radius smaller)")


def room_warning(sc: Scenario) -> str | None:
    """The warning that the robot cannot hide from a charge placed on a UXO of a field.

    The UXO lies where the world (the smallest rectangle holding every zone, object and the
    start) has no point farther than the blast radius from it (the farthest point of the
    world from the UXO is one of the world's corners).
    """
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
    others = f" (and {len(trapped) - 1} more UXOs)" if len(trapped) > 1 else ""
    return (f"{_where(sc, ('objects', first, 'at'))}: warning: no point of the world is more "
            f"than robot.blast_radius ({radius:g} m) from the UXO at ({at[0]:g}, {at[1]:g}) "
            f"(object #{first + 1}){others}: the world spans only [{b.x0:g}, {b.y0:g}, "
            f"{b.x1:g}, {b.y1:g}], so the robot has nowhere to hide from a charge it "
            f"places on it and is caught in its own blast (make a zone reach farther, or "
            f"blast_radius smaller)")


def _ranges(r: RobotSpec) -> tuple[float, float]:
    """Metres of driving from full to the low mark, and from the mark to flat."""
    return (r.battery - r.battery_low) / r.drain_per_metre, r.battery_low / r.drain_per_metre


def reach_warning(sc: Scenario) -> str | None:
    """The warning that an object of a field is out of the battery's reach of every station.

    It lies farther from every recharging station than the battery takes the robot: from
    full to the low mark (it goes low on every run out before it gets there, and gives its
    task up), or from the mark to flat (a low reading there leaves too little to get back).
    """
    r = sc.robot
    stations = sc.zones_with_role("recharge")
    fields = sc.zones_with_role("field")
    if not stations or r.drain_per_metre <= 0:
        return None
    out_range, back_range = _ranges(r)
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
    others = f" (and {len(far) - 1} more objects)" if len(far) > 1 else ""
    if d > out_range:
        why = (f"the battery takes the robot only {out_range:.0f} m from full to its low mark, "
               f"so it goes low on the way there each time and gives its task up")
    else:
        why = (f"at the low mark the battery has only {back_range:.0f} m of driving left, so "
               f"a low reading near it leaves too little to get back, and the battery goes flat")
    return (f"{_where(sc, ('objects', first, 'at'))}: warning: the object at ({at[0]:g}, "
            f"{at[1]:g}) (object #{first + 1}){others} is {d:.0f} m from the nearest recharging "
            f"station: {why} (make robot.battery larger, battery_low or drain_per_metre smaller)")


def carry_warning(sc: Scenario) -> str | None:
    """The warning that carrying a UXO of a field to its drop-off leaves the robot out of reach.

    The UXO, carried to the nearest drop-off zone when the field is cleared, leaves the
    robot farther from every recharging station than the battery takes it from its low mark:
    a low reading at the UXO (or on the way to the drop-off) leaves too little to get back,
    and the battery goes flat. Only UXOs the plain reach warning (:func:`reach_warning`)
    says nothing of are counted.
    """
    r = sc.robot
    stations = sc.zones_with_role("recharge")
    drop_offs = sc.zones_with_role("drop-off")
    fields = sc.zones_with_role("field")
    if not stations or not drop_offs or r.drain_per_metre <= 0:
        return None
    out_range, back_range = _ranges(r)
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
    others = f" (and {len(far) - 1} more UXOs)" if len(far) > 1 else ""
    return (f"{_where(sc, ('objects', first, 'at'))}: warning: the UXO at ({at[0]:g}, "
            f"{at[1]:g}) (object #{first + 1}){others} is {trip:.0f} m from the nearest "
            f"recharging station by way of the drop-off zone {drop.name}, where the robot "
            f"carries it first: at the low mark the battery has only {back_range:.0f} m of "
            f"driving left, so a low reading on that trip leaves too little to get back, and "
            f"the battery goes flat (make robot.battery_low larger, or drain_per_metre smaller)")


def fault_warnings(sc: Scenario) -> list[str]:
    """A warning for each fault whose ``on`` can match no act the robot may do.

    The primitive acts, on each zone for those that take one (``Goto(Z1)``), on anything for
    ``Talk-to`` and ``Wait``, and every primitive act the scenario's knowledge names.
    """
    if not any(f.pattern is not None for f in sc.faults):
        return []
    possible = _possible_sub_terms(sc)
    out: list[str] = []
    for i, f in enumerate(sc.faults):
        if f.pattern is None:
            continue
        key = pattern_key(f.pattern)
        if key is not None and (key in possible or _free_arg_act(key)):
            continue
        line = line_of(sc.lines, ("faults", i, "on")) or f.line or 1
        where = sc.name if sc.file is None else f"{sc.file}:{line}"
        why = ("it is not a SNePSLOG term" if key is None
               else "it is neither the term of an act the robot can do nor a part of one")
        out.append(f"{where}: warning: fault #{i + 1} ({f.kind}) can never happen: "
                   f"its 'on' {f.on!r} matches no act: {why} (an act matches when its whole "
                   f"term, or a sub-term or function name of it, is the text after the "
                   f"phase, such as Goto(Z1), Goto, Drop or Talk-to(you); not a piece of "
                   f"the term's text)")
    return out


def _possible_sub_terms(sc: Scenario) -> frozenset[str]:
    """The sub-terms (canonical, lower-cased) of every act the robot of ``sc`` may do.

    Each primitive act, on each zone for those that take one, ``Talk-to(you)``, and the
    primitive acts the scenario's knowledge names (its ``Talk-to(Bill)``...).
    """
    acts = [*ACT_NAMES, "Talk-to(you)"]
    acts += [f"{a}({z.name})" for a in _ZONE_ACTS for z in sc.zones]
    if sc.knowledge:
        from uxo.mission import scenario_knowledge_name

        acts += _named_acts(sc.knowledge, scenario_knowledge_name(sc))
    out: set[str] = set()
    for a in acts:
        out |= sub_terms(a)
    return frozenset(out)


def _named_acts(knowledge: str, name: str) -> list[str]:
    """Every ground primitive act term (``Talk-to(Bill)``, ``Wait(5)``) in the knowledge.

    ``name``: the knowledge's, as the mission names it, so that they share its parse.
    """
    from sneps.knowledge import parsed
    from sneps.terms import Constant, parts

    names = {a.lower() for a in ACT_NAMES}
    try:
        commands = parsed(knowledge, name)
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
