"""The body's percept table: the beliefs each percept of the world becomes, and ends.

:data:`PERCEPTS` maps each percept kind of the world (``kind`` or ``kind:object-kind``) to a
:class:`Percept`: SNePSLOG patterns whose ``{zone}`` and other slots the percept's data fill.
The helpers here fill them (:func:`_term`) and match the beliefs a percept ends
(:func:`_fits`, ``*`` for any argument). It is the body's sensing, not the agent's knowledge.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Mapping
from dataclasses import dataclass

from sneps.snepslog import parse_term
from sneps.terms import App, Constant, Term, act_name, app, num, substitute, sym, var

__all__ = ["ENDED_BY_START", "KEPT_BY_START", "PERCEPTS", "WORLD_ACT", "Percept", "StartPlan"]


@dataclass(frozen=True)
class Percept:
    """What a percept of the world becomes.

    ``believe``: SNePSLOG, with ``{zone}`` and the other keys of the percept's data filled
    in; ``retract``: the beliefs it ends (``*`` matches any argument); ``event``: whether it
    is believed for the instant it happens only.
    """

    believe: tuple[str, ...] = ()
    retract: tuple[str, ...] = ()
    event: bool = False


PERCEPTS: dict[str, Percept] = {
    "in-zone": Percept(("In({zone})",)),
    "left-zone": Percept((), ("In({zone})",)),
    "facing": Percept(("Facing({zone})",)),
    "near-object:uxo": Percept(("Near(UXO)",)),
    "zone-clear": Percept(("Cleared({zone})",)),
    "holding:uxo": Percept(("Holding(UXO)",), ("Empty-handed", "Near(UXO)")),
    "holding:clutter": Percept(("Holding(object)",), ("Empty-handed",)),
    "empty-handed": Percept(("Empty-handed",), ("Holding(UXO)", "Holding(object)")),
    "charge-placed": Percept(("Charge-placed", "Armed"), ("Near(UXO)",)),
    "explosion": Percept(("Explosion",), ("Charge-placed", "Armed"), event=True),
    "dud-charge": Percept(("Dud-charge",), ("Charge-placed", "Armed"), event=True),
    "caught-in-blast": Percept(("Caught-in-blast",), (), event=True),
    "safe": Percept(("Safe",)),
    # Full means full: the first draw on a full battery ends it, and only a recharge to the
    # capacity brings it back; in between the battery is neither full nor low ("Is the
    # battery full?" "No, the battery is not full."), until it is sensed low.
    "battery-used": Percept(("~Battery-full", "~Battery-low"), ("Battery-full",)),
    "battery-low": Percept(("Battery-low",), ("Battery-full", "Battery-ok", "~Battery-low")),
    "battery-flat": Percept(("Battery-flat",)),
    "battery-full": Percept(
        ("Battery-full",),
        ("~Battery-full", "~Battery-low", "Battery-low", "Battery-flat", "Battery-ok"),
    ),
    # The correction of a false reading holds for the instant it is made: it gives up the
    # recharge that reading started, not every recharge after.
    "battery-ok": Percept(("Battery-ok",), ("Battery-low",), event=True),
    "motor-fault": Percept(("Motor-fault",), ("Motor-ok",)),
    "motor-ok": Percept(("Motor-ok",), ("Motor-fault",)),
    "obstacle": Percept(("Blocked",), (), event=True),
    # The body's own reading of its battery against its task (see RobotBody._battery_reading).
    "battery-short": Percept(("Battery-short",), (), event=True),
}
"""Percept kinds of the world (``kind`` or ``kind:object-kind``) and the beliefs they become."""


@functools.lru_cache(maxsize=256)
def _any_pattern(functor: str, arity: int) -> Term:
    """``functor(?x1, ..., ?xn)``: any believed literal of that predicate."""
    return app(functor, *(var(f"x{i}") for i in range(arity)))


@functools.lru_cache(maxsize=256)
def _wildcard(pattern: str) -> tuple[str, int] | None:
    """The functor and arity a retraction pattern with ``*`` names; None for a literal."""
    if "*" not in pattern:
        return None
    return pattern.split("(", 1)[0], pattern.count(",") + 1


def _fits(t: Term, pattern: str, fill: Mapping[str, object]) -> bool:
    """Does ``t`` fit a retraction pattern (``*`` for any argument)?"""
    wild = _wildcard(pattern)
    if wild is None:
        return t is _term(pattern, fill)
    return isinstance(t, App) and t.functor == wild[0] and len(t.args) == wild[1]


def _name(t: Term) -> str:
    return t.name if isinstance(t, Constant) else str(t)


_SLOT = re.compile(r"\{(\w+)\}")


@functools.lru_cache(maxsize=256)
def _template(pattern: str) -> Term:
    """A percept's proposition with its slots (``{zone}``) as the variables ``?zone``."""
    return parse_term(_SLOT.sub(r"?\1", pattern))


