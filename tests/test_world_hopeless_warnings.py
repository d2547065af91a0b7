"""Worlds where a mission cannot succeed whatever the agent does are warned of.

Each at the key they are about: fewer charges than UXOs for a blow-up (dud-charge faults waste
more), and a mission longer than the run's limit of simulated time.
"""

from __future__ import annotations

from uxo.world import parse_scenario
from uxo.world.checks import RUN_TIME_LIMIT

SCENARIO = """\
[robot]
start = [100.0, -20.0]
speed = {speed}
charges = {charges}
blast_radius = 20.0

[[zones]]
name = "F"
role = "field"
area = [0.0, 5.0, {size}, {size}]

[[zones]]
name = "D"
role = "drop-off"
area = [0.0, -40.0, 30.0, -10.0]

[[zones]]
name = "R"
role = "recharge"
area = [60.0, -40.0, 90.0, -10.0]

[[zones]]
name = "P"
role = "parking"
area = [120.0, -40.0, 150.0, -10.0]

[[objects]]
kind = "uxo"
at = [20.0, 20.0]

[[objects]]
kind = "uxo"
at = [25.0, 22.0]

[[objects]]
kind = "uxo"
at = [180.0, 180.0]

[[objects]]
kind = "clutter"
at = [100.0, 100.0]
{faults}"""

DUD = '\n[[faults]]\nkind = "dud-charge"\nat = 10.0\n'


def scenario(charges: int = 3, faults: str = "", speed: float = 2.0, size: float = 200.0,
             ) -> tuple[str, list[str]]:
    text = SCENARIO.format(charges=charges, faults=faults, speed=speed, size=size)
    return text, parse_scenario(text, file="s.toml").warnings(["Blow up the UXOs."])


def line(text: str, start: str) -> int:
    return next(n for n, x in enumerate(text.splitlines(), 1) if x.startswith(start))


def test_a_blow_up_with_fewer_charges_than_uxos_far_apart_cannot_succeed_and_says_where(
        ) -> None:
    text, warnings = scenario(charges=1)
    (w,) = [w for w in warnings if "robot.charges is" in w]
    assert w.startswith(f"s.toml:{line(text, 'charges =')}: warning: robot.charges is 1, for "
                        f"3 UXOs in the fields: blowing them up cannot succeed: 2 of them lie "
                        f"more than twice robot.blast_radius (20 m) from each other")
    assert w.endswith("(give robot.charges at least 3)")


def test_fewer_charges_than_uxos_that_one_blast_may_reach_is_warned_of_as_a_may() -> None:
    _, warnings = scenario(charges=2)
    (w,) = [w for w in warnings if "robot.charges is" in w]
    assert "can succeed only if blasts destroy UXOs within robot.blast_radius" in w
    assert "cannot succeed" not in w


def test_a_dud_charge_fault_needs_one_charge_more_and_enough_charges_say_nothing() -> None:
    assert not [w for w in scenario(charges=3)[1] if "robot.charges is" in w]
    (w,) = [w for w in scenario(charges=3, faults=DUD)[1] if "robot.charges is" in w]
    assert "and 1 dud-charge fault, each wasting a charge when it happens" in w
    assert not [w for w in scenario(charges=4, faults=DUD)[1] if "robot.charges is" in w]


def test_charges_are_not_counted_when_the_uxos_are_gathered_instead() -> None:
    text = SCENARIO.format(charges=0, faults="", speed=2.0, size=200.0)
    sc = parse_scenario(text, file="s.toml")
    assert not [w for w in sc.warnings(["Clear the field."]) if "robot.charges" in w]
    assert [w for w in sc.warnings(["Blow up the UXOs."]) if "robot.charges is 0" in w]


def test_a_mission_longer_than_the_runs_limit_is_warned_of_at_the_robots_speed() -> None:
    size = 400_000.0
    text = SCENARIO.format(charges=3, faults="", speed=0.5, size=size).replace(
        "at = [180.0, 180.0]", f"at = [{size - 10}, {size - 10}]")
    sc = parse_scenario(text, file="s.toml")
    for said in (["Blow up the UXOs."], ["Clear the field."]):
        (w,) = [w for w in sc.warnings(said) if "the run's limit" in w]
        assert w.startswith(f"s.toml:{line(text, 'speed =')}: warning: the mission cannot be "
                            f"done within the run's limit of {RUN_TIME_LIMIT:g} s")
    near = parse_scenario(SCENARIO.format(charges=3, faults="", speed=0.5, size=200.0))
    assert not [w for w in near.warnings(["Clear the field."]) if "the run's limit" in w]
