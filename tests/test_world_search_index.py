"""The world's spatial index picks exactly what a scan of every object would.

A search goes to the unexamined object the old scan of every pending object chose (nearest,
least id among equals; or southernmost, westernmost, least id), the object near the robot
and the UXOs a blast destroys are those a scan of every object finds, whatever the cells,
ties, borders, moves and positions outside the world.
"""

from __future__ import annotations

import math
import random
from dataclasses import replace
from typing import Any

import pytest
import simpy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uxo.world import FIELD, ObjectSpec, RobotSpec, Scenario, World, WorldObject, Zone
from uxo.world.generate import generate_field
from uxo.world.geometry import Point, Rect, distance, fmt_point
from uxo.world.scripted import blow_up, clear_field
from uxo.world.spatial import PointIndex, cell_size

# ---------------------------------------------------------------------------------------
# The scans the index replaces, as World had them (the references)


def scan_next_candidate(pending: dict[int, WorldObject], area: Rect, at: Point,
                        order: str) -> WorldObject | None:
    """``World._next_candidate`` before the index: a scan of every pending object."""
    best: WorldObject | None = None
    if order == "sweep":
        bkey = (math.inf, math.inf, 0)
        for o in pending.values():
            if area.contains(o.at):
                key = (o.at[1], o.at[0], o.id)
                if key < bkey:
                    best, bkey = o, key
        return best
    x, y = at
    bd = math.inf
    bid = 0
    for o in pending.values():
        ox, oy = o.at
        d = (ox - x) * (ox - x) + (oy - y) * (oy - y)
        if (d < bd or (d == bd and o.id < bid)) and area.contains(o.at):
            best, bd, bid = o, d, o.id
    return best


def scan_near(objects: list[WorldObject], at: Point, reach: float,
              kind: str | None) -> WorldObject | None:
    """The loop of ``World._near`` before the index (after its shortcut to the target)."""
    best: WorldObject | None = None
    bd = math.inf
    for o in objects:
        if o.where == FIELD and (kind is None or o.kind == kind):
            d = distance(at, o.at)
            if d <= reach and d < bd:
                best, bd = o, d
    return best


def scan_blast(objects: list[WorldObject], at: Point, radius: float) -> list[int]:
    """The ids the blast loop of ``World._explode`` destroyed before the index, in order."""
    return [o.id for o in objects
            if o.kind == "uxo" and o.where == FIELD and distance(o.at, at) <= radius]


# ---------------------------------------------------------------------------------------
# Random fields for the index alone

LATTICE = 2.5  # coordinates on multiples of it fall on cell borders, and tie in distance

lattice = st.integers(min_value=-2, max_value=10).map(lambda k: k * LATTICE)
anywhere = st.floats(min_value=-20.0, max_value=70.0, allow_nan=False)
far = st.sampled_from([1e18, -1e18, 1e300, -3e9, 5e7])
# just inside or outside an area's border, within or beyond the slack EPS of Rect.contains
by_border = st.tuples(lattice, st.sampled_from([-2e-9, -1e-9, -5e-10, 5e-10, 1e-9, 2e-9])).map(
    lambda t: t[0] + t[1])
coord = st.one_of(lattice, lattice, anywhere, by_border, st.just(0.1 + 0.2))
position = st.one_of(st.tuples(coord, coord), st.tuples(far, coord), st.tuples(coord, far))
robot_at = st.one_of(st.tuples(coord, coord), st.tuples(st.sampled_from([-1e6, 1e9]), coord))


@st.composite
def areas(draw: st.DrawFn) -> Rect:
    xs = sorted({draw(st.one_of(lattice, anywhere)) for _ in range(2)})
    ys = sorted({draw(st.one_of(lattice, anywhere)) for _ in range(2)})
    if len(xs) < 2:
        xs = [xs[0], xs[0] + LATTICE]
    if len(ys) < 2:
        ys = [ys[0], ys[0] + LATTICE]
    if draw(st.booleans()):
        return Rect(-1e301, -1e301, 1e301, 1e301)  # everything, the far objects included
    return Rect(xs[0], ys[0], xs[1], ys[1])


