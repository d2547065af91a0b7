"""The two demonstrations of Appendix A, end to end: golden transcripts, beats, event log."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from uxo.cli import main
from uxo.world import builtin_scenario

GOLDEN = Path(__file__).parent / "golden"


def demo(which: str, *extra: str) -> tuple[str, list[dict[str, object]]]:
    """The transcript and event log of ``uxo demo WHICH --fast``."""
    events = io.StringIO()
    out = io.StringIO()
    from uxo.cli import Transcript
    from uxo.mission import Mission
    from uxo.world import builtin_scenario

    mission = Mission(builtin_scenario(f"appendix-a-{which}"), line=Transcript(out), events=events)
    mission.run()
    return out.getvalue(), [json.loads(line) for line in events.getvalue().splitlines()]


@pytest.mark.parametrize("which", ["gather", "blowup"])
def test_the_demo_transcript_matches_the_golden_file(which: str) -> None:
    from uxo.cli import summary

    text, events = demo(which)
    end = events[-1]  # the command ends the transcript with the summary of this end record
    said = summary(str(end["status"]), end, builtin_scenario(f"appendix-a-{which}").robot.battery)
    assert text + said + "\n" == (GOLDEN / f"appendix-a-{which}.txt").read_text()


# Slow: a uxo process running a whole demonstration.
@pytest.mark.slow
@pytest.mark.parametrize("which", ["gather", "blowup"])
def test_the_demo_command_prints_the_golden_transcript(which: str) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "uxo", "demo", which, "--fast"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout == (GOLDEN / f"appendix-a-{which}.txt").read_text()


def lines(text: str) -> list[str]:
    return text.splitlines()


def test_gather_drops_the_uxo_first_when_the_battery_goes_low_in_z4_then_recharges() -> None:
    text, events = demo("gather")
    t = lines(text)
    low = t.index("I am in Z4 and the battery is low.")
    assert t[low - 1] == "I went to Z4."
    dropped = t.index("I dropped the UXO.", low)
    turning = t.index("I am turning to Z3.", low)
    recharging = t.index("I am recharging the battery.", low)
    assert low < dropped < turning < recharging
    # The talking begun when the battery went low is stopped while recharging, and resumes.
    acts = [(e["act"], e["phase"]) for e in events if e["type"] == "act"]
    stop = acts.index(("Talk-to(you)", "stop"))
    assert acts.index(("Recharge-battery", "start")) <= stop + 1
    assert ("Talk-to(you)", "start") in acts[acts.index(("Recharge-battery", "end")):]
    # Back to the field, which is clear, then to the parking zone.
    after = t[t.index("The battery is full.", low):]
    assert "Z1 is cleared." in after
    assert after[-1] == "I am in Z2."
    end = events[-1]
    assert end["type"] == "end" and end["status"] == "done"
    assert end["uxo"] == {"total": 2, "in_dropoff": 2, "destroyed": 0, "in_field": 0, "held": 0}


def test_blowup_finishes_hiding_then_recharges_and_the_explosion_does_not_interrupt_it() -> None:
    text, events = demo("blowup")
    t = lines(text)
    hid = t.index("I hid.")
    assert t[hid + 1] == "I am safe and the battery is low."
    going = t.index("I am going to Z3.", hid)
    arrived = t.index("**The robot is in WORLD:Z3 at the point: (32.00, -5.00).**", going)
    assert t[going + 1: arrived].count("**BANG!**") >= 5  # the bangs interleave with going
    recharging = t.index("I am recharging the battery.", arrived)
    sensed = t.index("I am sensing an explosion.", recharging)
    recharged = t.index("I recharged the battery.", recharging)
    assert recharging < sensed < recharged
    # Recharging was not stopped by the explosion; the reaction comes after.
    acts = [(e["act"], e["phase"]) for e in events if e["type"] == "act"]
    assert ("Recharge-battery", "stop") not in acts
    assert t.index("I am turning to Z1.", recharged) > recharged
    end = events[-1]
    assert end["status"] == "done" and end["uxo"]["destroyed"] == 1


@pytest.mark.parametrize("which", ["gather", "blowup"])
def test_the_event_log_is_byte_identical_for_the_same_scenario_and_seed(
    which: str, tmp_path: Path
) -> None:
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    assert main(["demo", which, "--fast", "--events", str(a)]) == 0
    assert main(["demo", which, "--fast", "--events", str(b)]) == 0
    assert a.read_bytes() == b.read_bytes()


def test_the_event_log_records_every_act_percept_and_decision() -> None:
    _, events = demo("gather")
    kinds = {e["type"] for e in events}
    assert {"input", "say", "world", "act", "percept", "belief", "decision", "end"} <= kinds
    for e in events:
        assert isinstance(e["t"], float | int)
        if e["type"] == "act":
            assert e["phase"] in ("start", "end", "stop", "fail", "abort")
            assert e["modality"] in ("locomotion", "manipulation", "speech", "perception")
    times = [e["t"] for e in events]
    assert times == sorted(times)
    battery = [e for e in events if e["type"] == "percept" and e["percept"] == "battery-low"]
    assert battery and battery[0]["prop"] == "Battery-low"
