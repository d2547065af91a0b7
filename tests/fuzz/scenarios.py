"""Hypothesis strategies for scenarios (TOML), after the schema of ``uxo.world.scenario``.

:func:`scenarios` draws scenarios the schema allows (its docstring and validator): zones of
every role, objects inside zones, robots of varied speeds, batteries and charges, faults at
times and on acts, English commands. :func:`mutated_scenarios` breaks one: a key removed, a
value of the wrong type, an extreme number, an odd string, an unknown key, a deep array, or
the TOML text itself cut, doubled or given odd bytes. A scenario is a ``dict`` until
:func:`to_toml` writes it.
"""

from __future__ import annotations

import math
from typing import Any

from hypothesis import strategies as st

from . import english
from . import snepslog as sl

ROLES = ("field", "parking", "recharge", "drop-off", "safe")
FAULT_KINDS = ("battery-low", "false-battery-low", "motor-fault", "motor-repair", "obstacle",
               "dud-charge")
ACT_NAMES = ("Goto", "Turn-to", "Search", "Pick-up", "Drop", "Place-charge", "Hide",
             "Recharge-battery", "Talk-to(you)", "Wait", "Put-down")
ZONE_NAMES = ("Z1", "Z2", "Z3", "Z4", "Z5", "North", "Hide-out", "b_7", "Zz-9")
# Knowledge a scenario may add that the agent takes (from the README's English).
KNOWLEDGE = (
    "",
    "Holds(p-higher(Recharge-battery, Search), NOW).",
    "Holds(p-higher(Talk-to(you), Search), NOW).",
)


# ------------------------------------------------------------------ TOML


def _string(s: str) -> str:
    out = []
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04x}")
        elif 0xD800 <= ord(ch) <= 0xDFFF:
            out.append("\\ufffd")  # a lone surrogate cannot be written in TOML
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


class Raw(str):
    """A TOML value written as it is.

    For example a number of thousands of digits, which ``int`` would refuse to convert to a string.
    """


