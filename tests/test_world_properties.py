"""Properties of the world over random scenarios and random acts with random stops.

Whatever the robot is made to do, and whenever its acts are stopped or faults strike:
every UXO is always in exactly one place, the battery never goes below zero (nor above
its capacity), the robot stays inside the world, nothing destroyed or disposed of comes
back, and the same scenario with the same acts gives the same lines.
"""

from __future__ import annotations

from collections.abc import Generator
from typing import Any

import pytest
import simpy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uxo.world import (
    DESTROYED,
    DROP_OFF,
    FAULT_KINDS,
    GRIPPER,
    PLACES,
    ROLES,
    ActFailed,
    Fault,
    ObjectSpec,
    Outcome,
    RobotSpec,
    Scenario,
    ScenarioError,
    World,
    Zone,
    parse_scenario,
)
from uxo.world.geometry import Rect

coord = st.floats(min_value=-100.0, max_value=300.0, allow_nan=False, width=32)


@st.composite
def rects(draw: st.DrawFn) -> Rect:
    x0, y0 = draw(coord), draw(coord)
    w = draw(st.floats(min_value=1.0, max_value=150.0, width=32))
    h = draw(st.floats(min_value=1.0, max_value=150.0, width=32))
    return Rect(x0, y0, x0 + w, y0 + h)


@st.composite
def scenarios(draw: st.DrawFn) -> Scenario:
    n = draw(st.integers(min_value=0, max_value=4))
    roles = ["field", *draw(st.lists(st.sampled_from(ROLES), min_size=n, max_size=n))]
    zones = tuple(Zone(f"Z{i + 1}", role, draw(rects())) for i, role in enumerate(roles))
    objects = []
    for _ in range(draw(st.integers(min_value=0, max_value=8))):
        z = draw(st.sampled_from([zones[0], zones[0], *zones])).area
        fx, fy = draw(st.floats(0.0, 1.0)), draw(st.floats(0.0, 1.0))
        objects.append(ObjectSpec(draw(st.sampled_from(["uxo", "clutter"])),
                                  (z.x0 + fx * z.width, z.y0 + fy * z.height)))
    battery = draw(st.floats(min_value=5.0, max_value=100.0))
    robot = RobotSpec(
        start=(draw(coord), draw(coord)),
        heading=draw(st.floats(0.0, 359.0)),
        speed=draw(st.floats(0.5, 5.0)),
        turn_rate=draw(st.floats(10.0, 360.0)),
        battery=battery,
        battery_start=draw(st.none() | st.floats(0.0, 1.0).map(lambda f: f * battery)),
        battery_low=draw(st.floats(0.0, 0.9)) * battery,
        drain_per_metre=draw(st.sampled_from([0.0, 0.001, 0.01, 0.05, 0.2])),
        drain_per_second=draw(st.sampled_from([0.0, 0.01, 0.1])),
        recharge_rate=draw(st.floats(0.5, 10.0)),
        charges=draw(st.integers(0, 3)),
        near=draw(st.floats(1.0, 10.0)),
        examine_time=draw(st.floats(0.0, 5.0)),
        pick_time=draw(st.floats(0.0, 5.0)),
        drop_time=draw(st.floats(0.0, 5.0)),
        place_time=draw(st.floats(0.0, 5.0)),
        talk_time=draw(st.floats(0.0, 5.0)),
        blast_radius=draw(st.floats(5.0, 80.0)),
        charge_delay=draw(st.floats(0.0, 60.0)),
        bang_count=draw(st.integers(0, 3)),
        bang_interval=draw(st.floats(0.0, 3.0)),
        search_order=draw(st.sampled_from(["nearest", "sweep"])),
    )
    faults = []
    for _ in range(draw(st.integers(0, 4))):
        kind = draw(st.sampled_from(FAULT_KINDS))
        if draw(st.booleans()):
            faults.append(Fault(kind, at=draw(st.floats(0.0, 400.0))))
        else:
            text = draw(st.sampled_from(["goto", "turn-to", "search", "pick-up", "drop",
                                         "place-charge", "hide", "recharge", "talk", "z1"]))
            faults.append(Fault(kind, on=f"{draw(st.sampled_from(['start', 'end']))}:{text}",
                                nth=draw(st.integers(1, 3)),
                                after=draw(st.sampled_from([0.0, 0.5, 5.0]))))
    return Scenario("random", robot, zones, tuple(objects), tuple(faults), seed=draw(st.integers()))


