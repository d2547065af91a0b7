"""The world's parts stand on their own: records, the battery, faults, charges, names."""

from __future__ import annotations

import json
from typing import Any

import simpy

from uxo.world import records as rec
from uxo.world.battery import Battery
from uxo.world.charges import Charge, endangered, safe_point
from uxo.world.faults import ActPhase, FaultSchedule
from uxo.world.geometry import Rect, distance
from uxo.world.records import PerceptKind
from uxo.world.scenario import Fault, RobotSpec
from uxo.world.things import WorldObject


def test_a_percept_record_is_made_with_its_fields_in_order_and_points_as_lists() -> None:
    at = (150.0, 5.0)
    data = rec.zone_at("Z1", "field", at)
    assert data == {"zone": "Z1", "role": "field", "at": [150.0, 5.0]}
    data["at"][0] = 0.0
    assert at == (150.0, 5.0)  # the point is copied: a sink may keep or change its data
    assert list(rec.charge_placed((1.0, 2.0), 2, 30.0)) == ["at", "charges", "explodes"]
    assert rec.empty_handed("charge", None) == {"where": "charge", "zone": None}
    assert rec.misread_level(25.0) == {"level": 25.0, "sensor_glitch": True}
    assert rec.nothing() == {}
    assert json.dumps(rec.level(3.5)) == '{"level": 3.5}'


def test_percept_kinds_are_the_strings_the_body_reads() -> None:
    assert PerceptKind.BATTERY_LOW == "battery-low"
    assert f"{PerceptKind.NEAR_OBJECT}:uxo" == "near-object:uxo"
    assert {k.value for k in PerceptKind} >= {"in-zone", "caught-in-blast", "battery-used"}


def _battery(spec: RobotSpec, env: simpy.Environment) -> tuple[Battery, list[tuple[float, str]]]:
    said: list[tuple[float, str]] = []
    flat: list[int] = []
    b: Battery

    def catch_up() -> None:
        b.catch_up()

    b = Battery(spec, env, lambda s: said.append((env.now, s)),
                lambda k, p: said.append((env.now, str(k))), catch_up, flat.extend)
    return b, said


def test_the_battery_alone_senses_its_low_mark_once_on_the_way_to_flat() -> None:
    env = simpy.Environment()
    b, said = _battery(RobotSpec(start=(0.0, 0.0), battery=100.0, battery_low=25.0), env)
    b.catch_up()
    b.set_rate(1, 1.0)  # a unit a second, for ever
    env.run(until=200)
    b.catch_up()
    assert b.level == 0.0 and b.dead and b.minimum == 0.0
    assert said == [(0, "battery-used"), (75, "<<<THE BATTERY IS LOW>>>."), (75, "battery-low"),
                    (100, "<<<THE BATTERY IS FLAT>>>."), (100, "battery-flat")]


def test_the_battery_alone_wakes_a_recharge_at_full() -> None:
    env = simpy.Environment()
    spec = RobotSpec(start=(0.0, 0.0), battery=100.0, battery_low=25.0, battery_start=40.0)
    b, _ = _battery(spec, env)
    full = b.when_full()
    b.set_rate(1, -2.0)
    env.run(until=full)
    assert env.now == 30 and b.level == 100.0
    assert b.level_at(env.now + 5) == 100.0  # peeking never overfills


def test_a_fault_on_an_act_fires_at_its_nth_phase_given_as_an_act_phase() -> None:
    env = simpy.Environment()
    fired: list[tuple[float, str]] = []
    sched = FaultSchedule([Fault("obstacle", on="end:Goto(Z4)", nth=2)], env,
                          lambda f: fired.append((env.now, f.kind)))
    sched.notify(ActPhase.END, "Goto(Z4)")
    sched.notify(ActPhase.START, "Goto(Z4)")
    sched.notify("abort", "Goto(Z4)")  # other phases are ignored
    assert fired == []
    sched.notify(ActPhase.END, "goto(z4)")
    assert fired == [(0, "obstacle")]


def test_a_timed_fault_is_due_until_it_fires() -> None:
    env = simpy.Environment()
    fired: list[float] = []
    sched = FaultSchedule([Fault("motor-fault", at=10.0)], env, lambda f: fired.append(env.now))
    assert sched.due == 1
    env.run()
    assert fired == [10] and sched.due == 0


