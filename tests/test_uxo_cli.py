"""The uxo command as a user meets it: runs, questions, bad input."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from uxo.cli import main

from conftest import in_process

SCENARIOS = Path(__file__).parent.parent / "src" / "uxo" / "scenarios"


def uxo(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    """The ``uxo`` command with ``args``, run in this process: its code, stdout and stderr.

    The command as a process of its own is ``test_uxo_cli_commands``'s.
    """
    return in_process(main, *args, stdin=stdin)


def test_run_with_say_replaces_the_scenario_commands_and_answers_questions(tmp_path: Path) -> None:
    events = tmp_path / "e.jsonl"
    out = uxo(
        "run", str(SCENARIOS / "appendix-a-gather.toml"), "--fast", "--events", str(events),
        "--say", "Where are you?", "--say", "Go to Z3.", "--say", "Where are you?",
    )
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[:2] == [": Where are you?", "I am in Z2."]
    assert "I am in Z3." in lines[-2:]
    records = [json.loads(x) for x in events.read_text().splitlines()]
    assert [r["text"] for r in records if r["type"] == "input"] == [
        "Where are you?",
        "Go to Z3.",
        "Where are you?",
    ]
    assert records[-1]["type"] == "end" and records[-1]["status"] == "done"


def test_a_question_in_the_middle_of_a_task_cites_the_priority_and_the_situation() -> None:
    out = uxo(
        "run", str(SCENARIOS / "appendix-a-gather.toml"), "--fast",
        "--say", "Clear the field.", "--say", "@530 Why are you going to Z3?",
    )
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    answer = lines[lines.index(": Why are you going to Z3?") + 1]
    assert answer == (
        "I am going to Z3 to recharge the battery, because the battery is low, "
        "and recharging the battery has higher priority than searching."
    )


def test_a_sentence_it_cannot_understand_gets_a_reply_naming_the_word() -> None:
    out = uxo(
        "run",
        str(SCENARIOS / "appendix-a-gather.toml"),
        "--fast",
        "--say",
        "Frobnicate the widget.",
    )
    assert out.returncode == 0
    assert 'I do not know the word "Frobnicate".' in out.stdout


def test_priorities_can_be_told_in_english_and_change_what_it_does() -> None:
    # Told that dropping matters more than talking, the agent drops before it talks (it
    # talks as it drops otherwise). ("Recharging the battery has higher priority than
    # dropping the UXO." is refused: in the drop-off zone dropping is above recharging.)
    out = uxo(
        "run", str(SCENARIOS / "appendix-a-gather.toml"), "--fast",
        "--say", "Dropping the UXO has higher priority than talking to me.",
        "--say", "Clear the field.",
    )
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[1] == "I understand."
    low = lines.index("I am in Z4 and the battery is low.")
    assert lines.index("I dropped the UXO.", low) < lines.index("I am talking to you.", low)


def test_the_repl_reads_english_at_the_prompt() -> None:
    out = uxo("repl", "--fast", stdin="Is the battery low?\nGo to Z4.\nWhere are you?\nquit\n")
    assert out.returncode == 0, out.stderr
    assert ": Is the battery low?\nNo, the battery is full." in out.stdout
    *said, summary = out.stdout.rstrip().splitlines()
    assert said[-1] == "I am in Z4." and summary.startswith("== done: ")


def test_a_malformed_scenario_is_refused_with_its_file_and_line_and_exit_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'name = "x"\n[robot]\nstart = [0.0, 0.0]\nsped = 2.0\n[[zones]]\nname = "Z1"\nrole = '
        '"field"\narea = [0, 0, 10, 10]\n'
    )
    out = uxo("run", str(bad), "--fast")
    assert out.returncode == 2
    assert out.stderr.startswith(f"{bad}:4")
    assert "Traceback" not in out.stderr


def test_a_missing_scenario_file_is_an_error_with_exit_2(tmp_path: Path) -> None:
    out = uxo("run", str(tmp_path / "none.toml"), "--fast")
    assert out.returncode == 2 and "cannot read" in out.stderr and "Traceback" not in out.stderr


def test_a_malformed_knowledge_file_is_refused_whole_with_exit_2(tmp_path: Path) -> None:
    kb = tmp_path / "more.snepslog"
    kb.write_text("Holds(p-higher(Drop, Search), NOW).\nHolds(p-higher(\n")
    out = uxo("run", str(SCENARIOS / "appendix-a-gather.toml"), "--fast", "--kb", str(kb))
    assert out.returncode == 2
    assert out.stderr.startswith(f"{kb}:")
    assert out.stdout == ""


def test_more_knowledge_from_a_kb_file_changes_the_behaviour(tmp_path: Path) -> None:
    kb = tmp_path / "more.snepslog"
    # (Recharging over dropping, told outright, is refused now: at the drop-off zone the
    # agent's own rule says the opposite, a cycle. A policy changes what it does instead.)
    kb.write_text(
        'wheneverdo(Battery-low, say("My battery is low: I am going to recharge it.")).\n'
    )
    out = uxo("run", str(SCENARIOS / "appendix-a-gather.toml"), "--fast", "--kb", str(kb))
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    low = lines.index("I am in Z4 and the battery is low.")
    assert "My battery is low: I am going to recharge it." in lines[low:low + 4]


def test_a_bug_inside_the_agent_is_said_in_one_line_with_exit_1_and_no_traceback(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from uxo.cli import main
    from uxo.mission import Mission

    def broken(self: Mission, *args: object, **kwargs: object) -> str:
        raise KeyError("nowhere")

    monkeypatch.setattr(Mission, "run", broken)
    monkeypatch.delenv("UXO_DEBUG", raising=False)
    assert main(["demo", "gather", "--fast"]) == 1
    err = capsys.readouterr().err
    assert err.endswith(
        "uxo: internal error: KeyError: 'nowhere' (a bug in uxo; UXO_DEBUG=1 shows where)\n"
    )
    assert "Traceback" not in err
