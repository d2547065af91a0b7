"""The reach warning measures the trips the robot makes.

Clearing a field, it carries each UXO to the drop-off zone before it can go to recharge, so a UXO
near the station but far from the drop-off can leave it flat; that is warned of, for clearing
commands.
"""

from __future__ import annotations

from uxo.world import parse_scenario

SCENARIO = """
[robot]
start = [150.0, -20.0]
battery = 100.0
battery_low = 25.0
drain_per_metre = 0.05

[[zones]]
name = "Z1"
role = "field"
area = [0.0, 5.0, 220.0, 400.0]

[[zones]]
name = "D"
role = "drop-off"
area = [{d0}, -4.0, {d1}, 3.0]

[[zones]]
name = "R"
role = "recharge"
area = [180.0, -30.0, 220.0, -5.0]

[[zones]]
name = "P"
role = "parking"
area = [40.0, -30.0, 170.0, -5.0]

[[objects]]
kind = "uxo"
at = [200.0, 10.0]
"""


def test_a_uxo_near_the_station_but_far_from_the_drop_off_is_warned_of_when_clearing() -> None:
    text = SCENARIO.format(d0=-700.0, d1=-660.0)
    sc = parse_scenario(text, file="s.toml")
    line = text.splitlines().index("at = [200.0, 10.0]") + 1
    (warning,) = [w for w in sc.warnings(["Clear the field."]) if "recharging station" in w]
    assert warning.startswith(f"s.toml:{line}: warning: the UXO at (200, 10) (object #1) is "
                              f"1700 m from the nearest recharging station by way of the "
                              f"drop-off zone D")
    assert "only 500 m of driving left" in warning
    # blowing the UXO up carries nothing; a drop-off near the field makes a short trip
    assert not [w for w in sc.warnings(["Blow up the UXOs."]) if "drop-off zone D" in w]
    near = parse_scenario(SCENARIO.format(d0=0.0, d1=30.0))
    assert not [w for w in near.warnings(["Clear the field."]) if "recharging station" in w]