def test_a_safe_point_is_just_beyond_the_blast_radius_inside_the_world() -> None:
    world = Rect(0.0, 0.0, 100.0, 100.0)
    p = safe_point((50.0, 50.0), [(50.0, 50.0)], 20.0, world)
    assert p is not None and 20.0 < distance(p, (50.0, 50.0)) <= 20.5 + 1e-9
    assert safe_point((0.0, 0.0), [(50.0, 50.0)], 20.0, world) == (0.0, 0.0)
    assert safe_point((5.0, 5.0), [(5.0, 5.0)], 500.0, world) is None


def test_a_trip_is_endangered_only_if_it_is_near_the_charge_when_it_goes_off() -> None:
    uxo = WorldObject(0, "uxo", (40.0, 40.0))
    armed = [Charge((40.0, 40.0), uxo, 0.0, 30.0)]
    kw: dict[str, Any] = {"radius": 100.0, "speed": 3.0, "turn_rate": 90.0}
    assert endangered((-40.0, -60.0), (-30.0, 30.0), armed, 0.0, **kw)
    assert not endangered((-40.0, -60.0), (-40.0, -200.0), armed, 0.0, **kw)
    assert not endangered((40.0, 10.0), (-30.0, 30.0), armed, 0.0, **kw)  # within already


def test_the_uxo_body_is_a_robot_body_and_the_controller_has_its_own_name() -> None:
    from uxo import body
    from uxo.world import controller, scripted

    assert body.Body is body.RobotBody
    assert scripted.clear_field is controller.clear_field
    assert scripted.blow_up is controller.blow_up


def _run_bounded(env: simpy.Environment, until: float, steps: int = 10_000) -> None:
    """Run ``env`` up to ``until``, but at most ``steps`` events.

    A world spinning in one instant fails the test instead of hanging it.
    """
    for _ in range(steps):
        if env.peek() > until:
            return
        env.step()
    raise AssertionError(f"{steps} events and the clock is still at {env.now}")


def test_a_drain_too_fast_for_the_clock_makes_the_battery_flat_at_once() -> None:
    for rate in (1e17, 1e20, 1e300):
        env = simpy.Environment(initial_time=1000.0)  # late: 1e-18 s is under the resolution
        b, said = _battery(RobotSpec(start=(0.0, 0.0), battery=100.0, battery_low=25.0), env)
        b.catch_up()
        b.set_rate(1, rate)
        _run_bounded(env, 2000.0)
        b.catch_up()
        assert b.level == 0.0 and b.dead
        assert said == [(1000, "battery-used"), (1000, "<<<THE BATTERY IS LOW>>>."),
                        (1000, "battery-low"), (1000, "<<<THE BATTERY IS FLAT>>>."),
                        (1000, "battery-flat")]


def test_a_recharge_too_fast_for_the_clock_fills_the_battery_at_once() -> None:
    env = simpy.Environment(initial_time=1000.0)
    spec = RobotSpec(start=(0.0, 0.0), battery=100.0, battery_low=25.0, battery_start=40.0)
    b, _ = _battery(spec, env)
    full = b.when_full()
    b.set_rate(1, -1e20)
    _run_bounded(env, 2000.0)
    assert full.triggered and env.now == 1000.0 and b.level == 100.0


def test_a_world_whose_drain_is_too_fast_for_the_clock_still_comes_to_an_end() -> None:
    from collections.abc import Generator
    from dataclasses import replace

    from uxo.world import ActFailed, World, builtin_scenario

    sc = builtin_scenario("appendix-a-gather")
    for key, act in (("drain_per_metre", "goto"), ("drain_per_second", "turn")):
        env = simpy.Environment()
        w = World(replace(sc, robot=replace(sc.robot, **{key: 1e20})), env)

        def later(w: World = w, act: str = act) -> Generator[Any, Any, str]:
            yield w.env.timeout(1000.0)  # late: the time to flat is under the resolution
            try:
                yield from (w.goto("Z1") if act == "goto" else w.turn_to("Z3"))
            except ActFailed as e:
                return e.reason
            return "done"

        proc = env.process(later())
        _run_bounded(env, 1e6)
        assert proc.value == "the battery is flat" and w.snapshot()["battery_dead"]
