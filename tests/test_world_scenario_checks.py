"""What the scenario loader checks beyond the shape of the file.

Errors located at the line of the file, zone names the agent could not reason about, timed commands,
act names, and robots that cannot outrun their own blast.
"""

from __future__ import annotations

import pytest

from uxo.world import ScenarioError, builtin_scenario, parse_scenario
from uxo.world.scenario import ROLES

ROBOT = """
[robot]
start = [150.0, -20.0]
"""

MINIMAL_ZONES = """
[[zones]]
name = "Z1"
role = "field"
area = [0.0, 5.0, 220.0, 400.0]

[[zones]]
name = "Z4"
role = "drop-off"
area = [0.0, -4.0, 35.81, 3.69]
"""

ZONES = MINIMAL_ZONES + """
[[zones]]
name = "Z2"
role = "parking"
area = [38.0, -30.0, 220.0, -5.0]

[[zones]]
name = "Z3"
role = "recharge"
area = [0.0, -30.0, 32.0, -5.0]
"""


def error(text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="s.toml")
    return info.value


def test_an_error_in_the_knowledge_string_is_reported_at_the_line_of_the_file() -> None:
    text = 'name = "k"\nknowledge = """\nFoo(a).\nfoo(bar.\n"""\n' + ROBOT + ZONES
    err = error(text)
    assert err.file == "s.toml"
    assert err.line == 4
    assert err.source_line == "foo(bar."
    assert err.format().startswith("s.toml:4:")


def test_an_error_on_the_first_line_of_a_knowledge_string_gets_the_column_in_the_file() -> None:
    text = 'knowledge = "Foo(a). foo(bar."\n' + ROBOT + ZONES
    err = error(text)
    assert err.file == "s.toml"
    assert err.line == 1
    assert err.column is not None and err.column > len('knowledge = "Foo(a). ')
    assert err.source_line == 'knowledge = "Foo(a). foo(bar."'


def test_an_error_in_knowledge_written_with_escapes_stays_at_its_line_in_the_string() -> None:
    text = 'knowledge = "Foo(a).\\nfoo(bar."\n' + ROBOT + ZONES
    err = error(text)
    assert err.file == "s.toml (knowledge)" and err.line == 2
    assert err.source_line == "foo(bar."


def test_good_knowledge_is_accepted_as_it_is() -> None:
    s = parse_scenario('knowledge = """\nFoo(a).\n"""\n' + ROBOT + ZONES)
    assert s.knowledge == "Foo(a).\n"


def test_a_robot_given_as_an_array_of_tables_is_refused_at_its_header_line() -> None:
    text = 'name = "r"\n\n[[robot]]\nstart = [1.0, 1.0]\n' + ZONES
    err = error(text)
    assert "robot must be a table" in err.message
    assert err.line == 3


def test_a_zone_missing_a_key_is_refused_at_its_header_line() -> None:
    text = ROBOT + '\n[[zones]]\nname = "Z1"\nrole = "field"\n'
    err = error(text)
    assert "missing the key 'area'" in err.message
    assert err.line == 5


@pytest.mark.parametrize("role", ROLES)
def test_a_zone_named_exactly_like_a_role_is_refused_with_the_reason(role: str) -> None:
    text = (
        ROBOT
        + ZONES
        + f'\n[[zones]]\nname = "{role}"\nrole = "parking"\narea = [38.0, -30.0, 220.0, -5.0]\n'
    )
    err = error(text)
    assert err.line == text.splitlines().index(f'name = "{role}"') + 1
    assert "role" in err.message and "rename" in err.message


def test_a_zone_named_like_its_own_role_is_refused_naming_the_unique_binding_rule() -> None:
    text = ROBOT + '\n[[zones]]\nname = "field"\nrole = "field"\narea = [0.0, 5.0, 220.0, 400.0]\n'
    err = error(text)
    assert err.line == 6  # name = "field"
    assert "Role(field, field)" in err.message and "same term" in err.message


def test_zone_names_that_only_look_like_roles_or_keywords_are_accepted() -> None:
    for name in ("Field", "Drop-off", "and", "Z1"):
        text = (
            ROBOT
            + f'\n[[zones]]\nname = "{name}"\nrole = "field"\narea = [0.0, 5.0, 220.0, 400.0]\n'
        )
        assert parse_scenario(text).zones[0].name == name


@pytest.mark.parametrize(
    "command",
    [
        "@nan Stop.",
        "@inf Stop.",
        "@-inf Stop.",
        "@abc Clear the field.",
        "@-5 Stop.",
        "@100",
        "@ Stop.",
    ],
)
def test_a_scenario_command_with_a_malformed_time_is_refused(command: str) -> None:
    text = f"commands = [{command!r}]\n".replace("'", '"') + ROBOT + ZONES
    err = error(text)
    assert err.line == 1
    assert "@" in err.message


def test_well_timed_commands_are_accepted() -> None:
    s = parse_scenario(
        'commands = ["Clear the field.", "@100 Stop.", "@0.5 Where are you?"]\n' + ROBOT + ZONES
    )
    assert s.commands == ("Clear the field.", "@100 Stop.", "@0.5 Where are you?")
    from uxo.world.scenario import timed_command_error

    assert timed_command_error("@1e3 Stop.") is None
    assert timed_command_error("Clear the field.") is None


def test_a_fault_on_the_start_of_put_down_is_accepted() -> None:
    text = ROBOT + ZONES + '\n[[faults]]\nkind = "motor-fault"\non = "start:Put-down"\n'
    s = parse_scenario(text)
    assert s.faults[0].text == "put-down"


