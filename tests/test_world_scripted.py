"""The scripted controller clears fields with no reasoning; the benchmark runs it."""

from __future__ import annotations

import importlib.util
import sys
from dataclasses import replace
from pathlib import Path

import pytest
import simpy

from uxo.world import World, builtin_scenario
from uxo.world.generate import generate_field
from uxo.world.scripted import clear_field

ROOT = Path(__file__).resolve().parent.parent


def test_the_scripted_controller_gathers_the_appendix_a_field() -> None:
    env = simpy.Environment()
    lines: list[str] = []
    w = World(builtin_scenario("appendix-a-gather"), env, lambda t, s: lines.append(s))
    proc = env.process(clear_field(w))
    env.run()
    assert proc.value.zones == ["Z1"] and proc.value.uxo_delivered == 2
    assert w.snapshot()["uxo"]["in_dropoff"] == 2
    assert lines.count("OBJECT FOUND IS A UXO.") == 2
    assert lines.count("OBJECT FOUND IS NOT A UXO.") == 2


def test_the_scripted_controller_clears_a_big_field_recharging_on_the_way() -> None:
    env = simpy.Environment()
    w = World(generate_field(200, seed=7), env)
    proc = env.process(clear_field(w))
    env.run()
    report = proc.value
    snap = w.snapshot()
    assert snap["uxo"]["in_field"] == 0 and snap["uxo"]["held"] == 0
    assert snap["uxo"]["in_dropoff"] == snap["uxo"]["total"] == report.uxo_delivered
    assert report.recharges >= 1 and not snap["battery_dead"]
    assert all(o.examined or o.where == "drop-off" for o in w.objects)
    assert not w.check_invariants()


def test_a_search_stopped_because_the_battery_went_low_is_resumed_after_recharging() -> None:
    scenario = generate_field(60, seed=3, uxo_fraction=0.0)  # clutter only: one long search
    scenario = replace(scenario, robot=replace(scenario.robot, drain_per_metre=0.04))
    env = simpy.Environment()
    percepts: list[str] = []
    w = World(scenario, env, on_percept=lambda t, k, d: percepts.append(k))
    proc = env.process(clear_field(w))
    env.run()
    assert proc.value.recharges >= 1
    assert proc.value.searches > 1  # the stopped search was started again
    assert all(o.examined for o in w.objects)
    assert percepts.index("battery-low") < percepts.index("battery-full")


def test_the_scripted_controller_needs_a_drop_off_zone() -> None:
    sc = generate_field(3)
    sc = replace(sc, zones=tuple(z for z in sc.zones if z.role != "drop-off"))
    env = simpy.Environment()
    proc = env.process(clear_field(World(sc, env)))
    with pytest.raises(ValueError, match="drop-off"):
        env.run(until=proc)


def test_generated_fields_are_the_same_for_the_same_seed() -> None:
    assert generate_field(50, seed=5) == generate_field(50, seed=5)
    assert generate_field(50, seed=5) != generate_field(50, seed=6)


def test_the_world_benchmark_runs_and_prints_its_figures(
    capsys: pytest.CaptureFixture[str],
) -> None:
    spec = importlib.util.spec_from_file_location("bench_world", ROOT / "bench" / "world.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    before = set(sys.modules)
    spec.loader.exec_module(module)
    assert "simpy" in before or "simpy" not in set(sys.modules) - before  # nothing heavy at import
    assert module.main(["40"]) == 0
    out = capsys.readouterr().out
    assert "generated field of 40 objects" in out and "wall" in out and "growth" in out
