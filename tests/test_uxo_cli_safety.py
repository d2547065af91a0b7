"""The uxo command loses nothing.

An event log never overwrites an input of its run, is put in place only whole (a run cut short keeps
its partial log beside the target), goes to standard output with ``--events -``; text echoed to the
terminal cannot send it escape sequences; ``--say=-x`` says a sentence that begins with '-'; a run
cut at the time limit says so.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from uxo.cli import main

from conftest import in_process

SCENARIOS = Path(__file__).parent.parent / "src" / "uxo" / "scenarios"
GATHER = SCENARIOS / "appendix-a-gather.toml"


def uxo(*args: str) -> subprocess.CompletedProcess[str]:
    """The ``uxo`` command with ``args``, run in this process: its code, stdout and stderr.

    A run interrupted by a signal starts a process of its own.
    """
    return in_process(main, *args)


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    p = tmp_path / "g.toml"
    shutil.copy(GATHER, p)
    return p


def test_an_event_log_named_as_a_kb_file_is_refused_and_the_kb_file_is_untouched(
        tmp_path: Path, scenario: Path) -> None:
    kb = tmp_path / "k.snepslog"
    kb.write_text("Foo(a).\n")
    out = uxo("run", str(scenario), "--fast", "--kb", str(kb), "--events", str(kb))
    assert out.returncode == 2
    assert "would overwrite a --kb file of this run" in out.stderr
    assert kb.read_text() == "Foo(a).\n" and out.stdout == ""


@pytest.mark.parametrize("link", ["hard", "symbolic", "relative"])
def test_an_event_log_that_is_the_scenario_through_a_link_is_refused(
        tmp_path: Path, scenario: Path, link: str) -> None:
    before = scenario.read_bytes()
    other = tmp_path / "other.toml"
    if link == "hard":
        os.link(scenario, other)
    elif link == "symbolic":
        other.symlink_to(scenario)
    else:
        other = tmp_path / "sub" / ".." / "g.toml"
        (tmp_path / "sub").mkdir()
    out = uxo("run", str(scenario), "--fast", "--events", str(other))
    assert out.returncode == 2, out.stderr
    assert "would overwrite the scenario of this run" in out.stderr
    assert scenario.read_bytes() == before


def test_the_log_of_a_demo_may_not_overwrite_its_builtin_scenario(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        scenario: Path) -> None:
    import uxo.cli
    import uxo.world.scenario

    def path(name: str) -> Path:  # the builtin scenario, copied: the test never risks the real one
        assert name == "appendix-a-gather"
        return scenario

    monkeypatch.setattr(uxo.world.scenario, "builtin_scenario_path", path)
    monkeypatch.setattr(uxo.cli, "builtin_scenario_path", path)
    before = scenario.read_bytes()
    assert uxo.cli.main(["demo", "gather", "--fast", "--events", str(scenario)]) == 2
    assert "would overwrite the scenario" in capsys.readouterr().err
    assert scenario.read_bytes() == before


def test_an_event_log_is_written_whole_and_leaves_no_temporary_file(
        tmp_path: Path, scenario: Path) -> None:
    log = tmp_path / "log.jsonl"
    log.write_text("old\n")
    out = uxo("run", str(scenario), "--fast", "--events", str(log))
    assert out.returncode == 0, out.stderr
    records = [json.loads(x) for x in log.read_text().splitlines()]
    assert records[-1]["type"] == "end"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.toml", "log.jsonl"]
    link = tmp_path / "link.jsonl"  # a log named through a link: the link stays one
    link.symlink_to(log)
    log.write_text("old\n")
    assert uxo("run", str(scenario), "--fast", "--events", str(link)).returncode == 0
    assert link.is_symlink() and log.read_text().endswith('"battery_dead": false}\n')


def cut_short(monkeypatch: pytest.MonkeyPatch, exc: BaseException) -> None:
    from uxo.mission import Mission

    def run(self: Mission, commands: object = None) -> str:
        self.tell("Where are you?")
        raise exc

    monkeypatch.setattr(Mission, "run", run)


@pytest.mark.parametrize(("exc", "status"), [(KeyboardInterrupt(), 130), (KeyError("x"), 1)])
def test_a_run_cut_short_keeps_its_partial_log_beside_and_the_old_log_untouched(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path,
        exc: BaseException, status: int) -> None:
    from uxo.cli import main

    cut_short(monkeypatch, exc)
    log = tmp_path / "log.jsonl"
    log.write_text("the old log\n")
    assert main(["run", str(GATHER), "--fast", "--events", str(log)]) == status
    assert log.read_text() == "the old log\n"
    partial = tmp_path / "log.jsonl.partial"
    records = [json.loads(x) for x in partial.read_text().splitlines()]
    assert records[0] == {"t": 0.0, "type": "input", "text": "Where are you?"}
    err = capsys.readouterr().err
    assert f"the event log so far is kept in {partial}; {log} is left as it was" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["log.jsonl", "log.jsonl.partial"]


def test_ctrl_c_in_a_paced_run_keeps_the_partial_log_and_the_old_one(
        tmp_path: Path, scenario: Path) -> None:
    log = tmp_path / "log.jsonl"
    log.write_text("the old log\n")
    proc = subprocess.Popen([sys.executable, "-m", "uxo", "run", str(scenario), "--speed", "5",
                             "--events", str(log)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    proc.stdout.readline()  # the run has begun
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert log.read_text() == "the old log\n"
    lines = (tmp_path / "log.jsonl.partial").read_text().splitlines()
    assert json.loads(lines[0])["type"] == "input"
    assert all(json.loads(x)["type"] != "end" for x in lines)
    assert "interrupted: the event log so far is kept in" in err


def test_a_refused_knowledge_file_leaves_the_old_log_in_place(
    tmp_path: Path, scenario: Path
) -> None:
    log = tmp_path / "log.jsonl"
    log.write_text("the old log\n")
    kb = tmp_path / "k.snepslog"
    kb.write_text("ActPlan(Fly, Nothing).\n")  # an act nothing can perform: refused
    out = uxo("run", str(scenario), "--fast", "--kb", str(kb), "--events", str(log))
    assert out.returncode == 2, out.stderr
    assert log.read_text() == "the old log\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.toml", "k.snepslog", "log.jsonl"]


def test_events_dash_writes_the_log_to_stdout_and_the_transcript_to_stderr(scenario: Path) -> None:
    out = uxo("run", str(scenario), "--fast", "--events", "-")
    assert out.returncode == 0, out.stderr
    records = [json.loads(x) for x in out.stdout.splitlines()]
    assert records[0]["type"] == "input" and records[-1]["type"] == "end"
    assert ": Clear the field." in out.stderr.splitlines()
    assert not (scenario.parent / "-").exists()


def test_events_dash_and_the_log_on_stdout_are_in_the_help() -> None:
    out = uxo("run", "--help")
    assert "'-': to standard output" in " ".join(out.stdout.split())


def test_escape_sequences_in_said_text_are_printed_escaped(scenario: Path) -> None:
    out = uxo("run", str(scenario), "--fast", "--say", "Where are you?\x1b[2J\x1b]0;title\x07")
    assert out.returncode == 0, out.stderr
    assert "\x1b" not in out.stdout and "\x07" not in out.stdout
    assert ": Where are you?\\x1b[2J\\x1b]0;title\\x07" in out.stdout.splitlines()


def test_escape_sequences_in_a_scenario_command_are_printed_escaped(tmp_path: Path) -> None:
    text = GATHER.read_text().replace('commands = ["Clear the field."]',
                                      'commands = ["Hello\\u001b[2J there."]')
    assert text != GATHER.read_text()
    p = tmp_path / "s.toml"
    p.write_text(text)
    out = uxo("run", str(p), "--fast")
    assert "\x1b" not in out.stdout + out.stderr
    assert ": Hello\\x1b[2J there." in out.stdout.splitlines()


def test_escape_sequences_in_an_error_are_printed_escaped(tmp_path: Path, scenario: Path) -> None:
    kb = tmp_path / "k.snepslog"
    kb.write_text("Foo(a, \x1b[2J\x1b]0;title\x07.\n")
    out = uxo("run", str(scenario), "--fast", "--kb", str(kb))
    assert out.returncode == 2
    assert "\x1b" not in out.stderr and "\x07" not in out.stderr
    assert "Foo(a, \\x1b[2J\\x1b]0;title\\x07." in out.stderr


def test_normal_text_is_echoed_unchanged() -> None:
    from uxo.world.errors import printable

    for text in ("Clear the field.", "Où est Z1 ? 中文 — ok", "a\tb"):
        assert printable(text, keep="\t") == text
    assert printable("\u202eevil") == "\\u202eevil"


def test_say_equals_dash_text_is_taken_as_a_sentence_and_the_help_says_so(scenario: Path) -> None:
    out = uxo("run", str(scenario), "--fast", "--say=-x")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[0] == ": -x"
    assert "--say=-TEXT" in " ".join(uxo("run", "--help").stdout.split())


def test_a_run_cut_at_the_time_limit_says_so_in_the_transcript_and_the_end_record(
        tmp_path: Path, scenario: Path) -> None:
    log = tmp_path / "log.jsonl"
    out = uxo(
        "run", str(scenario), "--fast", "--say", "@600000 Clear the field.", "--events", str(log)
    )
    assert out.returncode == 0, out.stderr
    assert "timed after the run's limit of 500000 s" in out.stderr  # warned of up front
    assert "warning: the run was cut short at the time limit of 500000 s" in out.stdout
    records = [json.loads(x) for x in log.read_text().splitlines()]
    end = records[-1]
    assert end["type"] == "end" and end["status"] == "incomplete" and end["reason"] == "time limit"
    assert not [r for r in records if r["type"] == "input"]  # never given: it came too late


def test_a_charge_that_explodes_after_the_time_limit_ends_the_run_with_the_reason(
        tmp_path: Path) -> None:
    text = (SCENARIOS / "appendix-a-blowup.toml").read_text()
    p = tmp_path / "b.toml"
    assert "charge_delay = 150.0\n" in text
    p.write_text(text.replace("charge_delay = 150.0\n", "charge_delay = 1000000.0\n"))
    log = tmp_path / "log.jsonl"
    out = uxo("run", str(p), "--fast", "--events", str(log))
    assert out.returncode == 0, out.stderr
    end = json.loads(log.read_text().splitlines()[-1])
    assert end["status"] == "incomplete" and end["reason"] == "time limit"
    assert "cut short at the time limit" in out.stdout


def test_a_run_that_ends_in_time_has_no_reason_in_its_end_record(
    tmp_path: Path, scenario: Path
) -> None:
    log = tmp_path / "log.jsonl"
    assert uxo("run", str(scenario), "--fast", "--events", str(log)).returncode == 0
    end = json.loads(log.read_text().splitlines()[-1])
    assert "reason" not in end and end["status"] == "done"
