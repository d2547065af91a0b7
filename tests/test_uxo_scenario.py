"""A scenario built in code is checked as a file is, and its warnings follow its changes."""

from __future__ import annotations

from dataclasses import replace

import pytest
from hypothesis import given
from hypothesis import strategies as st

from uxo.mission import timed as mission_timed
from uxo.scenario import timed, timed_command_error, validate, warnings
from uxo.world import Fault, ObjectSpec, ScenarioError, Zone, builtin_scenario
from uxo.world.geometry import Rect


def test_a_scenario_built_in_code_with_an_object_outside_every_zone_is_refused() -> None:
    sc = builtin_scenario("appendix-a-gather")
    with pytest.raises(ScenarioError) as e:
        validate(replace(sc, objects=(*sc.objects, ObjectSpec("uxo", (5000.0, 5000.0)))))
    assert "object #5 at (5000, 5000) lies outside every zone" in e.value.message
    assert e.value.file == sc.file


@pytest.mark.parametrize(("zone", "message"), [
    (Zone("field", "field", Rect(0, 0, 1, 1)), "is a role name"),
    (Zone("Z1", "parking", Rect(0, 0, 1, 1)), "two zones are named 'Z1'"),
    (Zone("Z9", "moat", Rect(0, 0, 1, 1)), "unknown role 'moat'"),
    (Zone("9Z", "safe", Rect(0, 0, 1, 1)), "must be an identifier"),
    (Zone("Z9", "safe", Rect(0, 0, 0, 1)), "zero or negative size"),
    (Zone("Z9", "safe", Rect(0, 0, 1e7, 1)), "out of the world's range"),
])
def test_a_zone_built_in_code_is_checked_as_in_a_file(zone: Zone, message: str) -> None:
    sc = builtin_scenario("appendix-a-gather")
    with pytest.raises(ScenarioError) as e:
        validate(replace(sc, zones=(*sc.zones, zone)))
    assert message in e.value.message


def test_the_robot_faults_commands_and_knowledge_built_in_code_are_checked() -> None:
    sc = builtin_scenario("appendix-a-gather")
    bad = [
        (replace(sc, robot=replace(sc.robot, drain_per_metre=1e20)), "at most 1e+09"),
        (replace(sc, robot=replace(sc.robot, battery_low=500.0)), "must be under the battery"),
        (replace(sc, faults=(Fault("obstacle", on="end:Goto(Z9)"),)), "no zone is named 'Z9'"),
        (replace(sc, faults=(Fault("obstacle"),)), "not neither"),
        (replace(sc, faults=(Fault("obstacle", at=-1.0),)), "must not be negative"),
        (replace(sc, commands=("@soon Clear the field.",)), "after '@' comes the time"),
        (replace(sc, knowledge="Goto(Z1"), "(knowledge)"),
    ]
    for scenario, message in bad:
        with pytest.raises(ScenarioError) as e:
            validate(scenario)
        assert message in e.value.format(), message
    assert validate(sc) is sc


def test_the_warnings_of_a_changed_scenario_are_those_of_the_change() -> None:
    sc = builtin_scenario("appendix-a-blowup")
    assert warnings(sc) == []
    slow = replace(sc, robot=replace(sc.robot, charge_delay=1.0))
    (hide,) = [w for w in slow.warnings() if "too short for the robot to hide" in w]
    assert hide.startswith(f"{sc.file}:") and "robot.charge_delay (1 s)" in hide
    far = replace(sc, robot=replace(sc.robot, drain_per_metre=5.0), file=None)
    assert any(w.startswith(f"{sc.name}: warning: the object at") for w in far.warnings())


@given(st.text(alphabet="@ 0123456789.e-+infa_x", max_size=12))
def test_the_one_parser_of_at_t_is_the_missions(command: str) -> None:
    assert timed(command) == mission_timed(command)
    when, text = timed(command)
    if timed_command_error(command) is None and command.strip().startswith("@"):
        assert when is not None and 0 <= when <= 10_000_000 and text
