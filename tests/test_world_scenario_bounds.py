"""A scenario asks only what is sane.

Absurd numbers (a world of 1e308 metres, ten million BANGs, an integer of thousands of digits,
arrays nested thousands deep) and zone names that SNePSLOG cannot read back are refused at their
line, as a ScenarioError (exit 2), never an internal error.
"""

from __future__ import annotations

import pytest

from uxo.world import ScenarioError, parse_scenario

ZONES = """
[[zones]]
name = "Z1"
role = "field"
area = [0.0, 5.0, 220.0, 400.0]

[[zones]]
name = "Z4"
role = "drop-off"
area = [0.0, -4.0, 35.81, 3.69]
"""


def scenario(robot: str = "", more: str = "", top: str = "") -> str:
    return f"{top}\n[robot]\nstart = [150.0, -20.0]\n{robot}\n{ZONES}\n{more}"


def refused(text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="s.toml")
    return info.value


def line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), start=1) if needle in line)


def test_a_start_point_of_1e308_is_refused_at_its_line_as_out_of_the_worlds_range() -> None:
    text = scenario().replace("start = [150.0, -20.0]", "start = [1e308, 1e308]")
    err = refused(text)
    assert err.line == line_of(text, "start =")
    assert (
        "out of the world's range" in err.message
        and "-1,000,000 and 1,000,000 metres" in err.message
    )
    edge = scenario().replace("start = [150.0, -20.0]", "start = [-1000000.0, 1000000]")
    assert parse_scenario(edge).robot.start == (-1e6, 1e6)  # the bound itself is in the world


@pytest.mark.parametrize("where", ["area", "at"])
def test_a_zone_or_object_coordinate_past_the_bound_is_refused_at_its_line(where: str) -> None:
    if where == "area":
        text = scenario().replace(
            "area = [0.0, 5.0, 220.0, 400.0]", "area = [0.0, 5.0, 2e6, 400.0]"
        )
    else:
        text = scenario(more='[[objects]]\nkind = "uxo"\nat = [-3e6, 10.0]\n')
    err = refused(text)
    assert err.line == line_of(text, f"{where} =")
    assert "out of the world's range" in err.message


def test_ten_million_bangs_are_refused_at_their_line() -> None:
    text = scenario(robot="bang_count = 10000000\nbang_interval = 0.0")
    err = refused(text)
    assert err.line == line_of(text, "bang_count")
    assert "robot.bang_count must be at most 1000" in err.message


@pytest.mark.parametrize(("key", "value", "bound"), [
    ("charge_delay", "1e308", "at most 1e+07"),
    ("speed", "1e5", "at most 1000"),
    ("speed", "1e-300", "at least 1e-06"),
    ("charges", "5000", "at most 1000"),
    ("battery", "1e300", "at most 1e+09"),
    ("examine_time", "1e9", "at most 1e+07"),
    ("heading", "1e9", "at most 3600"),
    ("blast_radius", "1e300", "at most 4e+06"),
])
def test_an_absurd_number_of_the_robot_is_refused_at_its_line(
    key: str, value: str, bound: str
) -> None:
    text = scenario(robot=f"{key} = {value}")
    err = refused(text)
    assert err.line == line_of(text, f"{key} =")
    assert bound in err.message, err.message


@pytest.mark.parametrize(("fault", "bound"), [
    ("at = 1e300", "at most 1e+07"),
    ('on = "end:Drop"\nnth = 10000000000', "at most 1e+06"),
    ('on = "end:Drop"\nafter = 1e300', "at most 1e+07"),
])
def test_an_absurd_number_of_a_fault_is_refused_at_its_line(fault: str, bound: str) -> None:
    text = scenario(more=f'[[faults]]\nkind = "obstacle"\n{fault}\n')
    err = refused(text)
    assert err.line == line_of(text, fault.splitlines()[-1].split(" =")[0] + " =")
    assert bound in err.message, err.message


def test_a_command_timed_past_the_bound_is_refused() -> None:
    err = refused(scenario(top='commands = ["@1e300 Stop."]'))
    assert err.line == 1 and "at most 1e+07 seconds" in err.message


def test_too_many_objects_are_refused() -> None:
    objects = '[[objects]]\nkind = "clutter"\nat = [5.0, 10.0]\n' * 100_001
    err = refused(scenario(more=objects))
    assert "100001 objects: at most 100,000" in err.message


def test_too_many_commands_are_refused() -> None:
    commands = "commands = [" + ", ".join(['"Stop."'] * 1001) + "]"
    err = refused(scenario(top=commands))
    assert err.line == 1 and "at most 1,000" in err.message


def test_an_integer_of_five_thousand_digits_is_refused_at_its_line_and_column() -> None:
    text = scenario(robot="charges = " + "7" * 5000)
    err = refused(text)
    assert err.line == line_of(text, "charges =") and err.column == len("charges = ") + 1
    assert "more than 4300 digits" in err.message


def test_an_integer_of_four_hundred_digits_is_refused_as_too_large() -> None:
    text = scenario(robot="speed = " + "7" * 400)
    err = refused(text)
    assert err.line == line_of(text, "speed =")
    assert "too large" in err.message and "400 digits" in err.message


def test_an_array_nested_thousands_deep_is_refused_as_nested_too_deeply_at_its_line() -> None:
    text = scenario(top="x = " + "[" * 5000 + "]" * 5000)
    err = refused(text)
    assert err.file == "s.toml" and err.line == 1
    assert "nested too deeply" in err.message


@pytest.mark.parametrize("name", ["and", "or", "all", "perform", "nexists", "thresh", "andor",
                                  "clear-infer", "set-mode-1"])
def test_a_zone_named_as_a_reserved_word_of_snepslog_is_accepted_and_its_faults_fire(
    name: str,
) -> None:
    from uxo.world.act_match import act_matches

    text = scenario().replace('name = "Z1"', f'name = "{name}"')
    assert parse_scenario(text).zones[0].name == name
    act = f"Goto(|{name}|)"
    assert act_matches(f"Goto({name})", act) and act_matches(name, act)
    assert act_matches(f"goto({name.upper()})", act)
    assert not act_matches("Goto(Z1)", act)


def test_a_zone_name_of_a_thousand_characters_is_refused() -> None:
    err = refused(scenario().replace('name = "Z1"', f'name = "Z{"x" * 1000}"'))
    assert "at most 100 are allowed" in err.message


def test_a_generated_field_keeps_within_the_bounds_of_a_scenario() -> None:
    from uxo.world.generate import generate_field

    with pytest.raises(ValueError, match="size must be from 100 to"):
        generate_field(3, size=1e308)
    with pytest.raises(ValueError, match="n_objects must be from 0 to 100000"):
        generate_field(100_001)