@functools.lru_cache(maxsize=256)
def _slots(pattern: str) -> tuple[str, ...]:
    """The names of the slots of ``pattern`` (``{zone}``), each once, in their order."""
    return tuple(dict.fromkeys(_SLOT.findall(pattern)))


_FILLED: dict[tuple[object, ...], Term] = {}
"""The propositions filled so far, by pattern and slot values (with their types)."""

_FILLED_MAX = 4096

_COMPILED: dict[str, tuple[Term, tuple[str, ...]]] = {}
"""Each pattern's template, and its slots (none when the template is ground)."""


def _term(pattern: str, fill: Mapping[str, object]) -> Term:
    """The proposition of ``pattern`` with its slots filled by the percept's data.

    The values become constants as they are: a zone may be named ``and`` or ``field``. Only
    the data's strings and numbers fill a slot (a slot with none stays a variable). Filled
    once per pattern and values: terms are interned, so the same values give the same term.
    """
    compiled = _COMPILED.get(pattern)
    if compiled is None:
        t = _template(pattern)
        compiled = _COMPILED[pattern] = (t, () if t.is_ground else _slots(pattern))
    t, slots = compiled
    if not slots:
        return t
    key: list[object] = [pattern]
    for k in slots:
        v = fill.get(k)
        if isinstance(v, (str, int, float)):
            key += (k, type(v), v)
    found = _FILLED.get(tkey := tuple(key))
    if found is None:
        if len(_FILLED) >= _FILLED_MAX:
            _FILLED.clear()
        found = _FILLED[tkey] = substitute(t, {
            var("?" + k): sym(v) if isinstance(v, str) else num(v)
            for k in slots if isinstance(v := fill.get(k), (str, int, float))
        })
    return found


# Beliefs an act ends when it starts (the robot moves away, turns away...). Every act
# that turns the robot ends what it faced: a search turns towards each object it goes to,
# a hide towards its safe place, a goto towards its zone ...
ENDED_BY_START: dict[str, tuple[str, ...]] = {
    "Goto": ("Near(UXO)", "Safe", "Facing(*)"),
    "Search": ("Near(UXO)", "Safe", "Charge-placed", "Facing(*)"),
    "Hide": ("Safe", "Facing(*)"),
    "Turn-to": ("Facing(*)",),
}
# ... except what stays true through the act, ``{zone}`` being the act's zone: a goto turns
# towards the zone's nearest point and drives straight to it, so a robot facing that zone
# when it sets off faces it all the way.
KEPT_BY_START: dict[str, tuple[str, ...]] = {
    "Goto": ("Facing({zone})",),
}

# Acts of the body that are another act of the world: putting a UXO down where the robot
# is (as a disabled robot does) is the world's drop outside a drop-off zone.
WORLD_ACT = {"Put-down": "Drop"}

StartPlan = tuple[str, list[str], list[Term], tuple[str, ...], str]
"""How an act is started: its functor, the names of its arguments, the beliefs kept and
those ended by its start (:data:`KEPT_BY_START`, :data:`ENDED_BY_START`), its act in the
world."""


def _start_plan(act: Term) -> StartPlan:
    """How ``act`` is started (the same each time: the act's term says it all)."""
    f = act_name(act)
    args = [_name(a) for a in act.args] if isinstance(act, App) else []
    return f, args, _kept(f, args), ENDED_BY_START.get(f, ()), WORLD_ACT.get(f, f)


def _kept(f: str, args: list[str]) -> list[Term]:
    """The beliefs the start of the act ``f`` on ``args`` keeps (:data:`KEPT_BY_START`)."""
    return [_term(k, {"zone": args[0]}) for k in KEPT_BY_START.get(f, ()) if args]
"""The old name of :class:`RobotBody` (``sneps.acting`` calls its protocol ``Body``)."""
