"""Knowledge added to the agent's own with ``uxo run --kb``, as a user writes it.

New priorities, policies, aborts and mistakes, on the shipped scenarios.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

import pytest

from uxo.cli import main

from conftest import in_process

SCENARIOS = Path(__file__).parent.parent / "src" / "uxo" / "scenarios"

Events = list[dict[str, Any]]


def uxo_run(
    tmp_path: Path, scenario: str | Path, kb: str
) -> tuple[subprocess.CompletedProcess[str], Events]:
    """``uxo run SCENARIO --kb FILE --fast --events FILE`` with ``kb`` as the file.

    The command runs in this process (:func:`conftest.in_process`).
    """
    kb_file = tmp_path / "extra.snepslog"
    kb_file.write_text(kb, encoding="utf-8")
    events = tmp_path / "events.jsonl"
    path = scenario if isinstance(scenario, Path) else SCENARIOS / f"{scenario}.toml"
    out = in_process(
        main, "run", str(path), "--kb", str(kb_file), "--fast", "--events", str(events)
    )
    records = [json.loads(x) for x in events.read_text().splitlines()] if events.exists() else []
    return out, records


def body_acts(events: Events) -> list[tuple[str, str]]:
    """(phase, act) of every act record, in order."""
    return [(e["phase"], e["act"]) for e in events if e["type"] == "act"]


def battery_low_in_the_first_search(tmp_path: Path) -> Path:
    """Appendix A's map, with the battery going low 50 s in, while the robot searches."""
    text = (SCENARIOS / "appendix-a-gather.toml").read_text(encoding="utf-8")
    text = text.replace('on = "end:Goto(Z4)"\nnth = 2', "at = 50.0")
    path = tmp_path / "low-in-search.toml"
    path.write_text(text, encoding="utf-8")
    return path


# Slow: a uxo process running a whole mission.
@pytest.mark.slow
def test_an_abandoned_search_under_way_is_given_up_for_good_and_the_run_is_aborted(
    tmp_path: Path,
) -> None:
    out, events = uxo_run(tmp_path, battery_low_in_the_first_search(tmp_path),
                          "Battery-low => Holds(abandon(Search), NOW).\n")
    assert out.returncode == 0, out.stderr
    acts = body_acts(events)
    assert ("abort", "Search") in acts
    after = acts[acts.index(("abort", "Search")):]
    assert ("start", "Search") not in after  # not resumed once the battery is full again
    assert ("end", "Recharge-battery") in after
    assert events[-1]["type"] == "end" and events[-1]["status"] == "aborted"


# Slow: a uxo process running a whole Appendix A mission.
@pytest.mark.slow
def test_a_search_cycle_scheduled_while_searching_is_to_be_given_up_is_given_up_not_resumed(
    tmp_path: Path,
) -> None:
    # Appendix A: the battery goes low in the drop-off zone; dropping comes first, and the
    # cycle that starts again once the robot is empty-handed would search: it is given up,
    # not put off until after the recharge.
    out, events = uxo_run(
        tmp_path, "appendix-a-gather", "Battery-low => Holds(abandon(Search), NOW).\n"
    )
    assert out.returncode == 0, out.stderr
    acts = body_acts(events)
    low = next(
        i for i, e in enumerate(events) if e["type"] == "percept" and e["percept"] == "battery-low"
    )
    later = [(e["phase"], e["act"]) for e in events[low:] if e["type"] == "act"]
    assert ("end", "Drop") in later and ("end", "Recharge-battery") in later
    assert not any(a == "Search" for p, a in later if p == "start")
    assert any(p == "abort" and "Search" in a for p, a in later)
    assert acts.count(("start", "Search")) == 2  # the two searches before the battery went low
    assert events[-1]["status"] == "aborted"


def test_added_knowledge_naming_an_act_nothing_can_perform_is_refused_with_its_line_and_exit_2(
    tmp_path: Path,
) -> None:
    out, events = uxo_run(tmp_path, "appendix-a-gather", "; mine\nwheneverdo(Near(UXO), Dance).\n")
    assert out.returncode == 2 and events == []
    assert out.stderr.startswith(
        f"{tmp_path / 'extra.snepslog'}:2:1: error: Dance cannot be performed"
    )
    assert "Traceback" not in out.stderr


def test_added_knowledge_telling_a_priority_against_the_agents_own_is_refused_as_a_cycle(
    tmp_path: Path,
) -> None:
    out, _ = uxo_run(
        tmp_path, "appendix-a-gather", "Holds(p-higher(Search, Recharge-battery), NOW).\n"
    )
    assert out.returncode == 2
    assert "error: a priority cycle: Search is higher than Recharge-battery" in out.stderr


# Slow: a uxo process running a whole Appendix A mission.
@pytest.mark.slow
def test_added_knowledge_that_plans_a_new_act_it_names_runs(tmp_path: Path) -> None:
    kb = 'wheneverdo(Near(UXO), Dance).\nActPlan(Dance, say("I am dancing.")).\n'
    out, events = uxo_run(tmp_path, "appendix-a-gather", kb)
    assert out.returncode == 0, out.stderr
    said = [e["text"] for e in events if e["type"] == "say"]
    assert said.count("I am dancing.") == 2  # once for each of the two UXOs found
