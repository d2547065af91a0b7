"""The ASCII world: acts take simulated time, stop cleanly, and read like Appendix A."""

from __future__ import annotations

from collections.abc import Generator
from dataclasses import replace
from typing import Any

import pytest
import simpy

from uxo.world import (
    DESTROYED,
    DROP_OFF,
    FIELD,
    GRIPPER,
    ActFailed,
    Fault,
    ObjectSpec,
    Outcome,
    RobotSpec,
    Scenario,
    World,
    Zone,
    builtin_scenario,
)
from uxo.world.geometry import Rect, distance


class Run:
    """A world with its lines and percepts recorded, and a way to run one act at a time."""

    def __init__(self, scenario: Scenario) -> None:
        self.env = simpy.Environment()
        self.lines: list[tuple[float, str]] = []
        self.percepts: list[tuple[float, str, dict[str, Any]]] = []
        self.world = World(scenario, self.env, lambda t, s: self.lines.append((t, s)),
                           lambda t, k, d: self.percepts.append((t, k, d)))

    def act(self, gen: Generator[Any, Any, Outcome], stop_after: float | None = None,
            term: str | None = None) -> Outcome | ActFailed:
        """Run one act to its end (stopping it after ``stop_after`` s); its outcome or failure."""
        if term:
            self.world.notify_act("start", term)
        proc = self.env.process(gen)
        if stop_after is not None:
            def stopper() -> Generator[Any, Any, None]:
                yield self.env.timeout(stop_after)
                if proc.is_alive:
                    proc.interrupt("stop")
            self.env.process(stopper())
        try:
            result: Outcome | ActFailed = self.env.run(until=proc)
        except ActFailed as e:
            result = e
        if term and not isinstance(result, ActFailed):
            self.world.notify_act("end", term)
        return result

    def text(self) -> list[str]:
        return [s for _, s in self.lines]

    def kinds(self) -> list[str]:
        return [k for _, k, _ in self.percepts]


def small(objects: tuple[ObjectSpec, ...] = (), faults: tuple[Fault, ...] = (),
          **robot: Any) -> Scenario:
    """A 100 m field F, a drop-off D and a recharge station R south of it, parking P."""
    spec = RobotSpec(start=(50.0, -20.0), drain_per_metre=0.1, drain_per_second=0.0)
    spec = replace(spec, **robot)
    zones = (
        Zone("F", "field", Rect(0.0, 0.0, 100.0, 100.0)),
        Zone("D", "drop-off", Rect(0.0, -30.0, 10.0, -10.0)),
        Zone("R", "recharge", Rect(90.0, -30.0, 100.0, -10.0)),
        Zone("P", "parking", Rect(20.0, -30.0, 80.0, -10.0)),
    )
    return Scenario("small", spec, zones, objects, faults)


UXO_AT_50_50 = (ObjectSpec("uxo", (50.0, 50.0)),)


def gather_script(run: Run, terms: bool = True) -> None:
    """Drive the Appendix A gathering as the agent does, act by act, with act notices."""
    w = run.world

    def act(gen: Generator[Any, Any, Outcome], term: str) -> Outcome:
        r = run.act(gen, term=term if terms else None)
        assert not isinstance(r, ActFailed), r
        return r

    act(w.goto("Z1"), "Goto(Z1)")
    while act(w.search("Z1"), "Search") is Outcome.FOUND_UXO:
        act(w.pick_up(), "Pick-up")
        act(w.turn_to("Z4"), "Turn-to(Z4)")
        act(w.goto("Z4"), "Goto(Z4)")
        act(w.drop(), "Drop")
        if w.is_battery_low:
            act(w.turn_to("Z3"), "Turn-to(Z3)")
            act(w.goto("Z3"), "Goto(Z3)")
            act(w.recharge(), "Recharge-battery")
        act(w.turn_to("Z1"), "Turn-to(Z1)")
        act(w.goto("Z1"), "Goto(Z1)")
    act(w.turn_to("Z2"), "Turn-to(Z2)")
    act(w.goto("Z2"), "Goto(Z2)")


# ---------------------------------------------------------------------------------------
# Appendix A


def test_going_to_a_zone_ends_at_its_nearest_point() -> None:
    run = Run(builtin_scenario("appendix-a-gather"))
    assert run.act(run.world.goto("Z1")) is Outcome.DONE
    assert run.text() == [
        "The robot is going to WORLD:Z1.",
        "The robot is in WORLD:Z1 at the point: (150.00, 5.00).",
    ]
    assert run.world.robot.at == (150.0, 5.0)
    assert run.env.now == pytest.approx(25.0)  # 25 m at 1 m/s, already facing north


