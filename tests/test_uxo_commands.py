"""Commands told to the agent.

What it need not do, cannot begin or is told in a cascade, and priorities told in English.
"""

from __future__ import annotations

import io
import json
import re
import subprocess
from dataclasses import replace
from pathlib import Path

import pytest

from mission_helpers import (
    run,
    shipped,
    started,
    three_objects,
)
from sneps.errors import SnepsError
from uxo.cli import Transcript, main
from uxo.mission import Mission
from uxo.world import builtin_scenario

from conftest import in_process


def test_a_command_that_cannot_even_begin_is_answered_that_it_could_not() -> None:
    text, events = run(three_objects("Pick up the UXO.", "Clear the field."))
    i = text.index(": Pick up the UXO.")
    assert "I could not pick up the UXO." in text[i + 1:i + 3]
    assert events[-1]["uxo"]["in_dropoff"] == 2


def test_stop_when_nothing_is_going_on_says_so_and_gives_nothing_up() -> None:
    text, events = run(three_objects("Stop.", "Clear the field."))
    assert text[text.index(": Stop.") + 1] == "I am not doing anything."
    assert events[-1]["status"] == "done"


def test_dropping_with_empty_hands_goes_nowhere_and_says_there_is_nothing_to_drop() -> None:
    text, events = run(three_objects("Drop the UXO."))
    assert text[1:] == ["I need not drop the UXO: I am empty handed."]
    assert started(events) == [] and events[-1]["status"] == "done"


def test_a_command_whose_goal_holds_is_not_done_not_even_its_preconditions() -> None:
    text, events = run(three_objects("Recharge the battery.", "Go to Z2."))
    assert "I need not recharge the battery: the battery is full." in text
    assert "I need not go to Z2: I am in Z2." in text
    assert started(events) == []


def test_go_somewhere_and_then_elsewhere_skips_the_first_trip_when_the_robot_is_there_already() -> None:  # noqa: E501 - the test name is its sentence

    sc = builtin_scenario("appendix-a-blowup")  # the robot starts in Z2
    _text, events = run(replace(sc, commands=("Go to Z2 and then go to Z3.",)))
    starts = [e["act"] for e in events if e["type"] == "act" and e["phase"] == "start"]
    assert "Goto(Z2)" not in starts and "Goto(Z3)" in starts
    assert events[-1]["status"] == "done"


def test_a_precondition_that_another_act_achieved_needs_no_plan_of_its_own() -> None:
    from uxo.world.scenario import builtin_scenario

    sc = replace(
        builtin_scenario("appendix-a-blowup"), commands=("Blow up the UXOs.", "@700 Go to Z3 now.")
    )
    text, _ = run(sc)
    i = text.index("I went to Z3.")
    assert text[i + 1] == "I am in Z3."
    assert text[i + 2] != "I am turning to Z3."  # it is there already: it recharges


def test_a_priority_told_in_english_against_what_the_agent_knows_is_refused_not_taken() -> None:
    sc = three_objects(
        "Clear the field.",
        "@50 Searching has higher priority than recharging the battery.",
        "@60 Going to Z3 has higher priority than going to Z3.",
    )
    text, events = run(sc)
    i = text.index(": Searching has higher priority than recharging the battery.")
    assert text[i + 1] == (
        "I cannot take that: I know that recharging the battery has higher priority than searching."
    )
    i = text.index(": Going to Z3 has higher priority than going to Z3.")
    assert text[i + 1] == "I cannot take that: going to Z3 cannot have priority over itself."
    assert not [e for e in events if e["type"] == "warning" and "priority cycle" in e["message"]]
    assert events[-1]["status"] == "done"


def test_a_told_priority_that_a_condition_would_close_in_a_cycle_is_refused_saying_why() -> None:
    text, events = run(three_objects(
        "If the battery is low, searching has higher priority than recharging the battery.",
        "Clear the field.",
    ))
    i = text.index(
        ": If the battery is low, searching has higher priority than recharging the battery."
    )
    assert text[i + 1] == (
        "I cannot take that: when the battery is low, searching would have higher priority than "
        "recharging the battery, which has higher priority than searching: neither could go "
        "first, and I would go back and forth between them."
    )
    assert not [e for e in events if e["type"] == "warning" and "priority cycle" in e["message"]]
    assert events[-1]["status"] == "done"