@st.composite
def indexes(draw: st.DrawFn) -> PointIndex[WorldObject]:
    # cell borders on the lattice, or just off it (within an area's slack EPS)
    origin = draw(st.sampled_from([(0.0, 0.0), (-10.0, -10.0), (0.3, -7.1), (5e-10, 5e-10),
                                   (-5e-10, -5e-10)]))
    cell = draw(st.sampled_from([LATTICE, 2 * LATTICE, 1.0, 7.3, 0.01, 50.0, 1000.0]))
    extent = draw(st.sampled_from([0.0, 10.0, 60.0, 1e4]))
    return PointIndex(origin, cell, extent)


def check_queries(index: PointIndex[WorldObject], model: dict[int, WorldObject],
                  robots: list[Point], area_list: list[Rect]) -> None:
    assert len(index) == len(model) and set(index) == set(model)
    assert all(oid in index for oid in model) and not index.misplaced()
    for area in area_list:
        assert index.first_swept(area) is scan_next_candidate(model, area, (0.0, 0.0), "sweep")
        for at in robots:
            assert index.nearest(at, area) is scan_next_candidate(model, area, at, "nearest")
    objects = sorted(model.values(), key=lambda o: o.id)
    for at in robots:
        for r in (0.0, 1.0, LATTICE, 5.0 + 1e-6, 30.0):
            found = index.around(at, r)
            ids = [o.id for o in found]
            assert ids == sorted(ids)
            assert {o.id for o in objects if distance(o.at, at) <= r} <= set(ids)
            assert scan_near(found, at, r, None) is scan_near(objects, at, r, None)
            assert scan_near(found, at, r, "uxo") is scan_near(objects, at, r, "uxo")
            assert scan_blast(found, at, r) == scan_blast(objects, at, r)


# Slow: 300 random fields, each index checked against a full scan.
@pytest.mark.slow
@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    index=indexes(),
    points=st.lists(position, min_size=0, max_size=40),
    robots=st.lists(robot_at, min_size=1, max_size=4),
    area_list=st.lists(areas(), min_size=1, max_size=3),
    data=st.data(),
)
def test_the_index_chooses_what_the_scan_of_every_pending_object_chose(
    index: PointIndex[WorldObject], points: list[Point], robots: list[Point],
    area_list: list[Rect], data: Any,
) -> None:
    objects = [WorldObject(i, "uxo" if i % 3 == 0 else "clutter", p)
               for i, p in enumerate(points)]
    model: dict[int, WorldObject] = {}
    for o in objects:
        index[o.id] = o
        model[o.id] = o
    check_queries(index, model, robots, area_list)
    if not objects:
        return
    steps = data.draw(st.lists(st.tuples(
        st.sampled_from(["pop", "put", "move"]),
        st.integers(min_value=0, max_value=len(objects) - 1),
        position), max_size=25))
    for what, i, p in steps:
        o = objects[i]
        if what == "pop":
            assert index.pop(o.id, None) is model.pop(o.id, None)
        elif what == "put":
            index[o.id] = o
            model[o.id] = o
        else:  # taken, moved and put down again, as a drop does
            index.pop(o.id, None)
            model.pop(o.id, None)
            o.at = p
            index[o.id] = o
            model[o.id] = o
        check_queries(index, model, robots, area_list)


