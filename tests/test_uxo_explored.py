"""Found by running the agent on maps, faults and commands unlike the shipped scenarios:
each test is a mission that went wrong before its fix."""

from __future__ import annotations

from mission_helpers import Events, appendix_a, appendix_a_zones, clutter, run, uxo, zone
from uxo.world import Fault


def _two_of_each(*commands: str) -> tuple[list[str], Events]:
    # Appendix A's map with two recharging stations (RA, RB) and two drop-off zones (DA, DB).
    return run(appendix_a(*commands, objects=[uxo(204.0, 22.0)], zones=[
        zone("Field", "field", 0.0, 5.0, 220.0, 400.0), zone("Park", "parking", 38.0, -30.0, 200.0, -5.0),
        zone("RA", "recharge", 0.0, -30.0, 32.0, -5.0), zone("RB", "recharge", 200.0, -30.0, 240.0, -5.0),
        zone("DA", "drop-off", 0.0, -4.0, 35.81, 3.69), zone("DB", "drop-off", 200.0, -4.0, 240.0, 3.69)]))


def _goto_starts(events: Events) -> list[str]:
    return [e["act"] for e in events if e["type"] == "act" and e["phase"] == "start"
            and e["act"].startswith("Goto(")]


def test_going_to_the_recharging_station_of_a_map_with_two_goes_to_the_nearest() -> None:
    # RB is 50 m from the robot, RA 118 m: "the recharging station" is the one the agent
    # would go to recharge, the nearest.
    _, events = _two_of_each("Go to the recharging station.")
    assert _goto_starts(events) == ["Goto(RB)"]


def test_the_drop_off_zone_named_by_its_role_is_the_nearest_one_from_where_the_robot_is_now() -> None:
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


#: The two UXOs of Appendix A's gathering demonstration, without its clutter.
TWO_UXOS = (uxo(204.0638, 22.035358), uxo(84.7668, 125.843216))


def _gather(*commands: str, faults: tuple[Fault, ...] = ()) -> tuple[list[str], Events]:
    return run(appendix_a(*commands, objects=TWO_UXOS, faults=faults))


def test_a_motor_repair_due_after_the_task_was_given_up_still_happens_before_the_run_ends() -> None:
    faults = (Fault("motor-fault", on="end:Pick-up"), Fault("motor-repair", on="end:Pick-up", after=50.0))
    text, events = _gather("Clear the field.", faults=faults)
    assert "My motors are serviced. I am ready for a new task." in text
    end = events[-1]
    assert end["status"] == "aborted"  # the task given up is still the last word
    assert end["t"] >= 50.0


def test_a_fault_due_after_the_task_is_done_happens_and_the_agent_deals_with_it() -> None:
    text, events = _gather("Clear the field.", faults=(Fault("battery-low", at=3000.0),))
    end = events[-1]
    assert end["t"] > 3000.0 and end["status"] == "done"
    assert text[-1] == "The battery is full."


def test_a_motor_fault_due_after_every_task_is_done_gives_up_nothing_and_the_run_is_done() -> None:
    text, events = _gather("Clear the field.", faults=(Fault("motor-fault", at=3000.0),))
    assert "Please send someone to service my motors." in text
    end = events[-1]
    assert end["status"] == "done" and end["uxo"]["in_dropoff"] == 2


def _out_of_reach(command: str) -> tuple[list[str], Events]:
    # 200 m of driving from full to the low mark; the second UXO is some 430 m from the
    # station: it cannot be reached on one charge above the mark.
    return run(appendix_a(command, objects=[uxo(20.0, 50.0), uxo(200.0, 390.0)], battery=100.0,
                          battery_low=80.0, drain_per_metre=0.1, blast_radius=40.0, charge_delay=90.0))


def test_a_task_out_of_reach_of_one_charge_is_given_up_not_recharged_for_ever() -> None:
    for command in ("Clear the field.", "Blow up the UXOs."):
        text, events = _out_of_reach(command)
        end = events[-1]
        assert end["status"] == "aborted", command
        assert end["t"] < 20_000, command
        recharges = [e for e in events if e["type"] == "act" and e["phase"] == "end"
                     and e["act"] == "Recharge-battery"]
        assert 2 <= len(recharges) <= 4, command
        assert any("out of reach of one charge" in line for line in text), command
        assert not end["battery_dead"]
        assert end["uxo"]["in_field"] == 1  # the near UXO is disposed of, the far one is not


def test_a_robot_out_of_charges_marks_the_uxo_and_parks_instead_of_staying_by_it() -> None:
    lines, events = run(appendix_a("Blow up the UXOs.", objects=TWO_UXOS, charges=1, blast_radius=40.0,
                                   charge_delay=90.0))
    assert "I have no charge left: I am marking the UXO for the team." in lines
    assert lines[-1] == "I am in Z2."
    end = events[-1]
    assert end["status"] == "incomplete"  # a UXO is left for the team
    assert end["uxo"]["destroyed"] == 1 and end["uxo"]["in_field"] == 1


def _blowup(*commands: str) -> tuple[list[str], Events]:
    # Appendix A's map without its drop-off zone, two UXOs far in the field.
    return run(appendix_a(*commands, zones=appendix_a_zones(dropoff=False),
                          objects=[uxo(36.7, 347.1), uxo(172.3, 368.5)],
                          blast_radius=104.5, charge_delay=150.0, search_order="sweep"))


def test_blowing_up_again_while_hiding_from_an_armed_charge_waits_for_the_blast_before_searching() -> None:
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
