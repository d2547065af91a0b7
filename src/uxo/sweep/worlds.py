"""The worlds of a sweep: each drawn from the spec with its own seed, written as a scenario.

World ``i`` of a sweep of seed ``s`` is drawn from ``random.Random("uxo-sweep:s:i")``
alone, so it is the same whatever the number of worlds, the order they are run in or the
machine that draws it. Its map is :func:`uxo.world.generate.generate_field`'s (a square
field, the drop-off zone, the parking and the recharging station south of it), changed
by the drawn layout (:data:`uxo.sweep.spec.LAYOUTS`): the recharging station north of the
field, the field split in two, or the drop-off zone and the recharging station at
opposite corners. The world is then written as scenario TOML (:func:`to_toml`) and read
back with :func:`uxo.scenario.parse_scenario`, which checks it as ``uxo run`` checks a file:
what runs is exactly what its reproducer file says.
"""

from __future__ import annotations

import json
import math
import random
from dataclasses import dataclass, fields, replace
from typing import Any

from uxo.scenario import parse_scenario
from uxo.sweep.spec import SpecError, SweepSpec
from uxo.world.errors import ScenarioError
from uxo.world.generate import generate_field
from uxo.world.geometry import Rect
from uxo.world.spec import Fault, ObjectSpec, RobotSpec, Scenario, Zone

__all__ = ["World", "generate_world", "to_toml", "world_name", "world_toml"]

_GAP = 10.0  # metres between the two halves of a split field


@dataclass(frozen=True, slots=True)
class World:
    """One generated world.

    Its scenario (as read back from :attr:`toml`), its TOML text, and what the summary
    groups runs by (:attr:`meta`).
    """

    index: int
    scenario: Scenario
    toml: str
    meta: dict[str, Any]


def world_name(seed: int, index: int) -> str:
    """The scenario name of world ``index`` of a sweep of ``seed``."""
    return f"sweep-{seed}-{index:05d}"


def _zones(layout: str, base: tuple[Zone, ...], size: float) -> tuple[Zone, ...]:
    f, d, p, r = base  # generate_field's F, D, P, R
    if layout == "north-recharge":
        r = Zone("R", "recharge", Rect(size - 25.0, size + 15.0, size, size + 40.0))
    elif layout == "corners":
        d = Zone("D", "drop-off", Rect(-35.0, -35.0, -10.0, -10.0))
        r = Zone("R", "recharge", Rect(size + 10.0, size + 15.0, size + 35.0, size + 40.0))
    elif layout == "two-fields":
        half = (size - _GAP) / 2
        west = Zone("F", "field", Rect(0.0, 5.0, half, size + 5.0))
        east = Zone("G", "field", Rect(half + _GAP, 5.0, size, size + 5.0))
        return (west, east, d, p, r)
    return (f, d, p, r)


def _inside(o: ObjectSpec, zones: tuple[Zone, ...]) -> ObjectSpec:
    """``o``, moved onto the nearest field when it lies in none (the gap of a split field)."""
    fields_ = [z for z in zones if z.role == "field"]
    if any(z.contains(o.at) for z in fields_):
        return o
    near = min(fields_, key=lambda z: math.dist(o.at, z.nearest(o.at)))
    x, y = near.nearest(o.at)
    return ObjectSpec(o.kind, (round(x, 4), round(y, 4)))


def _faults(spec: SweepSpec, rng: random.Random) -> tuple[Fault, ...]:
    f = spec.faults
    out: list[Fault] = []
    for _ in range(int(f["count"].draw(rng))):
        kind = str(f["kinds"].draw(rng))
        if rng.random() < float(f["on"].draw(rng)):
            fault = Fault(kind, on=str(f["acts"].draw(rng)), nth=int(f["nth"].draw(rng)),
                          after=float(f["after"].draw(rng)))
        else:
            fault = Fault(kind, at=float(f["at"].draw(rng)))
        out.append(fault)
        if kind == "motor-fault" and rng.random() < float(f["repair"].draw(rng)):
            delay = float(f["repair_after"].draw(rng))
            if fault.at is not None:
                out.append(Fault("motor-repair", at=round(fault.at + delay, 3)))
            else:
                out.append(Fault("motor-repair", on=fault.on, nth=fault.nth,
                                 after=round(fault.after + delay, 3)))
    return tuple(out)