def test_the_index_chooses_what_the_scan_chose_on_many_seeded_fields_crowded_on_borders() -> None:
    # Hypothesis looks at few cases where cell borders, area borders and objects all meet
    # within EPS of one another; this loop makes them meet all the time.
    rng = random.Random(20261215)
    offsets = [-2e-9, -1e-9, -5e-10, -1e-12, 1e-12, 5e-10, 1e-9, 2e-9]

    def c() -> float:
        u = rng.random()
        k = rng.randint(-2, 10)
        if u < 0.4:
            return k * LATTICE
        if u < 0.6:
            return k * LATTICE + rng.choice(offsets)
        if u < 0.75:
            return k * LATTICE / 2
        if u < 0.97:
            return rng.uniform(-10.0, 40.0)
        return rng.choice([1e18, -1e18, 1e300])

    def area() -> Rect:
        x0, x1 = sorted(rng.sample(range(-2, 11), 2))
        y0, y1 = sorted(rng.sample(range(-2, 11), 2))
        return Rect(x0 * LATTICE, y0 * LATTICE, x1 * LATTICE, y1 * LATTICE)

    for _ in range(1500):
        index: PointIndex[WorldObject] = PointIndex(
            rng.choice([(0.0, 0.0), (5e-10, 5e-10), (-5e-10, 1e-12), (5e-10, -5e-10),
                        (-10.0, -10.0), (0.3, -7.1)]),
            rng.choice([LATTICE, 2 * LATTICE, LATTICE / 2, 1.0, 7.3, 0.5, 100.0]),
            rng.choice([0.0, 30.0, 1000.0]))
        objects = [WorldObject(i, rng.choice(["uxo", "clutter"]), (c(), c()))
                   for i in range(rng.randint(0, 15))]
        model: dict[int, WorldObject] = {}
        for o in objects:
            index[o.id] = o
            model[o.id] = o
        robots = [(c(), c()) for _ in range(3)]
        areas_ = [area() for _ in range(2)]
        check_queries(index, model, robots, areas_)
        for _ in range(rng.randint(0, 4) if objects else 0):
            o = rng.choice(objects)
            index.pop(o.id, None)
            model.pop(o.id, None)
            if rng.random() < 0.6:
                o.at = (c(), c())
                index[o.id] = o
                model[o.id] = o
            check_queries(index, model, robots, areas_)


def test_of_objects_all_at_the_same_distance_the_one_of_least_id_is_chosen_in_any_cell() -> None:
    rng = random.Random(7)
    ring = [(5, 0), (-5, 0), (0, 5), (0, -5), (3, 4), (-3, 4), (3, -4), (-3, -4),
            (4, 3), (-4, 3), (4, -3), (-4, -3)]  # all 5 m away: d == 25.0 exactly
    for _ in range(400):
        cx, cy = rng.randint(-3, 3) * LATTICE, rng.randint(-3, 3) * LATTICE
        ids = rng.sample(range(100), len(ring))
        model = {i: WorldObject(i, "uxo", (cx + dx, cy + dy))
                 for i, (dx, dy) in zip(ids, ring, strict=True)}
        for _ in range(rng.randint(0, 8)):
            model.pop(rng.choice(list(model)))
        index: PointIndex[WorldObject] = PointIndex(
            rng.choice([(0.0, 0.0), (-5e-10, -5e-10), (0.5, 0.5)]),
            rng.choice([0.5, 1.0, LATTICE, 5.0, 10.0]), rng.choice([0.0, 100.0]))
        for o in model.values():
            index[o.id] = o
        everything = Rect(-100.0, -100.0, 100.0, 100.0)
        want = scan_next_candidate(model, everything, (cx, cy), "nearest")
        assert want is not None and want.id == min(model)
        assert index.nearest((cx, cy), everything) is want
        assert index.first_swept(everything) is scan_next_candidate(model, everything, (0, 0),
                                                                    "sweep")


def test_an_object_moved_without_being_put_in_again_is_reported_misplaced() -> None:
    index: PointIndex[WorldObject] = PointIndex((0.0, 0.0), 10.0, 100.0)
    o = WorldObject(0, "uxo", (5.0, 5.0))
    index[0] = o
    o.at = (55.0, 5.0)
    assert index.misplaced() == [0]
    index[0] = o  # put in again where it is now
    assert index.misplaced() == [] and index.nearest((60.0, 5.0), Rect(50, 0, 60, 10)) is o


