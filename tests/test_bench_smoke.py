"""The benchmarks run (at tiny sizes) and measure what they say; no timing is asserted.

The peers (py-trees, agentspeak, pyDatalog, matplotlib: ``pip install -e '.[bench]'``) are
not needed by the tests: what needs one is skipped when it is not installed.
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # bench/ is not an installed package
    sys.path.insert(0, str(ROOT))

from bench import acting, latency, missions, ours, peers, report  # noqa: E402
from uxo.world import builtin_scenario  # noqa: E402


@pytest.mark.parametrize("how", ["recursive", "sniterate"])
def test_our_counting_agent_counts_to_n(how: str) -> None:
    r = ours.count(30, how)
    assert r["goals"] == 31 and r["cpu"] >= 0 and r["setup"] >= 0


def test_deep_runs_a_count_too_deep_for_the_default_stack_and_returns_its_value() -> None:
    limit = sys.getrecursionlimit()
    assert ours.deep(ours.count, 1_500, "sniterate")["goals"] == 1_501
    assert sys.getrecursionlimit() == limit


def test_deep_reraises_in_the_callers_thread() -> None:
    def boom() -> None:
        raise ValueError("inside")

    with pytest.raises(ValueError, match="inside"):
        ours.deep(boom)


def test_our_rules_and_facts_workload_finds_every_grandparent() -> None:
    r = ours.facts(200, queries=10)
    assert r["answers"] == peers.grandparents(200) > 0
    assert set(r) >= {"load", "ground", "all", "forward"}


def test_the_tree_of_facts_is_binary() -> None:
    assert peers.tree_edges(6) == [(0, 1), (0, 2), (1, 3), (1, 4), (2, 5), (2, 6)]
    assert peers.grandparents(6) == 4


@pytest.mark.parametrize("name", sorted(missions.APPENDIX_A))
def test_the_scripted_controller_does_the_appendix_a_missions(name: str) -> None:
    r = missions.scripted_mission(builtin_scenario(name), missions.APPENDIX_A[name])
    assert r["uxo"]["in_field"] == 0 and r["uxo"]["held"] == 0
    if missions.APPENDIX_A[name] == "blowup":
        assert r["uxo"]["destroyed"] == r["uxo"]["total"]


def test_the_agent_and_the_scripted_controller_clear_the_same_field() -> None:
    field = missions.field(12)
    a = missions.agent_mission(field, "gather")
    b = missions.scripted_mission(field, "gather")
    assert a["uxo"] == b["uxo"]
    assert a["whole"] >= a["run"] and a["decisions"] >= 0


def test_the_latency_benchmark_times_each_battery_low_that_stops_a_search() -> None:
    r = latency.interrupts(100, 1)
    assert len(r["latencies"]) >= 3 and all(0 < t < 1 for t in r["latencies"])
    m = latency.measure(1, 100)
    assert m["n"] == len(r["latencies"]) and m["p50"] <= m["p99"] <= m["max"]
    assert latency.percentile([3.0, 1.0, 2.0], 50) == 2.0
    assert latency.percentile([float(i) for i in range(1, 101)], 99) == 99.0


def test_a_battery_low_stops_the_search_in_fewer_calls_than_before_issue_17() -> None:
    # Python calls from the percept to the stop of Search: 1,755 each on main before this
    # round's executive work (a decision made again, stops asked first), 1,450 after.
    counts = latency.calls(300, 1)
    assert len(counts) >= 5
    assert statistics.median(counts) < 1_600, counts


def test_py_trees_plays_the_same_timeline_as_our_executive() -> None:
    pytest.importorskip("py_trees")
    ours_ = acting.preempt_and_resume(8)
    bt = peers.pytrees_preempt(8, resume=True, every_second=False)
    assert (bt["tasks"], bt["stops"]) == (ours_["tasks"], ours_["stops"]) == (2, 8)
    assert peers.pytrees_preempt(8, resume=True, every_second=True)["tasks"] == 2
    assert peers.pytrees_preempt(8, resume=False)["tasks"] == 0  # restarting never completes
    assert peers.pytrees_selector_tick(5, ticks=3) > 0


def test_agentspeak_counts() -> None:
    pytest.importorskip("agentspeak")
    assert peers.agentspeak_count(50)["goals"] == 51


def test_pydatalog_runs_the_chain_and_the_facts() -> None:
    pytest.importorskip("pyDatalog")
    assert peers.datalog_chain(10, repeat=1) >= 0
    assert peers.datalog_facts(200, queries=10)["answers"] == peers.grandparents(200)


# Slow: runs every benchmark of the quick report.
@pytest.mark.slow
def test_the_report_prints_the_ratios_and_writes_its_figures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    res = report.run(report.QUICK, out=tmp_path)
    out = capsys.readouterr().out
    assert "Summary" in out and "whole agent" in out
    assert any(r.workload == "counting" for r in res.ratios)
    data = json.loads((tmp_path / "benchmarks.json").read_text(encoding="utf-8"))
    assert data["series"] and "ratios" in data
    assert "machine: a fixed loop took" in out and data["figures"]["calibration"]["spread"] >= 1
    if peers.available("matplotlib"):
        assert (tmp_path / "benchmarks.png").stat().st_size > 0
    for dist, module in peers.PEERS.items():
        assert (dist in res.missing) == (not peers.available(module))


# Slow: runs every benchmark of the quick report.
@pytest.mark.slow
def test_the_report_skips_the_peers_that_are_not_installed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    absent = {*peers.PEERS.values(), "matplotlib"}
    real = peers.available
    monkeypatch.setattr(peers, "available", lambda module: module not in absent and real(module))
    res = report.run(report.QUICK, out=tmp_path)
    out = capsys.readouterr().out
    assert sorted(res.missing) == sorted(peers.PEERS)
    assert "not installed" in out and not (tmp_path / "benchmarks.png").exists()
    assert all(r.peer_name == "scripted" or r.ratio is None or r.workload in (
        "start-up", "English", "interrupt latency") for r in res.ratios)  # rows against a goal


def test_a_battery_low_in_a_situation_seen_before_stops_the_search_without_inferring_again(
) -> None:
    # The priority question and recharging's precondition, asked again in the field, replay
    # what their inference did there before (sneps.replay): 1,410-1,422 calls on main before
    # it, 950-980 with it.
    counts = latency.calls(300, 1)
    assert statistics.median(counts) < 1_150, counts


def test_the_first_battery_low_of_a_field_costs_about_what_a_later_one_does() -> None:
    # The first interrupt's questions are foreseen in a shadow between events
    # (sneps.shadow) and replayed: on main before it, 1,792 calls against 871-913 later.
    counts = latency.calls(300, 2)
    assert counts[0] < 1.4 * statistics.median(counts[1:]), counts
    assert statistics.median(counts[1:]) < 850, counts
