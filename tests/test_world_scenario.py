"""Scenario files: the shipped ones load, and malformed ones are refused with file and line."""

from __future__ import annotations

from pathlib import Path

import pytest

from sneps.errors import SnepsError
from uxo.world import ScenarioError, builtin_scenario, load_scenario, parse_scenario

BASE = """\
name = "tiny"
seed = 3
commands = ["Clear the field."]

[robot]
start = [5.0, -5.0]
speed = 2.0

[[zones]]
name = "F"
role = "field"
area = [0.0, 0.0, 100.0, 100.0]

[[zones]]
name = "D"
role = "drop-off"
area = [0.0, -10.0, 10.0, -1.0]

[[objects]]
kind = "uxo"
at = [50.0, 50.0]
"""


def refuse(text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="bad.toml")
    err = info.value
    assert err.file == "bad.toml"
    return err


def line_of(text: str, needle: str) -> int:
    for i, line in enumerate(text.splitlines(), start=1):
        if needle in line:
            return i
    raise AssertionError(needle)


def test_a_minimal_scenario_loads_with_documented_defaults() -> None:
    sc = parse_scenario(BASE, file="tiny.toml")
    assert sc.name == "tiny" and sc.seed == 3 and sc.commands == ("Clear the field.",)
    assert sc.robot.start == (5.0, -5.0) and sc.robot.speed == 2.0
    assert sc.robot.battery == 100.0 and sc.robot.battery_low == 25.0
    assert sc.robot.charges == 3 and sc.robot.search_order == "nearest"
    assert [z.name for z in sc.zones] == ["F", "D"]
    assert sc.zone("D").role == "drop-off"
    assert sc.objects[0].kind == "uxo" and sc.objects[0].at == (50.0, 50.0)
    assert sc.faults == ()


def test_the_name_defaults_to_the_file_stem(tmp_path: Path) -> None:
    p = tmp_path / "my-field.toml"
    p.write_text(BASE.replace('name = "tiny"\n', ""))
    assert load_scenario(p).name == "my-field"


def test_the_shipped_appendix_a_scenarios_follow_the_paper() -> None:
    for name in ("appendix-a-gather", "appendix-a-blowup"):
        sc = builtin_scenario(name)
        assert sc.name == name
        assert {z.name: z.role for z in sc.zones} == {
            "Z1": "field", "Z2": "parking", "Z3": "recharge", "Z4": "drop-off"}
        assert sc.robot.start == (150.0, -20.0)
        assert len(sc.objects) == 4
    gather = builtin_scenario("appendix-a-gather")
    assert [o.kind for o in gather.objects] == ["uxo", "clutter", "uxo", "clutter"]
    blowup = builtin_scenario("appendix-a-blowup")
    assert [o.kind for o in blowup.objects] == ["clutter", "clutter", "uxo", "clutter"]


def test_bad_toml_is_refused_with_tomllibs_line_and_column() -> None:
    text = BASE.replace("speed = 2.0", "speed = = 2.0")
    err = refuse(text)
    assert err.line == line_of(text, "speed = =")
    assert err.column is not None
    assert "not valid TOML" in err.message
    assert err.format().startswith(f"bad.toml:{err.line}:{err.column}: error: not valid TOML")


def test_a_scenario_error_is_a_sneps_error_that_formats_file_line_and_column() -> None:
    err = refuse(BASE.replace("speed = 2.0", 'speed = "fast"'))
    assert isinstance(err, SnepsError)
    assert err.format().splitlines()[0] == (
        f"bad.toml:{err.line}:9: error: robot.speed must be a number, not a string")
    assert err.format().splitlines()[2] == "    " + " " * 8 + "^"  # under the value
    assert 'speed = "fast"' in err.format()


def test_a_missing_robot_table_is_refused() -> None:
    text = BASE.replace("[robot]\nstart = [5.0, -5.0]\nspeed = 2.0\n", "")
    err = refuse(text)
    assert "missing the key 'robot'" in err.message


def test_a_zone_without_a_role_is_refused_at_its_table() -> None:
    text = BASE.replace('role = "drop-off"\n', "")
    err = refuse(text)
    assert "zone #2 is missing the key 'role'" in err.message
    assert err.line == 14  # the second [[zones]] header


