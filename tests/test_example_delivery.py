"""The second agent of examples/.

A delivery robot in its house, end to end (its golden transcript, its three kinds of
interrupt, its event log), on the public API of sneps only.
"""

from __future__ import annotations

import ast
import io
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from examples.delivery import COMMANDS, HERE, build  # noqa: E402

GOLDEN = ROOT / "tests" / "golden" / "delivery.txt"


def story(
    commands: tuple[str, ...] | list[str] = COMMANDS,
) -> tuple[list[dict[str, Any]], Any, Any]:
    records: list[dict[str, Any]] = []
    agent, house = build(events=records.append)
    agent.run(commands)
    return records, agent, house


def acts(records: list[dict[str, Any]]) -> list[tuple[float, str, str]]:
    return [(r["t"], r["act"], r["phase"]) for r in records if r["type"] == "act"]


def test_the_example_command_prints_the_golden_transcript() -> None:
    out = subprocess.run([sys.executable, "-m", "examples.delivery"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout == GOLDEN.read_text()


def test_the_run_script_prints_the_same_transcript_from_any_directory(tmp_path: Path) -> None:
    out = subprocess.run([sys.executable, str(HERE / "run.py")], cwd=tmp_path,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout == GOLDEN.read_text()


def test_the_transcript_speaks_in_two_voices() -> None:
    text = GOLDEN.read_text().splitlines()
    assert ": Deliver the parcel." in text
    assert "I am going to the office." in text
    assert "**The robot is going to the office.**" in text
    assert "**<<<THE BATTERY IS LOW>>>.**" in text


def test_a_low_battery_while_carrying_the_parcel_stops_the_trip_for_the_dock_and_resumes_it(
) -> None:
    records, _agent, house = story(COMMANDS[:1])
    a = acts(records)
    low = next(r["t"] for r in records if r["type"] == "percept" and r["percept"] == "battery-low")
    assert (low, "Go(office)", "stop") in a
    assert (low, "Go(dock)", "start") in a
    holding = [r for r in records if r["type"] == "belief" and r["prop"] == "Holding(parcel)"]
    assert holding and holding[0]["t"] < low  # it was carrying the parcel
    last_go = max(t for t, act, phase in a if act == "Go(office)" and phase == "start")
    charged = max(t for t, act, phase in a if act == "Charge" and phase == "end")
    assert last_go >= charged
    assert house.delivered == ["parcel"]


def test_the_doorbell_while_charging_stops_the_charge_which_resumes_with_the_charge_it_had(
) -> None:
    records, _agent, _house = story(COMMANDS[:1])
    a = acts(records)
    ring = next(r["t"] for r in records if r["type"] == "percept" and r["percept"] == "doorbell")
    assert (ring, "Charge", "stop") in a
    assert (ring, "Go(hall)", "start") in a
    starts = [t for t, act, phase in a if act == "Charge" and phase == "start"]
    assert len(starts) == 2
    lines = [r["text"] for r in records if r["type"] == "world" and "charging (" in r["text"]]
    first, second = (int(x.split("(")[1].split("%")[0]) for x in lines)
    # Going to the door and back drained 12 of what it had got: more than it started with.
    assert second > first


def test_a_priority_told_in_english_makes_the_doorbell_stop_the_letters_delivery() -> None:
    told, _, _ = story(COMMANDS[:4])
    untold, _, _ = story([COMMANDS[0], COMMANDS[3]])
    assert any(act == "Go(bedroom)" and phase == "stop" for _, act, phase in acts(told))
    assert not any(act == "Go(bedroom)" and phase == "stop" for _, act, phase in acts(untold))
    said = [r["text"] for r in told if r["type"] == "say"]
    assert "I understand." in said


def test_the_story_ends_done_with_every_parcel_delivered_in_its_end_record() -> None:
    records, agent, _house = story()
    assert records[-1]["type"] == "end"
    assert records[-1]["status"] == "done"
    assert records[-1]["delivered"] == ["box", "letter", "parcel"]
    assert records[-1]["undelivered"] == []
    assert [t.status for t in agent.tasks] == ["done", "done", "done"]


def test_the_same_story_gives_the_same_event_log() -> None:
    def log() -> str:
        out = io.StringIO()
        agent, _ = build(events=out)
        agent.run(COMMANDS)
        return out.getvalue()

    first = log()
    assert first == log()
    assert all(json.loads(x)["type"] for x in first.splitlines())


def test_knowledge_added_that_names_an_act_the_robot_cannot_do_is_refused_with_its_line(
    tmp_path: Path,
) -> None:
    kb = tmp_path / "more.snepslog"
    kb.write_text("; more\nwheneverdo(Doorbell, Bark).\n")
    out = subprocess.run([sys.executable, "-m", "examples.delivery", "--kb", str(kb)], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 2
    assert out.stderr.startswith(f"{kb}:2:1: error: Bark cannot be performed")
    assert "Traceback" not in out.stderr


PUBLIC = {"sneps.agent", "sneps.simbody", "sneps.english", "sneps.terms", "sneps.errors",
          "sneps.snepslog", "sneps.inference"}


@pytest.mark.parametrize("module", sorted(p.name for p in HERE.glob("*.py")))
def test_the_example_uses_only_the_public_api_of_sneps(module: str) -> None:
    tree = ast.parse((HERE / module).read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("sneps"):
            assert node.module in PUBLIC, node.module
            assert all(not a.name.startswith("_") for a in node.names)
            if node.module in ("sneps.terms", "sneps.errors"):
                continue
            module_all = __import__(node.module, fromlist=["__all__"]).__all__
            assert all(a.name in module_all for a in node.names), node.module