def test_the_appendix_a_gathering_arrives_where_the_paper_says() -> None:
    run = Run(builtin_scenario("appendix-a-gather"))
    gather_script(run)
    arrivals = [s for s in run.text() if " at the point: " in s]
    assert arrivals == [
        "The robot is in WORLD:Z1 at the point: (150.00, 5.00).",
        "The robot is in WORLD:Z4 at the point: (35.81, 3.69).",
        "The robot is in WORLD:Z1 at the point: (35.81, 5.00).",
        "The robot is in WORLD:Z4 at the point: (35.81, 3.69).",
        "The robot is in WORLD:Z3 at the point: (32.00, -5.00).",
        "The robot is in WORLD:Z1 at the point: (32.00, 5.00).",
        "The robot is in WORLD:Z2 at the point: (38.00, -5.00).",
    ]
    snap = run.world.snapshot()
    assert snap["uxo"] == {"total": 2, "in_dropoff": 2, "destroyed": 0, "in_field": 0, "held": 0}
    assert not snap["battery_dead"]


def test_searching_reads_like_appendix_a() -> None:
    run = Run(builtin_scenario("appendix-a-gather"))
    run.act(run.world.goto("Z1"))
    run.lines.clear()
    assert run.act(run.world.search("Z1")) is Outcome.FOUND_UXO
    obj = "(WORLD::ORANGE 204.0638 22.035358)"
    assert run.text() == [
        "The robot is searching for a UXO . . .",
        "Object found at: (204.06, 22.04).",
        f"The robot is going near the object {obj} . . .",
        f"The robot is looking at the object {obj}.",
        f"The robot is near the object {obj}.",
        "The robot is going to examine object.",
        "OBJECT FOUND IS A UXO.",
    ]
    assert run.percepts[-1][1:] == ("near-object",
                                    {"kind": "uxo", "id": 0, "at": [204.0638, 22.035358]})
    assert distance(run.world.robot.at, (204.0638, 22.035358)) == pytest.approx(5.0)


def test_a_search_goes_on_past_clutter_and_says_when_the_zone_is_clear() -> None:
    run = Run(builtin_scenario("appendix-a-gather"))
    gather_script(run)
    text = run.text()
    i = text.index("Object found at: (30.00, 151.88).")
    assert text[i + 5: i + 7] == ["OBJECT FOUND IS NOT A UXO.",
                                  "The robot is searching for a UXO . . ."]
    assert ("zone-clear" in run.kinds())
    assert text.count("OBJECT FOUND IS NOT A UXO.") == 2


def test_the_battery_goes_low_on_the_second_arrival_in_z4_as_in_the_paper() -> None:
    run = Run(builtin_scenario("appendix-a-gather"))
    gather_script(run)
    text = run.text()
    i = text.index("<<<THE BATTERY IS LOW>>>.")
    assert text[i - 1] == "The robot is in WORLD:Z4 at the point: (35.81, 3.69)."
    assert text[:i].count("The robot is going to WORLD:Z4.") == 2
    assert text[i + 1] == "The robot is dropping the UXO."
    assert text.count("<<<THE BATTERY IS LOW>>>.") == 1
    assert "The robot is recharging the battery." in text
    assert run.kinds().count("battery-full") == 1


