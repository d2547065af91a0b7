"""The uxo command's handling of its own input.

Pacing options, timed sentences, the event log file, and the live prompt's clock.
"""

from __future__ import annotations

import builtins
import threading
import time
from pathlib import Path

import pytest

from uxo import cli, repl
from uxo.mission import Mission
from uxo.world import builtin_scenario

SCENARIOS = Path(__file__).parent.parent / "src" / "uxo" / "scenarios"
GATHER = str(SCENARIOS / "appendix-a-gather.toml")


def exit_status(argv: list[str]) -> int:
    try:
        return cli.main(argv)
    except SystemExit as stop:
        return int(stop.code or 0)


@pytest.mark.parametrize("speed", ["0", "nan", "-3", "inf", "-inf", "fast"])
def test_a_speed_that_is_not_a_finite_positive_number_is_refused_with_exit_2(
    speed: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert exit_status(["run", GATHER, f"--speed={speed}", "--say", "Where are you?"]) == 2
    err = capsys.readouterr().err
    assert "--speed" in err and "Traceback" not in err
    assert "positive" in err


def test_a_positive_speed_is_taken() -> None:
    assert exit_status(["run", GATHER, "--speed", "1e6", "--say", "Where are you?"]) == 0


@pytest.mark.parametrize(
    "say",
    [
        "@nan Clear the field.",
        "@inf Clear the field.",
        "@abc Clear the field.",
        "@-1 Stop.",
        "@100",
    ],
)
def test_a_timed_sentence_with_a_malformed_time_is_refused_with_exit_2(
    say: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert exit_status(["run", GATHER, "--fast", "--say", say]) == 2
    err = capsys.readouterr().err
    assert "--say" in err and "Traceback" not in err


def test_a_write_error_on_the_event_log_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str],
) -> None:
    if not Path("/dev/full").exists():
        pytest.skip("no /dev/full here")
    assert exit_status(["demo", "gather", "--fast", "--events", "/dev/full"]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == ["/dev/full: error: cannot write: No space left on device"]


def test_an_event_log_that_cannot_be_opened_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for bad in (tmp_path / "no" / "such" / "dir.jsonl", tmp_path):
        assert (
            exit_status(["run", GATHER, "--fast", "--events", str(bad), "--say", "Where are you?"])
            == 2
        )
        err = capsys.readouterr().err
        assert len(err.splitlines()) == 1 and err.startswith(f"{bad}: error: cannot write: ")


def test_a_scenario_with_the_default_blast_timing_warns_on_stderr_when_told_to_blow_up(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert exit_status(["run", GATHER, "--fast", "--say", "Where are you?"]) == 0
    assert "warning" not in capsys.readouterr().err
    assert (
        exit_status(
            [
                "run",
                GATHER,
                "--fast",
                "--say",
                "Where are you?",
                "--say",
                "@1 Blow up the UXOs.",
                "--say",
                "@2 Stop.",
            ]
        )
        == 0
    )
    err = capsys.readouterr().err
    assert f"{GATHER}:" in err and "warning:" in err and "robot.charge_delay" in err


def test_the_live_prompt_lets_the_world_reach_events_further_away_than_one_tick(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # A drive of some 120 simulated seconds at 500 simulated seconds per real second: with a
    # clock that grows with wall-clock time the robot arrives in well under a real second.
    lines: list[str] = []
    mission = Mission(
        builtin_scenario("appendix-a-gather"), line=lambda kind, text: lines.append(text)
    )
    said = iter(["Go to Z3."])
    deadline = time.monotonic() + 5.0

    def fake_input(prompt: str = "") -> str:
        for text in said:
            return text
        while time.monotonic() < deadline and "I went to Z3." not in lines:
            time.sleep(0.02)
        return "quit"

    monkeypatch.setattr(builtins, "input", fake_input)
    worker = threading.Thread(target=repl._repl_live, args=(mission, 500.0), daemon=True)
    worker.start()
    worker.join(10.0)
    assert not worker.is_alive()
    assert "I went to Z3." in lines
    assert mission.env.now > 100.0


def test_the_live_clock_grows_with_wall_clock_time_and_restarts_after_a_wait() -> None:
    wall = [10.0]
    clock = repl.LiveClock(3.0, speed=50.0, clock=lambda: wall[0])
    assert clock.target() == 3.0
    wall[0] = 10.1
    assert clock.target() == pytest.approx(8.0)
    wall[0] = 12.0
    assert clock.target() == pytest.approx(103.0)
    clock.restart(20.0)  # the world waited for the user: no catching up on the time waited
    wall[0] = 12.2
    assert clock.target() == pytest.approx(30.0)


@pytest.mark.parametrize(
    "argv",
    [
        ["run", GATHER, "--fast", "--say", ""],
        ["run", GATHER, "--fast", "--say", "  "],
        ["demo", "gather", "--fast", "--events", ""],
    ],
)
def test_an_empty_sentence_or_event_log_name_is_refused_with_exit_2(
    argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert exit_status(argv) == 2
    err = capsys.readouterr().err
    assert "is empty" in err and "Traceback" not in err
