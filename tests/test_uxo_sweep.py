"""``uxo sweep``: worlds drawn from a spec, run locally or on Ray, results, resume, A/B."""

from __future__ import annotations

import hashlib
import json
import random
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from uxo.cli import main
from uxo.scenario import load_scenario
from uxo.sweep import command as sweep_command
from uxo.sweep.report import summarize, surprising
from uxo.sweep.runner import Job
from uxo.sweep.spec import Draw, SpecError, parse_spec
from uxo.sweep.stats import mcnemar, paired_difference, wilson
from uxo.sweep.worlds import generate_world

# Small worlds, a fault or none: a run takes some 50 ms once the agent is warm.
SMALL = """\
[world]
size = [150.0, 200.0]
objects = [1, 3]
[faults]
count = [0, 1]
"""

# A battery far too small for the field: every run goes flat.
FLAT = """\
commands = ["Clear the field."]
[world]
layout = "south"
size = [300.0, 350.0]
objects = [2, 3]
uxo_fraction = 1.0
[robot]
battery = 40.0
battery_low = 1.0
drain_per_metre = 0.1
[faults]
count = 0
"""

# A priority the agent knows already: with it, B says nothing new, and A and B must agree
# on every world.
SAME = "Holds(p-higher(Recharge-battery, Search), NOW).\n"


def sweep(tmp: Path, *args: str, spec: str = SMALL, out: str = "out") -> tuple[int, Path]:
    spec_file = tmp / "spec.toml"
    spec_file.write_text(spec, encoding="utf-8")
    status = main(["sweep", "--spec", str(spec_file), "--out", str(tmp / out), "--no-plot",
                   *args])
    return status, tmp / out


def records(out: Path) -> dict[str, dict[str, Any]]:
    rows = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    return {r["key"]: r for r in rows}


def same_but_cpu(a: dict[str, dict[str, Any]], b: dict[str, dict[str, Any]]) -> None:
    assert a.keys() == b.keys()
    for key in a:
        assert {k: v for k, v in a[key].items() if k != "cpu"} == \
            {k: v for k, v in b[key].items() if k != "cpu"}, key


# ------------------------------------------------------------------ the spec


def test_a_range_draws_within_its_ends_and_a_choice_among_its_values() -> None:
    spec = parse_spec('[world]\nobjects = [2, 4]\nsize = [150, 160.5]\n'
                      'layout = ["south", "corners"]\n[robot]\ncharges = {choice = [1, 5]}\n')
    rng = random.Random(3)
    objects = {spec.world["objects"].draw(rng) for _ in range(200)}
    assert objects == {2, 3, 4}
    sizes = [spec.world["size"].draw(rng) for _ in range(200)]
    assert all(150.0 <= s <= 160.5 for s in sizes) and len(set(sizes)) > 100
    assert {spec.world["layout"].draw(rng) for _ in range(50)} == {"south", "corners"}
    assert {spec.robot["charges"].draw(rng) for _ in range(50)} == {1, 5}
    assert spec.robot["speed"] == Draw("range", (1.8, 3.0))  # the default spec's


@pytest.mark.parametrize(("text", "line", "message"), [
    ("[world]\nobjets = [1, 2]\n", 2, "unknown key 'objets' in [world]; did you mean 'objects'?"),
    ("[world]\nobjects = [5, 2]\n", 2, "the range [5, 2] goes down"),
    ("[faults]\nkinds = [\"battery-low\", \"meteor\"]\n", 2, "'meteor' is none of"),
    ("[faults]\nacts = [\"Goto\"]\n", 2, "must be \"start:ACT\" or \"end:ACT\""),
    ("\n[robot]\nspeed = \"fast\"\n", 3, "robot.speed must be a number"),
    ("worlds = 0\n", 1, "worlds must be an integer from 1"),
    ("commands = [\"@x Clear the field.\"]\n", 1, "after '@' comes the time"),
    ("[world\n", 1, "not valid TOML"),
])
def test_a_bad_spec_is_refused_at_its_line(text: str, line: int, message: str) -> None:
    with pytest.raises(SpecError) as err:
        parse_spec(text, file="s.toml")
    assert err.value.line == line and message in err.value.message


