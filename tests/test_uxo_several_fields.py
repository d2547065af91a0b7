"""A map with several field zones: every one of them is cleared, the nearest first."""

from __future__ import annotations

from collections import Counter
from dataclasses import replace

from mission_helpers import appendix_a, appendix_a_zones, run, uxo, zone
from uxo.world import parse_scenario

MAP = """
name = "fields"
seed = 7
commands = ["{command}"]

[robot]
start = [50.0, -20.0]
speed = 2.0
battery = 100.0
battery_low = 30.0
drain_per_metre = 0.08
charges = 6

[[zones]]
name = "North"
role = "field"
area = [0.0, 5.0, 100.0, 100.0]

[[zones]]
name = "East"
role = "field"
area = [150.0, 5.0, 250.0, 100.0]

[[zones]]
name = "Empty"
role = "field"
area = [300.0, 5.0, 340.0, 40.0]

[[zones]]
name = "Home"
role = "parking"
area = [40.0, -40.0, 80.0, -10.0]

[[zones]]
name = "Plug"
role = "recharge"
area = [0.0, -40.0, 30.0, -10.0]

[[zones]]
name = "Bin"
role = "drop-off"
area = [200.0, -40.0, 250.0, -10.0]

[[zones]]
name = "Bunker"
role = "safe"
area = [100.0, -40.0, 140.0, -10.0]

[[objects]]
kind = "uxo"
at = [20.0, 30.0]
[[objects]]
kind = "uxo"
at = [80.0, 80.0]
[[objects]]
kind = "clutter"
at = [50.0, 50.0]
[[objects]]
kind = "uxo"
at = [200.0, 50.0]
[[objects]]
kind = "uxo"
at = [240.0, 90.0]
"""


def _mission(command: str, faults: str = "") -> tuple[list[str], list[dict[str, object]]]:
    return run(parse_scenario(MAP.format(command=command) + faults, file="fields.toml"))


def _end(events: list[dict[str, object]]) -> dict[str, object]:
    return [e for e in events if e["type"] == "end"][-1]


def test_clearing_a_map_of_three_fields_takes_every_uxo_to_the_drop_off_zone_and_then_parks() -> None:  # noqa: E501 - the test name is its sentence
    _text, events = _mission("Clear the field.")
    end = _end(events)
    assert end["status"] == "done"
    assert end["uxo"] == {"total": 4, "in_dropoff": 4, "destroyed": 0, "in_field": 0, "held": 0}
    said = [e["text"] for e in events if e["type"] == "say"]
    cleared = [s for s in said if s.endswith(" is cleared.")]
    assert sorted(cleared) == ["East is cleared.", "Empty is cleared.", "North is cleared."]
    assert said[-1] == "I am in Home."


def test_each_field_is_searched_to_its_end_once_and_never_again() -> None:
    _, events = _mission("Clear the field.")
    said = Counter(e["text"] for e in events if e["type"] == "say")
    assert said["North is cleared."] == said["East is cleared."] == said["Empty is cleared."] == 1


def test_blowing_up_the_uxos_of_several_fields_destroys_all_of_them() -> None:
    _, events = _mission("Blow up the UXOs.")
    end = _end(events)
    assert end["status"] == "done"
    assert end["uxo"]["destroyed"] == 4 and end["uxo"]["in_field"] == 0


def test_a_battery_low_between_two_fields_is_recharged_and_the_next_field_is_still_cleared() -> None:  # noqa: E501 - the test name is its sentence
    fault = '\n[[faults]]\nkind = "battery-low"\non = "end:Drop"\nnth = 2\n'
    _, events = _mission("Clear the field.", fault)
    acts = [e["act"] for e in events if e["type"] == "act" and e["phase"] == "end"]
    assert "Recharge-battery" in acts
    end = _end(events)
    assert end["status"] == "done" and end["uxo"]["in_dropoff"] == 4


def test_the_fields_are_cleared_the_nearest_first() -> None:
    # The robot starts below North; after the first drop at Bin (below East), East is
    # nearer; from East, the empty field (63 m) is nearer than North (137 m).
    _, events = _mission("Clear the field.")
    said = [e["text"] for e in events if e["type"] == "say"]
    assert said.index("I am in North.") < said.index("I am in East.")
    assert (
        said.index("East is cleared.")
        < said.index("Empty is cleared.")
        < said.index("North is cleared.")
    )


def test_clearing_again_a_map_whose_fields_are_all_cleared_parks_and_ends() -> None:
    scenario = MAP.format(command="Clear the field.").replace(
        'commands = ["Clear the field."]', 'commands = ["Clear the field.", "Clear the field."]')
    _, events = run(parse_scenario(scenario, file="fields.toml"))
    assert _end(events)["status"] == "done"
    inputs = [i for i, e in enumerate(events) if e["type"] == "input"]
    after = [e for e in events[inputs[1]:] if e["type"] == "act" and e["phase"] == "start"]
    assert [e["act"] for e in after] == []  # already parked: nothing to do


Area = tuple[float, float, float, float]


def _sharing(
    name: str, a: Area, b: Area, command: str = "Clear the field.", x: float = 120.0
) -> dict[str, object]:
    # Appendix A's map with its parking zone, station and drop-off zone (called P, R and D)
    # and two fields, A and B, in place of Z1.
    p, r, d = (
        replace(z, name=n) for z, n in zip(appendix_a_zones(dropoff=True)[1:], "PRD", strict=True)
    )
    sc = appendix_a(
        command,
        name=name,
        seed=3,
        zones=[zone("A", "field", *a), zone("B", "field", *b), p, r, d],
        objects=[uxo(x, 100.0), uxo(50.0, 50.0), uxo(200.0, 190.0)],
        blast_radius=30.0,
        charge_delay=80.0,
    )
    return _end(run(sc)[1])


def test_two_fields_that_touch_are_both_cleared_though_the_robot_enters_the_second_on_the_border() -> None:  # noqa: E501 - the test name is its sentence
    # The robot reaches B at (100, 5), on the border it shares with A, which is cleared:
    # the search is in B, the field the agent went to, not again in A.
    end = _sharing("touching", (0.0, 5.0, 100.0, 200.0), (100.0, 5.0, 220.0, 200.0), x=100.0)
    assert end["status"] == "done"
    assert end["uxo"]["in_dropoff"] == 3 and end["uxo"]["in_field"] == 0


def test_two_overlapping_fields_are_both_cleared() -> None:
    end = _sharing("overlap", (0.0, 5.0, 150.0, 200.0), (100.0, 5.0, 220.0, 200.0))
    assert end["status"] == "done"
    assert end["uxo"]["in_dropoff"] == 3 and end["uxo"]["in_field"] == 0


def test_a_field_inside_another_is_searched_too_and_the_task_ends() -> None:
    end = _sharing("nested", (0.0, 5.0, 220.0, 400.0), (40.0, 40.0, 60.0, 60.0))
    assert end["status"] == "done"
    assert end["uxo"]["in_dropoff"] == 3 and end["uxo"]["in_field"] == 0


def test_blowing_up_the_uxos_of_two_touching_fields_destroys_all_of_them() -> None:
    end = _sharing("touching-blowup", (0.0, 5.0, 100.0, 200.0), (100.0, 5.0, 220.0, 200.0),
                   command="Blow up the UXOs.", x=100.0)
    assert end["status"] == "done"
    assert end["uxo"]["destroyed"] == 3 and end["uxo"]["in_field"] == 0
