"""The zones of a map and their roles.

Zones named by role, maps missing a role, objects lying in zones other than the field, and what the
robot believes it faces.
"""

from __future__ import annotations

import io
from typing import Any

from mission_helpers import (
    Events,
    appendix_a,
    appendix_a_zones,
    explorers_map,
    overlap_map,
    run,
    three_objects,
    uxo,
    zone,
)
from sneps.terms import act_name, app, sym
from uxo.cli import Transcript
from uxo.mission import Mission
from uxo.world import Fault
from uxo.world.geometry import heading_to


def test_a_zone_may_be_named_like_a_snepslog_connective() -> None:
    text, events = run(three_objects(zones=appendix_a_zones(field="and")))
    assert "I am going to and." in text
    assert events[-1]["status"] == "done" and events[-1]["uxo"]["in_dropoff"] == 2


def test_are_you_at_a_role_is_answered_with_where_the_robot_is_at() -> None:
    text, _ = run(three_objects("Clear the field.", "@30 Are you at the recharging station?"))
    assert text[text.index(": Are you at the recharging station?") + 1] == "No, I am at the field."


def test_a_map_without_a_drop_off_zone_ends_the_run_with_the_task_incomplete() -> None:
    text, events = run(three_objects(zones=appendix_a_zones(dropoff=False)))
    end = events[-1]
    assert end["type"] == "end" and end["status"] == "incomplete"
    assert end["uxo"]["in_dropoff"] == 0
    assert text.count("I gave up dropping the UXO.") < 10


def test_an_act_given_up_before_it_began_is_not_reported_as_given_up() -> None:
    text, events = run(three_objects(zones=appendix_a_zones(dropoff=False)))
    assert [
        e for e in events if e["type"] == "act" and e["phase"] == "abort" and e["act"] == "Drop"
    ]
    assert "I gave up dropping the UXO." not in text  # it never began dropping


def test_a_field_without_a_drop_off_zone_is_not_finished_while_the_robot_holds_its_only_uxo() -> None:  # noqa: E501 - the test name is its sentence
    sc = appendix_a("Clear the field.", objects=[uxo(204.0638, 22.035358)],
                    zones=appendix_a_zones(dropoff=False))
    text, events = run(sc)
    assert events[-1]["uxo"]["held"] == 1
    assert events[-1]["status"] == "incomplete"
    assert not any("ActPlan" in line for line in text)


def _two_of_each(*commands: str) -> tuple[list[str], Events]:
    # Appendix A's map with two recharging stations (RA, RB) and two drop-off zones (DA, DB).
    return run(
        appendix_a(
            *commands,
            objects=[uxo(204.0, 22.0)],
            zones=[
                zone("Field", "field", 0.0, 5.0, 220.0, 400.0),
                zone("Park", "parking", 38.0, -30.0, 200.0, -5.0),
                zone("RA", "recharge", 0.0, -30.0, 32.0, -5.0),
                zone("RB", "recharge", 200.0, -30.0, 240.0, -5.0),
                zone("DA", "drop-off", 0.0, -4.0, 35.81, 3.69),
                zone("DB", "drop-off", 200.0, -4.0, 240.0, 3.69),
            ],
        )
    )


def _goto_starts(events: Events) -> list[str]:
    return [e["act"] for e in events if e["type"] == "act" and e["phase"] == "start"
            and e["act"].startswith("Goto(")]


def test_going_to_the_recharging_station_of_a_map_with_two_goes_to_the_nearest() -> None:
    # RB is 50 m from the robot, RA 118 m: "the recharging station" is the one the agent
    # would go to recharge, the nearest.
    _, events = _two_of_each("Go to the recharging station.")
    assert _goto_starts(events) == ["Goto(RB)"]


