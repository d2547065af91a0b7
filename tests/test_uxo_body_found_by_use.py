"""What an exploratory tester found wrong in the robot's body, its world and its scenario
loader, and is right now: each test is a mission or a scenario that went wrong before its
fix (a percept misread, a stale belief, a wrong count, a missing warning or location)."""

from __future__ import annotations

import io
from dataclasses import replace
from typing import Any

from mission_helpers import explorers_map, overlap_map, run, uxo
from sneps.terms import act_name, app, sym
from uxo.cli import Transcript
from uxo.mission import Mission
from uxo.world import Fault, builtin_scenario, parse_scenario
from uxo.world.geometry import heading_to


def test_a_real_low_battery_sensed_while_recharging_is_not_taken_for_a_false_reading() -> None:
    faults = [Fault("battery-low", on="start:Search"), Fault("battery-low", on="start:Recharge-battery", after=5.0)]
    text, events = run(explorers_map(faults=faults))
    assert "The battery is not low after all." not in text
    assert not [e for e in events if e["type"] == "percept" and e["percept"] == "battery-ok"]
    assert not [e for e in events if e["type"] == "act" and e["act"] == "Recharge-battery"
                and e["phase"] in ("abort", "stop")]
    assert "I recharged the battery." in text
    assert events[-1]["status"] == "done"


def battery_beliefs_never_clash(events: list[dict[str, Any]]) -> bool:
    """Replay the belief records of the battery: are Battery-full and Battery-low ever
    believed together?"""
    held: set[str] = set()
    for e in events:
        if e["type"] == "belief" and e["prop"] in ("Battery-full", "Battery-low"):
            (held.add if e["op"] == "assert" else held.discard)(e["prop"])
            if len(held) == 2:
                return False
    return True


def test_a_battery_low_sensed_in_the_instant_the_battery_went_full_makes_it_low_not_full_and_low() -> None:
    for second in ("false-battery-low", "battery-low"):
        faults = [Fault("battery-low", on="start:Search"), Fault(second, on="end:Recharge-battery")]
        text, events = run(explorers_map(faults=faults))
        assert not [s for s in text if "full" in s and "low" in s], second
        assert battery_beliefs_never_clash(events), second
        # The later reading wins, and is acted on: the robot recharges again.
        i = text.index("**<<<THE BATTERY IS LOW>>>.**", text.index("I am recharging the battery."))
        assert text[i + 1: i + 3] == ["The battery is low.", "I am recharging the battery."], second
        assert "The battery is full." in text[i:], second
        assert events[-1]["status"] == "done" and events[-1]["battery_min"] > 20.0, second


# The map with the drop-off zone and the parking zone inside the field (overlap_map): after
# the first trip to the drop-off zone the robot searches, turning away from it, and went back
# to it believing it still faced it (no Turn-to(Hole)).


def wrongly_faced(sc: Any) -> tuple[list[str], list[tuple[float, str, str]]]:
    """Run ``sc``, and at every start of an act check each believed ``Facing(z)`` against
    the robot's heading: the (time, act, zone) where the robot did not face z."""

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


def test_the_robot_believes_it_faces_a_zone_only_while_it_does_so_it_turns_before_each_trip() -> None:
    text, wrong = wrongly_faced(overlap_map())
    assert wrong == []
    trips = [i for i, s in enumerate(text) if s == "I am going to Hole."]
    assert len(trips) == 2
    assert all(text[i - 1] == "I am looking at Hole." and text[i - 2] == "I turned to Hole." for i in trips)
    faults = [Fault("battery-low", on="start:Search"), Fault("battery-low", on="start:Drop", nth=2)]
    assert wrongly_faced(explorers_map(faults=faults))[1] == []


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


NO_ROOM = """commands = ["Blow up the UXOs."]
[robot]
start = [0.0, -10.0]
speed = 3.0
[[zones]]
name = "Fld"
role = "field"
area = [0.0, 0.0, 100.0, 100.0]
[[zones]]
name = "Chg"
role = "recharge"
area = [-30.0, 30.0, -10.0, 50.0]
[[zones]]
name = "Park"
role = "parking"
area = [0.0, {south}, 20.0, -5.0]
[[objects]]
kind = "uxo"
at = [40.0, 40.0]
"""