def test_the_appendix_a_blowup_hides_and_the_bangs_interleave_with_going() -> None:
    run = Run(builtin_scenario("appendix-a-blowup"))
    w = run.world

    def act(gen: Generator[Any, Any, Outcome], term: str) -> Outcome:
        r = run.act(gen, term=term)
        assert not isinstance(r, ActFailed), r
        return r

    act(w.goto("Z1"), "Goto(Z1)")
    assert act(w.search("Z1"), "Search") is Outcome.FOUND_UXO
    act(w.place_charge(), "Place-charge")
    act(w.hide(), "Hide")
    act(w.turn_to("Z3"), "Turn-to(Z3)")
    act(w.goto("Z3"), "Goto(Z3)")
    text = run.text()
    found = [s for s in text if s.startswith("Object found at:")]
    assert found == ["Object found at: (21.10, 317.18).", "Object found at: (187.23, 327.45).",
                     "Object found at: (36.72, 347.09)."]
    obj = "(WORLD::ORANGE 36.72171 347.08948)"
    i = text.index("The robot has a charge.")
    assert text[i + 1] == f"The robot is placing a charge on the UXO {obj}."
    assert text[i + 2] == "The robot is looking for a safe place. . ."
    assert text[i + 3].startswith("The robot is going to the point: (")
    assert text[i + 4] == "The robot is at a safe place."
    assert text[i + 5] == "<<<THE BATTERY IS LOW>>>."
    going = text.index("The robot is going to WORLD:Z3.")
    arrived = text.index("The robot is in WORLD:Z3 at the point: (32.00, -5.00).")
    assert text[going + 1: arrived] == ["!!BANG!!"] + ["BANG!"] * 7
    assert w.snapshot()["uxo"]["destroyed"] == 1
    assert w.robot.motor_ok
    # As in the paper, the explosion is sensed only after the robot is in Z3 (the blowup's
    # explosion_sense_delay), during the recharging that follows.
    assert [d for _, k, d in run.percepts if k == "explosion"] == []
    w.env.run(until=w.env.now + w.spec.explosion_sense_delay)
    explosion = [d for _, k, d in run.percepts if k == "explosion"]
    assert explosion == [{"at": [36.72171, 347.08948], "destroyed": 1}]


def test_the_blowup_battery_goes_low_again_after_turning_to_z2() -> None:
    run = Run(builtin_scenario("appendix-a-blowup"))
    w = run.world
    for gen, term in [(w.goto("Z1"), "Goto(Z1)"), (w.search(), "Search"),
                      (w.place_charge(), "Place-charge"), (w.hide(), "Hide"),
                      (w.turn_to("Z3"), "Turn-to(Z3)"), (w.goto("Z3"), "Goto(Z3)"),
                      (w.recharge(), "Recharge-battery"), (w.turn_to("Z1"), "Turn-to(Z1)"),
                      (w.goto("Z1"), "Goto(Z1)"), (w.search(), "Search"),
                      (w.turn_to("Z2"), "Turn-to(Z2)"), (w.goto("Z2"), "Goto(Z2)"),
                      (w.turn_to("Z3"), "Turn-to(Z3)"), (w.goto("Z3"), "Goto(Z3)")]:
        assert not isinstance(run.act(gen, term=term), ActFailed)
    text = run.text()
    i = text.index("The robot is looking towards WORLD:Z2.")
    assert text[i + 1] == "<<<THE BATTERY IS LOW>>>."
    assert text.count("<<<THE BATTERY IS LOW>>>.") == 2
    assert text[-1] == "The robot is in WORLD:Z3 at the point: (32.00, -5.00)."
    assert not w.battery_dead


def test_the_same_scenario_gives_identical_lines_and_percepts() -> None:
    a, b = Run(builtin_scenario("appendix-a-gather")), Run(builtin_scenario("appendix-a-gather"))
    gather_script(a)
    gather_script(b)
    assert a.lines == b.lines and a.percepts == b.percepts


# ---------------------------------------------------------------------------------------
# Going, turning, stopping


def test_a_stopped_goto_leaves_the_robot_where_it_got_to() -> None:
    run = Run(small())
    assert run.act(run.world.goto("F"), stop_after=10.0) is Outcome.STOPPED
    assert run.world.robot.at == pytest.approx((50.0, -10.0))
    assert run.world.battery == pytest.approx(100.0 - 10 * 0.1)
    assert run.text() == ["The robot is going to WORLD:F."]
    # going again finishes the rest of the way
    assert run.act(run.world.goto("F")) is Outcome.DONE
    assert run.world.robot.at == (50.0, 0.0)
    assert run.world.battery == pytest.approx(100.0 - 20 * 0.1)


def test_a_stopped_goto_reports_leaving_and_entering_zones() -> None:
    run = Run(small())
    run.act(run.world.goto("F"), stop_after=15.0)  # from P (y -20) to y -5: out of P
    assert [k for k in run.kinds()] == ["battery-used", "left-zone"]
    assert run.percepts[1][2]["zone"] == "P"


def test_going_turns_first_at_the_turn_rate() -> None:
    run = Run(small(turn_rate=45.0))
    run.act(run.world.goto("D"))  # from (50, -20) facing north to (10, -20): west, 90 deg
    assert run.world.robot.at == (10.0, -20.0)
    assert run.env.now == pytest.approx(2.0 + 40.0)
    assert run.world.robot.heading == pytest.approx(180.0)