def test_a_cycle_through_a_rule_with_variables_and_a_third_act_is_refused_too() -> None:
    # Hiding is above every urgent act while a charge is armed; recharging is above searching.
    text, _ = run(three_objects("Searching has higher priority than hiding."))
    assert text[1].startswith("I cannot take that: when the charge is armed, searching would have "
                              "higher priority than hiding, which has higher priority than "
                              "recharging the battery, which has higher priority than searching")


def test_a_priority_cycle_in_a_knowledge_file_is_refused_before_the_run() -> None:
    sc = replace(shipped("appendix-a-gather"),
                 knowledge="Battery-low => Holds(p-higher(Search, Recharge-battery), NOW).")
    with pytest.raises(
        SnepsError, match="a priority cycle when Battery-low: Search would be higher"
    ):
        run(sc)


def test_a_priority_cycle_told_at_run_time_does_not_make_the_robot_go_back_and_forth() -> None:
    out, log = io.StringIO(), io.StringIO()
    mission = Mission(shipped("appendix-a-gather"), line=Transcript(out), events=log)
    # SNePSLOG told to a running agent is not checked: the decision must cope with the cycle.
    mission.tell_snepslog("Battery-low => Holds(p-higher(Search, Recharge-battery), NOW).")
    mission.run()
    events = [json.loads(x) for x in log.getvalue().splitlines()]
    gotos = [a for a in started(events) if a.startswith("Goto(")]
    assert events[-1]["status"] == "done" and not events[-1]["battery_dead"]
    assert events[-1]["uxo"]["in_dropoff"] == events[-1]["uxo"]["total"]
    # Once the tie is broken for recharging, it keeps the robot's wheels until it is done.
    low = next(
        i for i, e in enumerate(events) if e["type"] == "percept" and e["percept"] == "battery-low"
    )
    after = [e["act"] for e in events[low:] if e["type"] == "act" and e["phase"] == "start"
             and e["act"].startswith("Goto(")]
    assert after[:2] == ["Goto(Z3)", "Goto(Z1)"], after
    assert len(gotos) < 12


def _uxo(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    """The ``uxo`` command with ``args``, run in this process: its code, stdout and stderr."""
    return in_process(main, *args, stdin=stdin)


GATHER = str(Path(__file__).parent.parent / "src" / "uxo" / "scenarios" / "appendix-a-gather.toml")


def test_every_command_typed_once_the_motors_need_service_is_answered_why_it_cannot_be(
    tmp_path: Path,
) -> None:
    # The world of Appendix A's gathering, whose charge delay is too short to hide in, with no
    # command of its own (the REPL gives a scenario's commands first).
    text = Path(GATHER).read_text(encoding="utf-8")
    world = tmp_path / "gather-no-commands.toml"
    world.write_text(re.sub(r"(?m)^commands = .*$", "commands = []", text), encoding="utf-8")
    out = _uxo("repl", "--fast", str(world),
               stdin="Blow up the UXOs.\nGo to Z1 and then search.\nGo to Z3.\n")
    lines = out.stdout.splitlines()
    i = lines.index(": Go to Z1 and then search.")
    assert lines[i + 1] == "I cannot go to Z1 and then search: a motor needs service."
    i = lines.index(": Go to Z3.")
    assert lines[i + 1] == "I cannot go to Z3: a motor needs service."
    assert [line for line in lines[i + 2:] if not line.startswith("== ")] == []  # the summary


def test_the_repl_world_with_no_scenario_lets_the_robot_hide_from_its_own_blast() -> None:
    out = _uxo("repl", "--fast", stdin="Blow up the UXOs.\n")
    assert out.returncode == 0, out.stderr
    assert "MOTOR NEEDS SERVICE" not in out.stdout and "BANG" in out.stdout
    assert "too short" not in out.stderr


def test_the_charge_delay_warning_is_given_for_explode_and_at_the_prompt() -> None:
    out = _uxo("run", GATHER, "--fast", "--say", "Explode the UXOs.")
    assert "warning: robot.charge_delay (60 s) is too short for the robot to hide" in out.stderr
    out = _uxo(
        "repl", "--fast", GATHER, stdin="Where are you?\nExplode the UXOs.\nBlow up the UXOs.\n"
    )
    assert out.stderr.count("warning: robot.charge_delay (60 s) is too short") == 1, out.stderr
