"""Found by running the agent on maps, faults and commands unlike the shipped scenarios:
each test is a mission that went wrong before its fix."""

from __future__ import annotations

from mission_helpers import Events, run
from uxo.world import parse_scenario

TWO_OF_EACH = """
name = "two-of-each"
seed = 1
commands = {commands}

[robot]
start = [150.0, -20.0]

[[zones]]
name = "Field"
role = "field"
area = [0.0, 5.0, 220.0, 400.0]

[[zones]]
name = "Park"
role = "parking"
area = [38.0, -30.0, 200.0, -5.0]

[[zones]]
name = "RA"
role = "recharge"
area = [0.0, -30.0, 32.0, -5.0]

[[zones]]
name = "RB"
role = "recharge"
area = [200.0, -30.0, 240.0, -5.0]

[[zones]]
name = "DA"
role = "drop-off"
area = [0.0, -4.0, 35.81, 3.69]

[[zones]]
name = "DB"
role = "drop-off"
area = [200.0, -4.0, 240.0, 3.69]

[[objects]]
kind = "uxo"
at = [204.0, 22.0]
"""


def _two_of_each(*commands: str) -> tuple[list[str], Events]:
    quoted = "[" + ", ".join(f'"{c}"' for c in commands) + "]"
    return run(parse_scenario(TWO_OF_EACH.format(commands=quoted), file="two-of-each.toml"))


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


GATHER = """
name = "gather"
seed = 1
commands = {commands}

[robot]
start = [150.0, -20.0]

[[zones]]
name = "Z1"
role = "field"
area = [0.0, 5.0, 220.0, 400.0]

[[zones]]
name = "Z2"
role = "parking"
area = [38.0, -30.0, 220.0, -5.0]

[[zones]]
name = "Z3"
role = "recharge"
area = [0.0, -30.0, 32.0, -5.0]

[[zones]]
name = "Z4"
role = "drop-off"
area = [0.0, -4.0, 35.81, 3.69]

[[objects]]
kind = "uxo"
at = [204.0638, 22.035358]

[[objects]]
kind = "uxo"
at = [84.7668, 125.843216]
{faults}
"""


def _gather(*commands: str, faults: str = "") -> tuple[list[str], Events]:
    quoted = "[" + ", ".join(f'"{c}"' for c in commands) + "]"
    return run(parse_scenario(GATHER.format(commands=quoted, faults=faults), file="gather.toml"))


def test_a_motor_repair_due_after_the_task_was_given_up_still_happens_before_the_run_ends() -> None:
    faults = ('[[faults]]\nkind = "motor-fault"\non = "end:Pick-up"\n'
              '[[faults]]\nkind = "motor-repair"\non = "end:Pick-up"\nafter = 50.0\n')
    text, events = _gather("Clear the field.", faults=faults)
    assert "My motors are serviced. I am ready for a new task." in text
    end = events[-1]
    assert end["status"] == "aborted"  # the task given up is still the last word
    assert end["t"] >= 50.0


def test_a_fault_due_after_the_task_is_done_happens_and_the_agent_deals_with_it() -> None:
    text, events = _gather("Clear the field.", faults='[[faults]]\nkind = "battery-low"\nat = 3000.0\n')
    end = events[-1]
    assert end["t"] > 3000.0 and end["status"] == "done"
    assert text[-1] == "The battery is full."


def test_a_motor_fault_due_after_every_task_is_done_gives_up_nothing_and_the_run_is_done() -> None:
    text, events = _gather("Clear the field.", faults='[[faults]]\nkind = "motor-fault"\nat = 3000.0\n')
    assert "Please send someone to service my motors." in text
    end = events[-1]
    assert end["status"] == "done" and end["uxo"]["in_dropoff"] == 2


FAR_UXO = """
[[objects]]
kind = "uxo"
at = [20.0, 50.0]

[[objects]]
kind = "uxo"
at = [200.0, 390.0]
"""


def _out_of_reach(command: str) -> tuple[list[str], Events]:
    # 200 m of driving from full to the low mark; the second UXO is some 430 m from the
    # station: it cannot be reached on one charge above the mark.
    text = GATHER.format(commands=f'["{command}"]', faults="").replace(
        "[robot]\n", "[robot]\nbattery = 100.0\nbattery_low = 80.0\ndrain_per_metre = 0.1\n"
        "blast_radius = 40.0\ncharge_delay = 90.0\n")
    text = text.split("[[objects]]")[0] + FAR_UXO
    return run(parse_scenario(text, file="far.toml"))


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
    text = GATHER.format(commands='["Blow up the UXOs."]', faults="").replace(
        "[robot]\n", "[robot]\ncharges = 1\nblast_radius = 40.0\ncharge_delay = 90.0\n")
    lines, events = run(parse_scenario(text, file="one-charge.toml"))
    assert "I have no charge left: I am marking the UXO for the team." in lines
    assert lines[-1] == "I am in Z2."
    end = events[-1]
    assert end["status"] == "incomplete"  # a UXO is left for the team
    assert end["uxo"]["destroyed"] == 1 and end["uxo"]["in_field"] == 1


BLOWUP = """
name = "blowup"
seed = 1
commands = {commands}

[robot]
start = [150.0, -20.0]
blast_radius = 104.5
charge_delay = 150.0
search_order = "sweep"

[[zones]]
name = "Z1"
role = "field"
area = [0.0, 5.0, 220.0, 400.0]

[[zones]]
name = "Z2"
role = "parking"
area = [38.0, -30.0, 220.0, -5.0]

[[zones]]
name = "Z3"
role = "recharge"
area = [0.0, -30.0, 32.0, -5.0]

[[objects]]
kind = "uxo"
at = [36.7, 347.1]

[[objects]]
kind = "uxo"
at = [172.3, 368.5]
"""


def test_blowing_up_again_while_hiding_from_an_armed_charge_waits_for_the_blast_before_searching() -> None:
    # "Stop." while the robot hides (the hiding goes on), then "Blow up the UXOs." again: the
    # new round's search is not to take the robot back into its own charge's blast.
    commands = '["Blow up the UXOs.", "@420 Stop.", "@430 Blow up the UXOs."]'
    text, events = run(parse_scenario(BLOWUP.format(commands=commands), file="blowup.toml"))
    assert "A motor needs service." not in text
    end = events[-1]
    assert end["status"] == "done"
    assert end["uxo"]["destroyed"] == 2


def test_blowing_up_the_uxos_of_a_field_with_none_clears_it_parks_and_is_done() -> None:
    text = GATHER.format(commands='["Blow up the UXOs."]', faults="").split("[[objects]]")[0]
    text += '[[objects]]\nkind = "clutter"\nat = [84.7668, 125.843216]\n'
    lines, events = run(parse_scenario(text, file="nothing-to-blow-up.toml"))
    assert "Z1 is cleared." in lines
    assert lines[-1] == "I am in Z2."
    assert events[-1]["status"] == "done"