def test_a_turn_faces_the_zone_and_says_so_at_its_end() -> None:
    run = Run(small(turn_rate=90.0, drain_per_second=1.0))
    assert run.act(run.world.turn_to("R")) is Outcome.DONE  # east: a 90 degree turn
    assert run.world.robot.heading == pytest.approx(0.0)
    assert run.env.now == pytest.approx(1.0)
    assert run.lines == [(pytest.approx(1.0), "The robot is looking towards WORLD:R.")]
    assert run.world.battery == pytest.approx(99.0)
    assert run.percepts[-1][1:] == ("facing", {"zone": "R", "role": "recharge"})


def test_a_stopped_turn_keeps_the_heading_reached() -> None:
    run = Run(small(turn_rate=10.0))
    assert run.act(run.world.turn_to("R"), stop_after=3.0) is Outcome.STOPPED
    assert run.world.robot.heading == pytest.approx(60.0)
    assert run.text() == []


def test_going_to_an_unknown_zone_fails() -> None:
    run = Run(small())
    r = run.act(run.world.goto("Nowhere"))
    assert isinstance(r, ActFailed) and r.reason == "there is no zone named Nowhere"
    assert r.act == "Goto(Nowhere)"


def test_two_locomotion_acts_at_once_are_refused() -> None:
    run = Run(small())
    first = run.env.process(run.world.goto("F"))
    second = run.env.process(run.world.goto("D"))
    with pytest.raises(ActFailed, match="already moving"):
        run.env.run(until=second)
    assert run.env.run(until=first) is Outcome.DONE


# ---------------------------------------------------------------------------------------
# Objects


def test_a_stopped_pick_up_leaves_the_object_where_it_was() -> None:
    run = Run(small(UXO_AT_50_50))
    w = run.world
    assert run.act(w.search("F")) is Outcome.FOUND_UXO
    assert run.act(w.pick_up(), stop_after=1.0) is Outcome.STOPPED
    assert w.objects[0].where == FIELD and w.robot.holding is None
    assert run.act(w.pick_up()) is Outcome.DONE
    assert w.objects[0].where == GRIPPER and w.robot.holding is w.objects[0]
    assert run.kinds()[-1] == "holding"
    assert "The robot is picking up the UXO." in run.text()


def test_picking_up_with_nothing_near_fails() -> None:
    run = Run(small(UXO_AT_50_50))
    r = run.act(run.world.pick_up())
    assert isinstance(r, ActFailed) and r.reason == "there is nothing near to pick up"


def test_dropping_in_a_drop_off_zone_disposes_of_the_uxo() -> None:
    run = Run(small(UXO_AT_50_50))
    w = run.world
    for gen in (w.search("F"), w.pick_up(), w.goto("D"), w.drop()):
        assert not isinstance(run.act(gen), ActFailed)
    assert w.objects[0].where == DROP_OFF
    assert run.percepts[-1][1:] == ("empty-handed", {"where": "drop-off", "zone": "D"})
    assert w.snapshot()["uxo"]["in_dropoff"] == 1
    assert "The robot is dropping the UXO." in run.text()


def test_dropping_elsewhere_leaves_the_object_on_the_ground_unexamined() -> None:
    run = Run(small(UXO_AT_50_50))
    w = run.world
    for gen in (w.search("F"), w.pick_up(), w.goto("P"), w.drop()):
        assert not isinstance(run.act(gen), ActFailed)
    o = w.objects[0]
    assert o.where == FIELD and not o.examined and o.at == w.robot.at
    assert run.percepts[-1][1:] == ("empty-handed", {"where": "ground", "zone": None})
    # it lies outside the field now: searching the field finds nothing
    assert run.act(w.search("F")) is Outcome.ZONE_CLEAR


def test_a_stopped_drop_keeps_the_object_in_the_gripper() -> None:
    run = Run(small(UXO_AT_50_50))
    w = run.world
    run.act(w.search("F"))
    run.act(w.pick_up())
    assert run.act(w.drop(), stop_after=0.5) is Outcome.STOPPED
    assert w.objects[0].where == GRIPPER


def test_dropping_with_an_empty_gripper_fails() -> None:
    run = Run(small())
    r = run.act(run.world.drop())
    assert isinstance(r, ActFailed) and r.reason == "the gripper holds nothing"


def test_a_stopped_search_leaves_the_object_unexamined() -> None:
    run = Run(small(UXO_AT_50_50))
    w = run.world
    assert run.act(w.search("F"), stop_after=20.0) is Outcome.STOPPED
    assert not w.objects[0].examined
    assert run.act(w.search("F")) is Outcome.FOUND_UXO