ACT_KINDS = ["goto", "turn_to", "search", "pick_up", "drop", "place_charge", "hide", "recharge",
             "talk", "wait", "goto_dropoff", "goto_recharge"]
Plan = list[tuple[str, int, float | None]]
stop = st.none() | st.none() | st.floats(min_value=0.0, max_value=60.0)
single = st.tuples(st.sampled_from(ACT_KINDS), st.integers(0, 4), stop).map(lambda a: [a])
MACROS = [
    ["search", "pick_up", "goto_dropoff", "drop"],
    ["search", "place_charge", "hide", "wait"],
    ["goto_recharge", "recharge"],
]
macro = st.sampled_from(MACROS).flatmap(
    lambda kinds: st.tuples(*[st.tuples(st.just(k), st.just(0), stop) for k in kinds])
).map(list)
acts = st.lists(single | macro, max_size=8).map(lambda chunks: [a for c in chunks for a in c])


def make_act(world: World, kind: str, zi: int) -> tuple[Generator[Any, Any, Outcome], str]:
    zone = world.zones[zi % len(world.zones)].name
    if kind in ("goto_dropoff", "goto_recharge"):
        role = "drop-off" if kind == "goto_dropoff" else "recharge"
        zone = next((z.name for z in world.zones if z.role == role), zone)
        kind = "goto"
    if kind == "goto":
        return world.goto(zone), f"Goto({zone})"
    if kind == "turn_to":
        return world.turn_to(zone), f"Turn-to({zone})"
    if kind == "search":
        return world.search(zone), f"Search({zone})"
    if kind == "pick_up":
        return world.pick_up(), "Pick-up"
    if kind == "drop":
        return world.drop(), "Drop"
    if kind == "place_charge":
        return world.place_charge(), "Place-charge"
    if kind == "hide":
        return world.hide(), "Hide"
    if kind == "recharge":
        return world.recharge(), "Recharge-battery"
    if kind == "talk":
        return world.talk("you"), "Talk-to(you)"
    return world.wait(float(zi) * 7.5), "Wait"


def drive(scenario: Scenario, plan: Plan,
          check: bool = True) -> tuple[World, list[Any]]:
    """Do the plan's acts one after the other, stopping some.

    Check the world after every SimPy event. Returns the world and everything it said and sensed.
    """
    env = simpy.Environment()
    record: list[Any] = []
    world = World(scenario, env, lambda t, s: record.append((t, s)),
                  lambda t, k, d: record.append((t, k, d)))
    outcomes: list[Any] = []

    def body() -> Generator[Any, Any, None]:
        for kind, zi, stop_after in plan:
            gen, term = make_act(world, kind, zi)
            world.notify_act("start", term)
            proc = env.process(gen)
            if stop_after is not None:
                def stopper(p: Any = proc, delay: float = stop_after) -> Generator[Any, Any, None]:
                    yield env.timeout(delay)
                    if p.is_alive:
                        p.interrupt("stopped by a higher priority")
                env.process(stopper())
            try:
                outcome = yield proc
            except ActFailed as e:
                outcomes.append(("failed", e.reason))
                continue
            outcomes.append(outcome)
            if outcome is not Outcome.STOPPED:
                world.notify_act("end", term)
        yield env.timeout(200.0)  # let charges go off

    driver = env.process(body())
    destroyed: set[int] = set()
    disposed: set[int] = set()
    steps = 0
    while driver.is_alive:
        env.step()
        steps += 1
        assert steps < 100_000
        if check:
            problems = world.check_invariants()
            assert not problems, problems
            snap = world.snapshot()
            u = snap["uxo"]
            assert u["in_dropoff"] + u["destroyed"] + u["in_field"] + u["held"] == u["total"]
            assert u["held"] <= 1
            assert 0.0 <= snap["battery"] <= scenario.robot.battery
            for o in world.objects:
                assert o.where in PLACES
                if o.id in destroyed:
                    assert o.where == DESTROYED
                if o.id in disposed:
                    assert o.where in (DROP_OFF, GRIPPER, "field")
                if o.where == DESTROYED:
                    destroyed.add(o.id)
    record.append(("outcomes", outcomes))
    return world, record


