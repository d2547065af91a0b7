"""The ``uxo`` process's start-up: what a run imports, and what it reads only once."""

from __future__ import annotations

import argparse
import gc
import io
import subprocess
import sys
import tomllib
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
from rich.console import Console
from rich.markup import escape

import sneps.knowledge
import sneps.snepslog
import uxo.scenario
from uxo.cli import Transcript, _parser
from uxo.mission import Mission, agent_knowledge
from uxo.world import builtin_scenario, parse_scenario


def test_a_run_off_a_terminal_imports_neither_rich_console_nor_the_sweep(
    demo_modules: tuple[str, frozenset[str]],
) -> None:
    out, loaded = demo_modules
    assert "I am in Z1." in out
    unwanted = ("rich.console", "uxo.sweep.command", "multiprocessing", "statistics", "difflib")
    assert not loaded.intersection(unwanted)


LINES = ["I am going to Z1.", "The robot is going to WORLD:Z1.",
         "(WORLD::ORANGE 204.0638 22.035358)", "a [bold]tag[/] and [link]", "ends in \\",
         "\\[not a tag]", "a :smile: and :thumbs_up-emoji:", "\u4e2d\u6587 \U0001F600 caf\u00e9",
         "  spaces around  ", "x" * 300, "\x1b[2J cleared?", ""]


def _by_rich(kind: str, text: str) -> str:
    """What rich's console prints of the line (as the transcript printed every line before)."""
    from sneps.agent import voiced
    from uxo.world.errors import printable

    out = io.StringIO()
    Console(file=out, highlight=False, soft_wrap=True).print(
        escape(printable(voiced(kind, text))))
    return out.getvalue()


@pytest.mark.parametrize("text", LINES)
@pytest.mark.parametrize("kind", ["agent", "world", "input"])
def test_the_transcript_off_a_terminal_prints_each_line_as_rich_does(kind: str,
                                                                      text: str) -> None:
    out = io.StringIO()
    transcript = Transcript(out)
    transcript(kind, text)
    assert out.getvalue() == _by_rich(kind, text)


def test_a_plain_line_off_a_terminal_is_written_without_making_a_console() -> None:
    out = io.StringIO()
    transcript = Transcript(out)
    transcript("agent", "I am in Z1.")
    assert transcript._console is None
    transcript("agent", "a :smile:")  # an emoji's code: rich's to print
    assert transcript._console is not None
    transcript("agent", "I am in Z2.")  # once made, every line goes through it
    assert out.getvalue() == "I am in Z1.\na \U0001F604\nI am in Z2.\n"


@pytest.fixture
def parses(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[tuple[str, str]]]:
    """Every SNePSLOG text parsed, with its file name; nothing parsed before remembered."""
    seen: list[tuple[str, str]] = []
    real = sneps.snepslog.parse

    def counted(text: str, *args: Any, **kwargs: Any) -> Any:
        seen.append((text, kwargs.get("file", args[0] if args else "")))
        return real(text, *args, **kwargs)

    monkeypatch.setattr(sneps.snepslog, "parse", counted)
    monkeypatch.setattr(sneps.knowledge, "parse", counted)
    sneps.knowledge.parsed.cache_clear()
    uxo.scenario._placing_acts.cache_clear()
    yield seen
    sneps.knowledge.parsed.cache_clear()
    uxo.scenario._placing_acts.cache_clear()


def test_the_agents_knowledge_is_parsed_once_for_the_warnings_and_the_mission(
        parses: list[tuple[str, str]]) -> None:
    sc = builtin_scenario("appendix-a-gather")
    assert sc.warnings() == []  # which understand "Clear the field." and read the plans
    Mission(sc, line=lambda kind, text: None)
    assert [f for t, f in parses if t == agent_knowledge()] == ["agent.snepslog"]


KNOWLEDGE_SCENARIO = '''
name = "told"
commands = ["Clear the field."]
knowledge = "ActPlan(Wave, Talk-to(Bill))."
[robot]
start = [0.0, 0.0]
[[zones]]
name = "F"
role = "field"
area = [0.0, 0.0, 10.0, 10.0]
[[faults]]
kind = "motor-fault"
on = "start:Talk-to(Bill)"
'''