def test_nearest_search_order_takes_the_nearest_object_first() -> None:
    objs = (ObjectSpec("clutter", (90.0, 90.0)), ObjectSpec("uxo", (60.0, 10.0)))
    run = Run(small(objs))
    run.act(run.world.search("F"))
    assert [s for s in run.text() if s.startswith("Object found")] == [
        "Object found at: (60.00, 10.00)."]


def test_sweep_search_order_takes_the_southernmost_object_first() -> None:
    objs = (ObjectSpec("uxo", (50.0, 40.0)), ObjectSpec("clutter", (95.0, 20.0)))
    run = Run(small(objs, search_order="sweep"))
    assert run.act(run.world.search("F")) is Outcome.FOUND_UXO
    assert [s for s in run.text() if s.startswith("Object found")] == [
        "Object found at: (95.00, 20.00).", "Object found at: (50.00, 40.00)."]


def test_searching_an_empty_zone_says_it_is_clear() -> None:
    run = Run(small())
    assert run.act(run.world.search("F")) is Outcome.ZONE_CLEAR
    assert run.text() == ["The robot is searching for a UXO . . ."]
    assert run.percepts == [(0.0, "zone-clear", {"zone": "F", "role": "field"})]


# ---------------------------------------------------------------------------------------
# Charges and explosions


def test_placing_a_charge_arms_it_and_the_explosion_destroys_the_uxo() -> None:
    run = Run(small(UXO_AT_50_50, charge_delay=30.0, blast_radius=20.0, bang_count=3,
                    bang_interval=1.0))
    w = run.world
    run.act(w.search("F"))
    assert run.act(w.place_charge()) is Outcome.DONE
    assert w.robot.charges == 2 and len(w.armed) == 1
    run.act(w.hide())
    assert all(distance(w.robot.at, c.at) > 20.0 for c in w.armed)
    run.env.run()
    assert w.objects[0].where == DESTROYED and not w.armed
    text = run.text()
    assert text[-4:] == ["!!BANG!!", "BANG!", "BANG!", "BANG!"]
    assert [k for k in run.kinds() if k in ("charge-placed", "safe", "explosion")] == [
        "charge-placed", "safe", "explosion"]
    assert w.snapshot()["uxo"]["destroyed"] == 1


def test_placing_a_charge_needs_a_charge_and_a_uxo_near() -> None:
    run = Run(small(UXO_AT_50_50, charges=0))
    r = run.act(run.world.place_charge())
    assert isinstance(r, ActFailed) and r.reason == "the robot has no charge left"
    run = Run(small(UXO_AT_50_50))
    r = run.act(run.world.place_charge())
    assert isinstance(r, ActFailed) and r.reason == "there is no UXO near the robot"


def test_a_stopped_placing_arms_nothing() -> None:
    run = Run(small(UXO_AT_50_50))
    run.act(run.world.search("F"))
    assert run.act(run.world.place_charge(), stop_after=1.0) is Outcome.STOPPED
    assert run.world.robot.charges == 3 and not run.world.armed


def test_a_robot_caught_in_the_blast_has_its_motor_damaged() -> None:
    run = Run(small(UXO_AT_50_50, charge_delay=10.0, blast_radius=30.0))
    w = run.world
    run.act(w.search("F"))
    run.act(w.place_charge())
    run.env.run()
    assert not w.robot.motor_ok
    assert "caught-in-blast" in run.kinds() and "motor-fault" in run.kinds()
    r = run.act(w.goto("D"))
    assert isinstance(r, ActFailed) and r.reason == "the motors need service"


def test_hiding_with_nothing_armed_stays_put() -> None:
    run = Run(small())
    assert run.act(run.world.hide()) is Outcome.DONE
    assert run.text() == ["The robot is looking for a safe place. . .",
                          "The robot is at a safe place."]


def test_hiding_stays_inside_the_world() -> None:
    # a UXO in the corner: the way out of the blast radius runs along the world's edges
    run = Run(small((ObjectSpec("uxo", (2.0, 98.0)),), blast_radius=60.0))
    w = run.world
    run.act(w.search("F"))
    run.act(w.place_charge())
    assert run.act(w.hide()) is Outcome.DONE
    assert w.bounds.contains(w.robot.at)
    assert distance(w.robot.at, (2.0, 98.0)) > 60.0


# ---------------------------------------------------------------------------------------
# The battery