BLOWUP = 'commands = ["Blow up the UXOs."]\n'


def test_default_robot_values_warn_that_a_blow_up_would_catch_the_robot_in_its_blast() -> None:
    s = parse_scenario(BLOWUP + ROBOT + ZONES, file="b.toml")
    warnings = s.warnings()
    assert len(warnings) == 1
    w = warnings[0]
    assert w.startswith("b.toml:3: warning: ")  # the [robot] header
    for key in ("robot.charge_delay", "robot.speed", "robot.blast_radius"):
        assert key in w


def test_the_blast_warning_names_the_line_of_the_charge_delay_when_it_is_given() -> None:
    text = BLOWUP + ROBOT + "charge_delay = 30.0\n" + ZONES
    w = parse_scenario(text, file="b.toml").warnings()
    assert len(w) == 1 and w[0].startswith("b.toml:5: warning: ")


def test_no_blast_warning_when_the_robot_can_hide_in_time_or_will_not_blow_anything_up() -> None:
    fast = BLOWUP + ROBOT + "speed = 3.0\n" + ZONES
    assert parse_scenario(fast).warnings() == []
    gather = 'commands = ["Clear the field."]\n' + ROBOT + ZONES
    assert parse_scenario(gather).warnings() == []
    assert parse_scenario(gather).warnings(["Clear the field.", "@60 Blow up the UXOs."]) != []
    assert parse_scenario(BLOWUP + ROBOT + ZONES).warnings(["Clear the field."]) == []


def test_no_builtin_scenario_gets_a_blast_warning() -> None:
    from pathlib import Path

    for path in sorted((Path(__file__).parent.parent / "src" / "uxo" / "scenarios").glob("*.toml")):
        assert builtin_scenario(path.stem).warnings() == [], path.name


def test_a_map_with_several_field_zones_is_loaded_without_a_warning_as_each_is_cleared() -> None:
    second = '\n[[zones]]\nname = "South"\nrole = "field"\narea = [100.0, -100.0, 200.0, -60.0]\n'
    assert parse_scenario('name = "f"\n' + ROBOT + ZONES + second, file="f.toml").warnings() == []


def test_a_map_without_a_parking_or_recharging_zone_is_loaded_with_a_warning_for_each() -> None:
    text = 'name = "m"\ncommands = ["Clear the field."]\n' + ROBOT + MINIMAL_ZONES
    warnings = parse_scenario(text, file="m.toml").warnings()
    assert any(w.startswith("m.toml: warning: no zone has the role parking") for w in warnings)
    assert any("no zone has the role recharge" in w for w in warnings)
    assert not any("no zone has the role drop-off" in w for w in warnings)


def test_a_blow_up_mission_needs_no_drop_off_zone_and_no_warning_says_it_does() -> None:
    zones = ZONES.replace('name = "Z4"\nrole = "drop-off"', 'name = "Z4"\nrole = "parking"')
    text = 'name = "b"\ncommands = ["Blow up the UXOs."]\n' + ROBOT + zones
    warnings = parse_scenario(text, file="b.toml").warnings()
    assert not any("drop-off" in w for w in warnings)
    text = 'name = "g"\ncommands = ["Clear the field."]\n' + ROBOT + zones
    assert any(
        "no zone has the role drop-off" in w for w in parse_scenario(text, file="g.toml").warnings()
    )


def test_the_builtin_scenarios_lack_no_zone_their_missions_need() -> None:
    for name in ("appendix-a-gather", "appendix-a-blowup"):
        assert not [w for w in builtin_scenario(name).warnings() if "no zone has the role" in w]


def test_a_blow_up_followed_by_a_clearing_command_warns_of_a_missing_drop_off_zone() -> None:
    zones = ZONES.replace('name = "Z4"\nrole = "drop-off"', 'name = "Z4"\nrole = "safe"')
    text = 'name = "w"\ncommands = ["Blow up the UXOs.", "Clear the field."]\n' + ROBOT + zones
    assert any(
        "no zone has the role drop-off" in w for w in parse_scenario(text, file="w.toml").warnings()
    )


def test_a_clearing_or_blow_up_command_on_a_map_without_a_field_is_warned_of() -> None:
    zones = ZONES.replace('role = "field"', 'role = "safe"')
    for command in ("Clear the field.", "Blow up the UXOs."):
        text = f'name = "n"\ncommands = ["{command}"]\n' + ROBOT + zones
        warnings = parse_scenario(text, file="n.toml").warnings()
        assert any(w.startswith("n.toml: warning: no zone has the role field") for w in warnings), (
            command
        )
    text = 'name = "n"\ncommands = ["Go to Z3."]\n' + ROBOT + zones
    assert not any("role field" in w for w in parse_scenario(text, file="n.toml").warnings())


def test_an_object_of_the_field_out_of_reach_of_the_battery_from_every_station_is_warned_of() -> None:  # noqa: E501 - the test name is its sentence
    head = 'name = "r"\ncommands = ["Clear the field."]\n'
    uxo = '\n[[objects]]\nkind = "uxo"\nat = [204.0, 22.0]\n'  # 174 m from Z3
    small = ROBOT.replace("[robot]\n", "[robot]\nbattery = 10.0\nbattery_low = 2.5\n")
    warnings = parse_scenario(head + small + ZONES + uxo, file="r.toml").warnings()
    assert any(w.startswith("r.toml:") and "174 m from the nearest recharging station" in w
               and "low mark" in w for w in warnings), warnings
    assert not [w for w in parse_scenario(head + ROBOT + ZONES + uxo, file="r.toml").warnings()
                if "recharging station" in w]