def test_an_unknown_key_is_refused_at_its_line_with_a_suggestion() -> None:
    text = BASE.replace("speed = 2.0", "sped = 2.0")
    err = refuse(text)
    assert err.line == line_of(text, "sped")
    assert "unknown key 'sped' in [robot]; did you mean 'speed'?" in err.message


def test_an_unknown_top_level_key_is_refused() -> None:
    err = refuse("colour = 1\n" + BASE)
    assert err.line == 1 and "unknown key 'colour'" in err.message


@pytest.mark.parametrize(
    ("old", "new", "expect"),
    [
        ("seed = 3", 'seed = "three"', "seed must be an integer, not a string"),
        ("seed = 3", "seed = 3.5", "seed must be an integer, not a float"),
        ("start = [5.0, -5.0]", "start = [5.0]", "robot.start must be a point [x, y]"),
        ("start = [5.0, -5.0]", 'start = [5.0, "x"]', "robot.start must be a number"),
        ("speed = 2.0", "speed = true", "robot.speed must be a number, not a boolean"),
        ("speed = 2.0", "speed = 0", "robot.speed must be more than 0"),
        ("speed = 2.0", "charges = 1.5", "robot.charges must be an integer, not a float"),
        ("speed = 2.0", "battery_low = 200.0", "must be under the battery's capacity"),
        ("speed = 2.0", 'search_order = "spiral"', "robot.search_order must be one of"),
        ('kind = "uxo"', 'kind = "mine"', "object #1 has the unknown kind 'mine'"),
        ('commands = ["Clear the field."]', "commands = [1]", "each of commands must be a string"),
    ],
)
def test_values_of_the_wrong_type_or_range_are_refused_at_their_line(
    old: str, new: str, expect: str
) -> None:
    text = BASE.replace(old, new)
    err = refuse(text)
    assert expect in err.message
    assert err.line == line_of(text, new)


def test_a_zone_of_negative_size_is_refused() -> None:
    text = BASE.replace("area = [0.0, -10.0, 10.0, -1.0]", "area = [10.0, -10.0, 0.0, -1.0]")
    err = refuse(text)
    assert "zone D has zero or negative size" in err.message
    assert err.line == line_of(text, "area = [10.0, -10.0")


def test_a_zone_of_zero_size_is_refused() -> None:
    err = refuse(BASE.replace("[0.0, 0.0, 100.0, 100.0]", "[0.0, 0.0, 100.0, 0.0]"))
    assert "zone F has zero or negative size" in err.message


def test_an_unknown_role_is_refused_with_the_known_roles() -> None:
    text = BASE.replace('role = "field"', 'role = "feild"')
    err = refuse(text)
    assert "unknown role 'feild'" in err.message and "did you mean 'field'?" in err.message
    assert err.line == line_of(text, "feild")


def test_two_zones_with_one_name_are_refused() -> None:
    err = refuse(BASE.replace('name = "D"', 'name = "F"'))
    assert "two zones are named 'F'" in err.message


def test_a_zone_name_must_be_an_identifier() -> None:
    err = refuse(BASE.replace('name = "D"', 'name = "drop off"'))
    assert "must be an identifier" in err.message


def test_an_object_outside_every_zone_is_refused_at_its_position() -> None:
    text = BASE.replace("at = [50.0, 50.0]", "at = [500.0, 50.0]")
    err = refuse(text)
    assert "object #1 at (500, 50) lies outside every zone" in err.message
    assert err.line == line_of(text, "at = [500.0")


def test_a_fault_with_neither_at_nor_on_is_refused() -> None:
    text = BASE + '\n[[faults]]\nkind = "motor-fault"\n'
    err = refuse(text)
    assert "needs exactly one of 'at'" in err.message and "not neither" in err.message
    assert err.line == line_of(text, "[[faults]]")


def test_a_fault_with_both_at_and_on_is_refused() -> None:
    text = BASE + '\n[[faults]]\nkind = "motor-fault"\nat = 3.0\non = "start:Drop"\n'
    err = refuse(text)
    assert "not both" in err.message