def test_the_battery_drains_with_distance_and_with_work() -> None:
    run = Run(small(UXO_AT_50_50, drain_per_metre=0.1, drain_per_second=0.5, pick_time=4.0))
    w = run.world
    run.act(w.goto("F"))          # 20 m, no turn
    assert w.battery == pytest.approx(98.0)
    run.act(w.wait(100.0))        # waiting costs nothing
    assert w.battery == pytest.approx(98.0)
    run.act(w.search("F"))        # 45 m, then examining 2 s
    assert w.battery == pytest.approx(98.0 - 4.5 - 1.0)
    run.act(w.pick_up())
    assert w.battery == pytest.approx(98.0 - 4.5 - 1.0 - 2.0)


def test_the_battery_goes_low_once_per_crossing_at_the_moment_it_crosses() -> None:
    run = Run(small(battery=10.0, battery_low=9.0, drain_per_metre=0.1))
    w = run.world
    run.act(w.goto("F"))  # 20 m, 0.1 a metre: the level crosses 9 after 10 m
    lows = [(t, d) for t, k, d in run.percepts if k == "battery-low"]
    assert lows == [(pytest.approx(10.0), {"level": 9.0})]
    text = run.text()
    assert text.index("<<<THE BATTERY IS LOW>>>.") == 1  # between going and arriving
    run.act(w.goto("R"))
    assert run.kinds().count("battery-low") == 1
    run.act(w.recharge())
    run.act(w.goto("F"))
    assert run.kinds().count("battery-low") == 2  # a new crossing after recharging


def test_a_flat_battery_fails_the_act_where_it_went_flat_and_never_goes_below_zero() -> None:
    run = Run(small(battery=3.0, battery_low=1.0, drain_per_metre=0.1))
    r = run.act(run.world.goto("F"))  # 30 m of battery, 20 m to go: fine
    assert r is Outcome.DONE
    r = run.act(run.world.goto("R"))  # (50, 0) -> (90, -10): 41 m, flat after 10 m
    assert isinstance(r, ActFailed) and r.reason == "the battery is flat"
    w = run.world
    assert w.battery == 0.0 and w.battery_dead and w.battery_min == 0.0
    assert distance((50.0, 0.0), w.robot.at) == pytest.approx(10.0)
    assert "battery-flat" in run.kinds()
    r = run.act(w.goto("F"))
    assert isinstance(r, ActFailed) and r.reason == "the battery is flat"
    assert w.snapshot()["battery_dead"] is True


def test_recharging_fills_the_battery_over_time() -> None:
    run = Run(small(battery_start=40.0, recharge_rate=2.0))
    w = run.world
    r = run.act(w.recharge())
    assert isinstance(r, ActFailed) and r.reason == "the robot is not at a recharging station"
    run.act(w.goto("R"))
    level = w.battery
    t0 = run.env.now
    assert run.act(w.recharge()) is Outcome.DONE
    assert w.battery == 100.0
    assert run.env.now - t0 == pytest.approx((100.0 - level) / 2.0)
    assert run.percepts[-1][1:] == ("battery-full", {"level": 100.0})
    assert "The robot is recharging the battery." in run.text()


def test_a_full_battery_is_sensed_full_no_more_at_its_first_draw_and_full_again_only_at_the_capacity() -> None:  # noqa: E501 - the test name is its sentence
    run = Run(small(recharge_rate=2.0))
    w = run.world
    assert w.is_battery_full
    run.act(w.goto("R"))
    assert not w.is_battery_full and run.kinds().count("battery-used") == 1
    assert run.percepts[0][1:] == ("battery-used", {"level": 100.0})  # at the first draw
    run.act(w.goto("F"))
    assert run.kinds().count("battery-used") == 1  # once, not at every draw
    run.act(w.goto("R"))
    assert run.act(w.recharge(), stop_after=1.0) is Outcome.STOPPED
    assert not w.is_battery_full and "battery-full" not in run.kinds()  # charged, not full
    assert run.act(w.recharge()) is Outcome.DONE
    assert w.is_battery_full and run.kinds()[-1] == "battery-full"
    run.act(w.goto("F"))
    assert run.kinds().count("battery-used") == 2  # full again, then drawn on again


def test_a_battery_that_starts_part_charged_is_not_full() -> None:
    run = Run(small(battery_start=50.0))
    assert not run.world.is_battery_full
    run.act(run.world.goto("F"))
    assert "battery-used" not in run.kinds()