def _draw(spec: SweepSpec, seed: int, index: int) -> tuple[Scenario, str, float]:
    """World ``index`` of the sweep of ``seed`` over ``spec`` as drawn, its layout and size.

    Drawn, not yet read back from its TOML; the size is the field's side.
    """
    rng = random.Random(f"uxo-sweep:{seed}:{index}")
    w = spec.world
    layout = str(w["layout"].draw(rng))
    size = float(w["size"].draw(rng))
    n_objects = int(w["objects"].draw(rng))
    uxo_fraction = float(w["uxo_fraction"].draw(rng))
    values = {k: d.draw(rng) for k, d in sorted(spec.robot.items())}
    commands = tuple(str(c) for c in spec.commands.draw(rng))
    faults = _faults(spec, rng)
    scenario_seed = rng.randrange(2**31)
    robot = RobotSpec(start=(size / 2, -12.5))
    try:
        robot = replace(robot, **values)
        base = generate_field(n_objects, seed=rng.randrange(2**31), uxo_fraction=uxo_fraction,
                              size=size, robot=robot)
    except (TypeError, ValueError) as err:
        raise SpecError(f"world #{index} drawn from this spec cannot be made: {err}",
                        file=spec.file, line=1) from None
    zones = _zones(layout, base.zones, size)
    objects = tuple(_inside(o, zones) for o in base.objects)
    name = world_name(seed, index)
    drawn = Scenario(name, robot, zones, objects, faults, seed=scenario_seed, commands=commands)
    return drawn, layout, size


def world_toml(spec: SweepSpec, seed: int, index: int) -> str:
    """The scenario TOML of world ``index`` (:attr:`World.toml`), drawn but not read back.

    Neither read back nor checked: what the reproducer of a run that has run writes, with no
    parsing.
    """
    return to_toml(_draw(spec, seed, index)[0])


def generate_world(spec: SweepSpec, seed: int, index: int) -> World:
    """World ``index`` of the sweep of ``seed`` over ``spec``.

    Raises a :class:`SpecError` (at the spec's file) when what was drawn is no valid scenario
    (a ``battery_low`` over the drawn ``battery``, say).
    """
    drawn, layout, size = _draw(spec, seed, index)
    name = drawn.name
    text = to_toml(drawn)
    try:
        scenario = parse_scenario(text, file=f"{name}.toml", default_name=name)
    except ScenarioError as err:
        raise SpecError(f"world #{index} drawn from this spec is no valid scenario: "
                        f"{err.message}", file=spec.file, line=1) from None
    if replace(scenario, faults=tuple(replace(f, line=None) for f in scenario.faults)) != drawn:
        raise AssertionError(f"world #{index} does not read back as it was written")  # a bug
    faults, commands = drawn.faults, drawn.commands
    kinds = sorted({f.kind for f in faults if f.kind != "motor-repair"})
    meta = {
        "world": index,
        "name": name,
        "seed": drawn.seed,
        "layout": layout,
        "size": size,
        "objects": len(drawn.objects),
        "uxo": sum(1 for o in drawn.objects if o.kind == "uxo"),
        "faults": "+".join(f.kind for f in faults) or "none",
        "fault_kinds": kinds,
        "mission": " ".join(commands),
        "commands": list(commands),
        "scenario_warnings": len(scenario.warnings()),
    }
    return World(index, scenario, text, meta)


# --------------------------------------------------------------------------------------
# Writing a scenario as TOML


def _string(s: str) -> str:
    """A TOML basic string (JSON's escapes are TOML's; DEL, raw in JSON, is escaped)."""
    return json.dumps(s, ensure_ascii=False).replace("\x7f", "\\u007f")


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"not a finite number: {v!r}")
        return repr(v)
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, tuple | list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise TypeError(f"no TOML for {type(v).__name__}")


def to_toml(sc: Scenario, header: str = "") -> str:
    """``sc`` as a scenario file that :func:`uxo.scenario.load_scenario` reads back equal to it.

    Every key of the robot that differs from its default, every zone, object and fault.
    ``header`` (lines of text) is written first, as comments.
    """
    out = [f"# {line}".rstrip() for line in header.splitlines()]
    out += [f"name = {_string(sc.name)}", f"seed = {sc.seed}",
            f"commands = {_value(list(sc.commands))}"]
    if sc.knowledge:
        out.append(f"knowledge = {_string(sc.knowledge)}")
    out += ["", "[robot]", f"start = {_value(list(sc.robot.start))}"]
    default = RobotSpec(start=sc.robot.start)
    for f in fields(RobotSpec):
        v = getattr(sc.robot, f.name)
        if f.name != "start" and v is not None and v != getattr(default, f.name):
            out.append(f"{f.name} = {_value(v)}")
    for z in sc.zones:
        a = z.area
        out += ["", "[[zones]]", f"name = {_string(z.name)}", f"role = {_string(z.role)}",
                f"area = {_value([a.x0, a.y0, a.x1, a.y1])}"]
    for o in sc.objects:
        out += ["", "[[objects]]", f"kind = {_string(o.kind)}", f"at = {_value(list(o.at))}"]
    for fault in sc.faults:
        out += ["", "[[faults]]", f"kind = {_string(fault.kind)}"]
        if fault.on is None:
            out.append(f"at = {_value(fault.at)}")
        else:
            out.append(f"on = {_string(fault.on)}")
            if fault.nth != 1:
                out.append(f"nth = {fault.nth}")
            if fault.after:
                out.append(f"after = {_value(fault.after)}")
    return "\n".join(out) + "\n"
