"""Blowing UXOs up.

Hiding from the blast, waiting for it, running out of charges, and maps with no room to hide.
"""

from __future__ import annotations

from dataclasses import replace

from mission_helpers import (
    TWO_UXOS,
    Events,
    appendix_a,
    appendix_a_zones,
    clutter,
    run,
    uxo,
)
from uxo.world import builtin_scenario, parse_scenario


def _blowup(*commands: str) -> tuple[list[str], Events]:
    # Appendix A's map without its drop-off zone, two UXOs far in the field.
    return run(appendix_a(*commands, zones=appendix_a_zones(dropoff=False),
                          objects=[uxo(36.7, 347.1), uxo(172.3, 368.5)],
                          blast_radius=104.5, charge_delay=150.0, search_order="sweep"))


def test_a_robot_out_of_charges_marks_the_uxo_and_parks_instead_of_staying_by_it() -> None:
    lines, events = run(
        appendix_a(
            "Blow up the UXOs.", objects=TWO_UXOS, charges=1, blast_radius=40.0, charge_delay=90.0
        )
    )
    assert "I have no charge left: I am marking the UXO for the team." in lines
    assert lines[-1] == "I am in Z2."
    end = events[-1]
    assert end["status"] == "incomplete"  # a UXO is left for the team
    assert end["uxo"]["destroyed"] == 1 and end["uxo"]["in_field"] == 1


def test_blowing_up_again_while_hiding_from_an_armed_charge_waits_for_the_blast_before_searching() -> None:  # noqa: E501 - the test name is its sentence
    # "Stop." while the robot hides (the hiding goes on), then "Blow up the UXOs." again: the
    # new round's search is not to take the robot back into its own charge's blast.
    text, events = _blowup("Blow up the UXOs.", "@420 Stop.", "@430 Blow up the UXOs.")
    assert "A motor needs service." not in text
    end = events[-1]
    assert end["status"] == "done"
    assert end["uxo"]["destroyed"] == 2


def test_blowing_up_the_uxos_of_a_field_with_none_clears_it_parks_and_is_done() -> None:
    lines, events = run(appendix_a("Blow up the UXOs.", objects=[clutter(84.7668, 125.843216)]))
    assert "Z1 is cleared." in lines
    assert lines[-1] == "I am in Z2."
    assert events[-1]["status"] == "done"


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


def test_a_map_with_no_point_out_of_the_blast_of_a_uxo_is_loaded_with_a_warning_at_that_uxo() -> None:  # noqa: E501 - the test name is its sentence
    sc = parse_scenario(NO_ROOM.format(south=-30.0), file="x.toml")
    w = sc.warnings()
    assert len(w) == 1
    assert w[0].startswith("x.toml:19: warning: no point of the world is more than "
                           "robot.blast_radius (100 m) from the UXO at (40, 40)")
    assert "hide" in w[0]
    assert not [
        x for x in sc.warnings(["Clear the field."]) if "blast" in x
    ]  # nothing to hide from
    text, _ = run(sc)
    assert "I could not hide." in text  # what the warning foretells


def test_no_warning_of_no_room_to_hide_when_some_point_of_the_world_is_out_of_the_blast() -> None:
    # The far corner of the parking zone is 100.5 m from the UXO: the robot hides there.
    sc = parse_scenario(NO_ROOM.format(south=-200.0), file="x.toml")
    assert sc.warnings() == []
    text, _ = run(sc)
    assert "I hid." in text


def test_a_trip_that_would_be_within_the_blast_when_the_charge_goes_off_waits_for_the_blast() -> None:  # noqa: E501 - the test name is its sentence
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
    sc = replace(
        builtin_scenario("stay-clear"),
        commands=("Blow up the UXOs.", "@30 Stop.", "@31 What are you doing?"),
    )
    text, events = run(sc)
    assert text[text.index(": What are you doing?") + 1] == "I am hiding."
    assert "I hid." in text
    assert not [
        e for e in events if e["type"] == "act" and e["act"] == "Hide" and e["phase"] == "abort"
    ]
    assert not [e for e in events if e["type"] == "percept" and e["percept"] == "caught-in-blast"]
    assert events[-1]["status"] == "aborted"  # the task was given up