def test_a_stopped_recharge_keeps_the_charge_reached() -> None:
    run = Run(small(battery_start=40.0, recharge_rate=2.0))
    w = run.world
    run.act(w.goto("R"))
    level = w.battery
    assert run.act(w.recharge(), stop_after=5.0) is Outcome.STOPPED
    assert w.battery == pytest.approx(level + 10.0)


def test_a_robot_that_starts_low_senses_it_at_once() -> None:
    run = Run(small(battery_start=10.0))
    run.env.run()
    assert run.percepts == [(0.0, "battery-low", {"level": 10.0})]


def test_the_battery_low_waiter_succeeds_at_the_next_low_percept() -> None:
    run = Run(small(battery=10.0, battery_low=9.0))
    ev = run.world.when_battery_low()
    run.act(run.world.goto("F"))
    assert ev.triggered and ev.value == {"level": 9.0}


# ---------------------------------------------------------------------------------------
# Faults


def test_a_motor_fault_at_a_time_stops_the_going_where_it_got_to() -> None:
    run = Run(small(faults=(Fault("motor-fault", at=5.0), Fault("motor-repair", at=100.0))))
    w = run.world
    r = run.act(w.goto("F"))
    assert isinstance(r, ActFailed) and r.reason == "the motors need service"
    assert w.robot.at == pytest.approx((50.0, -15.0))
    assert "<<<A MOTOR NEEDS SERVICE>>>." in run.text()
    assert run.kinds()[:2] == ["battery-used", "motor-fault"]
    r = run.act(w.turn_to("R"))
    assert isinstance(r, ActFailed)
    r = run.act(w.pick_up())  # the gripper is not a motor: it fails for its own reason
    assert isinstance(r, ActFailed) and r.reason == "there is nothing near to pick up"
    run.act(w.wait(100.0))
    assert w.robot.motor_ok and "motor-ok" in run.kinds()
    assert run.act(w.goto("F")) is Outcome.DONE


def test_a_fault_on_the_nth_end_of_an_act_fires_exactly_then() -> None:
    fault = Fault("battery-low", on="end:Goto(F)", nth=2)
    run = Run(small(faults=(fault,)))
    w = run.world
    run.act(w.goto("F"), term="Goto(F)")
    assert "battery-low" not in run.kinds()
    run.act(w.goto("F"), term="goto(f)")
    assert run.kinds()[-1] == "battery-low"
    assert w.battery == 25.0
    run.act(w.goto("F"), term="Goto(F)")
    assert run.kinds().count("battery-low") == 1


def test_a_fault_on_a_start_fires_before_the_act_runs() -> None:
    fault = Fault("motor-fault", on="start:Goto")
    run = Run(small(faults=(fault,)))
    r = run.act(run.world.goto("F"), term="Goto(F)")
    assert isinstance(r, ActFailed) and r.reason == "the motors need service"
    assert run.world.robot.at == (50.0, -20.0)


def test_a_fault_after_a_start_fires_in_the_middle_of_the_act() -> None:
    fault = Fault("obstacle", on="start:Goto(F)", after=7.0)
    run = Run(small(faults=(fault,)))
    r = run.act(run.world.goto("F"), term="Goto(F)")
    assert isinstance(r, ActFailed) and r.reason == "an obstacle blocks the way"
    assert run.world.robot.at == pytest.approx((50.0, -13.0))
    assert "The robot is blocked by an obstacle at: (50.00, -13.00)." in run.text()
    assert run.act(run.world.goto("F")) is Outcome.DONE  # only that one


def test_an_obstacle_with_nothing_moving_blocks_the_next_locomotion() -> None:
    run = Run(small(faults=(Fault("obstacle", at=1.0),)))
    run.act(run.world.wait(2.0))
    r = run.act(run.world.goto("F"))
    assert isinstance(r, ActFailed) and r.reason == "an obstacle blocks the way"
    assert run.act(run.world.goto("F")) is Outcome.DONE


def test_a_false_battery_low_is_sensed_but_leaves_the_battery_alone() -> None:
    run = Run(small(faults=(Fault("false-battery-low", at=1.0),)))
    run.env.run()
    assert run.percepts == [(1.0, "battery-low", {"level": 25.0, "sensor_glitch": True})]
    assert run.world.battery == 100.0


