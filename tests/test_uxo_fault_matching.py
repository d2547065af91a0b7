"""A fault's ``on = "PHASE:PATTERN"`` names acts by their terms, not by pieces of text.

The pattern matches an act when it is the act's term or a sub-term of it (a function's name counts),
case-insensitively; a fault no act of the scenario can match is warned of.
"""

from __future__ import annotations

from typing import Any

import pytest
import simpy

from uxo.world import World, parse_scenario
from uxo.world.act_match import act_matches

BASE = """
[robot]
start = [150.0, -20.0]

[[zones]]
name = "Z1"
role = "field"
area = [0.0, 5.0, 220.0, 400.0]

[[zones]]
name = "Hide-out"
role = "safe"
area = [300.0, 5.0, 400.0, 100.0]
"""


@pytest.mark.parametrize(("pattern", "act", "matches"), [
    ("Hide", "Goto(Hide-out)", False),
    ("Hide", "Hide", True),
    ("Goto", "Goto(Z1)", True),
    ("Goto(Z1)", "Goto(Z1)", True),
    ("goto(z1)", "Goto(Z1)", True),
    ("Z1", "Goto(Z1)", True),
    ("to(Z1)", "Goto(Z1)", False),
    ("Goto(Z", "Goto(Z1)", False),
    ("charge", "Place-charge", False),
    ("Place-charge", "Place-charge", True),
    ("Talk-to(you)", "Talk-to(you)", True),
    ("Goto(Z1)", "Goto(Z12)", False),
    ("Hide-out", "Goto(Hide-out)", True),
])
def test_a_pattern_matches_an_act_when_it_is_its_term_or_a_sub_term_of_it(
        pattern: str, act: str, matches: bool) -> None:
    assert act_matches(pattern, act) is matches


def fired(on: str, phase: str, act: str) -> bool:
    sc = parse_scenario(BASE + f'\n[[faults]]\nkind = "false-battery-low"\non = "{on}"\n')
    seen: list[str] = []

    def percept(t: float, kind: str, data: dict[str, Any]) -> None:
        seen.append(kind)

    world = World(sc, simpy.Environment(), on_percept=percept)
    world.notify_act(phase, act)
    return "battery-low" in seen


def test_end_hide_does_not_fire_at_the_end_of_going_to_a_zone_named_hide_out() -> None:
    assert not fired("end:Hide", "end", "Goto(Hide-out)")
    assert fired("end:Hide", "end", "Hide")


def test_start_goto_fires_at_the_start_of_goto_z1_and_goto_z1_fires_there_too() -> None:
    assert fired("start:Goto", "start", "Goto(Z1)")
    assert fired("start:Goto(Z1)", "start", "Goto(Z1)")
    assert not fired("start:Goto(Z1)", "end", "Goto(Z1)")


def test_a_fault_no_act_can_match_is_warned_of_at_the_line_of_its_on() -> None:
    text = BASE + '\n[[faults]]\nkind = "battery-low"\non = "start:charge"\n'
    sc = parse_scenario(text, file="s.toml")
    line = text.splitlines().index('on = "start:charge"') + 1
    (warning,) = [w for w in sc.warnings() if "can never happen" in w]
    assert warning.startswith(f"s.toml:{line}: warning: fault #1 (battery-low) can never happen")
    assert "'start:charge'" in warning


@pytest.mark.parametrize("on", ["start:Goto", "end:Goto(Hide-out)", "end:Hide", "start:Drop",
                                "end:Talk-to(Bill)", "end:Wait(5)", "start:Z1",
                                "START:recharge-battery"])
def test_a_fault_some_act_can_match_is_not_warned_of(on: str) -> None:
    sc = parse_scenario(BASE + f'\n[[faults]]\nkind = "battery-low"\non = "{on}"\n')
    assert not [w for w in sc.warnings() if "can never happen" in w]


def test_a_pattern_that_is_no_snepslog_term_is_warned_of_as_such() -> None:
    sc = parse_scenario(BASE + '\n[[faults]]\nkind = "battery-low"\non = "end:Goto(Z1"\n')
    (warning,) = [w for w in sc.warnings() if "can never happen" in w]
    assert "it is not a SNePSLOG term" in warning


def test_a_fault_on_going_to_a_zone_named_and_written_plainly_fires_and_is_not_warned_of() -> None:
    base = BASE.replace('name = "Z1"', 'name = "and"')
    text = base + '\n[[faults]]\nkind = "false-battery-low"\non = "end:Goto(and)"\n'
    assert not [w for w in parse_scenario(text).warnings() if "on" in w and "match" in w]
    seen: list[str] = []
    world = World(parse_scenario(text), simpy.Environment(),
                  on_percept=lambda t, kind, data: seen.append(kind))
    world.notify_act("end", "Goto(|and|)")
    assert seen == ["battery-low"]