def test_cells_hold_a_few_objects_each_and_never_get_degenerate() -> None:
    bounds = Rect(0.0, 0.0, 500.0, 500.0)
    assert cell_size(bounds, 1000, per_cell=4.0) == pytest.approx(math.sqrt(1000.0))
    assert cell_size(bounds, 0) == 500.0
    assert cell_size(bounds, 10**9) == 500.0 / 4096
    assert cell_size(Rect(1.0, 1.0, 1.0, 1.0), 5) == 1.0
    with pytest.raises(ValueError):
        PointIndex((0.0, 0.0), 0.0, 1.0)


def test_an_object_at_an_infinite_or_undefined_place_is_kept_aside_and_never_chosen() -> None:
    index: PointIndex[WorldObject] = PointIndex((0.0, 0.0), 1.0, 10.0)
    model = {i: WorldObject(i, "uxo", p) for i, p in enumerate(
        [(math.inf, 0.0), (math.nan, 1.0), (2.0, 2.0), (-math.inf, -math.inf)])}
    for o in model.values():
        index[o.id] = o
    area = Rect(-math.inf, -math.inf, math.inf, math.inf)
    assert index.nearest((0.0, 0.0), area) is scan_next_candidate(model, area, (0, 0), "nearest")
    assert index.first_swept(area) is scan_next_candidate(model, area, (0, 0), "sweep")
    assert index.nearest((0.0, 0.0), area) is model[2]
    assert [o.id for o in index.around((2.0, 2.0), 0.5)] == [0, 1, 2, 3]


# ---------------------------------------------------------------------------------------
# Whole missions: every choice the world makes is the one the scans make


class CheckedWorld(World):
    """A world that checks each search candidate and near object against the old scans."""

    choices = 0

    def _next_candidate(self, z: Zone) -> WorldObject | None:
        pending = {o.id: o for o in self.objects if o.where == FIELD and not o.examined}
        want = scan_next_candidate(pending, z.area, self._robot.at, self.spec.search_order)
        got = super()._next_candidate(z)
        assert got is want
        CheckedWorld.choices += 1
        return got

    def _near(self, kind: str | None) -> WorldObject | None:
        got = super()._near(kind)
        t = self._target
        reach = self.spec.near + 1e-6
        if not (t is not None and t.where == FIELD and (kind is None or t.kind == kind)
                and distance(self._robot.at, t.at) <= reach):
            assert got is scan_near(self.objects, self._robot.at, reach, kind)
        return got


def run_checked(scenario: Scenario, mission: str) -> CheckedWorld:
    explosions: list[simpy.Event] = []
    destroyed: list[tuple[list[int], int]] = []
    world: CheckedWorld

    def on_percept(t: float, kind: str, data: dict[str, Any]) -> None:
        if kind == "explosion":
            destroyed.append((before.pop(), data["destroyed"]))
            while explosions:
                ev = explosions.pop()
                if not ev.triggered:
                    ev.succeed()
        if kind == "charge-placed":
            at = (data["at"][0], data["at"][1])
            before.append(scan_blast(world.objects, at, world.spec.blast_radius))

    before: list[list[int]] = []
    env = simpy.Environment()
    world = CheckedWorld(scenario, env, None, on_percept)
    env.process(blow_up(world, explosions) if mission == "blowup" else clear_field(world))
    env.run()
    assert not world.check_invariants()
    for ids, count in destroyed:  # nothing moves while a charge waits in these missions
        assert count == len(ids)
        assert all(world.objects[i].where == "destroyed" for i in ids)
    return world