def test_a_dud_charge_does_not_go_off_and_its_uxo_can_be_found_again() -> None:
    run = Run(small(UXO_AT_50_50, faults=(Fault("dud-charge", at=0.0),), charge_delay=10.0))
    w = run.world
    run.act(w.search("F"))
    run.act(w.place_charge())
    run.env.run()
    assert w.objects[0].where == FIELD and not w.objects[0].examined
    assert "The charge did not go off." in run.text() and "!!BANG!!" not in run.text()
    assert "dud-charge" in run.kinds()
    assert run.act(w.search("F")) is Outcome.FOUND_UXO


def test_a_battery_low_fault_while_going_is_real_and_the_going_goes_on() -> None:
    run = Run(small(faults=(Fault("battery-low", at=10.0),)))
    assert run.act(run.world.goto("F")) is Outcome.DONE
    assert run.world.battery == pytest.approx(25.0 - 10 * 0.1)
    assert run.percepts[:2] == [
        (0.0, "battery-used", {"level": 100.0}),
        (10.0, "battery-low", {"level": 25.0}),
    ]


def test_inject_makes_a_fault_happen_now() -> None:
    run = Run(small())
    run.world.inject("battery-low")
    assert run.world.battery == 25.0 and run.kinds() == ["battery-used", "battery-low"]


# ---------------------------------------------------------------------------------------
# Other acts, the snapshot


def test_talking_and_waiting_take_time_and_print_nothing() -> None:
    run = Run(small(talk_time=4.0, drain_per_second=0.25))
    assert run.act(run.world.talk("you")) is Outcome.DONE
    assert run.env.now == 4.0 and run.world.battery == 99.0
    assert run.act(run.world.wait(6.0)) is Outcome.DONE
    assert run.env.now == 10.0 and run.lines == []


def test_acts_can_be_had_by_their_paper_names() -> None:
    run = Run(small(UXO_AT_50_50))
    w = run.world
    assert run.act(w.act("Goto", "F")) is Outcome.DONE
    assert run.act(w.act("Search")) is Outcome.FOUND_UXO
    assert run.act(w.act("Pick-up")) is Outcome.DONE
    assert run.act(w.act("Turn-to", "D")) is Outcome.DONE
    assert run.act(w.act("goto", "D")) is Outcome.DONE
    assert run.act(w.act("Drop")) is Outcome.DONE
    assert run.act(w.act("Talk-to", "you")) is Outcome.DONE
    assert run.act(w.act("Wait", "2")) is Outcome.DONE
    with pytest.raises(ValueError):
        w.act("Fly")


def test_the_snapshot_is_plain_data_for_the_event_log() -> None:
    import json

    run = Run(builtin_scenario("appendix-a-gather"))
    snap = run.world.snapshot()
    json.dumps(snap)
    assert snap["uxo"] == {"total": 2, "in_dropoff": 0, "destroyed": 0, "in_field": 2, "held": 0}
    assert snap["robot"]["at"] == [150.0, -20.0] and snap["robot"]["zones"] == ["Z2"]
    assert snap["battery_min"] == 100.0 and snap["battery_dead"] is False
    assert len(snap["objects"]) == 4 and snap["objects"][0]["where"] == "field"


def test_the_world_holds_no_global_state_between_runs() -> None:
    a = Run(small(UXO_AT_50_50))
    a.act(a.world.search("F"))
    b = Run(small(UXO_AT_50_50))
    assert not b.world.objects[0].examined


def test_a_battery_that_runs_flat_just_as_the_robot_arrives_lets_it_arrive() -> None:
    run = Run(small(battery_start=2.0, drain_per_metre=0.1))
    assert run.act(run.world.goto("F")) is Outcome.DONE  # 20 m: exactly the charge left
    w = run.world
    assert w.robot.at == (50.0, 0.0) and w.battery == 0.0 and w.battery_dead
    assert "battery-flat" in run.kinds()
    run.env.run()  # the world's own notice to the act, now over, is dropped
    r = run.act(w.turn_to("R"))
    assert isinstance(r, ActFailed) and r.reason == "the battery is flat"


def test_a_stopped_hide_stays_where_it_got_to() -> None:
    run = Run(small(UXO_AT_50_50, blast_radius=40.0, charge_delay=1000.0))
    w = run.world
    run.act(w.search("F"))
    run.act(w.place_charge())
    start = w.robot.at
    assert run.act(w.hide(), stop_after=10.0) is Outcome.STOPPED
    assert 0.0 < distance(start, w.robot.at) <= 10.0
    assert "The robot is at a safe place." not in run.text()
    assert run.act(w.hide()) is Outcome.DONE
    assert distance(w.robot.at, (50.0, 50.0)) > 40.0