def test_the_drop_off_zone_named_by_its_role_is_the_nearest_one_from_where_the_robot_is_now() -> None:  # noqa: E501 - the test name is its sentence
    _, events = _two_of_each("Go to RA.", "Go to the drop-off zone.")
    assert _goto_starts(events) == ["Goto(RA)", "Goto(DA)"]
    _, events = _two_of_each("Go to RB.", "Go to the drop-off zone.")
    assert _goto_starts(events) == ["Goto(RB)", "Goto(DB)"]


def test_parking_a_robot_that_is_parked_already_does_not_turn_it_to_its_own_zone() -> None:
    # The robot starts in Park: "Park." has nothing to do, as "Go to Park." has not.
    text, events = _two_of_each("Park.")
    assert "I need not park: I am at the parking zone." in text
    assert [e for e in events if e["type"] == "act" and e["phase"] == "start"] == []
    assert events[-1]["status"] == "done"


def test_a_uxo_lying_in_the_drop_off_zone_from_the_start_is_counted_in_the_drop_off_zone() -> None:
    _, events = run(explorers_map(uxo(-20.0, 10.0)))
    end = events[-1]
    assert end["status"] == "done"
    assert end["uxo"] == {"total": 3, "in_dropoff": 3, "destroyed": 0, "in_field": 0, "held": 0}


def test_a_uxo_lying_in_a_drop_off_zone_inside_the_field_is_still_searched_for() -> None:
    import simpy

    from uxo.world import FIELD, World

    world = World(overlap_map(), simpy.Environment())
    assert [o.where for o in world.objects] == [FIELD] * 4
    assert world.snapshot()["uxo"]["in_field"] == 3


def test_a_uxo_lying_in_the_parking_zone_is_still_on_the_ground_and_counted_in_field() -> None:
    # Not disposed of, and no search of the field finds it: the counts still add up.
    _, events = run(explorers_map(uxo(10.0, -20.0)))
    end = events[-1]
    assert end["uxo"] == {"total": 3, "in_dropoff": 2, "destroyed": 0, "in_field": 1, "held": 0}


# The map with the drop-off zone and the parking zone inside the field (overlap_map): after
# the first trip to the drop-off zone the robot searches, turning away from it, and went back
# to it believing it still faced it (no Turn-to(Hole)).
def wrongly_faced(sc: Any) -> tuple[list[str], list[tuple[float, str, str]]]:
    """Run ``sc``, checking each believed ``Facing(z)`` against the robot's heading.

    The check is made at every start of an act; the result is the (time, act, zone) where the robot
    did not face z.
    """
    out = io.StringIO()
    mission = Mission(sc, line=Transcript(out), events=io.StringIO())
    world, kb, body = mission.world, mission.executive.kb, mission.body
    start = body.start
    wrong: list[tuple[float, str, str]] = []

    def checked(act: Any) -> None:
        r = world.robot
        for z in world.zones:
            if z.contains(r.at) or not kb.believes(app("Facing", sym(z.name))):
                continue
            off = (heading_to(r.at, z.nearest(r.at)) - r.heading + 180.0) % 360.0 - 180.0
            if abs(off) > 1.0:
                wrong.append((world.now, act_name(act), z.name))
        start(act)

    body.start = checked  # type: ignore[method-assign]
    mission.run()
    return out.getvalue().splitlines(), wrong


def test_the_robot_believes_it_faces_a_zone_only_while_it_does_so_it_turns_before_each_trip() -> None:  # noqa: E501 - the test name is its sentence
    text, wrong = wrongly_faced(overlap_map())
    assert wrong == []
    trips = [i for i, s in enumerate(text) if s == "I am going to Hole."]
    assert len(trips) == 2
    assert all(
        text[i - 1] == "I am looking at Hole." and text[i - 2] == "I turned to Hole." for i in trips
    )
    faults = [Fault("battery-low", on="start:Search"), Fault("battery-low", on="start:Drop", nth=2)]
    assert wrongly_faced(explorers_map(faults=faults))[1] == []