def test_a_fault_on_naming_no_act_is_refused() -> None:
    text = BASE + '\n[[faults]]\nkind = "battery-low"\non = "start:Fly"\n'
    err = refuse(text)
    assert "'on' names no act: 'Fly'" in err.message
    assert err.line == line_of(text, 'on = "start:Fly"')


def test_a_fault_on_a_goto_to_no_zone_is_refused() -> None:
    err = refuse(BASE + '\n[[faults]]\nkind = "battery-low"\non = "end:Goto(Z9)"\n')
    assert "'on' names no act: no zone is named 'Z9' (zones: F, D)" in err.message


def test_a_fault_on_without_a_phase_is_refused() -> None:
    err = refuse(BASE + '\n[[faults]]\nkind = "battery-low"\non = "Drop"\n')
    assert "must be \"start:ACT\" or \"end:ACT\"" in err.message


def test_an_unknown_fault_kind_is_refused() -> None:
    err = refuse(BASE + '\n[[faults]]\nkind = "battery-lo"\nat = 1.0\n')
    assert (
        "unknown kind 'battery-lo'" in err.message and "did you mean 'battery-low'" in err.message
    )


def test_nth_goes_only_with_on() -> None:
    err = refuse(BASE + '\n[[faults]]\nkind = "battery-low"\nat = 1.0\nnth = 2\n')
    assert "'nth' goes with 'on'" in err.message


@pytest.mark.parametrize(
    "on",
    ["start:Drop", "end:Goto(Z4)".replace("Z4", "D"), "START:goto(f)", "end:Talk-to(Bill)",
     "start:charge", "end:Recharge-battery", "start:Search", "end:Wait(5)", "start:to(D)"],
)
def test_faults_on_acts_accept_any_part_of_an_act_term(on: str) -> None:
    sc = parse_scenario(BASE + f'\n[[faults]]\nkind = "battery-low"\non = "{on}"\nnth = 2\n')
    f = sc.faults[0]
    assert f.on == on and f.nth == 2
    assert f.phase in ("start", "end")
    assert f.text == on.split(":", 1)[1].lower()


def test_faults_record_their_line() -> None:
    text = BASE + '\n[[faults]]\nkind = "obstacle"\nat = 12.5\n'
    sc = parse_scenario(text)
    assert sc.faults[0].at == 12.5 and sc.faults[0].line == line_of(text, "[[faults]]")


def test_a_missing_file_is_refused_with_its_name(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError) as info:
        load_scenario(tmp_path / "nowhere.toml")
    assert "cannot read the scenario" in info.value.message
    assert info.value.format().startswith(str(tmp_path / "nowhere.toml"))


def test_keys_in_inline_tables_are_located_at_their_enclosing_line() -> None:
    text = BASE.replace("[robot]\nstart = [5.0, -5.0]\nspeed = 2.0\n",
                        'robot = { start = [5.0, -5.0], speed = "x" }\n')
    err = refuse(text)
    assert err.line == line_of(text, "robot = {")


def test_multi_line_arrays_and_strings_do_not_confuse_the_locator() -> None:
    text = BASE.replace(
        'commands = ["Clear the field."]',
        'commands = [\n  "speed = 3",\n  """a\nsped = 1\n""",\n]',
    ).replace("speed = 2.0", "sped = 2.0")
    err = refuse(text)
    assert err.line == [i for i, line in enumerate(text.splitlines(), 1)
                        if line.startswith("sped")][-1]  # not the one inside the string


def test_a_scenario_missing_its_zones_is_refused_at_a_line_of_the_file() -> None:
    import pytest

    from uxo.world import ScenarioError

    with pytest.raises(ScenarioError) as info:
        parse_scenario(
            'commands = ["Clear the field."]\n[robot]\nstart = [0.0, 0.0]\n', file="z.toml"
        )
    assert info.value.line == 1
    assert info.value.format().startswith(
        "z.toml:1: error: the scenario is missing the key 'zones'"
    )


def test_a_scenario_that_is_not_utf8_is_refused_at_the_line_and_column_of_its_first_bad_byte(
        tmp_path: Path) -> None:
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
    assert err.format().startswith(
        f"{path}:{err.line}:{err.column}: error: the scenario is not UTF-8 text"
    )
    path.write_bytes(b"\xff\xfe garbage\n")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert (info.value.line, info.value.column) == (1, 1)