def test_a_map_with_no_point_out_of_the_blast_of_a_uxo_is_loaded_with_a_warning_at_that_uxo() -> None:
    sc = parse_scenario(NO_ROOM.format(south=-30.0), file="x.toml")
    w = sc.warnings()
    assert len(w) == 1
    assert w[0].startswith("x.toml:19: warning: no point of the world is more than "
                           "robot.blast_radius (100 m) from the UXO at (40, 40)")
    assert "hide" in w[0]
    assert not [x for x in sc.warnings(["Clear the field."]) if "blast" in x]  # nothing to hide from
    text, _ = run(sc)
    assert "I could not hide." in text  # what the warning foretells


def test_no_warning_of_no_room_to_hide_when_some_point_of_the_world_is_out_of_the_blast() -> None:
    # The far corner of the parking zone is 100.5 m from the UXO: the robot hides there.
    sc = parse_scenario(NO_ROOM.format(south=-200.0), file="x.toml")
    assert sc.warnings() == []
    text, _ = run(sc)
    assert "I hid." in text


def test_a_scenario_missing_its_zones_is_refused_at_a_line_of_the_file() -> None:
    import pytest

    from uxo.world import ScenarioError

    with pytest.raises(ScenarioError) as info:
        parse_scenario('commands = ["Clear the field."]\n[robot]\nstart = [0.0, 0.0]\n', file="z.toml")
    assert info.value.line == 1
    assert info.value.format().startswith("z.toml:1: error: the scenario is missing the key 'zones'")


def test_a_scenario_that_is_not_utf8_is_refused_at_the_line_and_column_of_its_first_bad_byte(
        tmp_path: Any) -> None:
    import pytest

    from uxo.world import ScenarioError, builtin_scenario_path, load_scenario

    # Far into the file.
    text = builtin_scenario_path("stay-clear").read_bytes() + b"\n# " + b"x" * 10000 + b"\n" * 300
    path = tmp_path / "latin1.toml"
    path.write_bytes(text + b'name = "caf\xe9"\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    err = info.value
    assert (err.line, err.column) == (text.count(b"\n") + 1, len('name = "caf') + 1)
    assert err.format().startswith(f"{path}:{err.line}:{err.column}: error: the scenario is not UTF-8 text")
    path.write_bytes(b"\xff\xfe garbage\n")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert (info.value.line, info.value.column) == (1, 1)




def test_a_trip_that_would_be_within_the_blast_when_the_charge_goes_off_waits_for_the_blast() -> None:
    # The station is 71 m from the charge (blast radius 100 m): the robot, safe where it hid,
    # used to drive there with the charge armed and be caught ("A motor needs service").
    text, events = run("stay-clear")
    i = text.index("I am keeping clear of the charge.")
    assert text.index("**!!BANG!!**") > i
    assert text.index("I am going to Chg.") > text.index("**!!BANG!!**")
    assert not [e for e in events if e["type"] == "percept" and e["percept"] == "caught-in-blast"]
    end = events[-1]
    assert end["status"] == "done" and end["uxo"]["destroyed"] == 1


def test_a_trip_that_is_away_from_the_blast_when_the_charge_goes_off_does_not_wait() -> None:
    import simpy

    from uxo.world import World, builtin_scenario

    world = World(builtin_scenario("stay-clear"), simpy.Environment())
    from uxo.world.world import Charge, WorldObject

    uxo = WorldObject(0, "uxo", (40.0, 40.0))
    world.armed.append(Charge((40.0, 40.0), uxo, 0.0, 30.0))
    world._robot.at = (-40.0, -60.0)  # safe, 128 m from the charge
    assert world.endangered((-30.0, 30.0))  # at the station (71 m away) when it goes off
    world.armed[0] = Charge((40.0, 40.0), uxo, 0.0, 1.0)
    assert not world.endangered((-30.0, 30.0))  # it goes off while the robot is still far
    world.armed[0] = Charge((40.0, 40.0), uxo, 0.0, 30.0)
    assert not world.endangered((-40.0, -200.0))  # away from it
    world._robot.at = (40.0, 10.0)  # within the radius already: moving is no worse
    assert not world.endangered((-30.0, 30.0))


def test_stop_while_hiding_from_an_armed_charge_stops_the_task_but_not_the_hiding() -> None:
    sc = replace(builtin_scenario("stay-clear"), commands=("Blow up the UXOs.", "@30 Stop.", "@31 What are you doing?"))
    text, events = run(sc)
    assert text[text.index(": What are you doing?") + 1] == "I am hiding."
    assert "I hid." in text
    assert not [e for e in events if e["type"] == "act" and e["act"] == "Hide" and e["phase"] == "abort"]
    assert not [e for e in events if e["type"] == "percept" and e["percept"] == "caught-in-blast"]
    assert events[-1]["status"] == "aborted"  # the task was given up
