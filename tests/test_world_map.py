"""The live map: zones, objects, the robot and the battery drawn on a character grid."""

from __future__ import annotations

import io

import simpy
from rich.console import Console

from uxo.world import World, builtin_scenario
from uxo.world.map import render, render_text
from uxo.world.scripted import clear_field


def gather_world() -> World:
    return World(builtin_scenario("appendix-a-gather"), simpy.Environment())


def test_the_map_draws_the_zones_by_name_the_objects_and_the_robot_within_the_width() -> None:
    text = render_text(gather_world(), width=80)
    lines = text.splitlines()
    assert all(len(line) <= 80 for line in lines)
    grid = "\n".join(lines[:-2])
    for name in ("Z1", "Z2", "Z3", "Z4"):
        assert name in grid
    assert grid.count("?") == 4  # four objects, none examined yet
    assert grid.count("@") == 1
    assert lines[0].startswith("Z1")  # north-west corner of the field, north up
    assert "battery [##########] 100/100" in lines[-2]
    assert "@ robot" in lines[-1]


def test_the_map_scales_to_the_console_width() -> None:
    w = gather_world()
    for width in (40, 80, 120):
        console = Console(record=True, width=width, file=io.StringIO())
        console.print(render(w))
        grid = console.export_text().splitlines()[:-3]
        assert max(len(line) for line in grid) == width


def test_the_map_shows_what_the_robot_has_done() -> None:
    env = simpy.Environment()
    w = World(builtin_scenario("appendix-a-gather"), env)
    env.process(clear_field(w))
    env.run()
    env.run(until=env.process(w.goto("Z2")))  # out of the way of what it examined
    text = render_text(w, width=80)
    grid = "\n".join(text.splitlines()[:-2])
    assert "?" not in grid and "X" not in grid  # all examined, no UXO left in the field
    assert grid.count("c") == 2  # the two clutter objects, examined
    assert "u" in grid  # UXOs dropped off in Z4


def test_the_battery_bar_follows_the_level() -> None:
    w = gather_world()
    w.inject("battery-low")
    status = render_text(w, width=100).splitlines()[-2]
    assert "battery [##--------] 25/100" in status  # rounded to the bar's ten cells


def test_drawing_only_reads_the_world() -> None:
    env = simpy.Environment()
    w = World(builtin_scenario("appendix-a-gather"), env)
    proc = env.process(w.goto("Z1"))
    env.run(until=10.0)
    before = (w._level, w._t_level, w._robot.at)
    view = w.peek()
    assert view.at == (150.0, -10.0) and view.battery == 100.0 - 10 * 0.04
    render_text(w)
    assert (w._level, w._t_level, w._robot.at) == before
    env.run(until=proc)
    assert w.robot.at == (150.0, 5.0)
