"""``sneps run FILE --acts MODULE.py`` with a body.

Durative acts, modalities and an interrupt in simulated time, with no agent written in
Python (examples/acts/errand.*).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from sneps.cli import main
from sneps.errors import SnepsError
from sneps.session import Record, Session
from sneps.simbody import Act, ActProcess, SimBody
from sneps.simrun import load_acts_module, simulate

ROOT = Path(__file__).parent.parent
ERRAND = ROOT / "examples/acts/errand.snepslog"
ACTS = ROOT / "examples/acts/errand_acts.py"


def run_errand(text: str | None = None, tmp_path: Path | None = None) -> list[dict[str, Any]]:
    """The JSON records of the errand file (or of ``text``) run on the errand body."""
    path = ERRAND
    if text is not None:
        assert tmp_path is not None
        path = tmp_path / "errand.snepslog"
        path.write_text(text)
    out = subprocess.run(
        [sys.executable, "-m", "sneps", "run", str(path), "--acts", str(ACTS), "--jsonl"],
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    ).stdout
    return [json.loads(line) for line in out.splitlines()]


def world(records: list[dict[str, Any]]) -> list[tuple[float, str]]:
    return [(r["t"], r["text"].partition(": ")[2]) for r in records if r["type"] == "world"]


def test_the_errand_runs_as_its_golden_transcript_says() -> None:
    out = subprocess.run([sys.executable, "-m", "sneps", "run", str(ERRAND), "--acts", str(ACTS)],
                         capture_output=True, text=True, timeout=60, check=True)
    assert out.stdout + out.stderr == (ROOT / "tests/golden/errand.txt").read_text()


def test_the_battery_low_mid_walk_stops_the_walk_for_the_charge_which_resumes_after() -> None:
    said = world(run_errand())
    assert (3.0, "Walk(kitchen) is stopped, at 3 m") in said
    assert (3.0, "charging from 30%") in said
    assert (7.0, "walking to the kitchen (3 m -> 4 m, battery 100%)") in said  # from where it stood
    assert said[-1] == (13.0, "in the office")


def test_two_modalities_act_at_once_and_a_stopped_durative_act_keeps_its_progress() -> None:
    said = world(run_errand())
    assert said[:2] == [(0.0, "humming"), (0.0, "walking to the kitchen (0 m -> 4 m, battery 60%)")]
    assert (9.0, "done humming") in said  # 3 s hummed before the stop, 2 s after it


def test_without_the_priority_the_charge_waits_for_the_legs(tmp_path: Path) -> None:
    text = "\n".join(
        line for line in ERRAND.read_text().splitlines() if not line.startswith("Holds(")
    )
    said = world(run_errand(text, tmp_path))
    assert not any("stopped" in s for _, s in said)
    assert (4.0, "in the kitchen") in said and (4.0, "charging from 20%") in said


def test_the_files_commands_go_on_after_the_world_is_quiet() -> None:
    records = run_errand()
    assert [r["text"] for r in records if r["type"] == "say"] == ["Errand done."]
    assert records[-1] == {
        "type": "answer",
        "line": 16,
        "query": "In(?r)?",
        "answers": ["In(office)"],
    }


# ---------------------------------------------------------------- the mechanism


class Clock(SimBody):
    acts = {"Tick": Act("hand")}

    def do_tick(self, act: Any) -> ActProcess:
        yield self.env.timeout(10.0)
        self.world("tick")


def session(text: str, limit: float = 1000.0) -> list[Record]:
    records: list[Record] = []
    s = Session(records.append)
    simulate(s, Clock, limit=limit)
    s.run_text(text, "k.snepslog")
    return records


def test_a_loop_over_simulated_time_is_no_idle_loop_and_is_cut_at_the_time_limit() -> None:
    records = session("ActPlan(Forever, snsequence(Tick, Forever)).\nperform Forever\n", limit=35.0)
    assert [r.extra["t"] for r in records if r.type == "world"] == [10.0, 20.0, 30.0]
    warnings = [r.message or "" for r in records if r.type == "warning"]
    assert len(warnings) == 1 and warnings[0].startswith("the world was cut short at 35 s")


def test_each_command_runs_at_the_time_the_previous_one_left_the_world() -> None:
    records = session("perform Tick\nperform Tick\n")
    assert [(r.line, r.extra["t"]) for r in records if r.type == "world"] == [(1, 10.0), (2, 20.0)]


def test_an_acts_module_may_give_a_body_and_no_acts(tmp_path: Path) -> None:
    f = tmp_path / "only_body.py"
    f.write_text("from sneps.simbody import SimBody\nclass B(SimBody):\n    pass\nBODY = B\n")
    loaded = load_acts_module(str(f))
    assert loaded.acts == {} and loaded.body is not None


def test_an_acts_module_with_neither_acts_nor_a_body_is_refused(tmp_path: Path) -> None:
    f = tmp_path / "empty.py"
    f.write_text("X = 1\n")
    with pytest.raises(
        SnepsError, match="must define ACTS \\(a dict of name to function\\) or BODY"
    ):
        load_acts_module(str(f))


def test_a_body_that_is_not_a_simbody_is_refused_with_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    f = tmp_path / "bad_body.py"
    f.write_text("BODY = lambda env: object()\n")
    k = tmp_path / "k.snepslog"
    k.write_text("Lit.\n")
    assert main(["run", str(k), "--acts", str(f)]) == 2
    assert "BODY did not make a SimBody" in capsys.readouterr().err


def test_a_bodys_world_line_is_in_an_agents_transcript_between_asterisks() -> None:
    import io

    import simpy

    from sneps.agent import Agent, transcript
    from sneps.english import Lexicon

    out = io.StringIO()
    agent = Agent(
        [], Lexicon.loads("[questions]\n"), Clock(simpy.Environment()), line=transcript(out)
    )
    agent.perform("Tick")
    assert agent.run_until_quiet()
    assert "**tick**" in out.getvalue().splitlines()