def test_a_scenarios_knowledge_is_parsed_once_for_its_checks_warnings_and_mission(
        parses: list[tuple[str, str]]) -> None:
    sc = parse_scenario(KNOWLEDGE_SCENARIO, file="told.toml")
    sc.warnings()
    Mission(replace(sc), line=lambda kind, text: None)
    assert [f for t, f in parses if t == sc.knowledge] == ["told.toml (knowledge)"]


@pytest.mark.parametrize("command", ["uxo", "sneps"])
def test_a_command_imports_its_modules_frozen_and_runs_with_the_collector_on(
        command: str) -> None:
    code = (
        "import gc, importlib, sys\n"
        f"sys.argv = ['{command}', '--help']\n"
        f"entry = importlib.import_module('{command}.__main__')\n"
        "try:\n"
        "    entry.main()\n"
        "except SystemExit:\n"
        "    pass\n"
        f"sys.stderr.write(repr((gc.isenabled(), '{command}.cli' in sys.modules, "
        "gc.get_freeze_count() > 10000)))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, check=True)
    assert "usage:" in done.stdout
    assert done.stderr.endswith("(True, True, True)"), done.stderr


def test_the_console_scripts_start_through_that_entry() -> None:
    root = Path(__file__).resolve().parents[1]
    scripts = tomllib.loads((root / "pyproject.toml").read_text("utf-8"))["project"]["scripts"]
    assert scripts == {"sneps": "sneps.__main__:main", "uxo": "uxo.__main__:main"}


def _commands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def test_the_command_line_of_a_run_holds_the_options_of_its_command_only() -> None:
    argv = ["demo", "gather", "--fast"]
    lean, whole = _parser(argv), _parser()
    assert lean.format_help() == whole.format_help()
    assert _commands(lean)["demo"].format_help() == _commands(whole)["demo"].format_help()
    assert lean.parse_args(argv) == whole.parse_args(argv)
    assert all(len(q._actions) == 1 for name, q in _commands(lean).items()
               if name in ("run", "repl", "sweep")), "only their -h"


def test_a_run_is_set_up_with_the_collector_off_and_runs_with_it_on() -> None:
    code = (
        "import gc, sys\n"
        "sys.argv = ['uxo', 'demo', 'gather', '--fast']\n"
        "import uxo.__main__ as entry\n"
        "from uxo.mission import Mission\n"
        "seen = []\n"
        "made, ran = Mission.__init__, Mission.run\n"
        "def init(self, *a, **k):\n"
        "    seen.append(('set-up', gc.isenabled()))\n"
        "    made(self, *a, **k)\n"
        "def run(self, *a, **k):\n"
        "    seen.append(('run', gc.isenabled()))\n"
        "    return ran(self, *a, **k)\n"
        "Mission.__init__, Mission.run = init, run\n"
        "code = entry.main()\n"
        "sys.stderr.write(repr((code, seen, gc.isenabled())))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, check=True)
    assert "I am in Z1." in done.stdout
    assert done.stderr.endswith("(0, [('set-up', False), ('run', True)], True)"), done.stderr


def test_a_run_called_in_a_process_leaves_the_collector_as_it_finds_it() -> None:
    from uxo.cli import main

    out = io.StringIO()
    saved = sys.stdout
    sys.stdout = out
    try:
        assert main(["demo", "gather", "--fast"]) == 0
    finally:
        sys.stdout = saved
    assert gc.isenabled()
    assert "I am in Z1." in out.getvalue()


def test_sneps_run_parses_its_files_with_the_collector_off_and_runs_them_with_it_on() -> None:
    root = Path(__file__).resolve().parents[1]
    code = (
        "import gc, sys\n"
        f"sys.argv = ['sneps', 'run', {str(root / 'examples' / 'socrates.snepslog')!r}]\n"
        "import sneps.__main__ as entry\n"
        "from sneps.session import Session\n"
        "seen = []\n"
        "parse, run = Session.parse, Session.run\n"
        "def parsed(self, *a, **k):\n"
        "    seen.append(('parse', gc.isenabled()))\n"
        "    return parse(self, *a, **k)\n"
        "def ran(self, *a, **k):\n"
        "    seen.append(('run', gc.isenabled()))\n"
        "    return run(self, *a, **k)\n"
        "Session.parse, Session.run = parsed, ran\n"
        "code = entry.main()\n"
        "sys.stderr.write(repr((code, seen, gc.isenabled())))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, check=True)
    assert done.stdout
    assert done.stderr.endswith("(0, [('parse', False), ('run', True)], True)"), done.stderr