@pytest.mark.parametrize("order", ["nearest", "sweep"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_whole_gathering_missions_search_in_the_order_the_scan_gave(order: str,
                                                                    seed: int) -> None:
    scenario = generate_field(120, seed=seed)
    scenario = replace(scenario, robot=replace(scenario.robot, search_order=order))
    CheckedWorld.choices = 0
    world = run_checked(scenario, "gather")
    assert CheckedWorld.choices > 120
    assert world.snapshot()["uxo"]["in_field"] == 0


@pytest.mark.parametrize("order", ["nearest", "sweep"])
def test_whole_blow_up_missions_destroy_what_the_scan_of_every_object_would(order: str) -> None:
    scenario = generate_field(80, seed=5, uxo_fraction=0.2)
    robot = replace(scenario.robot, search_order=order, charges=1000, blast_radius=40.0,
                    charge_delay=40.0)
    world = run_checked(replace(scenario, robot=robot), "blowup")
    assert world.snapshot()["uxo"]["in_field"] == 0


def small_world(objects: tuple[ObjectSpec, ...], lines: list[str] | None = None,
                **robot: Any) -> tuple[simpy.Environment, World]:
    spec = replace(RobotSpec(start=(50.0, -20.0), drain_per_metre=0.0, drain_per_second=0.0),
                   **robot)
    zones = (
        Zone("F", "field", Rect(0.0, 0.0, 100.0, 100.0)),
        Zone("D", "drop-off", Rect(0.0, -30.0, 10.0, -10.0)),
        Zone("P", "parking", Rect(20.0, -30.0, 80.0, -10.0)),
    )
    env = simpy.Environment()
    sink = None if lines is None else (lambda t, s: lines.append(s))
    return env, World(Scenario("small", spec, zones, objects), env, sink)


def test_an_object_dropped_in_the_field_is_searched_for_where_it_now_lies() -> None:
    lines: list[str] = []
    env, w = small_world((ObjectSpec("uxo", (50.0, 50.0)), ObjectSpec("clutter", (80.0, 50.0))),
                         lines)
    env.run(until=env.process(w.search("F")))  # the UXO at (50, 50)
    env.run(until=env.process(w.pick_up()))
    env.run(until=env.process(w.search("F")))  # the clutter, holding the UXO
    here = w.robot.at
    env.run(until=env.process(w.drop()))  # near the clutter, in the field
    assert w.objects[0].at == here and not w.check_invariants()
    lines.clear()
    env.run(until=env.process(w.search("F")))
    assert w._target is w.objects[0] and w.objects[0].examined
    assert lines[1] == f"Object found at: {fmt_point(here)}."
    assert not w.check_invariants()


def test_a_blast_destroys_the_uxos_on_its_border_and_none_beyond() -> None:
    r = 20.0
    objs = (ObjectSpec("uxo", (50.0, 50.0)), ObjectSpec("uxo", (70.0, 50.0)),
            ObjectSpec("uxo", (50.0, 30.0)), ObjectSpec("uxo", (30.0, 50.0)),
            ObjectSpec("uxo", (50.0, 70.0 + 1e-9)), ObjectSpec("clutter", (55.0, 50.0)),
            ObjectSpec("uxo", (62.0, 46.0)), ObjectSpec("uxo", (63.0, 46.0)))
    env, w = small_world(objs, blast_radius=r, charge_delay=30.0, search_order="sweep")
    env.run(until=env.process(w.search("F")))
    assert w._target is w.objects[2]  # the southernmost, at (50, 30)
    want = scan_blast(w.objects, w.objects[2].at, r)
    env.run(until=env.process(w.place_charge()))
    env.run(until=env.process(w.hide()))
    env.run()
    assert [o.id for o in w.objects if o.where == "destroyed"] == want == [0, 2, 6]
    assert not w.check_invariants()


def test_the_world_says_when_an_object_moved_behind_the_index_s_back() -> None:
    _, w = small_world((ObjectSpec("uxo", (50.0, 50.0)),))
    assert not w.check_invariants()
    w.objects[0].at = (10.0, 90.0)
    assert any("moved" in p for p in w.check_invariants())