# Slow: 150 random worlds, each driven through a random plan of acts.
@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenarios(), acts)
def test_every_uxo_is_always_in_one_place_the_battery_never_below_zero_the_robot_inside(
    scenario: Scenario, plan: Plan
) -> None:
    world, _ = drive(scenario, plan)
    assert world.battery_min >= 0.0
    assert world.bounds.contains(world.robot.at, 1e-6)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenarios(), acts)
def test_the_same_scenario_and_acts_give_the_same_lines_and_percepts(
    scenario: Scenario, plan: Plan
) -> None:
    _, a = drive(scenario, plan, check=False)
    _, b = drive(scenario, plan, check=False)
    assert a == b


# ---------------------------------------------------------------------------------------
# The loader: what is written is what is read; whatever is written, only ScenarioError.


def to_toml(sc: Scenario) -> str:
    def num(v: float) -> str:
        return repr(float(v))

    out = [f'name = "{sc.name}"', f"seed = {sc.seed}", "", "[robot]"]
    r = sc.robot
    out.append(f"start = [{num(r.start[0])}, {num(r.start[1])}]")
    for key in ("heading", "speed", "turn_rate", "battery", "battery_low", "drain_per_metre",
                "drain_per_second", "recharge_rate", "near", "blast_radius", "charge_delay",
                "examine_time", "pick_time", "drop_time", "place_time", "talk_time",
                "bang_interval"):
        out.append(f"{key} = {num(getattr(r, key))}")
    if r.battery_start is not None:
        out.append(f"battery_start = {num(r.battery_start)}")
    out += [f"charges = {r.charges}", f"bang_count = {r.bang_count}",
            f'search_order = "{r.search_order}"']
    for z in sc.zones:
        a = z.area
        out += ["", "[[zones]]", f'name = "{z.name}"', f'role = "{z.role}"',
                f"area = [{num(a.x0)}, {num(a.y0)}, {num(a.x1)}, {num(a.y1)}]"]
    for o in sc.objects:
        out += ["", "[[objects]]", f'kind = "{o.kind}"', f"at = [{num(o.at[0])}, {num(o.at[1])}]"]
    for f in sc.faults:
        out += ["", "[[faults]]", f'kind = "{f.kind}"']
        if f.at is not None:
            out.append(f"at = {num(f.at)}")
        else:
            out += [f'on = "{f.on}"', f"nth = {f.nth}", f"after = {num(f.after)}"]
    return "\n".join(out) + "\n"


@settings(max_examples=100, deadline=None)
@given(scenarios())
def test_a_scenario_written_as_toml_reads_back_the_same(scenario: Scenario) -> None:
    text = to_toml(scenario)
    back = parse_scenario(text, file="x.toml")
    strip = [Fault(f.kind, f.at, f.on, f.nth, f.after) for f in back.faults]
    assert strip == [Fault(f.kind, f.at, f.on, f.nth, f.after) for f in scenario.faults]
    assert back.zones == scenario.zones and back.objects == scenario.objects
    assert back.robot == scenario.robot and back.seed == scenario.seed


VALID = """\
name = "t"
[robot]
start = [0.0, 0.0]
battery_low = 10.0
[[zones]]
name = "F"
role = "field"
area = [0.0, 0.0, 10.0, 10.0]
[[objects]]
kind = "uxo"
at = [5.0, 5.0]
[[faults]]
kind = "battery-low"
on = "start:Goto(F)"
"""


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_any_edit_of_a_scenario_either_loads_or_is_refused_with_a_scenario_error(
    data: st.DataObject,
) -> None:
    text = VALID
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(text)))
        j = data.draw(st.integers(i, min(len(text), i + 6)))
        repl = data.draw(st.text(alphabet='[]{}=",.:-#0123456789abz \n\'', max_size=6))
        text = text[:i] + repl + text[j:]
    try:
        parse_scenario(text, file="fuzz.toml")
    except ScenarioError as e:
        assert e.file == "fuzz.toml"
        assert e.format().startswith("fuzz.toml")
        if e.line is not None:
            assert 1 <= e.line <= max(len(text.splitlines()), 1)