def _value(v: Any) -> str:
    if isinstance(v, Raw):
        return str.__str__(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def _key(k: str) -> str:
    return k if k and all(c.isalnum() or c in "-_" for c in k) and k.isascii() else _string(k)


def to_toml(doc: dict[str, Any]) -> str:
    """``doc`` as TOML: plain keys first, then tables, then arrays of tables."""
    lines = []
    tables = []
    arrays = []
    for k, v in doc.items():
        if isinstance(v, dict):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            arrays.append((k, v))
        else:
            lines.append(f"{_key(k)} = {_value(v)}")
    for k, t in tables:
        lines += ["", f"[{_key(k)}]"] + [f"{_key(a)} = {_value(x)}" for a, x in t.items()]
    for k, ts in arrays:
        for t in ts:
            lines += ["", f"[[{_key(k)}]]"] + [f"{_key(a)} = {_value(x)}" for a, x in t.items()]
    return "\n".join(lines) + "\n"


def uxo_count(doc: dict[str, Any]) -> int:
    """How many UXOs the scenario lays out."""
    objs = doc.get("objects", [])
    return sum(1 for o in objs if isinstance(o, dict) and o.get("kind") == "uxo")


# ------------------------------------------------------------------ valid scenarios

_coord = st.integers(-300, 600).map(float)


@st.composite
def _zone(draw: st.DrawFn, name: str, role: str) -> dict[str, Any]:
    x0, y0 = draw(_coord), draw(_coord)
    w = draw(st.sampled_from([1.0, 5.0, 20.0, 50.0, 120.0, 300.0]))
    h = draw(st.sampled_from([1.0, 5.0, 20.0, 50.0, 120.0, 300.0]))
    return {"name": name, "role": role, "area": [x0, y0, x0 + w, y0 + h]}


@st.composite
def _inside(draw: st.DrawFn, zone: dict[str, Any]) -> list[float]:
    x0, y0, x1, y1 = zone["area"]
    fx, fy = draw(st.integers(0, 8)) / 8, draw(st.integers(0, 8)) / 8
    return [round(x0 + fx * (x1 - x0), 3), round(y0 + fy * (y1 - y0), 3)]


@st.composite
def _robot(draw: st.DrawFn) -> dict[str, Any]:
    r: dict[str, Any] = {"start": [draw(_coord), draw(_coord)]}
    battery = draw(st.sampled_from([40.0, 100.0, 250.0]))
    optional = {
        "heading": st.sampled_from([0.0, 90.0, 180.0, -45.0, 720.0]),
        "speed": st.sampled_from([0.5, 1.0, 3.0, 10.0]),
        "turn_rate": st.sampled_from([10.0, 90.0, 360.0]),
        "battery": st.just(battery),
        "battery_start": st.sampled_from([battery, battery / 2, battery / 5]),
        "battery_low": st.sampled_from([battery / 4, battery / 10, 0.0]),
        "drain_per_metre": st.sampled_from([0.0, 0.01, 0.05, 0.2]),
        "drain_per_second": st.sampled_from([0.0, 0.01, 0.1]),
        "recharge_rate": st.sampled_from([0.5, 1.0, 10.0]),
        "charges": st.integers(0, 4),
        "near": st.sampled_from([1.0, 5.0, 20.0]),
        "examine_time": st.sampled_from([0.0, 2.0, 10.0]),
        "pick_time": st.sampled_from([0.0, 3.0]),
        "drop_time": st.sampled_from([0.0, 2.0]),
        "place_time": st.sampled_from([0.0, 5.0]),
        "talk_time": st.sampled_from([0.0, 5.0, 30.0]),
        "blast_radius": st.sampled_from([1.0, 30.0, 100.0]),
        "charge_delay": st.sampled_from([5.0, 60.0, 150.0]),
        "bang_count": st.integers(0, 8),
        "bang_interval": st.sampled_from([0.0, 2.0, 40.0]),
        "explosion_sense_delay": st.sampled_from([0.0, 60.0]),
        "search_order": st.sampled_from(["nearest", "sweep"]),
    }
    for key in draw(st.lists(st.sampled_from(sorted(optional)), unique=True, max_size=10)):
        r[key] = draw(optional[key])
    if "battery" not in r:
        r.pop("battery_start", None)
        if r.get("battery_low", 0.0) >= 100.0:
            r.pop("battery_low")
    return r


@st.composite
def _fault(draw: st.DrawFn, zones: list[str]) -> dict[str, Any]:
    f: dict[str, Any] = {"kind": draw(st.sampled_from(FAULT_KINDS))}
    if draw(st.booleans()):
        f["at"] = float(draw(st.integers(0, 2000)))
        return f
    act = draw(st.sampled_from(ACT_NAMES + tuple(f"Goto({z})" for z in zones)))
    f["on"] = f"{draw(st.sampled_from(['start', 'end']))}:{act}"
    if draw(st.booleans()):
        f["nth"] = draw(st.integers(1, 3))
    if draw(st.booleans()):
        f["after"] = float(draw(st.integers(0, 60)))
    return f


@st.composite
def scenarios(draw: st.DrawFn) -> dict[str, Any]:
    """A scenario the schema allows, as a ``dict``."""
    names = draw(st.lists(st.sampled_from(ZONE_NAMES), min_size=1, max_size=5, unique=True))
    roles = ["field"] + [draw(st.sampled_from(ROLES)) for _ in names[1:]]
    if draw(st.integers(0, 5)) == 0:
        roles[0] = draw(st.sampled_from(ROLES))  # now and then no field at all
    roles = draw(st.permutations(roles))
    zones = [draw(_zone(n, r)) for n, r in zip(names, roles, strict=True)]
    objects = []
    for _ in range(draw(st.integers(0, 5))):
        z = draw(st.sampled_from([z for z in zones if z["role"] == "field"] or zones))
        objects.append({"kind": draw(st.sampled_from(["uxo", "uxo", "clutter"])),
                        "at": draw(_inside(z))})
    doc: dict[str, Any] = {}
    if draw(st.booleans()):
        doc["name"] = draw(st.sampled_from(["fuzz", "a b", "é"]))
    if draw(st.booleans()):
        doc["seed"] = draw(st.integers(0, 2**31))
    main = draw(st.sampled_from(["Clear the field.", "Blow up the UXOs.", None]))
    said = draw(st.lists(english.sentences(tuple(names)), max_size=2))
    doc["commands"] = ([main] if main else []) + said
    knowledge = draw(st.sampled_from(KNOWLEDGE))
    if knowledge:
        doc["knowledge"] = knowledge
    doc["robot"] = draw(_robot())
    doc["zones"] = zones
    if objects:
        doc["objects"] = objects
    faults = draw(st.lists(_fault(names), max_size=3))
    if faults:
        doc["faults"] = faults
    return doc


# ------------------------------------------------------------------ mutations

EXTREME_NUMBERS = (0, -1, 0.0, -0.0, 1e-300, 5e-324, 1e308, -1e308, 1e300, math.inf,
                   -math.inf, math.nan, 2**63, -(2**63), 2**64, 10**400)
ODD_STRINGS = ("", " ", "\x1b[2J", "\x1b]0;x\x07", "é", "and", "or", "all", "perform",
               "nexists", "Z1 ", "Goto(", "end:", "start:Goto(Z1)", "\n", "\x00", "field",
               "a\u202eb", "x" * 10000, "Hide", "end:Hide", "UXO")


@st.composite
def _odd_value(draw: st.DrawFn, huge: bool) -> Any:
    kind = draw(st.integers(0, 6))
    if kind == 0:
        return draw(st.sampled_from(EXTREME_NUMBERS))
    if kind == 1:
        return draw(st.sampled_from(ODD_STRINGS))
    if kind == 2:
        return draw(st.sampled_from([True, False, [], [1], [1.0, 2.0, 3.0], {}, {"a": 1},
                                     ["x", "y"], [[0.0, 0.0]]]))
    if kind == 3:
        depth = draw(st.integers(2, 3000 if huge else 60))
        return Raw("[" * depth + "0.0" + "]" * depth)
    if kind == 4 and huge:
        return Raw("9" * draw(st.integers(4000, 6000)))
    if kind == 5:
        return draw(st.floats(allow_nan=True, allow_infinity=True))
    return draw(st.integers(-(2**70), 2**70))


def _paths(doc: dict[str, Any]) -> list[tuple[Any, ...]]:
    out: list[tuple[Any, ...]] = []

    def walk(v: Any, path: tuple[Any, ...]) -> None:
        out.append(path)
        if isinstance(v, dict):
            for k, x in v.items():
                walk(x, (*path, k))
        elif isinstance(v, list):
            for i, x in enumerate(v):
                walk(x, (*path, i))

    walk(doc, ())
    return out[1:]


def _get(doc: Any, path: tuple[Any, ...]) -> Any:
    for p in path:
        doc = doc[p]
    return doc


@st.composite
def mutated_docs(draw: st.DrawFn, huge: bool = False) -> dict[str, Any]:
    """A valid scenario with one to three things broken in its structure."""
    import copy

    doc = copy.deepcopy(draw(scenarios()))
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _get(doc, path[:-1])
        op = draw(st.integers(0, 5))
        if op == 0:
            del parent[path[-1]]  # a key (or an array's member) missing
        elif op == 1 and isinstance(parent, dict):
            parent[draw(st.sampled_from(["speeed", "Name", "zone", "rôle", "at ", "kind"]))] = (
                draw(_odd_value(huge)))  # an unknown key
        elif op == 2:
            k = draw(st.sampled_from(["knowledge", "commands", "seed", "faults", "objects"]))
            doc[k] = draw(st.one_of(
                st.just(sl.ODD_STRINGS[0]), sl.scripts(4), st.lists(english.odd_text(), max_size=3),
                _odd_value(huge)))
        else:
            parent[path[-1]] = draw(_odd_value(huge))
    return doc


@st.composite
def mutated_texts(draw: st.DrawFn, huge: bool = False) -> bytes:
    """A scenario's TOML text with a line removed, doubled or cut, or odd bytes put in."""
    lines = to_toml(draw(scenarios())).encode("utf-8").split(b"\n")
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.integers(0, 3))
        if op == 0:
            del lines[i]
        elif op == 1:
            lines.insert(i, lines[i])
        elif op == 2:
            cut = draw(st.integers(0, len(lines[i])))
            lines[i] = lines[i][:cut]
        else:
            at = draw(st.integers(0, len(lines[i])))
            odd = draw(st.sampled_from((*sl.ODD_BYTES, b"[", b"]", b"=", b"#", b'"""', b"'")))
            lines[i] = lines[i][:at] + odd + lines[i][at:]
        if not lines:
            lines = [b""]
    return b"\n".join(lines)


def mutated_scenarios(huge: bool = False) -> st.SearchStrategy[tuple[bytes, int]]:
    """Broken scenarios as TOML bytes, with the number of UXOs each would have."""
    docs = mutated_docs(huge).map(lambda d: (_encode(d), uxo_count(d)))
    texts = mutated_texts(huge).map(lambda b: (b, -1))
    return st.one_of(docs, docs, texts)


def _encode(doc: dict[str, Any]) -> bytes:
    return to_toml(doc).encode("utf-8")