def test_uxo_sweep_with_a_bad_spec_says_where_and_exits_2(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, out = sweep(tmp_path, spec="[robot]\nbatery = 5.0\n")
    assert status == 2
    err = capsys.readouterr().err
    assert f"{tmp_path / 'spec.toml'}:2:1: error: unknown key 'batery'" in err
    assert "Traceback" not in err and not out.exists()


def test_a_drawn_world_that_is_no_valid_scenario_is_refused_as_the_specs_error(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, _ = sweep(tmp_path, "--worlds", "1", spec="[robot]\nbattery = 10.0\n"
                                                      "battery_low = 20.0\n")
    assert status == 2
    assert "world #0 drawn from this spec" in capsys.readouterr().err


# ------------------------------------------------------------------ the worlds


def test_a_drawn_world_is_the_scenario_that_uxo_run_reads_from_its_file(tmp_path: Path) -> None:
    spec = parse_spec(SMALL.replace("count = [0, 1]", "count = [1, 3]"))
    for i in range(12):
        w = generate_world(spec, 7, i)
        path = tmp_path / f"{w.meta['name']}.toml"
        path.write_text(w.toml, encoding="utf-8")
        assert load_scenario(path) == w.scenario
        fields = [z for z in w.scenario.zones if z.role == "field"]
        assert all(any(z.contains(o.at) for z in fields) for o in w.scenario.objects)


def test_the_same_seed_draws_the_same_worlds_and_another_seed_others() -> None:
    spec = parse_spec(SMALL)
    assert [generate_world(spec, 1, i).toml for i in range(5)] == \
        [generate_world(spec, 1, i).toml for i in range(5)]
    assert generate_world(spec, 1, 0).toml != generate_world(spec, 2, 0).toml
    # world i does not depend on how many are drawn, nor on which were drawn before
    assert generate_world(spec, 1, 4).toml == next(generate_world(spec, 1, i) for i in (4, 3)).toml


def test_every_layout_and_fault_kind_of_the_default_spec_is_drawn_and_valid() -> None:
    spec = parse_spec("")
    worlds = [generate_world(spec, 5, i) for i in range(80)]
    assert {w.meta["layout"] for w in worlds} == {"south", "north-recharge", "two-fields",
                                                  "corners"}
    kinds = {k for w in worlds for k in w.meta["fault_kinds"]}
    assert kinds == {"battery-low", "false-battery-low", "motor-fault", "obstacle", "dud-charge"}
    assert any(f.kind == "motor-repair" for w in worlds for f in w.scenario.faults)
    assert any(f.on is not None for w in worlds for f in w.scenario.faults)


# ------------------------------------------------------------------ statistics


def test_the_wilson_interval_and_the_mcnemar_test_give_the_textbook_figures() -> None:
    lo, hi = wilson(8, 10)
    assert round(lo, 4) == 0.4902 and round(hi, 4) == 0.9433
    assert wilson(0, 0) == (0.0, 1.0)
    lo, hi = wilson(20, 20)
    assert hi == 1.0 and round(lo, 4) == 0.8389
    assert mcnemar(0, 10) == pytest.approx(2 / 1024)
    assert mcnemar(5, 5) == 1.0 and mcnemar(0, 0) == 1.0
    d, low, high = paired_difference(0, 10, 20)
    assert d == 0.5 and low < 0.5 < high


def test_an_ab_summary_pairs_the_worlds_and_tests_the_difference() -> None:
    def run(world: int, arm: str, verdict: str) -> dict[str, Any]:
        return {"key": f"{world}:{arm}", "world": world, "arm": arm, "verdict": verdict,
                "fault_kinds": [], "objects": 3, "size": 150.0, "mission": "m",
                "layout": "south", "scenario_warnings": 0, "reason": "r"}

    rows = [run(w, "a", "ok") for w in range(12)]
    rows += [run(w, "b", "fail" if w < 10 else "ok") for w in range(12)]
    s = summarize(rows, ["a", "b"])
    assert s["overall"]["a"]["rate"] == 1.0 and s["overall"]["b"]["succeeded"] == 2
    ab = s["ab"]["overall"]
    assert (ab["worlds"], ab["only_a"], ab["only_b"]) == (12, 10, 0)
    assert ab["p"] == pytest.approx(2 / 1024) and ab["difference"] == pytest.approx(-10 / 12)
    assert s["ab"]["fault kind"]["none"]["p"] == ab["p"]


def test_a_run_much_slower_than_its_peers_or_that_warned_is_surprising() -> None:
    def run(world: int, sim: float, objects: int = 2, warnings: int = 0) -> dict[str, Any]:
        return {"key": f"{world}:agent", "world": world, "arm": "agent", "verdict": "ok",
                "sim_time": sim, "objects": objects, "mission": "m", "warnings": warnings,
                "first_warning": "w" if warnings else ""}

    rows = [run(w, 100.0 + w) for w in range(12)]
    rows += [run(12, 500.0), run(13, 390.0), run(14, 100.0, warnings=1),
             run(15, 5000.0, objects=40)]  # no peers of 40 objects to compare with
    odd = surprising(rows, ["agent"])
    assert sorted(odd) == ["12:agent", "14:agent"]
    assert "slowly" in odd["12:agent"] and "warned" in odd["14:agent"]


# ------------------------------------------------------------------ whole sweeps


def test_a_small_local_sweep_writes_results_summary_and_reproducers(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, out = sweep(tmp_path, "--worlds", "5", "--seed", "3")
    assert status == 0
    rows = records(out)
    assert sorted(rows) == [f"{i}:agent" for i in range(5)]
    for r in rows.values():
        assert r["verdict"] in ("ok", "expected", "fail", "error")
        assert r["uxo_total"] == r["uxo"] and r["sim_time"] > 0 and r["acts"] > 0
        assert len(r["log_sha256"]) == 64
    csv = (out / "results.csv").read_text().splitlines()
    assert csv[0].startswith("world,arm,name,seed,verdict") and len(csv) == 6
    assert "## Success rate" in (out / "summary.md").read_text()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["overall"]["agent"]["runs"] == 5
    assert json.loads((out / "sweep.json").read_text())["seed"] == 3
    printed = capsys.readouterr().out
    assert "Success rate" in printed and "By fault kind" in printed


def test_a_failing_run_gets_a_reproducer_that_uxo_run_replays_byte_for_byte(
        tmp_path: Path) -> None:
    status, out = sweep(tmp_path, "--worlds", "2", spec=FLAT)
    assert status == 0
    rows = records(out)
    assert {r["reason"] for r in rows.values()} == {"the battery went flat"}
    repro = out / "reproducers" / "fail" / "sweep-1-00001.toml"
    head = repro.read_text().splitlines()[:8]
    assert any(f"replay: uxo run {repro} --fast --events LOG.jsonl" in h for h in head)
    log = tmp_path / "replayed.jsonl"
    assert main(["run", str(repro), "--fast", "--events", str(log)]) == 0
    replayed = log.read_bytes()
    assert hashlib.sha256(replayed).hexdigest() == rows["1:agent"]["log_sha256"]
    assert repro.with_suffix(".jsonl").read_bytes() == replayed


def test_resume_skips_the_runs_already_in_the_results_file(tmp_path: Path) -> None:
    assert sweep(tmp_path, "--worlds", "3")[0] == 0
    path = tmp_path / "out" / "results.jsonl"
    lines = path.read_text().splitlines(keepends=True)
    first = {json.loads(x)["key"]: x for x in lines}
    # keep two runs and half of the third, as a sweep killed mid-write leaves it
    path.write_text("".join(lines[:2]) + lines[2][:30])
    assert sweep(tmp_path, "--worlds", "4", "--resume")[0] == 0
    after = path.read_text().splitlines(keepends=True)
    assert after[:2] == lines[:2]  # the runs kept were not run again (their cpu too)
    keys = [json.loads(x)["key"] for x in after]
    assert sorted(keys) == [f"{i}:agent" for i in range(4)] and len(keys) == 4
    again = {json.loads(x)["key"]: json.loads(x) for x in after}
    same_but_cpu({k: json.loads(v) for k, v in first.items()},
                 {k: again[k] for k in first})


def test_resume_refuses_the_results_of_another_sweep_and_a_rerun_needs_resume(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert sweep(tmp_path, "--worlds", "1")[0] == 0
    capsys.readouterr()
    assert sweep(tmp_path, "--worlds", "1")[0] == 2
    assert "give --resume to go on with it" in capsys.readouterr().err
    assert sweep(tmp_path, "--worlds", "1", "--seed", "9", "--resume")[0] == 2
    assert "cannot resume: the results there are of another seed" in capsys.readouterr().err


def test_an_interrupted_sweep_keeps_and_summarises_what_finished(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    real = sweep_command.local_results

    def interrupted(jobs: Iterator[Job], workers: int = 1) -> Iterator[dict[str, Any]]:
        for n, record in enumerate(real(jobs, workers)):
            if n == 2:
                raise KeyboardInterrupt
            yield record

    monkeypatch.setattr(sweep_command, "local_results", interrupted)
    status, out = sweep(tmp_path, "--worlds", "4")
    assert status == 130
    assert sorted(records(out)) == ["0:agent", "1:agent"]
    assert "interrupted: 2 runs finished" in capsys.readouterr().err
    assert json.loads((out / "summary.json").read_text())["overall"]["agent"]["runs"] == 2
    monkeypatch.setattr(sweep_command, "local_results", real)
    assert sweep(tmp_path, "--worlds", "4", "--resume")[0] == 0
    assert sorted(records(out)) == [f"{i}:agent" for i in range(4)]


def test_two_kb_files_run_the_same_worlds_and_are_compared(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a, b = tmp_path / "plain.snepslog", tmp_path / "same.snepslog"
    a.write_text("; nothing more\n")
    b.write_text(SAME)
    status, out = sweep(tmp_path, "--worlds", "3", "--kb", str(a), "--kb", str(b))
    assert status == 0
    rows = records(out)
    assert sorted(rows) == sorted(f"{i}:{arm}" for i in range(3) for arm in ("plain", "same"))
    for i in range(3):
        assert rows[f"{i}:plain"]["seed"] == rows[f"{i}:same"]["seed"]
    ab = json.loads((out / "summary.json").read_text())["ab"]["overall"]
    assert ab["worlds"] == 3 and ab["p"] == 1.0 and (ab["only_a"], ab["only_b"]) == (0, 0)
    assert "A/B: same (B) against plain (A)" in capsys.readouterr().out


def test_knowledge_the_agent_refuses_is_refused_before_any_run(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.snepslog"
    bad.write_text("ActPlan(Fly, Teleport).\n")
    status, out = sweep(tmp_path, "--worlds", "2", "--kb", str(bad))
    assert status == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "error" in err and not (out / "results.jsonl").exists()
    assert main(["sweep", "--kb", str(tmp_path / "missing.snepslog"), "--out",
                 str(tmp_path / "o2")]) == 2


@pytest.mark.slow  # two fresh worker processes each load the agent (some 3 s), then a replay
def test_one_worker_and_two_give_the_same_results_and_a_fresh_process_replays_them(
        tmp_path: Path) -> None:
    assert sweep(tmp_path, "--worlds", "6", out="one")[0] == 0
    assert sweep(tmp_path, "--worlds", "6", "--workers", "2", out="two")[0] == 0
    one, two = records(tmp_path / "one"), records(tmp_path / "two")
    same_but_cpu(one, two)
    w = generate_world(parse_spec(SMALL), 1, 5)
    path = tmp_path / "w5.toml"
    path.write_text(w.toml)
    log = tmp_path / "w5.jsonl"
    done = subprocess.run([sys.executable, "-m", "uxo", "run", str(path), "--fast",
                           "--events", str(log)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert hashlib.sha256(log.read_bytes()).hexdigest() == one["5:agent"]["log_sha256"]


@pytest.mark.slow  # a forkserver loads the agent once (some 3 s), then two workers run
def test_a_local_worker_starts_with_the_agent_loaded_and_pays_nothing_on_its_first_run(
        tmp_path: Path) -> None:
    assert sweep(tmp_path, "--worlds", "4", "--workers", "2")[0] == 0
    cpu = [r["cpu"] for r in records(tmp_path / "out").values()]
    # loading the agent (the English parser, the lexicon) costs seconds; a run of these
    # small worlds a tenth of one: every worker's first run must be like the others
    assert len(cpu) == 4 and max(cpu) < 1.0, cpu


@pytest.mark.slow  # the worlds are drawn in the workers, which are started first
def test_a_world_drawn_in_a_worker_that_is_no_valid_scenario_is_still_the_specs_error(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, _ = sweep(tmp_path, "--worlds", "2", "--workers", "2",
                      spec="[robot]\nbattery = 10.0\nbattery_low = 20.0\n")
    assert status == 2
    err = capsys.readouterr().err
    assert "drawn from this spec is no valid scenario" in err and "Traceback" not in err


@pytest.mark.slow  # starting a local Ray instance takes some 10 s
def test_a_sweep_on_a_local_ray_gives_the_local_back_ends_results(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    ray = pytest.importorskip("ray", reason="Ray is not installed: pip install 'sneps-uxo[ray]'")
    monkeypatch.chdir(tmp_path)  # the --kb path is relative: Ray's workers must read it too
    Path("same.snepslog").write_text(SAME)
    assert sweep(tmp_path, "--worlds", "5", "--kb", "same.snepslog", out="local")[0] == 0
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        assert sweep(tmp_path, "--worlds", "5", "--kb", "same.snepslog", "--ray", "auto",
                     "--batch", "2", out="ray")[0] == 0
    finally:
        ray.shutdown()
    ray_records = records(tmp_path / "ray")
    assert {r["verdict"] for r in ray_records.values()} <= {"ok", "expected", "fail"}
    same_but_cpu(records(tmp_path / "local"), ray_records)
