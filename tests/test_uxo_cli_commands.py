"""The uxo command as a tool used every day (issue 18).

Its version, the summary that ends a run and ``--check``, what ``--trace``, ``--seed`` and
``--map`` do, the builtin scenarios by name, the prompt's scenario commands and its line
editing on a terminal.
"""

from __future__ import annotations

import io
import json
import os
import re
import select
import subprocess
import sys
import time
from importlib.metadata import version
from pathlib import Path

import pytest

from uxo import cli, repl
from uxo.cli import main
from uxo.mission import Mission
from uxo.world import ObjectSpec, RobotSpec, Scenario, World, Zone, builtin_scenario
from uxo.world.geometry import Rect

SCENARIOS = Path(__file__).parent.parent / "src" / "uxo" / "scenarios"
GATHER = str(SCENARIOS / "appendix-a-gather.toml")


def last_line(text: str) -> str:
    return text.rstrip("\n").splitlines()[-1]


# ---- item 6: the version


def test_uxo_version_is_the_installed_distributions(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out == f"uxo {version('sneps-uxo')}\n"


# ---- item 7: the summary that ends a run, --check


def test_a_run_ends_with_a_one_line_summary_of_its_outcome(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["run", GATHER, "--fast", "--say", "Go to Z3."]) == 0
    out = capsys.readouterr().out
    assert out.count("\n== ") == 1
    assert re.fullmatch(
        r"== done: of 2 UXOs, 0 in the drop-off zone, 0 destroyed, 2 in the field, 0 held; "
        r"lowest battery \d+\.\d of 100; \d+\.\d s simulated", last_line(out))


@pytest.mark.parametrize(
    ("say", "status", "code"),
    [
        (["Go to Z3."], "done", 0),
        (["Go to Z3.", "@5 Stop."], "aborted", 3),
        (["Pick up the UXO."], "incomplete", 4),
    ],
)
def test_check_makes_the_exit_status_say_the_outcome(
    say: list[str], status: str, code: int, capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["run", GATHER, "--fast", *(f"--say={s}" for s in say)]
    assert main([*argv, "--check"]) == code
    assert last_line(capsys.readouterr().out).startswith(f"== {status}: ")
    assert main(argv) == 0  # without --check: the run finished


def test_the_summary_is_transcript_output_and_stays_out_of_the_event_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    log = tmp_path / "run.jsonl"
    assert main(["run", GATHER, "--fast", "--say", "Go to Z3.", "--events", str(log)]) == 0
    assert last_line(capsys.readouterr().out).startswith("== done: ")
    events = io.StringIO()
    mission = Mission(builtin_scenario("appendix-a-gather"), events=events)
    mission.run(["Go to Z3."])
    assert log.read_text() == events.getvalue()
    assert main(["run", GATHER, "--fast", "--say", "Go to Z3.", "--events", "-"]) == 0
    both = capsys.readouterr()
    assert [json.loads(x)["type"] for x in both.out.splitlines()][-1] == "end"
    assert last_line(both.err).startswith("== done: ")


def test_the_summary_says_a_flat_battery() -> None:
    world = {"uxo": {"total": 1, "in_dropoff": 0, "destroyed": 1, "in_field": 0, "held": 0},
             "battery_min": 0.0, "battery_dead": True, "t": 12.25}
    assert cli.summary("incomplete", world, 50.0) == (
        "== incomplete: of 1 UXO, 0 in the drop-off zone, 1 destroyed, 0 in the field, 0 held; "
        "lowest battery 0.0 of 50 (it ran flat); 12.2 s simulated")


# ---- item 8: --trace, --seed, --map


def test_trace_without_an_event_log_shows_the_executives_reasoning_in_the_transcript(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["run", GATHER, "--fast", "--say", "Go to Z4 and then go to Z3.", "--trace"]) == 0
    out = capsys.readouterr().out.splitlines()
    traced = [line for line in out if line.startswith("; ")]
    assert traced and any("cascade(Goto(Z4), Goto(Z3))" in line for line in traced)
    assert main(["run", GATHER, "--fast", "--say", "Go to Z3."]) == 0
    assert not any(line.startswith("; ") for line in capsys.readouterr().out.splitlines())


def test_trace_logs_the_same_records_as_before_when_there_is_an_event_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    log = tmp_path / "trace.jsonl"
    say = "Go to Z4 and then go to Z3."
    assert main(["run", GATHER, "--fast", "--say", say, "--trace", "--events", str(log)]) == 0
    events = io.StringIO()
    Mission(builtin_scenario("appendix-a-gather"), events=events, trace=True).run([say])
    assert log.read_text() == events.getvalue()
    assert '"type": "trace"' in events.getvalue()


def field_of(n: int, order: str, seed: int) -> Scenario:
    objects = tuple(ObjectSpec("clutter", (10.0 + 8.0 * i, 50.0)) for i in range(n))
    robot = RobotSpec(start=(50.0, -20.0), search_order=order)
    zones = (Zone("F", "field", Rect(0.0, 0.0, 100.0, 100.0)),
             Zone("D", "drop-off", Rect(0.0, -30.0, 10.0, -10.0)))
    return Scenario("field", robot, zones, objects, seed=seed)


def search_order(scenario: Scenario) -> list[str]:
    import simpy

    env = simpy.Environment()
    seen: list[str] = []
    world = World(scenario, env, lambda t, s: seen.append(s), lambda t, k, d: None)
    env.run(until=env.process(world.search("F")))
    return [s for s in seen if s.startswith("Object found")]


def test_a_random_search_order_is_drawn_with_the_seed_and_the_same_seed_repeats_it() -> None:
    by_seed = {s: search_order(field_of(8, "random", s)) for s in range(1, 6)}
    assert search_order(field_of(8, "random", 3)) == by_seed[3]
    assert len({tuple(v) for v in by_seed.values()}) > 1
    assert all(sorted(v) == sorted(by_seed[1]) for v in by_seed.values())
    nearest = {tuple(search_order(field_of(8, "nearest", s))) for s in (1, 7)}
    assert len(nearest) == 1  # a fixed order leaves nothing to chance


def test_search_order_random_makes_the_seed_change_an_appendix_a_run(
    capsys: pytest.CaptureFixture[str],
) -> None:
    times = set()
    for seed in ("1", "2"):
        assert main(["run", GATHER, "--fast", "--search-order", "random", "--seed", seed]) == 0
        times.add(last_line(capsys.readouterr().out).rsplit(";", 1)[1])
    assert len(times) == 2


def test_a_seed_given_for_a_fixed_search_order_is_said_to_drive_only_the_agents_choices(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["run", GATHER, "--fast", "--say", "Where are you?", "--seed", "7"]) == 0
    err = capsys.readouterr().err
    assert re.search(r'fixed order \(search_order = "(sweep|nearest)"\)', err)
    assert "--search-order random" in err


def test_map_off_a_terminal_says_it_is_drawn_once_at_the_end(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["run", GATHER, "--fast", "--say", "Where are you?", "--map"]) == 0
    got = capsys.readouterr()
    assert "--map draws the world live only on a terminal" in got.err
    assert "@ robot" in got.out and last_line(got.out).startswith("== done: ")


# ---- item 9: builtin scenarios by name


def test_uxo_scenarios_lists_every_builtin_by_name_with_a_line_saying_what_it_shows(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["scenarios"]) == 0
    rows = capsys.readouterr().out.splitlines()
    names = sorted(p.stem for p in SCENARIOS.glob("*.toml"))
    assert [r.split()[0] for r in rows] == names
    shown = dict(r.split(None, 1) for r in rows)
    assert shown["motor-fault"].startswith("Section 6, point 1: a motor needs service")
    assert all(len(what) > 10 and "\n" not in what for what in shown.values())


def test_a_builtin_scenario_runs_by_its_name(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "appendix-a-gather", "--fast", "--say", "Where are you?"]) == 0
    by_name = capsys.readouterr().out
    assert main(["run", GATHER, "--fast", "--say", "Where are you?"]) == 0
    assert by_name == capsys.readouterr().out and "I am in Z2." in by_name


def test_a_name_that_is_neither_a_file_nor_a_builtin_is_refused_naming_the_builtins(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["run", "motor-faults", "--fast"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("motor-faults: error: no such scenario file, nor a builtin")
    assert "motor-fault," in err


def test_the_builtin_scenarios_are_read_as_package_data() -> None:
    found = cli.builtin_scenarios()
    assert set(found) == {p.stem for p in SCENARIOS.glob("*.toml")}
    assert (
        found["stop"]
        == "Section 6, point 4: 'Stop.' in the middle of the task: everything is given up."
    )


def test_the_repl_gives_a_named_scenarios_commands_first_then_reads_the_prompt(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO("Where are you?\n"))
    assert main(["repl", "stop", "--fast"]) == 0
    out = capsys.readouterr().out
    assert out.index(": Clear the field.") < out.index(": Stop.") < out.index(": Where are you?")
    assert last_line(out).startswith("== aborted: ")


def test_the_repl_with_no_scenario_gives_no_command_of_its_own(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO("Where are you?\n"))
    assert main(["repl", "--fast"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(": Where are you?\nI am in Z2.\n") and "Clear the field" not in out


# ---- item 10: the prompt on a terminal


def test_the_terminal_prompt_keeps_a_history_and_completes_the_agents_words() -> None:
    from prompt_toolkit.input import create_pipe_input
    from prompt_toolkit.output import DummyOutput

    words = repl._lexicon_words(Mission(builtin_scenario("appendix-a-gather")))
    assert {"clear", "field", "battery", "Z3", "recharge", "where"} <= set(words)
    with create_pipe_input() as pipe:
        read = repl._terminal_prompt(words, input=pipe, output=DummyOutput())
        pipe.send_text("Where are you?\r")
        assert read() == "Where are you?"
        pipe.send_text("\x1b[A\r")  # the up arrow brings the last line back
        assert read() == "Where are you?"
        pipe.send_text("Go to Z2\x7f3.\r")  # editing: backspace
        assert read() == "Go to Z3."


def test_the_prompts_completion_offers_the_agents_words_a_sentence_beginning_capitalised(
) -> None:
    from prompt_toolkit.completion import CompleteEvent
    from prompt_toolkit.document import Document

    completer = repl.word_completer(["clear", "field", "Z3", "recharge"])

    def offered(text: str) -> list[str]:
        return [c.text for c in completer.get_completions(Document(text), CompleteEvent())]

    assert offered("Cle") == ["Clear"]
    assert offered("Clear the fi") == ["field"]
    assert offered("Go to z") == ["Z3"]
    assert offered("Go to ") == []


def read_until(fd: int, want: str, seen: list[str], timeout: float = 60.0) -> str:
    deadline = time.monotonic() + timeout
    while want not in "".join(seen):
        left = deadline - time.monotonic()
        if left <= 0:
            raise AssertionError(f"no {want!r} in {''.join(seen)!r}")
        ready, _, _ = select.select([fd], [], [], left)
        if ready:
            try:
                seen.append(os.read(fd, 4096).decode("utf-8", "replace"))
            except OSError:
                break
    return "".join(seen)


def wait_for_prompt(fd: int, after: str, seen: list[str], timeout: float = 30.0) -> None:
    """Read until the prompt is drawn again on a line below the line ``after``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        lines = screen_lines("".join(seen))
        at = [i for i, line in enumerate(lines) if line == after]
        if at and any(line.startswith(":") for line in lines[at[-1] + 1:]):
            return
        ready, _, _ = select.select([fd], [], [], 0.1)
        if ready:
            try:
                seen.append(os.read(fd, 4096).decode("utf-8", "replace"))
            except OSError:
                return


ESCAPE = re.compile(r"\x1b\[([0-9;?]*)([A-Za-z])|\x1b[()][A-Z0-9]|\x1b[=>]")


def screen_lines(stream: str) -> list[str]:
    """The lines a terminal shows for ``stream``.

    A small emulator of the cursor moves and erasures prompt_toolkit uses on one line (CR,
    BS, ESC[nC, ESC[nD, ESC[J, ESC[K).
    """
    lines: list[str] = []
    line: list[str] = []
    col = 0
    i = 0
    while i < len(stream):
        m = ESCAPE.match(stream, i)
        if m:
            arg, op = m.group(1), m.group(2)
            n = int(arg) if arg and arg.isdigit() else 1
            if op == "C":
                col += n
            elif op == "D":
                col = max(col - n, 0)
            elif op in ("J", "K") and not (arg or "").startswith("?"):
                del line[col:]
            i = m.end()
            continue
        c = stream[i]
        i += 1
        if c == "\r":
            col = 0
        elif c == "\n":
            lines.append("".join(line).rstrip())
            line, col = [], 0
        elif c == "\b":
            col = max(col - 1, 0)
        elif c >= " ":
            line.extend(" " * (col - len(line) + 1) if col >= len(line) else "")
            line[col] = c
            col += 1
    lines.append("".join(line).rstrip())
    return lines


# Slow: a uxo process at the live prompt on a pseudo-terminal, waiting for the world.
@pytest.mark.slow
def test_on_a_terminal_the_agents_reports_are_printed_above_the_prompt() -> None:
    import pty

    pid, fd = pty.fork()
    if pid == 0:  # the child: the prompt on the terminal (which answers no cursor request)
        os.environ.update(TERM="xterm", PROMPT_TOOLKIT_NO_CPR="1")
        os.execv(sys.executable, [sys.executable, "-m", "uxo", "repl", "--speed", "200"])
    seen: list[str] = []
    try:
        read_until(fd, '"quit" or Ctrl-D to leave.', seen)
        time.sleep(1.0)
        os.write(fd, b"Go to Z3.\r")
        read_until(fd, "I am in Z3.", seen)
        wait_for_prompt(fd, "I am in Z3.", seen)  # typed before it is drawn, quit has no ": "
        os.write(fd, b"quit\r")
        text = read_until(fd, "== done: ", seen)
    finally:
        try:
            os.waitpid(pid, 0)
        except ChildProcessError:  # pragma: no cover
            pass
        os.close(fd)
    lines = screen_lines(text)
    at = lines.index("I am going to Z3.")  # on a line of its own: no prompt in front of it
    assert lines[at - 1] == ": Go to Z3."
    assert lines[at + 1:at + 5] == [
        "**The robot is going to WORLD:Z3.**",
        "**The robot is in WORLD:Z3 at the point: (32.00, -20.00).**",
        "I went to Z3.", "I am in Z3."]
    assert lines[at + 5] == ": quit"  # the prompt, below what was printed
    assert "WARNING" not in text


def test_off_a_terminal_the_plain_prompt_is_used(monkeypatch: pytest.MonkeyPatch) -> None:
    called: list[object] = []
    monkeypatch.setattr(repl, "_terminal_prompt", lambda *a, **k: called.append(a))
    monkeypatch.setattr(sys, "stdin", io.StringIO("Where are you?\n"))
    assert main(["repl", "--fast"]) == 0
    assert called == []


def test_the_uxo_command_help_names_every_command_and_check(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for command in ("uxo demo", "uxo run SCENARIO", "uxo repl", "uxo scenarios", "--check"):
        assert command in out
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    out = capsys.readouterr().out
    assert "--check" in out and "name of a builtin" in out and "--search-order" in out


# Slow: a uxo process of its own, loading the agent, runs a whole mission.
@pytest.mark.slow
def test_the_uxo_command_runs_as_a_process_and_ends_with_the_summary() -> None:
    done = subprocess.run([sys.executable, "-m", "uxo", "run", "stop", "--fast", "--check"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 3, done.stderr
    assert last_line(done.stdout).startswith("== aborted: ")
